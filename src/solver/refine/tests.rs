//! A naive reference for the coarse–fine interface: one patch, three base steps of a moving
//! flow, against a cell-by-cell f64 transcription of the ghost interpolation (minmod in
//! space, linear in time), the face fluxes through the patch's edge (Kurganov–Tadmor from
//! the limited reconstruction, written out here from the numerics notes §3), the patch's
//! sub-steps (two of dt/2 where the step is CFL-limited, one of dt under a cap that the
//! fine grid's CFL step allows), the reflux and the averaging down. Only the interior cell
//! update of each level is the engine's own (the uniform grid's, tested elsewhere).

use super::patch::Patch;
use super::{CellRect, Refinement};
use crate::solver::config::{EndBoundary, InitialState, Numerics, SolverConfig};
use crate::solver::layout::State;
use crate::solver::material::Material;
use crate::solver::ssp_rk2::{Engine, StageInput};

const NX: usize = 24;
const NY: usize = 12;
const PATCH: CellRect = CellRect {
    i0: 8,
    j0: 3,
    i1: 16,
    j1: 9,
};

/// A periodic 24 × 12 box of 5 mm cells at 35° with a travelling bump, inviscid, the step
/// fixed at 2e-4 s by the cap (the CFL step is ~10× longer on both levels; the naive
/// reference also runs it CFL-limited).
fn config() -> SolverConfig {
    let (h0, u0) = (4e-3, 0.4);
    let n = NX * NY;
    let h = (0..n)
        .map(|c| {
            let (i, j) = ((c % NX) as f64, (c / NX) as f64);
            h0 * (1.0 + (-((i - 9.0) / 3.0).powi(2) - ((j - 5.0) / 2.0).powi(2)).exp())
        })
        .collect();
    SolverConfig {
        slope_deg: 35.0,
        material: Material::MASONRY_SAND,
        length_m: NX as f64 * 5e-3,
        width_m: NY as f64 * 5e-3,
        cells_x: NX,
        cells_y: NY,
        obstacles: vec![],
        inflow_thickness_m: h0,
        inflow_velocity_m_s: u0,
        ends: EndBoundary::Periodic,
        periodic_sides: true,
        drainage: None,
        initial: InitialState::Fields {
            h,
            u: vec![u0; n],
            v: vec![0.1 * u0; n],
        },
        numerics: Numerics {
            viscosity: false,
            max_time_step_s: Some(2e-4),
            ..Numerics::default()
        },
        refinement: vec![],
    }
}

/// The base engine of `cfg` with its initial state.
fn base(cfg: &SolverConfig) -> Engine<f64> {
    let mut e = Engine::new(cfg, &vec![false; NX * NY], 1).unwrap();
    let l = e.layout;
    let InitialState::Fields { h, u, v } = &cfg.initial else {
        unreachable!()
    };
    let a = e.state_mut();
    for c in 0..NX * NY {
        let k = l.idx(c % NX, c / NX);
        a.set_thickness(k, h[c]);
        (a.m[k], a.n[k]) = (h[c] * u[c], h[c] * v[c]);
    }
    e
}

/// Copies the interior state (and time) of `from` into `to`.
fn copy_state(from: &Engine<f64>, to: &mut Engine<f64>) {
    let l = from.layout;
    let src = from.state().clone();
    let t = from.time_s;
    let dst = to.state_mut();
    for j in 0..l.ny {
        for k in l.interior_row(j) {
            dst.set_thickness(k, src.thickness(k));
            (dst.m[k], dst.n[k]) = (src.m[k], src.n[k]);
        }
    }
    to.time_s = t;
}

fn minmod(a: f64, b: f64) -> f64 {
    if a * b <= 0.0 {
        0.0
    } else if a.abs() < b.abs() {
        a
    } else {
        b
    }
}

fn minmod3(a: f64, b: f64, c: f64) -> f64 {
    minmod(minmod(a, b), c)
}

/// The KT flux (mass, normal, tangential momentum) through the face between padded cells
/// `k` and `k + s`, from the limited reconstruction of (h, normal, tangential) with θ = 1.5,
/// desingularised face velocities bounded by the cells', and the static-face switch; no
/// solid cells, no viscosity.
fn kt_flux(h: &[f64], nrm: &[f64], tan: &[f64], k: usize, s: usize) -> [f64; 3] {
    let (theta, eps2, g) = (1.5, 1e-10, 9.81 * 35f64.to_radians().cos());
    let cells = [k - s, k, k + s, k + 2 * s];
    let slope = |q: &[f64], c: usize| {
        minmod3(
            theta * (q[c] - q[c - s]),
            0.5 * (q[c + s] - q[c - s]),
            theta * (q[c + s] - q[c]),
        )
    };
    let side = |q: &[f64], c: usize, sign: f64| q[c] + sign * 0.5 * slope(q, c);
    let (k1, k2) = (cells[1], cells[2]);
    let (hl, nl, tl) = (side(h, k1, 1.0), side(nrm, k1, 1.0), side(tan, k1, 1.0));
    let (hr, nr, tr) = (side(h, k2, -1.0), side(nrm, k2, -1.0), side(tan, k2, -1.0));
    let inv = |h: f64| 2.0 * h / (h * h + (h * h).max(eps2));
    let cap = |q: &[f64]| (q[k1] * inv(h[k1])).abs().max((q[k2] * inv(h[k2])).abs());
    let (cap_u, cap_v) = (cap(nrm), cap(tan));
    let b = |x: f64, c: f64| x.clamp(-c, c);
    let (ul, ur) = (b(nl * inv(hl), cap_u), b(nr * inv(hr), cap_u));
    let (vl, vr) = (b(tl * inv(hl), cap_v), b(tr * inv(hr), cap_v));
    let (ql, qr, pl, pr) = (hl * ul, hr * ur, hl * vl, hr * vr);
    let rigid = nrm[k1] == 0.0 && tan[k1] == 0.0 && nrm[k2] == 0.0 && tan[k2] == 0.0;
    let a = if rigid {
        0.0
    } else {
        (ul.abs() + (g * hl).sqrt()).max(ur.abs() + (g * hr).sqrt())
    };
    [
        0.5 * (ql + qr - a * (hr - hl)),
        0.5 * (ql * ul + 0.5 * g * hl * hl + qr * ur + 0.5 * g * hr * hr - a * (qr - ql)),
        0.5 * (ql * vl + qr * vr - a * (pr - pl)),
    ]
}

/// The flux [mass, hu, hv] through the face `(k, s)` of a stage input (`x`: an x-face).
fn face_flux(st: &State<f64>, k: usize, s: usize, x: bool) -> [f64; 3] {
    if x {
        kt_flux(&st.h, &st.m, &st.n, k, s)
    } else {
        let [f, n, t] = kt_flux(&st.h, &st.n, &st.m, k, s);
        [f, t, n]
    }
}

/// One base face of the patch edge: the face (cell before it, step), x or y, the base cell
/// outside the patch, the sign of the face for it, and the two fine faces.
struct EdgeFace {
    k: usize,
    s: usize,
    x: bool,
    outside: usize,
    sign: f64,
    fine: [usize; 2],
}

fn edge_faces(base: &Engine<f64>, fine: &Engine<f64>) -> Vec<EdgeFace> {
    let (bl, fl) = (base.layout, fine.layout);
    let r = PATCH;
    // Fine padded index of fine cell (fi, fj), −1 allowed.
    let f = |fi: isize, fj: isize| ((fj + 2) as usize) * fl.stride + (fi + 2) as usize;
    let (fw, fh) = (2 * (r.i1 - r.i0) as isize, 2 * (r.j1 - r.j0) as isize);
    let mut faces = Vec::new();
    for j in r.j0..r.j1 {
        let fj = 2 * (j - r.j0) as isize;
        let (k, o) = (bl.idx(r.i0 - 1, j), bl.idx(r.i0 - 1, j));
        faces.push(EdgeFace {
            k,
            s: 1,
            x: true,
            outside: o,
            sign: 1.0,
            fine: [f(-1, fj), f(-1, fj + 1)],
        });
    }
    for j in r.j0..r.j1 {
        let fj = 2 * (j - r.j0) as isize;
        let (k, o) = (bl.idx(r.i1 - 1, j), bl.idx(r.i1, j));
        faces.push(EdgeFace {
            k,
            s: 1,
            x: true,
            outside: o,
            sign: -1.0,
            fine: [f(fw - 1, fj), f(fw - 1, fj + 1)],
        });
    }
    for i in r.i0..r.i1 {
        let fi = 2 * (i - r.i0) as isize;
        let k = bl.idx(i, r.j0 - 1);
        faces.push(EdgeFace {
            k,
            s: bl.stride,
            x: false,
            outside: k,
            sign: 1.0,
            fine: [f(fi, -1), f(fi + 1, -1)],
        });
    }
    for i in r.i0..r.i1 {
        let fi = 2 * (i - r.i0) as isize;
        let (k, o) = (bl.idx(i, r.j1 - 1), bl.idx(i, r.j1));
        faces.push(EdgeFace {
            k,
            s: bl.stride,
            x: false,
            outside: o,
            sign: -1.0,
            fine: [f(fi, fh - 1), f(fi + 1, fh - 1)],
        });
    }
    faces
}

/// Ghost values of the fine patch from base state `st`, cell by cell.
fn naive_ghosts(
    st: &State<f64>,
    base: &Engine<f64>,
    cells: &[usize],
    fstride: usize,
) -> [Vec<f64>; 3] {
    let bl = base.layout;
    let mut out: [Vec<f64>; 3] = Default::default();
    for &k in cells {
        let (col, row) = ((k % fstride) as isize - 2, (k / fstride) as isize - 2);
        let (gi, gj) = (2 * PATCH.i0 as isize + col, 2 * PATCH.j0 as isize + row);
        let kc = bl.idx(gi.div_euclid(2) as usize, gj.div_euclid(2) as usize);
        let (ox, oy) = (
            if gi % 2 == 1 { 0.25 } else { -0.25 },
            if gj % 2 == 1 { 0.25 } else { -0.25 },
        );
        for (o, q) in out.iter_mut().zip([&st.h, &st.m, &st.n]) {
            let sx = minmod(q[kc] - q[kc - 1], q[kc + 1] - q[kc]);
            let sy = minmod(q[kc] - q[kc - bl.stride], q[kc + bl.stride] - q[kc]);
            o.push(q[kc] + ox * sx + oy * sy);
        }
    }
    out
}

#[test]
fn interface_matches_a_naive_transcription_under_a_cap() {
    // The cap (2e-4 s) is below the fine grid's CFL step: one sub-step of the whole step.
    interface_matches(Some(2e-4), 1);
}

#[test]
fn interface_matches_a_naive_transcription_cfl_limited() {
    interface_matches(None, 2);
}

/// The interface of three base steps with the time-step cap `cap_s` against the naive
/// transcription, the patch taking `sub_steps` sub-steps per base step.
fn interface_matches(cap_s: Option<f64>, sub_steps: usize) {
    let mut cfg = config();
    cfg.numerics.max_time_step_s = cap_s;
    let plain = cfg.clone();
    cfg.refinement = vec![PATCH];
    let mut real_base = base(&plain);
    let mut refined = Refinement::new(&cfg, &mut real_base, 1).unwrap();
    let mut naive_base = base(&plain);
    let mut naive = Patch::<f64>::new(&cfg, PATCH, &naive_base, 1).unwrap();
    let faces = edge_faces(&naive_base, &naive.engine);
    let fstride = naive.engine.layout.stride;
    let cells = naive.engine.ghosts.as_ref().unwrap().cells.clone();
    let (mut worst_h, mut worst_m) = (0.0f64, 0.0f64);
    for _ in 0..3 {
        copy_state(&real_base, &mut naive_base);
        copy_state(&refined.patches[0].engine, &mut naive.engine);
        let t = real_base.time_s;
        let old = naive_base.state().clone();
        let fine_steps = refined.patches[0].engine.steps;
        let dt = refined.step(&mut real_base, f64::INFINITY).unwrap();
        assert_eq!(
            refined.patches[0].engine.steps - fine_steps,
            sub_steps as u64
        );
        if let Some(cap) = cap_s {
            assert_eq!(dt, cap);
        }
        // The base step, with its edge fluxes (mass F₁ + F₂, momenta ½ (F₁ + F₂)).
        let mut coarse = vec![[0.0; 3]; faces.len()];
        naive_base.begin_step(f64::INFINITY).unwrap();
        naive_base
            .advance(dt, &mut |inp: StageInput<'_, f64>| {
                for (c, e) in coarse.iter_mut().zip(&faces) {
                    let f = face_flux(inp.view.st, e.k, e.s, e.x);
                    c[0] += f[0];
                    c[1] += 0.5 * f[1];
                    c[2] += 0.5 * f[2];
                }
            })
            .unwrap();
        // The patch: ghosts old + w (new − old), the sub-steps, fine edge fluxes.
        let [oh, om, on] = naive_ghosts(&old, &naive_base, &cells, fstride);
        let [nh, nm, nn] = naive_ghosts(naive_base.state(), &naive_base, &cells, fstride);
        let g = naive.engine.ghosts.as_mut().unwrap();
        (g.old, g.new, g.t0_s, g.dt_s, g.steady) = ([oh, om, on], [nh, nm, nn], t, dt, false);
        let mut fine = vec![[0.0; 3]; faces.len()];
        for _ in 0..sub_steps {
            naive.engine.begin_step(f64::INFINITY).unwrap();
            naive
                .engine
                .advance(dt / sub_steps as f64, &mut |inp: StageInput<'_, f64>| {
                    for (c, e) in fine.iter_mut().zip(&faces) {
                        for &k in &e.fine {
                            let s = if e.x { 1 } else { fstride };
                            let f = face_flux(inp.view.st, k, s, e.x);
                            c[0] += f[0];
                            c[1] += 0.5 * f[1];
                            c[2] += 0.5 * f[2];
                        }
                    }
                })
                .unwrap();
        }
        // Expected base state: refluxed outside the edge, averaged down under the patch.
        let (bl, fl) = (naive_base.layout, naive.engine.layout);
        let mut want = naive_base.state().clone();
        // A fine face is half a base face, a sub-step 1/sub_steps of the base step.
        let fine_share = 0.5 / sub_steps as f64;
        for ((e, c), f) in faces.iter().zip(&coarse).zip(&fine) {
            let lambda = dt
                / if e.x {
                    naive_base.grid.dx
                } else {
                    naive_base.grid.dy
                };
            let k = e.outside;
            want.h[k] += e.sign * 0.5 * lambda * (c[0] - fine_share * f[0]);
            want.m[k] += e.sign * lambda * (c[1] - fine_share * f[1]);
            want.n[k] += e.sign * lambda * (c[2] - fine_share * f[2]);
        }
        let fs = naive.engine.state();
        for j in PATCH.j0..PATCH.j1 {
            for i in PATCH.i0..PATCH.i1 {
                let (fi, fj) = (2 * (i - PATCH.i0), 2 * (j - PATCH.j0));
                let four = |q: &[f64]| {
                    (q[fl.idx(fi, fj)]
                        + q[fl.idx(fi + 1, fj)]
                        + q[fl.idx(fi, fj + 1)]
                        + q[fl.idx(fi + 1, fj + 1)])
                        / 4.0
                };
                let k = bl.idx(i, j);
                (want.h[k], want.m[k], want.n[k]) = (four(&fs.h), four(&fs.m), four(&fs.n));
            }
        }
        let got = real_base.state();
        for j in 0..NY {
            for k in bl.interior_row(j) {
                worst_h = worst_h.max((got.h[k] - want.h[k]).abs() / 4e-3);
                worst_m = worst_m.max(
                    (got.m[k] - want.m[k])
                        .abs()
                        .max((got.n[k] - want.n[k]).abs())
                        / 1.6e-3,
                );
            }
        }
        // The patch itself: the same fine state.
        let real_fine = refined.patches[0].engine.state();
        for j in 0..fl.ny {
            for k in fl.interior_row(j) {
                worst_h = worst_h.max((real_fine.h[k] - fs.h[k]).abs() / 4e-3);
                worst_m = worst_m.max((real_fine.m[k] - fs.m[k]).abs() / 1.6e-3);
            }
        }
    }
    eprintln!("worst relative difference: thickness {worst_h:e}, momentum {worst_m:e}");
    assert!(
        worst_h < 1e-13 && worst_m < 1e-12,
        "h {worst_h:e}, m {worst_m:e}"
    );
}
