//! Inner loops of one Euler stage, written branch-free over contiguous slices so that they
//! auto-vectorise. Each function works on one grid row (or one row of faces) and allocates
//! nothing; the caller owns all buffers.
//!
//! Notation: `h` thickness, `n` momentum normal to the face (hu on x-faces, hv on y-faces),
//! `t` the tangential momentum, `s` the fluid mask (1 fluid, 0 solid). Cells next to a solid
//! cell see the mirror state (h, −n, t) of themselves there (reflective, no-penetration
//! walls: numerics notes §4), so the mass flux through a wall face is exactly zero.
//!
//! One file per concern, fused back into single loops by `#[inline(always)]`: `limiter`
//! (reconstruction), `flux` (face fluxes with viscous stresses), `update` (cell update with
//! friction), `friction` (the friction law's closed forms), `velocity` (desingularisation
//! and wave speeds), `reduce` (row sums and maxima).

mod flux;
mod friction;
mod limiter;
mod reduce;
mod update;
mod velocity;

pub use flux::{FaceVelocities, Faces, face_fluxes};
pub use friction::FrictionCoeffs;
pub use limiter::{Line, slopes};
pub use reduce::reduce_lanes;
pub use update::{RowOutput, RowUpdate, update_row};
pub use velocity::{cell_velocity, inv_thickness, velocities, wave_speeds};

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
    /// dt/dx and dt/dy in f64, for the compensated mass update: the budget counts the
    /// boundary volume as dt·dy·F, so the update must not round dt/dx to R.
    pub mass_dt_over_dx: f64,
    pub mass_dt_over_dy: f64,
    pub inv_dx: R,
    pub inv_dy: R,
    /// The face flux.
    pub flux: crate::solver::config::FluxScheme,
    /// Switch off the KT numerical diffusion at faces between two static cells.
    pub static_face_switch: bool,
    /// 1 with basal friction, 0 without (verification of the convective core only).
    pub friction_scale: R,
    /// ν (2.11), zero when viscosity is off.
    pub nu: R,
    pub friction: FrictionCoeffs<R>,
}

#[cfg(test)]
mod tests;
