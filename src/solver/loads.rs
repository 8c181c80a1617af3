//! The forces of the flow on the obstacles: at every face between a fluid cell and an
//! obstacle cell, the normal-momentum flux the scheme exchanges there (the Kurganov–Tadmor
//! flux of `kernel::flux` with the mirror state, so ½ g cos ζ h_f² plus the dynamic part
//! h_f u_f (u_f + a) of a flow still moving into the wall; the mass and tangential fluxes
//! through a wall face are exactly zero: free slip), times the face length. Multiplied by the
//! bulk density this is the force in newtons, and it is the momentum the flow actually loses
//! to the obstacle in the discretisation (the domain's momentum budget closes with it).

use serde::{Deserialize, Serialize};

use super::geometry::NO_OBSTACLE;
use super::kernel::{Coeffs, FaceVelocities, Faces, face_fluxes};
use super::layout::{Layout, State};
use super::peaks::PeakFields;
use super::real::Real;

/// The force of the flow on one obstacle (N): x downslope, y across the slope.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ObstacleForce {
    pub force_x_n: f64,
    pub force_y_n: f64,
}

/// The largest downslope force on one obstacle so far (N), the cross-slope force at that
/// moment, and when (s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PeakForce {
    pub force_x_n: f64,
    pub force_y_n: f64,
    pub time_s: f64,
}

/// The thickest flow against an obstacle's faces over the run so far: the peak thickness of
/// the fluid cells beside its faces (m) and the centre of that cell ([x, y], m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunUp {
    pub thickness_m: f64,
    pub at_m: [f64; 2],
}

/// A face between a fluid cell and an obstacle cell.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WallFace {
    /// Padded index of the cell before the face along `axis` (the other is `before + step`).
    before: usize,
    axis: Axis,
    /// +1 when the obstacle is after the face (the flux pushes it in +axis), −1 before.
    sign: f64,
    obstacle: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Axis {
    X,
    Y,
}

/// Every fluid/obstacle face of a grid, found once at set-up.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct WallFaces {
    faces: Vec<WallFace>,
    /// Face lengths: dy for x-faces, dx for y-faces (m).
    lengths: [f64; 2],
}

impl WallFaces {
    /// The faces of `labels` ([`super::geometry::Grid::obstacle_labels`], row-major
    /// interior cells) between interior cells; faces across the domain's edges are not
    /// obstacle faces.
    pub fn new(labels: &[u32], layout: Layout, dx: f64, dy: f64) -> Self {
        let (nx, ny) = (layout.nx, layout.ny);
        let mut faces = Vec::new();
        let mut pair = |a: usize, b: usize, axis: Axis, before: usize| {
            let (la, lb) = (labels[a], labels[b]);
            if (la == NO_OBSTACLE) == (lb == NO_OBSTACLE) {
                return;
            }
            let (sign, obstacle) = if lb != NO_OBSTACLE {
                (1.0, lb as usize)
            } else {
                (-1.0, la as usize)
            };
            faces.push(WallFace {
                before,
                axis,
                sign,
                obstacle,
            });
        };
        for j in 0..ny {
            for i in 0..nx {
                let c = j * nx + i;
                if i + 1 < nx {
                    pair(c, c + 1, Axis::X, layout.idx(i, j));
                }
                if j + 1 < ny {
                    pair(c, c + nx, Axis::Y, layout.idx(i, j));
                }
            }
        }
        WallFaces {
            faces,
            lengths: [dy, dx],
        }
    }

    /// Padded indices of the fluid cells touching obstacle `o`'s faces.
    pub fn fluid_cells(&self, o: usize, stride: usize) -> impl Iterator<Item = usize> + '_ {
        self.faces
            .iter()
            .filter(move |f| f.obstacle == o)
            .map(move |f| {
                let step = if f.axis == Axis::X { 1 } else { stride };
                if f.sign > 0.0 {
                    f.before
                } else {
                    f.before + step
                }
            })
    }

    /// The run-up of obstacle `o` from the peak fields `peaks` of this grid (`layout`): the
    /// thickest peak among the fluid cells beside its faces that held at least `grain_m`, at
    /// `at(i, j)`, the centre of interior cell (i, j) ([x, y], m); `None` while none did.
    pub fn run_up(
        &self,
        o: usize,
        layout: Layout,
        peaks: &PeakFields,
        grain_m: f64,
        at: impl Fn(usize, usize) -> [f64; 2],
    ) -> Option<RunUp> {
        self.fluid_cells(o, layout.stride)
            .map(|k| {
                let (i, j) = layout.cell_of(k);
                (peaks.h[j * layout.nx + i] as f64, i, j)
            })
            .filter(|(h, _, _)| *h >= grain_m)
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(h, i, j)| RunUp {
                thickness_m: h,
                at_m: at(i, j),
            })
    }

    /// The force per unit bulk density on each obstacle (`out[o]`), [x, y] in m⁴/s² (× ρ: N), of the
    /// state `st` with fluid mask `mask` (padded, as the engine keeps them; ghosts filled).
    pub fn forces<R: Real>(
        &self,
        c: &Coeffs<R>,
        st: &State<R>,
        mask: &[R],
        layout: Layout,
        out: &mut [[f64; 2]],
    ) {
        out.fill([0.0, 0.0]);
        let zero = [R::ZERO];
        for f in &self.faces {
            let (step, normal, tangential, component) = match f.axis {
                Axis::X => (1, &st.m, &st.n, 0),
                Axis::Y => (layout.stride, &st.n, &st.m, 1),
            };
            let k = f.before;
            let cells = [k - step, k, k + step, k + 2 * step];
            let faces = Faces {
                h: singles(&st.h, cells),
                n: singles(normal, cells),
                t: singles(tangential, cells),
                s: singles(mask, cells),
                slopes: None,
                // No viscous stress through a face touching a solid cell: any velocities.
                viscous: FaceVelocities {
                    normal: [&zero; 2],
                    tangential: [&zero; 2],
                    ahead: [&zero; 2],
                    behind: [&zero; 2],
                    inv_spacing: R::ZERO,
                    quarter_inv_spacing_along: R::ZERO,
                },
            };
            let (mut fh, mut fn_, mut ft) = ([R::ZERO], [R::ZERO], [R::ZERO]);
            face_fluxes::<R, true>(c, &faces, &mut fh, &mut fn_, &mut ft);
            out[f.obstacle][component] += f.sign * fn_[0].f64() * self.lengths[component];
        }
    }
}

/// One-element slices of `arr` at `cells`: the face kernel's rows, for a single face.
fn singles<R>(arr: &[R], cells: [usize; 4]) -> [&[R]; 4] {
    cells.map(|i| std::slice::from_ref(&arr[i]))
}
