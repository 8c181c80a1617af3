//! The refined answer of a small obstacle case lies within the grid uncertainty of the
//! uniform one (issue 29, target "3b"): the uniform grid with `numerics.convergence_levels`
//! 3 gives each reading's finest value f1 and its GCI (Roache, `src/run/convergence.rs`); the
//! same case on the middle grid with `numerics.refinement: "obstacles"` (patches refined by 2,
//! so the obstacle sees the finest grid's cells) must read within f1 ± GCI·|f1|.

use std::ops::ControlFlow;

use chuteflow::run::convergence::{ConvergenceStatus, MetricConvergence};
use chuteflow::run::{Advance, Progress, Run, RunResult, attach_convergence};
use chuteflow::scenario::{Scenario, parse_scenario};
use chuteflow::solver::CpuLevel;

/// The paper's supercritical inflow (35°, Fr 2.35) on a 0.6 × 0.2 m plane with the 3 × 8 cm
/// block at x = 0.2 m, fed for 3 s without drainage; `cells_x` × `cells_y` cells. The flux
/// (the contact-preserving one, whose readings converge monotonically here) and the
/// refinement are set explicitly: the defaults may change.
fn case(cells_x: usize, cells_y: usize, refinement: &str, levels: u32) -> Scenario {
    parse_scenario(&serde_json::json!({
        "domain": { "length_m": 0.6, "width_m": 0.2, "cells_x": cells_x, "cells_y": cells_y },
        "obstacles": [{ "type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08 }],
        "schedule": { "end_time_s": 3.0, "drain_start_s": null, "snapshot_interval_s": 0.75 },
        "numerics": {
            "max_time_step_s": null,
            "flux": "central_upwind_contact",
            "refinement": refinement,
            "convergence_levels": levels
        }
    }))
    .unwrap()
}

/// Runs `s` to its end and its coarse grids, if any.
fn run(s: &Scenario) -> RunResult {
    let mut run = Run::new(s, 2).unwrap();
    while !matches!(run.advance().unwrap(), Advance::Finished) {}
    let mut result = run.finish();
    let go = |_, _: &Progress| ControlFlow::Continue(());
    attach_convergence(s, &mut result, 2, CpuLevel::Generic, go).unwrap();
    result
}

/// Uniform 384 × 128 (1.56 mm cells, coarsest 96 × 32) with three levels against 192 × 64
/// refined by 2 around the block. Measured (uniform f1 [p, GCI]; refined; refined − f1):
///
/// | reading | uniform f1 | p | GCI | refined | off by |
/// |---|---|---|---|---|---|
/// | dead zone (m) | 0.072975 | 1.75 | 3.9 % | 0.073058 | +0.11 % |
/// | stagnation thickness (m) | 0.0096093 | 1.27 | 4.7 % | 0.0095986 | −0.11 % |
/// | steady force F_x (N) | 0.122470 | 1.18 | 3.3 % | 0.122428 | −0.03 % |
/// | peak force F_x (N) | 0.122470 | 1.18 | 3.3 % | 0.122428 | −0.03 % |
/// | run-up (m) | 0.017175 | 0.45 | 8.9 % | 0.017214 | +0.22 % |
///
/// So the refined run is within a tenth of each band (the peak equals the steady force: fed
/// without drainage, the load still grows at the end). The vacuum is left out: it has not
/// closed inside the plane on the finest uniform grid by 3 s (`missing`). About 7 s for the
/// uniform levels and 6 s for the refined run in release on 2 threads.
#[test]
fn refined_readings_lie_in_the_uniform_gci_band() {
    let uniform = run(&case(384, 128, "none", 3));
    let refined = run(&case(192, 64, "obstacles", 1));
    let c = uniform.convergence.as_ref().expect("three levels");
    let steady = refined.steady.as_ref().expect("a steady state");
    let (load, o) = (&refined.loads[0], &c.obstacles[0]);
    let readings: [(&str, &MetricConvergence, Option<f64>); 5] = [
        (
            "dead zone",
            &c.metrics.dead_zone_length_m,
            steady.dead_zone_length_m,
        ),
        (
            "stagnation",
            &c.metrics.stagnation_thickness_m,
            steady.stagnation_thickness_m,
        ),
        ("force_x", &o.force_x_n, Some(load.force_x_n)),
        ("peak force_x", &o.peak_force_x_n, Some(load.peak_force_x_n)),
        ("run-up", &o.max_run_up_m, load.max_run_up_m),
    ];
    for (name, m, refined) in readings {
        eprintln!(
            "{name}: uniform {:?}, p {:?}, GCI {:?}; refined {refined:?}",
            m.values, m.observed_order, m.gci_fine
        );
        assert_eq!(m.status, ConvergenceStatus::Monotone, "{name}: {m:?}");
        let (f1, gci) = (m.values[0].unwrap(), m.gci_fine.unwrap());
        let refined = refined.unwrap_or_else(|| panic!("{name}: no refined value"));
        assert!(
            (refined - f1).abs() <= gci * f1.abs(),
            "{name}: refined {refined} outside {f1} ± {gci} × |f1|"
        );
    }
}
