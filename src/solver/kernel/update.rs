//! The cell update of one row: forward Euler with gravity and the friction projection
//! (numerics notes §2.3; friction law (2.5)–(2.8)), and the SSP-RK2 average in the second
//! stage.
//!
//! The thickness of the step's result is the compensated pair h + h_lo (`layout::State`),
//! updated in f64 in the second stage as hⁿ + ½ dt (L₁ + L₂): the mass fluxes of both stages
//! summed per face (`sweep::MassFluxes`), so a flux leaves one cell exactly as it enters the
//! next and the volume is conserved to f64 round-off with f32 fields. Without clamps that is
//! ½ (Uⁿ + E(U¹)), the SSP-RK2 average, exactly; the first stage's U¹ only feeds the second
//! stage's fluxes and friction, and is updated in R.

use super::Coeffs;
use super::reduce::reduce_lanes;
use super::velocity::{cell_velocity, wave_speeds};
use crate::solver::real::Real;

/// A cell whose new momentum is below this speed (|hu| + |hv| < h · 1e-12 m/s: 3 cm in a
/// thousand years) is set exactly at rest. The friction law's hysteresis (μ_S,max for a cell
/// at rest at the stage start, (2.5)–(2.8)) and the static-face switch act on exact rest,
/// and without a floor of its own rest fell where each float format's rounding leaves an
/// exact zero: f32 resolves a momentum to ~1e-7 of the terms it is summed from, f64 to
/// ~1e-16, so an f32 run stopped cells that an f64 run kept crawling (at the supercritical
/// steady state the f64 run had cells at 7e-16 m/s, the f32 run none below 1.8e-5 m/s), and
/// the two left different static piles: their forces 2.7 % apart, 0.03 % with the floor
/// (docs/validation.md, "Mirror-exact fluxes, a floor for rest and one sub-step under the
/// cap"). The floor lies far below every speed the model resolves (the dead zone's creep is
/// 4e-6 m/s and more, the reported static threshold 1 mm/s).
pub const REST_SPEED_M_S: f64 = 1e-12;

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
    /// Second stage: the first stage's mass fluxes through the row's x-faces and its y-faces
    /// below and above (`sweep::MassFluxes`), which the thickness update adds to this stage's.
    pub first_stage_mass: Option<[&'a [R]; 3]>,
}

/// Where the cell update of one row writes: the new state, its desingularised velocities
/// (the next stage's input), and scratch rows.
pub struct RowOutput<'a, R> {
    pub h: &'a mut [R],
    pub h_lo: &'a mut [R],
    pub m: &'a mut [R],
    pub n: &'a mut [R],
    pub u: &'a mut [R],
    pub v: &'a mut [R],
    /// Scratch: clamp volumes (per unit cell area), then |u| + c and |v| + c of the new state.
    pub clamp: &'a mut [R],
    pub speed: [&'a mut [R]; 2],
    /// Per cell: zero iff the cell is exactly static through the stage (input and output
    /// momenta zero, thickness unchanged: U¹ against Uⁿ in the first stage, the step's result
    /// against Uⁿ in the second); the sweep's static-tile bookkeeping reads it.
    pub activity: &'a mut [R],
}

/// Sums and maxima of a row's update.
#[derive(Debug, Clone, Copy)]
pub struct RowSums<R> {
    /// Volume per unit cell area added by the positivity clamp (of the step's result in the
    /// second stage; of U¹, which the budget does not count, in the first).
    pub clamp: R,
    /// Σ (hu + hv) of the new state: not finite iff some momentum is not (NaN-propagating;
    /// a non-finite thickness shows in `clamp`).
    pub checksum: R,
    /// max |u| + c, max |v| + c and max h of the new state (second stage only: its result
    /// sets the next step's dt; zero otherwise).
    pub maxima: [R; 3],
}

/// Forward-Euler update of one row with the friction projection (numerics notes §2.3), and
/// in the second SSP-RK2 stage (`SECOND_STAGE`) the average ½ (Uⁿ + E(U¹)) with Uⁿ already
/// in `out`. Also writes the new state's velocities, so that no separate pass over the grid
/// is needed.
#[inline(always)]
pub fn update_row<R: Real, const SECOND_STAGE: bool, const KAPPA_ONE: bool>(
    c: &Coeffs<R>,
    r: &RowUpdate<'_, R>,
    out: RowOutput<'_, R>,
) -> RowSums<R> {
    let RowOutput {
        h,
        h_lo,
        m,
        n,
        u,
        v,
        clamp,
        speed: [sx, sy],
        activity,
    } = out;
    if r.s.is_some() {
        update_row_slices::<R, SECOND_STAGE, KAPPA_ONE, true>(
            c, r, h, h_lo, m, n, u, v, clamp, sx, sy, activity,
        )
    } else {
        update_row_slices::<R, SECOND_STAGE, KAPPA_ONE, false>(
            c, r, h, h_lo, m, n, u, v, clamp, sx, sy, activity,
        )
    }
}

/// `update_row` on separate `&mut` arguments: only function arguments tell LLVM that the
/// output rows do not alias (slices inside a struct do not), and without that it does not
/// vectorise the loop (3× slower).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn update_row_slices<
    R: Real,
    const SECOND_STAGE: bool,
    const KAPPA_ONE: bool,
    const MASKED: bool,
>(
    c: &Coeffs<R>,
    r: &RowUpdate<'_, R>,
    out_h: &mut [R],
    out_h_lo: &mut [R],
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
    let out_h_lo = &mut out_h_lo[..len];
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
    let first = r.first_stage_mass.unwrap_or([&[]; 3]);
    let [kx, kb, ka] =
        [0, 1, 2].map(|k| &first[k][..(len + usize::from(k == 0)) * SECOND_STAGE as usize]);
    let fr = &c.friction;
    let (dt, lx, ly) = (c.dt, c.dt_over_dx, c.dt_over_dy);
    // ½ dt/dx, ½ dt/dy: the second stage applies the two stages' summed mass fluxes.
    let (half_lx, half_ly) = (0.5 * c.mass_dt_over_dx, 0.5 * c.mass_dt_over_dy);
    let g_dt = c.g_normal * dt * c.friction_scale;
    let rest_speed = R::of(REST_SPEED_M_S);
    let slope_dt = c.g_slope * dt;
    for i in 0..len {
        let (hs, ms, ns) = (h[i], m[i], n[i]);
        // Mass: conservative flux difference. In the second stage, `wide` = [hⁿ⁺¹, hⁿ] in f64
        // (the step's result and the pair in `out`); `h_new` is the Euler stage's thickness
        // E(·) that friction acts on: U¹ in the first stage, 2 hⁿ⁺¹ − hⁿ = hⁿ + dt (L₁ + L₂) in
        // the second. The first stage stays in R.
        let (h_new, wide) = if SECOND_STAGE {
            let h_old = out_h[i].f64() + out_h_lo[i].f64();
            // Both stages' fluxes summed per face: the same sum in the cells on both sides.
            let (f_in, f_out) = (fh[i] + kx[i], fh[i + 1] + kx[i + 1]);
            let (g_in, g_out) = (gbh[i] + kb[i], gah[i] + ka[i]);
            let h_raw =
                h_old - half_lx * (f_out.f64() - f_in.f64()) - half_ly * (g_out.f64() - g_in.f64());
            let h_step = h_raw.max(0.0);
            clamp[i] = R::of(h_step - h_raw);
            let h_new = R::of((h_raw + (h_raw - h_old)).max(0.0));
            (h_new, [h_step, h_old])
        } else {
            let h_raw = hs - lx * (fh[i + 1] - fh[i]) - ly * (gah[i] - gbh[i]);
            let h_new = h_raw.max(R::ZERO);
            clamp[i] = h_new - h_raw;
            (h_new, [0.0; 2])
        };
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
        if MASKED {
            keep = keep * s[i];
        }
        // The stored thickness (solid cells empty) and its change through the stage.
        let (h_out, dh) = if SECOND_STAGE {
            let [h_step, h_old] = wide;
            let h_step = if MASKED { h_step * s[i].f64() } else { h_step };
            let (h_out, h_out_lo) = R::split(h_step);
            out_h_lo[i] = h_out_lo;
            (h_out, R::of((h_step - h_old).abs()))
        } else {
            let h_out = if MASKED { h_new * s[i] } else { h_new };
            (h_out, (h_out - hs).abs())
        };
        let (m_out, n_out) = (keep * mx, keep * my);
        activity[i] = dh + ms.abs() + ns.abs() + m_out.abs() + n_out.abs();
        let (m_out, n_out) = if SECOND_STAGE {
            (R::HALF * (out_m[i] + m_out), R::HALF * (out_n[i] + n_out))
        } else {
            (m_out, n_out)
        };
        // At rest below `REST_SPEED_M_S`: the next stage's friction threshold is then μ_S,max
        // in every float format.
        let at_rest = m_out.abs() + n_out.abs() < h_out * rest_speed;
        let (m_out, n_out) = (
            R::select(at_rest, R::ZERO, m_out),
            R::select(at_rest, R::ZERO, n_out),
        );
        out_h[i] = h_out;
        out_m[i] = m_out;
        out_n[i] = n_out;
        // Velocities of the stored (rounded) state: bitwise those a separate pass would give.
        let (u_out, v_out) = cell_velocity(c, h_out, m_out, n_out);
        out_u[i] = u_out;
        out_v[i] = v_out;
        if SECOND_STAGE {
            [speed_x[i], speed_y[i]] = wave_speeds(c, h_out, u_out, v_out);
        }
    }
    let (out_h, out_m, out_n) = (&out_h[..len], &out_m[..len], &out_n[..len]);
    let add = |a: R, b: R| a + b;
    let max = |a: R, b: R| a.max(b);
    let maxima = if SECOND_STAGE {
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
