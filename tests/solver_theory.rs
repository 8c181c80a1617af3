//! Issue test 8: at a coarse grid (3.3 mm cells) the simulated steady dead zone agrees with
//! the theory of §7 (figure 20): dead-zone length within 30 % of (7.23), for one supercritical
//! and one subcritical case, run through the same `Run` driver the service uses.

use chuteflow::runner::{Advance, Run, RunResult};
use chuteflow::scenario::{InitialSpec, Scenario, parse_scenario};

fn steady_state(slope_deg: f64, froude: f64, end_time_s: f64) -> RunResult {
    let json = serde_json::json!({
        "name": "coarse theory check",
        "slope_deg": slope_deg,
        "inflow": {"froude": froude},
        "domain": {"length_m": 1.2, "width_m": 0.4, "cells_x": 360, "cells_y": 120},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.5, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08}],
        "schedule": {"end_time_s": end_time_s, "drain_start_s": null, "snapshot_interval_s": end_time_s},
        "initial": {"type": "uniform_flow"},
        "numerics": {"max_time_step_s": null}
    });
    let scenario: Scenario = parse_scenario(&json).unwrap();
    assert_eq!(scenario.initial, InitialSpec::UniformFlow);
    let mut run = Run::new(&scenario, 2).unwrap();
    while !matches!(run.advance().unwrap(), Advance::Finished) {}
    run.finish()
}

fn check(slope_deg: f64, froude: f64, end_time_s: f64) {
    let r = steady_state(slope_deg, froude, end_time_s);
    let steady = r.steady.expect("steady diagnostics");
    let theory = r.theory;
    let length = steady.dead_zone_length_m.expect("a dead zone forms");
    let length_theory = theory.dead_zone_length_m.unwrap();
    let h_stag = steady.stagnation_thickness_m.unwrap();
    let h_corner = steady.corner_thickness_m.unwrap();
    eprintln!(
        "{slope_deg}°, Fr {froude}: dead zone {length:.4} m (theory {length_theory:.4}, {:+.0} %), \
         h_stag {h_stag:.5} m (7.16: {:.5}, {:+.0} %), h_corner {h_corner:.5} m ({:+.0} %)",
        100.0 * (length / length_theory - 1.0),
        theory.stagnation_thickness_m,
        100.0 * (h_stag / theory.stagnation_thickness_m - 1.0),
        100.0 * (h_corner / theory.stagnation_thickness_m - 1.0),
    );
    assert!(
        (length - length_theory).abs() / length_theory < 0.30,
        "dead-zone length {length} vs {length_theory}"
    );
    // (7.16) drops the source g cos ζ (tan ζ − μ) of (7.15). On the decelerating centre line
    // of these thick, slow flows μ_D < tan ζ, so the source only adds head: (7.16) is a lower
    // bound of the simulated stagnation thickness. It is not reached within 15 %: see the
    // validation report.
    assert!(h_stag > theory.stagnation_thickness_m && h_stag < 2.0 * theory.stagnation_thickness_m);
    assert!(
        r.mass_balance.relative_error < 1e-4,
        "mass balance {:e}",
        r.mass_balance.relative_error
    );
}

#[test]
fn supercritical_dead_zone_matches_theory() {
    check(35.0, 2.35, 8.0);
}

#[test]
fn subcritical_dead_zone_matches_theory() {
    check(32.0, 0.77, 10.0);
}
