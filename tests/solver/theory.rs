//! Issue test 8: at a coarse grid (3.3 mm cells) the simulated steady dead zone agrees with
//! the theory of §7 (figure 20): dead-zone length within 30 % of (7.23), for one supercritical
//! and one subcritical case, run through the same `Run` driver the service uses. The
//! stagnation thickness is checked against the centre-line momentum balance (7.15) that
//! (7.16) simplifies (see `head_budget`).

use chuteflow::run::{Advance, Run, RunResult};
use chuteflow::scenario::{InitialSpec, Scenario, parse_scenario};
use chuteflow::solver::Fields;
use chuteflow::solver::diagnostics::STATIC_SPEED_M_S;
use chuteflow::solver::material::{GRAVITY, Material};

/// Obstacle front face in the scenario below (m).
const FRONT_X_M: f64 = 0.5;

/// Centre-line head budget of a steady state, (7.15): d/dx (u²/2 + g h cos ζ) =
/// g cos ζ (tan ζ − μ). Walks the centre line from the start of the decelerating flow (30 cm
/// ahead of the face, or for supercritical inflow the first cell behind the bow shock with
/// Fr < 1, where (7.16) takes h1, u1) to the dead-zone tip (the diagnostics' rule: static or
/// slower than 1 mm/s, thicker than 2 h_stop). Returns (head at the start, head plus
/// ∫(tan ζ − μ(h, Fr)) dx, simulated tip thickness) in m; μ from the friction law on the
/// simulated h and Fr.
fn head_budget(f: &Fields, slope_deg: f64, dx: f64) -> (f64, f64, f64) {
    let m = Material::MASONRY_SAND;
    let zeta = slope_deg.to_radians();
    let g_cos = GRAVITY * zeta.cos();
    let at = |i: usize| (f.cells_y / 2) * f.cells_x + i;
    let speed = |i: usize| (f.u[at(i)] as f64).hypot(f.v[at(i)] as f64);
    let h = |i: usize| f.h[at(i)] as f64;
    let froude = |i: usize| speed(i) / (g_cos * h(i).max(1e-12)).sqrt();
    let head = |i: usize| h(i) + speed(i).powi(2) / (2.0 * g_cos);
    let face = (0..f.cells_x)
        .find(|&i| (i as f64 + 0.5) * dx > FRONT_X_M)
        .unwrap();
    let dead_min = m.grain_diameter_m.max(2.0 * m.h_stop(zeta));
    let is_static = |i: usize| f.static_mask[at(i)] == 1.0 || speed(i) < STATIC_SPEED_M_S;
    let mut tip = face - 1;
    while tip > 0 && is_static(tip - 1) && h(tip - 1) > dead_min {
        tip -= 1;
    }
    let mut start = face - (0.3 / dx).round() as usize;
    if froude(start) > 1.0 {
        start = (start..tip).find(|&i| froude(i) < 1.0).unwrap();
    }
    let source: f64 = (start..tip)
        .map(|i| (zeta.tan() - m.mu_moving(h(i), froude(i))) * dx)
        .sum();
    (head(start), head(start) + source, h(tip))
}

fn steady_state(slope_deg: f64, froude: f64, end_time_s: f64, flux: &str) -> (RunResult, Fields) {
    let json = serde_json::json!({
        "name": "coarse theory check",
        "slope_deg": slope_deg,
        "inflow": {"froude": froude},
        "domain": {"length_m": 1.2, "width_m": 0.4, "cells_x": 360, "cells_y": 120},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.5, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08}],
        "schedule": {"end_time_s": end_time_s, "drain_start_s": null, "snapshot_interval_s": end_time_s},
        "initial": {"type": "uniform_flow"},
        "numerics": {"max_time_step_s": null, "flux": flux, "refinement": "none"}
    });
    let scenario: Scenario = parse_scenario(&json).unwrap();
    assert_eq!(scenario.initial, InitialSpec::UniformFlow);
    let mut run = Run::new(&scenario, 2).unwrap();
    while !matches!(run.advance().unwrap(), Advance::Finished) {}
    (run.finish(), run.fields())
}

fn check(slope_deg: f64, froude: f64, end_time_s: f64) {
    let (r, fields) = steady_state(slope_deg, froude, end_time_s, "kurganov_tadmor");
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
    // bound of the simulated stagnation thickness, which it does not reach within 15 % (+40 %
    // and +63 % here; see the validation report). With the source integrated on the simulated
    // centre line from (7.16)'s starting state, (7.15) must give the simulated tip thickness
    // within 15 % (−8 % and −12 % at these 3.3 mm cells, −7 % and −9 % at 1.67 mm: the rest
    // is the lateral and viscous terms (7.15) also drops, and the smeared shock).
    assert!(h_stag > theory.stagnation_thickness_m && h_stag < 2.0 * theory.stagnation_thickness_m);
    let (head_start, with_source, h_tip) = head_budget(&fields, slope_deg, 1.2 / 360.0);
    eprintln!(
        "  head budget (7.15): start {head_start:.5} m, with source {with_source:.5} m, tip {h_tip:.5} m ({:+.0} %)",
        100.0 * (with_source / h_tip - 1.0)
    );
    assert!((h_tip - h_stag).abs() < 1e-9, "same tip as the diagnostics");
    assert!(
        (with_source / h_tip - 1.0).abs() < 0.15,
        "(7.15) with its source gives {with_source} m at the tip, simulated {h_tip} m"
    );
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

/// Issue 13: at these coarse cells Kurganov–Tadmor's diffusion across the dead zone's edge
/// (the shear layer between the pile and the flow around it) erodes the pile, and the dead
/// zone comes out short. The contact-preserving central-upwind flux does not diffuse the
/// shear wave: its dead zone is longer than KT's on the same grid, by more than the 10 % of
/// KT's length (measured here +15.0 % and +15.6 %, the same as on the paper's plane: see
/// docs/validation.md, "Face fluxes"), and within 12 % of (7.23).
#[test]
fn the_contact_flux_keeps_the_coarse_dead_zone_long() {
    for (slope_deg, froude, end_time_s) in [(35.0, 2.35, 8.0), (32.0, 0.77, 10.0)] {
        let length = |flux| {
            let (r, _) = steady_state(slope_deg, froude, end_time_s, flux);
            let theory = r.theory.dead_zone_length_m.unwrap();
            (r.steady.unwrap().dead_zone_length_m.unwrap(), theory)
        };
        let (kt, theory) = length("kurganov_tadmor");
        let (contact, _) = length("central_upwind_contact");
        eprintln!(
            "{slope_deg}°: dead zone KT {kt:.4} m, contact flux {contact:.4} m ({:+.1} %), (7.23) {theory:.4} m",
            100.0 * (contact / kt - 1.0)
        );
        assert!(contact > 1.10 * kt, "contact flux {contact} m vs KT {kt} m");
        assert!(
            (contact / theory - 1.0).abs() < 0.12,
            "contact flux {contact} m vs (7.23) {theory} m"
        );
    }
}
