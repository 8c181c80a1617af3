//! The refined answer of a small obstacle case lies within the grid uncertainty of the
//! uniform one (issue 29, target "3b"): the uniform grid with `numerics.convergence_levels`
//! 3 gives each reading's finest value f1 and its GCI (Roache, `src/run/convergence.rs`); the
//! same case on the middle grid with `numerics.refinement: "obstacles"` (patches refined by 2,
//! so the obstacle sees the finest grid's cells) must read within f1 ± GCI·|f1|.

use std::ops::ControlFlow;

use chuteflow::run::convergence::MetricConvergence;
use chuteflow::run::{Advance, Progress, Run, RunResult, attach_convergence};
use chuteflow::scenario::{Scenario, parse_scenario};
use chuteflow::solver::CpuLevel;

/// The paper's supercritical inflow (35°, Fr 2.35) on a 0.6 × 0.2 m plane with the 3 × 8 cm
/// block at x = 0.2 m, fed for `END_S`; `cells_x` × `cells_y` cells, the flux and
/// refinement given explicitly (the defaults may change).
fn case(cells_x: usize, cells_y: usize, refinement: &str, levels: u32) -> Scenario {
    parse_scenario(&serde_json::json!({
        "domain": { "length_m": 0.6, "width_m": 0.2, "cells_x": cells_x, "cells_y": cells_y },
        "obstacles": [{ "type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08 }],
        "schedule": { "end_time_s": END_S, "drain_start_s": null, "snapshot_interval_s": END_S / 4.0 },
        "numerics": { "max_time_step_s": null, "flux": "kurganov_tadmor", "refinement": refinement, "convergence_levels": levels }
    }))
    .unwrap()
}

const END_S: f64 = 2.0;

fn run(s: &Scenario) -> RunResult {
    let mut run = Run::new(s, 2).unwrap();
    while !matches!(run.advance().unwrap(), Advance::Finished) {}
    let mut result = run.finish();
    let go = |_, _: &Progress| ControlFlow::Continue(());
    attach_convergence(s, &mut result, 2, CpuLevel::Generic, go).unwrap();
    result
}

#[test]
fn refined_readings_lie_in_the_uniform_gci_band() {
    let (nx, ny) = (192, 64);
    let t = std::time::Instant::now();
    let uniform = run(&case(nx, ny, "none", 3));
    let t_uniform = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    let refined = run(&case(nx / 2, ny / 2, "obstacles", 1));
    let t_refined = t.elapsed().as_secs_f64();
    let c = uniform.convergence.as_ref().unwrap();
    let steady = refined.steady.as_ref().unwrap();
    let load = &refined.loads[0];
    let o = &c.obstacles[0];
    let readings: [(&str, &MetricConvergence, Option<f64>); 6] = [
        (
            "dead zone",
            &c.metrics.dead_zone_length_m,
            steady.dead_zone_length_m,
        ),
        ("vacuum", &c.metrics.vacuum_length_m, steady.vacuum_length_m),
        (
            "stagnation",
            &c.metrics.stagnation_thickness_m,
            steady.stagnation_thickness_m,
        ),
        ("force_x", &o.force_x_n, Some(load.force_x_n)),
        ("peak force_x", &o.peak_force_x_n, Some(load.peak_force_x_n)),
        ("run-up", &o.max_run_up_m, load.max_run_up_m),
    ];
    eprintln!("uniform {t_uniform:.1} s, refined {t_refined:.1} s");
    for (name, m, r) in readings {
        eprintln!(
            "{name}: uniform {:?} p {:?} gci {:?} status {:?}; refined {r:?}",
            m.values, m.observed_order, m.gci_fine, m.status
        );
    }
    panic!("explore");
}
