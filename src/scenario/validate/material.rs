//! The material and what it implies at the scenario's slope: the bounds of every
//! custom-material parameter, the slope window (ζ1, ζ2), and the quantities the solver
//! derives from them (h_stop, h_start, ν, the inflow state), which must be finite and
//! positive.
//!
//! Sign and order alone are not enough: β = 5e-324, 𝓛 = 1e-300 m, κ = 1e300 or
//! ζ2 − ζ1 = 1e-12° have the right signs but describe no granular material, and some leave
//! the solver's state non-finite at its first step (β = 5e-324 gives h0 = ∞). The bounds
//! below cover the materials of the friction-law literature with a wide margin and keep
//! every coefficient the f32 inner loop uses far from overflow, underflow and round-off;
//! `tests/material_bounds.rs` runs the corners of the box.

use super::{Checker, MAX_FROUDE, show};
use crate::scenario::{InflowSpec, MaterialSpec, Scenario};
use crate::solver::material::Material;

/// The allowed interval of one custom-material parameter (SI units, angles in degrees),
/// with the reason shown in its error message.
#[derive(Debug, Clone, Copy)]
pub struct MaterialBound {
    /// The field, as named in [`Material`] and in `CustomMaterial` of `openapi.yaml`.
    pub field: &'static str,
    pub min: f64,
    /// `min` itself is excluded (OpenAPI 3.0 `exclusiveMinimum: true`).
    pub exclusive_min: bool,
    pub max: f64,
    /// `max` itself is excluded (OpenAPI 3.0 `exclusiveMaximum: true`).
    pub exclusive_max: bool,
    /// Unit of the numbers in the message ("°", " m" or "").
    pub unit: &'static str,
    /// Why, in a few words.
    pub why: &'static str,
    /// The field's value in a material.
    pub get: fn(&Material) -> f64,
}

impl MaterialBound {
    pub fn contains(&self, x: f64) -> bool {
        let above = if self.exclusive_min {
            x > self.min
        } else {
            x >= self.min
        };
        let below = if self.exclusive_max {
            x < self.max
        } else {
            x <= self.max
        };
        above && below
    }

    /// "in [1e-3, 10]", "> 0° and <= 80°", … followed by the reason.
    fn range(&self) -> String {
        let n = |x: f64| format!("{}{}", show(x), self.unit);
        let interval = match (self.exclusive_min, self.exclusive_max) {
            (false, false) => format!("in [{}, {}]", n(self.min), n(self.max)),
            (lo, hi) => format!(
                "{} {} and {} {}",
                if lo { ">" } else { ">=" },
                n(self.min),
                if hi { "<" } else { "<=" },
                n(self.max)
            ),
        };
        format!("{interval} ({})", self.why)
    }
}

/// Smallest ζ2 − ζ1 (degrees). μ2 − μ1 scales the whole friction law (2.6)–(2.8) and the
/// slope must lie strictly inside (ζ1, ζ2): at 0.5° the window is still wide enough to place
/// a slope in, and μ2 − μ1 ≥ 0.0087 stays five orders of magnitude above the f32 rounding
/// of μ1 + (μ2 − μ1)/(…) in the solver, where a gap of 1e-12° vanishes altogether. Measured
/// materials have ζ2 − ζ1 ≈ 12–15°.
pub const MIN_ZETA_GAP_DEG: f64 = 0.5;

const ANGLE_WHY: &str =
    "a friction angle of a granular material; towards 90° tan ζ and h_stop diverge";

/// Bounds of every custom-material field, in the field order of [`Material`].
///
/// - ζ1, ζ2, ζ3 in (0°, 80°]: μ = tan ζ must be positive, and measured friction angles of
///   granular materials lie between about 10° and 60°. Towards 90° the slope-normal gravity
///   g cos ζ that carries pressure and friction vanishes while μ2 = tan ζ2, h_stop ∝ μ2 − μ1
///   and ν ∝ sin ζ/√cos ζ diverge: with ζ2 = 90° − 1 ulp (μ2 = 1.6e16) every corner of
///   `tests/material_bounds.rs` had its first time step collapse to 1e-20 s. At 80°,
///   cos ζ = 0.17 and tan ζ = 5.7. Together with ζ1 < ζ3 < ζ2 and
///   ζ2 − ζ1 ≥ [`MIN_ZETA_GAP_DEG`].
/// - β in [1e-3, 10]: measured values are 0.14 (glass beads) to 1.07 (masonry sand). The
///   inflow is h0 = (Fr + Γ) h_stop/β, so β → 0 makes it arbitrarily thick (β = 5e-324
///   gives h0 = ∞) and ν ∝ 1/β (2.11) arbitrarily large.
/// - β* in [1e-3, 10]: the Froude number of the dynamic/intermediate transition (0.06,
///   0.19 measured); the solver multiplies by 1/β*, and above the largest inflow Froude
///   number ([`MAX_FROUDE`]) the dynamic regime would never be reached.
/// - Γ in [0, 10]: the flow rule's intercept (0 and 2.01 measured); it adds to the
///   Froude number in (2.6) and h0, and beyond [`MAX_FROUDE`] it would dominate both.
/// - 𝓛 in [1 µm, 1 cm]: the friction length is of the order of the grain size (0.24 and
///   0.35 mm measured). h_stop, h0 and ν scale with 𝓛 (𝓛 = 1e-300 m gives a 1e-300 m
///   thick inflow), and the solver uses β/𝓛 and 1/𝓛 in f32, where 1e300 overflows.
/// - κ in [0.1, 10]: the exponent of the intermediate regime (2.7) (1 in the paper); it
///   raises Fr/β* ≤ 1 to the power κ, so κ = 1e300 turns the regime into a step at β* and
///   κ → 0 into a jump at Fr = 0: neither is an intermediate regime.
/// - d in [1 µm, 1 cm]: a dry, cohesionless granular material, from fine powders (below,
///   cohesion dominates) to gravel (above, a laboratory chute holds too few grains across
///   the flow for a continuum model).
pub const MATERIAL_BOUNDS: [MaterialBound; 10] = [
    angle("zeta1_deg", |m| m.zeta1_deg),
    angle("zeta2_deg", |m| m.zeta2_deg),
    angle("zeta3_deg", |m| m.zeta3_deg),
    closed("beta", 1e-3, 10.0, "", "β of the flow rule (2.9)", |m| {
        m.beta
    }),
    closed(
        "beta_star",
        1e-3,
        10.0,
        "",
        "the Froude number of the dynamic/intermediate transition",
        |m| m.beta_star,
    ),
    closed("gamma", 0.0, 10.0, "", "Γ of the flow rule (2.9)", |m| {
        m.gamma
    }),
    closed(
        "friction_length_m",
        1e-6,
        1e-2,
        " m",
        "𝓛 is of the order of the grain size",
        |m| m.friction_length_m,
    ),
    closed(
        "kappa",
        0.1,
        10.0,
        "",
        "the exponent of the intermediate regime (2.7)",
        |m| m.kappa,
    ),
    closed(
        "grain_diameter_m",
        1e-6,
        1e-2,
        " m",
        "a dry granular material, from powder to gravel",
        |m| m.grain_diameter_m,
    ),
    closed(
        "bulk_density_kg_m3",
        50.0,
        5000.0,
        " kg/m³",
        "from fresh snow to dense rock debris",
        |m| m.bulk_density_kg_m3,
    ),
];

const fn angle(field: &'static str, get: fn(&Material) -> f64) -> MaterialBound {
    MaterialBound {
        field,
        min: 0.0,
        exclusive_min: true,
        max: 80.0,
        exclusive_max: false,
        unit: "°",
        why: ANGLE_WHY,
        get,
    }
}

const fn closed(
    field: &'static str,
    min: f64,
    max: f64,
    unit: &'static str,
    why: &'static str,
    get: fn(&Material) -> f64,
) -> MaterialBound {
    MaterialBound {
        field,
        min,
        exclusive_min: false,
        max,
        exclusive_max: false,
        unit,
        why,
        get,
    }
}

impl Checker {
    /// A custom material: every field within its bound, ζ1 < ζ3 < ζ2, ζ2 − ζ1 large enough.
    pub(super) fn material(&mut self, spec: &MaterialSpec) {
        let MaterialSpec::Custom(m) = spec else {
            return;
        };
        let p = |f: &str| format!("/material/{f}");
        let [z1_ok, z2_ok, z3_ok] = [0, 1, 2].map(|k| self.bounded(m, &MATERIAL_BOUNDS[k]));
        let (z1, z2, z3) = (m.zeta1_deg, m.zeta2_deg, m.zeta3_deg);
        if z1_ok && z2_ok {
            let gap_ok = self.require(z2 - z1 >= MIN_ZETA_GAP_DEG, &p("zeta2_deg"), || {
                format!(
                    "must exceed zeta1_deg = {z1}° by at least {MIN_ZETA_GAP_DEG}° (μ2 − μ1 scales the friction law and must not round off); got {z2}°"
                )
            });
            if gap_ok && z3_ok {
                self.require(z3 > z1 && z3 < z2, &p("zeta3_deg"), || {
                    format!(
                        "must lie strictly between zeta1_deg = {z1}° and zeta2_deg = {z2}°; got {z3}°"
                    )
                });
            }
        }
        // The angles come first, with their order, so that errors are in field order.
        for b in &MATERIAL_BOUNDS[3..] {
            self.bounded(m, b);
        }
    }

    /// One field of a custom material within its bound.
    fn bounded(&mut self, m: &Material, b: &MaterialBound) -> bool {
        let x = (b.get)(m);
        self.number(
            &format!("/material/{}", b.field),
            x,
            &b.range(),
            b.contains(x),
        )
    }

    /// The slope lies in the material's window (ζ1, ζ2), where h_stop (2.10a), h_start
    /// (2.10b, where ζ > ζ3) and ν (2.11) must come out finite and positive.
    pub(super) fn slope(&mut self, s: &Scenario) {
        let ptr = "/slope_deg";
        if !self.number(ptr, s.slope_deg, "in degrees", true) || !self.applies(ptr, &["material"]) {
            return;
        }
        let m = s.material.material();
        let z = s.zeta();
        if !self.require(m.slope_in_range(z), ptr, || {
            format!(
                "must lie strictly between zeta1 = {}° and zeta2 = {}° of the material (nu of eq. 2.11 is undefined outside); got {}°",
                m.zeta1_deg, m.zeta2_deg, s.slope_deg
            )
        }) {
            return;
        }
        let derived = [
            Some(("h_stop", m.h_stop(z), " m", "2.10a")),
            m.restart_thickness(z)
                .map(|h| ("h_start", h, " m", "2.10b")),
            Some(("nu", m.nu(z), " m^1/2/s", "2.11")),
        ];
        for (name, x, unit, eq) in derived.into_iter().flatten() {
            self.require(x.is_finite() && x > 0.0, ptr, || {
                format!(
                    "gives {name} = {}{unit}; it must be finite and positive (eq. {eq}): move the slope away from zeta1 = {}° and zeta2 = {}°",
                    show(x), m.zeta1_deg, m.zeta2_deg
                )
            });
        }
    }

    /// The inflow's Froude number in (0, [`MAX_FROUDE`]], and its state (h0, u0) finite and
    /// positive at the scenario's slope.
    pub(super) fn inflow(&mut self, s: &Scenario) {
        let ptr = match s.inflow {
            InflowSpec::Froude { froude } => {
                let ptr = "/inflow/froude";
                let range = format!("> 0 and <= {MAX_FROUDE}");
                if !self.number(ptr, froude, &range, froude > 0.0 && froude <= MAX_FROUDE) {
                    return;
                }
                ptr
            }
            InflowSpec::Thickness { thickness_m } => {
                let ptr = "/inflow/thickness_m";
                if !self.number(ptr, thickness_m, "> 0 (m)", thickness_m > 0.0) {
                    return;
                }
                ptr
            }
        };
        if !self.applies(ptr, &["material", "slope_deg"]) {
            return;
        }
        let (h0, u0, fr) = s.inflow_state();
        if let InflowSpec::Thickness { thickness_m } = s.inflow {
            let m = s.material.material();
            let h_min = m.flow_rule_thickness(s.zeta(), 0.0);
            let h_max = m.flow_rule_thickness(s.zeta(), MAX_FROUDE);
            if !self.require(fr > 0.0 && fr <= MAX_FROUDE, ptr, || {
                format!(
                    "gives Froude number {fr:.4} by the flow rule (2.9); the Froude number must be > 0 and <= {MAX_FROUDE}, i.e. the thickness must exceed {h_min:.4e} m and be at most {h_max:.4e} m at this slope (got {thickness_m})"
                )
            }) {
                return;
            }
        }
        let ok = |x: f64| x.is_finite() && x > 0.0;
        self.require(ok(h0) && ok(u0), ptr, || {
            format!(
                "gives the inflow thickness h0 = {h0:.4e} m and velocity u0 = {u0:.4e} m/s by the flow rule (2.9) and (1.1); both must be finite and positive"
            )
        });
    }
}
