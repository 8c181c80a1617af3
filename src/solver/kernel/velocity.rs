//! Desingularised velocities (numerics notes §3.4) and wave speeds of cells.

use super::Coeffs;
use super::reduce::reduce_lanes;
use crate::solver::real::Real;

/// 2h / (h² + max(h², h_ε²)): multiplies a momentum to give the desingularised velocity,
/// exactly 1/h for h ≥ h_ε and → 0 as h → 0. This is the square-root-free form of the
/// Kurganov–Petrova (2007) desingularisation √2 h / √(h⁴ + max(h⁴, h_ε⁴)) (the same for
/// h ≥ h_ε, and alike below); a square root per call was a large share of the flux cost.
#[inline(always)]
pub fn inv_thickness<R: Real>(h: R, eps2: R) -> R {
    let h2 = h * h;
    (h + h) / (h2 + h2.max(eps2))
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
