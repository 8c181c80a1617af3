//! The limited linear reconstruction: generalised minmod slopes (numerics notes §3.2) with
//! the wall treatment of solid neighbours (§4: mirror momenta, extrapolated thickness).

use crate::solver::real::Real;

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

/// Limited slopes (h, n, t) of a cell from its neighbours before (0) and after (2) along
/// the reconstruction direction. `MASKED = false` is the fast path when no neighbour is
/// solid; otherwise solid neighbours take mirror momenta and an extrapolated thickness.
#[inline(always)]
pub(super) fn cell_slopes<R: Real, const MASKED: bool>(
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
/// Inlined into the sweep's x-face pass, as the compiler did while the kernel was one file
/// (out of line it cost ~3 % of the CPU time of a step).
#[inline(always)]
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
