//! Where the obstacles fall on the grid, row by row (scanlines): which cell centres each one
//! covers, as the solver's `Obstacle::contains` decides them, in O(rows × vertices + cells)
//! instead of the O(cells × vertices) of testing every cell. Validation uses it to refuse
//! obstacles the solver would not see, or that leave nothing to simulate.

use crate::solver::geometry::{Grid, Obstacle};

/// The x-intervals of row centre `y` inside `o` (m), and whether their left end belongs to
/// them: a polygon's ray cast counts a point on its left crossing as inside, a rectangle's
/// bounds are strict. A circle's ends come from a square root and are settled cell by cell.
fn intervals(o: &Obstacle, y: f64) -> (Vec<(f64, f64)>, bool) {
    match o {
        Obstacle::Rectangle {
            front_x_m,
            center_y_m,
            length_m,
            width_m,
        } => {
            let inside = (y - center_y_m).abs() < 0.5 * width_m;
            (
                inside
                    .then_some((*front_x_m, front_x_m + length_m))
                    .into_iter()
                    .collect(),
                false,
            )
        }
        Obstacle::Circle {
            center_x_m,
            center_y_m,
            radius_m,
        } => {
            let half = radius_m * radius_m - (y - center_y_m).powi(2);
            let span = (half > 0.0).then(|| (center_x_m - half.sqrt(), center_x_m + half.sqrt()));
            (span.into_iter().collect(), false)
        }
        Obstacle::Polygon { vertices_m: v } => {
            // Even–odd crossings, computed as the ray cast of `contains` computes them.
            let n = v.len();
            let mut xs: Vec<f64> = (0..n)
                .filter_map(|i| {
                    let (a, b) = (v[i], v[(i + n - 1) % n]);
                    ((a[1] > y) != (b[1] > y))
                        .then(|| (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0])
                })
                .collect();
            xs.sort_by(f64::total_cmp);
            (xs.chunks_exact(2).map(|c| (c[0], c[1])).collect(), true)
        }
    }
}

/// The first column whose centre is past `a` (at or past it when `closed`).
fn first_from(grid: &Grid, a: f64, closed: bool) -> usize {
    let n = grid.cells_x;
    let past = |i: usize| {
        let x = grid.x_center(i);
        x > a || (closed && x == a)
    };
    let mut i = (a / grid.dx - 0.5).ceil().clamp(0.0, n as f64) as usize;
    while i > 0 && past(i - 1) {
        i -= 1;
    }
    while i < n && !past(i) {
        i += 1;
    }
    i
}

/// The columns `i0..i1` of row `y` whose centres lie inside `o` on the interval `(a, b)`.
fn columns(grid: &Grid, o: &Obstacle, y: f64, (a, b): (f64, f64), closed: bool) -> (usize, usize) {
    let (mut i0, mut i1) = (first_from(grid, a, closed), first_from(grid, b, true));
    if let Obstacle::Circle { .. } = o {
        let inside = |i: usize| o.contains(grid.x_center(i), y);
        while i0 > 0 && inside(i0 - 1) {
            i0 -= 1;
        }
        while i0 < i1 && !inside(i0) {
            i0 += 1;
        }
        while i1 < grid.cells_x && inside(i1) {
            i1 += 1;
        }
        while i1 > i0 && !inside(i1 - 1) {
            i1 -= 1;
        }
    }
    (i0, i1.max(i0))
}

/// What the obstacles cover on the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Coverage {
    /// Cell centres inside each obstacle.
    pub cells: Vec<usize>,
    /// Cells of the inflow column (i = 0) inside each obstacle.
    pub inflow_cells: Vec<usize>,
    /// The first column all of whose cells are solid (the chute is blocked), if any.
    pub blocked_column: Option<usize>,
}

/// The cells of row `j` inside each obstacle: `(k, i0, i1)`, obstacle `k` covering the
/// columns `i0..i1` (never empty), in obstacle order.
pub fn row_spans(grid: &Grid, obstacles: &[&Obstacle], j: usize) -> Vec<(usize, usize, usize)> {
    let y = grid.y_center(j);
    let mut out = Vec::new();
    for (k, o) in obstacles.iter().enumerate() {
        let (spans, closed) = intervals(o, y);
        for span in spans {
            let (i0, i1) = columns(grid, o, y, span, closed);
            if i1 > i0 {
                out.push((k, i0, i1));
            }
        }
    }
    out
}

/// Rasterises the obstacles on the grid.
pub fn coverage(grid: &Grid, obstacles: &[&Obstacle]) -> Coverage {
    let mut cells = vec![0; obstacles.len()];
    let mut inflow_cells = vec![0; obstacles.len()];
    let mut solid_rows = vec![0usize; grid.cells_x];
    let mut row = vec![false; grid.cells_x];
    for j in 0..grid.cells_y {
        row.fill(false);
        for (k, i0, i1) in row_spans(grid, obstacles, j) {
            cells[k] += i1 - i0;
            inflow_cells[k] += usize::from(i0 == 0);
            row[i0..i1].fill(true);
        }
        for (count, solid) in solid_rows.iter_mut().zip(&row) {
            *count += usize::from(*solid);
        }
    }
    Coverage {
        cells,
        inflow_cells,
        blocked_column: solid_rows.iter().position(|n| *n == grid.cells_y),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Grid {
        Grid {
            cells_x: 60,
            cells_y: 20,
            dx: 0.01,
            dy: 0.01,
            width_m: 0.2,
        }
    }

    #[test]
    fn agrees_with_the_solver_mask() {
        let g = grid();
        let obstacles = [
            Obstacle::Rectangle {
                front_x_m: 0.2,
                center_y_m: 0.01,
                length_m: 0.033,
                width_m: 0.081,
            },
            Obstacle::Circle {
                center_x_m: 0.4,
                center_y_m: -0.03,
                radius_m: 0.047,
            },
            Obstacle::Polygon {
                vertices_m: vec![[0.45, 0.0], [0.58, 0.09], [0.55, -0.07], [0.5, 0.02]],
            },
        ];
        for o in &obstacles {
            let expected = g
                .solid_mask(std::slice::from_ref(o))
                .iter()
                .filter(|s| **s)
                .count();
            assert_eq!(coverage(&g, &[o]).cells, [expected], "{o:?}");
        }
    }

    #[test]
    fn finds_blocked_columns_and_the_inflow() {
        let g = grid();
        let wall = Obstacle::Rectangle {
            front_x_m: 0.3,
            center_y_m: 0.0,
            length_m: 0.02,
            width_m: 0.2,
        };
        assert_eq!(coverage(&g, &[&wall]).blocked_column, Some(30));
        let huge = Obstacle::Circle {
            center_x_m: 0.3,
            center_y_m: 0.0,
            radius_m: 1e308,
        };
        let c = coverage(&g, &[&huge]);
        assert_eq!(
            (c.cells[0], c.inflow_cells[0], c.blocked_column),
            (1200, 20, Some(0))
        );
    }
}
