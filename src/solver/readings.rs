//! The loads a run reports, read on the finest level that holds each obstacle: the force
//! after every step and its peak (`loads.rs`), and the run-up from the peak fields, on the
//! base grid's wall faces or on those of the refinement patch that holds the obstacle
//! (`refine/read.rs`).

use super::config::SolverConfig;
use super::geometry::Grid;
use super::loads::{ObstacleForce, PeakForce, RunUp, WallFaces};
use super::real::Real;
use super::refine::Refinement;
use super::ssp_rk2::Engine;

/// Per obstacle: where it is read, its force after the last step and the largest so far.
pub(super) struct Readings {
    /// The base grid's obstacle faces.
    wall_faces: WallFaces,
    /// Per obstacle: the refinement patch that holds it (`None`: the base grid).
    holders: Vec<Option<usize>>,
    pub forces: Vec<ObstacleForce>,
    pub peak_forces: Vec<PeakForce>,
    /// Forces per unit bulk density of the base grid and of one patch (scratch).
    scratch: [Vec<[f64; 2]>; 2],
}

impl Readings {
    /// The readings of `config`'s obstacles (labelled `labels` on the base grid of `base`),
    /// each on the patch of `refinement` that holds it, if one does (that patch then keeps
    /// its forces between its sub-steps, for the peak force).
    pub fn new<R: Real>(
        config: &SolverConfig,
        labels: &[u32],
        base: &Engine<R>,
        refinement: Option<&mut Refinement<R>>,
    ) -> Self {
        let n = config.obstacles.len();
        let grid = base.grid;
        let mut holders = vec![None; n];
        if let Some(r) = refinement {
            for (h, o) in holders.iter_mut().zip(&config.obstacles) {
                *h = r.holder(o, &grid);
                if let Some(p) = *h {
                    r.observe_mid_step(p);
                }
            }
        }
        Readings {
            wall_faces: WallFaces::new(labels, base.layout, grid.dx, grid.dy),
            holders,
            forces: vec![ObstacleForce::default(); n],
            peak_forces: vec![PeakForce::default(); n],
            scratch: [vec![[0.0; 2]; n], vec![[0.0; 2]; n]],
        }
    }

    /// The forces after a step (bulk density `rho_kg_m3`), each on its obstacle's level, and
    /// the peaks so far: on a patch, of the state after its first sub-step too.
    pub fn observe<R: Real>(
        &mut self,
        base: &Engine<R>,
        refinement: Option<&Refinement<R>>,
        rho_kg_m3: f64,
    ) {
        let [out, fine] = &mut self.scratch;
        if self.holders.contains(&None) {
            let c = base.coeffs();
            self.wall_faces
                .forces(c, base.state(), &base.mask, base.layout, out);
        }
        if let Some(r) = refinement {
            for p in 0..r.engines().count() {
                if !self.holders.contains(&Some(p)) {
                    continue;
                }
                let (mid, t_mid) = r.mid_step_forces(p);
                r.forces(p, fine);
                for (o, h) in self.holders.iter().enumerate() {
                    if *h == Some(p) {
                        let force = of(rho_kg_m3, mid[o]);
                        take_peak(&mut self.peak_forces[o], force, t_mid);
                        out[o] = fine[o];
                    }
                }
            }
        }
        let t = base.time_s;
        let observed = self.forces.iter_mut().zip(&mut self.peak_forces);
        for ((force, peak), f) in observed.zip(out.iter()) {
            *force = of(rho_kg_m3, *f);
            take_peak(peak, *force, t);
        }
    }

    /// The thickest flow against obstacle `o`'s faces so far, on its level; `None` while no
    /// cell beside them has held `grain_m`.
    pub fn run_up<R: Real>(
        &self,
        o: usize,
        base: &Engine<R>,
        refinement: Option<&Refinement<R>>,
        grain_m: f64,
    ) -> Option<RunUp> {
        if let (Some(p), Some(r)) = (self.holders[o], refinement) {
            return r.run_up(p, o, grain_m);
        }
        let grid: Grid = base.grid;
        let at = |i: usize, j: usize| [grid.x_center(i), grid.y_center(j)];
        self.wall_faces
            .run_up(o, base.layout, &base.peaks(), grain_m, at)
    }

    /// Per obstacle: the refinement patch it is read on (`None`: the base grid).
    pub fn holders(&self) -> &[Option<usize>] {
        &self.holders
    }
}

/// The force (N) of a force per unit bulk density `[fx, fy]` (m⁴/s²) at density `rho_kg_m3`.
fn of(rho_kg_m3: f64, [fx, fy]: [f64; 2]) -> ObstacleForce {
    ObstacleForce {
        force_x_n: rho_kg_m3 * fx,
        force_y_n: rho_kg_m3 * fy,
    }
}

/// Raises `peak` to `force` at time `t_s` if its downslope part is larger.
fn take_peak(peak: &mut PeakForce, force: ObstacleForce, t_s: f64) {
    if force.force_x_n > peak.force_x_n {
        *peak = PeakForce {
            force_x_n: force.force_x_n,
            force_y_n: force.force_y_n,
            time_s: t_s,
        };
    }
}
