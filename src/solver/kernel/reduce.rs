//! Reductions (sums and maxima) over rows, in a form that vectorises.

use crate::solver::real::Real;

/// Reduction of a slice with 16 independent accumulators over exact 16-element chunks, so
/// that it vectorises (one vector op per chunk, no bounds checks) without reassociating
/// floating-point sums behind the compiler's back.
#[inline(always)]
pub fn reduce_lanes<R: Real>(xs: &[R], init: R, op: impl Fn(R, R) -> R) -> R {
    const LANES: usize = 16;
    let mut acc = [init; LANES];
    let chunks = xs.chunks_exact(LANES);
    let rest = chunks.remainder();
    for chunk in chunks {
        for (a, x) in acc.iter_mut().zip(chunk) {
            *a = op(*a, *x);
        }
    }
    let mut r = init;
    for a in acc {
        r = op(r, a);
    }
    for x in rest {
        r = op(r, *x);
    }
    r
}
