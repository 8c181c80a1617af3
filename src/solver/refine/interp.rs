//! Ghost values of a patch from the base grid: for each fine ghost cell, its base cell's
//! (h, hu, hv) plus limited slopes times the fine cell's offset (±¼ of a base cell) in x
//! and y. The slopes are classic minmod of the one-sided differences (no new extrema, and
//! a uniform layer is reproduced exactly); zero towards a solid neighbour.

use crate::solver::layout::State;
use crate::solver::real::Real;

/// Where one fine ghost cell takes its value: the base cell (padded index) and the fine
/// cell's offset from its centre in base cells (±¼ each way). `None`: the ghost is solid.
#[derive(Debug, Clone, Copy)]
pub(super) struct GhostSource {
    pub coarse: Option<usize>,
    pub offset: [f64; 2],
}

/// minmod(a, b): the smaller-magnitude argument if both share a sign, else 0.
fn minmod(a: f64, b: f64) -> f64 {
    if a > 0.0 && b > 0.0 {
        a.min(b)
    } else if a < 0.0 && b < 0.0 {
        a.max(b)
    } else {
        0.0
    }
}

/// Writes the interpolated (h, hu, hv) of every ghost `sources[q]` into `out[·][q]`, from
/// the base state `st` with fluid mask `mask` and row stride `stride`.
pub(super) fn interpolate<R: Real>(
    st: &State<R>,
    mask: &[R],
    stride: usize,
    sources: &[GhostSource],
    out: &mut [Vec<R>; 3],
) {
    let fields = [&st.h, &st.m, &st.n];
    for (q, src) in sources.iter().enumerate() {
        let Some(k) = src.coarse else {
            for o in out.iter_mut() {
                o[q] = R::ZERO;
            }
            continue;
        };
        let open_x = mask[k - 1] != R::ZERO && mask[k + 1] != R::ZERO;
        let open_y = mask[k - stride] != R::ZERO && mask[k + stride] != R::ZERO;
        for (f, o) in fields.iter().zip(out.iter_mut()) {
            let c = f[k].f64();
            let sx = if open_x {
                minmod(c - f[k - 1].f64(), f[k + 1].f64() - c)
            } else {
                0.0
            };
            let sy = if open_y {
                minmod(c - f[k - stride].f64(), f[k + stride].f64() - c)
            } else {
                0.0
            };
            o[q] = R::of(c + src.offset[0] * sx + src.offset[1] * sy);
        }
    }
}
