//! What a run reports: the result groups, the diagnostics time series, snapshots and
//! progress. Plain data, serialised as the service stores and serves it.

use serde::{Deserialize, Serialize};

use super::convergence::Convergence;
use super::patches::PatchGeometry;
use crate::encodings::csv::{Cell, Table};
use crate::scenario::PeaksWindow;
use crate::scenario::plan::Resolution;
use crate::scenario::warnings::Warning;
use crate::solver::diagnostics::{DepositDiagnostics, FlowDiagnostics};
use crate::solver::loads::ObstacleForce;
use crate::solver::peaks::PeakFields;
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
    /// Base-grid cells.
    pub cells: usize,
    pub wall_time_s: f64,
    /// Solver throughput: cell updates per wall-clock second (every cell, the skipped static
    /// tiles included; a refined run's patches count their fine cells in each sub-step).
    pub cell_steps_per_s: f64,
    /// Cell updates of the whole run (every level; a patch's fine cells once per sub-step,
    /// one or two per base step); absent in results stored before it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell_updates: Option<u64>,
    /// Share of the cell-steps skipped as exactly static (static-tile skipping).
    #[serde(default)]
    pub skipped_cell_fraction: f64,
    pub simulated_time_s: f64,
    /// True when `stop_when_static` ended the run before `end_time_s`.
    pub stopped_when_static: bool,
    pub threads: usize,
}

/// One row of the diagnostics time series (sampled at the snapshot interval).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub time_s: f64,
    pub step: u64,
    #[serde(flatten)]
    pub flow: FlowDiagnostics,
    pub in_domain_m3: f64,
    pub inflow_m3: f64,
    pub outflow_m3: f64,
    /// The force on each obstacle (N), scenario order (empty in series stored before loads).
    #[serde(default)]
    pub forces: Vec<ObstacleForce>,
}

/// `loads` group: what one obstacle carries (N) and how high the flow runs up its faces (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LoadResult {
    /// The obstacle's index in the scenario.
    pub index: usize,
    /// The steady force: just before drainage starts, or at the end without drainage.
    pub force_x_n: f64,
    pub force_y_n: f64,
    /// The largest downslope force over the run (every step), the cross-slope force then,
    /// and when.
    pub peak_force_x_n: f64,
    pub peak_force_y_n: f64,
    pub peak_force_time_s: f64,
    /// The force the final deposit leaves on it; `null` without drainage.
    pub deposit_force_x_n: Option<f64>,
    pub deposit_force_y_n: Option<f64>,
    /// The largest peak thickness in the cells beside its faces, and that cell's centre
    /// ([x, y]); `null` while the flow has not reached it.
    pub max_run_up_m: Option<f64>,
    pub max_run_up_at_m: Option<[f64; 2]>,
}

/// The complete result of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    pub inflow: InflowResult,
    /// Flow diagnostics at steady state (just before drainage, or at the end without drainage).
    pub steady: Option<FlowDiagnostics>,
    pub deposit: DepositDiagnostics,
    pub theory: Predictions,
    /// Cells along the theory's lengths (absent in results stored before it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution: Option<Resolution>,
    pub mass_balance: MassBalance,
    /// One entry per obstacle, in scenario order (absent in results stored before loads).
    #[serde(default)]
    pub loads: Vec<LoadResult>,
    pub run: RunStats,
    /// The grid-convergence estimate of `numerics.convergence_levels` 2 or 3; absent with 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub convergence: Option<Convergence>,
    /// From when the peak fields and peak forces count (absent in results stored before it:
    /// from 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peaks: Option<PeaksWindow>,
    /// Where the numbers are weak (`docs/warnings.md`); empty when none.
    #[serde(default)]
    pub warnings: Vec<Warning>,
}

/// Names of the peak fields, as stored and downloaded (`/jobs/{id}/results/peak?field=`).
pub const PEAK_FIELD_NAMES: [&str; 6] = [
    "h",
    "speed",
    "pressure",
    "time_h",
    "time_speed",
    "time_pressure",
];

/// The peak fields of a run in SI units, row-major [cells_y][cells_x] f32, in
/// [`PEAK_FIELD_NAMES`] order: thickness (m), speed (m/s), dynamic pressure ρ|u|² (Pa), and
/// the time of each peak (s; the pressure peaks with the speed).
#[derive(Debug, Clone, PartialEq)]
pub struct PeakReport {
    pub arrays: Vec<(&'static str, Vec<f32>)>,
    /// A refined run's peak fields on each patch's fine cells (empty on a uniform grid).
    pub patches: Vec<PeakPatch>,
}

impl PeakReport {
    /// From the solver's peak fields and the bulk density (kg/m³).
    pub fn of(p: &PeakFields, bulk_density_kg_m3: f64) -> Self {
        let rho = bulk_density_kg_m3 as f32;
        let speed: Vec<f32> = p.speed_sq.iter().map(|s| s.sqrt()).collect();
        let pressure = p.speed_sq.iter().map(|s| rho * s).collect();
        let arrays = [
            p.h.clone(),
            speed,
            pressure,
            p.h_time.clone(),
            p.speed_time.clone(),
            p.speed_time.clone(),
        ];
        PeakReport {
            arrays: PEAK_FIELD_NAMES.into_iter().zip(arrays).collect(),
            patches: Vec::new(),
        }
    }

    /// The array named `name`.
    pub fn get(&self, name: &str) -> Option<&[f32]> {
        self.arrays
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, a)| &a[..])
    }
}

/// One patch of a state's fields: where it is and its fields on its fine cells.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldPatch {
    pub geometry: PatchGeometry,
    pub fields: Fields,
}

/// One patch of a run's peak fields: where it is, its peak fields on its fine cells
/// ([`PEAK_FIELD_NAMES`]) and its obstacle cells.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakPatch {
    pub geometry: PatchGeometry,
    pub peaks: PeakReport,
    pub solid: Vec<bool>,
}

/// A stored snapshot of the fields.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub index: usize,
    pub time_s: f64,
    /// On the base grid (under a patch: the average of its fine cells).
    pub fields: Fields,
    /// A refined run's fields on each patch's fine cells (empty on a uniform grid).
    pub patches: Vec<FieldPatch>,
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
    /// Cell updates solved by this run since it started or resumed (a convergence level's
    /// run counts from 0 again): what `chuteflow_cell_steps_total` adds up.
    pub cell_steps: u64,
}

/// The time series as a table: one row per sample, the columns of [`Sample::COLUMNS`]; empty
/// cells where a diagnostic does not apply. The one encoding of the offline command's
/// `timeseries.csv` and the API's `text/csv` representation.
pub fn series_table(series: &[Sample]) -> Table {
    let obstacles = series.iter().map(|s| s.forces.len()).max().unwrap_or(0);
    let force_columns =
        (0..obstacles).flat_map(|k| [format!("force_x_n_{k}"), format!("force_y_n_{k}")]);
    let columns = Sample::COLUMNS
        .iter()
        .map(|c| c.to_string())
        .chain(force_columns);
    let mut table = Table::new(columns.collect());
    for s in series {
        let mut cells = s.cells();
        for k in 0..obstacles {
            let f = s.forces.get(k);
            cells.push(f.map(|f| f.force_x_n).into());
            cells.push(f.map(|f| f.force_y_n).into());
        }
        table.push(cells);
    }
    table
}

impl Sample {
    /// Column names of the time series, in order; then `force_x_n_k`, `force_y_n_k` for each
    /// obstacle k.
    pub const COLUMNS: [&'static str; 13] = [
        "time_s",
        "step",
        "dead_zone_length_m",
        "exactly_static_dead_zone_length_m",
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
            f.exactly_static_dead_zone_length_m.into(),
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
