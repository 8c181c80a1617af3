//! The time-stepper: SSP-RK2 (Heun) over Euler stages E(U) = P_dt(U + dt L(U)) with the
//! friction projection P_dt inside every stage (numerics notes §0, §2.3).
//!
//! Storage is structure-of-arrays with two ghost layers on every side, row-major with
//! `stride = cells_x + 4`. A stage is one parallel sweep over row chunks: each chunk walks
//! its rows in order, keeping the y-face fluxes of the face below in a rolling buffer, so
//! every face flux is computed once (plus one face row per chunk).

use rayon::prelude::*;

use super::boundary::Boundaries;
use super::config::{EndBoundary, SolverConfig};
use super::geometry::Grid;
use super::kernel::{self, Coeffs, Faces, FrictionCoeffs, Line, RowUpdate};
use super::material::GRAVITY;
use super::real::Real;
use super::{MassBudget, SolverError};

pub(crate) const GHOST: usize = 2;

/// Padded conserved fields h, hu, hv.
#[derive(Clone)]
pub(crate) struct State<R> {
    pub h: Vec<R>,
    pub m: Vec<R>,
    pub n: Vec<R>,
}

impl<R: Real> State<R> {
    fn zeros(len: usize) -> Self {
        State {
            h: vec![R::ZERO; len],
            m: vec![R::ZERO; len],
            n: vec![R::ZERO; len],
        }
    }
}

/// Per-chunk scratch rows, allocated once.
struct Scratch<R> {
    clamp: Vec<R>,
    /// x-slopes of one row's cells −1 ..= nx, and y-slopes of two rows (rolling).
    sx: [Vec<R>; 3],
    sy: [[Vec<R>; 3]; 2],
    fx: [Vec<R>; 3],
    vx: [Vec<R>; 2],
    gy: [[Vec<R>; 3]; 2],
    vy: [[Vec<R>; 2]; 2],
}

impl<R: Real> Scratch<R> {
    fn new(nx: usize) -> Self {
        let row = |k| vec![R::ZERO; k];
        Scratch {
            clamp: row(nx),
            sx: [row(nx + 2), row(nx + 2), row(nx + 2)],
            sy: [[row(nx), row(nx), row(nx)], [row(nx), row(nx), row(nx)]],
            fx: [row(nx + 1), row(nx + 1), row(nx + 1)],
            vx: [row(nx + 1), row(nx + 1)],
            gy: [[row(nx), row(nx), row(nx)], [row(nx), row(nx), row(nx)]],
            vy: [[row(nx), row(nx)], [row(nx), row(nx)]],
        }
    }
}

/// Sums a stage returns: boundary mass fluxes (per unit dy, already × dt) and clamp volume
/// (per unit cell area).
#[derive(Default, Clone, Copy)]
struct StageSums {
    inflow: f64,
    outflow: f64,
    clamp: f64,
}

impl std::ops::Add for StageSums {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        StageSums {
            inflow: self.inflow + o.inflow,
            outflow: self.outflow + o.outflow,
            clamp: self.clamp + o.clamp,
        }
    }
}

/// The numerical core, generic over the field precision.
pub(crate) struct Engine<R> {
    pub nx: usize,
    pub ny: usize,
    pub stride: usize,
    pub grid: Grid,
    /// U^n (and the SSP-RK2 result written in place).
    pub a: State<R>,
    /// U^1, the first-stage state.
    b: State<R>,
    pub vel_u: Vec<R>,
    pub vel_v: Vec<R>,
    /// Wave speeds |u| + c and |v| + c (scratch of the velocity pass).
    speed: [Vec<R>; 2],
    /// Fluid mask with ghosts: 1 fluid, 0 solid.
    pub mask: Vec<R>,
    /// Per padded row: does it hold a solid cell? Rows without take the unmasked fast path.
    solid_rows: Vec<bool>,
    scratch: Vec<Scratch<R>>,
    chunk_rows: usize,
    pool: rayon::ThreadPool,
    pub bounds: Boundaries,
    base: Coeffs<R>,
    cfl: f64,
    max_dt: Option<f64>,
    nu: f64,
    pub time_s: f64,
    pub steps: u64,
    pub last_dt: f64,
    pub budget: MassBudget,
}

impl<R: Real> Engine<R> {
    pub fn new(cfg: &SolverConfig, solid: &[bool], threads: usize) -> Result<Self, SolverError> {
        let (nx, ny) = (cfg.cells_x, cfg.cells_y);
        let stride = nx + 2 * GHOST;
        let len = stride * (ny + 2 * GHOST);
        let grid = Grid {
            cells_x: nx,
            cells_y: ny,
            dx: cfg.dx(),
            dy: cfg.dy(),
            width_m: cfg.width_m,
        };
        let threads = threads.max(1);
        // Every parallel pass runs on the solver's own pool, so a job uses exactly `threads`
        // threads (a 1-thread pool too: otherwise rayon's global pool would take the passes).
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("chuteflow-solver-{i}"))
            .build()
            .map_err(|e| SolverError::Config(format!("cannot start solver threads: {e}")))?;
        // Several chunks per thread balance the load; each costs one extra face row.
        let chunks = if threads > 1 {
            (threads * 4).min(ny)
        } else {
            1
        };
        let chunk_rows = ny.div_ceil(chunks);
        let chunks = ny.div_ceil(chunk_rows);
        let zeta = cfg.zeta();
        let m = &cfg.material;
        let friction = FrictionCoeffs {
            mu1: R::of(m.mu1()),
            dmu: R::of(m.mu2() - m.mu1()),
            mu3: R::of(m.mu3()),
            beta_over_l: R::of(m.beta / m.friction_length_m),
            inv_l: R::of(1.0 / m.friction_length_m),
            beta_star: R::of(m.beta_star),
            inv_beta_star: R::of(1.0 / m.beta_star),
            gamma: R::of(m.gamma),
            kappa: R::of(m.kappa),
            kappa_is_one: m.kappa == 1.0,
        };
        let nu = if cfg.numerics.viscosity {
            cfg.nu()
        } else {
            0.0
        };
        let base = Coeffs {
            g_normal: R::of(GRAVITY * zeta.cos()),
            g_slope: R::of(if cfg.numerics.sources {
                GRAVITY * zeta.sin()
            } else {
                0.0
            }),
            static_face_switch: cfg.numerics.static_face_switch,
            friction_scale: R::of(if cfg.numerics.sources { 1.0 } else { 0.0 }),
            theta: R::of(cfg.numerics.limiter_theta),
            eps4: R::of(cfg.numerics.desingularisation_m.powi(4)),
            h_dry: R::of(cfg.numerics.dry_thickness_m),
            dt: R::ZERO,
            dt_over_dx: R::ZERO,
            dt_over_dy: R::ZERO,
            inv_dx: R::of(1.0 / grid.dx),
            inv_dy: R::of(1.0 / grid.dy),
            nu: R::of(nu),
            friction,
        };
        let bounds = Boundaries::new(cfg);
        let mut mask = vec![R::ONE; len];
        for j in 0..ny {
            for i in 0..nx {
                if solid[j * nx + i] {
                    mask[(j + GHOST) * stride + i + GHOST] = R::ZERO;
                }
            }
        }
        bounds.fill_mask(&mut mask, nx, ny, stride);
        let solid_rows = mask
            .chunks(stride)
            .map(|row| row.contains(&R::ZERO))
            .collect();
        Ok(Engine {
            solid_rows,
            nx,
            ny,
            stride,
            grid,
            a: State::zeros(len),
            b: State::zeros(len),
            vel_u: vec![R::ZERO; len],
            vel_v: vec![R::ZERO; len],
            speed: [vec![R::ZERO; len], vec![R::ZERO; len]],
            mask,
            scratch: (0..chunks).map(|_| Scratch::new(nx)).collect(),
            chunk_rows,
            pool,
            bounds,
            base,
            cfl: cfg.numerics.cfl,
            max_dt: cfg.numerics.max_time_step_s,
            nu,
            time_s: 0.0,
            steps: 0,
            last_dt: 0.0,
            budget: MassBudget::default(),
        })
    }

    /// Index of interior cell (i, j) in the padded arrays.
    #[inline]
    pub fn idx(&self, i: usize, j: usize) -> usize {
        (j + GHOST) * self.stride + i + GHOST
    }

    /// In-domain volume (m³), f64 sum over fluid cells.
    pub fn volume(&self) -> f64 {
        let mut total = 0.0;
        for j in 0..self.ny {
            let row = &self.a.h[self.idx(0, j)..self.idx(0, j) + self.nx];
            total += row.iter().map(|x| x.f64()).sum::<f64>();
        }
        total * self.grid.dx * self.grid.dy
    }

    /// Ghost cells of `a` at time t, then the velocity pre-pass; returns the wave-speed maxima.
    fn prepare(&mut self, use_b: bool, t: f64) -> Result<[f64; 4], SolverError> {
        let (nx, ny, stride) = (self.nx, self.ny, self.stride);
        let st = if use_b { &mut self.b } else { &mut self.a };
        self.bounds.fill(st, nx, ny, stride, t);
        let st = if use_b { &self.b } else { &self.a };
        let c = self.base;
        let rows = |vu: &mut [R], vv: &mut [R], sx: &mut [R], sy: &mut [R], r: usize| {
            let span = r * stride..(r + 1) * stride;
            let (h, m, n) = (&st.h[span.clone()], &st.m[span.clone()], &st.n[span]);
            if use_b {
                kernel::velocities::<R, false>(&c, h, m, n, vu, vv, sx, sy)
            } else {
                kernel::velocities::<R, true>(&c, h, m, n, vu, vv, sx, sy)
            }
        };
        let (vel_u, vel_v) = (&mut self.vel_u, &mut self.vel_v);
        let [speed_x, speed_y] = &mut self.speed;
        let maxima =
            |a: [R; 4], b: [R; 4]| [a[0].max(b[0]), a[1].max(b[1]), a[2].max(b[2]), a[3] + b[3]];
        let work = || {
            vel_u
                .par_chunks_mut(stride)
                .zip(vel_v.par_chunks_mut(stride))
                .zip(speed_x.par_chunks_mut(stride))
                .zip(speed_y.par_chunks_mut(stride))
                .enumerate()
                .map(|(r, (((vu, vv), sx), sy))| rows(vu, vv, sx, sy, r))
                .reduce(|| [R::ZERO; 4], maxima)
        };
        let m = self.pool.install(work);
        if !m[3].is_finite() {
            return Err(SolverError::NonFinite {
                step: self.steps,
                time_s: self.time_s,
            });
        }
        Ok(m.map(|x| x.f64()))
    }

    /// dt from the CFL condition, the cap and the explicit viscous limit (numerics notes §5).
    fn time_step(&self, maxima: [f64; 4]) -> f64 {
        let [ax, ay, hmax, _] = maxima;
        let g = &self.grid;
        let wave = (ax / g.dx).max(ay / g.dy);
        let mut dt = if wave > 0.0 {
            self.cfl / wave
        } else {
            f64::INFINITY
        };
        if self.nu > 0.0 && hmax > 0.0 {
            dt = dt.min(g.dx.min(g.dy).powi(2) / (4.0 * self.nu * hmax.sqrt()));
        }
        if let Some(cap) = self.max_dt {
            dt = dt.min(cap);
        }
        dt
    }

    /// One SSP-RK2 step, with dt clipped so as not to pass `t_target`. Returns dt.
    pub fn step(&mut self, t_target: f64) -> Result<f64, SolverError> {
        let t = self.time_s;
        let maxima = self.prepare(false, t)?;
        let mut dt = self.time_step(maxima);
        if t_target > t {
            dt = dt.min(t_target - t);
        }
        if !dt.is_finite() || dt <= 1e-12 {
            return Err(SolverError::TimeStepCollapsed {
                step: self.steps,
                time_s: t,
                dt_s: dt,
            });
        }
        let mut c = self.base;
        c.dt = R::of(dt);
        c.dt_over_dx = R::of(dt / self.grid.dx);
        c.dt_over_dy = R::of(dt / self.grid.dy);
        let s1 = self.stage::<false>(&c);
        self.prepare(true, t + dt)?;
        let s2 = self.stage::<true>(&c);
        // SSP-RK2: boundary fluxes and clamps of the two stages count half each.
        let area = self.grid.dx * self.grid.dy;
        if self.bounds.ends == EndBoundary::Open {
            self.budget.inflow_m3 += 0.5 * dt * self.grid.dy * (s1.inflow + s2.inflow);
            self.budget.outflow_m3 += 0.5 * dt * self.grid.dy * (s1.outflow + s2.outflow);
        }
        self.budget.clamp_m3 += area * (0.5 * s1.clamp + 0.5 * s2.clamp);
        self.time_s = t + dt;
        self.steps += 1;
        self.last_dt = dt;
        Ok(dt)
    }

    /// One Euler stage: from `a` into `b` (stage 1) or from `b` into `a`, averaged (stage 2).
    fn stage<const SECOND: bool>(&mut self, c: &Coeffs<R>) -> StageSums {
        let (nx, ny, stride, chunk_rows) = (self.nx, self.ny, self.stride, self.chunk_rows);
        let (input, output) = if SECOND {
            (&self.b, &mut self.a)
        } else {
            (&self.a, &mut self.b)
        };
        let view = View {
            solid_rows: &self.solid_rows,
            st: input,
            u: &self.vel_u,
            v: &self.vel_v,
            s: &self.mask,
            nx,
            stride,
        };
        let interior = GHOST * stride..(ny + GHOST) * stride;
        let span = chunk_rows * stride;
        let out_h = &mut output.h[interior.clone()];
        let out_m = &mut output.m[interior.clone()];
        let out_n = &mut output.n[interior];
        let scratch = &mut self.scratch;
        let work = || {
            out_h
                .par_chunks_mut(span)
                .zip(out_m.par_chunks_mut(span))
                .zip(out_n.par_chunks_mut(span))
                .zip(scratch.par_iter_mut())
                .enumerate()
                .map(|(k, (((oh, om), on), scr))| {
                    let j0 = k * chunk_rows;
                    let rows = oh.len() / stride;
                    view.chunk::<SECOND>(c, scr, j0, rows, oh, om, on)
                })
                .reduce(StageSums::default, |a, b| a + b)
        };
        self.pool.install(work)
    }
}

/// Read-only view of a stage's input.
struct View<'a, R> {
    st: &'a State<R>,
    /// Per padded row: does it contain a solid cell (obstacle or wall ghost)?
    solid_rows: &'a [bool],
    u: &'a [R],
    v: &'a [R],
    s: &'a [R],
    nx: usize,
    stride: usize,
}

impl<R: Real> View<'_, R> {
    /// Start of padded row `r` (r = j + GHOST for interior row j).
    #[inline]
    fn row(&self, r: usize) -> usize {
        r * self.stride
    }

    /// y-slopes of the cells of padded row `pr` (1 ..= ny + 2).
    fn y_slopes(&self, c: &Coeffs<R>, pr: usize, out: &mut [Vec<R>; 3]) {
        let nx = self.nx;
        let at = |r: usize| self.row(r) + GHOST..self.row(r) + GHOST + nx;
        let rows = [at(pr - 1), at(pr), at(pr + 1)];
        let line = Line {
            h: rows.clone().map(|r| &self.st.h[r]),
            n: rows.clone().map(|r| &self.st.n[r]),
            t: rows.clone().map(|r| &self.st.m[r]),
            s: rows.map(|r| &self.s[r]),
        };
        let [a, b, d] = out;
        let out = [&mut a[..], &mut b[..], &mut d[..]];
        if self.solid_rows[pr - 1..=pr + 1].iter().any(|s| *s) {
            kernel::slopes::<R, true>(c.theta, &line, out);
        } else {
            kernel::slopes::<R, false>(c.theta, &line, out);
        }
    }

    /// Convective y-fluxes through the face between padded rows `pr − 1` and `pr`, given
    /// their y-slopes.
    fn y_faces(
        &self,
        c: &Coeffs<R>,
        pr: usize,
        below: &[Vec<R>; 3],
        above: &[Vec<R>; 3],
        out: &mut [Vec<R>; 3],
    ) {
        let nx = self.nx;
        let at = |r: usize| self.row(r) + GHOST..self.row(r) + GHOST + nx;
        let rows = [at(pr - 1), at(pr)];
        let faces = Faces {
            h: rows.clone().map(|r| &self.st.h[r]),
            n: rows.clone().map(|r| &self.st.n[r]),
            t: rows.clone().map(|r| &self.st.m[r]),
            s: rows.map(|r| &self.s[r]),
            slope: [
                below.each_ref().map(|x| &x[..]),
                above.each_ref().map(|x| &x[..]),
            ],
        };
        let [oh, on, ot] = out;
        if self.solid_rows[pr - 1] || self.solid_rows[pr] {
            kernel::face_fluxes::<R, true>(c, &faces, oh, on, ot);
        } else {
            kernel::face_fluxes::<R, false>(c, &faces, oh, on, ot);
        }
    }

    /// Viscous y-fluxes through the face below interior row j.
    fn y_viscous(&self, c: &Coeffs<R>, j: usize, out: &mut [Vec<R>; 2]) {
        let nx = self.nx;
        let at = |r: usize, shift: isize| {
            let start = (self.row(r) + GHOST) as isize + shift;
            start as usize..start as usize + nx
        };
        let (b, a) = (j + 1, j + 2);
        let [om, on] = out;
        kernel::viscous_y(
            c,
            [&self.st.h[at(b, 0)], &self.st.h[at(a, 0)]],
            [&self.u[at(b, 0)], &self.u[at(a, 0)]],
            [&self.v[at(b, 0)], &self.v[at(a, 0)]],
            [&self.v[at(b, -1)], &self.v[at(a, -1)]],
            [&self.v[at(b, 1)], &self.v[at(a, 1)]],
            [&self.s[at(b, 0)], &self.s[at(a, 0)]],
            om,
            on,
        );
    }

    /// Convective and viscous x-fluxes of interior row j; returns the boundary mass fluxes.
    fn x_faces(
        &self,
        c: &Coeffs<R>,
        j: usize,
        sx: &mut [Vec<R>; 3],
        fx: &mut [Vec<R>; 3],
        vx: &mut [Vec<R>; 2],
    ) -> (f64, f64) {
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
            let out = [&mut a[..], &mut b[..], &mut d[..]];
            if masked {
                kernel::slopes::<R, true>(c.theta, &line, out);
            } else {
                kernel::slopes::<R, false>(c.theta, &line, out);
            }
        }
        let faces = Faces {
            h: [1, 2].map(|k| &self.st.h[win(k)]),
            n: [1, 2].map(|k| &self.st.m[win(k)]),
            t: [1, 2].map(|k| &self.st.n[win(k)]),
            s: [1, 2].map(|k| &self.s[win(k)]),
            slope: [
                sx.each_ref().map(|x| &x[..nx + 1]),
                sx.each_ref().map(|x| &x[1..nx + 2]),
            ],
        };
        let [fh, fm, fn_] = fx;
        if masked {
            kernel::face_fluxes::<R, true>(c, &faces, fh, fm, fn_);
        } else {
            kernel::face_fluxes::<R, false>(c, &faces, fh, fm, fn_);
        }
        let up = self.row(j + GHOST + 1);
        let dn = self.row(j + GHOST - 1);
        let [vm, vn] = vx;
        let off = |r: usize, k: usize| r + k..r + k + nx + 1;
        kernel::viscous_x(
            c,
            [&self.st.h[win(1)], &self.st.h[win(2)]],
            [&self.u[win(1)], &self.u[win(2)]],
            [&self.v[win(1)], &self.v[win(2)]],
            [&self.u[off(up, 1)], &self.u[off(up, 2)]],
            [&self.u[off(dn, 1)], &self.u[off(dn, 2)]],
            [&self.s[win(1)], &self.s[win(2)]],
            vm,
            vn,
        );
        (fh[0].f64(), fh[nx].f64())
    }

    /// Processes `rows` interior rows from `j0`, writing into the chunk's output rows.
    #[allow(clippy::too_many_arguments)]
    fn chunk<const SECOND: bool>(
        &self,
        c: &Coeffs<R>,
        scr: &mut Scratch<R>,
        j0: usize,
        rows: usize,
        oh: &mut [R],
        om: &mut [R],
        on: &mut [R],
    ) -> StageSums {
        let (nx, stride) = (self.nx, self.stride);
        let mut sums = StageSums::default();
        let Scratch {
            clamp,
            sx,
            sy,
            fx,
            vx,
            gy,
            vy,
        } = scr;
        let (below, above) = gy.split_at_mut(1);
        let (mut gb, mut ga) = (&mut below[0], &mut above[0]);
        let (vbelow, vabove) = vy.split_at_mut(1);
        let (mut vb, mut va) = (&mut vbelow[0], &mut vabove[0]);
        let (slo, shi) = sy.split_at_mut(1);
        let (mut ys_lo, mut ys_hi) = (&mut slo[0], &mut shi[0]);
        // Interior row j is padded row j + 2; the face below it lies between padded rows
        // j + 1 and j + 2, and each row's y-slopes serve the faces below and above it.
        self.y_slopes(c, j0 + 1, ys_lo);
        self.y_slopes(c, j0 + 2, ys_hi);
        self.y_faces(c, j0 + 2, ys_lo, ys_hi, gb);
        self.y_viscous(c, j0, vb);
        for r in 0..rows {
            let j = j0 + r;
            std::mem::swap(&mut ys_lo, &mut ys_hi);
            self.y_slopes(c, j + 3, ys_hi);
            self.y_faces(c, j + 3, ys_lo, ys_hi, ga);
            self.y_viscous(c, j + 1, va);
            let (fin, fout) = self.x_faces(c, j, sx, fx, vx);
            sums.inflow += fin;
            sums.outflow += fout;
            let cells = self.row(j + GHOST) + GHOST..self.row(j + GHOST) + GHOST + nx;
            let upd = RowUpdate {
                h: &self.st.h[cells.clone()],
                m: &self.st.m[cells.clone()],
                n: &self.st.n[cells.clone()],
                u: &self.u[cells.clone()],
                v: &self.v[cells.clone()],
                s: &self.s[cells],
                fx: [&fx[0], &fx[1], &fx[2]],
                gy_below: [&gb[0], &gb[1], &gb[2]],
                gy_above: [&ga[0], &ga[1], &ga[2]],
                vx: [&vx[0], &vx[1]],
                vy_below: [&vb[0], &vb[1]],
                vy_above: [&va[0], &va[1]],
            };
            let out = r * stride + GHOST..r * stride + GHOST + nx;
            let (oh, om, on) = (&mut oh[out.clone()], &mut om[out.clone()], &mut on[out]);
            let clamped = if c.friction.kappa_is_one {
                kernel::update_row::<R, SECOND, true>(c, &upd, oh, om, on, clamp)
            } else {
                kernel::update_row::<R, SECOND, false>(c, &upd, oh, om, on, clamp)
            };
            sums.clamp += clamped.f64();
            std::mem::swap(&mut gb, &mut ga);
            std::mem::swap(&mut vb, &mut va);
        }
        sums
    }
}
