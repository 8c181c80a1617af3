//! The patch set of the `"obstacles"` refinement: around each obstacle, the region the
//! theory says the flow is decided in — the dead zone and bow shock upstream (length
//! (7.23), at least the obstacle's width), the vacuum downstream (length (8.8)), and the
//! dead zone's spread to the sides — plus a margin, snapped to base cells, kept
//! [`MARGIN`](super::MARGIN) cells inside the grid and merged where two come close. Pure:
//! the planning layer passes in the theory's lengths.

use serde::{Deserialize, Serialize};

use super::{CellRect, MARGIN, RATIO};
use crate::solver::geometry::{Grid, Obstacle};

/// Settings of the `"obstacles"` refinement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RefinementSettings {
    /// The margin around the theory's region, in obstacle widths (of each obstacle's
    /// bounding box across the slope).
    pub margin_obstacle_widths: f64,
}

impl Default for RefinementSettings {
    fn default() -> Self {
        RefinementSettings {
            margin_obstacle_widths: 0.5,
        }
    }
}

/// The theory's lengths (m) that size a patch: upstream of the obstacle (dead zone (7.23)
/// and shock standoff), downstream (vacuum (8.8)); `None` where the theory gives none.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TheoryLengths {
    pub dead_zone_m: Option<f64>,
    pub vacuum_m: Option<f64>,
    pub shock_standoff_m: Option<f64>,
}

/// Patches around `obstacles` on `grid` for `settings`.
pub fn patches_around(
    grid: &Grid,
    obstacles: &[Obstacle],
    lengths: TheoryLengths,
    settings: &RefinementSettings,
) -> Vec<CellRect> {
    let (nx, ny) = (grid.cells_x, grid.cells_y);
    if nx < 2 * MARGIN + 4 || ny < 2 * MARGIN + 4 {
        return Vec::new();
    }
    let mut rects: Vec<CellRect> = obstacles
        .iter()
        .map(|o| {
            let (x0, x1, y0, y1) = o.bounds();
            let w = (y1 - y0).max(x1 - x0);
            let margin = settings.margin_obstacle_widths * w;
            let up = lengths
                .dead_zone_m
                .unwrap_or(0.0)
                .max(lengths.shock_standoff_m.unwrap_or(0.0))
                .max(w);
            let down = lengths.vacuum_m.unwrap_or(2.0 * w).max(w);
            let side = up;
            let cell = |x: f64, d: f64, n: usize, up: bool| {
                let c = if up { (x / d).ceil() } else { (x / d).floor() };
                (c.max(0.0) as usize).clamp(MARGIN, n - MARGIN)
            };
            let y_of = |y: f64| y + 0.5 * grid.width_m;
            CellRect {
                i0: cell(x0 - up - margin, grid.dx, nx, false),
                i1: cell(x1 + down + margin, grid.dx, nx, true),
                j0: cell(y_of(y0 - side - margin), grid.dy, ny, false),
                j1: cell(y_of(y1 + side + margin), grid.dy, ny, true),
            }
        })
        .filter(|r| r.i1 >= r.i0 + 4 && r.j1 >= r.j0 + 4)
        .collect();
    // Merge patches that come within the nesting margin of each other (widened first, so
    // that a widened patch merges too).
    loop {
        for r in &mut rects {
            widen_to_cheap_rows(r, nx);
        }
        let pair = (0..rects.len())
            .flat_map(|a| (a + 1..rects.len()).map(move |b| (a, b)))
            .find(|&(a, b)| !rects[a].apart(&rects[b], MARGIN));
        let Some((a, b)) = pair else {
            break;
        };
        let r = rects.swap_remove(b);
        let m = &mut rects[a];
        *m = CellRect {
            i0: m.i0.min(r.i0),
            j0: m.j0.min(r.j0),
            i1: m.i1.max(r.i1),
            j1: m.j1.max(r.j1),
        };
    }
    rects
}

/// The sweep's loops over a row run 16 lanes at a time and finish with 1 to 16 cells one by
/// one (a row of a whole number of vectors still ends with 16 scalar cells): a fine row of
/// 16 k + 2 cells is the cheapest even one. One thread, `chuteflow bench --cells-y 192
/// --threads 1 --flux central_upwind_contact`: 282 cells 12.1 ns per cell-step, 287 13.0,
/// 288 10.6, 289 9.6, 290 9.9.
const LANES: usize = 16;

/// Widens `r` along x so that its fine rows are [`LANES`] k + 2 cells (its base columns 8 k +
/// 1): upstream first, into the inflow the patch's upstream margin already holds, then
/// downstream, keeping `MARGIN` from the grid's ends, where the grid has room.
fn widen_to_cheap_rows(r: &mut CellRect, nx: usize) {
    let lanes = LANES / RATIO;
    let want = (r.size().0.max(1) - 1).next_multiple_of(lanes) + 1;
    if want + 2 * MARGIN > nx {
        return;
    }
    r.i0 = r.i1.saturating_sub(want).max(MARGIN);
    r.i1 = r.i0 + want;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Columns `i0 .. i1` of a patch after widening on a grid of `nx` columns.
    fn widened(i0: usize, i1: usize, nx: usize) -> (usize, usize) {
        let (j0, j1) = (5, 20);
        let mut r = CellRect { i0, j0, i1, j1 };
        widen_to_cheap_rows(&mut r, nx);
        assert_eq!((r.j0, r.j1), (j0, j1));
        (r.i0, r.i1)
    }

    #[test]
    fn widening_keeps_the_region_and_the_margin() {
        // 13 columns: 17 (fine rows of 34 = 2 × 16 + 2), grown upstream.
        assert_eq!(widened(10, 23, 100), (6, 23));
        // At the grid's start: downstream too, keeping MARGIN.
        assert_eq!(widened(4, 17, 100), (3, 20));
        // 2 columns: 9.
        assert_eq!(widened(10, 12, 100), (3, 12));
        // Already 8 k + 1, or no room: unchanged.
        assert_eq!(widened(10, 27, 100), (10, 27));
        assert_eq!(widened(3, 11, 14), (3, 11));
    }
}
