//! The depth-averaged viscous term ∇·(ν h^{3/2} D) (numerics notes §1, §3.6) of the solver
//! against a naive reference: the same discretisation written out cell by cell here, from the
//! initial fields. The solver folds the viscous stresses into its face fluxes; this checks that
//! every stress component reaches the right face and cell, cross derivatives included.
//!
//! One SSP-RK2 step of a tiny dt (1e-7 s) with and without viscosity, friction and gravity along
//! the slope off: the momentum difference is dt · ∇·(ν h^{3/2} D)(U0) up to O(dt² ∂L/∂U), a
//! relative 1e-7 s × a/Δx ≈ 2e-5 here, so the tolerance 1e-3 (relative to the largest change)
//! leaves room for that and is far below any wiring error (a wrong or missing component changes
//! the result by O(1)).

use crate::solver_common;

use std::f64::consts::TAU;

use chuteflow::solver::Solver;
use chuteflow::solver::config::InitialState;
use solver_common::periodic_box;

const NX: usize = 24;
const NY: usize = 16;
const DX: f64 = 5e-3;
const DT: f64 = 1e-7;

/// Smooth, non-separable periodic fields (h, u, v) at cell (i, j), so that every term of D,
/// the cross derivatives u_y and v_x included, is non-zero and varies in both directions.
fn initial(i: usize, j: usize) -> (f64, f64, f64) {
    let (x, y) = (i as f64 / NX as f64, j as f64 / NY as f64);
    let h = 0.01 * (1.0 + 0.3 * (TAU * x).sin() * (TAU * y).cos());
    let u = 0.3 + 0.1 * (TAU * (x + 2.0 * y)).sin();
    let v = 0.05 * (TAU * (2.0 * x - y)).cos();
    (h, u, v)
}

/// Momenta (hu, hv) after one step of DT, with or without the viscous term.
fn one_step(viscosity: bool) -> ((Vec<f64>, Vec<f64>), f64) {
    let mut cfg = periodic_box(35.0, NX, NY, 0.01, 0.0);
    let cells: Vec<_> = (0..NX * NY).map(|k| initial(k % NX, k / NX)).collect();
    cfg.initial = InitialState::Fields {
        h: cells.iter().map(|c| c.0).collect(),
        u: cells.iter().map(|c| c.1).collect(),
        v: cells.iter().map(|c| c.2).collect(),
    };
    cfg.numerics.sources = false;
    cfg.numerics.viscosity = viscosity;
    cfg.numerics.max_time_step_s = Some(DT);
    let nu = cfg.nu();
    let mut s = Solver::<f64>::new(&cfg).unwrap();
    s.step().unwrap();
    assert_eq!(s.last_dt(), DT);
    (s.momenta(), nu)
}

/// dt · [∇·(ν h^{3/2} D)] of the initial fields at every cell: fluxes through each face with
/// h_f^{3/2} = √(mean) × (harmonic mean) of its two cells, normal derivatives from the two
/// cells, derivatives along the face from the four cells around it (numerics notes §3.6),
/// periodic in x and y.
fn reference(nu: f64) -> (Vec<f64>, Vec<f64>) {
    let at = |i: isize, j: isize| {
        let (i, j) = (i.rem_euclid(NX as isize), j.rem_euclid(NY as isize));
        initial(i as usize, j as usize)
    };
    let k = |a: (f64, f64, f64), b: (f64, f64, f64)| {
        let mean = 0.5 * (a.0 + b.0);
        let harmonic = a.0 * b.0 / mean;
        nu * mean.sqrt() * harmonic
    };
    // Face fluxes (x-momentum, y-momentum) through the x-face west of cell (i, j)...
    let x_face = |i: isize, j: isize| {
        let (l, r) = (at(i - 1, j), at(i, j));
        let u_x = (r.1 - l.1) / DX;
        let v_x = (r.2 - l.2) / DX;
        let u_y = (at(i - 1, j + 1).1 + at(i, j + 1).1 - at(i - 1, j - 1).1 - at(i, j - 1).1)
            / (4.0 * DX);
        (k(l, r) * u_x, k(l, r) * 0.5 * (u_y + v_x))
    };
    // ... and through the y-face south of it.
    let y_face = |i: isize, j: isize| {
        let (b, a) = (at(i, j - 1), at(i, j));
        let u_y = (a.1 - b.1) / DX;
        let v_y = (a.2 - b.2) / DX;
        let v_x = (at(i + 1, j - 1).2 + at(i + 1, j).2 - at(i - 1, j - 1).2 - at(i - 1, j).2)
            / (4.0 * DX);
        (k(b, a) * 0.5 * (u_y + v_x), k(b, a) * v_y)
    };
    let mut out = (vec![0.0; NX * NY], vec![0.0; NX * NY]);
    for j in 0..NY as isize {
        for i in 0..NX as isize {
            let (w, e) = (x_face(i, j), x_face(i + 1, j));
            let (s, n) = (y_face(i, j), y_face(i, j + 1));
            let c = j as usize * NX + i as usize;
            out.0[c] = DT * ((e.0 - w.0) / DX + (n.0 - s.0) / DX);
            out.1[c] = DT * ((e.1 - w.1) / DX + (n.1 - s.1) / DX);
        }
    }
    out
}

#[test]
fn viscous_term_matches_the_naive_reference() {
    let ((hu_visc, hv_visc), nu) = one_step(true);
    let ((hu_inviscid, hv_inviscid), _) = one_step(false);
    assert!(nu > 1e-4, "ν (2.11) at 35° for masonry sand is {nu}");
    let (ref_hu, ref_hv) = reference(nu);
    for (name, with, without, expected) in [
        ("hu", &hu_visc, &hu_inviscid, &ref_hu),
        ("hv", &hv_visc, &hv_inviscid, &ref_hv),
    ] {
        let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(scale > 1e-12, "{name}: the reference change is {scale:e}");
        let worst = (0..NX * NY)
            .map(|c| ((with[c] - without[c]) - expected[c]).abs() / scale)
            .fold(0.0f64, f64::max);
        assert!(
            worst < 1e-3,
            "{name}: viscous change differs from the reference by {worst:e} of its maximum {scale:e}"
        );
    }
}
