//! Do the obstacles close the chute? (issue 31.4) Decided by connectivity on the solver's
//! grid: is there a path of fluid cells, from face to face (the fluxes' neighbours, so
//! not corner to corner), from the inflow column to the outflow column around every obstacle
//! together? With periodic sides a path may leave the last row and come back in the first.
//!
//! Looking at one column at a time missed walls that are not straight across: a diagonal
//! band between side walls, a V of two posts. The grid is taken row by row as runs of fluid
//! cells (from the scanlines of [`super::raster`]), runs that share a column in neighbouring
//! rows joined in a union–find: O(rows × obstacles' spans) time and memory, not O(cells).
//!
//! When the chute is closed, the obstacles that close it are those that border both the
//! fluid reached from the inflow and the fluid that reaches the outflow.

use super::FieldError;
use super::raster::row_spans;
use crate::solver::geometry::{Grid, Obstacle};

/// Union–find over the fluid runs.
struct Sets(Vec<u32>);

impl Sets {
    fn root(&mut self, mut a: u32) -> u32 {
        while self.0[a as usize] != a {
            let up = self.0[self.0[a as usize] as usize];
            self.0[a as usize] = up;
            a = up;
        }
        a
    }

    fn join(&mut self, a: u32, b: u32) {
        let (a, b) = (self.root(a), self.root(b));
        if a != b {
            self.0[a.max(b) as usize] = a.min(b);
        }
    }
}

/// Fluid runs of each row: `(first, end)` columns, and the id of each row's first run.
struct Runs {
    runs: Vec<(u32, u32)>,
    row_start: Vec<usize>,
}

impl Runs {
    fn row(&self, j: usize) -> std::ops::Range<usize> {
        self.row_start[j]..self.row_start[j + 1]
    }

    /// Ids of the runs of row `j` that share a column with `a..b`.
    fn overlapping(&self, j: usize, (a, b): (u32, u32)) -> impl Iterator<Item = usize> + '_ {
        let row = self.row(j);
        let runs = &self.runs[row.clone()];
        let first = runs.partition_point(|r| r.1 <= a);
        (row.start + first..row.end).take_while(move |&id| self.runs[id].0 < b)
    }
}

/// The obstacles (indices into `obstacles`) that close the chute, or `None` if fluid can
/// pass from the inflow column to the outflow column. A grid whose inflow column is all
/// solid is not judged here (the inflow check refuses it).
pub fn closing_obstacles(
    grid: &Grid,
    obstacles: &[&Obstacle],
    periodic_sides: bool,
) -> Option<Vec<usize>> {
    let (nx, ny) = (grid.cells_x as u32, grid.cells_y);
    let mut spans = Vec::with_capacity(ny);
    let mut runs = Runs {
        runs: Vec::new(),
        row_start: vec![0],
    };
    for j in 0..ny {
        let row = row_spans(grid, obstacles, j);
        let mut solid: Vec<(u32, u32)> = row.iter().map(|s| (s.1 as u32, s.2 as u32)).collect();
        solid.sort_unstable();
        let mut at = 0;
        for (a, b) in solid {
            if a > at {
                runs.runs.push((at, a));
            }
            at = at.max(b);
        }
        if at < nx {
            runs.runs.push((at, nx));
        }
        runs.row_start.push(runs.runs.len());
        spans.push(row);
    }
    let mut sets = Sets((0..runs.runs.len() as u32).collect());
    let neighbours = |j: usize| -> Option<usize> {
        match (j + 1 < ny, periodic_sides && ny > 1) {
            (true, _) => Some(j + 1),
            (false, true) => Some(0),
            (false, false) => None,
        }
    };
    for j in 0..ny {
        let Some(up) = neighbours(j) else { continue };
        for id in runs.row(j) {
            for other in runs.overlapping(up, runs.runs[id]) {
                sets.join(id as u32, other as u32);
            }
        }
    }
    let mut inflow: Vec<u32> = Vec::new();
    let mut outflow: Vec<u32> = Vec::new();
    for id in 0..runs.runs.len() {
        let (a, b) = runs.runs[id];
        let root = sets.root(id as u32);
        if a == 0 {
            inflow.push(root);
        }
        if b == nx {
            outflow.push(root);
        }
    }
    if inflow.is_empty() || inflow.iter().any(|r| outflow.contains(r)) {
        return None;
    }
    // The obstacles bordering both sides of the closure.
    let (mut near, mut far) = (vec![false; obstacles.len()], vec![false; obstacles.len()]);
    let below = |j: usize| match (j > 0, periodic_sides && ny > 1) {
        (true, _) => Some(j - 1),
        (false, true) => Some(ny - 1),
        (false, false) => None,
    };
    for (j, row) in spans.iter().enumerate() {
        for &(k, i0, i1) in row {
            let (i0, i1) = (i0 as u32, i1 as u32);
            let mut touching: Vec<usize> = runs
                .row(j)
                .filter(|&id| runs.runs[id].1 == i0 || runs.runs[id].0 == i1)
                .collect();
            for other in [below(j), neighbours(j)].into_iter().flatten() {
                touching.extend(runs.overlapping(other, (i0, i1)));
            }
            for id in touching {
                let root = sets.root(id as u32);
                near[k] |= inflow.contains(&root);
                far[k] |= outflow.contains(&root);
            }
        }
    }
    let both: Vec<usize> = (0..obstacles.len())
        .filter(|&k| near[k] && far[k])
        .collect();
    Some(if both.is_empty() {
        (0..obstacles.len()).filter(|&k| near[k]).collect()
    } else {
        both
    })
}

/// The refusals of obstacles that close the chute: one per closing obstacle, at its pointer
/// (`ids` are the obstacles' indices in the scenario), naming the others with it.
pub fn refusals(
    grid: &Grid,
    obstacles: &[&Obstacle],
    ids: &[usize],
    length_m: f64,
    periodic_sides: bool,
) -> Vec<FieldError> {
    let Some(closing) = closing_obstacles(grid, obstacles, periodic_sides) else {
        return Vec::new();
    };
    let sides = match periodic_sides {
        true => "the sides are periodic: a path may leave one side and come back at the other",
        false => "the sides are walls",
    };
    closing
        .iter()
        .map(|k| {
            let others: Vec<String> = closing
                .iter()
                .filter(|o| *o != k)
                .map(|o| format!("/obstacles/{}", ids[*o]))
                .collect();
            let with = match others.len() {
                0 => String::new(),
                _ => format!(" together with {}", others.join(", ")),
            };
            FieldError::new(
                format!("/obstacles/{}", ids[*k]),
                format!(
                    "closes the chute{with}: no path of fluid cells leads from the inflow (x = 0) to the outflow (x = {length_m} m) around the obstacles ({sides}), so nothing could flow past them"
                ),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid: 100 × 40 cells over 0.6 × 0.2 m.
    fn grid() -> Grid {
        Grid {
            cells_x: 100,
            cells_y: 40,
            dx: 0.006,
            dy: 0.005,
            width_m: 0.2,
        }
    }

    fn polygon(v: &[[f64; 2]]) -> Obstacle {
        Obstacle::Polygon {
            vertices_m: v.to_vec(),
        }
    }

    /// A slanted bar from `a` to `b`, `t` m thick in x.
    fn bar(a: [f64; 2], b: [f64; 2], t: f64) -> Obstacle {
        polygon(&[a, [a[0] + t, a[1]], [b[0] + t, b[1]], b])
    }

    fn closing(obstacles: &[Obstacle], periodic: bool) -> Option<Vec<usize>> {
        let refs: Vec<&Obstacle> = obstacles.iter().collect();
        closing_obstacles(&grid(), &refs, periodic)
    }

    #[test]
    fn a_diagonal_band_closes_between_walls_but_not_with_periodic_sides() {
        let band = [bar([0.2, -0.1], [0.4, 0.1], 0.06)];
        assert_eq!(closing(&band, false), Some(vec![0]));
        // Periodic: the band's top end (x 0.40–0.46) and bottom end (0.20–0.26) do not
        // meet across the seam, so fluid passes between 0.26 and 0.40 there.
        assert_eq!(closing(&band, true), None);
        // A band whose ends overlap across the seam closes the periodic chute too.
        let steep = [bar([0.2, -0.1], [0.25, 0.1], 0.06)];
        assert_eq!(closing(&steep, true), Some(vec![0]));
    }

    #[test]
    fn a_v_of_two_posts_closes_and_a_gap_opens_it() {
        let v = [
            bar([0.3, 0.0], [0.4, 0.1], 0.02),
            bar([0.3, 0.0], [0.4, -0.1], 0.02),
        ];
        assert_eq!(closing(&v, true), Some(vec![0, 1]));
        assert_eq!(closing(&v, false), Some(vec![0, 1]));
        let gap = [
            bar([0.3, 0.01], [0.4, 0.1], 0.02),
            bar([0.3, -0.01], [0.4, -0.1], 0.02),
        ];
        assert_eq!(closing(&gap, true), None);
        // A post upstream of the V does not close anything: only the V is named.
        let mut with_post = v.to_vec();
        with_post.insert(
            0,
            Obstacle::Circle {
                center_x_m: 0.1,
                center_y_m: 0.0,
                radius_m: 0.02,
            },
        );
        assert_eq!(closing(&with_post, true), Some(vec![1, 2]));
    }

    #[test]
    fn open_chutes_and_straight_walls() {
        let post = [Obstacle::Rectangle {
            front_x_m: 0.2,
            center_y_m: 0.0,
            length_m: 0.03,
            width_m: 0.08,
        }];
        assert_eq!(closing(&post, true), None);
        assert_eq!(closing(&[], true), None);
        let wall = [Obstacle::Rectangle {
            front_x_m: 0.3,
            center_y_m: 0.0,
            length_m: 0.02,
            width_m: 0.2,
        }];
        assert_eq!(closing(&wall, true), Some(vec![0]));
        // Two half walls offset downstream: a passage between them.
        let halves = [
            Obstacle::Rectangle {
                front_x_m: 0.2,
                center_y_m: 0.05,
                length_m: 0.02,
                width_m: 0.1,
            },
            Obstacle::Rectangle {
                front_x_m: 0.3,
                center_y_m: -0.05,
                length_m: 0.02,
                width_m: 0.1,
            },
        ];
        assert_eq!(closing(&halves, true), None);
        assert_eq!(closing(&halves, false), None);
    }
}
