//! The coarse grids of `numerics.convergence_levels`: running them after the scenario's own
//! grid, and the `convergence` result group built from every grid's result.
//!
//! Each coarse grid is the scenario with `cells_x / 2^k` × `cells_y / 2^k` cells
//! ([`Scenario::coarsened`]), run by the same [`Run`] as a job of that scenario would be, so
//! its values are exactly those of a separate single-grid job. Coarse runs are cheap (a
//! quarter of the fine run's cell-steps at most), so they are not checkpointed: a job
//! interrupted while they run resumes its finished fine run from the checkpoint and runs
//! them again.

use std::ops::ControlFlow;

use super::convergence::{
    Convergence, ConvergenceMetrics, LevelResult, MetricConvergence, ObstacleConvergence,
    REFINEMENT_RATIO,
};
use super::report::{LoadResult, Progress, RunResult};
use super::stepper::{Advance, Run};
use crate::scenario::Scenario;
use crate::solver::{CpuLevel, CpuLevelError, SolverError};

/// The four quantities of one grid's result, in [`ConvergenceMetrics`] order.
fn quantities(r: &RunResult) -> [Option<f64>; 4] {
    let steady = r.steady.as_ref();
    [
        steady.and_then(|s| s.dead_zone_length_m),
        steady.and_then(|s| s.vacuum_length_m),
        steady.and_then(|s| s.stagnation_thickness_m),
        r.deposit.far_field_thickness_m,
    ]
}

/// Each obstacle's loads and run-up assessed over the grids (issue 29: the design loads get an
/// uncertainty like the flow's lengths): `loads` holds every grid's `loads` entries, finest
/// first. An obstacle absent on a grid, or a run-up the flow never reached there, is a
/// missing value (status `missing`).
pub fn obstacle_convergence(loads: &[&[LoadResult]]) -> Vec<ObstacleConvergence> {
    let obstacles = loads.iter().map(|l| l.len()).max().unwrap_or(0);
    (0..obstacles)
        .map(|k| {
            let assess = |of: fn(&LoadResult) -> Option<f64>| {
                let values: Vec<Option<f64>> =
                    loads.iter().map(|l| l.get(k).and_then(of)).collect();
                MetricConvergence::assess(&values)
            };
            ObstacleConvergence {
                index: loads[0].get(k).map_or(k, |l| l.index),
                force_x_n: assess(|l| Some(l.force_x_n)),
                force_magnitude_n: assess(|l| Some(l.force_x_n.hypot(l.force_y_n))),
                peak_force_x_n: assess(|l| Some(l.peak_force_x_n)),
                max_run_up_m: assess(|l| l.max_run_up_m),
            }
        })
        .collect()
}

impl Convergence {
    /// The group from the results of `scenario`'s grids, finest first (2 or 3 of them).
    pub fn of(scenario: &Scenario, results: &[&RunResult]) -> Convergence {
        let grids = scenario.convergence_grids();
        let levels = grids
            .iter()
            .zip(results)
            .map(|(g, r)| {
                let (dx_m, dy_m) = g.domain.cell_size_m();
                LevelResult {
                    cells_x: g.domain.cells_x,
                    cells_y: g.domain.cells_y,
                    dx_m,
                    dy_m,
                    steps: r.run.steps,
                    wall_time_s: r.run.wall_time_s,
                }
            })
            .collect();
        let per_grid: Vec<[Option<f64>; 4]> = results.iter().map(|r| quantities(r)).collect();
        let loads: Vec<&[LoadResult]> = results.iter().map(|r| &r.loads[..]).collect();
        let metric = |q: usize| {
            let values: Vec<Option<f64>> = per_grid.iter().map(|v| v[q]).collect();
            MetricConvergence::assess(&values)
        };
        Convergence {
            refinement_ratio: REFINEMENT_RATIO,
            levels,
            metrics: ConvergenceMetrics {
                dead_zone_length_m: metric(0),
                vacuum_length_m: metric(1),
                stagnation_thickness_m: metric(2),
                far_field_thickness_m: metric(3),
            },
            obstacles: obstacle_convergence(&loads),
        }
    }
}

/// Why the coarse grids did not all run to their end.
#[derive(Debug, thiserror::Error)]
pub enum LevelError {
    /// The caller asked to stop (cancellation or shutdown).
    #[error("stopped")]
    Stopped,
    #[error("convergence grid {level} ({cells_x} × {cells_y} cells): {source}")]
    Solver {
        level: usize,
        cells_x: usize,
        cells_y: usize,
        source: SolverError,
    },
    #[error(transparent)]
    CpuLevel(#[from] CpuLevelError),
}

/// Runs the coarse grids of `scenario` (none with `convergence_levels` 1) to their ends,
/// calling `tick(level, progress)` between [`Run::advance`] calls (level 1 is the grid
/// coarser by 2); `tick` breaks to stop. Their results, coarser last.
pub fn run_coarse(
    scenario: &Scenario,
    threads: usize,
    cpu_level: CpuLevel,
    mut tick: impl FnMut(usize, &Progress) -> ControlFlow<()>,
) -> Result<Vec<RunResult>, LevelError> {
    let mut results = Vec::new();
    for (level, grid) in scenario.convergence_grids().iter().enumerate().skip(1) {
        let solver = |source| LevelError::Solver {
            level,
            cells_x: grid.domain.cells_x,
            cells_y: grid.domain.cells_y,
            source,
        };
        let mut run = Run::new(grid, threads).map_err(solver)?;
        run.set_cpu_level(cpu_level)?;
        loop {
            if tick(level, &run.progress()).is_break() {
                return Err(LevelError::Stopped);
            }
            if let Advance::Finished = run.advance().map_err(solver)? {
                break;
            }
        }
        results.push(run.finish());
    }
    Ok(results)
}

/// Runs the coarse grids and attaches the `convergence` group to the fine grid's result
/// (nothing with `convergence_levels` 1). The one path of the service and the commands.
pub fn attach_convergence(
    scenario: &Scenario,
    fine: &mut RunResult,
    threads: usize,
    cpu_level: CpuLevel,
    tick: impl FnMut(usize, &Progress) -> ControlFlow<()>,
) -> Result<(), LevelError> {
    if scenario.numerics.convergence_levels <= 1 {
        return Ok(());
    }
    let coarse = run_coarse(scenario, threads, cpu_level, tick)?;
    let all: Vec<&RunResult> = std::iter::once(&*fine).chain(&coarse).collect();
    let convergence = Convergence::of(scenario, &all);
    let named = convergence.named();
    let gcis = named.iter().map(|(name, c)| (name.as_str(), c.gci_fine));
    fine.warnings
        .extend(crate::scenario::warnings::of_gci(gcis));
    fine.convergence = Some(convergence);
    Ok(())
}

/// The progress of a whole job from that of its grid `level`: each grid weighs its share of
/// the estimated cost (`shares`, finest first, from
/// [`CostEstimate::level_shares`](crate::scenario::plan::CostEstimate::level_shares)); the
/// ETA scales the grid's own to the work left on every grid.
pub fn overall_progress(shares: &[f64], level: usize, p: Progress) -> Progress {
    if shares.len() <= 1 {
        return p;
    }
    let here = shares[level];
    let fraction = (p.percent / 100.0).clamp(0.0, 1.0);
    let done = shares[..level].iter().sum::<f64>() + here * fraction;
    let left_here = here * (1.0 - fraction);
    Progress {
        percent: (100.0 * done).clamp(0.0, 100.0),
        eta_s: p
            .eta_s
            .filter(|_| left_here > 0.0)
            .map(|eta| eta * (1.0 - done).max(0.0) / left_here),
        ..p
    }
}

#[cfg(test)]
mod tests;
