//! The obstacles' checks: each shape's numbers and its placement in the domain, then all of
//! them on the grid (every one seen by a cell centre, the inflow column open, a path of fluid
//! cells from the inflow to the outflow).

use super::{Checker, MAX_POLYGON_VERTICES, MAX_TOTAL_VERTICES, connectivity, polygon, raster};
use crate::scenario::Scenario;
use crate::solver::geometry::{Grid, Obstacle};

impl Checker {
    pub(super) fn obstacle(&mut self, s: &Scenario, i: usize, o: &Obstacle) {
        let base = format!("/obstacles/{i}");
        let p = |f: &str| format!("{base}/{f}");
        let domain_ok = self.applies(&base, &["domain"]);
        let (l, w) = (s.domain.length_m, s.domain.width_m);
        let in_x = |x: f64| (0.0..=l).contains(&x);
        let in_y = |y: f64| (-0.5 * w..=0.5 * w).contains(&y);
        match o {
            Obstacle::Rectangle {
                front_x_m,
                center_y_m,
                length_m,
                width_m,
            } => {
                let fx = self.number(&p("front_x_m"), *front_x_m, "(m)", true);
                let cy = self.number(&p("center_y_m"), *center_y_m, "(m)", true);
                let ln = self.number(&p("length_m"), *length_m, "> 0 (m)", *length_m > 0.0);
                let wd = self.number(&p("width_m"), *width_m, "> 0 (m)", *width_m > 0.0);
                if domain_ok && fx && ln {
                    self.require(in_x(*front_x_m) && in_x(front_x_m + length_m), &p("front_x_m"), || {
                        format!("the block must lie inside the domain: 0 <= front_x_m and front_x_m + length_m <= {l} m (got {front_x_m} .. {})", front_x_m + length_m)
                    });
                }
                if domain_ok && cy && wd {
                    let (lo, hi) = (center_y_m - 0.5 * width_m, center_y_m + 0.5 * width_m);
                    self.require(in_y(lo) && in_y(hi), &p("center_y_m"), || {
                        format!("the block must lie inside the domain: y from {lo} to {hi} m must be within [{}, {}] m", -0.5 * w, 0.5 * w)
                    });
                }
            }
            Obstacle::Circle {
                center_x_m,
                center_y_m,
                radius_m,
            } => {
                let cx = self.number(&p("center_x_m"), *center_x_m, "(m)", true);
                let cy = self.number(&p("center_y_m"), *center_y_m, "(m)", true);
                self.number(&p("radius_m"), *radius_m, "> 0 (m)", *radius_m > 0.0);
                if domain_ok && cx {
                    self.require(in_x(*center_x_m), &p("center_x_m"), || format!("the centre must lie inside the domain, in [0, {l}] m (got {center_x_m})"));
                }
                if domain_ok && cy {
                    self.require(in_y(*center_y_m), &p("center_y_m"), || {
                        format!("the centre must lie inside the domain, in [{}, {}] m (got {center_y_m})", -0.5 * w, 0.5 * w)
                    });
                }
            }
            Obstacle::Polygon { vertices_m } => {
                self.polygon(&p("vertices_m"), vertices_m, domain_ok.then_some((l, w)))
            }
        }
    }

    fn polygon(&mut self, ptr: &str, v: &[[f64; 2]], domain: Option<(f64, f64)>) {
        let n = v.len();
        if !self.require(n >= 3, ptr, || {
            format!("a polygon needs at least 3 vertices (got {n})")
        }) || !self.require(n <= MAX_POLYGON_VERTICES, ptr, || {
            format!("a polygon may have at most {MAX_POLYGON_VERTICES} vertices (got {n})")
        }) {
            return;
        }
        let before = self.errors.len();
        for (k, q) in v.iter().enumerate() {
            if !(q[0].is_finite() && q[1].is_finite()) {
                self.push(
                    format!("{ptr}/{k}"),
                    format!(
                        "vertex coordinates must be finite numbers (got [{}, {}])",
                        q[0], q[1]
                    ),
                );
            } else if let Some((l, w)) = domain
                && !((0.0..=l).contains(&q[0]) && (-0.5 * w..=0.5 * w).contains(&q[1]))
            {
                self.push(
                    format!("{ptr}/{k}"),
                    format!(
                        "vertex [{}, {}] lies outside the domain [0, {l}] × [{}, {}] m",
                        q[0],
                        q[1],
                        -0.5 * w,
                        0.5 * w
                    ),
                );
            }
        }
        if self.errors.len() > before {
            return;
        }
        if let Some(reason) = polygon::defect(v) {
            self.push(ptr, reason);
        }
    }

    /// On the grid (scanlines, so no obstacle is too large to check): every obstacle must
    /// contain a cell centre, else the solver never sees it; none may cover the inflow
    /// column, and together they must leave a path of fluid cells from the inflow to the
    /// outflow ([`connectivity`]), else the flow cannot enter or pass and the run shows
    /// nothing. Checked once every obstacle is valid.
    pub(super) fn obstacles_on_grid(&mut self, s: &Scenario, obstacles: &[(usize, Obstacle)]) {
        let vertices: usize = obstacles
            .iter()
            .map(|(_, o)| match o {
                Obstacle::Polygon { vertices_m } => vertices_m.len(),
                _ => 0,
            })
            .sum();
        if !self.require(vertices <= MAX_TOTAL_VERTICES, "/obstacles", || {
            format!(
                "the polygons have {vertices} vertices together, more than {MAX_TOTAL_VERTICES}"
            )
        }) || !self.applies("/obstacles", &["domain"])
        {
            return;
        }
        let own = |i: usize, p: &str| {
            let base = format!("/obstacles/{i}");
            p == base || p.starts_with(&format!("{base}/"))
        };
        let obstacles: Vec<&(usize, Obstacle)> = obstacles
            .iter()
            .filter(|(i, _)| !self.errors.iter().any(|e| own(*i, &e.pointer)))
            .collect();
        let all_valid = !self.failed("obstacles");
        let d = &s.domain;
        let (dx, dy) = d.cell_size_m();
        let grid = Grid {
            cells_x: d.cells_x,
            cells_y: d.cells_y,
            dx,
            dy,
            width_m: d.width_m,
        };
        let shapes: Vec<&Obstacle> = obstacles.iter().map(|(_, o)| o).collect();
        let cover = raster::coverage(&grid, &shapes);
        for (k, (i, _)) in obstacles.iter().enumerate() {
            let ptr = format!("/obstacles/{i}");
            self.require(cover.cells[k] > 0, &ptr, || {
                format!(
                    "covers no cell centre at this resolution (dx = {:.4e} m, dy = {:.4e} m), so the solver would not see it: enlarge it or refine the grid",
                    grid.dx, grid.dy
                )
            });
            self.require(cover.inflow_cells[k] == 0, &ptr, || {
                format!(
                    "covers {} cell(s) of the inflow boundary (the first column, x < {:.4e} m): the inflow must enter through open cells",
                    cover.inflow_cells[k], grid.dx
                )
            });
        }
        if all_valid {
            let ids: Vec<usize> = obstacles.iter().map(|(i, _)| *i).collect();
            let periodic = s.periodic_sides();
            for e in connectivity::refusals(&grid, &shapes, &ids, d.length_m, periodic) {
                self.push(e.pointer, e.reason);
            }
        }
    }
}
