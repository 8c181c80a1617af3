//! Peak fields: at every cell the largest thickness and the largest speed over the run so
//! far, with the time of each; every state the run passes through counts, so no peak is
//! missed. No extra pass over the grid is made: the second stage of every other step takes
//! the maxima of each row it writes, of the row's old state (Uⁿ, still there before the row
//! is overwritten) and of its new one (Uⁿ⁺¹), while the row is in cache (`SharedPeaks`).
//! Reading the peak arrays once per two steps instead of every step halves their memory
//! traffic, which is what they cost. The state after an uncounted step is merged when the
//! peaks are read ([`PeakFields::with_state_row`]). Cells of tiles a step skips as exactly
//! static hold a state that a sweep of this step or of the one before wrote, so one of the
//! two counted it. The peak pressure ρ|u|² is the peak speed squared times the bulk
//! density: it peaks when the speed does.
//!
//! The speed counts only where the cell holds at least `h_min` (one grain diameter, the
//! diagnostics' grain-free threshold): the desingularised velocity of the thin precursor
//! film is not a flow speed.

use std::marker::PhantomData;

use super::real::Real;

/// Peak fields, row-major [cells_y][cells_x] like [`super::Fields`], f32.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakFields {
    pub cells_x: usize,
    pub cells_y: usize,
    /// Largest thickness h (m) and when (s).
    pub h: Vec<f32>,
    pub h_time: Vec<f32>,
    /// Largest speed squared |u|² (m²/s²) where h ≥ h_min, and when (s); 0 and 0 where never.
    pub speed_sq: Vec<f32>,
    pub speed_time: Vec<f32>,
}

impl PeakFields {
    /// All zero: nothing has peaked before the start.
    pub fn new(cells_x: usize, cells_y: usize) -> Self {
        let n = cells_x * cells_y;
        PeakFields {
            cells_x,
            cells_y,
            h: vec![0.0; n],
            h_time: vec![0.0; n],
            speed_sq: vec![0.0; n],
            speed_time: vec![0.0; n],
        }
    }

    /// The four arrays as little-endian f32 bytes, for checkpoints.
    pub fn to_bytes(&self) -> Vec<u8> {
        [&self.h, &self.h_time, &self.speed_sq, &self.speed_time]
            .iter()
            .flat_map(|a| a.iter().flat_map(|x| x.to_le_bytes()))
            .collect()
    }

    /// Takes the maxima with row `j` of a state at time `t_s` (`h` and velocities `u`, `v`,
    /// all the row's cells), for a state no sweep has counted; `h_min` as in [`SharedPeaks`].
    pub fn with_state_row<R: Real>(&mut self, j: usize, state: [&[R]; 3], t_s: f64, h_min: f64) {
        let shared = SharedPeaks::new(self, [None, Some(t_s)], h_min);
        // SAFETY: `shared` borrows `self` exclusively, and only this call uses it.
        unsafe { shared.take_row(j, 0, state, t_s as f32) };
    }

    /// Restores [`PeakFields::to_bytes`]; false (and unchanged) if the length is wrong.
    pub fn read_bytes(&mut self, bytes: &[u8]) -> bool {
        let n = self.h.len();
        if bytes.len() != 16 * n {
            return false;
        }
        let mut values = bytes
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        for a in [
            &mut self.h,
            &mut self.h_time,
            &mut self.speed_sq,
            &mut self.speed_time,
        ] {
            for x in a.iter_mut() {
                *x = values.next().unwrap_or(0.0);
            }
        }
        true
    }
}

/// Cells per block of [`SharedPeaks::take_row`]: one AVX2 vector of f32.
const BLOCK: usize = 8;

/// The peak fields shared by the chunks of one second-stage sweep, with the times of the
/// states it counts: each chunk updates only its own cells.
pub(crate) struct SharedPeaks<'a> {
    arrays: [*mut f32; 4],
    cells_x: usize,
    len: usize,
    /// Time of the old state (s; `None`: already counted) and of the new one (`None`: not
    /// counted in this step).
    pub times_s: [Option<f32>; 2],
    h_min: f64,
    borrow: PhantomData<&'a mut PeakFields>,
}

// SAFETY: the pointers come from a `&mut PeakFields` held for the value's lifetime, and the
// chunks of a sweep cover disjoint cells (`tiles::Chunks`), so no two threads update the
// same cell.
unsafe impl Send for SharedPeaks<'_> {}
unsafe impl Sync for SharedPeaks<'_> {}

impl<'a> SharedPeaks<'a> {
    /// Shares `peaks` for one sweep that counts the old state at `times_s[0]` and the new
    /// one at `times_s[1]` (s), where given; the speed counts where h ≥ `h_min` (m).
    pub fn new(peaks: &'a mut PeakFields, times_s: [Option<f64>; 2], h_min: f64) -> Self {
        let PeakFields {
            cells_x,
            h,
            h_time,
            speed_sq,
            speed_time,
            ..
        } = peaks;
        SharedPeaks {
            len: h.len(),
            arrays: [h, h_time, speed_sq, speed_time].map(|a| a.as_mut_ptr()),
            cells_x: *cells_x,
            times_s: times_s.map(|t| t.map(|t| t as f32)),
            h_min,
            borrow: PhantomData,
        }
    }

    /// Takes the maxima with a state (`h`, velocities `u`, `v`) of interior row `j`, columns
    /// `x0 ..`, at time `t` (s), in blocks of [`BLOCK`] cells ([`take_block`]).
    ///
    /// # Safety
    /// No other thread may touch these cells of the peak fields meanwhile.
    #[inline(always)]
    pub unsafe fn take_row<R: Real>(&self, j: usize, x0: usize, [h, u, v]: [&[R]; 3], t: f32) {
        let len = h.len();
        let start = j * self.cells_x + x0;
        assert!(start + len <= self.len && u.len() >= len && v.len() >= len);
        // SAFETY: in bounds (checked above); exclusive by the caller's contract.
        let [ph, th, ps, ts] = self
            .arrays
            .map(|p| unsafe { std::slice::from_raw_parts_mut(p.add(start), len) });
        let h_min = R::of(self.h_min);
        let blocks = len / BLOCK * BLOCK;
        for b in (0..blocks).step_by(BLOCK) {
            let cells = b..b + BLOCK;
            let state = [h, u, v].map(|x| block::<R, BLOCK>(&x[cells.clone()]));
            let peaks = [&mut *ph, &mut *th, &mut *ps, &mut *ts]
                .map(|x| block_mut::<BLOCK>(&mut x[cells.clone()]));
            take_block(state, peaks, t, h_min);
        }
        for i in blocks..len {
            let state = [h, u, v].map(|x| block::<R, 1>(&x[i..=i]));
            let peaks =
                [&mut *ph, &mut *th, &mut *ps, &mut *ts].map(|x| block_mut::<1>(&mut x[i..=i]));
            take_block(state, peaks, t, h_min);
        }
    }
}

/// `N` cells of a row as an array (its length known to the compiler, so the loops over it
/// unroll into vector operations).
#[inline(always)]
fn block<R, const N: usize>(x: &[R]) -> &[R; N] {
    x.try_into().expect("a block of N cells")
}

#[inline(always)]
fn block_mut<const N: usize>(x: &mut [f32]) -> &mut [f32; N] {
    x.try_into().expect("a block of N cells")
}

/// The maxima of `N` cells: a vectorised test whether any of them rose, then the
/// branch-free update only if one did. Most cells do not rise in most steps, so the peak
/// times are mostly neither read nor written, and the peak values only read.
#[inline(always)]
fn take_block<R: Real, const N: usize>(
    [h, u, v]: [&[R; N]; 3],
    [ph, th, ps, ts]: [&mut [f32; N]; 4],
    t: f32,
    h_min: R,
) {
    let mut thickness = [0f32; N];
    let mut speed_sq = [0f32; N];
    let mut rose = false;
    for k in 0..N {
        thickness[k] = h[k].f64() as f32;
        let s = (u[k] * u[k] + v[k] * v[k]).f64() as f32;
        speed_sq[k] = if h[k] >= h_min { s } else { 0.0 };
        rose |= (thickness[k] > ph[k]) | (speed_sq[k] > ps[k]);
    }
    if !rose {
        return;
    }
    for k in 0..N {
        let higher = thickness[k] > ph[k];
        ph[k] = if higher { thickness[k] } else { ph[k] };
        th[k] = if higher { t } else { th[k] };
        let faster = speed_sq[k] > ps[k];
        ps[k] = if faster { speed_sq[k] } else { ps[k] };
        ts[k] = if faster { t } else { ts[k] };
    }
}
