//! One Euler stage of the SSP-RK2 step as a parallel sweep over this step's row chunks
//! (`sweep.rs`), with the peak fields taken in the second stage of every other step.

use std::sync::PoisonError;

use super::Engine;
use crate::solver::SolverError;
use crate::solver::kernel::Coeffs;
use crate::solver::peaks::SharedPeaks;
use crate::solver::real::Real;
use crate::solver::sweep::{SharedOutput, StageSums, View};

impl<R: Real> Engine<R> {
    /// One Euler stage: from `a` into `b` (stage 1) or from `b` into `a`, averaged (stage 2),
    /// with the new state's velocities, over this step's chunks; the second stage of every
    /// other step also takes the peak fields' maxima with the old and the new state, those of
    /// the step's start and end times `[t, t + dt]` (s).
    pub(super) fn stage<const SECOND_STAGE: bool>(
        &mut self,
        c: &Coeffs<R>,
        [t_start_s, t_end_s]: [f64; 2],
    ) -> Result<StageSums, SolverError> {
        let (input, output) = if SECOND_STAGE {
            (&self.b, &mut self.a)
        } else {
            (&self.a, &mut self.b)
        };
        let [vel_a, vel_b] = &mut self.vel;
        let (vel_in, vel_out) = if SECOND_STAGE {
            (&*vel_b, vel_a)
        } else {
            (&*vel_a, vel_b)
        };
        let whole = View {
            solid_rows: &self.solid_rows,
            st: input,
            u: &vel_in[0],
            v: &vel_in[1],
            s: &self.mask,
            x0: 0,
            nx: self.layout.nx,
            layout: self.layout,
        };
        let [out_u, out_v] = vel_out;
        // Every other step counts both its old and its new state (`peaks.rs`).
        let (track, pending) = (SECOND_STAGE && self.track_peaks, self.peaks_pending);
        let times = [pending.then_some(t_start_s), pending.then_some(t_end_s)];
        let peaks = track.then(|| SharedPeaks::new(&mut self.peaks, times, self.peak_speed_h_min));
        if track {
            self.peaks_pending = !pending;
        }
        let out = SharedOutput::new(output, out_u, out_v).with_peaks(peaks);
        let chunks = self.tiles.chunks();
        if !SECOND_STAGE && self.mass_fluxes.len() < chunks.len() {
            self.mass_fluxes.resize_with(chunks.len(), Default::default);
        }
        let (tiles, scratch, level) = (&self.tiles, &self.scratch, self.level);
        let mass_fluxes = &self.mass_fluxes;
        let run = |member: usize, k: usize| {
            let chunk = &chunks[k];
            let view = View {
                x0: chunk.i0,
                nx: chunk.i1 - chunk.i0,
                ..whole
            };
            let mut scr = scratch[member]
                .lock()
                .unwrap_or_else(PoisonError::into_inner);
            let mut mass = mass_fluxes[k]
                .lock()
                .unwrap_or_else(PoisonError::into_inner);
            // SAFETY: the chunks of a plan are disjoint rectangles of cells (`Chunks`), each
            // swept once; `level` passed `CpuLevel::check` (`set_cpu_level`, `best`).
            unsafe {
                view.chunk_at::<SECOND_STAGE>(
                    level, c, &mut scr, chunk.j0, chunk.rows, &mut mass, &out, tiles,
                )
            }
        };
        let sums = self
            .team
            .fold(chunks.len(), StageSums::default(), run, |a, b| a + b);
        self.checked(sums)
    }

    /// The stage's sums, or the error if the new state is not finite.
    fn checked(&self, sums: StageSums) -> Result<StageSums, SolverError> {
        if (sums.clamp + sums.checksum).is_finite() {
            Ok(sums)
        } else {
            Err(self.non_finite())
        }
    }
}
