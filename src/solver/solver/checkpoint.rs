//! Checkpoints of a [`Solver`]: the base grid's fields and peak fields, then a refined run's
//! patches (their fine states and peak fields), and the state besides the fields.

use super::Solver;
use crate::solver::real::Real;
use crate::solver::{SolverError, SolverState};

impl<R: Real> Solver<R> {
    /// Checkpoint: metadata, the interior fields h (compensated), hu, hv as little-endian
    /// f64, then the peak fields ([`crate::solver::peaks::PeakFields::to_bytes`]).
    pub fn save(&self) -> (SolverState, Vec<u8>) {
        let layout = self.engine.layout;
        let mut bytes = Vec::with_capacity(layout.nx * layout.ny * 24);
        let a = self.engine.state();
        let fields: [&dyn Fn(usize) -> f64; 3] =
            [&|k| a.thickness(k), &|k| a.m[k].f64(), &|k| a.n[k].f64()];
        for field in fields {
            for j in 0..layout.ny {
                for k in layout.interior_row(j) {
                    bytes.extend_from_slice(&field(k).to_le_bytes());
                }
            }
        }
        bytes.extend_from_slice(&self.peaks().to_bytes());
        // A refined run's patches follow (none on a uniform grid: its checkpoints as before).
        if let Some(r) = &self.refinement {
            r.save(&mut bytes);
        }
        let state = SolverState {
            time_s: self.engine.time_s,
            steps: self.engine.steps,
            budget: self.engine.budget,
            peak_forces: self.readings.peak_forces.clone(),
            base_maxima: self.refinement.as_ref().and(self.engine.interior_maxima()),
            patch_steps: (self.refinement.as_ref()).map(|r| r.engines().map(|e| e.steps).collect()),
        };
        (state, bytes)
    }

    /// Restores a checkpoint made by [`Solver::save`] on the same configuration. A checkpoint
    /// from before the peak fields (state only) restores them as zero.
    pub fn restore(&mut self, state: &SolverState, bytes: &[u8]) -> Result<(), SolverError> {
        let (nx, ny) = (self.config.cells_x, self.config.cells_y);
        let total = bytes.len();
        let fine_len = self.refinement.as_ref().map_or([0; 2], |r| r.saved_len());
        let (bytes, fine) = match &self.refinement {
            Some(_) if fine_len.iter().any(|n| total == nx * ny * 40 + n) => {
                bytes.split_at(nx * ny * 40)
            }
            Some(_) => {
                return Err(SolverError::Config(format!(
                    "checkpoint holds {total} bytes, expected {} (or {}, with the patches' peak fields) for {nx} x {ny} cells and the refinement patches",
                    nx * ny * 40 + fine_len[0],
                    nx * ny * 40 + fine_len[1]
                )));
            }
            None => (bytes, &[][..]),
        };
        let (bytes, peaks) = bytes.split_at(bytes.len().min(nx * ny * 24));
        if bytes.len() != nx * ny * 24 || !(peaks.is_empty() || self.engine.read_peaks(peaks)) {
            return Err(SolverError::Config(format!(
                "checkpoint holds {total} bytes, expected {} (or {}, with peak fields) for {nx} x {ny} cells",
                nx * ny * 24,
                nx * ny * 40
            )));
        }
        let mut values = bytes
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().unwrap()));
        let layout = self.engine.layout;
        let a = self.engine.state_mut();
        let mut next = || values.next().unwrap_or(0.0);
        for j in 0..ny {
            for k in layout.interior_row(j) {
                a.set_thickness(k, next());
            }
        }
        for arr in [&mut a.m, &mut a.n] {
            for j in 0..ny {
                for x in &mut arr[layout.interior_row(j)] {
                    *x = R::of(next());
                }
            }
        }
        self.engine.time_s = state.time_s;
        if let Some(r) = &mut self.refinement {
            r.restore(fine, state.time_s);
            // Older checkpoints: every base step took `RATIO` sub-steps.
            let two = crate::solver::refine::RATIO as u64 * state.steps;
            for (p, e) in r.engines_mut().enumerate() {
                e.steps = (state.patch_steps.as_ref())
                    .and_then(|s| s.get(p).copied())
                    .unwrap_or(two);
            }
        }
        self.engine.steps = state.steps;
        self.engine.restore_maxima(state.base_maxima);
        self.engine.budget = state.budget;
        if state.peak_forces.len() == self.readings.peak_forces.len() {
            self.readings.peak_forces.clone_from(&state.peak_forces);
        }
        Ok(())
    }
}
