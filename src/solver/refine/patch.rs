//! One refinement patch: its engine on the fine grid (obstacles rasterised at the fine
//! cells' centres), the sources of its ghost cells on the base grid, its flux register, and
//! the checks a patch set must pass.

use super::interp::{self, GhostSource};
use super::register::Register;
use super::{CellRect, MARGIN};
use crate::solver::SolverError;
use crate::solver::config::{EndBoundary, InitialState, SolverConfig};
use crate::solver::geometry::{Grid, NO_OBSTACLE, Obstacle};
use crate::solver::layout::GHOST;
use crate::solver::loads::WallFaces;
use crate::solver::real::Real;
use crate::solver::ssp_rk2::{Engine, GhostValues};

/// A patch of the base grid refined by 2.
pub(super) struct Patch<R> {
    pub rect: CellRect,
    pub engine: Engine<R>,
    /// Covers the whole base grid: its ghosts are the domain's boundaries, it has no edge
    /// faces inside the domain and no register.
    pub whole: bool,
    /// Per ghost cell of `engine.ghosts` (same order): where its value comes from.
    pub sources: Vec<GhostSource>,
    pub register: Register<R>,
    /// The fine grid of the whole domain, whose cells the patch's are.
    pub fine: Grid,
    /// The forces per unit bulk density on the obstacles after the first sub-step of the
    /// last base step, and its end time (s); kept only while `observed` (it holds an
    /// obstacle whose peak force is read on it).
    pub mid_forces: (Vec<[f64; 2]>, f64),
    pub observed: bool,
    /// The faces between its fluid cells and the obstacles (rasterised on the fine grid).
    pub wall_faces: WallFaces,
    /// The ghost values at the end of the last base step, and whether they equalled those
    /// at its start (for the static-tile skipping near the edges).
    last_new: [Vec<R>; 3],
    last_steady: bool,
    /// Its own CFL step (s) at the start of this base step: one sub-step where it allows the
    /// whole base step (`step.rs`).
    pub cfl_step_s: f64,
}

/// Checks a patch set against the base grid: inside by [`MARGIN`] cells (or the whole
/// grid), at least four cells across, and two patches at least `MARGIN` cells apart.
pub(super) fn check(cfg: &SolverConfig) -> Result<(), SolverError> {
    let (nx, ny) = (cfg.cells_x, cfg.cells_y);
    let bad = |why: String| Err(SolverError::Config(why));
    for (k, r) in cfg.refinement.iter().enumerate() {
        let whole = *r == whole_grid(nx, ny);
        let inside = r.i0 >= MARGIN && r.j0 >= MARGIN && r.i1 + MARGIN <= nx && r.j1 + MARGIN <= ny;
        if !(whole || inside) || r.i1 < r.i0 + 4 || r.j1 < r.j0 + 4 {
            return bad(format!(
                "refinement patch {k} ({r:?}) must be at least 4 x 4 base cells and lie {MARGIN} cells inside the {nx} x {ny} grid, or cover all of it"
            ));
        }
        if whole && cfg.refinement.len() > 1 {
            return bad("a patch that covers the whole grid must be the only one".into());
        }
        if cfg.refinement[..k].iter().any(|o| !o.apart(r, MARGIN)) {
            return bad(format!(
                "refinement patch {k} lies within {MARGIN} cells of another"
            ));
        }
    }
    Ok(())
}

fn whole_grid(nx: usize, ny: usize) -> CellRect {
    CellRect {
        i0: 0,
        j0: 0,
        i1: nx,
        j1: ny,
    }
}

impl<R: Real> Patch<R> {
    /// The patch `rect` of the base grid of `cfg` (whose engine is `base`), with its
    /// initial state: `cfg.initial` at the fine cells (given fields: their base cell's).
    pub fn new(
        cfg: &SolverConfig,
        rect: CellRect,
        base: &Engine<R>,
        threads: usize,
    ) -> Result<Self, SolverError> {
        let g = base.grid;
        let (pw, ph) = rect.size();
        let whole = rect == whole_grid(g.cells_x, g.cells_y);
        // The fine grid of the whole domain, whose cells the patch's are (obstacles are
        // rasterised at their centres, as on the base grid).
        let fine = g.refined();
        let x_of = |gi: isize| (gi as f64 + 0.5) * fine.dx;
        let y_of = |gj: isize| -0.5 * fine.width_m + (gj as f64 + 0.5) * fine.dy;
        let label_at = |gi: isize, gj: isize| {
            let inside = |o: &Obstacle| o.contains(x_of(gi), y_of(gj));
            cfg.obstacles
                .iter()
                .position(inside)
                .map_or(NO_OBSTACLE, |o| o as u32)
        };
        let solid_at = |gi: isize, gj: isize| label_at(gi, gj) != NO_OBSTACLE;
        let (fi0, fj0) = (2 * rect.i0 as isize, 2 * rect.j0 as isize);
        let (nx, ny) = (2 * pw, 2 * ph);
        let labels: Vec<u32> = (0..ny * nx)
            .map(|c| label_at(fi0 + (c % nx) as isize, fj0 + (c / nx) as isize))
            .collect();
        let solid: Vec<bool> = labels.iter().map(|l| *l != NO_OBSTACLE).collect();
        let mut fcfg = cfg.clone();
        fcfg.refinement.clear();
        (fcfg.cells_x, fcfg.cells_y) = (nx, ny);
        (fcfg.length_m, fcfg.width_m) = (pw as f64 * g.dx, ph as f64 * g.dy);
        if !whole {
            // Its ghosts come from the base grid: no boundary of its own.
            fcfg.ends = EndBoundary::Wall;
            fcfg.periodic_sides = false;
        }
        let grid = Grid {
            cells_x: nx,
            cells_y: ny,
            dx: fine.dx,
            dy: fine.dy,
            width_m: fcfg.width_m,
        };
        let mut engine = Engine::with_grid(&fcfg, grid, &solid, threads, false)?;
        let layout = engine.layout;
        let wall_faces = WallFaces::new(&labels, layout, fine.dx, fine.dy);
        let mut sources = Vec::new();
        if !whole {
            let (bl, bmask) = (base.layout, &base.mask);
            let mut cells = Vec::new();
            for r in 0..layout.rows() {
                for col in 0..layout.stride {
                    let interior =
                        (GHOST..GHOST + nx).contains(&col) && (GHOST..GHOST + ny).contains(&r);
                    if interior {
                        continue;
                    }
                    let gi = fi0 + col as isize - GHOST as isize;
                    let gj = fj0 + r as isize - GHOST as isize;
                    let (ci, cj) = (gi.div_euclid(2) as usize, gj.div_euclid(2) as usize);
                    let kc = bl.idx(ci, cj);
                    let fluid = !solid_at(gi, gj) && bmask[kc] != R::ZERO;
                    let side = |odd: bool| if odd { 0.25 } else { -0.25 };
                    let k = r * layout.stride + col;
                    engine.set_mask(k, fluid);
                    cells.push(k);
                    sources.push(GhostSource {
                        coarse: fluid.then_some(kc),
                        offset: [side(gi.rem_euclid(2) == 1), side(gj.rem_euclid(2) == 1)],
                    });
                }
            }
            engine.refresh_solid_rows();
            engine.drive_edges();
            engine.ghosts = Some(GhostValues::new(cells));
        }
        fill_initial(cfg, &mut engine, &solid, rect);
        let n = sources.len();
        Ok(Patch {
            rect,
            whole,
            register: Register::new(rect, whole),
            wall_faces,
            fine,
            mid_forces: (vec![[0.0; 2]; cfg.obstacles.len()], 0.0),
            observed: false,
            sources,
            engine,
            last_new: std::array::from_fn(|_| vec![R::ZERO; n]),
            last_steady: false,
            cfl_step_s: 0.0,
        })
    }

    /// The ghost values at the base step's start, from the base state (at `t0_s`), as both
    /// ends of the step until [`Patch::ghosts_at_end`].
    pub fn ghosts_at_start(&mut self, base: &Engine<R>, t0_s: f64) {
        let Some(g) = &mut self.engine.ghosts else {
            return;
        };
        interp::interpolate(
            base.state(),
            &base.mask,
            base.layout.stride,
            &self.sources,
            &mut g.old,
        );
        g.new.clone_from(&g.old);
        (g.t0_s, g.dt_s) = (t0_s, 0.0);
        // Steady for the first sub-step: constant over the last base step and this one's
        // start the same (refined in `ghosts_at_end`).
        g.steady = self.last_steady && g.old == self.last_new;
    }

    /// The ghost values at the base step's end (the base state after its step of `dt_s`);
    /// returns whether they equal those at its start (the second sub-step's `steady`).
    pub fn ghosts_at_end(&mut self, base: &Engine<R>, dt_s: f64) -> bool {
        let Some(g) = &mut self.engine.ghosts else {
            return false;
        };
        interp::interpolate(
            base.state(),
            &base.mask,
            base.layout.stride,
            &self.sources,
            &mut g.new,
        );
        g.dt_s = dt_s;
        let constant = g.new == g.old;
        g.steady &= constant;
        self.last_steady = constant;
        self.last_new.clone_from(&g.new);
        constant
    }

    /// After a restore: the last base step's ghost values are unknown (the first step's
    /// tiles by the edges are swept, which changes no result).
    pub fn forget_ghost_history(&mut self) {
        self.last_steady = false;
    }

    /// In-domain volume of the patch (m³).
    pub fn volume(&self) -> f64 {
        self.engine.volume()
    }
}

/// The initial state of a patch's fine cells: `cfg.initial` as on the base grid, given
/// fields taken from the base cell that holds each fine cell.
fn fill_initial<R: Real>(
    cfg: &SolverConfig,
    engine: &mut Engine<R>,
    solid: &[bool],
    rect: CellRect,
) {
    let layout = engine.layout;
    let (nx, ny) = (layout.nx, layout.ny);
    let hp = cfg.numerics.precursor_thickness_m;
    let a = engine.state_mut();
    for j in 0..ny {
        for i in 0..nx {
            let c = (rect.j0 + j / 2) * cfg.cells_x + rect.i0 + i / 2;
            let (h, u, v) = match &cfg.initial {
                InitialState::Precursor => (hp, 0.0, 0.0),
                InitialState::UniformFlow => (cfg.inflow_thickness_m, cfg.inflow_velocity_m_s, 0.0),
                InitialState::Fields { h, u, v } => (h[c], u[c], v[c]),
            };
            let k = layout.idx(i, j);
            let fluid = !solid[j * nx + i];
            a.set_thickness(k, if fluid { h } else { 0.0 });
            a.m[k] = R::of(if fluid { h * u } else { 0.0 });
            a.n[k] = R::of(if fluid { h * v } else { 0.0 });
        }
    }
}
