//! What users come for, measured on the simulated fields: the static dead zone upstream of
//! the first rectangular obstacle (§7), the grain-free vacuum behind it (§8), stagnation and
//! corner thicknesses (figure 20c,e), the bow-shock standoff, and the final deposit.

use serde::{Deserialize, Serialize};

use super::Fields;
use super::geometry::{Grid, Obstacle};

/// The first rectangular obstacle of a scenario, which the diagnostics refer to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub front_x_m: f64,
    pub center_y_m: f64,
    pub length_m: f64,
    pub width_m: f64,
}

/// The first rectangle among the obstacles, if any.
pub fn first_rectangle(obstacles: &[Obstacle]) -> Option<Rect> {
    obstacles.iter().find_map(|o| match *o {
        Obstacle::Rectangle {
            front_x_m,
            center_y_m,
            length_m,
            width_m,
        } => Some(Rect {
            front_x_m,
            center_y_m,
            length_m,
            width_m,
        }),
        _ => None,
    })
}

/// What the diagnostics need besides the fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Context {
    pub grid: Grid,
    pub obstacle: Option<Rect>,
    /// Grain-free threshold: one grain diameter (m), as in the paper's figures.
    pub grain_diameter_m: f64,
    /// Inflow thickness h0 (m): the reference for "disturbed" flow.
    pub inflow_thickness_m: f64,
    pub precursor_thickness_m: f64,
    /// Thickness behind the normal shock (7.14a) for supercritical inflow, else None.
    pub shock_thickness_m: Option<f64>,
}

/// Diagnostics of the flowing state (`steady` group and the time series).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FlowDiagnostics {
    pub dead_zone_length_m: Option<f64>,
    pub vacuum_length_m: Option<f64>,
    pub stagnation_thickness_m: Option<f64>,
    pub corner_thickness_m: Option<f64>,
    pub bow_shock_standoff_m: Option<f64>,
    pub max_thickness_m: f64,
    /// Volume of static material (m³).
    pub static_volume_m3: f64,
}

/// Diagnostics of the final deposit (`deposit` group).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DepositDiagnostics {
    pub time_s: f64,
    pub pile_length_m: Option<f64>,
    pub vacuum_length_m: Option<f64>,
    pub max_thickness_m: f64,
    pub far_field_thickness_m: Option<f64>,
    pub volume_m3: f64,
}

pub fn flow(fields: &Fields, ctx: &Context) -> FlowDiagnostics {
    let _ = (fields, ctx);
    todo!("solver owner")
}

pub fn deposit(fields: &Fields, ctx: &Context, time_s: f64) -> DepositDiagnostics {
    let _ = (fields, ctx, time_s);
    todo!("solver owner")
}
