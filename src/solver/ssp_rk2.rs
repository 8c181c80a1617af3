//! The SSP-RK2 (Heun) stepper: Euler stages E(U) = P_dt(U + dt L(U)) with the friction
//! projection P_dt inside every stage, U¹ = E(Uⁿ), Uⁿ⁺¹ = ½ Uⁿ + ½ E(U¹) (numerics notes §0,
//! §2.3), and the time step of §5. The thickness, which friction does not touch, is updated as
//! hⁿ⁺¹ = hⁿ + ½ dt (L₁ + L₂) from both stages' mass fluxes, the same without a positivity
//! clamp: so its compensated f64 update (`kernel/update.rs`) runs once per step, not twice.
//!
//! Fields are stored as in [`Layout`]. A stage is one parallel sweep over row chunks
//! (`sweep.rs`) that writes the new state and its velocities; only the ghost cells'
//! velocities are computed separately, after the boundaries are filled.

use std::borrow::Cow;
use std::sync::Mutex;

use super::boundary::Boundaries;
use super::config::{EndBoundary, SolverConfig, StepLimits};
use super::cpu::{CpuLevel, CpuLevelError};
use super::geometry::Grid;
use super::kernel::{Coeffs, FrictionCoeffs};
use super::layout::{Layout, State};
use super::material::GRAVITY;
use super::peaks::PeakFields;
use super::real::Real;
use super::sweep::{MassFluxes, Scratch};
use super::team::Team;
use super::tiles::StaticTiles;
use super::{MassBudget, SolverError};

mod ghosts;
mod patch;
mod stage;

pub(crate) use patch::{GhostValues, StageInput};

/// Below this many cells a multi-thread solver uses one row chunk per thread.
const SMALL_GRID_CELLS: usize = 200_000;

/// The numerical core, generic over the field precision.
pub(crate) struct Engine<R> {
    pub layout: Layout,
    pub grid: Grid,
    /// U^n (and the SSP-RK2 result written in place).
    a: State<R>,
    /// U^1, the first-stage state.
    b: State<R>,
    /// Desingularised velocities (u, v) of `a` and of `b`, all padded cells.
    vel: [[Vec<R>; 2]; 2],
    /// Wave speeds |u| + c and |v| + c (scratch of the velocity pass).
    speed: [Vec<R>; 2],
    /// [max |u| + c, max |v| + c, max h] over the interior of `a`, from the second stage that
    /// wrote it; `None` when `a` was set from outside (its velocities are then recomputed).
    interior_maxima: Option<[f64; 3]>,
    /// The interior maxima a checkpoint carried, for the first step after a restore
    /// ([`Engine::restore_maxima`]).
    restored_maxima: Option<[f64; 3]>,
    /// Fluid mask with ghosts: 1 fluid, 0 solid.
    pub mask: Vec<R>,
    /// Per padded row: does it hold a solid cell? Rows without take the unmasked fast path.
    solid_rows: Vec<bool>,
    /// One scratch per team member (0: the calling thread).
    scratch: Vec<Mutex<Scratch<R>>>,
    /// The first stage's mass fluxes, one per chunk of the step (the second stage's chunk k
    /// is the first's; a member may sweep different chunks in the two stages).
    mass_fluxes: Vec<Mutex<MassFluxes<R>>>,
    /// Static-tile skipping and this step's chunks.
    tiles: StaticTiles,
    /// Start time of the last step (s), −∞ when the state was set from outside.
    last_step_start_s: f64,
    team: Team,
    /// The instruction set of the stage sweeps; always one this CPU supports.
    level: CpuLevel,
    pub bounds: Boundaries,
    base: Coeffs<R>,
    cfl: f64,
    max_dt: Option<f64>,
    /// Cap from the drainage start on (`Numerics::deposit_max_time_step_s`).
    deposit_max_dt: Option<f64>,
    nu: f64,
    pub time_s: f64,
    pub steps: u64,
    pub last_dt: f64,
    pub budget: MassBudget,
    /// The peak fields, which second stages update while `track_peaks` is on (see
    /// `peaks.rs`); `peaks_pending`: the state `a` has not been counted in them.
    peaks: PeakFields,
    pub track_peaks: bool,
    peaks_pending: bool,
    /// The thinnest flow whose speed counts in the peak speed (m): one grain diameter.
    peak_speed_h_min: f64,
    /// A refinement patch's ghost cells, set from the coarse level after the boundary fill
    /// (`refine/`); `None` on the base grid.
    pub ghosts: Option<GhostValues<R>>,
}

impl<R: Real> Engine<R> {
    pub fn new(cfg: &SolverConfig, solid: &[bool], threads: usize) -> Result<Self, SolverError> {
        Self::with_grid(cfg, cfg.grid(), solid, threads, true)
    }

    /// [`Engine::new`] on `grid` (a refinement patch's), with a team of `threads` threads
    /// (`own_team`) or of the calling thread only, to borrow another engine's team for its
    /// steps ([`Engine::swap_team`]); scratch for `threads` members either way.
    pub fn with_grid(
        cfg: &SolverConfig,
        grid: Grid,
        solid: &[bool],
        threads: usize,
        own_team: bool,
    ) -> Result<Self, SolverError> {
        let layout = Layout::new(grid.cells_x, grid.cells_y);
        let (nx, ny) = (layout.nx, layout.ny);
        let threads = threads.max(1);
        // The calling thread and `threads − 1` helpers: a job uses exactly `threads` threads.
        let team = Team::new(if own_team { threads } else { 1 })
            .map_err(|e| SolverError::Config(format!("cannot start solver threads: {e}")))?;
        // Several chunks per thread balance the load on big grids; each costs one extra face
        // row and a task, so small grids take one chunk per thread.
        let chunks = if threads == 1 {
            1
        } else if nx * ny < SMALL_GRID_CELLS {
            threads.min(ny)
        } else {
            (threads * 4).min(ny)
        };
        let chunk_rows = ny.div_ceil(chunks);
        let zeta = cfg.zeta();
        let friction = FrictionCoeffs::of(&cfg.material);
        let nu = if cfg.numerics.viscosity {
            cfg.nu()
        } else {
            0.0
        };
        let base = Coeffs {
            g_normal: R::of(GRAVITY * zeta.cos()),
            g_slope: R::of(if cfg.numerics.sources {
                GRAVITY * zeta.sin()
            } else {
                0.0
            }),
            static_face_switch: cfg.numerics.static_face_switch,
            flux: cfg.numerics.flux,
            friction_scale: R::of(if cfg.numerics.sources { 1.0 } else { 0.0 }),
            theta: R::of(cfg.numerics.limiter_theta),
            eps2: R::of(cfg.numerics.desingularisation_m.powi(2)),
            h_dry: R::of(cfg.numerics.dry_thickness_m),
            dt: R::ZERO,
            dt_over_dx: R::ZERO,
            dt_over_dy: R::ZERO,
            mass_dt_over_dx: 0.0,
            mass_dt_over_dy: 0.0,
            inv_dx: R::of(1.0 / grid.dx),
            inv_dy: R::of(1.0 / grid.dy),
            nu: R::of(nu),
            friction,
        };
        let bounds = Boundaries::new(cfg);
        let len = layout.len();
        let mut mask = vec![R::ONE; len];
        for j in 0..ny {
            for i in 0..nx {
                if solid[j * nx + i] {
                    mask[layout.idx(i, j)] = R::ZERO;
                }
            }
        }
        bounds.fill_mask(&mut mask, layout);
        let solid_rows = mask
            .chunks(layout.stride)
            .map(|row| row.contains(&R::ZERO))
            .collect();
        Ok(Engine {
            solid_rows,
            layout,
            grid,
            a: State::zeros(layout),
            b: State::zeros(layout),
            vel: std::array::from_fn(|_| [vec![R::ZERO; len], vec![R::ZERO; len]]),
            speed: [vec![R::ZERO; len], vec![R::ZERO; len]],
            interior_maxima: None,
            restored_maxima: None,
            mask,
            scratch: (0..threads).map(|_| Mutex::new(Scratch::new(nx))).collect(),
            mass_fluxes: Vec::new(),
            tiles: {
                let mut t = StaticTiles::new(
                    nx,
                    ny,
                    chunk_rows,
                    cfg.numerics.static_face_switch,
                    [cfg.ends == EndBoundary::Periodic, cfg.periodic_sides],
                    cfg.ends == EndBoundary::Open,
                );
                t.set_members(threads);
                t
            },
            last_step_start_s: f64::NEG_INFINITY,
            team,
            level: CpuLevel::best(),
            bounds,
            base,
            cfl: cfg.numerics.cfl,
            max_dt: cfg.numerics.max_time_step_s,
            deposit_max_dt: cfg.numerics.deposit_max_time_step_s,
            nu,
            time_s: 0.0,
            steps: 0,
            last_dt: 0.0,
            budget: MassBudget::default(),
            peaks: PeakFields::new(nx, ny),
            track_peaks: true,
            peaks_pending: true,
            peak_speed_h_min: cfg.material.grain_diameter_m,
            ghosts: None,
        })
    }

    /// The peak fields with the current state counted.
    pub fn peaks(&self) -> Cow<'_, PeakFields> {
        // Velocities of `a` are valid only after a step (`interior_maxima` set by stage 2).
        if !self.peaks_pending || self.interior_maxima.is_none() {
            return Cow::Borrowed(&self.peaks);
        }
        let mut peaks = self.peaks.clone();
        for j in 0..self.layout.ny {
            let row = self.layout.interior_row(j);
            let state = [&self.a.h, &self.vel[0][0], &self.vel[0][1]].map(|x| &x[row.clone()]);
            peaks.with_state_row(j, state, self.time_s, self.peak_speed_h_min);
        }
        Cow::Owned(peaks)
    }

    /// Forgets the peak fields: they count again from the current state on.
    pub fn reset_peaks(&mut self) {
        self.peaks = PeakFields::new(self.layout.nx, self.layout.ny);
        self.peaks_pending = true;
    }

    /// Restores the peak fields of a checkpoint; false if the length is wrong.
    pub fn read_peaks(&mut self, bytes: &[u8]) -> bool {
        self.peaks.read_bytes(bytes)
    }

    /// In-domain volume (m³), f64 sum over fluid cells of the compensated thickness.
    pub fn volume(&self) -> f64 {
        let mut total = 0.0;
        for j in 0..self.layout.ny {
            total += self
                .layout
                .interior_row(j)
                .map(|k| self.a.thickness(k))
                .sum::<f64>();
        }
        total * self.grid.dx * self.grid.dy
    }

    /// The current state U^n.
    pub fn state(&self) -> &State<R> {
        &self.a
    }

    /// The scheme's constants (the per-stage step fields unset).
    pub fn coeffs(&self) -> &Coeffs<R> {
        &self.base
    }

    /// The current state, to be overwritten (initial conditions, checkpoint restore). Its
    /// thickness compensation `h_lo` is zeroed here, so a caller that writes `h` directly
    /// keeps no stale compensation; `State::set_thickness` sets both parts.
    pub fn state_mut(&mut self) -> &mut State<R> {
        self.a.h_lo.fill(R::ZERO);
        self.interior_maxima = None;
        self.restored_maxima = None;
        self.tiles.invalidate();
        self.last_step_start_s = f64::NEG_INFINITY;
        self.peaks_pending = true;
        &mut self.a
    }

    /// The CPU level the sweeps run at.
    pub fn cpu_level(&self) -> CpuLevel {
        self.level
    }

    /// Runs the sweeps at `level` from now on, if this CPU supports it.
    pub fn set_cpu_level(&mut self, level: CpuLevel) -> Result<(), CpuLevelError> {
        self.level = level.check()?;
        Ok(())
    }

    /// Turns static-tile skipping on or off (on by default where it is exact; see
    /// `tiles.rs`).
    pub fn set_static_tile_skipping(&mut self, on: bool) {
        self.tiles.set_enabled(on);
    }

    /// Cell-steps skipped as exactly static so far.
    pub fn skipped_cell_steps(&self) -> u64 {
        self.tiles.skipped_cell_steps
    }

    fn non_finite(&self) -> SolverError {
        SolverError::NonFinite {
            step: self.steps,
            time_s: self.time_s,
        }
    }

    /// dt at time t from the CFL condition, the caps and the explicit viscous limit
    /// (numerics notes §5).
    fn time_step(&self, t: f64, maxima: [f64; 3]) -> f64 {
        let [ax, ay, hmax] = maxima;
        let g = &self.grid;
        let limits = StepLimits::new(self.cfl, g.dx, g.dy, [ax, ay], self.nu, hmax);
        let draining = self.bounds.drainage.is_some_and(|d| t >= d.start_s);
        limits.step_s([self.max_dt, self.deposit_max_dt.filter(|_| draining)])
    }

    /// One SSP-RK2 step, with dt clipped so as not to pass `t_target`. Returns dt.
    pub fn step(&mut self, t_target: f64) -> Result<f64, SolverError> {
        let dt = self.begin_step(t_target)?;
        self.advance(dt, &mut |_| {})
    }

    /// The ghost cells of `a` at the current time and the step they allow (CFL, caps),
    /// clipped so as not to pass `t_target`: the first half of [`Engine::step`].
    pub fn begin_step(&mut self, t_target: f64) -> Result<f64, SolverError> {
        let t = self.time_s;
        let maxima = self.prepare(t)?;
        let dt = land_on_target(t, t_target, self.time_step(t, maxima));
        if !dt.is_finite() || dt <= 1e-12 {
            return Err(SolverError::TimeStepCollapsed {
                step: self.steps,
                time_s: t,
                dt_s: dt,
            });
        }
        Ok(dt)
    }

    /// The SSP-RK2 step of `dt` after [`Engine::begin_step`]; `hook` sees each stage's input
    /// (ghosts and velocities filled) once the stage has run, for the flux registers of
    /// refinement. Returns dt.
    pub fn advance(
        &mut self,
        dt: f64,
        hook: &mut dyn FnMut(StageInput<'_, R>),
    ) -> Result<f64, SolverError> {
        let t = self.time_s;
        let inflow_steady = match &self.ghosts {
            Some(g) => g.steady,
            None => self.bounds.inflow_constant_from(self.last_step_start_s),
        };
        self.last_step_start_s = t;
        self.tiles
            .plan(&self.a.h, self.layout, self.base.g_normal, inflow_steady);
        let mut c = self.base;
        c.dt = R::of(dt);
        c.mass_dt_over_dx = dt / self.grid.dx;
        c.mass_dt_over_dy = dt / self.grid.dy;
        c.dt_over_dx = R::of(c.mass_dt_over_dx);
        c.dt_over_dy = R::of(c.mass_dt_over_dy);
        self.stage::<false>(&c, [t, t + dt])?;
        self.fill_ghosts(true, t + dt);
        self.velocities::<false>(true, true);
        hook(self.stage_input(false));
        // From here on `a` is overwritten: its velocities and maxima come from stage 2.
        self.interior_maxima = None;
        let s2 = self.stage::<true>(&c, [t, t + dt])?;
        hook(self.stage_input(true));
        let skipped = self.tiles.skipped_maxima();
        self.interior_maxima = Some([0, 1, 2].map(|k| s2.maxima[k].max(skipped[k])));
        // The step's thickness is hⁿ + ½ dt (L₁ + L₂): the ends' mass fluxes of the two stages,
        // summed per face by the second, count half; the first stage's clamp only touches U¹.
        let area = self.grid.dx * self.grid.dy;
        if self.bounds.ends == EndBoundary::Open {
            self.budget.inflow_m3 += 0.5 * dt * self.grid.dy * s2.inflow;
            self.budget.outflow_m3 += 0.5 * dt * self.grid.dy * s2.outflow;
        }
        self.budget.clamp_m3 += area * s2.clamp;
        self.time_s = t + dt;
        self.steps += 1;
        self.last_dt = dt;
        Ok(dt)
    }
}

/// Remaining time (s, relative to the target's magnitude, at least 1 s) below which a step
/// is stretched to land on its target: the clock's round-off, e.g. 10⁴ capped steps of
/// 3e-4 s, leaves ~5e-13 s that a separate step would take (and report as a collapsed step).
const LAND_ON_TARGET_RELATIVE: f64 = 1e-10;

/// `dt` clipped so that a step from `t` does not pass `t_target` (if ahead), and stretched to
/// reach it when it would otherwise end within round-off of it.
pub(crate) fn land_on_target(t: f64, t_target: f64, dt: f64) -> f64 {
    if t_target <= t {
        return dt;
    }
    let rest = t_target - t;
    if dt >= rest - LAND_ON_TARGET_RELATIVE * t_target.abs().max(1.0) {
        rest
    } else {
        dt
    }
}
