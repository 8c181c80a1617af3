//! The public face of the solver, [`Solver`]: set-up from a [`SolverConfig`], stepping (by
//! the SSP-RK2 engine of `ssp_rk2.rs`), fields, budgets and diagnostics context;
//! checkpoints in `solver/checkpoint.rs`.

use std::borrow::Cow;

use super::config::{InitialState, SolverConfig};
use super::cpu::{CpuLevel, CpuLevelError};
use super::diagnostics::{Context, ObstacleFrame};
use super::geometry::Grid;
use super::geometry::NO_OBSTACLE;
use super::loads::{ObstacleForce, PeakForce, RunUp};
use super::peaks::PeakFields;
use super::readings::Readings;
use super::real::Real;
use super::refine::{CellRect, Refinement};
use super::ssp_rk2::Engine;
use super::{Fields, MassBudget, SolverError};

mod checkpoint;

/// The solver of one run. `R` is the storage and compute precision of the fields (f32 or f64);
/// time, budgets and diagnostics are f64.
pub struct Solver<R> {
    config: SolverConfig,
    solid: Vec<bool>,
    engine: Engine<R>,
    /// The refinement patches over the base grid `engine` (`None`: the uniform grid).
    refinement: Option<Refinement<R>>,
    /// Per obstacle: the force after the last step and the largest so far, each on the
    /// finest level that holds it.
    readings: Readings,
    /// Where the diagnostics read each obstacle (fixed by the grid).
    frames: Vec<Option<ObstacleFrame>>,
    /// Whether steps update the peak fields and the forces (on; off only to measure them).
    observing: bool,
}

impl<R: Real> Solver<R> {
    /// A single-threaded solver.
    pub fn new(config: &SolverConfig) -> Result<Self, SolverError> {
        Self::with_threads(config, 1)
    }

    /// A solver whose steps run on its own pool of `threads` threads.
    pub fn with_threads(config: &SolverConfig, threads: usize) -> Result<Self, SolverError> {
        check(config)?;
        let grid = config.grid();
        let labels = grid.obstacle_labels(&config.obstacles);
        let solid: Vec<bool> = labels.iter().map(|l| *l != NO_OBSTACLE).collect();
        let mut engine = Engine::new(config, &solid, threads)?;
        let frames = (0..config.obstacles.len())
            .map(|o| ObstacleFrame::of(&grid, &labels, &config.obstacles, o))
            .collect();
        let (nx, ny) = (config.cells_x, config.cells_y);
        let hp = config.numerics.precursor_thickness_m;
        // One `state_mut` for the whole fill: each call resets the static-tile plan.
        let layout = engine.layout;
        let a = engine.state_mut();
        for j in 0..ny {
            for i in 0..nx {
                let c = j * nx + i;
                let (h, u, v) = match &config.initial {
                    InitialState::Precursor => (hp, 0.0, 0.0),
                    InitialState::UniformFlow => {
                        (config.inflow_thickness_m, config.inflow_velocity_m_s, 0.0)
                    }
                    InitialState::Fields { h, u, v } => (h[c], u[c], v[c]),
                };
                let k = layout.idx(i, j);
                let fluid = !solid[c];
                a.set_thickness(k, if fluid { h } else { 0.0 });
                a.m[k] = R::of(if fluid { h * u } else { 0.0 });
                a.n[k] = R::of(if fluid { h * v } else { 0.0 });
            }
        }
        let mut refinement = if config.refinement.is_empty() {
            None
        } else {
            Some(Refinement::new(config, &mut engine, threads)?)
        };
        let readings = Readings::new(config, &labels, &engine, refinement.as_mut());
        engine.budget.initial_m3 = match &refinement {
            Some(r) => r.volume(&engine),
            None => engine.volume(),
        };
        Ok(Solver {
            config: config.clone(),
            solid,
            engine,
            refinement,
            readings,
            frames,
            observing: true,
        })
    }

    /// After every step: the forces on the obstacles (one flux per obstacle face), each on
    /// the finest level that holds it. The peak fields are taken inside the step's second
    /// stage.
    fn observe(&mut self) {
        let rho = self.config.material.bulk_density_kg_m3;
        self.readings
            .observe(&self.engine, self.refinement.as_ref(), rho);
    }

    /// Turns the after-step observers (peak fields, obstacle forces) on or off. On by
    /// default; off leaves them as they were and serves only to measure their cost.
    pub fn set_observing(&mut self, on: bool) {
        self.observing = on;
        self.engine.track_peaks = on;
        if let Some(r) = &mut self.refinement {
            r.set_track_peaks(on);
        }
    }

    /// The force on each obstacle after the last step (N), in scenario order; zero before
    /// the first step.
    pub fn forces(&self) -> &[ObstacleForce] {
        &self.readings.forces
    }

    /// The largest downslope force on each obstacle so far, in scenario order.
    pub fn peak_forces(&self) -> &[PeakForce] {
        &self.readings.peak_forces
    }

    /// Forgets the peak fields, the peak forces and the run-up: from now on they count
    /// from the current state (`schedule.peaks_from_s`).
    pub fn reset_peaks(&mut self) {
        self.engine.reset_peaks();
        if let Some(r) = &mut self.refinement {
            r.reset_peaks();
        }
        self.readings.peak_forces.fill(PeakForce::default());
    }

    /// The peak fields so far (every state counted, the current one included).
    pub fn peaks(&self) -> Cow<'_, PeakFields> {
        self.engine.peaks()
    }

    /// The thickest flow against obstacle `o`'s faces so far, on the finest level that
    /// holds it; `None` while no cell beside them has held a grain diameter (the flow has
    /// not reached it).
    pub fn run_up(&self, o: usize) -> Option<RunUp> {
        let grain = self.config.material.grain_diameter_m;
        self.readings
            .run_up(o, &self.engine, self.refinement.as_ref(), grain)
    }

    /// Per obstacle: the refinement patch its loads and run-up are read on (`None`: the
    /// base grid).
    pub fn obstacle_levels(&self) -> &[Option<usize>] {
        self.readings.holders()
    }

    pub fn config(&self) -> &SolverConfig {
        &self.config
    }

    /// One SSP-RK2 step. Returns dt (s).
    pub fn step(&mut self) -> Result<f64, SolverError> {
        self.step_until(f64::INFINITY)
    }

    /// One SSP-RK2 step with dt clipped so that the time does not pass `t_target`.
    pub fn step_until(&mut self, t_target: f64) -> Result<f64, SolverError> {
        let dt = match &mut self.refinement {
            Some(r) => r.step(&mut self.engine, t_target)?,
            None => self.engine.step(t_target)?,
        };
        if self.observing {
            self.observe();
        }
        Ok(dt)
    }

    /// The CPU level the stage sweeps run at: the highest this CPU supports unless set.
    pub fn cpu_level(&self) -> CpuLevel {
        self.engine.cpu_level()
    }

    /// Runs the stage sweeps at `level` (a lower level than the best, for tests and mixed
    /// fleets); fails if this CPU does not support it. Results do not depend on the level.
    pub fn set_cpu_level(&mut self, level: CpuLevel) -> Result<(), CpuLevelError> {
        if let Some(r) = &mut self.refinement {
            for e in r.engines_mut() {
                e.set_cpu_level(level)?;
            }
        }
        self.engine.set_cpu_level(level)
    }

    /// Turns static-tile skipping on or off. It is on by default (with the static-face
    /// switch, which it needs) and changes no result: tiles are skipped only where a full
    /// sweep would leave every cell exactly as it is.
    pub fn set_static_tile_skipping(&mut self, on: bool) {
        if let Some(r) = &mut self.refinement {
            for e in r.engines_mut() {
                e.set_static_tile_skipping(on);
            }
        }
        self.engine.set_static_tile_skipping(on);
    }

    /// Cell-steps skipped so far as exactly static (the work the skipping saved), on every
    /// level.
    pub fn skipped_cell_steps(&self) -> u64 {
        let fine = self.refinement.iter().flat_map(|r| r.engines());
        self.engine.skipped_cell_steps() + fine.map(|e| e.skipped_cell_steps()).sum::<u64>()
    }

    /// The refinement patches (base cells), empty on a uniform grid.
    pub fn refinement_patches(&self) -> Vec<CellRect> {
        self.refinement.iter().flat_map(|r| r.rects()).collect()
    }

    /// Fields of refinement patch `p` on its fine grid (2 × its base cells each way), as
    /// [`Solver::fields`]; `None` without such a patch.
    pub fn patch_fields(&self, p: usize) -> Option<Fields> {
        let r = self.refinement.as_ref()?;
        r.patch_fields(p, self.config.numerics.desingularisation_m)
    }

    /// Peak fields of refinement patch `p` on its fine grid, as [`Solver::peaks`]; `None`
    /// without such a patch.
    pub fn patch_peaks(&self, p: usize) -> Option<PeakFields> {
        self.refinement.as_ref()?.patch_peaks(p)
    }

    /// `n` steps.
    pub fn run_steps(&mut self, n: u64) -> Result<(), SolverError> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// Simulated time (s).
    pub fn time_s(&self) -> f64 {
        self.engine.time_s
    }
    pub fn steps(&self) -> u64 {
        self.engine.steps
    }
    /// The last time step (s).
    pub fn last_dt(&self) -> f64 {
        self.engine.last_dt
    }
    /// Grid cells (fluid and solid).
    pub fn cells(&self) -> usize {
        self.config.cells_x * self.config.cells_y
    }
    pub fn grid(&self) -> Grid {
        self.engine.grid
    }
    pub fn solid(&self) -> &[bool] {
        &self.solid
    }

    /// Volume budget with the current in-domain volume.
    pub fn mass_budget(&self) -> MassBudget {
        match &self.refinement {
            Some(r) => r.budget(&self.engine),
            None => MassBudget {
                in_domain_m3: self.engine.volume(),
                ..self.engine.budget
            },
        }
    }

    /// Interior values (h, hu, hv) of cell (i, j), in f64.
    pub fn cell(&self, i: usize, j: usize) -> (f64, f64, f64) {
        let k = self.engine.layout.idx(i, j);
        let a = self.engine.state();
        (a.h[k].f64(), a.m[k].f64(), a.n[k].f64())
    }

    /// Momentum components of every interior cell, row-major (for tests of exact rest).
    pub fn momenta(&self) -> (Vec<f64>, Vec<f64>) {
        let (nx, ny) = (self.config.cells_x, self.config.cells_y);
        let mut hu = Vec::with_capacity(nx * ny);
        let mut hv = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let (_, m, n) = self.cell(i, j);
                hu.push(m);
                hv.push(n);
            }
        }
        (hu, hv)
    }

    /// True when every fluid cell has exactly zero momentum, on every level.
    pub fn all_static(&self) -> bool {
        let fine = self.refinement.iter().flat_map(|r| r.engines());
        std::iter::once(&self.engine).chain(fine).all(at_rest)
    }

    /// Cell updates so far on every level: each engine's steps times its cells (a patch's
    /// steps are its sub-steps, one or two per base step).
    pub fn cell_updates(&self) -> u64 {
        let fine = self.refinement.iter().flat_map(|r| r.engines());
        std::iter::once(&self.engine)
            .chain(fine)
            .map(|e| e.steps * (e.layout.nx * e.layout.ny) as u64)
            .sum()
    }

    /// Fields of the current state (f32, row-major [cells_y][cells_x]).
    pub fn fields(&self) -> Fields {
        let (nx, ny) = (self.config.cells_x, self.config.cells_y);
        let eps2 = self.config.numerics.desingularisation_m.powi(2);
        let mut f = Fields {
            cells_x: nx,
            cells_y: ny,
            h: Vec::with_capacity(nx * ny),
            u: Vec::with_capacity(nx * ny),
            v: Vec::with_capacity(nx * ny),
            static_mask: Vec::with_capacity(nx * ny),
            solid: self.solid.clone(),
        };
        for j in 0..ny {
            for i in 0..nx {
                let (h, m, n) = self.cell(i, j);
                let w = super::kernel::inv_thickness(h, eps2);
                f.h.push(h as f32);
                f.u.push((m * w) as f32);
                f.v.push((n * w) as f32);
                let is_static = !self.solid[j * nx + i] && m == 0.0 && n == 0.0;
                f.static_mask.push(if is_static { 1.0 } else { 0.0 });
            }
        }
        f
    }

    /// A refined run's fields on the finest grid everywhere (2 cells_x × 2 cells_y): the
    /// patches' fine cells, and each base cell elsewhere copied into its four fine cells.
    /// `None` on a uniform grid.
    pub fn finest_fields(&self) -> Option<Fields> {
        let eps = self.config.numerics.desingularisation_m;
        Some(self.refinement.as_ref()?.finest_fields(&self.fields(), eps))
    }

    /// A refined run's peak fields on the finest grid, composed as
    /// [`Solver::finest_fields`]; `None` on a uniform grid.
    pub fn finest_peaks(&self) -> Option<PeakFields> {
        Some(self.refinement.as_ref()?.finest_peaks(&self.peaks()))
    }

    /// The diagnostics context of [`Solver::finest_fields`]; `None` on a uniform grid.
    pub fn finest_diagnostics_context(&self) -> Option<Context> {
        self.refinement.as_ref()?;
        let grid = self.grid().refined();
        let labels = grid.obstacle_labels(&self.config.obstacles);
        let frames = (0..self.config.obstacles.len())
            .map(|o| ObstacleFrame::of(&grid, &labels, &self.config.obstacles, o))
            .collect();
        Some(Context {
            grid,
            frames,
            ..self.diagnostics_context()
        })
    }

    /// What the diagnostics need to interpret the fields.
    pub fn diagnostics_context(&self) -> Context {
        let c = &self.config;
        let zeta = c.zeta();
        let froude = c.inflow_velocity_m_s
            / (super::material::GRAVITY * c.inflow_thickness_m * zeta.cos()).sqrt();
        let h0 = c.inflow_thickness_m;
        Context {
            grid: self.grid(),
            frames: self.frames.clone(),
            grain_diameter_m: c.material.grain_diameter_m,
            inflow_thickness_m: h0,
            precursor_thickness_m: c.numerics.precursor_thickness_m,
            h_stop_m: c.material.h_stop(zeta),
            shock_thickness_m: (froude > 1.0)
                .then(|| 0.5 * h0 * ((1.0 + 8.0 * froude * froude).sqrt() - 1.0)),
            drains: c.drainage.is_some(),
        }
    }
}

/// Does every interior cell of `e` have exactly zero momentum?
fn at_rest<R: Real>(e: &Engine<R>) -> bool {
    let (layout, a) = (e.layout, e.state());
    (0..layout.ny).all(|j| {
        let row = layout.interior_row(j);
        a.m[row.clone()]
            .iter()
            .chain(&a.n[row])
            .all(|x| *x == R::ZERO)
    })
}

/// Structural checks the scenario validation should already have made; the solver refuses
/// to run without them.
fn check(c: &SolverConfig) -> Result<(), SolverError> {
    let bad = |why: String| Err(SolverError::Config(why));
    if c.cells_x < 4 || c.cells_y < 4 {
        return bad(format!(
            "grid {} x {} is smaller than 4 x 4",
            c.cells_x, c.cells_y
        ));
    }
    if !(c.length_m > 0.0 && c.width_m > 0.0) {
        return bad("domain length and width must be positive".into());
    }
    if !c.material.slope_in_range(c.zeta()) {
        return bad(format!(
            "slope {}° outside the material's (zeta1, zeta2)",
            c.slope_deg
        ));
    }
    if let InitialState::Fields { h, u, v } = &c.initial {
        let n = c.cells_x * c.cells_y;
        if h.len() != n || u.len() != n || v.len() != n {
            return bad(format!("initial fields must have {n} values each"));
        }
    }
    Ok(())
}
