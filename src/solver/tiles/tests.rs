//! The chunk plan and the skipping rule of static tiles.

use super::*;

/// How many chunks cover each cell.
fn coverage(t: &StaticTiles) -> Vec<u32> {
    let mut count = vec![0u32; t.nx * t.ny];
    for k in t.chunks.iter() {
        assert!(k.rows > 0 && k.i1 > k.i0 && k.i1 <= t.nx && k.j0 + k.rows <= t.ny);
        assert_eq!(k.i0 % TILE_W, 0, "chunks start on a tile column");
        for j in k.j0..k.j0 + k.rows {
            for i in k.i0..k.i1 {
                count[j * t.nx + i] += 1;
            }
        }
    }
    count
}

/// The chunks are disjoint and cover exactly the cells of the tiles not skipped (what
/// the sweep's shared output relies on), for random skip patterns.
#[test]
fn chunks_cover_the_unskipped_tiles_once() {
    let mut seed = 12345u64;
    for (nx, ny) in [(200, 60), (1200, 360), (37, 13), (16, 4)] {
        let mut t = StaticTiles::new(nx, ny, ny.div_ceil(8), true, [false, true], true);
        for density in [0.0, 0.3, 0.7, 1.0] {
            for s in &mut t.skip {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                *s = ((seed >> 33) as f64 / (1u64 << 31) as f64) < density;
            }
            t.build_chunks();
            let count = coverage(&t);
            for j in 0..ny {
                for i in 0..nx {
                    let skipped = t.skip[(j / TILE_H) * t.tiles_x + i / TILE_W];
                    assert_eq!(count[j * nx + i], u32::from(!skipped), "cell ({i}, {j})");
                }
            }
        }
    }
}

/// With nothing skipped the chunks are the whole-grid cut into `chunk_rows` rows.
#[test]
fn nothing_skipped_gives_whole_rows() {
    let t = StaticTiles::new(1200, 360, 45, true, [false, true], true);
    assert_eq!(t.chunks.len(), 8);
    assert!(
        t.chunks
            .iter()
            .all(|k| k.rows == 45 && k.i0 == 0 && k.i1 == 1200)
    );
}

/// A tile is skipped only when everything within one step's reach was quiet: clipped at
/// walls and the outflow, wrapped at periodic edges, and at the inflow only while it is
/// steady.
#[test]
fn skipping_needs_a_quiet_neighbourhood_within_reach() {
    let (nx, ny) = (8 * TILE_W, 8 * TILE_H);
    // Inflow at x = 0, outflow at x = L, periodic sides.
    let mut t = StaticTiles::new(nx, ny, ny, true, [false, true], true);
    t.quiet.fill(true);
    t.inflow_steady = true;
    assert!(t.skippable(3, 3) && t.skippable(0, 3) && t.skippable(7, 0) && t.skippable(7, 7));
    t.inflow_steady = false;
    assert!(
        !t.skippable(0, 3) && t.skippable(1, 3),
        "the inflow reaches one tile in"
    );
    t.inflow_steady = true;
    // One active tile blocks itself and its eight neighbours.
    t.quiet[4 * t.tiles_x + 4] = false;
    for (tx, ty) in [(3, 3), (4, 4), (5, 5), (3, 5), (5, 4)] {
        assert!(!t.skippable(tx, ty), "({tx}, {ty})");
    }
    assert!(t.skippable(2, 4) && t.skippable(6, 4) && t.skippable(4, 2));
    // Across the periodic sides: row 0 and row 7 are neighbours; not across x.
    t.quiet.fill(true);
    t.quiet[2] = false;
    assert!(!t.skippable(2, 7) && !t.skippable(3, 7) && t.skippable(2, 6));
    t.quiet.fill(true);
    t.quiet[3 * t.tiles_x] = false;
    assert!(!t.skippable(1, 3) && t.skippable(7, 3), "no wrap in x");
}

/// The disjointness check (debug-asserted on every plan) sees two chunks sharing a cell.
#[test]
fn overlapping_chunks_are_not_disjoint() {
    let a = Chunk {
        j0: 0,
        rows: 4,
        i0: 0,
        i1: 16,
    };
    let b = Chunk {
        j0: 3,
        rows: 4,
        i0: 15,
        i1: 32,
    };
    assert!(Chunks(vec![a, Chunk { i0: 16, ..b }]).disjoint());
    assert!(!Chunks(vec![a, b]).disjoint());
}
