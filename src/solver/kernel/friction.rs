//! The friction law in the form the cell update's inner loop uses.

use crate::solver::material::Material;
use crate::solver::real::Real;

/// Friction-law constants (2.6)–(2.8) in the form the inner loop uses.
#[derive(Debug, Clone, Copy)]
pub struct FrictionCoeffs<R> {
    pub mu1: R,
    /// μ2 − μ1.
    pub dmu: R,
    pub mu3: R,
    /// β / 𝓛 (1/m).
    pub beta_over_l: R,
    /// 1 / 𝓛 (1/m).
    pub inv_l: R,
    pub beta_star: R,
    pub inv_beta_star: R,
    pub gamma: R,
    pub kappa: R,
    /// κ = 1 (the paper): the inner loop then avoids `powf`, which does not vectorise.
    pub kappa_is_one: bool,
}

impl<R: Real> FrictionCoeffs<R> {
    /// The constants of a material's friction law, in the field precision.
    pub fn of(m: &Material) -> Self {
        FrictionCoeffs {
            mu1: R::of(m.mu1()),
            dmu: R::of(m.mu2() - m.mu1()),
            mu3: R::of(m.mu3()),
            beta_over_l: R::of(m.beta / m.friction_length_m),
            inv_l: R::of(1.0 / m.friction_length_m),
            beta_star: R::of(m.beta_star),
            inv_beta_star: R::of(1.0 / m.beta_star),
            gamma: R::of(m.gamma),
            kappa: R::of(m.kappa),
            kappa_is_one: m.kappa == 1.0,
        }
    }

    /// (μ_S,max(h_static), μ(h, Fr)) of the cell update, (2.5)–(2.8), from one division
    /// instead of four. Moving material, branch-free: with Fr_c = max(Fr, β*) and
    /// w = min(Fr/β*, 1)^κ, μ = μ_S,max(h) + w (μ_D(h, Fr_c) − μ_S,max(h)), which is μ_D for
    /// Fr ≥ β* and μ_I for Fr < β*. Written as μ_D = μ1 + (μ2 − μ1) (Fr_c + Γ)/(Fr_c + Γ +
    /// h β/𝓛) (2.6); its denominator and both μ_S,max denominators 1 + h/𝓛 share the
    /// reciprocal of their product (≤ ~10⁸ for h ≤ 100 m, 𝓛 ≥ 1 µm).
    #[inline(always)]
    pub fn thresholds<const KAPPA_ONE: bool>(&self, h: R, froude: R, h_static: R) -> (R, R) {
        let fr_c = froude.max(self.beta_star) + self.gamma;
        let d_dyn = fr_c + h * self.beta_over_l;
        let d_moving = R::ONE + h * self.inv_l;
        let d_static = R::ONE + h_static * self.inv_l;
        let inv = R::ONE / (d_dyn * d_moving * d_static);
        let mu_d = self.mu1 + self.dmu * fr_c * (d_moving * d_static * inv);
        let s = self.mu3 + self.dmu * (d_dyn * d_static * inv);
        let mu_static = self.mu3 + self.dmu * (d_dyn * d_moving * inv);
        let mut w = (froude * self.inv_beta_star).min(R::ONE);
        if !KAPPA_ONE {
            w = w.powf(self.kappa);
        }
        (mu_static, s + w * (mu_d - s))
    }
}
