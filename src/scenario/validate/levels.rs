//! Checks of `numerics.convergence_levels`: the number of grids (1, 2 or 3) and that the
//! coarsest grid is still a valid grid for this scenario.
//!
//! The coarse grids have `cells_x / 2^k` × `cells_y / 2^k` cells (k = 1, 2). Exact division
//! is required, so that every coarse cell is the union of 2 × 2 (4 × 4) fine cells: the
//! cell faces nest, the refinement ratio is exactly 2 in both directions, and Richardson
//! extrapolation's assumption of a systematic refinement holds. The coarsest grid must have
//! at least [`MIN_CELLS_PER_AXIS`] cells along each axis (the solver's minimum), and the
//! obstacles must be visible and leave the chute open on it, as on the fine grid.

use super::{Checker, Obstacle};
use crate::scenario::Scenario;

/// Fewest grids: the scenario's own only.
pub const MIN_LEVELS: u32 = 1;
/// Most grids: the scenario's own and two coarser ones (what an observed order needs).
pub const MAX_LEVELS: u32 = 3;
/// Fewest cells along an axis on any grid (the solver refuses smaller grids).
pub const MIN_CELLS_PER_AXIS: usize = 4;

const POINTER: &str = "/numerics/convergence_levels";

impl Checker {
    /// `numerics.convergence_levels` and, when the domain and obstacles are otherwise valid,
    /// the coarsest grid it asks for.
    pub(super) fn convergence_levels(&mut self, s: &Scenario, obstacles: &[(usize, Obstacle)]) {
        let levels = s.numerics.convergence_levels;
        let in_range = self.require((MIN_LEVELS..=MAX_LEVELS).contains(&levels), POINTER, || {
            format!(
                "must be 1 (this grid only), 2 (also a grid coarser by 2) or 3 (also grids \
                     coarser by 2 and 4; gives an observed order of convergence) (got {levels})"
            )
        });
        if !in_range || levels == 1 || !self.applies(POINTER, &["domain"]) {
            return;
        }
        let factor = 1usize << (levels - 1);
        let d = &s.domain;
        let mut grid_ok = true;
        for (axis, cells) in [("cells_x", d.cells_x), ("cells_y", d.cells_y)] {
            grid_ok &= self.require(
                cells.is_multiple_of(factor) && cells / factor >= MIN_CELLS_PER_AXIS,
                &format!("/domain/{axis}"),
                || {
                    format!(
                        "must be a multiple of {factor} and at least {} for numerics.convergence_levels = {levels}: \
                         the coarsest grid has {axis} / {factor} cells, whose faces must nest in the fine grid's \
                         and which must number at least {MIN_CELLS_PER_AXIS} (got {cells})",
                        factor * MIN_CELLS_PER_AXIS
                    )
                },
            );
        }
        if grid_ok && !self.failed("obstacles") {
            self.obstacles_on_coarsest(s, obstacles, levels);
        }
    }

    /// The obstacle checks on the coarsest grid; each problem keeps its pointer and says
    /// that it is the coarse grid's.
    fn obstacles_on_coarsest(
        &mut self,
        s: &Scenario,
        obstacles: &[(usize, Obstacle)],
        levels: u32,
    ) {
        let coarse = s.coarsened(levels - 1);
        let mut on_coarse = Checker {
            errors: Vec::new(),
            broken: self.broken.clone(),
        };
        on_coarse.obstacles_on_grid(&coarse, obstacles);
        let (nx, ny) = (coarse.domain.cells_x, coarse.domain.cells_y);
        for e in on_coarse.errors {
            self.push(
                e.pointer,
                format!(
                    "on the coarsest grid of numerics.convergence_levels = {levels} ({nx} × {ny} cells): {}",
                    e.reason
                ),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::super::parse_scenario;
    use super::super::tests::errors;

    /// The small grid of the API tests, 48 × 16 cells, with `levels` and `cells`.
    fn scenario(levels: serde_json::Value, cells: [usize; 2]) -> serde_json::Value {
        json!({
            "domain": { "length_m": 0.6, "width_m": 0.2, "cells_x": cells[0], "cells_y": cells[1] },
            "obstacles": [{ "type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08 }],
            "numerics": { "convergence_levels": levels }
        })
    }

    #[test]
    fn one_to_three_levels_on_a_nesting_grid_are_valid() {
        for levels in 1..=3 {
            let s = parse_scenario(&scenario(json!(levels), [48, 16])).unwrap();
            assert_eq!(s.numerics.convergence_levels, levels);
        }
        // Absent: 1 (scenarios stored before the field keep their meaning).
        let s = parse_scenario(&json!({})).unwrap();
        assert_eq!(s.numerics.convergence_levels, 1);
    }

    #[test]
    fn other_level_counts_are_refused_with_the_pointer() {
        for bad in [json!(0), json!(4), json!(-1), json!(2.5), json!("3")] {
            let e = errors(scenario(bad.clone(), [48, 16]));
            assert_eq!(e.len(), 1, "{bad}: {e:?}");
            assert_eq!(e[0].pointer, "/numerics/convergence_levels", "{bad}: {e:?}");
        }
        let e = errors(scenario(json!(4), [48, 16]));
        assert!(e[0].reason.contains("must be 1"), "{e:?}");
    }

    #[test]
    fn the_coarsest_grid_must_nest_and_be_large_enough() {
        // 50 is even but not a multiple of 4; 12 / 4 = 3 cells is below the minimum.
        let e = errors(scenario(json!(3), [50, 12]));
        let pointers: Vec<&str> = e.iter().map(|e| e.pointer.as_str()).collect();
        assert_eq!(pointers, ["/domain/cells_x", "/domain/cells_y"], "{e:?}");
        assert!(e[0].reason.contains("multiple of 4"), "{e:?}");
        assert!(e[1].reason.contains("at least 16"), "{e:?}");
        // Two levels need only even counts of at least 8.
        parse_scenario(&scenario(json!(2), [50, 8])).unwrap();
        let e = errors(scenario(json!(2), [49, 8]));
        assert_eq!(e[0].pointer, "/domain/cells_x", "{e:?}");
    }

    #[test]
    fn obstacles_must_be_seen_on_the_coarsest_grid() {
        // A 1 cm circle covers cell centres at 12.5 mm cells but none at 50 mm.
        let mut s = scenario(json!(3), [48, 16]);
        s["obstacles"] =
            json!([{ "type": "circle", "center_x_m": 0.3, "center_y_m": 0.0, "radius_m": 0.01 }]);
        parse_scenario(&{
            let mut one = s.clone();
            one["numerics"]["convergence_levels"] = json!(1);
            one
        })
        .unwrap();
        let e = errors(s);
        assert_eq!(e.len(), 1, "{e:?}");
        assert_eq!(e[0].pointer, "/obstacles/0");
        assert!(e[0].reason.starts_with("on the coarsest grid"), "{e:?}");
        assert!(e[0].reason.contains("12 × 4 cells"), "{e:?}");
    }
}
