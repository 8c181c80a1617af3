//! The flux through one face: limited linear reconstruction from both sides (numerics notes
//! §3.2, walls §4), the Kurganov–Tadmor (2000) central flux (§3.3) with desingularised face
//! velocities (§3.4) and the static-face switch (§2.4b), less the viscous stress of (2.2)
//! (§3.6).

use super::{Field, Scheme};

/// Which faces: x-faces, between cells (i − 1, j) and (i, j), or y-faces, between
/// (i, j − 1) and (i, j).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Normal {
    X,
    Y,
}

/// A state in face coordinates: thickness, momentum normal to the face, momentum along it.
#[derive(Debug, Clone, Copy, Default)]
struct Local {
    h: f64,
    n: f64,
    t: f64,
}

/// minmod(a, b, c): the smallest of the three if all are positive, the largest if all are
/// negative, else 0.
fn minmod(a: f64, b: f64, c: f64) -> f64 {
    if a > 0.0 && b > 0.0 && c > 0.0 {
        a.min(b).min(c)
    } else if a < 0.0 && b < 0.0 && c < 0.0 {
        a.max(b).max(c)
    } else {
        0.0
    }
}

/// The generalised-minmod slope of q1 between q0 and q2, as a difference per cell (numerics
/// notes §3.2 times Δ): minmod(θ (q1 − q0), (q2 − q0)/2, θ (q2 − q1)).
fn limited(theta: f64, q0: f64, q1: f64, q2: f64) -> f64 {
    minmod(theta * (q1 - q0), 0.5 * (q2 - q0), theta * (q2 - q1))
}

/// Slopes of cell `c` between its neighbours `before` and `after` (`None`: solid). A solid
/// neighbour is replaced by a ghost with the mirrored normal momentum, the same tangential
/// momentum and the thickness extrapolated linearly from the other side, 2h − h_other (h if
/// both are solid), so that a pile against a wall keeps its surface gradient. The
/// thickness slope is at most 2h in size, which keeps both face values non-negative.
fn slopes(theta: f64, before: Option<Local>, c: Local, after: Option<Local>) -> Local {
    let ghost = |other: Option<Local>| Local {
        h: other.map_or(c.h, |o| 2.0 * c.h - o.h),
        n: -c.n,
        t: c.t,
    };
    let b = before.unwrap_or_else(|| ghost(after));
    let a = after.unwrap_or_else(|| ghost(before));
    Local {
        h: limited(theta, b.h, c.h, a.h).clamp(-2.0 * c.h, 2.0 * c.h),
        n: limited(theta, b.n, c.n, a.n),
        t: limited(theta, b.t, c.t, a.t),
    }
}

/// The states on the low (−) and high (+) side of a face, from the four cells around it
/// along the normal (`None`: solid): each side's linear reconstruction at the face, and at
/// a wall face the mirror (h, −n, t) of the fluid side's (numerics notes §4).
fn face_states(theta: f64, cells: [Option<Local>; 4]) -> (Local, Local) {
    let [far_low, low, high, far_high] = cells;
    let from_low = low.map(|c| {
        let d = slopes(theta, far_low, c, high);
        Local {
            h: c.h + 0.5 * d.h,
            n: c.n + 0.5 * d.n,
            t: c.t + 0.5 * d.t,
        }
    });
    let from_high = high.map(|c| {
        let d = slopes(theta, low, c, far_high);
        Local {
            h: c.h - 0.5 * d.h,
            n: c.n - 0.5 * d.n,
            t: c.t - 0.5 * d.t,
        }
    });
    let mirror = |s: Local| Local { n: -s.n, ..s };
    match (from_low, from_high) {
        (Some(l), Some(h)) => (l, h),
        (Some(l), None) => (l, mirror(l)),
        (None, Some(h)) => (mirror(h), h),
        (None, None) => (Local::default(), Local::default()),
    }
}

/// KT central flux [mass, normal momentum, tangential momentum] between the states `lo` and
/// `hi`: ½ (F(lo) + F(hi)) − ½ a (U(hi) − U(lo)), a = max(|u| + √(g h cos ζ)) of the two
/// sides, with u desingularised, each component bounded by `caps` (the larger of the two
/// cells' speeds in it), and the momenta recomputed as h·u (KP2007); a = 0 at a `rigid` face
/// (both cells at rest: the static-face switch).
fn central_flux(s: &Scheme, lo: Local, hi: Local, rigid: bool, caps: (f64, f64)) -> [f64; 3] {
    let bounded = |x: f64, cap: f64| x.clamp(-cap, cap);
    let (u_lo, v_lo) = (s.velocity(lo.h, lo.n), s.velocity(lo.h, lo.t));
    let (u_hi, v_hi) = (s.velocity(hi.h, hi.n), s.velocity(hi.h, hi.t));
    let (u_lo, u_hi) = (bounded(u_lo, caps.0), bounded(u_hi, caps.0));
    let (v_lo, v_hi) = (bounded(v_lo, caps.1), bounded(v_hi, caps.1));
    let (q_lo, q_hi) = (lo.h * u_lo, hi.h * u_hi);
    let (p_lo, p_hi) = (lo.h * v_lo, hi.h * v_hi);
    let speed = |u: f64, h: f64| u.abs() + (s.g_cos * h).sqrt();
    let a = if rigid {
        0.0
    } else {
        speed(u_lo, lo.h).max(speed(u_hi, hi.h))
    };
    let pressure = |h: f64| 0.5 * s.g_cos * h * h;
    [
        0.5 * (q_lo + q_hi) - 0.5 * a * (hi.h - lo.h),
        0.5 * (q_lo * u_lo + pressure(lo.h) + q_hi * u_hi + pressure(hi.h))
            - 0.5 * a * (q_hi - q_lo),
        0.5 * (q_lo * v_lo + q_hi * v_hi) - 0.5 * a * (p_hi - p_lo),
    ]
}

/// Fluxes [mass, x-momentum, y-momentum] (convective − viscous) through the face on the low
/// side of cell (i, j) along `normal`, for the field at time t.
pub fn face_flux(
    s: &Scheme,
    field: &Field,
    t: f64,
    i: isize,
    j: isize,
    normal: Normal,
) -> [f64; 3] {
    // Steps along the normal and along the face, and the spacings.
    let (across, along, d_across, d_along) = match normal {
        Normal::X => ((1, 0), (0, 1), s.dx, s.dy),
        Normal::Y => ((0, 1), (1, 0), s.dy, s.dx),
    };
    // The cell k steps across the face and l along it from (i, j), in face coordinates.
    let at = |k: isize, l: isize| {
        let (c, solid) = s.cell(
            field,
            t,
            i + k * across.0 + l * along.0,
            j + k * across.1 + l * along.1,
        );
        let (m_normal, m_along) = match normal {
            Normal::X => (c.hu, c.hv),
            Normal::Y => (c.hv, c.hu),
        };
        let local = Local {
            h: c.h,
            n: m_normal,
            t: m_along,
        };
        (local, solid)
    };
    let fluid = |(c, solid): (Local, bool)| (!solid).then_some(c);
    let (lo, hi) = face_states(s.theta, [-2, -1, 0, 1].map(|k| fluid(at(k, 0))));
    let ((a, a_solid), (b, b_solid)) = (at(-1, 0), at(0, 0));
    let at_rest = |c: Local| c.n == 0.0 && c.t == 0.0;
    let rigid = s.static_face_switch && at_rest(a) && at_rest(b);
    // The two cells' velocities (zero in solid cells): the bound on the face velocities and
    // the viscous stress's normal derivatives.
    let velocity = |k: isize, l: isize| {
        let (c, _) = at(k, l);
        (s.velocity(c.h, c.n), s.velocity(c.h, c.t))
    };
    let (un_lo, ut_lo) = velocity(-1, 0);
    let (un_hi, ut_hi) = velocity(0, 0);
    let caps = (un_lo.abs().max(un_hi.abs()), ut_lo.abs().max(ut_hi.abs()));
    let [mass, normal_flux, tangential_flux] = central_flux(s, lo, hi, rigid, caps);

    // Viscous stress ν h_f^{3/2} (D_nn, D_nt) with h_f^{3/2} = √(mean) × (harmonic mean) of
    // the two cells (h_f^{3/2} to second order, bounded by the thinner side at a front), from
    // the cells' velocities (zero in solid cells): D_nn = ∂u_n/∂n, D_nt = ½ (∂u_n/∂a + ∂u_t/∂n),
    // ∂/∂a along the face from the four cells around it. None through a wall face (free slip).
    let (mean, harmonic) = (0.5 * (a.h + b.h), 2.0 * a.h * b.h / (a.h + b.h));
    let k = if a_solid || b_solid || mean == 0.0 {
        0.0
    } else {
        s.nu * mean.sqrt() * harmonic
    };
    let dun_dn = (un_hi - un_lo) / d_across;
    let dut_dn = (ut_hi - ut_lo) / d_across;
    let dun_da = (velocity(-1, 1).0 + velocity(0, 1).0 - velocity(-1, -1).0 - velocity(0, -1).0)
        / (4.0 * d_along);
    let normal_total = normal_flux - k * dun_dn;
    let tangential_total = tangential_flux - k * 0.5 * (dun_da + dut_dn);
    match normal {
        Normal::X => [mass, normal_total, tangential_total],
        Normal::Y => [mass, tangential_total, normal_total],
    }
}
