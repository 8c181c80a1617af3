//! The run state machine: drives a solver through a scenario's schedule (snapshots, the
//! diagnostics time series, steady-state and deposit diagnostics, progress, checkpoints)
//! and builds the final result.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use super::checkpoint;

mod fine;
use super::report::{InflowResult, LoadResult, Progress, RunResult, RunStats, Sample, Snapshot};
use crate::scenario::Scenario;
use crate::scenario::plan::Resolution;
use crate::scenario::warnings::{self, Warning};
use crate::solver::diagnostics::{self, FlowDiagnostics};
use crate::solver::loads::ObstacleForce;
use crate::solver::{CpuLevel, CpuLevelError, Fields, Real, Solver, SolverError, SolverState};
use crate::theory;

/// What one call of [`Run::advance`] produced.
#[derive(Debug)]
pub enum Advance {
    /// Steps were taken; nothing to store.
    Running,
    /// A snapshot is due: store it (the time series gained a sample too).
    Snapshot(Box<Snapshot>),
    /// The run is complete; call [`Run::finish`].
    Finished,
}

/// Runner state that must survive a checkpoint besides the solver state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct RunnerState {
    next_snapshot_index: usize,
    next_snapshot_time_s: f64,
    series: Vec<Sample>,
    steady: Option<FlowDiagnostics>,
    /// The forces on the obstacles when `steady` was taken.
    #[serde(default)]
    steady_forces: Vec<ObstacleForce>,
    steps_before: u64,
    wall_before_s: f64,
    finished: bool,
    stopped_when_static: bool,
    /// The peak fields were restarted at `schedule.peaks_from_s` (absent in older
    /// checkpoints: their runs counted from 0).
    #[serde(default)]
    peaks_restarted: bool,
}

/// A run in progress, with f32 fields (the product's precision).
pub type Run = RunOf<f32>;

/// A run in progress with fields of precision `R` (f64 runs serve as the reference for f32).
pub struct RunOf<R> {
    scenario: Scenario,
    solver: Solver<R>,
    state: RunnerState,
    started: Instant,
    steps_at_start: u64,
    /// [`Solver::cell_updates`] at this attempt's start.
    updates_at_start: u64,
    time_at_start_s: f64,
    threads: usize,
}

/// Steps per [`Run::advance`] call at most; keeps cancellation latency well below a second.
const MAX_STEPS_PER_ADVANCE: u64 = 200;
/// Wall-time budget of one [`Run::advance`] call.
const MAX_ADVANCE_WALL: Duration = Duration::from_millis(250);

impl<R: Real> RunOf<R> {
    /// Sets up a run of a validated scenario on `threads` solver threads.
    pub fn new(scenario: &Scenario, threads: usize) -> Result<Self, SolverError> {
        let solver = Solver::<R>::with_threads(&scenario.solver_config(), threads)?;
        let state = RunnerState {
            next_snapshot_index: 0,
            next_snapshot_time_s: 0.0,
            series: Vec::new(),
            steady: None,
            steady_forces: Vec::new(),
            steps_before: 0,
            wall_before_s: 0.0,
            finished: false,
            stopped_when_static: false,
            peaks_restarted: false,
        };
        Ok(RunOf {
            scenario: scenario.clone(),
            solver,
            state,
            started: Instant::now(),
            steps_at_start: 0,
            updates_at_start: 0,
            time_at_start_s: 0.0,
            threads,
        })
    }

    /// Resumes a run from [`Run::checkpoint`] bytes.
    pub fn resume(
        scenario: &Scenario,
        threads: usize,
        checkpoint: &[u8],
    ) -> Result<Self, SolverError> {
        let (meta, fields) = checkpoint::decode(checkpoint)
            .map_err(|why| SolverError::Config(format!("unreadable checkpoint: {why}")))?;
        let (runner, solver_state): (RunnerState, SolverState) = meta;
        let mut run = Self::new(scenario, threads)?;
        run.solver.restore(&solver_state, fields)?;
        run.steps_at_start = run.solver.steps();
        run.updates_at_start = run.solver.cell_updates();
        run.time_at_start_s = run.solver.time_s();
        run.state = runner;
        Ok(run)
    }

    /// Serialises everything needed to resume: solver fields and runner state.
    pub fn checkpoint(&self) -> Vec<u8> {
        let mut runner = self.state.clone();
        runner.wall_before_s = self.wall_time_s();
        runner.steps_before = self.solver.steps();
        let (solver_state, fields) = self.solver.save();
        checkpoint::encode(&(runner, solver_state), &fields)
    }

    /// Runs the solver's sweeps at `level` (results do not depend on it); fails if this CPU
    /// does not support it.
    pub fn set_cpu_level(&mut self, level: CpuLevel) -> Result<(), CpuLevelError> {
        self.solver.set_cpu_level(level)
    }

    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    pub fn solver(&self) -> &Solver<R> {
        &self.solver
    }

    /// Wall time spent solving, including before a resume (s).
    pub fn wall_time_s(&self) -> f64 {
        self.state.wall_before_s + self.started.elapsed().as_secs_f64()
    }

    fn end_time_s(&self) -> f64 {
        self.scenario.schedule.end_time_s
    }

    /// Runs steps until a snapshot is due, the run ends, or the per-call budget is spent.
    pub fn advance(&mut self) -> Result<Advance, SolverError> {
        if self.state.finished {
            return Ok(Advance::Finished);
        }
        let call_start = Instant::now();
        for _ in 0..MAX_STEPS_PER_ADVANCE {
            let t = self.solver.time_s();
            if t + 1e-12 >= self.state.next_snapshot_time_s {
                return Ok(Advance::Snapshot(Box::new(self.take_snapshot())));
            }
            if let Some(start) = self.scenario.schedule.drain_start_s
                && self.state.steady.is_none()
                && t + 1e-12 >= start
            {
                self.take_steady();
            }
            let peaks_from = self.peaks_from_s();
            if !self.state.peaks_restarted && peaks_from > 0.0 && t + 1e-12 >= peaks_from {
                self.solver.reset_peaks();
                self.state.peaks_restarted = true;
            }
            if t + 1e-12 >= self.end_time_s() || self.stop_now_static() {
                return Ok(self.complete());
            }
            // Land exactly on the next event time.
            let mut next_event = self.state.next_snapshot_time_s.min(self.end_time_s());
            if let (Some(start), None) = (self.scenario.schedule.drain_start_s, &self.state.steady)
            {
                next_event = next_event.min(start);
            }
            if !self.state.peaks_restarted && peaks_from > 0.0 {
                next_event = next_event.min(peaks_from);
            }
            self.solver.step_until(next_event)?;
            if call_start.elapsed() > MAX_ADVANCE_WALL {
                break;
            }
        }
        Ok(Advance::Running)
    }

    /// When the peak fields start counting (s): [`Scenario::peaks_window`].
    fn peaks_from_s(&self) -> f64 {
        self.scenario.peaks_window().from_s
    }

    fn stop_now_static(&mut self) -> bool {
        let schedule = &self.scenario.schedule;
        let Some(start) = schedule.drain_start_s else {
            return false;
        };
        let drained = self.solver.time_s() >= start + schedule.drain_duration_s;
        // Checking is O(cells); do it every 50 steps.
        if schedule.stop_when_static
            && drained
            && self.solver.steps().is_multiple_of(50)
            && self.solver.all_static()
        {
            self.state.stopped_when_static = true;
            return true;
        }
        false
    }

    /// The steady state: flow diagnostics and obstacle forces, just before drainage (or at the
    /// end without drainage).
    fn take_steady(&mut self) {
        self.state.steady = Some(self.flow_diagnostics());
        self.state.steady_forces = self.solver.forces().to_vec();
    }

    fn complete(&mut self) -> Advance {
        if self.state.steady.is_none() {
            self.take_steady();
        }
        // Make sure the final state is in the series.
        let t = self.solver.time_s();
        if self.state.series.last().is_none_or(|s| s.time_s < t) {
            let sample = self.sample(&self.solver.fields());
            self.state.series.push(sample);
        }
        self.state.finished = true;
        Advance::Finished
    }

    /// The flow diagnostics, on the finest grid where the run is refined.
    fn flow_diagnostics(&self) -> FlowDiagnostics {
        self.flow_diagnostics_of(&self.solver.fields())
    }

    /// The flow diagnostics of the base grid's `fields`, or of the finest grid where the
    /// run is refined.
    fn flow_diagnostics_of(&self, fields: &Fields) -> FlowDiagnostics {
        let s = &self.solver;
        match (s.finest_fields(), s.finest_diagnostics_context()) {
            (Some(f), Some(ctx)) => diagnostics::flow(&f, &ctx),
            _ => diagnostics::flow(fields, &s.diagnostics_context()),
        }
    }

    /// A time-series sample of the current state, whose base-grid `fields` the caller
    /// already has; its flow diagnostics on the finest grid where the run is refined.
    fn sample(&self, fields: &Fields) -> Sample {
        let b = self.solver.mass_budget();
        let flow = self.flow_diagnostics_of(fields);
        Sample {
            time_s: self.solver.time_s(),
            step: self.solver.steps(),
            flow,
            in_domain_m3: b.in_domain_m3,
            inflow_m3: b.inflow_m3,
            outflow_m3: b.outflow_m3,
            forces: self.solver.forces().to_vec(),
        }
    }

    fn take_snapshot(&mut self) -> Snapshot {
        let fields = self.solver.fields();
        let sample = self.sample(&fields);
        self.state.series.push(sample);
        let snap = Snapshot {
            index: self.state.next_snapshot_index,
            time_s: self.solver.time_s(),
            fields,
            patches: self.field_patches(),
        };
        self.state.next_snapshot_index += 1;
        self.state.next_snapshot_time_s =
            self.state.next_snapshot_index as f64 * self.scenario.schedule.snapshot_interval_s;
        snap
    }

    /// The diagnostics time series so far.
    pub fn series(&self) -> &[Sample] {
        &self.state.series
    }

    /// Progress for status reports.
    pub fn progress(&self) -> Progress {
        let t = self.solver.time_s();
        let end = self.end_time_s();
        let wall = self.started.elapsed().as_secs_f64();
        let updates_here = self.solver.cell_updates() - self.updates_at_start;
        let rate = if wall > 0.0 {
            updates_here as f64 / wall
        } else {
            0.0
        };
        let sim_rate = if wall > 0.0 {
            (t - self.time_at_start_s) / wall
        } else {
            0.0
        };
        Progress {
            time_s: t,
            end_time_s: end,
            step: self.solver.steps(),
            percent: (100.0 * t / end).clamp(0.0, 100.0),
            cell_steps_per_s: rate,
            eta_s: (sim_rate > 0.0).then(|| (end - t).max(0.0) / sim_rate),
            cell_steps: updates_here,
        }
    }

    /// The final state's fields (the deposit at the end of a run).
    pub fn fields(&self) -> Fields {
        self.solver.fields()
    }

    /// The `loads` group: per obstacle, the steady, peak and deposit forces and the run-up.
    fn loads(&self) -> Vec<LoadResult> {
        let drained = self.scenario.schedule.drain_start_s.is_some();
        let now = self.solver.forces();
        let peaks = self.solver.peak_forces();
        (0..peaks.len())
            .map(|index| {
                let steady = self
                    .state
                    .steady_forces
                    .get(index)
                    .copied()
                    .unwrap_or_default();
                let peak = peaks[index];
                let run_up = self.solver.run_up(index);
                LoadResult {
                    index,
                    force_x_n: steady.force_x_n,
                    force_y_n: steady.force_y_n,
                    peak_force_x_n: peak.force_x_n,
                    peak_force_y_n: peak.force_y_n,
                    peak_force_time_s: peak.time_s,
                    deposit_force_x_n: drained.then(|| now[index].force_x_n),
                    deposit_force_y_n: drained.then(|| now[index].force_y_n),
                    max_run_up_m: run_up.map(|r| r.thickness_m),
                    max_run_up_at_m: run_up.map(|r| r.at_m),
                }
            })
            .collect()
    }

    /// Builds the result; call after [`Advance::Finished`].
    pub fn finish(&self) -> RunResult {
        let (h0, u0, froude) = self.scenario.inflow_state();
        let fields = self.solver.fields();
        let ctx = self.solver.diagnostics_context();
        let steps = self.solver.steps();
        let wall = self.wall_time_s();
        let cells = self.solver.cells();
        let theory = theory::predict(&self.scenario.theory_input());
        RunResult {
            inflow: InflowResult {
                thickness_m: h0,
                velocity_m_s: u0,
                froude,
            },
            steady: self.state.steady.clone(),
            deposit: match (
                self.solver.finest_fields(),
                self.solver.finest_diagnostics_context(),
            ) {
                (Some(f), Some(c)) => diagnostics::deposit(&f, &c, self.solver.time_s()),
                _ => diagnostics::deposit(&fields, &ctx, self.solver.time_s()),
            },
            resolution: Some(Resolution::of(&self.scenario, &theory)),
            theory,
            mass_balance: self.solver.mass_budget().into(),
            loads: self.loads(),
            run: RunStats {
                steps,
                cells,
                wall_time_s: wall,
                cell_updates: Some(self.solver.cell_updates()),
                cell_steps_per_s: if wall > 0.0 {
                    self.solver.cell_updates() as f64 / wall
                } else {
                    0.0
                },
                simulated_time_s: self.solver.time_s(),
                stopped_when_static: self.state.stopped_when_static,
                // Of this attempt's steps (a resumed run's solver counts from the resume).
                skipped_cell_fraction: if steps > self.steps_at_start {
                    self.solver.skipped_cell_steps() as f64
                        / (self.solver.cell_updates() - self.updates_at_start) as f64
                } else {
                    0.0
                },
                threads: self.threads,
            },
            convergence: None,
            peaks: Some(self.scenario.peaks_window()),
            warnings: self.warnings(&theory),
        }
    }

    /// The scenario's warnings revised by what the run measured (`not_steady`, a measured
    /// open vacuum).
    fn warnings(&self, theory: &theory::Predictions) -> Vec<Warning> {
        let s = &self.scenario;
        let steady = self.state.steady.as_ref();
        let t = self.solver.time_s();
        let steady_time_s = s.schedule.drain_start_s.map_or(t, |d| d.min(t));
        let before: Vec<&Sample> = self
            .state
            .series
            .iter()
            .filter(|x| x.time_s <= steady_time_s + 1e-9)
            .collect();
        // More than the precursor film trickling out: a share of what came in.
        let reached_outflow = before
            .last()
            .is_some_and(|x| x.outflow_m3 > 0.01 * x.inflow_m3);
        let scenario_warnings = warnings::of_scenario(s, theory);
        let mut w = warnings::of_flow(scenario_warnings, s, steady, reached_outflow);
        let (h0, u0, _) = s.inflow_state();
        let input = match before.as_slice() {
            [.., a, b] => Some(warnings::SteadinessInput {
                steady_time_s,
                samples: [a, b].map(|x| (x.time_s, x.in_domain_m3, x.flow.dead_zone_length_m)),
                inflow_flux_m3_s: h0 * u0 * s.domain.width_m,
            }),
            _ => None,
        };
        w.extend(warnings::of_steadiness(input, steady));
        w
    }
}
