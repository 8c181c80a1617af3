//! One Euler stage as a sweep over a chunk of rows: each chunk walks its rows in order,
//! keeping the y-face fluxes of the row below in a rolling buffer, so that every face flux is
//! computed once (plus one face row per chunk), and writes the new state with its velocities
//! (the next stage's input) in the same pass. Four loops per row: the y-faces above it (their
//! limited slopes recomputed in the loop, which measured faster than a pass that stores a
//! row's y-slopes and two that reload them), the row's x-slopes, its x-faces, and the update.

use std::marker::PhantomData;

use super::kernel::{self, Coeffs, FaceVelocities, Faces, Line, RowOutput, RowUpdate};
use super::layout::{GHOST, Layout, State};
use super::peaks::SharedPeaks;
use super::real::Real;
use super::tiles::{StaticTiles, TILE_H, TILE_W};

/// Per-chunk scratch rows, allocated once.
pub(crate) struct Scratch<R> {
    clamp: Vec<R>,
    activity: Vec<R>,
    /// |u| + c and |v| + c of the new state of one row.
    speed: [Vec<R>; 2],
    /// x-slopes of one row's cells −1 ..= nx.
    sx: [Vec<R>; 3],
    /// Fluxes through one row's x-faces, and through the y-faces below and above it (rolling).
    fx: [Vec<R>; 3],
    gy: [[Vec<R>; 3]; 2],
}

impl<R: Real> Scratch<R> {
    pub fn new(nx: usize) -> Self {
        let row = |k| vec![R::ZERO; k];
        Scratch {
            clamp: row(nx),
            activity: row(nx),
            speed: [row(nx), row(nx)],
            sx: [row(nx + 2), row(nx + 2), row(nx + 2)],
            fx: [row(nx + 1), row(nx + 1), row(nx + 1)],
            gy: [[row(nx), row(nx), row(nx)], [row(nx), row(nx), row(nx)]],
        }
    }
}

/// The first stage's mass fluxes through one chunk's faces, which its face loops write here
/// directly; the second stage's update adds them face by face to its own and applies the sum
/// to the step's compensated thickness (`kernel::update_row`). Per chunk, not per grid: a
/// face on a chunk's edge is computed by both chunks beside it, and each keeps its own copy
/// (the same numbers).
#[derive(Default)]
pub(crate) struct MassFluxes<R> {
    /// x-faces, row by row: `nx + 1` per row.
    x: Vec<R>,
    /// y-faces, from the one below the chunk's first row up: `nx` per face row.
    y: Vec<R>,
}

impl<R: Real> MassFluxes<R> {
    /// Room for a chunk of `rows` × `nx` cells (allocates only to grow).
    fn fit(&mut self, rows: usize, nx: usize) {
        self.x.resize(rows * (nx + 1), R::ZERO);
        self.y.resize((rows + 1) * nx, R::ZERO);
    }
}

/// Where a face loop writes its mass fluxes: straight into the kept ones (`MassFluxes`) in the
/// first stage, into scratch in the second.
#[inline(always)]
fn mass_row<'s, R, const SECOND_STAGE: bool>(
    scratch: &'s mut [R],
    kept: &'s mut [R],
) -> &'s mut [R] {
    if SECOND_STAGE { scratch } else { kept }
}

/// Sums a stage returns: boundary mass fluxes (per unit dy; both stages' summed, second
/// stage only), clamp volume (per unit cell area), a NaN-propagating checksum of the new
/// momenta, and the new state's wave-speed maxima [max |u| + c, max |v| + c, max h] (second
/// stage only).
#[derive(Default, Clone, Copy)]
pub(crate) struct StageSums {
    pub inflow: f64,
    pub outflow: f64,
    pub clamp: f64,
    pub checksum: f64,
    pub maxima: [f64; 3],
}

impl std::ops::Add for StageSums {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        StageSums {
            inflow: self.inflow + o.inflow,
            outflow: self.outflow + o.outflow,
            clamp: self.clamp + o.clamp,
            checksum: self.checksum + o.checksum,
            maxima: [0, 1, 2].map(|k| self.maxima[k].max(o.maxima[k])),
        }
    }
}

/// Read-only view of a stage's input, over the columns `x0 .. x0 + nx` of a chunk.
#[derive(Clone, Copy)]
pub(crate) struct View<'a, R> {
    pub st: &'a State<R>,
    /// Per padded row: does it contain a solid cell (obstacle or wall ghost)?
    pub solid_rows: &'a [bool],
    /// Velocities of `st` (all padded cells).
    pub u: &'a [R],
    pub v: &'a [R],
    /// Fluid mask (1 fluid, 0 solid).
    pub s: &'a [R],
    /// First interior column and number of columns swept.
    pub x0: usize,
    pub nx: usize,
    /// The whole grid's.
    pub layout: Layout,
}

/// The stage's output arrays (padded, all of the same length), shared by the chunks of a
/// parallel sweep: each chunk writes only its own rectangle of cells. In a second stage, also
/// the peak fields, which each chunk updates from the rows it has written.
pub(crate) struct SharedOutput<'a, R> {
    peaks: Option<SharedPeaks<'a>>,
    h: *mut R,
    h_lo: *mut R,
    m: *mut R,
    n: *mut R,
    u: *mut R,
    v: *mut R,
    len: usize,
    borrow: PhantomData<&'a mut [R]>,
}

// SAFETY: the pointers come from `&mut` borrows held for the value's lifetime `'a`, and the
// chunks of a plan cover disjoint rectangles of cells (`tiles::Chunks`, which only `tiles`
// builds), so no two threads hold overlapping slices.
unsafe impl<R: Send> Send for SharedOutput<'_, R> {}
unsafe impl<R: Send> Sync for SharedOutput<'_, R> {}

impl<'a, R> SharedOutput<'a, R> {
    /// Shares the state and its velocities for one sweep (borrowed for as long as the value
    /// lives).
    pub fn new(state: &'a mut State<R>, u: &'a mut [R], v: &'a mut [R]) -> Self {
        let State { h, h_lo, m, n } = state;
        let len = h.len();
        assert!(
            [h_lo.len(), m.len(), n.len(), u.len(), v.len()]
                .iter()
                .all(|&l| l == len)
        );
        SharedOutput {
            peaks: None,
            h: h.as_mut_ptr(),
            h_lo: h_lo.as_mut_ptr(),
            m: m.as_mut_ptr(),
            n: n.as_mut_ptr(),
            u: u.as_mut_ptr(),
            v: v.as_mut_ptr(),
            len,
            borrow: PhantomData,
        }
    }

    /// Also updates the peak fields (read only by second-stage sweeps).
    pub fn with_peaks(self, peaks: Option<SharedPeaks<'a>>) -> Self {
        SharedOutput { peaks, ..self }
    }

    /// The six output slices (h, h_lo, hu, hv, u, v) of cells `start .. start + len`.
    ///
    /// # Safety
    /// No other live slice may overlap these cells.
    #[allow(clippy::mut_from_ref)]
    #[inline(always)]
    pub unsafe fn cells(&self, start: usize, len: usize) -> [&mut [R]; 6] {
        assert!(start + len <= self.len);
        // SAFETY: in bounds (checked above); exclusive by the caller's contract.
        [self.h, self.h_lo, self.m, self.n, self.u, self.v]
            .map(|p| unsafe { std::slice::from_raw_parts_mut(p.add(start), len) })
    }
}

impl<R: Real> View<'_, R> {
    /// Start of padded row `r` (r = j + GHOST for interior row j).
    #[inline(always)]
    fn row(&self, r: usize) -> usize {
        self.layout.row_start(r) + self.x0
    }

    /// y-fluxes (convective − viscous) through the face between padded rows `pr − 1` and
    /// `pr` (2 ..= ny + 2).
    #[inline(always)]
    pub(crate) fn y_faces(&self, c: &Coeffs<R>, pr: usize, out: [&mut [R]; 3]) {
        let nx = self.nx;
        let shifted = |r: usize, shift: isize| {
            let start = (self.row(r) + GHOST) as isize + shift;
            start as usize..start as usize + nx
        };
        let at = |r: usize| shifted(r, 0);
        let rows = [at(pr - 2), at(pr - 1), at(pr), at(pr + 1)];
        let sides = [at(pr - 1), at(pr)];
        let faces = Faces {
            h: rows.clone().map(|r| &self.st.h[r]),
            n: rows.clone().map(|r| &self.st.n[r]),
            t: rows.clone().map(|r| &self.st.m[r]),
            s: rows.map(|r| &self.s[r]),
            slopes: None,
            viscous: FaceVelocities {
                normal: sides.clone().map(|r| &self.v[r]),
                tangential: sides.map(|r| &self.u[r]),
                ahead: [pr - 1, pr].map(|r| &self.v[shifted(r, 1)]),
                behind: [pr - 1, pr].map(|r| &self.v[shifted(r, -1)]),
                inv_spacing: c.inv_dy,
                quarter_inv_spacing_along: R::of(0.25) * c.inv_dx,
            },
        };
        let [oh, on, ot] = out.map(|x| &mut x[..nx]);
        if self.solid_rows[pr - 2..=pr + 1].iter().any(|s| *s) {
            kernel::face_fluxes::<R, true>(c, &faces, oh, on, ot);
        } else {
            kernel::face_fluxes::<R, false>(c, &faces, oh, on, ot);
        }
    }

    /// x-fluxes (convective − viscous) of interior row j.
    #[inline(always)]
    pub(crate) fn x_faces(&self, c: &Coeffs<R>, j: usize, sx: &mut [Vec<R>; 3], fx: [&mut [R]; 3]) {
        let nx = self.nx;
        let base = self.row(j + GHOST);
        // Face f lies between cells f−1 and f (padded columns f + 1 and f + 2).
        let win = |k: usize| base + k..base + k + nx + 1;
        let cells = |k: usize| base + k..base + k + nx + 2;
        let line = Line {
            h: [0, 1, 2].map(|k| &self.st.h[cells(k)]),
            n: [0, 1, 2].map(|k| &self.st.m[cells(k)]),
            t: [0, 1, 2].map(|k| &self.st.n[cells(k)]),
            s: [0, 1, 2].map(|k| &self.s[cells(k)]),
        };
        let masked = self.solid_rows[j + GHOST];
        {
            let [a, b, d] = &mut *sx;
            let out = [&mut a[..nx + 2], &mut b[..nx + 2], &mut d[..nx + 2]];
            if masked {
                kernel::slopes::<R, true>(c.theta, &line, out);
            } else {
                kernel::slopes::<R, false>(c.theta, &line, out);
            }
        }
        let (up, dn) = (self.row(j + GHOST + 1), self.row(j + GHOST - 1));
        let off = |r: usize, k: usize| r + k..r + k + nx + 1;
        let faces = Faces {
            h: [0, 1, 2, 3].map(|k| &self.st.h[win(k)]),
            n: [0, 1, 2, 3].map(|k| &self.st.m[win(k)]),
            t: [0, 1, 2, 3].map(|k| &self.st.n[win(k)]),
            s: [0, 1, 2, 3].map(|k| &self.s[win(k)]),
            slopes: Some([
                sx.each_ref().map(|x| &x[..nx + 1]),
                sx.each_ref().map(|x| &x[1..nx + 2]),
            ]),
            viscous: FaceVelocities {
                normal: [1, 2].map(|k| &self.u[win(k)]),
                tangential: [1, 2].map(|k| &self.v[win(k)]),
                ahead: [1, 2].map(|k| &self.u[off(up, k)]),
                behind: [1, 2].map(|k| &self.u[off(dn, k)]),
                inv_spacing: c.inv_dx,
                quarter_inv_spacing_along: R::of(0.25) * c.inv_dy,
            },
        };
        let [fh, fm, fn_] = fx.map(|x| &mut x[..nx + 1]);
        if masked {
            kernel::face_fluxes::<R, true>(c, &faces, fh, fm, fn_);
        } else {
            kernel::face_fluxes::<R, false>(c, &faces, fh, fm, fn_);
        }
    }

    /// Processes `rows` interior rows from `j0` (columns `x0 .. x0 + nx`), writing into
    /// `out`, and marks the tiles whose cells are not exactly static. `mass` is this chunk's:
    /// the first stage keeps its mass fluxes there, the second (same chunk, same step) adds
    /// them to its own.
    ///
    /// # Safety
    /// No other thread may be writing or reading these cells of `out` meanwhile.
    ///
    /// Inlined, with all it calls, into the per-CPU-level clones of `dispatch.rs`.
    #[inline(always)]
    pub unsafe fn chunk<const SECOND_STAGE: bool>(
        &self,
        c: &Coeffs<R>,
        scr: &mut Scratch<R>,
        j0: usize,
        rows: usize,
        mass: &mut MassFluxes<R>,
        out: &SharedOutput<'_, R>,
        tiles: &StaticTiles,
    ) -> StageSums {
        let nx = self.nx;
        let mut sums = StageSums::default();
        let Scratch {
            clamp,
            activity,
            speed,
            sx,
            fx,
            gy,
        } = scr;
        let (below, above) = gy.split_at_mut(1);
        let (mut gb, mut ga) = (&mut below[0], &mut above[0]);
        // Interior row j is padded row j + 2; the face below it lies between padded rows
        // j + 1 and j + 2, and the face above it serves as the next row's face below.
        debug_assert!(!SECOND_STAGE || mass.x.len() == rows * (nx + 1));
        mass.fit(rows, nx);
        let MassFluxes {
            x: kept_x,
            y: kept_y,
        } = mass;
        let x_row = |r: usize| r * (nx + 1)..(r + 1) * (nx + 1);
        let y_row = |f: usize| f * nx..(f + 1) * nx;
        let [gh, gn, gt] = gb.each_mut();
        let mass_out = mass_row::<R, SECOND_STAGE>(gh, &mut kept_y[y_row(0)]);
        self.y_faces(c, j0 + 2, [mass_out, gn, gt]);
        let (first_column, last_column) = (self.x0 == 0, self.x0 + nx == self.layout.nx);
        for r in 0..rows {
            let j = j0 + r;
            let [gh, gn, gt] = ga.each_mut();
            let mass_out = mass_row::<R, SECOND_STAGE>(gh, &mut kept_y[y_row(r + 1)]);
            self.y_faces(c, j + 3, [mass_out, gn, gt]);
            let [fh, fm, fn_] = fx.each_mut();
            let mass_out = mass_row::<R, SECOND_STAGE>(fh, &mut kept_x[x_row(r)]);
            self.x_faces(c, j, sx, [mass_out, fm, fn_]);
            let kept = [&kept_x[x_row(r)], &kept_y[y_row(r)], &kept_y[y_row(r + 1)]];
            let [mass_x, mass_below, mass_above] = if SECOND_STAGE {
                [&fx[0][..nx + 1], &gb[0][..nx], &ga[0][..nx]]
            } else {
                kept
            };
            if SECOND_STAGE {
                // The ends' mass fluxes as the update applies them: both stages' summed.
                let end = |f: usize| (mass_x[f] + kept[0][f]).f64();
                sums.inflow += if first_column { end(0) } else { 0.0 };
                sums.outflow += if last_column { end(nx) } else { 0.0 };
            }
            let cells = self.row(j + GHOST) + GHOST..self.row(j + GHOST) + GHOST + nx;
            let upd = RowUpdate {
                h: &self.st.h[cells.clone()],
                m: &self.st.m[cells.clone()],
                n: &self.st.n[cells.clone()],
                u: &self.u[cells.clone()],
                v: &self.v[cells.clone()],
                s: self.solid_rows[j + GHOST].then(|| &self.s[cells]),
                fx: [mass_x, &fx[1], &fx[2]],
                gy_below: [mass_below, &gb[1], &gb[2]],
                gy_above: [mass_above, &ga[1], &ga[2]],
                first_stage_mass: SECOND_STAGE.then_some(kept),
            };
            // SAFETY: this chunk's cells of row j (the caller's contract).
            let [h, h_lo, m, n, u, v] = unsafe { out.cells(self.row(j + GHOST) + GHOST, nx) };
            let peaks = out.peaks.as_ref().filter(|_| SECOND_STAGE);
            if let Some((p, t)) = peaks.and_then(|p| Some((p, p.times_s[0]?))) {
                // The old state Uⁿ of the row, before the average overwrites it.
                // SAFETY: this chunk's cells of row j, as above.
                unsafe { p.take_row(j, self.x0, [&*h, &*u, &*v], t) };
            }
            let row_out = RowOutput {
                h: &mut *h,
                h_lo,
                m,
                n,
                u: &mut *u,
                v: &mut *v,
                clamp,
                speed: speed.each_mut().map(|x| &mut x[..]),
                activity,
            };
            let row = if c.friction.kappa_is_one {
                kernel::update_row::<R, SECOND_STAGE, true>(c, &upd, row_out)
            } else {
                kernel::update_row::<R, SECOND_STAGE, false>(c, &upd, row_out)
            };
            if let Some((p, t)) = peaks.and_then(|p| Some((p, p.times_s[1]?))) {
                // SAFETY: this chunk's cells of row j, as above.
                unsafe { p.take_row(j, self.x0, [&*h, &*u, &*v], t) };
            }
            self.mark_active_tiles(tiles, j, &activity[..nx]);
            sums.clamp += row.clamp.f64();
            sums.checksum += row.checksum.f64();
            for (m, x) in sums.maxima.iter_mut().zip(row.maxima) {
                *m = m.max(x.f64());
            }
            std::mem::swap(&mut gb, &mut ga);
        }
        sums
    }

    /// Marks the tiles of row j whose cells were not all exactly static in this stage
    /// (`activity` of the chunk's columns; the chunk starts on a tile boundary).
    /// Cheap where the flow moves: a tile already marked is not looked at again, and a
    /// moving tile usually shows it in its first cell.
    #[inline(always)]
    fn mark_active_tiles(&self, tiles: &StaticTiles, j: usize, activity: &[R]) {
        let (first, ty) = (self.x0 / TILE_W, j / TILE_H);
        for (k, cells) in activity.chunks(TILE_W).enumerate() {
            if tiles.is_active(first + k, ty) {
                continue;
            }
            // Not `> 0`: a NaN counts as activity.
            if cells[0] != R::ZERO || kernel::reduce_lanes(cells, R::ZERO, |a, b| a + b) != R::ZERO
            {
                tiles.mark_active(first + k, ty);
            }
        }
    }
}
