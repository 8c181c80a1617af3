//! Static-tile skipping changes no result: a run through drainage, with a deposit at rest
//! around the obstacle, gives exactly the same fields with the skipping on and off, while
//! the skipping saves a good part of the work once the material stops.

use chuteflow::scenario::Scenario;
use chuteflow::solver::config::Drainage;
use chuteflow::solver::{Real, Solver};

/// Fields of the paper's supercritical case on a 200 × 60 grid (1 cm cells), CFL-limited
/// steps, drainage at 2.5 s: sampled every second to 8 s; and the skipped fraction of the
/// cell-steps.
fn run<R: Real>(skipping: bool, threads: usize) -> (Vec<Vec<f32>>, f64) {
    let mut scenario = Scenario::default();
    scenario.domain.cells_x = 200;
    scenario.domain.cells_y = 60;
    let mut cfg = scenario.solver_config();
    cfg.numerics.max_time_step_s = None;
    // Bare CFL steps (large ones after drainage): a quick test; the dt rule does not matter.
    cfg.numerics.deposit_max_time_step_s = None;
    cfg.drainage = Some(Drainage {
        start_s: 2.5,
        duration_s: 0.5,
    });
    let mut s = Solver::<R>::with_threads(&cfg, threads).unwrap();
    s.set_static_tile_skipping(skipping);
    let mut samples = Vec::new();
    for t in 1..=8 {
        while s.time_s() < t as f64 {
            s.step_until(t as f64).unwrap();
        }
        let f = s.fields();
        samples.push([f.h, f.u, f.v].concat());
    }
    let cell_steps = s.steps() as f64 * s.cells() as f64;
    (samples, s.skipped_cell_steps() as f64 / cell_steps)
}

fn same_with_and_without<R: Real>(threads: usize) -> f64 {
    let (full, none_skipped) = run::<R>(false, threads);
    let (skipped, fraction) = run::<R>(true, threads);
    assert_eq!(none_skipped, 0.0);
    for (t, (a, b)) in full.iter().zip(&skipped).enumerate() {
        let differ = a.iter().zip(b).filter(|(x, y)| x != y).count();
        assert_eq!(differ, 0, "t = {} s: {differ} values differ", t + 1);
    }
    fraction
}

/// f32 fields on two threads and f64 on one: the same values, and > 10 % skipped (21–30 %
/// measured).
#[test]
fn skipping_static_tiles_changes_nothing() {
    for (precision, fraction) in [
        ("f32, 2 threads", same_with_and_without::<f32>(2)),
        ("f64, 1 thread", same_with_and_without::<f64>(1)),
    ] {
        eprintln!(
            "{precision}: {:.1} % of cell-steps skipped",
            100.0 * fraction
        );
        assert!(fraction > 0.1, "{precision}: skipped only {fraction}");
    }
}
