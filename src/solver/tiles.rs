//! Static-tile skipping: exact work avoidance where the material is at rest.
//!
//! The grid is cut into tiles of `TILE_W × TILE_H` cells. A tile is *quiet* in a step when
//! every one of its cells was exactly static through both stages: momenta zero at the start
//! and end of each stage and the thickness unchanged. Between exactly static cells the
//! mass fluxes are exactly zero (zero momenta and the static-face switch, numerics notes
//! §2.4b) and so are the viscous stresses, and whether a cell stays static is the friction
//! projection's comparison of impulse and yield, both proportional to dt. One SSP-RK2 step
//! reads its input within `STEP_REACH` cells (two per stage), so a tile whose neighbourhood
//! within that reach was quiet in the last step receives exactly the inputs it received
//! then, and gives exactly the same (unchanged) output: skipping it changes nothing. The
//! only dt-dependence left is a cell whose impulse equals its yield threshold to the last
//! rounding bit; there the rounding of dt·(impulse) and dt·(yield) could order them either
//! way.
//!
//! Near the domain edge the reach takes in ghost cells, which are functions of interior
//! cells (zero-gradient outflow and walls: the same edge; periodic: the opposite edge, so
//! the reach wraps around) or of time (the inflow, constant except while it drains). So the
//! reach is clipped at non-periodic edges and wrapped at periodic ones, and a tile whose
//! reach touches the inflow is skipped only while the inflow is steady. The skipped cells of the
//! state and stage buffers already hold the values a full sweep would write (they were
//! written when the tile was last computed and the tile has been at rest since), and their
//! wave speeds are cached so that the CFL time step is exactly the full sweep's.

use std::sync::atomic::{AtomicBool, Ordering};

use super::layout::Layout;
use super::real::Real;

/// Tile width (cells): a multiple of the 16-lane reductions.
pub(crate) const TILE_W: usize = 16;
/// Tile height (rows).
pub(crate) const TILE_H: usize = 4;
/// The smallest piece a run of tiles is cut into for balance (cells): each piece costs a
/// face row more and a claim.
const MIN_PIECE_CELLS: usize = 16 * TILE_W * TILE_H;
/// How far (cells) one SSP-RK2 step reads: two cells per Euler stage (limited slopes of the
/// neighbours of a face's cells).
const STEP_REACH: usize = 4;

/// A rectangle of interior cells one task sweeps: rows `j0 .. j0 + rows`, columns `i0 .. i1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Chunk {
    pub j0: usize,
    pub rows: usize,
    pub i0: usize,
    pub i1: usize,
}

/// The chunks of one step: disjoint rectangles of cells, each to be swept by one task. Only
/// this module builds them, so holding one is what the sweep's shared output
/// (`sweep::SharedOutput`) relies on for exclusive writes; disjointness is debug-asserted
/// where they are built and tested in `tests.rs`.
pub(crate) struct Chunks(Vec<Chunk>);

impl Chunks {
    /// Do no two chunks share a cell?
    fn disjoint(&self) -> bool {
        let apart = |a: &Chunk, b: &Chunk| {
            a.i1 <= b.i0 || b.i1 <= a.i0 || a.j0 + a.rows <= b.j0 || b.j0 + b.rows <= a.j0
        };
        let c = &self.0;
        (0..c.len()).all(|k| c[k + 1..].iter().all(|b| apart(&c[k], b)))
    }
}

impl std::ops::Deref for Chunks {
    type Target = [Chunk];
    fn deref(&self) -> &[Chunk] {
        &self.0
    }
}

/// Which tiles to skip this step and the chunks that cover the rest.
pub(crate) struct StaticTiles {
    nx: usize,
    ny: usize,
    tiles_x: usize,
    tiles_y: usize,
    /// Skipping is exact here: the static-face switch is on and no periodic axis is so short
    /// that the reach would wrap onto itself twice.
    exact: bool,
    /// False: every step sweeps the whole grid (not exact, or turned off).
    enabled: bool,
    /// Which edges wrap around (periodic ends in x, periodic sides in y), and whether x = 0
    /// is an inflow (ghosts set by time, not by the interior).
    periodic: [bool; 2],
    inflow: bool,
    /// Every edge's ghosts are set from outside (a refinement patch's, interpolated from the
    /// coarse level): a tile whose reach touches any edge is skipped only while they are
    /// steady, as the inflow's.
    driven_edges: bool,
    /// The inflow (or driven) ghosts were the same in the last step as they are in this one.
    inflow_steady: bool,
    /// Set by the sweep when a tile has a cell that is not exactly static in this step.
    active: Vec<AtomicBool>,
    /// The tile was quiet in the last step.
    quiet: Vec<bool>,
    /// The tile is skipped in this step, and was in the last.
    skip: Vec<bool>,
    was_skipped: Vec<bool>,
    /// [max |u| + c, max |v| + c, max h] of a skipped tile (material at rest: c = √(g h)).
    cached_maxima: Vec<[f64; 3]>,
    /// Chunks of this step.
    chunks: Chunks,
    /// Chunks reaching the tile row being planned, and the next (reused buffers).
    open: Vec<usize>,
    next_open: Vec<usize>,
    /// Cells per chunk the work is cut into (load balance across threads).
    chunk_cells: usize,
    /// Team members that claim the chunks (see `build_chunks`).
    members: usize,
    /// The chunks are the whole-grid ones (nothing skipped).
    whole_grid: bool,
    /// Cells skipped in this step, and over the run.
    pub skipped_cells: usize,
    pub skipped_cell_steps: u64,
}

impl StaticTiles {
    /// `chunk_rows`: rows per chunk of a whole-grid sweep; `static_face_switch`: the
    /// scheme's (skipping needs it, see the module notes).
    pub fn new(
        nx: usize,
        ny: usize,
        chunk_rows: usize,
        static_face_switch: bool,
        periodic: [bool; 2],
        inflow: bool,
    ) -> Self {
        let (tiles_x, tiles_y) = (nx.div_ceil(TILE_W), ny.div_ceil(TILE_H));
        let count = tiles_x * tiles_y;
        let short = |n: usize, size: usize| n < 2 * STEP_REACH + size;
        let exact = static_face_switch
            && !(periodic[0] && short(nx, TILE_W))
            && !(periodic[1] && short(ny, TILE_H));
        let mut tiles = StaticTiles {
            nx,
            ny,
            tiles_x,
            tiles_y,
            exact,
            enabled: exact,
            periodic,
            inflow,
            driven_edges: false,
            inflow_steady: false,
            active: (0..count).map(|_| AtomicBool::new(true)).collect(),
            quiet: vec![false; count],
            skip: vec![false; count],
            was_skipped: vec![false; count],
            cached_maxima: vec![[0.0; 3]; count],
            chunks: Chunks(Vec::new()),
            open: Vec::new(),
            next_open: Vec::new(),
            chunk_cells: chunk_rows.max(1) * nx,
            members: 1,
            whole_grid: false,
            skipped_cells: 0,
            skipped_cell_steps: 0,
        };
        tiles.invalidate();
        tiles
    }

    /// Every edge's ghosts are set from outside from now on (see `driven_edges`).
    pub fn set_driven_edges(&mut self) {
        self.driven_edges = true;
    }

    /// Turns skipping on or off (it stays off where it would not be exact).
    pub fn set_enabled(&mut self, on: bool) {
        self.enabled = on && self.exact;
        self.invalidate();
    }

    /// The state was set from outside: nothing is known to be at rest; sweep everything.
    pub fn invalidate(&mut self) {
        for a in &self.active {
            a.store(true, Ordering::Relaxed);
        }
        self.skip.fill(false);
        self.skipped_cells = 0;
        self.build_chunks();
        self.whole_grid = true;
    }

    /// Marks tile (tx, ty) as not at rest in this step (called by the sweep, any thread).
    #[inline(always)]
    pub fn mark_active(&self, tx: usize, ty: usize) {
        self.active[ty * self.tiles_x + tx].store(true, Ordering::Relaxed);
    }

    /// Is tile (tx, ty) marked as not at rest in this step already?
    #[inline(always)]
    pub fn is_active(&self, tx: usize, ty: usize) -> bool {
        self.active[ty * self.tiles_x + tx].load(Ordering::Relaxed)
    }

    /// Cell range of tile `t` along an axis of `n` cells with tiles of `size`.
    fn extent(t: usize, size: usize, n: usize) -> (usize, usize) {
        (t * size, ((t + 1) * size).min(n))
    }

    /// Tiles (inclusive ranges, at most two) holding the cells `lo .. hi` of an axis of `n`
    /// cells in tiles of `size`: clipped to the axis, or wrapped around it when periodic.
    fn tile_ranges(
        lo: isize,
        hi: isize,
        n: usize,
        size: usize,
        periodic: bool,
    ) -> [(usize, usize); 2] {
        let n_i = n as isize;
        let tile = |c: isize| c as usize / size;
        let none = (1, 0);
        if !periodic || (lo >= 0 && hi <= n_i) {
            return [(tile(lo.max(0)), tile(hi.min(n_i) - 1)), none];
        }
        if lo < 0 {
            [(tile(lo + n_i), tile(n_i - 1)), (0, tile(hi - 1))]
        } else {
            [(tile(lo), tile(n_i - 1)), (0, tile(hi - n_i - 1))]
        }
    }

    /// Can tile (tx, ty) be skipped, given the last step's quiet tiles?
    fn skippable(&self, tx: usize, ty: usize) -> bool {
        if !self.quiet[ty * self.tiles_x + tx] {
            return false;
        }
        let (x0, x1) = Self::extent(tx, TILE_W, self.nx);
        let (y0, y1) = Self::extent(ty, TILE_H, self.ny);
        let r = STEP_REACH as isize;
        let (x0, x1, y0, y1) = (x0 as isize, x1 as isize, y0 as isize, y1 as isize);
        if self.inflow && x0 - r < 0 && !self.inflow_steady {
            return false;
        }
        let (nx, ny) = (self.nx as isize, self.ny as isize);
        let at_edge = x0 - r < 0 || x1 + r > nx || y0 - r < 0 || y1 + r > ny;
        if self.driven_edges && at_edge && !self.inflow_steady {
            return false;
        }
        let xs = Self::tile_ranges(x0 - r, x1 + r, self.nx, TILE_W, self.periodic[0]);
        let ys = Self::tile_ranges(y0 - r, y1 + r, self.ny, TILE_H, self.periodic[1]);
        ys.iter().all(|&(sa, sb)| {
            (sa..=sb).all(|sy| {
                xs.iter()
                    .all(|&(ta, tb)| (ta..=tb).all(|sx| self.quiet[sy * self.tiles_x + sx]))
            })
        })
    }

    /// Decides this step's skipped tiles from the last step's activity and builds the
    /// chunks over the rest; `h` is the current thickness (padded as in `layout`), for the
    /// cached wave speeds of newly skipped tiles. Resets the activity flags for this step.
    /// Serial work between the sweeps, so it keeps to plain loads and stores and returns
    /// early while nothing is at rest.
    /// `inflow_steady`: the inflow ghosts are the same in this step as in the last.
    pub fn plan<R: Real>(&mut self, h: &[R], layout: Layout, g_normal: R, inflow_steady: bool) {
        if !self.enabled {
            return;
        }
        self.inflow_steady = inflow_steady;
        let mut any_quiet = false;
        for (q, a) in self.quiet.iter_mut().zip(&mut self.active) {
            let active = std::mem::replace(a.get_mut(), false);
            *q = !active;
            any_quiet |= !active;
        }
        std::mem::swap(&mut self.skip, &mut self.was_skipped);
        self.skipped_cells = 0;
        if !any_quiet {
            self.skip.fill(false);
            if !self.whole_grid {
                self.build_chunks();
                self.whole_grid = true;
            }
            return;
        }
        for ty in 0..self.tiles_y {
            for tx in 0..self.tiles_x {
                let t = ty * self.tiles_x + tx;
                let skip = self.skippable(tx, ty);
                self.skip[t] = skip;
                if !skip {
                    continue;
                }
                let (x0, x1) = Self::extent(tx, TILE_W, self.nx);
                let (y0, y1) = Self::extent(ty, TILE_H, self.ny);
                self.skipped_cells += (x1 - x0) * (y1 - y0);
                if !self.was_skipped[t] {
                    let mut h_max = R::ZERO;
                    for j in y0..y1 {
                        let row = layout.idx(0, j);
                        h_max = h[row + x0..row + x1].iter().fold(h_max, |m, x| m.max(*x));
                    }
                    // Exactly the sweep's max of |u| + c over the tile: u = 0, and √(g h)
                    // rounds monotonically in h.
                    let c = (g_normal * h_max).sqrt().f64();
                    self.cached_maxima[t] = [c, c, h_max.f64()];
                }
            }
        }
        self.skipped_cell_steps += self.skipped_cells as u64;
        self.build_chunks();
        self.whole_grid = self.skipped_cells == 0;
    }

    /// The chunks of this step.
    pub fn chunks(&self) -> &Chunks {
        &self.chunks
    }

    /// [max |u| + c, max |v| + c, max h] over this step's skipped tiles.
    pub fn skipped_maxima(&self) -> [f64; 3] {
        let mut m = [0.0f64; 3];
        if self.skipped_cells == 0 {
            return m;
        }
        for (_, c) in self
            .skip
            .iter()
            .zip(&self.cached_maxima)
            .filter(|(s, _)| **s)
        {
            for k in 0..3 {
                m[k] = m[k].max(c[k]);
            }
        }
        m
    }

    /// The team members that sweep this grid's chunks.
    pub fn set_members(&mut self, members: usize) {
        self.members = members.max(1);
    }

    /// Chunks over the tiles not skipped: runs of tiles along x, merged down the rows while
    /// the run keeps its columns, each cut into pieces of about `chunk_cells` cells, or, with
    /// tiles skipped and several members, of at most 1/(2 × members) of the cells swept: the
    /// runs left between static tiles are of any size, and one piece per member of half the
    /// grid each left a member idle while the other swept the large run. With nothing
    /// skipped this is the whole-grid cut into chunks of `chunk_rows` rows.
    fn build_chunks(&mut self) {
        let piece_cells = if self.skipped_cells > 0 && self.members > 1 {
            let swept = self.nx * self.ny - self.skipped_cells;
            let share = swept.div_ceil(2 * self.members).max(MIN_PIECE_CELLS);
            self.chunk_cells.min(share)
        } else {
            self.chunk_cells
        };
        let chunks = &mut self.chunks.0;
        chunks.clear();
        self.open.clear();
        for ty in 0..self.tiles_y {
            let (y0, y1) = Self::extent(ty, TILE_H, self.ny);
            self.next_open.clear();
            let mut tx = 0;
            while tx < self.tiles_x {
                if self.skip[ty * self.tiles_x + tx] {
                    tx += 1;
                    continue;
                }
                let start = tx;
                while tx < self.tiles_x && !self.skip[ty * self.tiles_x + tx] {
                    tx += 1;
                }
                let i0 = Self::extent(start, TILE_W, self.nx).0;
                let i1 = Self::extent(tx - 1, TILE_W, self.nx).1;
                let same = self
                    .open
                    .iter()
                    .copied()
                    .find(|&k| chunks[k].i0 == i0 && chunks[k].i1 == i1);
                let k = match same {
                    Some(k) => {
                        chunks[k].rows += y1 - y0;
                        k
                    }
                    None => {
                        chunks.push(Chunk {
                            j0: y0,
                            rows: y1 - y0,
                            i0,
                            i1,
                        });
                        chunks.len() - 1
                    }
                };
                self.next_open.push(k);
            }
            std::mem::swap(&mut self.open, &mut self.next_open);
        }
        // Cut the merged runs into pieces of about `chunk_cells` cells.
        let runs = chunks.len();
        for k in 0..runs {
            let run = chunks[k];
            let pieces = (run.rows * (run.i1 - run.i0)).div_ceil(piece_cells).max(1);
            let rows = run.rows.div_ceil(pieces);
            chunks[k].rows = rows.min(run.rows);
            let mut j = run.j0 + rows;
            while j < run.j0 + run.rows {
                let take = rows.min(run.j0 + run.rows - j);
                chunks.push(Chunk {
                    j0: j,
                    rows: take,
                    ..run
                });
                j += take;
            }
        }
        debug_assert!(self.chunks.disjoint(), "the chunks of a plan overlap");
    }
}

#[cfg(test)]
mod tests;
