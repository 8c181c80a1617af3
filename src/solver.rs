//! The solver: depth-averaged granular avalanche equations (2.1)–(2.4) with the hysteretic
//! rough-bed friction law (2.5)–(2.10) and the viscous term of (2.2)/(2.11), discretised with
//! the Kurganov–Tadmor (2000) central scheme, SSP-RK2 in time and a well-balanced friction
//! projection inside every stage. Pure computation: no I/O, no async, no service types.
//!
//! Files: `solver.rs` the public [`Solver`] (its checkpoints in `solver/checkpoint.rs`);
//! `ssp_rk2.rs` the SSP-RK2 stepper and its time step (one stage's sweep in
//! `ssp_rk2/stage.rs`); `sweep.rs` one stage as a parallel sweep over row chunks;
//! `dispatch.rs` and `cpu.rs` the sweep compiled per CPU level and the run-time choice among
//! them; `kernel/` the inner loops of a stage; `boundary.rs` the ghost cells; `layout.rs` the padded storage; `tiles.rs`
//! static-tile skipping and the chunk plan; `team.rs` the threads; `loads.rs` the forces on
//! the obstacles (after every step), `readings.rs` where a refined run reads each
//! obstacle's loads, and `peaks.rs` the peak fields (inside every step's second stage).

mod boundary;
pub mod config;
pub mod cpu;
pub mod diagnostics;
mod dispatch;
pub mod geometry;
mod kernel;
mod layout;
pub mod loads;
pub mod material;
pub mod peaks;
mod readings;
mod real;
pub mod refine;
// The public face is `solver::Solver`; the file is named for what it holds.
#[allow(clippy::module_inception)]
mod solver;
mod ssp_rk2;
mod sweep;
mod team;
mod tiles;

pub use cpu::{CpuLevel, CpuLevelChoice, CpuLevelError};
pub use real::Real;
pub use solver::Solver;

/// Errors a run can end with.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    #[error("invalid solver configuration: {0}")]
    Config(String),
    #[error("the solution became non-finite at step {step} (t = {time_s:.4} s)")]
    NonFinite { step: u64, time_s: f64 },
    #[error("the time step collapsed to {dt_s:e} s at step {step} (t = {time_s:.4} s)")]
    TimeStepCollapsed { step: u64, time_s: f64, dt_s: f64 },
}

/// Volume budget (m³), accumulated in f64.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MassBudget {
    pub initial_m3: f64,
    pub inflow_m3: f64,
    pub outflow_m3: f64,
    pub in_domain_m3: f64,
    /// Volume added by the positivity clamp (should stay ~0).
    pub clamp_m3: f64,
}

impl MassBudget {
    /// |in_domain − (initial + inflow − outflow)| / max(initial + inflow, tiny).
    pub fn relative_error(&self) -> f64 {
        let expected = self.initial_m3 + self.inflow_m3 - self.outflow_m3;
        (self.in_domain_m3 - expected).abs() / (self.initial_m3 + self.inflow_m3).max(1e-300)
    }
}

/// Cell fields of the current state, row-major [cells_y][cells_x], f32 like the downloads.
#[derive(Debug, Clone, PartialEq)]
pub struct Fields {
    pub cells_x: usize,
    pub cells_y: usize,
    /// Thickness h (m); 0 in solid cells.
    pub h: Vec<f32>,
    /// Depth-averaged velocities (m/s), desingularised; 0 in solid cells.
    pub u: Vec<f32>,
    pub v: Vec<f32>,
    /// 1 where the material is static (momentum exactly zero) in a fluid cell, else 0.
    pub static_mask: Vec<f32>,
    /// true in obstacle cells.
    pub solid: Vec<bool>,
}

/// Solver state besides the fields, for checkpoints.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverState {
    pub time_s: f64,
    pub steps: u64,
    pub budget: MassBudget,
    /// Per obstacle (absent in checkpoints made before loads existed).
    #[serde(default)]
    pub peak_forces: Vec<loads::PeakForce>,
    /// The base grid's wave-speed maxima for the next step (a refined run's are widened by
    /// the reflux and averaging down, not recomputed; absent: recomputed from the state).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_maxima: Option<[f64; 3]>,
    /// Each refinement patch's sub-steps so far (one or two per base step, `refine/step.rs`;
    /// absent in checkpoints made when every base step took two).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub patch_steps: Option<Vec<u64>>,
}
