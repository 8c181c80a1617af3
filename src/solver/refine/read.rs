//! Reading a refined run on its finest level: each obstacle's force and run-up on the patch
//! that holds it (its fine wall faces and fine peak fields), and the fields and peak fields
//! composed on the uniform finest grid (the patches' fine cells; each base cell elsewhere
//! copied into its four fine cells).

use super::step::Refinement;
use super::{CellRect, RATIO};
use crate::solver::Fields;
use crate::solver::geometry::{Grid, Obstacle};
use crate::solver::loads::RunUp;
use crate::solver::peaks::PeakFields;
use crate::solver::real::Real;
use crate::solver::ssp_rk2::Engine;

/// Base cells an obstacle keeps from a partial patch's edge for the patch to hold it: the
/// wall-face stencil reads two fine cells (one base cell) either side of a face, and one
/// more keeps it off the interpolated ghost cells.
const HOLD_CELLS: f64 = 2.0;

impl<R: Real> Refinement<R> {
    /// The patch that holds `obstacle` on the base grid `grid` (every wall face of it and
    /// their stencils inside the patch, or the patch covers the whole grid); `None`: it is
    /// read on the base grid.
    pub fn holder(&self, obstacle: &Obstacle, grid: &Grid) -> Option<usize> {
        let (x0, x1, y0, y1) = obstacle.bounds();
        let (mx, my) = (HOLD_CELLS * grid.dx, HOLD_CELLS * grid.dy);
        let y_of = |j: usize| -0.5 * grid.width_m + j as f64 * grid.dy;
        self.patches.iter().position(|p| {
            let r = p.rect;
            p.whole
                || (r.i0 as f64 * grid.dx <= x0 - mx
                    && x1 + mx <= r.i1 as f64 * grid.dx
                    && y_of(r.j0) <= y0 - my
                    && y1 + my <= y_of(r.j1))
        })
    }

    /// The force per unit bulk density on each obstacle ([x, y], m⁴/s²) from the fine wall
    /// faces of patch `p` (meaningful for the obstacles it holds).
    pub fn forces(&self, p: usize, out: &mut [[f64; 2]]) {
        let e = &self.patches[p].engine;
        self.patches[p]
            .wall_faces
            .forces(e.coeffs(), e.state(), &e.mask, e.layout, out);
    }

    /// Keeps the forces after the first sub-step of every base step on patch `p`, for the
    /// peak forces of the obstacles it holds ([`Refinement::mid_step_forces`]).
    pub fn observe_mid_step(&mut self, p: usize) {
        self.patches[p].observed = true;
    }

    /// The forces per unit bulk density on patch `p` after the first sub-step of the last
    /// base step, and that time (s): a state the fine grid passes through between two base
    /// steps, which counts in the peak force as a uniform fine run's step would.
    pub fn mid_step_forces(&self, p: usize) -> (&[[f64; 2]], f64) {
        let (f, t) = &self.patches[p].mid_forces;
        (f, *t)
    }

    /// The run-up of obstacle `o` on patch `p`, with `grain_m` as [`WallFaces::run_up`]
    /// (`crate::solver::loads::WallFaces`); positions on the whole domain.
    pub fn run_up(&self, p: usize, o: usize, grain_m: f64) -> Option<RunUp> {
        let patch = &self.patches[p];
        let fine = patch.fine;
        let (fi0, fj0) = (2 * patch.rect.i0, 2 * patch.rect.j0);
        let at = |i: usize, j: usize| [fine.x_center(fi0 + i), fine.y_center(fj0 + j)];
        let peaks = patch.engine.peaks();
        patch
            .wall_faces
            .run_up(o, patch.engine.layout, &peaks, grain_m, at)
    }

    /// Turns the peak fields of every patch on or off (as the base grid's).
    pub fn set_track_peaks(&mut self, on: bool) {
        for p in &mut self.patches {
            p.engine.track_peaks = on;
        }
    }

    /// Forgets every patch's peak fields (they count from the current state on).
    pub fn reset_peaks(&mut self) {
        for p in &mut self.patches {
            p.engine.reset_peaks();
        }
    }

    /// The peak fields on the finest grid, from the base grid's `base`.
    pub fn finest_peaks(&self, base: &PeakFields) -> PeakFields {
        let fine: Vec<_> = self.patches.iter().map(|p| p.engine.peaks()).collect();
        let pick = |f: fn(&PeakFields) -> &Vec<f32>| {
            let patches: Vec<&[f32]> = fine.iter().map(|p| &f(p)[..]).collect();
            self.compose(base.cells_x, base.cells_y, f(base), &patches)
        };
        PeakFields {
            cells_x: 2 * base.cells_x,
            cells_y: 2 * base.cells_y,
            h: pick(|p| &p.h),
            h_time: pick(|p| &p.h_time),
            speed_sq: pick(|p| &p.speed_sq),
            speed_time: pick(|p| &p.speed_time),
        }
    }

    /// The fields on the finest grid, from the base grid's `base`, the patches' desingularised
    /// with h_ε = `eps_m`.
    pub fn finest_fields(&self, base: &Fields, eps_m: f64) -> Fields {
        let fine: Vec<Fields> = self.engines().map(|e| fields_of(e, eps_m)).collect();
        let (nx, ny) = (base.cells_x, base.cells_y);
        let pick = |f: fn(&Fields) -> &Vec<f32>| {
            let patches: Vec<&[f32]> = fine.iter().map(|p| &f(p)[..]).collect();
            self.compose(nx, ny, f(base), &patches)
        };
        let solid: Vec<&[bool]> = fine.iter().map(|p| &p.solid[..]).collect();
        Fields {
            cells_x: 2 * nx,
            cells_y: 2 * ny,
            h: pick(|f| &f.h),
            u: pick(|f| &f.u),
            v: pick(|f| &f.v),
            static_mask: pick(|f| &f.static_mask),
            solid: self.compose(nx, ny, &base.solid, &solid),
        }
    }

    /// The fields of patch `p` on its fine cells, as [`Refinement::finest_fields`].
    pub fn patch_fields(&self, p: usize, eps_m: f64) -> Option<Fields> {
        Some(fields_of(&self.patches.get(p)?.engine, eps_m))
    }

    /// The peak fields of patch `p` on its fine cells (row-major over them).
    pub fn patch_peaks(&self, p: usize) -> Option<PeakFields> {
        Some(self.patches.get(p)?.engine.peaks().into_owned())
    }

    /// One array on the finest grid: [`compose_finest`] with this run's patches.
    fn compose<T: Copy>(&self, nx: usize, ny: usize, base: &[T], patches: &[&[T]]) -> Vec<T> {
        let rects: Vec<CellRect> = self.rects().collect();
        compose_finest(nx, ny, base, &rects, patches)
    }
}

/// One array on the uniform finest grid (row-major, [`RATIO`] nx × [`RATIO`] ny): patch
/// `p`'s cells from `patches[p]` (row-major over its fine cells), elsewhere the value of the
/// base cell of `base` (row-major nx × ny) that holds the fine cell, copied into its
/// [`RATIO`]² fine cells. The one composition of the finest grid: the diagnostics read it
/// here, and the downloads compose the stored base and patch fields with it on read.
pub fn compose_finest<T: Copy>(
    nx: usize,
    ny: usize,
    base: &[T],
    rects: &[CellRect],
    patches: &[&[T]],
) -> Vec<T> {
    let mut out = Vec::with_capacity(RATIO * RATIO * nx * ny);
    for fj in 0..RATIO * ny {
        for fi in 0..RATIO * nx {
            let (i, j) = (fi / RATIO, fj / RATIO);
            out.push(match rects.iter().position(|r| r.contains(i, j)) {
                Some(p) => {
                    let r = rects[p];
                    let row = fj - RATIO * r.j0;
                    patches[p][row * RATIO * r.size().0 + fi - RATIO * r.i0]
                }
                None => base[j * nx + i],
            });
        }
    }
    out
}

/// The fields of a patch engine (f32, row-major over its fine cells), desingularised with
/// h_ε = `eps_m` as [`crate::solver::Solver::fields`].
fn fields_of<R: Real>(e: &Engine<R>, eps_m: f64) -> Fields {
    let l = e.layout;
    let st = e.state();
    let mut f = Fields {
        cells_x: l.nx,
        cells_y: l.ny,
        h: Vec::with_capacity(l.nx * l.ny),
        u: Vec::with_capacity(l.nx * l.ny),
        v: Vec::with_capacity(l.nx * l.ny),
        static_mask: Vec::with_capacity(l.nx * l.ny),
        solid: Vec::with_capacity(l.nx * l.ny),
    };
    for j in 0..l.ny {
        for k in l.interior_row(j) {
            let (h, m, n) = (st.h[k].f64(), st.m[k].f64(), st.n[k].f64());
            let w = crate::solver::kernel::inv_thickness(h, eps_m * eps_m);
            let solid = e.mask[k] == R::ZERO;
            f.h.push(h as f32);
            f.u.push((m * w) as f32);
            f.v.push((n * w) as f32);
            let at_rest = !solid && m == 0.0 && n == 0.0;
            f.static_mask.push(if at_rest { 1.0 } else { 0.0 });
            f.solid.push(solid);
        }
    }
    f
}
