//! Warnings: a valid scenario or a finished run whose numbers are weak. Each has a stable
//! [`Code`], a message, the JSON pointer of the input to change and the numbers behind it
//! (SI units in their names). This module owns the codes and their thresholds;
//! `docs/warnings.md` documents them. Scenario warnings ([`of_scenario`]) are known before a
//! run (the dry run, a job's statusInfo, `?strict=`); run warnings ([`of_flow`],
//! [`of_steadiness`], [`of_gci`]) join them in the result.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::plan::{DEAD_ZONE_CELLS_WARNING, Resolution, VACUUM_CELLS_WARNING};
use super::{FieldError, Scenario};
use crate::solver::config::FluxScheme;
use crate::solver::diagnostics::{FlowDiagnostics, first_rectangle};
use crate::solver::geometry::Obstacle;
use crate::theory::Predictions;

/// The inflow should be at least this many grain diameters thick: the depth-averaged model
/// is a continuum of many grains through the depth (the paper's flows are 15–30 grains).
pub const THIN_INFLOW_GRAINS: f64 = 5.0;
/// A grid convergence index above this (10 %) flags the quantity.
pub const GCI_WARNING: f64 = 0.10;
/// Steady means: over the last sample interval before the steady state was taken, the
/// in-domain volume changed by less than this share of the inflow and the dead-zone length
/// by less than this share of itself (5 %).
pub const UNSTEADY_SHARE: f64 = 0.05;

/// The stable warning codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Code {
    /// Fewer cells along the dead-zone length (7.23) than [`DEAD_ZONE_CELLS_WARNING`].
    UnderResolvedDeadZone,
    /// Fewer cells along the vacuum length (8.8) than [`VACUUM_CELLS_WARNING`].
    UnderResolvedVacuum,
    /// Inflow thinner than [`THIN_INFLOW_GRAINS`] grain diameters.
    ThinInflow,
    /// The vacuum does not close inside the domain (predicted by (8.8), or measured).
    OpenVacuum,
    /// A grid convergence index above [`GCI_WARNING`].
    HighGci,
    /// An obstacle's length, width or diameter is smaller than the cell.
    ObstacleFinerThanCell,
    /// A search over an obstacle dimension asks for a tolerance finer than the cell.
    SearchToleranceFinerThanCell,
    /// The steady state was taken while the flow was still changing.
    NotSteady,
}

impl Code {
    pub const ALL: [Code; 8] = [
        Code::UnderResolvedDeadZone,
        Code::UnderResolvedVacuum,
        Code::ThinInflow,
        Code::OpenVacuum,
        Code::HighGci,
        Code::ObstacleFinerThanCell,
        Code::SearchToleranceFinerThanCell,
        Code::NotSteady,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Code::UnderResolvedDeadZone => "under_resolved_dead_zone",
            Code::UnderResolvedVacuum => "under_resolved_vacuum",
            Code::ThinInflow => "thin_inflow",
            Code::OpenVacuum => "open_vacuum",
            Code::HighGci => "high_gci",
            Code::ObstacleFinerThanCell => "obstacle_finer_than_cell",
            Code::SearchToleranceFinerThanCell => "search_tolerance_finer_than_cell",
            Code::NotSteady => "not_steady",
        }
    }

    pub fn parse(s: &str) -> Option<Code> {
        Code::ALL.into_iter().find(|c| c.as_str() == s)
    }
}

/// One warning.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Warning {
    pub code: Code,
    pub message: String,
    /// JSON pointer of the scenario member to change (into the scenario, or the study body).
    pub pointer: String,
    /// The numbers behind it, by name (SI units in the names).
    pub values: BTreeMap<String, f64>,
}

fn warning(code: Code, pointer: &str, message: String, values: &[(&str, f64)]) -> Warning {
    Warning {
        code,
        message,
        pointer: pointer.into(),
        values: values.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
    }
}

/// The warnings of a valid scenario, known before it runs.
pub fn of_scenario(s: &Scenario, theory: &Predictions) -> Vec<Warning> {
    let mut w = Vec::new();
    let r = Resolution::of(s, theory);
    let flux_note = match s.numerics.flux {
        FluxScheme::CentralUpwindContact => "",
        _ => {
            "; with this flux the dead zone was 5–7 % short even at 42–74 cells (central_upwind_contact is within 5 % there)"
        }
    };
    if let Some(cells) = r.dead_zone_cells.filter(|c| *c < DEAD_ZONE_CELLS_WARNING) {
        w.push(warning(
            Code::UnderResolvedDeadZone,
            "/domain",
            format!(
                "the dead zone (7.23) spans {cells:.1} cells of {:.4} m; below {DEAD_ZONE_CELLS_WARNING} cells neither of the paper's cases came within 5 % of its fine-grid length (docs/validation.md){flux_note}: use more cells_x or read numerics.convergence_levels",
                r.cell_length_m
            ),
            &[
                ("dead_zone_cells", cells),
                ("cells_for_5_percent", DEAD_ZONE_CELLS_WARNING),
                ("cell_length_m", r.cell_length_m),
            ],
        ));
    }
    if let Some(cells) = r.vacuum_cells.filter(|c| *c < VACUUM_CELLS_WARNING) {
        w.push(warning(
            Code::UnderResolvedVacuum,
            "/domain",
            format!(
                "the vacuum (8.8) spans {cells:.1} cells of {:.4} m; below {VACUUM_CELLS_WARNING} cells the paper's vacuum lengths were more than 5 % off their fine-grid values: use more cells_x",
                r.cell_length_m
            ),
            &[
                ("vacuum_cells", cells),
                ("cells_for_5_percent", VACUUM_CELLS_WARNING),
                ("cell_length_m", r.cell_length_m),
            ],
        ));
    }
    let grain = s.material.material().grain_diameter_m;
    let (h0, _, _) = s.inflow_state();
    if h0 < THIN_INFLOW_GRAINS * grain {
        w.push(warning(
            Code::ThinInflow,
            "/inflow",
            format!(
                "the inflow is {h0:.3e} m thick, {:.1} grain diameters of {grain:.3e} m: a depth-averaged continuum needs at least {THIN_INFLOW_GRAINS} (a thicker inflow, or a slope further from zeta1)",
                h0 / grain
            ),
            &[
                ("inflow_thickness_m", h0),
                ("grain_diameter_m", grain),
                ("grains", h0 / grain),
            ],
        ));
    }
    if let (Some(rect), Some(xv)) = (first_rectangle(&s.obstacles), theory.vacuum_length_m) {
        let end = rect.front_x_m + rect.length_m + xv;
        if end > s.domain.length_m {
            w.push(open_vacuum(
                format!(
                    "the vacuum (8.8) is predicted to close {xv:.3} m behind the block, at x = {end:.3} m, beyond the domain's end at {:.3} m: vacuum_length_m will be null (a search counts it as longer than the domain)",
                    s.domain.length_m
                ),
                &[
                    ("theory_vacuum_length_m", xv),
                    ("closes_at_x_m", end),
                    ("domain_length_m", s.domain.length_m),
                ],
            ));
        }
    }
    let (dx, dy) = s.domain.cell_size_m();
    for (k, o) in s.obstacles.iter().enumerate() {
        let (x0, x1, y0, y1) = o.bounds();
        let dims: Vec<(&str, f64, f64)> = match o {
            Obstacle::Rectangle { .. } => vec![("length_m", x1 - x0, dx), ("width_m", y1 - y0, dy)],
            Obstacle::Circle { .. } => vec![("radius_m", x1 - x0, dx.max(dy))],
            Obstacle::Polygon { .. } => {
                vec![("vertices_m", x1 - x0, dx), ("vertices_m", y1 - y0, dy)]
            }
        };
        for (name, size, cell) in dims.into_iter().filter(|d| d.1 < d.2) {
            w.push(warning(
                Code::ObstacleFinerThanCell,
                &format!("/obstacles/{k}/{name}"),
                format!(
                    "obstacle {k} is {size:.3e} m across ({name}), less than the cell's {cell:.3e} m: the grid represents it by at most one cell"
                ),
                &[("obstacle_size_m", size), ("cell_size_m", cell)],
            ));
        }
    }
    w
}

fn open_vacuum(message: String, values: &[(&str, f64)]) -> Warning {
    warning(Code::OpenVacuum, "/domain/length_m", message, values)
}

/// The scenario warnings revised by the measured steady flow: a measured open vacuum
/// replaces the predicted one, a vacuum that closed drops it. Before the flow has reached
/// the outflow (`reached_outflow`) a vacuum open to the end is only the flow not there yet:
/// the prediction stands.
pub fn of_flow(
    mut w: Vec<Warning>,
    s: &Scenario,
    steady: Option<&FlowDiagnostics>,
    reached_outflow: bool,
) -> Vec<Warning> {
    let Some(closed) = steady.and_then(|f| f.vacuum_closed) else {
        return w;
    };
    if !closed && !reached_outflow {
        return w;
    }
    w.retain(|x| x.code != Code::OpenVacuum);
    if !closed {
        w.push(open_vacuum(
            format!(
                "the vacuum behind the obstacle did not close before the domain's end at {:.3} m: vacuum_length_m is null (a search counts it as longer than the domain)",
                s.domain.length_m
            ),
            &[("domain_length_m", s.domain.length_m)],
        ));
    }
    w
}

/// What the steadiness check reads: two samples, the last one at or before the steady
/// state, and the inflow volume flux.
pub struct SteadinessInput {
    pub steady_time_s: f64,
    /// (time (s), in-domain volume (m³), dead-zone length (m)) of the two samples.
    pub samples: [(f64, f64, Option<f64>); 2],
    pub inflow_flux_m3_s: f64,
}

/// `not_steady` when the flow had not reached the obstacle, or over the last sample
/// interval the volume or the dead zone changed by more than [`UNSTEADY_SHARE`].
pub fn of_steadiness(
    input: Option<SteadinessInput>,
    steady: Option<&FlowDiagnostics>,
) -> Option<Warning> {
    let pointer = "/schedule/drain_start_s";
    let reached =
        steady.is_some_and(|f| f.dead_zone_length_m.is_some() || f.vacuum_closed.is_some());
    let Some(i) = input else {
        return (!reached).then(|| {
            warning(
                Code::NotSteady,
                pointer,
                "the flow had not reached the obstacle when the steady state was taken: start the drainage (or end the run) later".into(),
                &[],
            )
        });
    };
    let [(t1, v1, d1), (t2, v2, d2)] = i.samples;
    let dt = t2 - t1;
    if !reached {
        return Some(warning(
            Code::NotSteady,
            pointer,
            format!(
                "the flow had not reached the obstacle at t = {:.2} s, when the steady state was taken: start the drainage (or end the run) later",
                i.steady_time_s
            ),
            &[("steady_time_s", i.steady_time_s)],
        ));
    }
    if dt <= 0.0 || i.inflow_flux_m3_s <= 0.0 {
        return None;
    }
    let volume_share = ((v2 - v1) / dt).abs() / i.inflow_flux_m3_s;
    let dead_zone_share = match (d1, d2) {
        (Some(a), Some(b)) if b > 0.0 => (b - a).abs() / b,
        (None, Some(_)) => 1.0,
        _ => 0.0,
    };
    (volume_share > UNSTEADY_SHARE || dead_zone_share > UNSTEADY_SHARE).then(|| {
        warning(
            Code::NotSteady,
            pointer,
            format!(
                "the flow was still changing when the steady state was taken at t = {:.2} s: from t = {t1:.2} s the in-domain volume changed at {:.1} % of the inflow and the dead zone by {:.1} % (steady means below {:.0} %): start the drainage (or end the run) later",
                i.steady_time_s,
                100.0 * volume_share,
                100.0 * dead_zone_share,
                100.0 * UNSTEADY_SHARE
            ),
            &[
                ("steady_time_s", i.steady_time_s),
                ("volume_change_share", volume_share),
                ("dead_zone_change_share", dead_zone_share),
                ("threshold_share", UNSTEADY_SHARE),
            ],
        )
    })
}

/// `high_gci` for each quantity (its result name, its fine-grid GCI) above [`GCI_WARNING`].
pub fn of_gci<'a>(gcis: impl IntoIterator<Item = (&'a str, Option<f64>)>) -> Vec<Warning> {
    gcis.into_iter()
        .filter_map(|(name, gci)| Some((name, gci.filter(|g| *g > GCI_WARNING)?)))
        .map(|(name, gci)| {
            warning(
                Code::HighGci,
                "/domain",
                format!(
                    "the grid convergence index of {name} is {:.0} % (above {:.0} %): the value depends on the grid; use more cells",
                    100.0 * gci,
                    100.0 * GCI_WARNING
                ),
                &[("gci_fine", gci), ("threshold", GCI_WARNING)],
            )
        })
        .collect()
}

/// The cell size along which the obstacle member at `pointer` (e.g. `/obstacles/0/width_m`)
/// acts, if it is an obstacle dimension or position.
pub fn cell_along(s: &Scenario, pointer: &str) -> Option<f64> {
    let (dx, dy) = s.domain.cell_size_m();
    let member = pointer.strip_prefix("/obstacles/")?.split('/').nth(1)?;
    match member {
        "front_x_m" | "length_m" | "center_x_m" => Some(dx),
        "center_y_m" | "width_m" => Some(dy),
        "radius_m" => Some(dx.min(dy)),
        _ => None,
    }
}

/// `search_tolerance_finer_than_cell` for a search over an obstacle member finer than the
/// cell it acts along.
pub fn of_search(s: &Scenario, pointer: &str, tolerance: f64) -> Option<Warning> {
    let cell = cell_along(s, pointer)?;
    (tolerance < cell).then(|| {
        warning(
            Code::SearchToleranceFinerThanCell,
            "/search/tolerance",
            format!(
                "the tolerance {tolerance:.3e} m is finer than the cell ({cell:.3e} m) along which {pointer} acts: values within a cell rasterise to the same obstacle, so the search stops at one cell"
            ),
            &[("tolerance_m", tolerance), ("cell_size_m", cell)],
        )
    })
}

/// The problems `?strict=` makes of the warnings whose codes are in `codes` (all of them
/// when `codes` is `None`).
pub fn strict_problems(warnings: &[Warning], codes: Option<&[Code]>) -> Vec<FieldError> {
    warnings
        .iter()
        .filter(|w| codes.is_none_or(|c| c.contains(&w.code)))
        .map(|w| {
            FieldError::new(
                w.pointer.clone(),
                format!("{} (strict): {}", w.code.as_str(), w.message),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests;
