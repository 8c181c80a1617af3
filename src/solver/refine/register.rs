//! Flux registers (Berger & Colella 1989): per base face on a patch's edge, the base
//! step's flux through it and the sum of the fine fluxes through its two fine faces over
//! the two sub-steps, each with Heun's stage weights.
//!
//! The fluxes are those the sweeps applied, bit for bit: they are recomputed from each
//! stage's input by the sweep's own face loops (`View::x_faces`, `View::y_faces`; a face's
//! flux depends only on its stencil, not on the chunk that swept it, and a skipped static
//! face's is what a sweep would give). The mass entry is (F₁ + F₂) rounded to the field
//! precision, as the second stage's compensated update sums it (`kernel/update.rs`), so the
//! reflux cancels the base update's flux exactly; the momenta are ½ (F₁ + F₂) in f64.
//!
//! Faces are listed edge by edge: left (x = i0, one per row), right (x = i1), bottom
//! (y = j0, one per column), top (y = j1); fine faces in the same order at twice the count.

use super::{CellRect, RATIO};
use crate::solver::layout::GHOST;
use crate::solver::real::Real;
use crate::solver::ssp_rk2::StageInput;
use crate::solver::sweep::View;

/// One face's fluxes (mass, x-momentum, y-momentum).
type Flux<R> = [R; 3];

pub(super) struct Register<R> {
    /// The patch on the base grid, and on its own fine grid.
    coarse_rect: CellRect,
    fine_rect: CellRect,
    /// Per base face: the base step's [(F₁ + F₂) mass, ½ (F₁ + F₂) hu, ½ (F₁ + F₂) hv].
    pub coarse: Vec<[f64; 3]>,
    /// Per base face: the same, summed over its two fine faces and the two sub-steps (one
    /// sub-step of the whole base step counts twice, `fine_weight`: exact, a power of 2).
    pub fine: Vec<[f64; 3]>,
    fine_weight: f64,
    /// First-stage fluxes of the base faces and of the fine faces.
    first_coarse: Vec<Flux<R>>,
    first_fine: Vec<Flux<R>>,
    /// Second-stage fluxes and the face loops' scratch rows.
    second: Vec<Flux<R>>,
    sx: [Vec<R>; 3],
    row: [Vec<R>; 3],
}

impl<R: Real> Register<R> {
    /// The register of patch `rect` (none for a patch covering the whole grid).
    pub fn new(rect: CellRect, whole: bool) -> Self {
        let (pw, ph) = rect.size();
        let fine_rect = CellRect {
            i0: 0,
            j0: 0,
            i1: 2 * pw,
            j1: 2 * ph,
        };
        let faces = if whole { 0 } else { 2 * (pw + ph) };
        let zeros = |n: usize| vec![[R::ZERO; 3]; n];
        let row = || vec![R::ZERO; 2 * pw.max(ph) + 2];
        Register {
            coarse_rect: rect,
            fine_rect,
            coarse: vec![[0.0; 3]; faces],
            fine: vec![[0.0; 3]; faces],
            fine_weight: 1.0,
            first_coarse: zeros(faces),
            first_fine: zeros(2 * faces),
            second: zeros(2 * faces),
            sx: [row(), row(), row()],
            row: [row(), row(), row()],
        }
    }

    /// Base faces on the patch's edge.
    pub fn faces(&self) -> usize {
        self.coarse.len()
    }

    /// The base face of fine face `q`.
    fn coarse_face(&self, q: usize) -> usize {
        let (pw, ph) = self.coarse_rect.size();
        let edges = [2 * ph, 2 * ph, 2 * pw, 2 * pw];
        let (mut start, mut coarse_start) = (0, 0);
        for n in edges {
            if q < start + n {
                return coarse_start + (q - start) / 2;
            }
            start += n;
            coarse_start += n / 2;
        }
        unreachable!("fine face {q} beyond the patch edge")
    }

    /// Records a base stage's fluxes (`StageInput` of the base engine's step).
    pub fn record_coarse(&mut self, input: &StageInput<'_, R>) {
        if self.faces() == 0 {
            return;
        }
        let rect = self.coarse_rect;
        if !input.second {
            let mut out = std::mem::take(&mut self.first_coarse);
            self.edge_fluxes(input, rect, &mut out);
            self.first_coarse = out;
            return;
        }
        let mut out = std::mem::take(&mut self.second);
        self.edge_fluxes(input, rect, &mut out);
        for (q, (f1, f2)) in self.first_coarse.iter().zip(&out).enumerate() {
            self.coarse[q] = heun(f1, f2);
        }
        self.second = out;
    }

    /// Starts the fine sums of a base step of `sub_steps` (1 or 2) patch sub-steps.
    pub fn clear_fine(&mut self, sub_steps: usize) {
        self.fine.fill([0.0; 3]);
        self.fine_weight = (RATIO / sub_steps) as f64;
    }

    /// Adds a fine stage's fluxes (`StageInput` of the patch engine's sub-step).
    pub fn record_fine(&mut self, input: &StageInput<'_, R>) {
        if self.faces() == 0 {
            return;
        }
        let rect = self.fine_rect;
        if !input.second {
            let mut out = std::mem::take(&mut self.first_fine);
            self.edge_fluxes(input, rect, &mut out);
            self.first_fine = out;
            return;
        }
        let mut out = std::mem::take(&mut self.second);
        self.edge_fluxes(input, rect, &mut out);
        // The two fine faces of a base face (consecutive: every edge has an even count) are
        // summed with each other before the sub-step's sum is added, so that a mirror,
        // which swaps them, rounds alike (`tests/solver/symmetry.rs`).
        let pairs = self.first_fine.chunks_exact(2).zip(out.chunks_exact(2));
        for (q, (f1, f2)) in pairs.enumerate() {
            let (a, b) = (heun(&f1[0], &f2[0]), heun(&f1[1], &f2[1]));
            let (cq, weight) = (self.coarse_face(2 * q), self.fine_weight);
            for (k, acc) in self.fine[cq].iter_mut().enumerate() {
                *acc += weight * (a[k] + b[k]);
            }
        }
        self.second = out;
    }

    /// The fluxes through the faces around `rect` (cells of the input's grid), in register
    /// order, as [mass, hu, hv].
    fn edge_fluxes(&mut self, input: &StageInput<'_, R>, rect: CellRect, out: &mut [Flux<R>]) {
        let (c, v) = (input.coeffs, input.view);
        let nx = v.layout.nx;
        let mut q = 0;
        for col in [rect.i0, rect.i1] {
            // The face between columns col − 1 and col: face 0 of a one-column view at col,
            // or face 1 of one at col − 1 on the grid's last face.
            let (x0, f) = if col < nx { (col, 0) } else { (col - 1, 1) };
            let view = View { x0, nx: 1, ..v };
            for j in rect.j0..rect.j1 {
                let [a, b, d] = &mut self.row;
                view.x_faces(c, j, &mut self.sx, [&mut a[..2], &mut b[..2], &mut d[..2]]);
                out[q] = [a[f], b[f], d[f]];
                q += 1;
            }
        }
        let w = rect.i1 - rect.i0;
        for row in [rect.j0, rect.j1] {
            let view = View {
                x0: rect.i0,
                nx: w,
                ..v
            };
            let [a, b, d] = &mut self.row;
            view.y_faces(c, row + GHOST, [&mut a[..w], &mut b[..w], &mut d[..w]]);
            for i in 0..w {
                // y-faces: normal momentum hv, tangential hu.
                out[q] = [a[i], d[i], b[i]];
                q += 1;
            }
        }
    }
}

/// A face's step flux from its two stages' fluxes: the mass as the compensated update sums
/// it, the momenta with Heun's weights ½.
fn heun<R: Real>(f1: &Flux<R>, f2: &Flux<R>) -> [f64; 3] {
    [
        (f2[0] + f1[0]).f64(),
        0.5 * (f1[1].f64() + f2[1].f64()),
        0.5 * (f1[2].f64() + f2[2].f64()),
    ]
}
