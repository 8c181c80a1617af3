//! What block-structured refinement (`solver/refine/`) needs of an engine: ghost cells set
//! from outside (a patch's, interpolated from the coarse level in space and time), the
//! stages' inputs for the flux registers, single-cell overwrites of the state (refluxing,
//! averaging down) that keep the velocities, wave-speed maxima and static-tile plan exact,
//! and a team of threads shared between the levels.

use std::ops::Range;

use super::Engine;
use crate::solver::kernel::{self, Coeffs};
use crate::solver::layout::State;
use crate::solver::real::Real;
use crate::solver::sweep::{SharedOutput, View};
use crate::solver::tiles::{TILE_H, TILE_W};

/// Ghost values of a refinement patch, set after the ordinary boundary fill: for each
/// padded ghost cell in `cells`, (h, hu, hv) at the coarse step's start (`old`) and end
/// (`new`), interpolated linearly in time as old + w (new − old), w = (t − t0)/Δt clamped
/// to [0, 1] (exactly `old` where the coarse state did not change, so a static layer stays
/// exactly static).
pub(crate) struct GhostValues<R> {
    pub cells: Vec<usize>,
    pub old: [Vec<R>; 3],
    pub new: [Vec<R>; 3],
    /// Start time (s) and length (s) of the coarse step.
    pub t0_s: f64,
    pub dt_s: f64,
    /// The ghost values of this fine step are those of the last one (static-tile skipping
    /// near the patch edges needs it, as near the inflow).
    pub steady: bool,
}

impl<R: Real> GhostValues<R> {
    /// No ghost cells yet (filled by the caller).
    pub fn new(cells: Vec<usize>) -> Self {
        let n = cells.len();
        GhostValues {
            cells,
            old: std::array::from_fn(|_| vec![R::ZERO; n]),
            new: std::array::from_fn(|_| vec![R::ZERO; n]),
            t0_s: 0.0,
            dt_s: 0.0,
            steady: false,
        }
    }

    /// Writes the ghost cells of `st` for time `t` (s).
    fn apply(&self, st: &mut State<R>, t: f64) {
        let w = if self.dt_s > 0.0 {
            ((t - self.t0_s) / self.dt_s).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let w = R::of(w);
        let fields = [&mut st.h, &mut st.m, &mut st.n];
        for ((field, old), new) in fields.into_iter().zip(&self.old).zip(&self.new) {
            for (q, &k) in self.cells.iter().enumerate() {
                field[k] = old[q] + w * (new[q] - old[q]);
            }
        }
    }
}

/// A stage's input as the flux registers read it: the state with its ghosts and
/// velocities (`view`, over the whole grid), the scheme's constants, and which stage.
pub(crate) struct StageInput<'a, R> {
    pub view: View<'a, R>,
    pub coeffs: &'a Coeffs<R>,
    pub second: bool,
}

impl<R: Real> Engine<R> {
    /// Ghost cells of `b` (or `a`) for time t: the boundaries, then a patch's own ghosts.
    pub(super) fn fill_ghosts(&mut self, use_b: bool, t: f64) {
        let st = if use_b { &mut self.b } else { &mut self.a };
        self.bounds.fill(st, self.layout, t);
        if let Some(g) = &self.ghosts {
            g.apply(st, t);
        }
    }

    /// The input of the first stage (`a` with its velocities) or of the second (`b`).
    pub(super) fn stage_input(&self, second: bool) -> StageInput<'_, R> {
        let (st, vel) = if second {
            (&self.b, &self.vel[1])
        } else {
            (&self.a, &self.vel[0])
        };
        StageInput {
            view: View {
                solid_rows: &self.solid_rows,
                st,
                u: &vel[0],
                v: &vel[1],
                s: &self.mask,
                x0: 0,
                nx: self.layout.nx,
                layout: self.layout,
            },
            coeffs: &self.base,
            second,
        }
    }

    /// Exchanges the thread teams of two engines (a patch borrows the base grid's for its
    /// steps; the scratch of each engine has room for the larger team).
    pub(crate) fn swap_team(&mut self, other: &mut Engine<R>) {
        std::mem::swap(&mut self.team, &mut other.team);
    }

    /// Every edge's ghosts are set from outside: static tiles near them are skipped only
    /// while `ghosts.steady`.
    pub(crate) fn drive_edges(&mut self) {
        self.tiles.set_driven_edges();
    }

    /// Sets the fluid mask of padded cell `k` (a patch's ghost cells); call
    /// [`Engine::refresh_solid_rows`] after the last.
    pub(crate) fn set_mask(&mut self, k: usize, fluid: bool) {
        self.mask[k] = if fluid { R::ONE } else { R::ZERO };
    }

    /// Recomputes which padded rows hold a solid cell (after [`Engine::set_mask`]).
    pub(crate) fn refresh_solid_rows(&mut self) {
        let stride = self.layout.stride;
        self.solid_rows = self
            .mask
            .chunks(stride)
            .map(|row| row.contains(&R::ZERO))
            .collect();
    }

    /// Overwrites interior cell (i, j) of the current state with thickness `h_m`
    /// (compensated) and momenta `m`, `n`, and its velocity; if anything changed, its tile
    /// counts as moving in this step and the wave-speed maxima take it in, so the next step's
    /// skipping and time step stay exact.
    pub(crate) fn set_cell(&mut self, (i, j): (usize, usize), h_m: f64, m: R, n: R) {
        let k = self.layout.idx(i, j);
        let a = &mut self.a;
        let [u, v] = &mut self.vel[0];
        let cell = [&mut a.h, &mut a.h_lo, &mut a.m, &mut a.n, u, v].map(|x| &mut x[k]);
        let mut maxima = [0.0; 3];
        if overwrite(&self.base, cell, (h_m, m, n), &mut maxima) {
            widen(&mut self.interior_maxima, maxima);
            self.tiles.mark_active(i / TILE_W, j / TILE_H);
        }
    }

    /// [`Engine::set_cell`] on every fluid cell (i, j) of `rows` × `cols` (interior
    /// indices) with the values `value(i, j)`, the rows shared among the engine's team
    /// (averaging down a patch: 2.6–2.8 s of the supercritical default's 29 s when done on the
    /// calling thread alone). Each cell is written as `set_cell` writes it and the maxima are
    /// order-free, so the result is the same on any number of threads.
    pub(crate) fn set_cells(
        &mut self,
        rows: Range<usize>,
        cols: Range<usize>,
        value: impl Fn(usize, usize) -> (f64, R, R) + Sync,
    ) {
        let (layout, c, tiles, mask) = (self.layout, &self.base, &self.tiles, &self.mask);
        let [u, v] = &mut self.vel[0];
        let out = SharedOutput::new(&mut self.a, u, v);
        let items = rows.len().div_ceil(SET_CELLS_ROWS);
        let block = |_: usize, item: usize| {
            let mut maxima = [0.0; 3];
            let j0 = rows.start + item * SET_CELLS_ROWS;
            for j in j0..(j0 + SET_CELLS_ROWS).min(rows.end) {
                let start = layout.idx(cols.start, j);
                // SAFETY: each item writes its own rows, within the state's padded arrays.
                let mut row = unsafe { out.cells(start, cols.len()) };
                for (q, i) in cols.clone().enumerate() {
                    if mask[start + q] == R::ZERO {
                        continue;
                    }
                    let cell = row.each_mut().map(|x| &mut x[q]);
                    if overwrite(c, cell, value(i, j), &mut maxima) {
                        tiles.mark_active(i / TILE_W, j / TILE_H);
                    }
                }
            }
            maxima
        };
        let maxima = self.team.fold(items, [0.0; 3], block, max3);
        widen(&mut self.interior_maxima, maxima);
    }

    /// The interior's wave-speed maxima for the next step: the last stage's, widened by
    /// [`Engine::set_cell`] (a refined base grid's reflux and averaging down); `None` after the
    /// state was set from outside. A checkpoint keeps them.
    pub(crate) fn interior_maxima(&self) -> Option<[f64; 3]> {
        self.interior_maxima
    }

    /// After a restore ([`Engine::state_mut`]): the maxima the checkpoint kept. The next step
    /// recomputes the velocities of the whole state and takes the larger of its maxima and
    /// these, which is exactly what the run that went on takes: its widened maxima bound the
    /// state's own from above.
    pub(crate) fn restore_maxima(&mut self, maxima: Option<[f64; 3]>) {
        self.restored_maxima = maxima;
    }

    /// Adds `dv_m3` (m³) to the clamp volume of the budget (a reflux that went negative).
    pub(crate) fn add_clamp(&mut self, dv_m3: f64) {
        self.budget.clamp_m3 += dv_m3;
    }
}

/// Rows of one task of [`Engine::set_cells`] (a patch's 92 base rows make 12).
const SET_CELLS_ROWS: usize = 8;

/// One cell's overwrite by [`Engine::set_cell`]: `cell` is its (h, h_lo, hu, hv, u, v), the
/// new values the thickness `h_m` (split into the compensated pair) and the momenta. If any
/// differs, writes them and the velocity and widens `maxima` by the cell's wave speeds and
/// thickness; returns whether it did.
#[inline(always)]
fn overwrite<R: Real>(
    c: &Coeffs<R>,
    [h, h_lo, hu, hv, u, v]: [&mut R; 6],
    (h_m, m, n): (f64, R, R),
    maxima: &mut [f64; 3],
) -> bool {
    let (hi, lo) = R::split(h_m);
    if *h == hi && *h_lo == lo && *hu == m && *hv == n {
        return false;
    }
    (*h, *h_lo, *hu, *hv) = (hi, lo, m, n);
    (*u, *v) = kernel::cell_velocity(c, hi, m, n);
    let [sx, sy] = kernel::wave_speeds(c, hi, *u, *v);
    for (x, y) in maxima.iter_mut().zip([sx, sy, hi]) {
        *x = x.max(y.f64());
    }
    true
}

/// Widens the interior maxima, where known, by `by`.
fn widen(maxima: &mut Option<[f64; 3]>, by: [f64; 3]) {
    if let Some(mx) = maxima {
        *mx = max3(*mx, by);
    }
}

/// The elementwise larger of two maxima.
fn max3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|k| a[k].max(b[k]))
}
