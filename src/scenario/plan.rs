//! Planning a run before it is queued: the time steps a scenario will take, what it costs on
//! this machine, and whether it fits a server's limits. The API's dry run and job creation,
//! the offline commands and every study member plan through here, so the rules cannot drift.
//!
//! The time steps are the solver's own rule on each level (`steps.rs`).

use serde::Serialize;

use super::{FieldError, Scenario};
use crate::solver::config::StepLimits;

mod resolution;
mod speed;
mod steps;
pub use resolution::{
    CONTACT_DEAD_ZONE_CELLS_FOR_5_PERCENT, DEAD_ZONE_CELLS_WARNING, Resolution,
    VACUUM_CELLS_WARNING,
};
pub use speed::{
    CELL_UPDATE_S, INTERFACE_PER_COVERED_CELL_S, ROW_UPDATE_S, THREAD_EFFICIENCY, base_step_s,
};
use steps::deposit_phase_s;
pub use steps::{THICKENING, TimeSteps, WAVE_SPEED_SAFETY};

/// Obstacle set-up throughput (cell × edge tests per second): the solver's solid mask tests
/// every cell against every obstacle edge, on one thread (issue 15: 4e5 cells × 5e4
/// vertices took 66 s here).
pub const RASTER_TESTS_PER_S: f64 = 3.0e8;
/// Longest set-up (rasterising the obstacles) a job may need (s): the set-up does not look
/// at cancellation, so this bounds how late a dismissal or a shutdown is seen.
pub const MAX_SETUP_S: f64 = 2.0;
/// Most time steps a job may need (the paper's case needs 6e5).
pub const MAX_STEPS: f64 = 1e9;
/// What a scenario costs on a server with `solver_threads` threads per job: its own grid
/// (the top-level members) plus, with `numerics.convergence_levels` > 1, the coarse grids.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CostEstimate {
    pub cells: usize,
    /// Cell updates of one step before drainage: `cells` and, with refinement, the
    /// patches' fine updates.
    pub cell_updates_per_step: usize,
    /// The same from the drainage start on (a patch takes one sub-step per base step
    /// where a cap binds on both levels).
    pub deposit_cell_updates_per_step: usize,
    /// The step before drainage (s).
    pub time_step_s: f64,
    /// The step from the drainage start on (s), under `deposit_max_time_step_s`.
    pub deposit_time_step_s: f64,
    pub estimated_steps: f64,
    pub solver_threads: usize,
    /// The scenario's own grid's cell updates over its estimated solving time (`speed.rs`'s
    /// model of this machine: rows, cells, threads and a patch's interface work).
    pub throughput_cell_steps_per_s: f64,
    /// The scenario's own grid's cell updates to `end_time_s`, the fine updates included.
    #[serde(skip)]
    pub cell_updates: f64,
    /// Rasterising the obstacles at the start (cells × obstacle edges).
    pub setup_seconds: f64,
    /// Set-up and solving, the coarse convergence levels included.
    pub estimated_seconds: f64,
    /// The coarse convergence levels' share of `estimated_seconds` (0 without them).
    pub convergence_seconds: f64,
    /// The coarse grids, coarser by 2 then 4 (empty with `convergence_levels` 1).
    pub convergence_levels: Vec<LevelCost>,
}

/// What one grid of a scenario costs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LevelCost {
    pub cells_x: usize,
    pub cells_y: usize,
    /// The grid's own pre-drainage time step: a time-step cap that binds on both grids keeps
    /// it equal to the fine grid's (the level then costs 1/4, not 1/8, of the fine run).
    pub time_step_s: f64,
    /// The grid's own step from the drainage start on (the deposit cap binds the same way).
    pub deposit_time_step_s: f64,
    pub estimated_steps: f64,
    /// Set-up and solving on this grid.
    pub estimated_seconds: f64,
    /// Its cell-steps over the fine grid's.
    pub relative_cost: f64,
    /// Cell updates of one step before drainage: the cells and a refined grid's fine
    /// updates (2 × 2 fine cells per patch cell, one or two sub-steps).
    pub cell_updates_per_step: usize,
    /// The same from the drainage start on.
    pub deposit_cell_updates_per_step: usize,
    /// Cell updates of the whole run on this grid, and the seconds solving them takes.
    #[serde(skip)]
    cell_steps: f64,
    #[serde(skip)]
    solve_seconds: f64,
}

/// Rasterising the obstacles at the start of a run on `s`'s grid (cells × obstacle edges).
fn setup_seconds(s: &Scenario) -> f64 {
    s.cells() as f64 * obstacle_edges(s) as f64 / RASTER_TESTS_PER_S
}

impl LevelCost {
    /// Steps to `end_time_s` at the grid's own steps ([`TimeSteps::steps_to_end`]), seconds
    /// from the speed of `solver_threads` threads ([`base_step_s`]).
    fn of(s: &Scenario, solver_threads: usize) -> LevelCost {
        let dt = TimeSteps::of(s);
        // Whole steps in each phase; finite even for degenerate inputs (JSON has no infinity).
        let phases = dt.phase_steps(s).map(|n| n.ceil().min(f64::MAX));
        let steps = phases.iter().sum::<f64>().min(f64::MAX);
        let setup = setup_seconds(s);
        let patches = s.refinement_patches();
        let [fed, deposit] = (dt.patch_sub_steps)
            .map(|n| crate::solver::refine::cell_updates_per_step(s.cells(), &patches, n));
        let cell_steps = fed as f64 * phases[0] + deposit as f64 * phases[1];
        let grid = (s.domain.cells_x, s.domain.cells_y);
        let solve: f64 = (phases.iter().zip(dt.patch_sub_steps))
            .map(|(n, sub)| n * base_step_s(grid, &patches, sub, solver_threads))
            .sum();
        LevelCost {
            cells_x: s.domain.cells_x,
            cells_y: s.domain.cells_y,
            time_step_s: dt.dt_s,
            deposit_time_step_s: dt.deposit_dt_s,
            estimated_steps: steps,
            estimated_seconds: (setup + solve).min(f64::MAX),
            solve_seconds: solve,
            relative_cost: 1.0,
            cell_updates_per_step: fed,
            deposit_cell_updates_per_step: deposit,
            cell_steps,
        }
    }
}

impl CostEstimate {
    /// Every grid's steps to `end_time_s` at its own steps, seconds from the speed model of
    /// `speed.rs`.
    pub fn of(s: &Scenario, solver_threads: usize) -> CostEstimate {
        let grids = s.convergence_grids();
        let fine = LevelCost::of(&grids[0], solver_threads);
        let coarse: Vec<LevelCost> = grids[1..]
            .iter()
            .map(|g| {
                let level = LevelCost::of(g, solver_threads);
                LevelCost {
                    relative_cost: level.cell_steps / fine.cell_steps,
                    ..level
                }
            })
            .collect();
        let convergence_seconds: f64 = coarse.iter().map(|l| l.estimated_seconds).sum();
        let cells = s.cells();
        CostEstimate {
            cells,
            cell_updates_per_step: fine.cell_updates_per_step,
            deposit_cell_updates_per_step: fine.deposit_cell_updates_per_step,
            time_step_s: fine.time_step_s,
            deposit_time_step_s: fine.deposit_time_step_s,
            estimated_steps: fine.estimated_steps,
            solver_threads,
            throughput_cell_steps_per_s: if fine.solve_seconds > 0.0 {
                (fine.cell_steps / fine.solve_seconds).min(f64::MAX)
            } else {
                0.0
            },
            cell_updates: fine.cell_steps,
            setup_seconds: setup_seconds(s),
            estimated_seconds: (fine.estimated_seconds + convergence_seconds).min(f64::MAX),
            convergence_seconds,
            convergence_levels: coarse,
        }
    }

    /// Each grid's share of the estimated wall time, finest first (sums to 1): how far a
    /// job is along when one grid is done.
    pub fn level_shares(&self) -> Vec<f64> {
        let fine = self.estimated_seconds - self.convergence_seconds;
        let seconds: Vec<f64> = std::iter::once(fine)
            .chain(self.convergence_levels.iter().map(|l| l.estimated_seconds))
            .collect();
        let total: f64 = seconds.iter().sum();
        if total > 0.0 && total.is_finite() {
            seconds.iter().map(|x| x / total).collect()
        } else {
            vec![1.0 / seconds.len() as f64; seconds.len()]
        }
    }
}

/// Edges the solid mask tests per cell: a polygon's vertices, one for other shapes.
fn obstacle_edges(s: &Scenario) -> usize {
    s.obstacles
        .iter()
        .map(|o| match o {
            crate::solver::geometry::Obstacle::Polygon { vertices_m } => vertices_m.len(),
            _ => 1,
        })
        .sum()
}

/// A server's limits on the runs it accepts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest cells_x × cells_y.
    pub max_cells: usize,
    /// Most snapshots, end_time_s / snapshot_interval_s + 1.
    pub max_snapshots: usize,
    /// Longest estimated wall time of a job (s), set-up included.
    pub max_job_seconds: f64,
    /// Solver threads per job (for the estimate).
    pub solver_threads: usize,
}

impl Limits {
    /// No server limits beyond the scenario's own validation: for the members a search adds
    /// between the ends of its range, which were held to the server's limits when the study
    /// was created.
    pub fn scenario_only() -> Limits {
        Limits {
            max_cells: super::validate::MAX_CELLS,
            max_snapshots: usize::MAX,
            max_job_seconds: f64::INFINITY,
            solver_threads: 1,
        }
    }

    /// The problems of a valid scenario under these limits, with pointers into the scenario.
    pub fn problems(&self, s: &Scenario) -> Vec<FieldError> {
        let mut problems = Vec::new();
        let cells = s.domain.cells_x.saturating_mul(s.domain.cells_y);
        if cells > self.max_cells {
            problems.push(problem(
                "/domain",
                format!(
                    "cells_x × cells_y = {cells} exceeds this server's limit of {} cells",
                    self.max_cells
                ),
            ));
        }
        let (end, interval) = (s.schedule.end_time_s, s.schedule.snapshot_interval_s);
        if interval > 0.0 && end.is_finite() {
            let snapshots = (end / interval).floor() + 1.0;
            if snapshots > self.max_snapshots as f64 {
                problems.push(problem(
                    "/schedule/snapshot_interval_s",
                    format!(
                        "end_time_s / snapshot_interval_s + 1 = {snapshots} snapshots exceeds this server's limit of {}",
                        self.max_snapshots
                    ),
                ));
            }
        }
        match cap_problem(s) {
            Some(p) => problems.push(p),
            None => problems.extend(step_count_problem(s)),
        }
        if problems.is_empty() {
            problems.extend(self.cost_problems(s));
        }
        problems
    }

    /// A run estimated to take longer than `max_job_seconds`, or whose obstacle set-up
    /// exceeds [`MAX_SETUP_S`]: one problem per member that drives the cost.
    fn cost_problems(&self, s: &Scenario) -> Vec<FieldError> {
        let e = CostEstimate::of(s, self.solver_threads.max(1));
        let mut problems = Vec::new();
        if e.setup_seconds > MAX_SETUP_S {
            problems.push(problem(
                "/obstacles",
                format!(
                    "rasterising the obstacles would take about {:.3e} s (cells_x × cells_y = {} times {} obstacle edges), more than {MAX_SETUP_S} s: use fewer polygon vertices or a coarser grid",
                    e.setup_seconds, e.cells, obstacle_edges(s)
                ),
            ));
        }
        if e.estimated_seconds <= self.max_job_seconds {
            return problems;
        }
        let coarse = if e.convergence_levels.is_empty() {
            String::new()
        } else {
            format!(
                ", {:.3e} s of it on the {} coarse convergence grid(s)",
                e.convergence_seconds,
                e.convergence_levels.len()
            )
        };
        let over = format!(
            "the run is estimated at {:.3e} s of wall time ({:.3e} steps of {:.3e} s on {} cells, {} solver thread(s){coarse}), more than this server's limit of {} s (CHUTEFLOW_MAX_JOB_SECONDS)",
            e.estimated_seconds,
            e.estimated_steps,
            e.time_step_s,
            e.cells,
            e.solver_threads,
            self.max_job_seconds
        );
        problems.push(problem("/domain", format!("{over}: use fewer cells")));
        problems.push(problem(
            "/schedule/end_time_s",
            format!("{over}: simulate a shorter time"),
        ));
        if !e.convergence_levels.is_empty() {
            problems.push(problem(
                "/numerics/convergence_levels",
                format!("{over}: use fewer convergence levels"),
            ));
        }
        let cap = s.numerics.max_time_step_s;
        if cap.is_some_and(|cap| cap <= e.time_step_s) {
            problems.push(problem(
                "/numerics/max_time_step_s",
                format!("{over}: this cap sets the time step; use a larger cap or null"),
            ));
        }
        let deposit_cap = s.numerics.deposit_max_time_step_s;
        if deposit_phase_s(s) > 0.0
            && deposit_cap.is_some_and(|cap| cap <= e.deposit_time_step_s && cap < e.time_step_s)
        {
            problems.push(problem(
                "/numerics/deposit_max_time_step_s",
                format!(
                    "{over}: this cap sets the time step after the drainage start; use a larger cap or null"
                ),
            ));
        }
        problems
    }
}

/// Parses and validates a scenario and checks it against `limits`: the scenario, or every
/// problem with its pointer into the scenario JSON.
pub fn accept(json: &serde_json::Value, limits: &Limits) -> Result<Scenario, Vec<FieldError>> {
    let scenario = super::parse_scenario(json)
        .map_err(|e| super::validate::cite_server_limit(e.0, json, limits.max_cells))?;
    let problems = limits.problems(&scenario);
    if problems.is_empty() {
        Ok(scenario)
    } else {
        Err(problems)
    }
}

fn problem(pointer: &str, reason: String) -> FieldError {
    FieldError::new(pointer, reason)
}

/// A time-step cap so small that its phase alone needs more than [`MAX_STEPS`] steps.
fn cap_problem(s: &Scenario) -> Option<FieldError> {
    let caps = [
        (
            "max_time_step_s",
            s.numerics.max_time_step_s,
            s.schedule.end_time_s,
            "end_time_s",
        ),
        (
            "deposit_max_time_step_s",
            s.numerics.deposit_max_time_step_s,
            deposit_phase_s(s),
            "(end_time_s - drain_start_s)",
        ),
    ];
    caps.into_iter().find_map(|(field, cap, span, span_name)| {
        let steps = cap.map_or(0.0, |cap| span / cap);
        (steps > MAX_STEPS).then(|| {
            problem(
                &format!("/numerics/{field}"),
                format!(
                    "{span_name} / {field} = {steps:.3e} steps exceeds {MAX_STEPS:e}; use a larger cap or null"
                ),
            )
        })
    })
}

/// Near ζ1, ν (2.11) grows without bound and the explicit viscous limit shrinks the step:
/// a run that would need more than [`MAX_STEPS`] steps is refused rather than left running.
fn step_count_problem(s: &Scenario) -> Option<FieldError> {
    let dt = TimeSteps::of(s);
    let steps = dt.steps_to_end(s);
    if !(steps.is_nan() || steps > MAX_STEPS) {
        return None;
    }
    let StepLimits { cfl_s, viscous_s } = dt.limits;
    let (pointer, cause) = if viscous_s <= cfl_s {
        (
            "/slope_deg",
            format!(
                "the viscous time-step limit is {viscous_s:.3e} s at this slope (ν of (2.11) grows without bound towards zeta1); choose a slope further from zeta1 or coarser cells"
            ),
        )
    } else {
        (
            "/domain",
            format!(
                "the CFL time step is {cfl_s:.3e} s; use coarser cells or a shorter end_time_s"
            ),
        )
    };
    Some(problem(
        pointer,
        format!(
            "the run would need about {steps:.3e} time steps to end_time_s, more than {MAX_STEPS:e}: {cause}"
        ),
    ))
}

#[cfg(test)]
mod tests;
