//! Invariants of the scheme: exact rest below yield (well-balanced friction), steady uniform
//! flow, and mass conservation with obstacles.

use crate::solver_common;

use chuteflow::solver::Solver;
use chuteflow::solver::config::{EndBoundary, InitialState};
use chuteflow::solver::material::Material;
use solver_common::{obstacles, periodic_box, uniform_flow};

/// Issue test 1: at 35° (h_start = 1.469 mm) a uniform 1.40 mm layer holds with momentum
/// exactly zero for 10⁴ steps; a 1.60 mm layer starts to flow within the first step.
#[test]
fn layer_below_h_start_stays_exactly_at_rest() {
    let m = Material::MASONRY_SAND;
    let h_start = m.h_start(35f64.to_radians());
    assert!((h_start - 1.469e-3).abs() < 1e-6);
    for threads in [1, 2] {
        let cfg = periodic_box(35.0, 32, 8, 1.40e-3, 0.0);
        let mut s = Solver::<f32>::with_threads(&cfg, threads).unwrap();
        s.run_steps(10_000).unwrap();
        let (hu, hv) = s.momenta();
        assert!(
            hu.iter().chain(&hv).all(|x| *x == 0.0),
            "momentum must stay exactly zero"
        );
        assert!(s.all_static());
        // The thickness does not change either.
        assert!(
            s.fields()
                .h
                .iter()
                .all(|h| (*h as f64 - 1.40e-3).abs() < 1e-12 + 1.40e-3 * 1e-7)
        );
    }

    let cfg = periodic_box(35.0, 32, 8, 1.60e-3, 0.0);
    let mut s = Solver::<f32>::new(&cfg).unwrap();
    s.run_steps(100).unwrap();
    let (hu, _) = s.momenta();
    // Driving force beyond μ_S,max: the layer accelerates downslope everywhere.
    assert!(
        hu.iter().all(|x| *x > 0.0),
        "a layer thicker than h_start must flow"
    );
}

/// The same rest test in f64 over 10⁴ steps, near the yield threshold (1.46 mm vs 1.469 mm).
#[test]
fn layer_just_below_h_start_rests_in_f64() {
    let cfg = periodic_box(35.0, 16, 4, 1.46e-3, 0.0);
    let mut s = Solver::<f64>::new(&cfg).unwrap();
    s.run_steps(10_000).unwrap();
    assert!(s.all_static());
}

/// Issue test 2: steady uniform flow on the flow rule, periodic in x, stays uniform:
/// relative drift of h and hu below 1e-6 after 2000 steps (0.2 s).
#[test]
fn steady_uniform_flow_stays_uniform() {
    for (deg, fr) in [(32.0, 0.77), (35.0, 2.35)] {
        let (h0, u0) = uniform_flow(deg, fr);
        let cfg = periodic_box(deg, 24, 8, h0, u0);
        let mut s = Solver::<f64>::new(&cfg).unwrap();
        s.run_steps(2000).unwrap();
        let f = s.fields();
        for (h, u) in f.h.iter().zip(&f.u) {
            let dh = (*h as f64 - h0).abs() / h0;
            let du = (*u as f64 - u0).abs() / u0;
            assert!(
                dh < 1e-6 && du < 1e-6,
                "{deg}°, Fr {fr}: drift h {dh:e}, u {du:e}"
            );
        }
    }
}

/// The f32 solver keeps steady uniform flow within 1e-6 as well (its round-off is ~6e-8).
#[test]
fn steady_uniform_flow_stays_uniform_in_f32() {
    for (deg, fr) in [(32.0, 0.77), (35.0, 2.35)] {
        let (h0, u0) = uniform_flow(deg, fr);
        let cfg = periodic_box(deg, 24, 8, h0, u0);
        let mut s = Solver::<f32>::new(&cfg).unwrap();
        s.run_steps(2000).unwrap();
        let (hu, _) = s.momenta();
        let q0 = h0 * u0;
        for q in hu {
            assert!(
                ((q - q0) / q0).abs() < 1e-6,
                "{deg}°: flux drift {:e}",
                (q - q0) / q0
            );
        }
    }
}

/// Issue test 3: with obstacles in a periodic box and in a closed box (walls all round), the
/// volume is conserved to round-off over 3000 steps of vigorous flow (f64: 1e-12 relative).
#[test]
fn mass_is_conserved_with_obstacles() {
    let (h0, u0) = uniform_flow(35.0, 2.35);
    for (ends, periodic_sides) in [(EndBoundary::Periodic, true), (EndBoundary::Wall, false)] {
        let mut cfg = periodic_box(35.0, 40, 20, h0, u0);
        cfg.obstacles = obstacles();
        cfg.ends = ends;
        cfg.periodic_sides = periodic_sides;
        // Thicker, faster stream so that the flow hits every obstacle face hard.
        let n = 40 * 20;
        cfg.initial = InitialState::Fields {
            h: vec![3.0 * h0; n],
            u: vec![u0; n],
            v: vec![0.1 * u0; n],
        };
        let mut s = Solver::<f64>::with_threads(&cfg, 2).unwrap();
        let before = s.mass_budget();
        s.run_steps(3000).unwrap();
        let b = s.mass_budget();
        assert_eq!(b.inflow_m3, 0.0);
        assert_eq!(b.outflow_m3, 0.0);
        assert!(b.clamp_m3.abs() < 1e-15, "clamp {:e}", b.clamp_m3);
        let rel = (b.in_domain_m3 - before.in_domain_m3).abs() / before.in_domain_m3;
        assert!(rel < 1e-12, "{ends:?}: relative volume change {rel:e}");
        // Solid cells stay empty.
        let f = s.fields();
        assert!(
            f.solid
                .iter()
                .zip(&f.h)
                .all(|(solid, h)| !solid || *h == 0.0)
        );
        assert!(f.solid.iter().any(|s| *s));
    }
}

/// Issue test 3 (open domain): inflow − outflow closes the budget with the in-domain volume.
#[test]
fn open_domain_budget_closes() {
    let (h0, u0) = uniform_flow(35.0, 2.35);
    let mut cfg = periodic_box(35.0, 60, 16, h0, u0);
    cfg.ends = EndBoundary::Open;
    cfg.obstacles = obstacles();
    cfg.initial = InitialState::Precursor;
    cfg.drainage = Some(chuteflow::solver::config::Drainage {
        start_s: 1.0,
        duration_s: 0.2,
    });
    let mut s = Solver::<f64>::new(&cfg).unwrap();
    s.run_steps(15_000).unwrap();
    let b = s.mass_budget();
    assert!(b.inflow_m3 > 0.0 && b.outflow_m3 > 0.0, "{b:?}");
    assert!(
        b.relative_error() < 1e-12,
        "budget error {:e}",
        b.relative_error()
    );
}
