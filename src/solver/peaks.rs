//! Peak fields: at every cell the largest thickness and the largest speed over the run so
//! far, with the time of each, updated after every step (so no peak between samples is
//! missed). The peak pressure ρ|u|² is the peak speed squared times the bulk density: it
//! peaks when the speed does.
//!
//! The speed counts only where the cell holds at least `h_min` (one grain diameter, the
//! diagnostics' grain-free threshold): the desingularised velocity of the thin precursor
//! film is not a flow speed.

use super::layout::Layout;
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

    /// Takes the maxima with the state (thickness `h`, velocities `u`, `v`; padded like the
    /// engine's fields) at time `t_s`. Branch-free so that it vectorises.
    pub(crate) fn update<R: Real>(
        &mut self,
        layout: Layout,
        [h, u, v]: [&[R]; 3],
        h_min: f64,
        t_s: f64,
    ) {
        let (t, h_min) = (t_s as f32, R::of(h_min));
        let nx = layout.nx;
        for j in 0..layout.ny {
            let cells = layout.interior_row(j);
            let (h, u, v) = (&h[cells.clone()], &u[cells.clone()], &v[cells]);
            let out = j * nx..(j + 1) * nx;
            let ph = &mut self.h[out.clone()];
            let th = &mut self.h_time[out.clone()];
            let ps = &mut self.speed_sq[out.clone()];
            let ts = &mut self.speed_time[out];
            for i in 0..nx {
                let hi = h[i].f64() as f32;
                let higher = hi > ph[i];
                ph[i] = if higher { hi } else { ph[i] };
                th[i] = if higher { t } else { th[i] };
                let s = (u[i] * u[i] + v[i] * v[i]).f64() as f32;
                let s = if h[i] >= h_min { s } else { 0.0 };
                let faster = s > ps[i];
                ps[i] = if faster { s } else { ps[i] };
                ts[i] = if faster { t } else { ts[i] };
            }
        }
    }

    /// The four arrays as little-endian f32 bytes, for checkpoints.
    pub fn to_bytes(&self) -> Vec<u8> {
        [&self.h, &self.h_time, &self.speed_sq, &self.speed_time]
            .iter()
            .flat_map(|a| a.iter().flat_map(|x| x.to_le_bytes()))
            .collect()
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
