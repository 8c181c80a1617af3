//! The ghost cells of a stage's input: boundary fill and desingularised velocities (the
//! interior's come from the stage sweep), with the wave-speed maxima the time step needs.

use super::Engine;
use crate::solver::SolverError;
use crate::solver::kernel;
use crate::solver::layout::GHOST;
use crate::solver::real::Real;

impl<R: Real> Engine<R> {
    /// Velocities of state `b` (or `a`) and, with `MAXIMA`, the wave-speed maxima
    /// [max |u| + c, max |v| + c, max h, checksum], over every padded cell (`ghosts_only =
    /// false`: only when the state was set from outside) or only the ghost cells (the
    /// interior came from the stage sweep).
    pub(super) fn velocities<const MAXIMA: bool>(
        &mut self,
        use_b: bool,
        ghosts_only: bool,
    ) -> [R; 4] {
        let layout = self.layout;
        let st = if use_b { &self.b } else { &self.a };
        let c = self.base;
        let [vel_u, vel_v] = &mut self.vel[usize::from(use_b)];
        let [speed_x, speed_y] = &mut self.speed;
        let combine =
            |a: [R; 4], b: [R; 4]| [a[0].max(b[0]), a[1].max(b[1]), a[2].max(b[2]), a[3] + b[3]];
        let mut span = |r: std::ops::Range<usize>| {
            kernel::velocities::<R, MAXIMA>(
                &c,
                &st.h[r.clone()],
                &st.m[r.clone()],
                &st.n[r.clone()],
                &mut vel_u[r.clone()],
                &mut vel_v[r.clone()],
                &mut speed_x[r.clone()],
                &mut speed_y[r],
            )
        };
        if !ghosts_only {
            return span(0..st.h.len());
        }
        let rows = layout.ghost_rows().map(|r| layout.padded_row(r));
        let mut acc = rows.fold([R::ZERO; 4], |acc, r| combine(acc, span(r)));
        // The side ghosts, cell by cell: a vector call per two-cell span cost more than the
        // work (2 % of a step at 1200 × 360, serial between the parallel sweeps).
        let (nx, stride) = (layout.nx, layout.stride);
        for r in layout.interior_rows() {
            let b = layout.row_start(r);
            for k in (b..b + GHOST).chain(b + GHOST + nx..b + stride) {
                let (h, m, n) = (st.h[k], st.m[k], st.n[k]);
                let (u, v) = kernel::cell_velocity(&c, h, m, n);
                (vel_u[k], vel_v[k]) = (u, v);
                let [sx, sy, h_max] = if MAXIMA {
                    let [sx, sy] = kernel::wave_speeds(&c, h, u, v);
                    [sx, sy, h]
                } else {
                    [R::ZERO; 3]
                };
                acc = combine(acc, [sx, sy, h_max, h + u + v]);
            }
        }
        acc
    }

    /// Ghost cells of `a` at time t and their velocities; returns the wave-speed maxima of
    /// `a` (ghosts and interior), recomputing everything when `a` was set from outside.
    pub(super) fn prepare(&mut self, t: f64) -> Result<[f64; 3], SolverError> {
        self.fill_ghosts(false, t);
        let interior = self.interior_maxima;
        let m = self.velocities::<true>(false, interior.is_some());
        if !m[3].is_finite() {
            return Err(self.non_finite());
        }
        let m = [m[0].f64(), m[1].f64(), m[2].f64()];
        // Restored maxima are taken only where the whole state was just recomputed.
        let restored = self.restored_maxima.take();
        Ok(match interior.or(restored) {
            Some(i) => [0, 1, 2].map(|k| m[k].max(i[k])),
            None => m,
        })
    }
}
