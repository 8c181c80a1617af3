//! The paper's predictions beside the simulation (Tregaskis et al. 2022, §§2, 7, 8):
//! h_stop, h_start, the inflow state, ν, the normal shock (7.14), the stagnation thickness
//! (7.16), the effective width (7.18), the dead-zone length (7.21)–(7.23) with μ_S = μ3,
//! η0 of the similarity ODE (8.6) solved numerically, and the vacuum length (8.8).

use serde::{Deserialize, Serialize};

use crate::solver::material::Material;

/// Inputs of the theory: the material, slope, inflow and the obstacle width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TheoryInput {
    pub material: Material,
    /// ζ (radians).
    pub zeta: f64,
    /// Inflow thickness h0 (m), velocity u0 (m/s) and Froude number.
    pub h0: f64,
    pub u0: f64,
    pub froude: f64,
    /// Width w (m) of the (first rectangular) obstacle, if any.
    pub obstacle_width_m: Option<f64>,
}

/// The `theory` group of a result. Lengths in metres; `None` where a prediction does not apply.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Predictions {
    pub h_stop_m: f64,
    pub h_start_m: f64,
    pub inflow_thickness_m: f64,
    pub inflow_velocity_m_s: f64,
    pub nu: f64,
    /// h1 of the normal shock (7.14a), only for Fr > 1.
    pub shock_thickness_m: Option<f64>,
    pub stagnation_thickness_m: f64,
    pub effective_width_m: Option<f64>,
    pub dead_zone_length_m: Option<f64>,
    pub eta0: f64,
    pub vacuum_length_m: Option<f64>,
}

/// η0 of (8.6): ηH′ + (H²)″ = 0 with H(η0) = 0, H′(η0) = −η0/2, H → 1 as η → ∞.
pub fn eta0() -> f64 {
    todo!("theory helper")
}

/// All predictions for one scenario.
pub fn predict(input: &TheoryInput) -> Predictions {
    let _ = input;
    todo!("theory helper")
}
