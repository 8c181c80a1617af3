//! Inner loops of one Euler stage, written branch-free over contiguous slices so that they
//! auto-vectorise. Each function works on one grid row (or one row of faces) and allocates
//! nothing; the caller owns all buffers.
//!
//! Notation: `h` thickness, `n` momentum normal to the face (hu on x-faces, hv on y-faces),
//! `t` the tangential momentum, `s` the fluid mask (1 fluid, 0 solid). Cells next to a solid
//! cell see the mirror state (h, −n, t) of themselves there (reflective, no-penetration
//! walls: numerics notes §4), so the mass flux through a wall face is exactly zero.

use super::real::Real;

mod friction;
pub use friction::FrictionCoeffs;

/// Per-stage constants of the scheme, precomputed once per stage.
#[derive(Debug, Clone, Copy)]
pub struct Coeffs<R> {
    /// g cos ζ (m/s²).
    pub g_normal: R,
    /// g sin ζ (m/s²).
    pub g_slope: R,
    /// θ of the generalised minmod limiter.
    pub theta: R,
    /// h_ε² of the desingularisation (m²).
    pub eps2: R,
    pub h_dry: R,
    pub dt: R,
    pub dt_over_dx: R,
    pub dt_over_dy: R,
    pub inv_dx: R,
    pub inv_dy: R,
    /// Switch off the KT numerical diffusion at faces between two static cells.
    pub static_face_switch: bool,
    /// 1 with basal friction, 0 without (verification of the convective core only).
    pub friction_scale: R,
    /// ν (2.11), zero when viscosity is off.
    pub nu: R,
    pub friction: FrictionCoeffs<R>,
}

/// minmod(a, b, c): the smallest-magnitude argument if all share a sign, else 0.
#[inline(always)]
fn minmod3<R: Real>(a: R, b: R, c: R) -> R {
    a.min(b).min(c).max(R::ZERO) + a.max(b).max(c).min(R::ZERO)
}

/// Limited slope of `q1` between neighbours `q0` and `q2` (generalised minmod).
#[inline(always)]
fn slope<R: Real>(theta: R, q0: R, q1: R, q2: R) -> R {
    minmod3(theta * (q1 - q0), R::HALF * (q2 - q0), theta * (q2 - q1))
}

/// Limited slope of the thickness of cell `q1`. A solid neighbour takes the linear
/// extrapolation from the other side (2 q1 − q_other), or q1 if both are solid, so that a
/// pile leaning on a wall keeps its full surface gradient up to the face and the wall
/// pressure balances it; the mirror value q1 would flatten the last cell and let it creep.
#[inline(always)]
fn slope_h<R: Real>(theta: R, q0: R, q1: R, q2: R, s0: R, s2: R) -> R {
    let (m0, m2) = (R::ONE - s0, R::ONE - s2);
    let two_q1 = q1 + q1;
    let ghost0 = s2 * (two_q1 - q2) + m2 * q1;
    let ghost2 = s0 * (two_q1 - q0) + m0 * q1;
    // Keep both face values non-negative (the positivity argument of KP2007).
    let limit = two_q1;
    slope(theta, s0 * q0 + m0 * ghost0, q1, s2 * q2 + m2 * ghost2)
        .min(limit)
        .max(-limit)
}

/// 2h / (h² + max(h², h_ε²)): multiplies a momentum to give the desingularised velocity,
/// exactly 1/h for h ≥ h_ε and → 0 as h → 0. This is the square-root-free form of the
/// Kurganov–Petrova (2007) desingularisation √2 h / √(h⁴ + max(h⁴, h_ε⁴)) (the same for
/// h ≥ h_ε, and alike below); a square root per call was a large share of the flux cost.
#[inline(always)]
pub fn inv_thickness<R: Real>(h: R, eps2: R) -> R {
    let h2 = h * h;
    (h + h) / (h2 + h2.max(eps2))
}

/// Limited slopes (h, n, t) of a cell from its neighbours before (0) and after (2) along
/// the reconstruction direction. `MASKED = false` is the fast path when no neighbour is
/// solid; otherwise solid neighbours take mirror momenta and an extrapolated thickness.
#[inline(always)]
fn cell_slopes<R: Real, const MASKED: bool>(
    theta: R,
    h: [R; 3],
    n: [R; 3],
    t: [R; 3],
    s0: R,
    s2: R,
) -> [R; 3] {
    if MASKED {
        let (m0, m2) = (R::ONE - s0, R::ONE - s2);
        [
            slope_h(theta, h[0], h[1], h[2], s0, s2),
            slope(theta, n[0] - m0 * n[1], n[1], n[2] - m2 * n[1]),
            slope(theta, t[0] + m0 * t[1], t[1], t[2] + m2 * t[1]),
        ]
    } else {
        [
            slope(theta, h[0], h[1], h[2]),
            slope(theta, n[0], n[1], n[2]),
            slope(theta, t[0], t[1], t[2]),
        ]
    }
}

/// A row of cells (index 1) with their neighbours before (0) and after (2) along the
/// reconstruction direction.
pub struct Line<'a, R> {
    pub h: [&'a [R]; 3],
    pub n: [&'a [R]; 3],
    pub t: [&'a [R]; 3],
    pub s: [&'a [R]; 3],
}

/// Limited slopes (h, n, t) of a row of cells, for faces that take them precomputed.
pub fn slopes<R: Real, const MASKED: bool>(theta: R, l: &Line<'_, R>, out: [&mut [R]; 3]) {
    let [oh, on, ot] = out;
    let len = oh.len();
    let (on, ot) = (&mut on[..len], &mut ot[..len]);
    let [h0, h1, h2] = l.h.map(|x| &x[..len]);
    let [n0, n1, n2] = l.n.map(|x| &x[..len]);
    let [t0, t1, t2] = l.t.map(|x| &x[..len]);
    let [s0, _, s2] = l.s.map(|x| &x[..len]);
    for i in 0..len {
        [oh[i], on[i], ot[i]] = cell_slopes::<R, MASKED>(
            theta,
            [h0[i], h1[i], h2[i]],
            [n0[i], n1[i], n2[i]],
            [t0[i], t1[i], t2[i]],
            s0[i],
            s2[i],
        );
    }
}

/// The cells around a row of faces: two before (0), before (1), after (2) and two after (3)
/// each face, along the reconstruction direction.
pub struct Faces<'a, R> {
    pub h: [&'a [R]; 4],
    pub n: [&'a [R]; 4],
    pub t: [&'a [R]; 4],
    pub s: [&'a [R]; 4],
    /// The limited slopes `[side][var]` of the cells before (1) and after (2) the faces if
    /// precomputed; `None` computes them here from rows 0–3.
    pub slopes: Option<[[&'a [R]; 3]; 2]>,
    /// Cell velocities for the viscous stresses through the faces.
    pub viscous: FaceVelocities<'a, R>,
}

/// Desingularised cell velocities around a row of faces, for the viscous stress
/// ν h^{3/2} D·e through them (numerics notes §3.6), in face coordinates: the normal and
/// tangential components of the cells on each side (0, 1), and the normal component of the
/// cells one step further (`ahead`) and back (`behind`) along the faces on each side, whose
/// four-cell average difference is the normal velocity's derivative along the faces.
pub struct FaceVelocities<'a, R> {
    pub normal: [&'a [R]; 2],
    pub tangential: [&'a [R]; 2],
    pub ahead: [&'a [R]; 2],
    pub behind: [&'a [R]; 2],
    /// 1/Δ normal to the faces and 1/(4Δ) along them (1/m).
    pub inv_spacing: R,
    pub quarter_inv_spacing_along: R,
}

/// Kurganov–Tadmor (2000) central fluxes through a row of faces, from the limited linear
/// reconstruction of (h, n, t), desingularised face velocities, and mirror states at solid
/// neighbours, less the viscous stresses. Writes the mass flux and the total (convective −
/// viscous) normal- and tangential-momentum fluxes: the update takes their differences, so
/// the viscous fluxes need no rows of their own.
/// `MASKED = false` is the fast path when neither side is solid.
pub fn face_fluxes<R: Real, const MASKED: bool>(
    c: &Coeffs<R>,
    fc: &Faces<'_, R>,
    out_h: &mut [R],
    out_n: &mut [R],
    out_t: &mut [R],
) {
    if fc.slopes.is_some() {
        face_loop::<R, MASKED, true>(c, fc, out_h, out_n, out_t);
    } else {
        face_loop::<R, MASKED, false>(c, fc, out_h, out_n, out_t);
    }
}

/// `face_fluxes` with the slopes given (`GIVEN`) or computed in the loop.
#[inline(always)]
fn face_loop<R: Real, const MASKED: bool, const GIVEN: bool>(
    c: &Coeffs<R>,
    fc: &Faces<'_, R>,
    out_h: &mut [R],
    out_n: &mut [R],
    out_t: &mut [R],
) {
    let len = out_h.len();
    let out_n = &mut out_n[..len];
    let out_t = &mut out_t[..len];
    let [h0, h1, h2, h3] = fc.h.map(|x| &x[..len]);
    let [n0, n1, n2, n3] = fc.n.map(|x| &x[..len]);
    let [t0, t1, t2, t3] = fc.t.map(|x| &x[..len]);
    let [s0, s1, s2, s3] = fc.s.map(|x| &x[..len]);
    let given = fc.slopes.unwrap_or([[&[][..]; 3]; 2]);
    let [[gh1, gn1, gt1], [gh2, gn2, gt2]] =
        given.map(|side| side.map(|x| &x[..len * GIVEN as usize]));
    let vel = &fc.viscous;
    let [a1, a2] = vel.normal.map(|x| &x[..len]);
    let [b1, b2] = vel.tangential.map(|x| &x[..len]);
    let [ahead1, ahead2] = vel.ahead.map(|x| &x[..len]);
    let [behind1, behind2] = vel.behind.map(|x| &x[..len]);
    let (inv_dn, quarter_inv_da) = (vel.inv_spacing, vel.quarter_inv_spacing_along);
    let (g, eps2) = (c.g_normal, c.eps2);
    let half_g = R::HALF * g;
    let theta = c.theta;
    for f in 0..len {
        // Limited slopes of both cells: given (x-faces: one slope pass over the row, read
        // back from L1), or recomputed per face (y-faces: measured faster than a pass that
        // stores a row's slopes for the faces below and above it).
        let ([dh1, dn1, dt1], [dh2, dn2, dt2]) = if GIVEN {
            ([gh1[f], gn1[f], gt1[f]], [gh2[f], gn2[f], gt2[f]])
        } else {
            (
                cell_slopes::<R, MASKED>(
                    theta,
                    [h0[f], h1[f], h2[f]],
                    [n0[f], n1[f], n2[f]],
                    [t0[f], t1[f], t2[f]],
                    s0[f],
                    s2[f],
                ),
                cell_slopes::<R, MASKED>(
                    theta,
                    [h1[f], h2[f], h3[f]],
                    [n1[f], n2[f], n3[f]],
                    [t1[f], t2[f], t3[f]],
                    s1[f],
                    s3[f],
                ),
            )
        };
        let (hl, nl, tl) = (
            h1[f] + R::HALF * dh1,
            n1[f] + R::HALF * dn1,
            t1[f] + R::HALF * dt1,
        );
        let (hr, nr, tr) = (
            h2[f] - R::HALF * dh2,
            n2[f] - R::HALF * dn2,
            t2[f] - R::HALF * dt2,
        );
        let (hl2, nl2, tl2, hr2, nr2, tr2) = if MASKED {
            // A solid cell on one side of the face: that side is the mirror of the other.
            let (sl, sr) = (s1[f], s2[f]);
            let (m1, m2) = (R::ONE - sl, R::ONE - sr);
            (
                (sl * hl + m1 * hr).max(R::ZERO),
                sl * nl - m1 * nr,
                sl * tl + m1 * tr,
                (sr * hr + m2 * hl).max(R::ZERO),
                sr * nr - m2 * nl,
                sr * tr + m2 * tl,
            )
        } else {
            (hl, nl, tl, hr, nr, tr)
        };
        // Desingularised velocities (`inv_thickness`, both sides from one division: the
        // denominators are ≥ h_ε² each, so their product stays a normal float); momenta
        // recomputed as h·u for consistency (KP2007).
        let (hl_sq, hr_sq) = (hl2 * hl2, hr2 * hr2);
        let (bl, br) = (hl_sq + hl_sq.max(eps2), hr_sq + hr_sq.max(eps2));
        let two_over = R::TWO / (bl * br);
        let wl = hl2 * br * two_over;
        let wr = hr2 * bl * two_over;
        let (ul, vl, ur, vr) = (nl2 * wl, tl2 * wl, nr2 * wr, tr2 * wr);
        let (ql, qr) = (hl2 * ul, hr2 * ur);
        let (pl, pr) = (hl2 * vl, hr2 * vr);
        let a = (ul.abs() + (g * hl2).sqrt()).max(ur.abs() + (g * hr2).sqrt());
        // Static-face switch (numerics notes §2.4b): no numerical diffusion between two cells
        // that are both exactly at rest, so a static pile does not creep through it.
        let rigid = c.static_face_switch
            & (n1[f] == R::ZERO)
            & (t1[f] == R::ZERO)
            & (n2[f] == R::ZERO)
            & (t2[f] == R::ZERO);
        let a = R::select(rigid, R::ZERO, a);
        // Viscous stress ν h_f^{3/2} (D_nn, D_nt) from the cell velocities; none through a
        // face touching a solid cell (free-slip, stress-free walls).
        let hf = R::HALF * (h1[f] + h2[f]);
        let mut k = c.nu * hf * hf.sqrt();
        if MASKED {
            k = k * s1[f] * s2[f];
        }
        let d_nn = (a2[f] - a1[f]) * inv_dn;
        let d_tn = (b2[f] - b1[f]) * inv_dn;
        let d_na = (ahead1[f] + ahead2[f] - behind1[f] - behind2[f]) * quarter_inv_da;
        out_h[f] = R::HALF * (ql + qr - a * (hr2 - hl2));
        out_n[f] = R::HALF
            * (ql * ul + half_g * hl2 * hl2 + qr * ur + half_g * hr2 * hr2 - a * (qr - ql))
            - k * d_nn;
        out_t[f] = R::HALF * (ql * vl + qr * vr - a * (pr - pl)) - k * R::HALF * (d_na + d_tn);
    }
}

/// Inputs of the cell update of one row.
pub struct RowUpdate<'a, R> {
    /// Stage-start state of the row's interior cells.
    pub h: &'a [R],
    pub m: &'a [R],
    pub n: &'a [R],
    /// Desingularised stage-start velocities of the row's interior cells.
    pub u: &'a [R],
    pub v: &'a [R],
    /// Fluid mask of the row's cells; `None` if none is solid (the update skips the mask).
    pub s: Option<&'a [R]>,
    /// x-face fluxes (convective − viscous), `cells + 1` long: mass, x-momentum, y-momentum.
    pub fx: [&'a [R]; 3],
    /// y-face fluxes (convective − viscous) below and above the row: mass, y-momentum
    /// (normal), x-momentum.
    pub gy_below: [&'a [R]; 3],
    pub gy_above: [&'a [R]; 3],
}

/// Reduction of a slice with 16 independent accumulators over exact 16-element chunks, so
/// that it vectorises (one vector op per chunk, no bounds checks) without reassociating
/// floating-point sums behind the compiler's back.
#[inline(always)]
pub fn reduce_lanes<R: Real>(xs: &[R], init: R, op: impl Fn(R, R) -> R) -> R {
    const LANES: usize = 16;
    let mut acc = [init; LANES];
    let chunks = xs.chunks_exact(LANES);
    let rest = chunks.remainder();
    for chunk in chunks {
        for (a, x) in acc.iter_mut().zip(chunk) {
            *a = op(*a, *x);
        }
    }
    let mut r = init;
    for a in acc {
        r = op(r, a);
    }
    for x in rest {
        r = op(r, *x);
    }
    r
}

/// Where the cell update of one row writes: the new state, its desingularised velocities
/// (the next stage's input), and scratch rows.
pub struct RowOutput<'a, R> {
    pub h: &'a mut [R],
    pub m: &'a mut [R],
    pub n: &'a mut [R],
    pub u: &'a mut [R],
    pub v: &'a mut [R],
    /// Scratch: clamp volumes, then |u| + c and |v| + c of the new state.
    pub clamp: &'a mut [R],
    pub speed: [&'a mut [R]; 2],
    /// Per cell: zero iff the cell is exactly static through the stage (input and output
    /// momenta zero, thickness unchanged); the sweep's static-tile bookkeeping reads it.
    pub activity: &'a mut [R],
}

/// Sums and maxima of a row's update.
#[derive(Debug, Clone, Copy)]
pub struct RowSums<R> {
    /// Volume per unit cell area added by the positivity clamp.
    pub clamp: R,
    /// Σ (hu + hv) of the new state: not finite iff some momentum is not (NaN-propagating;
    /// a non-finite thickness shows in `clamp`).
    pub checksum: R,
    /// max |u| + c, max |v| + c and max h of the new state (only with `COMBINE`, whose
    /// result sets the next step's dt; zero otherwise).
    pub maxima: [R; 3],
}

/// Forward-Euler update of one row with the friction projection (numerics notes §2.3), and
/// for the second SSP-RK2 stage (`COMBINE`) the average with the old state already in `out`.
/// Also writes the new state's velocities, so that no separate pass over the grid is needed.
pub fn update_row<R: Real, const COMBINE: bool, const KAPPA_ONE: bool>(
    c: &Coeffs<R>,
    r: &RowUpdate<'_, R>,
    out: RowOutput<'_, R>,
) -> RowSums<R> {
    let RowOutput {
        h,
        m,
        n,
        u,
        v,
        clamp,
        speed: [sx, sy],
        activity,
    } = out;
    if r.s.is_some() {
        update_row_slices::<R, COMBINE, KAPPA_ONE, true>(
            c, r, h, m, n, u, v, clamp, sx, sy, activity,
        )
    } else {
        update_row_slices::<R, COMBINE, KAPPA_ONE, false>(
            c, r, h, m, n, u, v, clamp, sx, sy, activity,
        )
    }
}

/// `update_row` on separate `&mut` arguments: only function arguments tell LLVM that the
/// output rows do not alias (slices inside a struct do not), and without that it does not
/// vectorise the loop (3× slower).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn update_row_slices<R: Real, const COMBINE: bool, const KAPPA_ONE: bool, const MASKED: bool>(
    c: &Coeffs<R>,
    r: &RowUpdate<'_, R>,
    out_h: &mut [R],
    out_m: &mut [R],
    out_n: &mut [R],
    out_u: &mut [R],
    out_v: &mut [R],
    clamp: &mut [R],
    speed_x: &mut [R],
    speed_y: &mut [R],
    activity: &mut [R],
) -> RowSums<R> {
    let len = out_h.len();
    let activity = &mut activity[..len];
    let (out_m, out_n) = (&mut out_m[..len], &mut out_n[..len]);
    let (out_u, out_v) = (&mut out_u[..len], &mut out_v[..len]);
    let clamp = &mut clamp[..len];
    let (speed_x, speed_y) = (&mut speed_x[..len], &mut speed_y[..len]);
    let (h, m, n, u, v) = (
        &r.h[..len],
        &r.m[..len],
        &r.n[..len],
        &r.u[..len],
        &r.v[..len],
    );
    let s = &r.s.unwrap_or(&[])[..len * MASKED as usize];
    let [fh, fm, fn_] = r.fx.map(|x| &x[..len + 1]);
    let [gbh, gbn, gbt] = r.gy_below.map(|x| &x[..len]);
    let [gah, gan, gat] = r.gy_above.map(|x| &x[..len]);
    let fr = &c.friction;
    let (dt, lx, ly) = (c.dt, c.dt_over_dx, c.dt_over_dy);
    let g_dt = c.g_normal * dt * c.friction_scale;
    let slope_dt = c.g_slope * dt;
    for i in 0..len {
        let (hs, ms, ns) = (h[i], m[i], n[i]);
        // Mass: conservative flux difference.
        let h_raw = hs - lx * (fh[i + 1] - fh[i]) - ly * (gah[i] - gbh[i]);
        let h_new = h_raw.max(R::ZERO);
        clamp[i] = h_new - h_raw;
        // Momentum without friction: flux differences (viscous stresses included) and gravity.
        let mx = ms - lx * (fm[i + 1] - fm[i]) - ly * (gat[i] - gbt[i]) + slope_dt * hs;
        let my = ns - lx * (fn_[i + 1] - fn_[i]) - ly * (gan[i] - gbn[i]);
        // Friction threshold: μ_S,max for material static at the stage start, else μ(h, Fr).
        let was_static = ms == R::ZERO && ns == R::ZERO;
        let froude = ((u[i] * u[i] + v[i] * v[i]) / (c.g_normal * hs).max(R::of(1e-30))).sqrt();
        let (mu_static, mu_moving) = fr.thresholds::<KAPPA_ONE>(hs, froude, h_new);
        let mu = R::select(was_static, mu_static, mu_moving);
        // Projection (soft threshold): stop exactly if the impulse cannot overcome friction.
        let tau = g_dt * h_new * mu;
        let norm = (mx * mx + my * my).sqrt();
        let keep = (R::ONE - tau / norm.max(R::of(1e-30))).max(R::ZERO);
        let mut keep = R::select(h_new >= c.h_dry, keep, R::ZERO);
        let mut h_out = h_new;
        if MASKED {
            keep = keep * s[i];
            h_out = h_out * s[i];
        }
        let (m_out, n_out) = (keep * mx, keep * my);
        activity[i] = (h_out - hs).abs() + ms.abs() + ns.abs() + m_out.abs() + n_out.abs();
        let (h_out, m_out, n_out) = if COMBINE {
            (
                R::HALF * (out_h[i] + h_out),
                R::HALF * (out_m[i] + m_out),
                R::HALF * (out_n[i] + n_out),
            )
        } else {
            (h_out, m_out, n_out)
        };
        out_h[i] = h_out;
        out_m[i] = m_out;
        out_n[i] = n_out;
        // Velocities of the stored (rounded) state: bitwise those a separate pass would give.
        let (u_out, v_out) = cell_velocity(c, h_out, m_out, n_out);
        out_u[i] = u_out;
        out_v[i] = v_out;
        if COMBINE {
            [speed_x[i], speed_y[i]] = wave_speeds(c, h_out, u_out, v_out);
        }
    }
    let (out_h, out_m, out_n) = (&out_h[..len], &out_m[..len], &out_n[..len]);
    let add = |a: R, b: R| a + b;
    let max = |a: R, b: R| a.max(b);
    let maxima = if COMBINE {
        [
            reduce_lanes(speed_x, R::ZERO, max),
            reduce_lanes(speed_y, R::ZERO, max),
            reduce_lanes(out_h, R::ZERO, max),
        ]
    } else {
        [R::ZERO; 3]
    };
    RowSums {
        clamp: reduce_lanes(clamp, R::ZERO, add),
        checksum: reduce_lanes(out_m, R::ZERO, add) + reduce_lanes(out_n, R::ZERO, add),
        maxima,
    }
}

/// Desingularised velocity (u, v) of a cell of thickness `h` and momenta (`m`, `n`).
#[inline(always)]
pub fn cell_velocity<R: Real>(c: &Coeffs<R>, h: R, m: R, n: R) -> (R, R) {
    let w = inv_thickness(h, c.eps2);
    (m * w, n * w)
}

/// Wave speeds |u| + √(g h cos ζ) and |v| + √(g h cos ζ) of a cell, the CFL condition's input.
#[inline(always)]
pub fn wave_speeds<R: Real>(c: &Coeffs<R>, h: R, u: R, v: R) -> [R; 2] {
    let cel = (c.g_normal * h).sqrt();
    [u.abs() + cel, v.abs() + cel]
}

/// Desingularised velocities of a row of cells and their wave-speed maxima
/// (max |u| + c, max |v| + c, max h, and a NaN-propagating checksum); `sx`, `sy` are scratch.
/// Used for ghost cells, and for the whole grid when the state was set from outside (the
/// stage sweep writes the interior's). Without `MAXIMA` only the checksum is returned.
#[allow(clippy::too_many_arguments)]
pub fn velocities<R: Real, const MAXIMA: bool>(
    c: &Coeffs<R>,
    h: &[R],
    m: &[R],
    n: &[R],
    u: &mut [R],
    v: &mut [R],
    sx: &mut [R],
    sy: &mut [R],
) -> [R; 4] {
    let len = h.len();
    let (m, n, u, v) = (&m[..len], &n[..len], &mut u[..len], &mut v[..len]);
    let (sx, sy) = (&mut sx[..len], &mut sy[..len]);
    for i in 0..len {
        let (ui, vi) = cell_velocity(c, h[i], m[i], n[i]);
        u[i] = ui;
        v[i] = vi;
        if MAXIMA {
            [sx[i], sy[i]] = wave_speeds(c, h[i], ui, vi);
        }
    }
    let (u, v, sx, sy) = (&u[..len], &v[..len], &sx[..len], &sy[..len]);
    let max = |a: R, b: R| a.max(b);
    let add = |a: R, b: R| a + b;
    let checksum = reduce_lanes(h, R::ZERO, add)
        + reduce_lanes(u, R::ZERO, add)
        + reduce_lanes(v, R::ZERO, add);
    if !MAXIMA {
        return [R::ZERO, R::ZERO, R::ZERO, checksum];
    }
    [
        reduce_lanes(sx, R::ZERO, max),
        reduce_lanes(sy, R::ZERO, max),
        reduce_lanes(h, R::ZERO, max),
        checksum,
    ]
}

#[cfg(test)]
mod tests;
