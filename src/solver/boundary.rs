//! Ghost cells (paper §4): uniform-flow inflow at x = 0 with exponential drainage, zero-gradient
//! outflow at x = L, periodic sides; or periodic / reflective-wall ends and walls at the sides.
//! Walls are solid ghost cells (mask 0), handled by the kernels' mirror states.

use super::config::{Drainage, EndBoundary, SolverConfig};
use super::layout::{GHOST, Layout, State};
use super::real::Real;

pub(crate) struct Boundaries {
    pub ends: EndBoundary,
    pub periodic_sides: bool,
    /// Inflow thickness h0 (m) and flux h0·u0 (m²/s).
    pub inflow_h: f64,
    pub inflow_q: f64,
    pub precursor_h: f64,
    pub drainage: Option<Drainage>,
}

impl Boundaries {
    pub fn new(cfg: &SolverConfig) -> Self {
        Boundaries {
            ends: cfg.ends,
            periodic_sides: cfg.periodic_sides,
            inflow_h: cfg.inflow_thickness_m,
            inflow_q: cfg.inflow_thickness_m * cfg.inflow_velocity_m_s,
            precursor_h: cfg.numerics.precursor_thickness_m,
            drainage: cfg.drainage,
        }
    }

    /// Inflow ghost state (h, hu) at time t: the steady inflow, draining towards the
    /// precursor after the drainage start.
    pub fn inflow_at(&self, t: f64) -> (f64, f64) {
        let f = self.drainage.map_or(1.0, |d| d.factor(t));
        (
            self.precursor_h + (self.inflow_h - self.precursor_h) * f,
            self.inflow_q * f,
        )
    }

    /// Are the inflow ghosts the same at every time from `t` on? Without drainage always;
    /// with it, once it has ended (the precursor, at rest).
    pub fn inflow_constant_from(&self, t: f64) -> bool {
        self.drainage.is_none_or(|d| t >= d.start_s + d.duration_s)
    }

    /// Ghost columns (`cols`) and rows (`rows`) of a padded array.
    fn copy_periodic<T: Copy>(a: &mut [T], layout: Layout, cols: bool, rows: bool) {
        let (nx, ny) = (layout.nx, layout.ny);
        if cols {
            for r in layout.interior_rows() {
                let b = layout.row_start(r);
                for g in 0..GHOST {
                    a[b + g] = a[b + nx + g];
                    a[b + nx + GHOST + g] = a[b + GHOST + g];
                }
            }
        }
        if rows {
            for g in 0..GHOST {
                a.copy_within(layout.padded_row(ny + g), layout.row_start(g));
                a.copy_within(
                    layout.padded_row(GHOST + g),
                    layout.row_start(ny + GHOST + g),
                );
            }
        }
    }

    /// The fluid mask of the ghost cells (1 fluid, 0 wall); interior already set.
    pub fn fill_mask<R: Real>(&self, mask: &mut [R], layout: Layout) {
        if self.ends == EndBoundary::Wall {
            for r in 0..layout.rows() {
                let b = layout.row_start(r);
                for g in 0..GHOST {
                    mask[b + g] = R::ZERO;
                    mask[b + layout.nx + GHOST + g] = R::ZERO;
                }
            }
        }
        Self::copy_periodic(
            mask,
            layout,
            self.ends == EndBoundary::Periodic,
            self.periodic_sides,
        );
        if !self.periodic_sides {
            for r in layout.ghost_rows() {
                mask[layout.padded_row(r)].fill(R::ZERO);
            }
        }
    }

    /// Fills the ghost cells of a state for time t.
    pub fn fill<R: Real>(&self, st: &mut State<R>, layout: Layout, t: f64) {
        match self.ends {
            EndBoundary::Open => {
                let (h_in, q_in) = self.inflow_at(t);
                let (h_in, q_in) = (R::of(h_in), R::of(q_in));
                for r in layout.interior_rows() {
                    let b = layout.row_start(r);
                    let last = b + GHOST + layout.nx - 1;
                    for g in 0..GHOST {
                        st.h[b + g] = h_in;
                        st.m[b + g] = q_in;
                        st.n[b + g] = R::ZERO;
                        st.h[last + 1 + g] = st.h[last];
                        st.m[last + 1 + g] = st.m[last];
                        st.n[last + 1 + g] = st.n[last];
                    }
                }
            }
            EndBoundary::Periodic | EndBoundary::Wall => {}
        }
        let cols = self.ends == EndBoundary::Periodic;
        for a in [&mut st.h, &mut st.m, &mut st.n] {
            Self::copy_periodic(a, layout, cols, self.periodic_sides);
        }
    }
}
