//! Time-step convergence of the far-field deposit (`docs/performance.md`, target 4):
//! the paper's supercritical inflow (35°, Fr 2.35) on an obstacle-free 2 m plane, drained at
//! 0.2 s over 0.5 s, to rest at 15 s, for several time-step rules and two grids.
//!
//!     cargo run --release --example deposit_dt
//!
//! Prints the median deposit over x in [0.25 L, 0.9 L] (the far-field measure of the
//! diagnostics) for each rule, relative to the 1e-4 s cap (the paper's step).

use chuteflow::scenario::{InitialSpec, Scenario};
use chuteflow::solver::Solver;

/// (name, max_time_step_s, deposit_max_time_step_s, cfl)
const RULES: [(&str, Option<f64>, Option<f64>, f64); 8] = [
    ("CFL 0.25 (bare)", None, None, 0.25),
    ("CFL 0.125 (bare)", None, None, 0.125),
    ("CFL + 5e-4 s from drainage", None, Some(5e-4), 0.25),
    (
        "CFL + 3e-4 s from drainage (default)",
        None,
        Some(3e-4),
        0.25,
    ),
    ("CFL + 2e-4 s from drainage", None, Some(2e-4), 0.25),
    ("cap 1e-3 s", Some(1e-3), None, 0.25),
    ("cap 3e-4 s", Some(3e-4), None, 0.25),
    ("cap 3e-5 s", Some(3e-5), None, 0.25),
];

fn deposit(cells_x: usize, cap: Option<f64>, deposit_cap: Option<f64>, cfl: f64) -> (f64, u64) {
    let mut s = Scenario::default();
    s.obstacles.clear();
    s.domain.cells_x = cells_x;
    s.domain.cells_y = 4;
    s.initial = InitialSpec::UniformFlow;
    s.schedule.drain_start_s = Some(0.2);
    s.schedule.drain_duration_s = 0.5;
    let mut cfg = s.solver_config();
    cfg.numerics.max_time_step_s = cap;
    cfg.numerics.deposit_max_time_step_s = deposit_cap;
    cfg.numerics.cfl = cfl;
    let mut solver = Solver::<f32>::new(&cfg).expect("valid configuration");
    while solver.time_s() < 15.0 - 1e-9 {
        solver.step_until(15.0).expect("finite run");
    }
    let f = solver.fields();
    let mut far: Vec<f64> = (cells_x / 4..cells_x * 9 / 10)
        .map(|i| f.h[cells_x + i] as f64)
        .collect();
    far.sort_by(f64::total_cmp);
    (far[far.len() / 2], solver.steps())
}

fn main() {
    for cells_x in [300, 600] {
        let (reference, _) = deposit(cells_x, Some(1e-4), None, 0.25);
        println!(
            "{cells_x} cells ({:.2} mm): 1e-4 s cap {:.4} mm",
            2000.0 / cells_x as f64,
            reference * 1e3
        );
        for (name, cap, deposit_cap, cfl) in RULES {
            let (h, steps) = deposit(cells_x, cap, deposit_cap, cfl);
            println!(
                "  {name:<38} {:.4} mm  {:+6.2} %  {steps:>7} steps",
                h * 1e3,
                100.0 * (h / reference - 1.0)
            );
        }
    }
}
