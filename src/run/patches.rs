//! The refinement patches of a run's stored fields (issue 29): where each patch lies, in
//! base cells and in metres, and its fine fields; and the composition of the base and
//! patch arrays on the uniform finest grid that the downloads make on read (the same as the
//! diagnostics read, [`compose_finest`]).

use serde::{Deserialize, Serialize};

use crate::encodings::cell_size;
use crate::scenario::DomainSpec;
use crate::solver::refine::{CellRect, RATIO};

pub use crate::solver::refine::compose_finest as compose_cells;

/// Where a refinement patch lies: its base cells, the refinement ratio, and its fine grid in
/// the local engineering frame of every export (x downslope from the inflow edge, y across
/// from the centre line, metres along the slope).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PatchGeometry {
    /// The base cells `i0 .. i1` × `j0 .. j1` it refines.
    pub rect: CellRect,
    /// Fine cells per base cell along x and along y.
    pub ratio: usize,
    /// The lower-left outer corner of its first fine cell (m).
    pub x0_m: f64,
    pub y0_m: f64,
    /// Its fine cells' size (m): the uniform finest grid's (`cell_size` of the domain over
    /// `ratio` × its cells, so that it equals the finest download's header).
    pub dx_m: f64,
    pub dy_m: f64,
}

impl PatchGeometry {
    /// Patch `rect` of the base grid of `domain`.
    pub fn of(rect: CellRect, domain: &DomainSpec) -> PatchGeometry {
        let dx_m = cell_size(domain.length_m, RATIO * domain.cells_x);
        let dy_m = cell_size(domain.width_m, RATIO * domain.cells_y);
        PatchGeometry {
            rect,
            ratio: RATIO,
            x0_m: (RATIO * rect.i0) as f64 * dx_m,
            y0_m: -0.5 * domain.width_m + (RATIO * rect.j0) as f64 * dy_m,
            dx_m,
            dy_m,
        }
    }

    /// Its fine cells (columns along x, rows along y).
    pub fn fine_cells(&self) -> (usize, usize) {
        let (w, h) = self.rect.size();
        (self.ratio * w, self.ratio * h)
    }

    /// The upper-right outer corner of its last fine cell (m).
    pub fn x1_m(&self) -> f64 {
        self.x0_m + self.fine_cells().0 as f64 * self.dx_m
    }

    pub fn y1_m(&self) -> f64 {
        self.y0_m + self.fine_cells().1 as f64 * self.dy_m
    }
}

/// One array on the uniform finest grid of a base grid of `nx` × `ny` cells: the patches'
/// fine cells (`patches`: each patch's geometry and its array, row-major over its fine
/// cells), each base cell of `base` elsewhere copied into its ratio² fine cells. `None`
/// when a patch's array does not fit its geometry or the ratio is not the solver's.
pub fn compose<T: Copy>(
    nx: usize,
    ny: usize,
    base: &[T],
    patches: &[(PatchGeometry, &[T])],
) -> Option<Vec<T>> {
    let fits = |(g, a): &(PatchGeometry, &[T])| {
        let (c, r) = g.fine_cells();
        g.ratio == RATIO && a.len() == c * r && g.rect.i1 <= nx && g.rect.j1 <= ny
    };
    if base.len() != nx * ny || !patches.iter().all(fits) {
        return None;
    }
    let rects: Vec<CellRect> = patches.iter().map(|(g, _)| g.rect).collect();
    let arrays: Vec<&[T]> = patches.iter().map(|(_, a)| *a).collect();
    Some(compose_cells(nx, ny, base, &rects, &arrays))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn domain() -> DomainSpec {
        DomainSpec {
            length_m: 0.6,
            width_m: 0.2,
            cells_x: 48,
            cells_y: 16,
        }
    }

    #[test]
    fn geometry_places_the_fine_cells() {
        let rect = CellRect {
            i0: 10,
            j0: 4,
            i1: 20,
            j1: 12,
        };
        let g = PatchGeometry::of(rect, &domain());
        // 0.6 m / 96 and 0.2 m / 32, as the decimal quotients.
        assert_eq!((g.dx_m, g.dy_m), (0.00625, 0.00625));
        assert_eq!(g.fine_cells(), (20, 16));
        assert!((g.x0_m - 0.125).abs() < 1e-15 && (g.x1_m() - 0.25).abs() < 1e-15);
        assert!((g.y0_m + 0.05).abs() < 1e-15 && (g.y1_m() - 0.05).abs() < 1e-15);
    }

    #[test]
    fn compose_copies_base_cells_and_places_patches() {
        // 6 × 5 base cells, one patch over base cells 1..3 × 2..4.
        let (nx, ny) = (6, 5);
        let base: Vec<u32> = (0..(nx * ny) as u32).collect();
        let rect = CellRect {
            i0: 1,
            j0: 2,
            i1: 3,
            j1: 4,
        };
        let mut d = domain();
        (d.cells_x, d.cells_y) = (nx, ny);
        let g = PatchGeometry::of(rect, &d);
        let fine: Vec<u32> = (1000..1016).collect();
        let out = compose(nx, ny, &base, &[(g, &fine)]).unwrap();
        assert_eq!(out.len(), 4 * nx * ny);
        for fj in 0..2 * ny {
            for fi in 0..2 * nx {
                let (i, j) = (fi / 2, fj / 2);
                let expected = if rect.contains(i, j) {
                    fine[(fj - 4) * 4 + fi - 2]
                } else {
                    base[j * nx + i]
                };
                assert_eq!(out[fj * 2 * nx + fi], expected, "({fi}, {fj})");
            }
        }
        assert_eq!(compose(nx, ny, &base, &[(g, &fine[1..])]), None);
    }
}
