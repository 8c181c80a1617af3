//! Mirror symmetry: a flow symmetric about the centre line stays symmetric bit for bit, in
//! f32 and f64, with every face flux, on the uniform grid and with the refinement patch.
//!
//! Why it matters: the paper's block sits on the centre line, and its dead zone, levees and
//! the tongue where the two streams meet behind it amplify any asymmetric seed. Before the
//! kernel's face sums were written mirror-exact (`kernel/flux.rs`), f32 round-off seeded an
//! asymmetry (a uniform lateral velocity of ~1e-11 m/s from the viscous cross term, then the
//! sides' fluxes summed in a fixed order) that had grown to 0.2 mm of thickness on the centre
//! line by the steady state, and f32 and f64 runs read different vacuum lengths and forces
//! (docs/validation.md,
//! "Mirror-exact fluxes, a floor for rest and one sub-step under the cap"). Tolerance zero: every operation the mirror
//! maps onto another is written so that it rounds alike (a sum of the two sides' terms, a
//! product of the two sides' thicknesses, differences before sums).

use chuteflow::scenario::Scenario;
use chuteflow::solver::config::FluxScheme;
use chuteflow::solver::{Fields, Real, Solver};

/// The paper's supercritical inflow (35°, Fr 2.35) onto a 3 × 8 cm block on the centre line
/// of a 0.6 × 0.2 m plane of `nx` × `ny` cells, from a precursor (the front reaches the block
/// at about 0.5 s), with the scenario's default refinement or none.
fn block_on_centre_line(
    flux: FluxScheme,
    refined: bool,
) -> chuteflow::solver::config::SolverConfig {
    let json = serde_json::json!({
        "slope_deg": 35.0,
        "inflow": {"froude": 2.35},
        "domain": {"length_m": 0.6, "width_m": 0.2, "cells_x": 120, "cells_y": 40},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.25, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08}],
        "schedule": {"end_time_s": 2.0, "drain_start_s": null, "snapshot_interval_s": 2.0},
        "numerics": {"refinement": if refined { "obstacles" } else { "none" }}
    });
    let scenario: Scenario = chuteflow::scenario::parse_scenario(&json).unwrap();
    let mut cfg = scenario.solver_config();
    cfg.numerics.flux = flux;
    assert_eq!(cfg.refinement.is_empty(), !refined);
    cfg
}

/// Row j against row ny − 1 − j: thickness and u equal, v opposite, bit for bit.
fn assert_mirror(f: &Fields, what: &str) {
    let (nx, ny) = (f.cells_x, f.cells_y);
    for j in 0..ny / 2 {
        let (a, b) = (j * nx, (ny - 1 - j) * nx);
        for i in 0..nx {
            let (p, q) = (a + i, b + i);
            assert!(
                f.h[p] == f.h[q] && f.u[p] == f.u[q] && f.v[p] == -f.v[q],
                "{what}: cell ({i}, {j}) against its mirror: h {:e} / {:e}, u {:e} / {:e}, v {:e} / {:e}",
                f.h[p],
                f.h[q],
                f.u[p],
                f.u[q],
                f.v[p],
                f.v[q]
            );
        }
    }
}

fn stays_symmetric<R: Real>(flux: FluxScheme, refined: bool) {
    let cfg = block_on_centre_line(flux, refined);
    let mut s = Solver::<R>::with_threads(&cfg, 2).unwrap();
    while s.time_s() < 1.5 {
        s.step().unwrap();
    }
    let what = format!("{} {flux:?} refined {refined}", R::NAME);
    let f = s.fields();
    // The comparison is made on a flow that has reached and wrapped round the block.
    assert!(
        f.v.iter().any(|v| v.abs() > 1e-3),
        "{what}: no lateral flow"
    );
    assert_mirror(&f, &what);
    if let Some(fine) = s.finest_fields() {
        assert_mirror(&fine, &format!("{what}, finest grid"));
    }
}

#[test]
fn flow_round_a_centred_block_stays_mirror_symmetric() {
    for flux in [
        FluxScheme::CentralUpwindContact,
        FluxScheme::KurganovTadmor,
        FluxScheme::CentralUpwind,
    ] {
        for refined in [false, true] {
            stays_symmetric::<f32>(flux, refined);
        }
    }
    for refined in [false, true] {
        stays_symmetric::<f64>(FluxScheme::CentralUpwindContact, refined);
    }
}
