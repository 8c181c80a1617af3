//! The rough-bed friction law of Edwards et al. (2019) as used by Tregaskis et al. (2022),
//! eqs (2.5)–(2.11), and the material parameter sets of the paper.
//!
//! All lengths in metres, angles in radians unless a name says `_deg`.

use serde::{Deserialize, Serialize};

/// Gravitational acceleration (m/s²).
pub const GRAVITY: f64 = 9.81;

/// Friction-law parameters of one granular material (paper §2.1, Table 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// ζ1 (degrees): μ1 = tan ζ1, the high-speed / thick-flow friction limit.
    pub zeta1_deg: f64,
    /// ζ2 (degrees): μ2 = tan ζ2, the thin-flow friction limit.
    pub zeta2_deg: f64,
    /// ζ3 (degrees): μ3 = tan ζ3, the static (start) friction angle.
    pub zeta3_deg: f64,
    /// β of the flow rule (2.9), dimensionless.
    pub beta: f64,
    /// β*: Froude number of the dynamic/intermediate transition, dimensionless.
    pub beta_star: f64,
    /// Γ: intercept of the flow rule (2.9), dimensionless.
    pub gamma: f64,
    /// 𝓛: frictional length scale (m).
    pub friction_length_m: f64,
    /// κ: exponent of the intermediate regime (2.7).
    pub kappa: f64,
    /// Representative grain diameter (m); sets the "grain-free" threshold of the diagnostics.
    pub grain_diameter_m: f64,
    /// Bulk density ρ of the flowing material (kg/m³), grains and pores: it turns the
    /// depth-averaged momentum fluxes into forces (N) and pressures (Pa). It does not enter
    /// the dynamics, which are per unit mass. Optional in a custom material
    /// ([`DEFAULT_BULK_DENSITY_KG_M3`]).
    #[serde(default = "default_bulk_density")]
    pub bulk_density_kg_m3: f64,
}

/// Bulk density of a custom material that gives none (kg/m³): dry sand, as the masonry sand
/// preset.
pub const DEFAULT_BULK_DENSITY_KG_M3: f64 = 1600.0;

fn default_bulk_density() -> f64 {
    DEFAULT_BULK_DENSITY_KG_M3
}

impl Material {
    /// Masonry sand, Table 1 (d = 300–400 µm, taken as 0.35 mm).
    pub const MASONRY_SAND: Material = Material {
        zeta1_deg: 28.95,
        zeta2_deg: 44.09,
        zeta3_deg: 31.81,
        beta: 1.07,
        beta_star: 0.06,
        gamma: 2.01,
        friction_length_m: 0.35e-3,
        kappa: 1.0,
        grain_diameter_m: 0.35e-3,
        // Quartz grains (2650 kg/m³) at a solids volume fraction of about 0.6, the dense
        // flowing packing (GDR MiDi 2004); dry sand is usually quoted at 1500–1700 kg/m³.
        bulk_density_kg_m3: 1600.0,
    };

    /// Glass beads of diameter 125–160 µm (paper §2.1).
    pub const GLASS_BEADS: Material = Material {
        zeta1_deg: 21.27,
        zeta2_deg: 33.89,
        zeta3_deg: 25.3,
        beta: 0.143,
        beta_star: 0.19,
        gamma: 0.0,
        friction_length_m: 0.2351e-3,
        kappa: 1.0,
        grain_diameter_m: 0.1425e-3,
        // Soda-lime glass (2500 kg/m³) at a solids volume fraction of about 0.6.
        bulk_density_kg_m3: 1500.0,
    };

    /// μ1 = tan ζ1.
    pub fn mu1(&self) -> f64 {
        self.zeta1_deg.to_radians().tan()
    }
    /// μ2 = tan ζ2.
    pub fn mu2(&self) -> f64 {
        self.zeta2_deg.to_radians().tan()
    }
    /// μ3 = tan ζ3.
    pub fn mu3(&self) -> f64 {
        self.zeta3_deg.to_radians().tan()
    }

    /// h_stop(ζ) (m), eq. (2.10a): thickness of the deposit a steady flow leaves at slope ζ.
    pub fn h_stop(&self, zeta: f64) -> f64 {
        let (mu1, mu2, t) = (self.mu1(), self.mu2(), zeta.tan());
        self.friction_length_m * ((mu2 - mu1) / (t - mu1) - 1.0)
    }

    /// h_start(ζ) (m), eq. (2.10b): thickness above which a static layer starts to flow.
    pub fn h_start(&self, zeta: f64) -> f64 {
        let (mu1, mu2, mu3, t) = (self.mu1(), self.mu2(), self.mu3(), zeta.tan());
        self.friction_length_m * ((mu2 - mu1) / (t - mu3) - 1.0)
    }

    /// h_start(ζ) (m) where a static layer can start to flow at all (ζ > ζ3), else `None`:
    /// at or below ζ3 a static layer of any thickness stays at rest.
    pub fn restart_thickness(&self, zeta: f64) -> Option<f64> {
        (zeta.tan() > self.mu3()).then(|| self.h_start(zeta))
    }

    /// Thickness (m) of the steady uniform flow of Froude number `froude` at slope ζ,
    /// from the flow rule (2.9): h = (Fr + Γ) h_stop / β.
    pub fn flow_rule_thickness(&self, zeta: f64, froude: f64) -> f64 {
        (froude + self.gamma) * self.h_stop(zeta) / self.beta
    }

    /// Froude number of the steady uniform flow of thickness `h` (2.9): Fr = β h/h_stop − Γ.
    pub fn flow_rule_froude(&self, zeta: f64, h: f64) -> f64 {
        self.beta * h / self.h_stop(zeta) - self.gamma
    }

    /// ν (m^{1/2}/s) of the depth-averaged viscosity, eq. (2.11); defined for ζ1 < ζ < ζ2.
    pub fn nu(&self, zeta: f64) -> f64 {
        let (mu1, mu2, t) = (self.mu1(), self.mu2(), zeta.tan());
        (2.0 / 9.0) * self.friction_length_m * GRAVITY.sqrt() / self.beta * zeta.sin()
            / zeta.cos().sqrt()
            * (mu2 - t)
            / (t - mu1)
    }

    /// Whether ν (2.11) and h_stop are defined at slope ζ (radians): ζ1 < ζ < ζ2.
    pub fn slope_in_range(&self, zeta: f64) -> bool {
        let d = zeta.to_degrees();
        d > self.zeta1_deg && d < self.zeta2_deg
    }

    /// μ_D(h, Fr), eq. (2.6): dynamic friction.
    pub fn mu_dynamic(&self, h: f64, froude: f64) -> f64 {
        let (mu1, mu2) = (self.mu1(), self.mu2());
        mu1 + (mu2 - mu1) / (1.0 + h * self.beta / (self.friction_length_m * (froude + self.gamma)))
    }

    /// μ_S,max(h) = μ3 + (μ2 − μ1)/(1 + h/𝓛), the static maximum in (2.7)–(2.8).
    pub fn mu_static_max(&self, h: f64) -> f64 {
        self.mu3() + (self.mu2() - self.mu1()) / (1.0 + h / self.friction_length_m)
    }

    /// μ(h, Fr) for moving material, eqs (2.5)–(2.7): μ_D for Fr ≥ β*, μ_I for 0 < Fr < β*.
    /// At Fr = 0 this returns μ_S,max(h), the limit of μ_I (the static branch (2.8) is
    /// realised by the solver's friction projection, not by this function).
    pub fn mu_moving(&self, h: f64, froude: f64) -> f64 {
        if froude >= self.beta_star {
            self.mu_dynamic(h, froude)
        } else {
            let s = self.mu_static_max(h);
            (froude / self.beta_star).powf(self.kappa) * (self.mu_dynamic(h, self.beta_star) - s)
                + s
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_values_at_32_and_35_degrees() {
        let m = Material::MASONRY_SAND;
        let z32 = 32f64.to_radians();
        let z35 = 35f64.to_radians();
        // Paper: h_stop(32°) = 1.68 mm; numerics notes: 1.6785 mm.
        assert!((m.h_stop(z32) - 1.6785e-3).abs() < 1e-6);
        // Issue: h_start(35°) = 1.47 mm (notes: 1.469 mm).
        assert!((m.h_start(z35) - 1.469e-3).abs() < 1e-6);
        // h0(32°, Fr 0.77) = 4.361 mm.
        assert!((m.flow_rule_thickness(z32, 0.77) - 4.361e-3).abs() < 2e-6);
        // ν(32°) = 6.283e-4, ν(35°) = 2.635e-4 m^1/2/s (notes §6).
        assert!((m.nu(z32) - 6.283e-4).abs() < 1e-6);
        assert!((m.nu(z35) - 2.635e-4).abs() < 1e-6);
    }

    #[test]
    fn friction_is_continuous_across_regimes() {
        let m = Material::MASONRY_SAND;
        for h in [1e-4, 1e-3, 5e-3, 2e-2] {
            let below = m.mu_moving(h, m.beta_star * (1.0 - 1e-12));
            let at = m.mu_dynamic(h, m.beta_star);
            assert!((below - at).abs() < 1e-9, "μ_I(β*) = μ_D(β*)");
            assert!((m.mu_moving(h, 0.0) - m.mu_static_max(h)).abs() < 1e-15);
        }
    }

    #[test]
    fn steady_uniform_flow_balances_gravity() {
        // On the flow rule, μ_D(h0, Fr) = tan ζ exactly.
        let m = Material::MASONRY_SAND;
        for (deg, fr) in [(32.0f64, 0.77), (35.0, 2.35)] {
            let z = deg.to_radians();
            let h0 = m.flow_rule_thickness(z, fr);
            assert!((m.mu_dynamic(h0, fr) - z.tan()).abs() < 1e-12);
        }
    }
}
