//! The cost estimate and the limits.

use super::*;
use crate::scenario::PAPER_MAX_TIME_STEP_S;

/// The paper's supercritical case with the paper's time-step cap, on the uniform grid.
fn paper() -> Scenario {
    let mut s = Scenario::default();
    s.numerics.max_time_step_s = Some(PAPER_MAX_TIME_STEP_S);
    s.numerics.refinement = crate::scenario::RefinementSpec::None;
    s
}

/// Refined (the default), a step also updates each patch's 2 × 2 fine cells per base cell,
/// twice where CFL-limited and once where a cap binds on both levels (the paper's 1e-4 s
/// at 1200 × 360: the fine grid's CFL step is larger): the estimate counts them, and the
/// steps stay the base grid's.
#[test]
fn refined_estimate_counts_the_fine_updates() {
    let uniform = CostEstimate::of(&paper(), 2);
    let mut s = paper();
    s.numerics.refinement = crate::scenario::NumericsSpec::default().refinement;
    let patches = s.refinement_patches();
    assert_eq!(patches.len(), 1, "{patches:?}");
    let (nx, ny) = patches[0].size();
    let e = CostEstimate::of(&s, 2);
    assert_eq!(e.cells, uniform.cells);
    assert_eq!(e.cell_updates_per_step, uniform.cells + 4 * nx * ny);
    assert_eq!(e.estimated_steps, uniform.estimated_steps);
    let grid = (s.domain.cells_x, s.domain.cells_y);
    let secs = e.estimated_seconds - e.setup_seconds;
    let expected = e.estimated_steps * base_step_s(grid, &patches, 1, 2);
    assert!(
        (secs - expected).abs() < 1e-9 * secs,
        "{secs} vs {expected}"
    );
    assert!(secs > uniform.estimated_seconds - uniform.setup_seconds);
    // CFL-limited before drainage: two sub-steps. Under the deposit cap of 3e-4 s: two at
    // 1200 × 360 (the fine grid's CFL step, 2.9e-4 s, is below the cap), one at 600 × 180
    // (5.7e-4 s, above it).
    s.numerics.max_time_step_s = None;
    s.schedule.drain_start_s = Some(0.5 * s.schedule.end_time_s);
    let dt = TimeSteps::of(&s);
    assert_eq!(dt.patch_sub_steps, [2, 2]);
    let e = CostEstimate::of(&s, 2);
    assert_eq!(e.cell_updates_per_step, uniform.cells + 8 * nx * ny);
    assert_eq!(e.deposit_cell_updates_per_step, e.cell_updates_per_step);
    (s.domain.cells_x, s.domain.cells_y) = (600, 180);
    let (nx, ny) = s.refinement_patches()[0].size();
    let dt = TimeSteps::of(&s);
    assert_eq!(dt.patch_sub_steps, [2, 1]);
    assert_eq!(dt.deposit_dt_s, 3e-4);
    let e = CostEstimate::of(&s, 2);
    assert_eq!(e.cell_updates_per_step, s.cells() + 8 * nx * ny);
    assert_eq!(e.deposit_cell_updates_per_step, s.cells() + 4 * nx * ny);
    let [fed, deposit] = dt.phase_steps(&s).map(f64::ceil);
    let patches = s.refinement_patches();
    let grid = (600, 180);
    let secs = e.estimated_seconds - e.setup_seconds;
    let expected =
        fed * base_step_s(grid, &patches, 2, 2) + deposit * base_step_s(grid, &patches, 1, 2);
    assert!(
        (secs - expected).abs() < 1e-9 * secs,
        "{secs} vs {expected}"
    );
    let updates =
        e.cell_updates_per_step as f64 * fed + e.deposit_cell_updates_per_step as f64 * deposit;
    assert!((e.throughput_cell_steps_per_s - updates / secs).abs() < 1e-6 * updates / secs);
}

#[test]
fn paper_case_estimate() {
    let e = CostEstimate::of(&paper(), 2);
    // The paper's cap of 1e-4 s binds at 1200 × 360: 6e5 steps of 432 000 cells.
    assert_eq!(e.estimated_steps, 600_000.0);
    let secs = e.estimated_seconds - e.setup_seconds;
    let step = 360.0 * (ROW_UPDATE_S + 1200.0 * CELL_UPDATE_S) / (2.0 * THREAD_EFFICIENCY);
    assert!((secs - 6e5 * step).abs() < 1e-6, "{secs}");
    assert!(e.convergence_levels.is_empty() && e.convergence_seconds == 0.0);
    assert_eq!(e.level_shares(), vec![1.0]);
}

/// The paper's case with three levels: the 1e-4 s cap binds on every grid (the CFL step
/// of the coarsest, 6.67 mm cells, is still larger), so each coarse level takes the fine
/// run's steps on a quarter of the cells: 1/4 and 1/16, not 1/8 and 1/64.
#[test]
fn capped_coarse_levels_cost_a_quarter() {
    let mut s = paper();
    s.numerics.convergence_levels = 3;
    let e = CostEstimate::of(&s, 2);
    let fine = CostEstimate::of(&paper(), 2);
    let [half, quarter] = e.convergence_levels[..] else {
        panic!("{e:?}")
    };
    assert_eq!((half.cells_x, half.cells_y), (600, 180));
    assert_eq!((quarter.cells_x, quarter.cells_y), (300, 90));
    assert_eq!(half.estimated_steps, 600_000.0);
    assert_eq!(quarter.estimated_steps, 600_000.0);
    assert!((half.relative_cost - 0.25).abs() < 1e-12, "{half:?}");
    assert!(
        (quarter.relative_cost - 0.0625).abs() < 1e-12,
        "{quarter:?}"
    );
    let extra = e.estimated_seconds - fine.estimated_seconds;
    assert!((extra - e.convergence_seconds).abs() < 1e-9 * e.estimated_seconds);
    // The same steps on a quarter and a sixteenth of the cells, but in shorter rows, which
    // cost more per cell: above the cell-steps' 0.3125.
    let step = |nx, ny| base_step_s((nx, ny), &[], 2, 2);
    let expected = (step(600, 180) + step(300, 90)) / step(1200, 360);
    let share = e.convergence_seconds / (fine.estimated_seconds - fine.setup_seconds);
    assert!((share - expected).abs() < 1e-3, "{share} vs {expected}");
    assert!(share > 0.3125 + 0.01, "{share}");
    let shares = e.level_shares();
    assert!(
        (shares.iter().sum::<f64>() - 1.0).abs() < 1e-12,
        "{shares:?}"
    );
}

/// CFL-limited (no cap at all): the coarse step doubles with the cell size, so the levels
/// cost 1/8 and 1/64 of the fine run (up to the rounding of the step counts).
#[test]
fn cfl_limited_coarse_levels_cost_an_eighth() {
    let mut s = paper();
    s.numerics.max_time_step_s = None;
    s.numerics.deposit_max_time_step_s = None;
    s.numerics.convergence_levels = 3;
    let e = CostEstimate::of(&s, 2);
    let [half, quarter] = e.convergence_levels[..] else {
        panic!("{e:?}")
    };
    assert!((half.time_step_s / e.time_step_s - 2.0).abs() < 1e-12);
    assert!((half.relative_cost - 1.0 / 8.0).abs() < 1e-4, "{half:?}");
    assert!(
        (quarter.relative_cost - 1.0 / 64.0).abs() < 1e-4,
        "{quarter:?}"
    );
}

/// The job-time limit counts the coarse levels: a run that fits alone is refused with
/// them, and the problem names convergence_levels.
#[test]
fn job_limit_counts_the_coarse_levels() {
    let mut s = paper();
    let fine = CostEstimate::of(&s, 2).estimated_seconds;
    let limits = Limits {
        max_cells: usize::MAX,
        max_snapshots: usize::MAX,
        max_job_seconds: fine * 1.1,
        solver_threads: 2,
    };
    assert!(limits.problems(&s).is_empty());
    s.numerics.convergence_levels = 2;
    let pointers: Vec<String> = limits.problems(&s).into_iter().map(|p| p.pointer).collect();
    assert!(
        pointers.contains(&"/numerics/convergence_levels".to_string()),
        "{pointers:?}"
    );
}

/// CFL-limited before drainage, the default deposit cap (3e-4 s) after it: the cap binds on
/// both grids (the paper grid's CFL step is above it), so the deposit phase costs a coarse
/// grid a quarter of the fine grid's and the fed phase an eighth: in between overall.
#[test]
fn a_binding_deposit_cap_counts_at_its_own_step() {
    let mut s = paper();
    s.numerics.max_time_step_s = None;
    s.numerics.convergence_levels = 2;
    let e = CostEstimate::of(&s, 2);
    assert_eq!(e.deposit_time_step_s, 3e-4);
    assert!(e.time_step_s > 3e-4, "{e:?}");
    // 45 s fed at the CFL step, 15 s of deposit at the cap, whole steps in each.
    assert_eq!(
        e.estimated_steps,
        (45.0 / e.time_step_s).ceil() + (15.0_f64 / 3e-4).ceil()
    );
    let half = e.convergence_levels[0];
    assert_eq!(half.deposit_time_step_s, 3e-4);
    assert_eq!(
        half.estimated_steps,
        (45.0 / half.time_step_s).ceil() + (15.0_f64 / 3e-4).ceil()
    );
    assert!(
        half.relative_cost > 0.125 + 0.01 && half.relative_cost < 0.25,
        "{half:?}"
    );
}
