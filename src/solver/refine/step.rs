//! The subcycled step of a refined grid (Berger & Oliger 1984): one base step, two patch
//! sub-steps of half its length (one of its whole length where the patch's own CFL step
//! allows it), refluxing and averaging down (module notes in `solver/refine.rs`).

use super::patch::{self, Patch};
use super::{CellRect, base_step_allowed_s, sub_steps};
use crate::solver::config::SolverConfig;
use crate::solver::real::Real;
use crate::solver::ssp_rk2::{Engine, land_on_target};
use crate::solver::{MassBudget, SolverError};

/// The refinement patches of a base grid.
pub(crate) struct Refinement<R> {
    pub(super) patches: Vec<Patch<R>>,
}

impl<R: Real> Refinement<R> {
    /// The patches of `cfg.refinement` over the base engine `base` (whose state must be
    /// the initial one), with the base cells under them averaged down from their fine
    /// initial state.
    pub fn new(
        cfg: &SolverConfig,
        base: &mut Engine<R>,
        threads: usize,
    ) -> Result<Self, SolverError> {
        patch::check(cfg)?;
        let patches = cfg
            .refinement
            .iter()
            .map(|r| Patch::new(cfg, *r, base, threads))
            .collect::<Result<Vec<_>, _>>()?;
        for p in &patches {
            p.average_down(base);
        }
        Ok(Refinement { patches })
    }

    /// The patch rectangles.
    pub fn rects(&self) -> impl Iterator<Item = CellRect> + '_ {
        self.patches.iter().map(|p| p.rect)
    }

    /// One step of the refined grid, with dt clipped so as not to pass `t_target`: the base
    /// step of dt and, on every patch, two sub-steps of dt/2, or one of dt where the patch's
    /// own CFL step is at least dt (under the deposit cap, `numerics.deposit_max_time_step_s`,
    /// the step a uniform fine grid would take). Returns dt.
    pub fn step(&mut self, base: &mut Engine<R>, t_target: f64) -> Result<f64, SolverError> {
        let t = base.time_s;
        for p in &mut self.patches {
            p.ghosts_at_start(base, t);
        }
        let mut dt = base.begin_step(t_target)?;
        for p in &mut self.patches {
            p.engine.swap_team(base);
            let fine = p.engine.begin_step(f64::INFINITY);
            p.engine.swap_team(base);
            p.cfl_step_s = fine?;
            dt = dt.min(base_step_allowed_s(p.cfl_step_s));
        }
        let dt = land_on_target(t, t_target, dt);
        let patches = &mut self.patches;
        base.advance(dt, &mut |input| {
            for p in patches.iter_mut() {
                p.register.record_coarse(&input);
            }
        })?;
        for p in &mut self.patches {
            let sub_steps = sub_steps(p.cfl_step_s, dt);
            let sub_dt = dt / sub_steps as f64;
            let constant = p.ghosts_at_end(base, dt);
            p.register.clear_fine(sub_steps);
            p.engine.swap_team(base);
            // The first sub-step's ghosts of `a` were filled by `begin_step` at w = 0.
            let Patch {
                engine,
                register,
                wall_faces,
                mid_forces,
                observed,
                ..
            } = p;
            let mut run = || -> Result<(), SolverError> {
                engine.advance(sub_dt, &mut |input| register.record_fine(&input))?;
                if *observed {
                    let (e, out) = (&*engine, &mut mid_forces.0);
                    wall_faces.forces(e.coeffs(), e.state(), &e.mask, e.layout, out);
                    mid_forces.1 = e.time_s;
                }
                if sub_steps == 1 {
                    return Ok(());
                }
                if let Some(g) = &mut engine.ghosts {
                    g.steady = constant;
                }
                engine.begin_step(t + dt)?;
                engine.advance(sub_dt, &mut |input| register.record_fine(&input))?;
                Ok(())
            };
            let result = run();
            p.engine.swap_team(base);
            result?;
            p.engine.time_s = base.time_s;
        }
        for p in &self.patches {
            p.reflux(base, dt);
            p.average_down(base);
        }
        // The base maxima stay those of its step widened by the reflux and averaging down
        // (`Engine::set_cell`; a checkpoint keeps them, `Engine::restore_maxima`), rather than
        // recomputed over the whole base grid in a serial pass every step.
        Ok(dt)
    }

    /// The composite volume (m³): the base grid outside the patches and the fine cells.
    pub fn volume(&self, base: &Engine<R>) -> f64 {
        let mut v = base.volume();
        for p in &self.patches {
            v += p.volume() - p.base_volume_under(base);
        }
        v
    }

    /// The composite budget: the base grid's boundary fluxes (a patch's own where it covers
    /// the whole grid), both levels' clamps, and the composite volume.
    pub fn budget(&self, base: &Engine<R>) -> MassBudget {
        let mut b = base.budget;
        for p in &self.patches {
            let f = p.engine.budget;
            if p.whole {
                (b.inflow_m3, b.outflow_m3) = (f.inflow_m3, f.outflow_m3);
            }
            b.clamp_m3 += f.clamp_m3;
        }
        b.in_domain_m3 = self.volume(base);
        b
    }

    /// Appends every patch's fine state (thickness with its compensation, hu, hv as f64
    /// little-endian, row by row), then every patch's peak fields
    /// ([`PeakFields::to_bytes`](crate::solver::peaks::PeakFields::to_bytes)), to a checkpoint.
    pub fn save(&self, bytes: &mut Vec<u8>) {
        for e in self.engines() {
            let (l, st) = (e.layout, e.state());
            let fields: [&dyn Fn(usize) -> f64; 3] =
                [&|k| st.thickness(k), &|k| st.m[k].f64(), &|k| st.n[k].f64()];
            for field in fields {
                for j in 0..l.ny {
                    bytes.extend(l.interior_row(j).flat_map(|k| field(k).to_le_bytes()));
                }
            }
        }
        for e in self.engines() {
            bytes.extend(e.peaks().to_bytes());
        }
    }

    /// Bytes [`Refinement::save`] writes: the fine states, and the fine peak fields
    /// (absent from checkpoints made before the patches' peaks were read).
    pub fn saved_len(&self) -> [usize; 2] {
        let cells: usize = self.engines().map(|e| e.layout.nx * e.layout.ny).sum();
        [24 * cells, 40 * cells]
    }

    /// Restores the patches' fine states (and peak fields, where given) from
    /// [`Refinement::save`]'s bytes at time `t_s`.
    pub fn restore(&mut self, bytes: &[u8], t_s: f64) {
        let (states, peaks) = bytes.split_at(self.saved_len()[0].min(bytes.len()));
        let mut values = states
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")));
        let mut peaks = peaks;
        for p in &mut self.patches {
            let l = p.engine.layout;
            let st = p.engine.state_mut();
            let mut next = || values.next().unwrap_or(0.0);
            for j in 0..l.ny {
                for k in l.interior_row(j) {
                    st.set_thickness(k, next());
                }
            }
            for arr in [&mut st.m, &mut st.n] {
                for j in 0..l.ny {
                    for x in &mut arr[l.interior_row(j)] {
                        *x = R::of(next());
                    }
                }
            }
            p.engine.reset_peaks();
            if !peaks.is_empty() {
                let (mine, rest) = peaks.split_at((16 * l.nx * l.ny).min(peaks.len()));
                p.engine.read_peaks(mine);
                peaks = rest;
            }
            p.engine.time_s = t_s;
            p.forget_ghost_history();
        }
    }

    /// The patch engines.
    pub fn engines(&self) -> impl Iterator<Item = &Engine<R>> {
        self.patches.iter().map(|p| &p.engine)
    }

    pub fn engines_mut(&mut self) -> impl Iterator<Item = &mut Engine<R>> {
        self.patches.iter_mut().map(|p| &mut p.engine)
    }
}
