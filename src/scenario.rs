//! The user-facing scenario: snake-case JSON with SI units in the names, its defaults
//! (the paper's supercritical case) and its translation into a [`SolverConfig`].
//!
//! Parsing and validation live in [`validate`]; every problem is reported with the JSON
//! pointer of the offending field.

pub mod georeference;
pub mod refinement;
pub mod validate;

/// The OGC process that runs a scenario (the service's one process; every job and study
/// member belongs to it).
pub const PROCESS_ID: &str = "obstacle-flow";

use serde::{Deserialize, Serialize};

use crate::solver::config::{
    Drainage, EndBoundary, FluxScheme, InitialState, Numerics, SolverConfig,
};
use crate::solver::diagnostics::first_rectangle;
use crate::solver::geometry::Obstacle;
use crate::solver::material::Material;
use crate::theory::TheoryInput;

pub use georeference::Georeference;
pub use refinement::RefinementSpec;
pub use validate::{FieldError, ValidationErrors, escape_token, parse_scenario};

pub mod plan;
pub mod warnings;

/// A simulation scenario as submitted by users.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    /// Slope inclination ζ (degrees); must lie strictly between ζ1 and ζ2 of the material.
    pub slope_deg: f64,
    pub material: MaterialSpec,
    pub inflow: InflowSpec,
    pub domain: DomainSpec,
    pub obstacles: Vec<Obstacle>,
    pub schedule: ScheduleSpec,
    pub initial: InitialSpec,
    pub numerics: NumericsSpec,
    /// Where the slope lies on a map ([`georeference`]); `None` (the default): the exports
    /// stay in the local slope frame. Left out of the JSON when `None`, so scenarios without
    /// it keep their canonical form.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub georeference: Option<Georeference>,
}

/// `{"preset": "masonry_sand" | "glass_beads"}` or a full custom parameter set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum MaterialSpec {
    Preset { preset: MaterialPreset },
    Custom(Material),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MaterialPreset {
    MasonrySand,
    GlassBeads,
}

impl MaterialSpec {
    pub fn material(&self) -> Material {
        match self {
            MaterialSpec::Preset {
                preset: MaterialPreset::MasonrySand,
            } => Material::MASONRY_SAND,
            MaterialSpec::Preset {
                preset: MaterialPreset::GlassBeads,
            } => Material::GLASS_BEADS,
            MaterialSpec::Custom(m) => *m,
        }
    }
}

/// Inflow at x = 0: a steady uniform flow given by its Froude number (thickness from the
/// flow rule (2.9), velocity from (1.1)) or by its thickness.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum InflowSpec {
    Froude { froude: f64 },
    Thickness { thickness_m: f64 },
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DomainSpec {
    pub length_m: f64,
    pub width_m: f64,
    pub cells_x: usize,
    pub cells_y: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScheduleSpec {
    pub end_time_s: f64,
    /// Start of inflow drainage (s); `null` keeps the inflow on for the whole run.
    pub drain_start_s: Option<f64>,
    pub drain_duration_s: f64,
    /// Interval between stored snapshots and time-series samples (s).
    pub snapshot_interval_s: f64,
    /// After drainage, end the run as soon as all material is static.
    pub stop_when_static: bool,
    /// From when the peak fields (and peak forces, run-up) count (s); `null` (the default):
    /// 0 for a precursor start, [`Scenario::uniform_start_transit_s`] for a uniform start.
    pub peaks_from_s: Option<f64>,
}

/// The state at t = 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum InitialSpec {
    /// A thin static film everywhere; the flow arrives from the inflow (the paper's start).
    #[default]
    Precursor,
    /// The whole strip holds the uniform inflow (h0, u0), the lee of the obstacles too: a
    /// moving layer fills the vacuum and the dead zone at t = 0 and leaves a thin static
    /// layer behind the block while it drains. Steady sooner, but not the paper's start; the
    /// peak fields count only from `schedule.peaks_from_s`.
    UniformFlow,
}

/// From when a run's peak fields count, and why (the `peaks` result group).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeaksWindow {
    /// Peaks count from this time (s) to the end of the run.
    pub from_s: f64,
    /// How `from_s` was chosen.
    pub rule: String,
}

/// Safety factor on the inflow's transit from the last obstacle to the outflow: the thin
/// layer left in the lee moves slower than u0 (the flow rule (2.9): thinner is slower).
pub const UNIFORM_START_TRANSIT_FACTOR: f64 = 1.5;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NumericsSpec {
    pub cfl: f64,
    /// Time-step cap (s); `null` (the default) = CFL-limited only. The paper's 1e-4 s
    /// ([`PAPER_MAX_TIME_STEP_S`]) moves the dead-zone, shock and deposit diagnostics by
    /// < 0.9 % and the loads by 1–3 % here (`docs/validation.md`, "The default time step"),
    /// at about six times the steps.
    pub max_time_step_s: Option<f64>,
    /// Time-step cap (s) from the start of drainage on (the deposit forms); `null` = none.
    pub deposit_max_time_step_s: Option<f64>,
    pub precursor_thickness_m: f64,
    pub limiter_theta: f64,
    /// The face flux (numerics notes §3.3); by default the contact-preserving central-upwind
    /// flux, chosen with the refinement in place (docs/validation.md, "The default
    /// numerics"). Absent in scenarios stored before the flux was a setting: they ran with
    /// Kurganov–Tadmor, so that is what absence means when a stored scenario is read back.
    #[serde(default = "stored_before_flux")]
    pub flux: FluxScheme,
    /// Grids the scenario is solved on for its grid-convergence estimate: 1 = this grid
    /// only; 2 or 3 also solve it on grids coarser by 2 (and 4) and report the `convergence`
    /// result group. Absent in scenarios stored before it: they mean 1.
    pub convergence_levels: u32,
    /// Grid refinement (`refinement.rs`): `"obstacles"` (the default for a submitted
    /// scenario) or `"none"`. Left out of the canonical JSON when it is `"none"`, so that a
    /// uniform scenario's canonical text (its reuse key and hash) is the one it had before
    /// refinement existed; so absence in a stored scenario means `"none"` (a submission's
    /// absent member takes the default instead: `validate::parse` overlays it on
    /// [`NumericsSpec::default`]).
    #[serde(
        default = "RefinementSpec::uniform",
        skip_serializing_if = "RefinementSpec::is_none"
    )]
    pub refinement: RefinementSpec,
}

impl Default for Scenario {
    /// The paper's supercritical case (§5): 35°, Fr 2.35, masonry sand, 3 × 8 cm block.
    fn default() -> Self {
        Scenario {
            name: "supercritical".into(),
            slope_deg: 35.0,
            material: MaterialSpec::Preset {
                preset: MaterialPreset::MasonrySand,
            },
            inflow: InflowSpec::Froude { froude: 2.35 },
            domain: DomainSpec::default(),
            obstacles: vec![Obstacle::Rectangle {
                front_x_m: 0.7,
                center_y_m: 0.0,
                length_m: 0.03,
                width_m: 0.08,
            }],
            schedule: ScheduleSpec::default(),
            initial: InitialSpec::Precursor,
            numerics: NumericsSpec::default(),
            georeference: None,
        }
    }
}

impl DomainSpec {
    /// The cell size (Δx along the slope, Δy across it), m.
    pub fn cell_size_m(&self) -> (f64, f64) {
        (
            self.length_m / self.cells_x as f64,
            self.width_m / self.cells_y as f64,
        )
    }
}

impl Default for DomainSpec {
    fn default() -> Self {
        DomainSpec {
            length_m: 2.0,
            width_m: 0.6,
            cells_x: 1200,
            cells_y: 360,
        }
    }
}

impl Default for ScheduleSpec {
    fn default() -> Self {
        ScheduleSpec {
            end_time_s: 60.0,
            drain_start_s: Some(45.0),
            drain_duration_s: 0.5,
            snapshot_interval_s: 5.0,
            stop_when_static: false,
            peaks_from_s: None,
        }
    }
}

/// The paper's time-step cap (s), needed against creep in its scheme; one setting away
/// (`numerics.max_time_step_s`) for runs that reproduce its set-up.
pub const PAPER_MAX_TIME_STEP_S: f64 = 1e-4;

impl Default for NumericsSpec {
    /// The solver's defaults, but CFL-limited steps (the static balance is exact here, so
    /// the paper's cap is not needed: issue 13), the contact-preserving flux and refinement
    /// around the obstacles (issue 29): on the paper's cases a 600 × 180 base grid so reads
    /// the dead zone, vacuum, stagnation thickness and force within 5 % of the 0.83 mm values
    /// (docs/validation.md, "The default numerics"). The solver's own `Numerics` keeps the
    /// paper's set-up, which its tests against the paper use.
    fn default() -> Self {
        let n = Numerics::default();
        NumericsSpec {
            cfl: n.cfl,
            max_time_step_s: None,
            deposit_max_time_step_s: n.deposit_max_time_step_s,
            precursor_thickness_m: n.precursor_thickness_m,
            limiter_theta: n.limiter_theta,
            flux: FluxScheme::CentralUpwindContact,
            convergence_levels: 1,
            refinement: RefinementSpec::Obstacles(Default::default()),
        }
    }
}

/// The flux of a stored scenario without a `flux` member (stored before it was a setting).
fn stored_before_flux() -> FluxScheme {
    FluxScheme::KurganovTadmor
}

impl Scenario {
    pub fn zeta(&self) -> f64 {
        self.slope_deg.to_radians()
    }

    /// Inflow thickness h0 (m) and velocity u0 (m/s) of the steady uniform inflow.
    /// For a given Froude number h0 follows from the flow rule (2.9); for a given thickness
    /// the Froude number does. u0 = Fr √(g h0 cos ζ), eq. (1.1).
    pub fn inflow_state(&self) -> (f64, f64, f64) {
        let m = self.material.material();
        let z = self.zeta();
        let (h0, fr) = match self.inflow {
            InflowSpec::Froude { froude } => (m.flow_rule_thickness(z, froude), froude),
            InflowSpec::Thickness { thickness_m } => {
                (thickness_m, m.flow_rule_froude(z, thickness_m))
            }
        };
        let u0 = fr * (crate::solver::material::GRAVITY * h0 * z.cos()).sqrt();
        (h0, u0, fr)
    }

    /// The theory's inputs for this scenario (the first rectangular obstacle's width).
    pub fn theory_input(&self) -> TheoryInput {
        let (h0, u0, froude) = self.inflow_state();
        TheoryInput {
            material: self.material.material(),
            zeta: self.zeta(),
            h0,
            u0,
            froude,
            obstacle_width_m: first_rectangle(&self.obstacles).map(|r| r.width_m),
        }
    }

    /// For a uniform start: when the initial layer has passed the last obstacle, i.e. the
    /// layer that was at its downslope end at t = 0 has left the domain at the inflow speed,
    /// [`UNIFORM_START_TRANSIT_FACTOR`] × (length_m − x_rear) / u0 (s), x_rear the
    /// largest x of any obstacle (0 without one).
    pub fn uniform_start_transit_s(&self) -> f64 {
        let rear = self
            .obstacles
            .iter()
            .map(|o| o.bounds().1)
            .fold(0.0_f64, f64::max)
            .clamp(0.0, self.domain.length_m);
        let (_, u0, _) = self.inflow_state();
        if u0 > 0.0 {
            UNIFORM_START_TRANSIT_FACTOR * (self.domain.length_m - rear) / u0
        } else {
            0.0
        }
    }

    /// From when the peak fields count: `schedule.peaks_from_s`, or its default for this
    /// start (never past the end of the run).
    pub fn peaks_window(&self) -> PeaksWindow {
        let end = self.schedule.end_time_s;
        match (self.schedule.peaks_from_s, self.initial) {
            (Some(t), _) => PeaksWindow {
                from_s: t,
                rule: "schedule.peaks_from_s".into(),
            },
            (None, InitialSpec::Precursor) => PeaksWindow {
                from_s: 0.0,
                rule: "precursor start: from t = 0".into(),
            },
            (None, InitialSpec::UniformFlow) => PeaksWindow {
                from_s: self.uniform_start_transit_s().min(end),
                rule: format!(
                    "uniform start: from when the initial layer has passed the last obstacle, {UNIFORM_START_TRANSIT_FACTOR} x (length_m - obstacle rear) / u0"
                ),
            },
        }
    }

    /// Number of grid cells.
    pub fn cells(&self) -> usize {
        self.domain.cells_x * self.domain.cells_y
    }

    /// The same scenario on the grid coarser by 2^`k` in each direction (`cells_x / 2^k` ×
    /// `cells_y / 2^k`, integer division: validation requires exact division), as a plain
    /// single-grid run (`convergence_levels` 1). Level 0 is the scenario's own grid.
    pub fn coarsened(&self, k: u32) -> Scenario {
        let mut s = self.clone();
        s.domain.cells_x >>= k;
        s.domain.cells_y >>= k;
        s.numerics.convergence_levels = 1;
        s
    }

    /// The grids of the convergence study, finest first: the scenario's own and, for
    /// `convergence_levels` = 2 or 3, the coarser ones (each a single-grid scenario).
    pub fn convergence_grids(&self) -> Vec<Scenario> {
        (0..self.numerics.convergence_levels.max(1))
            .map(|k| self.coarsened(k))
            .collect()
    }

    /// Whether the side boundaries (y = ±width/2) are periodic (always, for scenarios): what
    /// the solver runs with and what decides whether obstacles close the chute.
    pub fn periodic_sides(&self) -> bool {
        true
    }

    /// The solver configuration for this scenario (assumes it passed validation).
    pub fn solver_config(&self) -> SolverConfig {
        let (h0, u0, _) = self.inflow_state();
        SolverConfig {
            slope_deg: self.slope_deg,
            material: self.material.material(),
            length_m: self.domain.length_m,
            width_m: self.domain.width_m,
            cells_x: self.domain.cells_x,
            cells_y: self.domain.cells_y,
            obstacles: self.obstacles.clone(),
            inflow_thickness_m: h0,
            inflow_velocity_m_s: u0,
            ends: EndBoundary::Open,
            periodic_sides: self.periodic_sides(),
            drainage: self.schedule.drain_start_s.map(|start_s| Drainage {
                start_s,
                duration_s: self.schedule.drain_duration_s,
            }),
            initial: match self.initial {
                InitialSpec::Precursor => InitialState::Precursor,
                InitialSpec::UniformFlow => InitialState::UniformFlow,
            },
            numerics: Numerics {
                cfl: self.numerics.cfl,
                max_time_step_s: self.numerics.max_time_step_s,
                deposit_max_time_step_s: self.numerics.deposit_max_time_step_s,
                precursor_thickness_m: self.numerics.precursor_thickness_m,
                limiter_theta: self.numerics.limiter_theta,
                flux: self.numerics.flux,
                ..Numerics::default()
            },
            refinement: self.refinement_patches(),
        }
    }
}
