//! Block-structured refinement (Berger & Oliger 1984; Berger & Colella 1989; as in
//! AMRClaw/GeoClaw): level 0 is the base grid, level 1 a set of static rectangular patches
//! of base cells refined by 2 in both directions, each its own engine (`ssp_rk2.rs`: the
//! same sweep, kernels, static-tile skipping and CPU-level clones) with ghost cells set from
//! the base grid. One base step of dt is
//!
//! 1. the ghost values of every patch at the step's start, from the base state
//!    (`interp.rs`: limited minmod slopes, exact for a uniform layer);
//! 2. dt = min(base CFL step, 2 × every patch's CFL step), so that the CFL number is the
//!    same on both levels;
//! 3. the base step, whose flux registers (`register.rs`) keep the base fluxes through each
//!    patch's edge faces (Heun's weights: ½ (F₁ + F₂));
//! 4. the ghost values at the step's end; two SSP-RK2 steps of dt/2 on each patch, with its
//!    ghosts linear in time between them (exactly the old values where the base state did
//!    not change), the registers summing the fine fluxes through the patch's edge; or one
//!    step of dt where the patch's own CFL step is at least dt (a capped step, as under the
//!    deposit cap: the step a uniform fine grid takes there, at half the fine updates);
//! 5. refluxing (`restrict.rs`): each base cell outside a patch edge has its base fluxes
//!    replaced by the fine ones' sum, mass in f64 on the compensated thickness, so that
//!    volume telescopes across the levels to f64 round-off; then the base cells under a
//!    patch take the average of their four fine cells (averaging down).
//!
//! A patch lies at least [`MARGIN`] base cells inside the domain (its ghost cells and their
//! slopes read base interior cells only), or covers the whole base grid (then its ghosts are
//! the domain's boundaries). Obstacles are rasterised on every level; the patch set comes in
//! through `SolverConfig::refinement` (built by the planning layer, `patches_around`).

mod interp;
mod patch;
mod plan;
mod read;
mod register;
mod restrict;
mod step;

pub use plan::{RefinementSettings, TheoryLengths, patches_around};
pub use read::compose_finest;
pub(crate) use step::Refinement;

use serde::{Deserialize, Serialize};

/// The refinement ratio: a patch's fine cells per base cell along x and along y, and its
/// sub-steps per CFL-limited base step (`step.rs`).
pub const RATIO: usize = 2;

/// The longest base step a patch whose own CFL step is `patch_step_s` allows (s): `RATIO`
/// sub-steps of its own step (Berger & Oliger subcycling).
pub fn base_step_allowed_s(patch_step_s: f64) -> f64 {
    RATIO as f64 * patch_step_s
}

/// A patch's sub-steps in a base step of `dt_s`: one of the whole step where its own CFL step
/// `patch_step_s` allows it (a cap that binds on both levels, as the deposit cap), else
/// `RATIO`.
pub fn sub_steps(patch_step_s: f64, dt_s: f64) -> usize {
    if patch_step_s >= dt_s { 1 } else { RATIO }
}

/// Base cells a partial patch keeps from every domain edge: one for its ghost cells, one for
/// their slopes, one of buffer (proper nesting).
pub const MARGIN: usize = 3;

/// Cell updates of one base step on a grid of `base_cells` refined by `patches`, each
/// taking `sub_steps` (1 or 2) sub-steps: the base cells and each patch's fine updates (what
/// a run's cost and throughput count).
pub fn cell_updates_per_step(base_cells: usize, patches: &[CellRect], sub_steps: usize) -> usize {
    base_cells
        + patches
            .iter()
            .map(|p| p.fine_updates_per_base_step(sub_steps))
            .sum::<usize>()
}

/// A refinement patch: the base cells `i0 .. i1` × `j0 .. j1` (columns along x, rows along
/// y), refined by 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct CellRect {
    pub i0: usize,
    pub j0: usize,
    pub i1: usize,
    pub j1: usize,
}

impl CellRect {
    /// Columns and rows.
    pub fn size(&self) -> (usize, usize) {
        (self.i1 - self.i0, self.j1 - self.j0)
    }

    /// Does it hold base cell (i, j)?
    pub fn contains(&self, i: usize, j: usize) -> bool {
        (self.i0..self.i1).contains(&i) && (self.j0..self.j1).contains(&j)
    }

    /// Cell updates of one base step on this patch: its 2 × 2 fine cells per base cell, each
    /// updated in every one of `sub_steps` sub-steps (two of dt/2 where CFL-limited, one of
    /// dt where a cap binds on both levels).
    pub fn fine_updates_per_base_step(&self, sub_steps: usize) -> usize {
        let (nx, ny) = self.size();
        RATIO * RATIO * sub_steps * nx * ny
    }

    /// Are the two at least `gap` cells apart (in x or in y)?
    pub fn apart(&self, o: &CellRect, gap: usize) -> bool {
        self.i1 + gap <= o.i0
            || o.i1 + gap <= self.i0
            || self.j1 + gap <= o.j0
            || o.j1 + gap <= self.j0
    }
}

#[cfg(test)]
mod tests;
