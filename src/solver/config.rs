//! Everything the solver needs to know about one run, in SI units, already validated.
//! The service's scenario JSON is translated into this by `crate::scenario`.

use super::geometry::{Grid, Obstacle};
use super::material::Material;
pub use super::refine::CellRect;

/// How the upstream (x = 0) and downstream (x = L) ends of the domain behave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EndBoundary {
    /// x = 0: prescribed steady uniform inflow (h0, h0·u0, 0) in the ghost cells (paper §4).
    /// x = L: zero-gradient outflow.
    Open,
    /// Periodic in x (used by the uniform-flow and conservation tests).
    Periodic,
    /// A reflective wall (closed box).
    Wall,
}

/// Inflow drainage (paper §4): after `start_s` the inflow thickness and flux decay
/// exponentially towards the precursor, with e-folding time `duration_s / 5`, and are
/// exactly the precursor (no flux) from `start_s + duration_s` on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drainage {
    pub start_s: f64,
    pub duration_s: f64,
}

impl Drainage {
    /// Number of e-foldings over the drainage duration (factor e⁻⁵ ≈ 0.7 % at its end).
    pub const E_FOLDINGS: f64 = 5.0;

    /// Factor in [0, 1] applied to the inflow excess thickness and flux at time `t`.
    pub fn factor(&self, t: f64) -> f64 {
        if t <= self.start_s {
            1.0
        } else if t >= self.start_s + self.duration_s {
            0.0
        } else {
            (-(t - self.start_s) * Self::E_FOLDINGS / self.duration_s).exp()
        }
    }
}

/// The state the run starts from.
#[derive(Debug, Clone, PartialEq)]
pub enum InitialState {
    /// Static precursor layer everywhere (the paper).
    Precursor,
    /// The whole fluid domain filled with the inflow state (h0, u0, 0).
    UniformFlow,
    /// Given fields (row-major [cells_y][cells_x]): thickness (m) and velocities (m/s).
    Fields {
        h: Vec<f64>,
        u: Vec<f64>,
        v: Vec<f64>,
    },
}

/// Explicit stability limit of the viscous term ∇·(ν h^{3/2} D) (numerics notes §5): the
/// largest stable step (s) for the finest cell spacing (m), ν of (2.11) and the thickest
/// layer (m). The face coefficient ν √h̄ H (kernel `flux.rs`) is at most √2 ν √h_max h_i
/// for cell i, so its velocity diffusivity is at most √2 ν √h_max through each of its four
/// faces; dt below Δ²/(4√2 ν √h_max) keeps every cell's Gershgorin disc inside the stable
/// region, a thin cell at a front included.
pub fn viscous_step_limit_s(min_spacing_m: f64, nu: f64, h_max_m: f64) -> f64 {
    min_spacing_m.powi(2) / (4.0 * std::f64::consts::SQRT_2 * nu * h_max_m.sqrt())
}

/// The explicit limits on one time step of the scheme (numerics notes §5): the CFL condition
/// and the viscous limit. The one rule for the solver's step and the service's estimates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepLimits {
    /// CFL number / max(a_x / dx, a_y / dy) (s); ∞ when nothing moves.
    pub cfl_s: f64,
    /// [`viscous_step_limit_s`] (s); ∞ without viscosity or material.
    pub viscous_s: f64,
}

impl StepLimits {
    /// The limits for cell spacings `dx`, `dy` (m), the largest wave speeds |u| + c and
    /// |v| + c (m/s), ν of (2.11) and the thickest layer (m).
    pub fn new(
        cfl: f64,
        dx: f64,
        dy: f64,
        wave_speeds_m_s: [f64; 2],
        nu: f64,
        h_max_m: f64,
    ) -> Self {
        let [ax, ay] = wave_speeds_m_s;
        let wave = (ax / dx).max(ay / dy);
        StepLimits {
            cfl_s: if wave > 0.0 {
                cfl / wave
            } else {
                f64::INFINITY
            },
            viscous_s: if nu > 0.0 && h_max_m > 0.0 {
                viscous_step_limit_s(dx.min(dy), nu, h_max_m)
            } else {
                f64::INFINITY
            },
        }
    }

    /// The step taken: the smaller limit, under every cap that applies.
    pub fn step_s(&self, caps: impl IntoIterator<Item = Option<f64>>) -> f64 {
        caps.into_iter()
            .flatten()
            .fold(self.cfl_s.min(self.viscous_s), f64::min)
    }
}

/// The numerical flux through cell faces (numerics notes §3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FluxScheme {
    /// Kurganov–Tadmor (2000), the paper's: one symmetric local speed max(|u| + c).
    #[default]
    KurganovTadmor,
    /// Kurganov–Noelle–Petrova (2001) central-upwind: one-sided local speeds a⁺ ≥ 0 ≥ a⁻,
    /// no numerical diffusion against the flow where it is supercritical.
    CentralUpwind,
    /// `CentralUpwind` for mass and normal momentum, the tangential momentum carried by the
    /// mass flux from its upwind side (the HLLC treatment of the shear wave, Toro 2001 §10),
    /// so shear layers such as a dead zone's edge see no numerical diffusion.
    CentralUpwindContact,
}

/// Numerical parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Numerics {
    /// CFL number (paper: 0.25, also the 2-D positivity bound of the scheme).
    pub cfl: f64,
    /// Upper bound on the time step (s); `None` = CFL-limited only. Paper: 1e-4 s.
    pub max_time_step_s: Option<f64>,
    /// Upper bound on the time step (s) from the start of drainage on, while the deposit
    /// forms; `None` = none. The deposit thickness converges at first order in dt (its
    /// stopping flow is under-resolved at the CFL step of thin slow layers): on the paper's
    /// supercritical case it is 3.2 % thinner per ms of dt at every grid measured, so
    /// 3e-4 s keeps it within 1 % of the dt → 0 limit (`docs/performance.md`).
    pub deposit_max_time_step_s: Option<f64>,
    /// Precursor thickness (m), paper: 0.1 mm.
    pub precursor_thickness_m: f64,
    /// θ of the generalised minmod limiter, in [1, 2] (1 = classic minmod, 2 = MC). Default
    /// 1.5 (numerics notes §3.2): sharper shocks and dead zones than 1, and unlike 2 it
    /// converges cleanly at wet/dry fronts (Ritter test).
    pub limiter_theta: f64,
    /// The face flux; Kurganov–Tadmor by default (the paper).
    pub flux: FluxScheme,
    /// h_ε (m) of the velocity desingularisation u = 2 h m / (h² + max(h², h_ε²)).
    pub desingularisation_m: f64,
    /// Cells thinner than this (m) carry no momentum.
    pub dry_thickness_m: f64,
    /// Include the depth-averaged viscous term ∇·(ν h^{3/2} D) (2.2).
    pub viscosity: bool,
    /// Static-face switch (numerics notes §2.4b): faces between two cells at rest carry no
    /// numerical diffusion, which stops the dt-independent creep of static piles.
    pub static_face_switch: bool,
    /// Include gravity along the slope and basal friction (the source S of (2.3)). Off only to
    /// verify the convective core against exact shallow-water solutions.
    pub sources: bool,
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            cfl: 0.25,
            max_time_step_s: Some(1e-4),
            deposit_max_time_step_s: Some(3e-4),
            precursor_thickness_m: 1e-4,
            limiter_theta: 1.5,
            flux: FluxScheme::KurganovTadmor,
            desingularisation_m: 1e-5,
            dry_thickness_m: 1e-6,
            viscosity: true,
            sources: true,
            static_face_switch: true,
        }
    }
}

/// A complete, validated solver configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverConfig {
    /// Slope inclination ζ (degrees).
    pub slope_deg: f64,
    pub material: Material,
    /// Domain length along x (m), downslope.
    pub length_m: f64,
    /// Domain width along y (m); y = 0 is the centre line, y ∈ [−W/2, W/2].
    pub width_m: f64,
    pub cells_x: usize,
    pub cells_y: usize,
    pub obstacles: Vec<Obstacle>,
    /// Inflow thickness h0 (m) and downslope velocity u0 (m/s).
    pub inflow_thickness_m: f64,
    pub inflow_velocity_m_s: f64,
    pub ends: EndBoundary,
    /// Side boundaries: periodic (true, the paper) or reflective walls.
    pub periodic_sides: bool,
    pub drainage: Option<Drainage>,
    pub initial: InitialState,
    pub numerics: Numerics,
    /// Refinement patches of the base grid (ratio 2, `solver/refine/`); empty: the uniform
    /// grid of `cells_x` × `cells_y`.
    pub refinement: Vec<CellRect>,
}

impl SolverConfig {
    /// ζ in radians.
    pub fn zeta(&self) -> f64 {
        self.slope_deg.to_radians()
    }
    pub fn dx(&self) -> f64 {
        self.length_m / self.cells_x as f64
    }
    pub fn dy(&self) -> f64 {
        self.width_m / self.cells_y as f64
    }
    /// ν of (2.11) at this slope.
    pub fn nu(&self) -> f64 {
        self.material.nu(self.zeta())
    }
    /// The cell-centred grid on [0, L] × [−W/2, W/2].
    pub fn grid(&self) -> Grid {
        Grid {
            cells_x: self.cells_x,
            cells_y: self.cells_y,
            dx: self.dx(),
            dy: self.dy(),
            width_m: self.width_m,
        }
    }
}
