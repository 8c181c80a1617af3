//! What a run reports: the result groups, the diagnostics time series, snapshots and
//! progress. Plain data, serialised as the service stores and serves it.

use serde::{Deserialize, Serialize};

use crate::encodings::csv::{Cell, Table};
use crate::solver::diagnostics::{DepositDiagnostics, FlowDiagnostics};
use crate::solver::{Fields, MassBudget};
use crate::theory::Predictions;

/// `inflow` group of a result.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InflowResult {
    pub thickness_m: f64,
    pub velocity_m_s: f64,
    pub froude: f64,
}

/// `mass_balance` group of a result (m³).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MassBalance {
    pub inflow_m3: f64,
    pub outflow_m3: f64,
    pub in_domain_m3: f64,
    pub initial_m3: f64,
    pub clamp_m3: f64,
    pub relative_error: f64,
}

impl From<MassBudget> for MassBalance {
    fn from(b: MassBudget) -> Self {
        MassBalance {
            inflow_m3: b.inflow_m3,
            outflow_m3: b.outflow_m3,
            in_domain_m3: b.in_domain_m3,
            initial_m3: b.initial_m3,
            clamp_m3: b.clamp_m3,
            relative_error: b.relative_error(),
        }
    }
}

/// `run` group of a result.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunStats {
    pub steps: u64,
    pub cells: usize,
    pub wall_time_s: f64,
    /// Solver throughput: grid cells × steps per wall-clock second (all cells, the skipped
    /// static tiles included).
    pub cell_steps_per_s: f64,
    /// Share of the cell-steps skipped as exactly static (static-tile skipping).
    #[serde(default)]
    pub skipped_cell_fraction: f64,
    pub simulated_time_s: f64,
    /// True when `stop_when_static` ended the run before `end_time_s`.
    pub stopped_when_static: bool,
    pub threads: usize,
}

/// One row of the diagnostics time series (sampled at the snapshot interval).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub time_s: f64,
    pub step: u64,
    #[serde(flatten)]
    pub flow: FlowDiagnostics,
    pub in_domain_m3: f64,
    pub inflow_m3: f64,
    pub outflow_m3: f64,
}

/// The complete result of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    pub inflow: InflowResult,
    /// Flow diagnostics at steady state (just before drainage, or at the end without drainage).
    pub steady: Option<FlowDiagnostics>,
    pub deposit: DepositDiagnostics,
    pub theory: Predictions,
    pub mass_balance: MassBalance,
    pub run: RunStats,
}

/// A stored snapshot of the fields.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub index: usize,
    pub time_s: f64,
    pub fields: Fields,
}

/// Progress of a run, for status reports.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    pub time_s: f64,
    pub end_time_s: f64,
    pub step: u64,
    /// 0–100.
    pub percent: f64,
    pub cell_steps_per_s: f64,
    pub eta_s: Option<f64>,
}

/// The time series as a table: one row per sample, the columns of [`Sample::COLUMNS`]; empty
/// cells where a diagnostic does not apply. The one encoding of the offline command's
/// `timeseries.csv` and the API's `text/csv` representation.
pub fn series_table(series: &[Sample]) -> Table {
    let mut table = Table::new(Sample::COLUMNS.iter().map(|c| c.to_string()).collect());
    for s in series {
        table.push(s.cells());
    }
    table
}

impl Sample {
    /// Column names of the time series, in order.
    pub const COLUMNS: [&'static str; 12] = [
        "time_s",
        "step",
        "dead_zone_length_m",
        "vacuum_length_m",
        "stagnation_thickness_m",
        "corner_thickness_m",
        "bow_shock_standoff_m",
        "max_thickness_m",
        "static_volume_m3",
        "in_domain_m3",
        "inflow_m3",
        "outflow_m3",
    ];

    /// The sample's cells in [`Sample::COLUMNS`] order.
    pub fn cells(&self) -> Vec<Cell> {
        let f = &self.flow;
        vec![
            Cell::Number(self.time_s),
            Cell::Integer(self.step as i64),
            f.dead_zone_length_m.into(),
            f.vacuum_length_m.into(),
            f.stagnation_thickness_m.into(),
            f.corner_thickness_m.into(),
            f.bow_shock_standoff_m.into(),
            Cell::Number(f.max_thickness_m),
            Cell::Number(f.static_volume_m3),
            Cell::Number(self.in_domain_m3),
            Cell::Number(self.inflow_m3),
            Cell::Number(self.outflow_m3),
        ]
    }
}
