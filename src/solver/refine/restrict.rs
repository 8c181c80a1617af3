//! After a patch's sub-steps: refluxing (Berger & Colella 1989) of the base cells outside
//! its edge, and averaging down of the base cells under it.
//!
//! Refluxing: the base cell beside an edge face was updated with the base flux F_c; its
//! update is corrected to the fine fluxes' sum ⟨F_f⟩ (two fine faces, two sub-steps, each a
//! quarter in base units): thickness by ± ½ dt/Δ (S_c − ¼ Σ S_f) in f64 on the compensated
//! thickness (S = F₁ + F₂ as the update sums it), momenta by ± dt/Δ (M_c − ¼ Σ M_f), the
//! sign positive where the face is the cell's upper one. The fine cells' updates used exactly the fine
//! fluxes, so volume telescopes across the levels to f64 round-off. A base cell that the step
//! left at rest takes the momentum correction as an impulse through the friction projection
//! (numerics notes §2.3): it stays at rest unless the impulse beats static friction, so a
//! static layer across an edge stays exactly static.
//!
//! Averaging down: each fluid base cell under the patch takes the mean of its four fine
//! cells, summed pairwise in f64 ((a + b) + (c + d), exact for four equal values).

use super::patch::Patch;
use crate::solver::kernel::Coeffs;
use crate::solver::real::Real;
use crate::solver::ssp_rk2::Engine;

impl<R: Real> Patch<R> {
    /// Corrects the base cells outside the patch's edge faces after a base step of `dt_s`.
    pub fn reflux(&self, base: &mut Engine<R>, dt_s: f64) {
        let reg = &self.register;
        if reg.faces() == 0 {
            return;
        }
        let r = self.rect;
        let (pw, ph) = r.size();
        let (layout, grid) = (base.layout, base.grid);
        let c = *base.coeffs();
        let area = grid.dx * grid.dy;
        let mut q = 0;
        // (outside cell, sign, dt/Δ) of face q, edge by edge as the register lists them.
        let mut faces = Vec::with_capacity(reg.faces());
        for j in r.j0..r.j1 {
            faces.push(((r.i0 - 1, j), 1.0, dt_s / grid.dx));
        }
        for j in r.j0..r.j1 {
            faces.push(((r.i1, j), -1.0, dt_s / grid.dx));
        }
        for i in r.i0..r.i1 {
            faces.push(((i, r.j0 - 1), 1.0, dt_s / grid.dy));
        }
        for i in r.i0..r.i1 {
            faces.push(((i, r.j1), -1.0, dt_s / grid.dy));
        }
        debug_assert_eq!(faces.len(), 2 * (pw + ph));
        for ((i, j), sign, lambda) in faces {
            let k = layout.idx(i, j);
            let [sc, mc, nc] = reg.coarse[q];
            let [sf, mf, nf] = reg.fine[q];
            q += 1;
            if base.mask[k] == R::ZERO {
                continue;
            }
            let st = base.state();
            let (m0, n0) = (st.m[k], st.n[k]);
            let mut h = st.thickness(k) + sign * (0.5 * lambda) * (sc - 0.25 * sf);
            if h < 0.0 {
                base.add_clamp(-h * area);
                h = 0.0;
            }
            let dm = sign * lambda * (mc - 0.25 * mf);
            let dn = sign * lambda * (nc - 0.25 * nf);
            let keep = if m0 == R::ZERO && n0 == R::ZERO {
                static_keep(&c, dt_s, h, dm, dn)
            } else {
                1.0
            };
            let keep = if h >= c.h_dry.f64() { keep } else { 0.0 };
            let (m, n) = (m0.f64() + dm, n0.f64() + dn);
            base.set_cell((i, j), h, R::of(keep * m), R::of(keep * n));
        }
    }

    /// Sets the fluid base cells under the patch to the mean of their fine cells (on the
    /// base engine's team, [`Engine::set_cells`]).
    pub fn average_down(&self, base: &mut Engine<R>) {
        let r = self.rect;
        let (fl, fine) = (self.engine.layout, self.engine.state());
        base.set_cells(r.j0..r.j1, r.i0..r.i1, |i, j| {
            let (fi, fj) = (i - r.i0, j - r.j0);
            let (k0, k1) = (fl.idx(2 * fi, 2 * fj), fl.idx(2 * fi, 2 * fj + 1));
            let h = mean_of_four(k0, k1, |k| fine.thickness(k));
            let m = mean_of_four(k0, k1, |k| fine.m[k].f64());
            let n = mean_of_four(k0, k1, |k| fine.n[k].f64());
            (h, R::of(m), R::of(n))
        });
    }

    /// Volume (m³) the base grid holds under the patch (what the fine cells replace in the
    /// composite volume).
    pub fn base_volume_under(&self, base: &Engine<R>) -> f64 {
        let r = self.rect;
        let st = base.state();
        let mut v = 0.0;
        for j in r.j0..r.j1 {
            for i in r.i0..r.i1 {
                v += st.thickness(base.layout.idx(i, j));
            }
        }
        v * base.grid.dx * base.grid.dy
    }
}

/// The mean of `f` over the fine cells `k0`, `k0 + 1` (one row) and `k1`, `k1 + 1` (the row
/// above), summed pairwise.
#[inline(always)]
fn mean_of_four(k0: usize, k1: usize, f: impl Fn(usize) -> f64) -> f64 {
    ((f(k0) + f(k0 + 1)) + (f(k1) + f(k1 + 1))) * 0.25
}

/// The part of an impulse (dm, dn) (m²/s) on a cell at rest of thickness `h_m` that static
/// friction lets through in `dt_s`: the soft threshold of the stage update with μ_S,max.
fn static_keep<R: Real>(c: &Coeffs<R>, dt_s: f64, h_m: f64, dm: f64, dn: f64) -> f64 {
    let norm = (dm * dm + dn * dn).sqrt();
    if norm == 0.0 {
        return 0.0;
    }
    let h = R::of(h_m);
    let (mu_static, _) = c.friction.thresholds::<false>(h, R::ZERO, h);
    let tau = c.g_normal.f64() * c.friction_scale.f64() * dt_s * h_m * mu_static.f64();
    (1.0 - tau / norm).max(0.0)
}
