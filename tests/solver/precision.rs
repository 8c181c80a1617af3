//! Issue 4: f32 storage keeps the answers. The coarse supercritical case run with f32 and with
//! f64 fields agrees within 0.5 % on the stagnation thickness, the deposit volume and the
//! far-field deposit; the dead-zone and vacuum lengths agree to within one cell (the static /
//! moving switch at the dead-zone tip and the grain-free threshold amplify round-off by one
//! cell), the maximum thickness within 2 %; both close the mass balance.
//!
//! Issue 29: the same with the service's default numerics (the contact flux, refined by 2
//! round the block), every reading within one fine cell (2.08 mm) or 0.5 %, the vacuum
//! lengths included (measured: 1 and 1 fine cells). Before the floor for rest
//! (`kernel::update::REST_SPEED_M_S`) the deposit vacuum parted by 3 fine cells: f32
//! rounding brought cells to exact rest that f64 kept crawling far below any resolved
//! speed, and the two left different static tongues behind the block (docs/validation.md,
//! "Mirror-exact fluxes, a floor for rest and one sub-step under the cap").

use chuteflow::run::{Advance, RunOf, RunResult};
use chuteflow::scenario::parse_scenario;
use chuteflow::solver::Real;

/// The case with `numerics` (the time step is CFL-limited in both).
fn run<R: Real>(numerics: serde_json::Value) -> RunResult {
    let mut numerics = numerics;
    numerics["max_time_step_s"] = serde_json::Value::Null;
    let json = serde_json::json!({
        "slope_deg": 35.0,
        "inflow": {"froude": 2.35},
        "domain": {"length_m": 1.0, "width_m": 0.3, "cells_x": 240, "cells_y": 72},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.4, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08}],
        "schedule": {"end_time_s": 9.0, "drain_start_s": 6.0, "drain_duration_s": 0.5, "snapshot_interval_s": 9.0},
        "numerics": numerics
    });
    let scenario = parse_scenario(&json).unwrap();
    let mut run = RunOf::<R>::new(&scenario, 2).unwrap();
    while !matches!(run.advance().unwrap(), Advance::Finished) {}
    run.finish()
}

#[test]
fn f32_fields_agree_with_f64_reference() {
    let uniform = serde_json::json!({"flux": "kurganov_tadmor", "refinement": "none"});
    agree(uniform, 1.0 / 240.0, 1.0 / 240.0);
}

#[test]
fn f32_fields_agree_with_f64_reference_with_the_default_numerics() {
    let fine_cell_m = 0.5 / 240.0;
    agree(serde_json::json!({}), fine_cell_m, fine_cell_m);
}

/// f32 against f64 with `numerics`: lengths within `cell_m` (the cell they are read on), the
/// vacuum lengths within `vacuum_m`.
fn agree(numerics: serde_json::Value, cell_m: f64, vacuum_m: f64) {
    let (a, b) = (run::<f32>(numerics.clone()), run::<f64>(numerics));
    let (sa, sb) = (a.steady.unwrap(), b.steady.unwrap());
    eprintln!(
        "f32 steady {sa:?}\nf64 steady {sb:?}\nf32 deposit {:?}\nf64 deposit {:?}",
        a.deposit, b.deposit
    );
    eprintln!(
        "mass balance f32 {:e}, f64 {:e}",
        a.mass_balance.relative_error, b.mass_balance.relative_error
    );
    let close = |x: f64, y: f64, what: &str| {
        assert!(
            (x - y).abs() <= 5e-3 * y.abs(),
            "{what}: f32 {x} vs f64 {y}"
        )
    };
    let within_cell = |x: Option<f64>, y: Option<f64>, what: &str| {
        let (x, y) = (x.unwrap(), y.unwrap());
        assert!(
            (x - y).abs() <= cell_m + 1e-12,
            "{what}: f32 {x} vs f64 {y}"
        );
    };
    within_cell(
        sa.dead_zone_length_m,
        sb.dead_zone_length_m,
        "dead-zone length",
    );
    let within_vacuum = |x: Option<f64>, y: Option<f64>, what: &str| {
        let (x, y) = (x.unwrap(), y.unwrap());
        assert!(
            (x - y).abs() <= vacuum_m + 1e-12,
            "{what}: f32 {x} vs f64 {y}"
        );
    };
    within_vacuum(sa.vacuum_length_m, sb.vacuum_length_m, "vacuum length");
    within_vacuum(
        a.deposit.vacuum_length_m,
        b.deposit.vacuum_length_m,
        "deposit vacuum length",
    );
    within_cell(
        a.deposit.pile_length_m,
        b.deposit.pile_length_m,
        "pile length",
    );
    close(
        sa.stagnation_thickness_m.unwrap(),
        sb.stagnation_thickness_m.unwrap(),
        "stagnation thickness",
    );
    close(a.deposit.volume_m3, b.deposit.volume_m3, "deposit volume");
    close(
        a.deposit.far_field_thickness_m.unwrap(),
        b.deposit.far_field_thickness_m.unwrap(),
        "far-field deposit",
    );
    let max_rel =
        (a.deposit.max_thickness_m - b.deposit.max_thickness_m).abs() / b.deposit.max_thickness_m;
    assert!(max_rel < 0.02, "max thickness differs by {max_rel:e}");
    // f32 keeps its thickness as a compensated pair (issue 13): the 1e-9 target of a 60 s run.
    assert!(a.mass_balance.relative_error < 1e-9 && b.mass_balance.relative_error < 1e-10);
}
