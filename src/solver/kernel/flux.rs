//! Central fluxes through a row of faces (numerics notes §3.3): Kurganov–Tadmor (2000), or
//! the central-upwind variant of Kurganov, Noelle & Petrova (2001) with one-sided local
//! speeds, optionally with the tangential momentum upwinded by the mass flux (the HLLC
//! treatment of the shear wave). Desingularised face velocities (§3.4), bounded by the two
//! cells' speeds, mirror states at walls (§4) and the viscous stresses of (2.2) folded in
//! (§3.6).

use super::Coeffs;
use super::limiter::cell_slopes;
use crate::solver::config::FluxScheme;
use crate::solver::real::Real;

/// `FluxScheme` as a const parameter of the face loop (one monomorphised loop per scheme,
/// so the default Kurganov–Tadmor loop is exactly the one it always was).
const KT: u8 = 0;
const CU: u8 = 1;
const CU_CONTACT: u8 = 2;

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
    /// Cell velocities, for the viscous stresses through the faces and the bound on the face
    /// velocities.
    pub viscous: FaceVelocities<'a, R>,
}

/// Desingularised cell velocities around a row of faces, for the viscous stress
/// ν h^{3/2} D·e through them (numerics notes §3.6), in face coordinates: the normal and
/// tangential components of the cells on each side (0, 1), and the normal component of the
/// cells one step further (`ahead`) and back (`behind`) along the faces on each side, whose
/// four-cell average difference is the normal velocity's derivative along the faces. The
/// two cells' components also bound the face velocities.
pub struct FaceVelocities<'a, R> {
    pub normal: [&'a [R]; 2],
    pub tangential: [&'a [R]; 2],
    pub ahead: [&'a [R]; 2],
    pub behind: [&'a [R]; 2],
    /// 1/Δ normal to the faces and 1/(4Δ) along them (1/m).
    pub inv_spacing: R,
    pub quarter_inv_spacing_along: R,
}

/// Central fluxes (`c.flux`) through a row of faces, from the limited linear
/// reconstruction of (h, n, t), desingularised face velocities, and mirror states at solid
/// neighbours, less the viscous stresses. Writes the mass flux and the total (convective −
/// viscous) normal- and tangential-momentum fluxes: the update takes their differences, so
/// the viscous fluxes need no rows of their own.
/// `MASKED = false` is the fast path when neither side is solid.
#[inline(always)]
pub fn face_fluxes<R: Real, const MASKED: bool>(
    c: &Coeffs<R>,
    fc: &Faces<'_, R>,
    out_h: &mut [R],
    out_n: &mut [R],
    out_t: &mut [R],
) {
    match c.flux {
        FluxScheme::KurganovTadmor => with_slopes::<R, MASKED, KT>(c, fc, out_h, out_n, out_t),
        FluxScheme::CentralUpwind => with_slopes::<R, MASKED, CU>(c, fc, out_h, out_n, out_t),
        FluxScheme::CentralUpwindContact => {
            with_slopes::<R, MASKED, CU_CONTACT>(c, fc, out_h, out_n, out_t)
        }
    }
}

#[inline(always)]
fn with_slopes<R: Real, const MASKED: bool, const FLUX: u8>(
    c: &Coeffs<R>,
    fc: &Faces<'_, R>,
    out_h: &mut [R],
    out_n: &mut [R],
    out_t: &mut [R],
) {
    if fc.slopes.is_some() {
        face_loop::<R, MASKED, true, FLUX>(c, fc, out_h, out_n, out_t);
    } else {
        face_loop::<R, MASKED, false, FLUX>(c, fc, out_h, out_n, out_t);
    }
}

/// `face_fluxes` with the slopes given (`GIVEN`) or computed in the loop, for the scheme
/// `FLUX`.
#[inline(always)]
fn face_loop<R: Real, const MASKED: bool, const GIVEN: bool, const FLUX: u8>(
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
        // Face velocities within the two cells' speeds, component by component: where a
        // limited slope takes a face thickness near zero but not its momentum (beside a wall,
        // at a front), n/h would exceed every speed around it, and KT's diffusion speed
        // a = |u| + c with it (a 0.06 m face of a 0.48 m cell beside a block: 4699 m/s from
        // cells at 542 m/s). The bound is symmetric, so a wall's mirror state stays a mirror.
        let (u_cap, v_cap) = (a1[f].abs().max(a2[f].abs()), b1[f].abs().max(b2[f].abs()));
        let bounded = |x: R, cap: R| x.max(R::ZERO - cap).min(cap);
        let (ul, ur) = (bounded(ul, u_cap), bounded(ur, u_cap));
        let (vl, vr) = (bounded(vl, v_cap), bounded(vr, v_cap));
        let (ql, qr) = (hl2 * ul, hr2 * ur);
        let (pl, pr) = (hl2 * vl, hr2 * vr);
        let (cl, cr) = ((g * hl2).sqrt(), (g * hr2).sqrt());
        // Static-face switch (numerics notes §2.4b): no numerical diffusion between two cells
        // that are both exactly at rest, so a static pile does not creep through it.
        let rigid = c.static_face_switch
            & (n1[f] == R::ZERO)
            & (t1[f] == R::ZERO)
            & (n2[f] == R::ZERO)
            & (t2[f] == R::ZERO);
        // Viscous stress ν h_f^{3/2} (D_nn, D_nt) from the cell velocities, with
        // h_f^{3/2} = √h̄ · H (h̄ the two cells' mean, H = h1 h2/h̄ their harmonic mean):
        // h̄^{3/2} to second order where they are alike, but at most √2 h_i √h_j on either
        // side i at a front, so a precursor cell beside a thick flow stays inside the explicit
        // limit (`viscous_step_limit_s`). None through a face touching a solid cell
        // (free-slip, stress-free walls).
        let mean = R::HALF * (h1[f] + h2[f]);
        // ν (h₁ h₂): the product of the two sides first, so that the mirror (sides swapped)
        // rounds alike.
        let mut k = c.nu * (h1[f] * h2[f]) / mean.max(eps2).sqrt();
        if MASKED {
            k = k * s1[f] * s2[f];
        }
        let d_nn = (a2[f] - a1[f]) * inv_dn;
        let d_tn = (b2[f] - b1[f]) * inv_dn;
        // Differences first: exactly zero for a flow uniform along the faces, and exactly
        // odd under the mirror that swaps `ahead` and `behind`, so a flow symmetric about a
        // centre line stays symmetric bit for bit (((a₁ + a₂) − b₁) − b₂ leaves the rounding
        // of a₁ + a₂: in f32 a seed of ~1e-11 m/s that the dead zone and the levees grew to
        // a 0.2 mm asymmetry behind the block, docs/validation.md).
        let d_na = ((ahead1[f] - behind1[f]) + (ahead2[f] - behind2[f])) * quarter_inv_da;
        let viscous_n = k * d_nn;
        let viscous_t = k * R::HALF * (d_na + d_tn);
        let (pressure_l, pressure_r) = (half_g * hl2 * hl2, half_g * hr2 * hr2);
        if FLUX == KT {
            let a = (ul.abs() + cl).max(ur.abs() + cr);
            let a = R::select(rigid, R::ZERO, a);
            out_h[f] = R::HALF * (ql + qr - a * (hr2 - hl2));
            // Each side's flux summed on its own first: mirror-exact (sides swapped).
            out_n[f] = R::HALF * ((ql * ul + pressure_l) + (qr * ur + pressure_r) - a * (qr - ql))
                - viscous_n;
            out_t[f] = R::HALF * (ql * vl + qr * vr - a * (pr - pl)) - viscous_t;
        } else {
            // One-sided local speeds (KNP 2001): H = w⁻F(U⁻) + w⁺F(U⁺) + d (U⁺ − U⁻) with
            // w⁻ = a⁺/(a⁺ − a⁻), w⁺ = −a⁻/(a⁺ − a⁻), d = a⁺a⁻/(a⁺ − a⁻); the central average
            // where both speeds vanish (a rigid or dry face), as Kurganov–Tadmor there.
            let a_plus = R::select(rigid, R::ZERO, (ul + cl).max(ur + cr).max(R::ZERO));
            let a_minus = R::select(rigid, R::ZERO, (ul - cl).min(ur - cr).min(R::ZERO));
            let spread = a_plus - a_minus;
            let moving = spread > R::ZERO;
            let inv = R::ONE / R::select(moving, spread, R::ONE);
            let w_l = R::select(moving, a_plus * inv, R::HALF);
            let w_r = R::select(moving, R::ZERO - a_minus * inv, R::HALF);
            let d = a_plus * a_minus * inv;
            let mass = w_l * ql + w_r * qr + d * (hr2 - hl2);
            out_h[f] = mass;
            out_n[f] = w_l * (ql * ul + pressure_l) + w_r * (qr * ur + pressure_r) + d * (qr - ql)
                - viscous_n;
            out_t[f] = if FLUX == CU_CONTACT {
                // The tangential velocity is carried by the mass flux from its upwind side,
                // so the shear wave (a contact) gets no numerical diffusion.
                mass * R::select(mass >= R::ZERO, vl, vr) - viscous_t
            } else {
                w_l * (ql * vl) + w_r * (qr * vr) + d * (pr - pl) - viscous_t
            };
        }
    }
}
