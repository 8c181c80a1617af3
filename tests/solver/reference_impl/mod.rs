//! A plain, cell-by-cell f64 implementation of the solver's scheme, for
//! `tests/solver_reference.rs`. Written from the numerics notes (`numerics.md` §0–§5) and the
//! paper (Tregaskis et al. 2022, eqs 2.1–2.11) with the kernel's documented choices, for
//! clarity rather than speed: loops over cells and faces, one face at a time, no buffers
//! shared between concerns. It calls nothing of the solver but the configuration types and
//! the textbook friction law of `Material`.
//!
//! - `mod.rs`: parameters, ghost cells (boundaries), desingularised velocities, time step.
//! - `faces.rs`: reconstruction, central flux and viscous stress through one face.
//! - `stage.rs`: the cell update with friction, and the SSP-RK2 step.

mod faces;
mod stage;

use chuteflow::solver::config::{Drainage, EndBoundary, SolverConfig};
use chuteflow::solver::material::{GRAVITY, Material};

pub use stage::step;

/// Conserved variables of a cell: thickness h (m) and momenta hu, hv (m²/s).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Cell {
    pub h: f64,
    pub hu: f64,
    pub hv: f64,
}

/// The interior cells, row-major [ny][nx].
pub type Field = Vec<Cell>;

/// The scheme's parameters, read from a solver configuration.
#[derive(Debug, Clone)]
pub struct Scheme {
    pub nx: usize,
    pub ny: usize,
    pub dx: f64,
    pub dy: f64,
    /// g cos ζ, and g sin ζ (zero without sources) (m/s²).
    pub g_cos: f64,
    pub g_sin: f64,
    /// Basal friction (2.3)–(2.8) on.
    pub friction: bool,
    pub material: Material,
    /// θ of the generalised minmod limiter.
    pub theta: f64,
    /// h_ε of the desingularisation, and the thickness below which a cell has no momentum (m).
    pub h_eps: f64,
    pub h_dry: f64,
    /// ν of (2.11); zero without viscosity.
    pub nu: f64,
    pub static_face_switch: bool,
    pub cfl: f64,
    pub max_dt: Option<f64>,
    /// Cap on dt from the drainage start on.
    pub deposit_max_dt: Option<f64>,
    pub ends: EndBoundary,
    pub periodic_sides: bool,
    /// The steady inflow state (h0, h0 u0, 0), drained from `drainage.start_s` on towards
    /// the precursor of thickness `precursor_h`.
    pub inflow: Cell,
    pub drainage: Option<Drainage>,
    pub precursor_h: f64,
    /// Obstacle cells, row-major.
    pub solid: Vec<bool>,
}

impl Scheme {
    pub fn of(cfg: &SolverConfig) -> Self {
        let zeta = cfg.zeta();
        let n = &cfg.numerics;
        Scheme {
            nx: cfg.cells_x,
            ny: cfg.cells_y,
            dx: cfg.length_m / cfg.cells_x as f64,
            dy: cfg.width_m / cfg.cells_y as f64,
            g_cos: GRAVITY * zeta.cos(),
            g_sin: if n.sources { GRAVITY * zeta.sin() } else { 0.0 },
            friction: n.sources,
            material: cfg.material,
            theta: n.limiter_theta,
            h_eps: n.desingularisation_m,
            h_dry: n.dry_thickness_m,
            nu: if n.viscosity {
                cfg.material.nu(zeta)
            } else {
                0.0
            },
            static_face_switch: n.static_face_switch,
            cfl: n.cfl,
            max_dt: n.max_time_step_s,
            deposit_max_dt: n.deposit_max_time_step_s,
            ends: cfg.ends,
            periodic_sides: cfg.periodic_sides,
            inflow: Cell {
                h: cfg.inflow_thickness_m,
                hu: cfg.inflow_thickness_m * cfg.inflow_velocity_m_s,
                hv: 0.0,
            },
            drainage: cfg.drainage,
            precursor_h: n.precursor_thickness_m,
            solid: cfg.grid().solid_mask(&cfg.obstacles),
        }
    }

    /// The inflow ghost state at time t (paper §4): the steady inflow, drained exponentially
    /// towards the precursor from the drainage start on.
    fn inflow_at(&self, t: f64) -> Cell {
        let f = self.drainage.map_or(1.0, |d| d.factor(t));
        Cell {
            h: self.precursor_h + (self.inflow.h - self.precursor_h) * f,
            hu: self.inflow.hu * f,
            hv: 0.0,
        }
    }

    /// Cell (i, j) of `field` at time t and whether it is solid, for i in −2 .. nx + 2 and
    /// j in −2 .. ny + 2. Outside the interior (paper §4, numerics notes §4): the sides are
    /// periodic or walls; the ends are open (the inflow state before x = 0, a copy of the
    /// last cell beyond x = L), periodic, or walls. Walls are solid and empty. A corner
    /// takes the side rule first, then the end rule.
    pub fn cell(&self, field: &Field, t: f64, i: isize, j: isize) -> (Cell, bool) {
        let (nx, ny) = (self.nx as isize, self.ny as isize);
        let wall = (Cell::default(), true);
        let j = match (0..ny).contains(&j) {
            true => j,
            false if self.periodic_sides => j.rem_euclid(ny),
            false => return wall,
        };
        let i = match (0..nx).contains(&i) {
            true => i,
            false => match self.ends {
                EndBoundary::Periodic => i.rem_euclid(nx),
                EndBoundary::Wall => return wall,
                EndBoundary::Open if i < 0 => return (self.inflow_at(t), false),
                EndBoundary::Open => return (field[(j * nx + nx - 1) as usize], false),
            },
        };
        let k = (j * nx + i) as usize;
        (field[k], self.solid[k])
    }

    /// Desingularised velocity of `momentum` in a layer of thickness h (numerics notes §3.4
    /// in the kernel's square-root-free form): momentum · 2h / (h² + max(h², h_ε²)), which is
    /// momentum / h for h ≥ h_ε and goes to zero with h.
    pub fn velocity(&self, h: f64, momentum: f64) -> f64 {
        2.0 * h * momentum / (h * h + (h * h).max(self.h_eps * self.h_eps))
    }

    /// The time step at time t (numerics notes §5): CFL / max(a_x/dx, a_y/dy) with
    /// a = |u| + √(g h cos ζ) over every cell a stage reads (ghosts included), the viscous
    /// limit min(dx, dy)² / (4 ν √h_max), and the caps.
    pub fn time_step(&self, field: &Field, t: f64) -> f64 {
        let (mut ax, mut ay, mut h_max) = (0.0f64, 0.0f64, 0.0f64);
        for j in -2..self.ny as isize + 2 {
            for i in -2..self.nx as isize + 2 {
                let (c, _) = self.cell(field, t, i, j);
                let celerity = (self.g_cos * c.h).sqrt();
                ax = ax.max(self.velocity(c.h, c.hu).abs() + celerity);
                ay = ay.max(self.velocity(c.h, c.hv).abs() + celerity);
                h_max = h_max.max(c.h);
            }
        }
        let mut dt = self.cfl / (ax / self.dx).max(ay / self.dy);
        if self.nu > 0.0 && h_max > 0.0 {
            dt = dt.min(self.dx.min(self.dy).powi(2) / (4.0 * self.nu * h_max.sqrt()));
        }
        let draining = self.drainage.is_some_and(|d| t >= d.start_s);
        for cap in [self.max_dt, self.deposit_max_dt.filter(|_| draining)] {
            dt = cap.map_or(dt, |cap| dt.min(cap));
        }
        dt
    }
}
