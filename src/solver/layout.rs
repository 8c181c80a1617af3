//! Storage layout of the solver's fields: structure-of-arrays, row-major, with [`GHOST`]
//! layers of ghost cells on every side (numerics notes §0: the stencil of a face reaches two
//! cells to each side).

use std::ops::Range;

use super::real::Real;

/// Ghost layers on every side of the interior.
pub(crate) const GHOST: usize = 2;

/// The padded grid: `nx` × `ny` interior cells in rows of `stride = nx + 2 GHOST` cells,
/// `ny + 2 GHOST` rows. Padded row `r` holds interior row `j = r − GHOST`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Layout {
    pub nx: usize,
    pub ny: usize,
    pub stride: usize,
}

impl Layout {
    pub fn new(nx: usize, ny: usize) -> Self {
        Layout {
            nx,
            ny,
            stride: nx + 2 * GHOST,
        }
    }

    /// Padded rows (interior and ghost).
    #[inline(always)]
    pub fn rows(&self) -> usize {
        self.ny + 2 * GHOST
    }

    /// Padded cells of one field.
    #[inline(always)]
    pub fn len(&self) -> usize {
        self.stride * self.rows()
    }

    /// Index of interior cell (i, j).
    #[inline(always)]
    pub fn idx(&self, i: usize, j: usize) -> usize {
        (j + GHOST) * self.stride + i + GHOST
    }

    /// The interior cell (i, j) of padded index `k` (an interior index).
    #[inline]
    pub fn cell_of(&self, k: usize) -> (usize, usize) {
        (k % self.stride - GHOST, k / self.stride - GHOST)
    }

    /// Start of padded row `r`.
    #[inline(always)]
    pub fn row_start(&self, r: usize) -> usize {
        r * self.stride
    }

    /// All cells of padded row `r`, ghosts included.
    #[inline(always)]
    pub fn padded_row(&self, r: usize) -> Range<usize> {
        r * self.stride..(r + 1) * self.stride
    }

    /// The interior cells of interior row `j`.
    #[inline(always)]
    pub fn interior_row(&self, j: usize) -> Range<usize> {
        let start = self.idx(0, j);
        start..start + self.nx
    }

    /// Padded rows of the interior.
    #[inline(always)]
    pub fn interior_rows(&self) -> Range<usize> {
        GHOST..self.ny + GHOST
    }

    /// The ghost rows below and above the interior.
    pub fn ghost_rows(&self) -> impl Iterator<Item = usize> {
        (0..GHOST).chain(self.ny + GHOST..self.rows())
    }
}

/// Padded conserved fields h, hu, hv.
///
/// The thickness is a compensated pair: the cell holds h + h_lo, with h the rounded value
/// every flux and source reads and h_lo the remainder (zero in f64). The second stage's cell
/// update adds both stages' flux differences to the pair in f64, so the sum over cells
/// telescopes and the volume is conserved to f64 round-off although h is f32 (an f32
/// thickness alone drops every change below half an ulp: a relative mass error of 1e-4 …
/// 1e-3 per 10⁵ steps). The first stage's state U¹ keeps h_lo zero: it only feeds the second
/// stage's fluxes and friction.
#[derive(Clone)]
pub(crate) struct State<R> {
    pub h: Vec<R>,
    /// Only interior cells' values count; ghost cells keep zero.
    pub h_lo: Vec<R>,
    pub m: Vec<R>,
    pub n: Vec<R>,
}

impl<R: Real> State<R> {
    /// All fields zero, ghosts included.
    pub fn zeros(layout: Layout) -> Self {
        let len = layout.len();
        State {
            h: vec![R::ZERO; len],
            h_lo: vec![R::ZERO; len],
            m: vec![R::ZERO; len],
            n: vec![R::ZERO; len],
        }
    }

    /// The thickness of cell `k` (m) with its compensation.
    #[inline(always)]
    pub fn thickness(&self, k: usize) -> f64 {
        self.h[k].f64() + self.h_lo[k].f64()
    }

    /// Sets the thickness of cell `k` (m), compensation included.
    #[inline(always)]
    pub fn set_thickness(&mut self, k: usize, h: f64) {
        (self.h[k], self.h_lo[k]) = R::split(h);
    }
}
