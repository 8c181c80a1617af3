//! How finely a scenario's grid resolves what the theory predicts: cells along the dead-zone
//! length (7.23) and the vacuum length (8.8), beside the count with which the paper's two
//! cases came within 5 % of their 0.83 mm values (docs/validation.md, "The cell size at
//! which the 5 % holds"). A quick coarse study then says, before it runs, that its dead
//! zones will be short; `numerics.convergence_levels` measures by how much afterwards.

use serde::{Deserialize, Serialize};

use crate::scenario::Scenario;
use crate::solver::config::FluxScheme;
use crate::theory::Predictions;

/// Cells along L_deadzone (7.23) with which `central_upwind_contact` kept the dead-zone
/// length, vacuum length and stagnation thickness of both paper cases within 5 % of their
/// 0.83 mm values: the supercritical case was from 42 cells (1.67 mm), the subcritical from
/// 50 (2.5 mm); at 37 it was 7 % short.
pub const CONTACT_DEAD_ZONE_CELLS_FOR_5_PERCENT: f64 = 50.0;

/// Cells along L_deadzone (7.23) below which the `under_resolved_dead_zone` warning is
/// raised: the fewest with which one of the paper's cases came within 5 % (the supercritical
/// case with `central_upwind_contact` at 1.67 mm, 42 cells); below it neither did, with
/// either flux (docs/validation.md, "The cell size at which the 5 % holds").
pub const DEAD_ZONE_CELLS_WARNING: f64 = 42.0;

/// Cells along x_v (8.8) below which the `under_resolved_vacuum` warning is raised. At the
/// coarsest grid measured, 3.33 mm, where (8.8) spans 84 (supercritical, x_v = 0.280 m) and
/// 45 (subcritical, 0.149 m) cells, `central_upwind_contact` had both vacuum lengths within
/// 5 % of their 0.83 mm values (+0.0 %, −4.5 %); Kurganov–Tadmor needed 2.5 mm (112 and 60
/// cells: −4.5 %, −4.3 %). Fewer than 45 cells were not shown to be within 5 %.
pub const VACUUM_CELLS_WARNING: f64 = 45.0;

/// The `resolution` group of a dry run and of a result.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Resolution {
    /// Cell size along the slope, Δx (m).
    pub cell_length_m: f64,
    /// Cell size across the slope, Δy (m).
    pub cell_width_m: f64,
    /// With `numerics.refinement`, the cell size along the slope on the patches round the
    /// obstacles (Δx/2), where the dead zone and vacuum are read; absent on a uniform grid
    /// (and in results stored before refinement).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refined_cell_length_m: Option<f64>,
    /// L_deadzone (7.23) over the cell size it is read on (Δx, or Δx/2 when refined);
    /// `null` where the theory predicts no dead-zone length.
    pub dead_zone_cells: Option<f64>,
    /// x_v (8.8) over the cell size it is read on; `null` where the theory predicts no
    /// vacuum.
    pub vacuum_cells: Option<f64>,
    /// Cells along L_deadzone with which the paper's cases were within 5 % of the 0.83 mm
    /// values with this scenario's flux; `null` for `kurganov_tadmor` and `central_upwind`,
    /// which were not there yet at 74 cells (the subcritical case at 1.67 mm: −5.3 %).
    pub dead_zone_cells_for_5_percent: Option<f64>,
}

impl Resolution {
    /// From the scenario's grid and flux and its theory predictions.
    pub fn of(s: &Scenario, theory: &Predictions) -> Resolution {
        let (dx, dy) = s.domain.cell_size_m();
        // The patches are sized from these lengths (`solver::refine::patches_around`).
        let refined = (!s.refinement_patches().is_empty()).then_some(0.5 * dx);
        let read_on = refined.unwrap_or(dx);
        Resolution {
            cell_length_m: dx,
            cell_width_m: dy,
            refined_cell_length_m: refined,
            dead_zone_cells: theory.dead_zone_length_m.map(|l| l / read_on),
            vacuum_cells: theory.vacuum_length_m.map(|l| l / read_on),
            dead_zone_cells_for_5_percent: match s.numerics.flux {
                FluxScheme::CentralUpwindContact => Some(CONTACT_DEAD_ZONE_CELLS_FOR_5_PERCENT),
                FluxScheme::KurganovTadmor | FluxScheme::CentralUpwind => None,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theory::predict;

    /// The paper's supercritical case on the flux study's 3.33 mm grid: (7.23) is 7.05 cm,
    /// so 21 cells, the count docs/validation.md tabulates, uniform; refined (the default),
    /// the lengths are read on 1.67 mm cells, 42.
    #[test]
    fn counts_cells_along_the_predicted_lengths() {
        let mut s = Scenario::default();
        s.domain.cells_x = (s.domain.length_m * 300.0).round() as usize;
        s.domain.cells_y = (s.domain.width_m * 300.0).round() as usize;
        s.numerics.refinement = crate::scenario::RefinementSpec::None;
        s.numerics.flux = FluxScheme::KurganovTadmor;
        let theory = predict(&s.theory_input());
        let r = Resolution::of(&s, &theory);
        assert!((r.cell_length_m - 1.0 / 300.0).abs() < 1e-12);
        assert_eq!(r.refined_cell_length_m, None);
        let cells = r.dead_zone_cells.unwrap();
        assert!((cells - 21.1).abs() < 0.2, "{cells}");
        let l = theory.vacuum_length_m.unwrap();
        assert!((r.vacuum_cells.unwrap() - l * 300.0).abs() < 1e-9);
        assert_eq!(r.dead_zone_cells_for_5_percent, None);
        s.numerics = crate::scenario::NumericsSpec::default();
        let r = Resolution::of(&s, &theory);
        assert_eq!(
            r.dead_zone_cells_for_5_percent,
            Some(50.0),
            "contact is the default"
        );
        assert!((r.refined_cell_length_m.unwrap() - 0.5 / 300.0).abs() < 1e-12);
        assert!((r.dead_zone_cells.unwrap() - 2.0 * cells).abs() < 1e-9);
    }

    /// Without an obstacle the theory has no lengths, so there is nothing to count.
    #[test]
    fn no_obstacle_no_counts() {
        let mut s = Scenario::default();
        s.obstacles.clear();
        let r = Resolution::of(&s, &predict(&s.theory_input()));
        assert_eq!((r.dead_zone_cells, r.vacuum_cells), (None, None));
    }
}
