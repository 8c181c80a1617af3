//! Block-structured refinement (`solver/refine/`): a patch over the whole grid is the
//! uniform fine grid bit for bit; volume telescopes across coarse–fine faces to f64
//! round-off with a front crossing them (f32 and f64 fields); a static layer across a
//! coarse–fine face stays exactly static; a 1-D dam break (Ritter) and the bore reflected
//! from a wall ((7.14)) through a patch are no worse than the uniform coarse grid and as
//! good as the uniform fine grid there.

use crate::solver_common;

use chuteflow::solver::config::{CellRect, EndBoundary, InitialState, SolverConfig};
use chuteflow::solver::{Real, Solver};
use solver_common::{periodic_box, uniform_flow};

fn rect(i0: usize, j0: usize, i1: usize, j1: usize) -> CellRect {
    CellRect { i0, j0, i1, j1 }
}

/// A periodic box of nx × ny cells of 5 mm with a moving, non-uniform flow: a thickness
/// bump travelling downslope across the box.
fn bump_box(nx: usize, ny: usize) -> SolverConfig {
    let (h0, u0) = uniform_flow(35.0, 1.5);
    let mut cfg = periodic_box(35.0, nx, ny, h0, u0);
    let n = nx * ny;
    let h = (0..n)
        .map(|c| {
            let (i, j) = ((c % nx) as f64, (c / nx) as f64);
            let r2 = ((i - 0.25 * nx as f64) / 4.0).powi(2) + ((j - 0.5 * ny as f64) / 3.0).powi(2);
            h0 * (1.0 + 2.0 * (-r2).exp())
        })
        .collect();
    cfg.initial = InitialState::Fields {
        h,
        u: vec![u0; n],
        v: vec![0.05 * u0; n],
    };
    cfg
}

/// A patch covering the whole grid steps exactly as the uniform grid of twice the cells
/// each way, with the time step fixed by the cap: under a cap of 1.5 × the fine grid's CFL
/// step the patch takes two sub-steps of half the cap per base step, and its fields after
/// 200 base steps are those of 400 fine steps at half the cap; under a cap that the fine
/// CFL step allows it takes one sub-step, and after 200 base steps they are those of 200
/// fine steps at the cap. Bit for bit, f32 and f64. Tolerance zero: the patch is the same
/// engine with the same boundaries and states; only the base level above it is extra.
#[test]
fn whole_grid_patch_is_the_uniform_fine_grid() {
    fn run<R: Real>() {
        let (nx, ny) = (24, 12);
        let mut cfg = bump_box(nx, ny);
        // The uniform fine grid with the base cells' initial fields.
        let mut fine = cfg.clone();
        (fine.cells_x, fine.cells_y) = (2 * nx, 2 * ny);
        if let InitialState::Fields { h, u, v } = &cfg.initial {
            let inject = |f: &Vec<f64>| -> Vec<f64> {
                (0..4 * nx * ny)
                    .map(|c| f[(c / (2 * nx)) / 2 * nx + (c % (2 * nx)) / 2])
                    .collect()
            };
            fine.initial = InitialState::Fields {
                h: inject(h),
                u: inject(u),
                v: inject(v),
            };
        }
        fine.numerics.max_time_step_s = None;
        let fine_cfl_s = Solver::<R>::with_threads(&fine, 1).unwrap().step().unwrap();
        cfg.refinement = vec![rect(0, 0, nx, ny)];
        for (cap_s, sub_steps) in [(1.5 * fine_cfl_s, 2), (0.5 * fine_cfl_s, 1)] {
            cfg.numerics.max_time_step_s = Some(cap_s);
            fine.numerics.max_time_step_s = Some(cap_s / sub_steps as f64);
            let mut refined = Solver::<R>::with_threads(&cfg, 2).unwrap();
            let mut uniform = Solver::<R>::with_threads(&fine, 2).unwrap();
            refined.run_steps(200).unwrap();
            uniform.run_steps(200 * sub_steps).unwrap();
            let name = format!("{}, {sub_steps} sub-steps", R::NAME);
            let (a, b) = (refined.patch_fields(0).unwrap(), uniform.fields());
            assert_eq!(a.h, b.h, "{name}: thickness");
            assert_eq!(a.u, b.u, "{name}: u");
            assert_eq!(a.v, b.v, "{name}: v");
            // The sub-steps taken: the updates of the base and the fine cells.
            let updates = 200 * (nx * ny + sub_steps as usize * 4 * nx * ny) as u64;
            assert_eq!(refined.cell_updates(), updates, "{name}");
            // Still moving: the comparison was made on flow.
            assert!(b.static_mask.contains(&0.0));
        }
    }
    run::<f32>();
    run::<f64>();
}

/// Volume over 10⁴ base steps with the bump crossing a patch (periodic box, so it crosses
/// each of its x-edges several times): |ΔV|/V ≤ 1e-12 in f32 and f64, the bound
/// and the uniform grid's (10⁴ steps of f64 round-off, ~1e-16 each, stay well below it).
#[test]
fn volume_telescopes_across_coarse_fine_faces() {
    fn run<R: Real>() -> f64 {
        let (nx, ny) = (48, 16);
        let mut cfg = bump_box(nx, ny);
        cfg.refinement = vec![rect(18, 4, 34, 12)];
        let mut s = Solver::<R>::with_threads(&cfg, 2).unwrap();
        let before = s.mass_budget();
        s.run_steps(10_000).unwrap();
        let b = s.mass_budget();
        let rel = (b.in_domain_m3 - before.in_domain_m3 - b.clamp_m3).abs() / before.in_domain_m3;
        eprintln!(
            "{}: relative volume change {rel:e} over 10^4 steps (clamp {:e} m3, t = {:.3} s)",
            R::NAME,
            b.clamp_m3,
            s.time_s()
        );
        assert!(rel <= 1e-12, "{}: relative volume change {rel:e}", R::NAME);
        assert!(s.fields().static_mask.contains(&0.0));
        rel
    }
    run::<f32>();
    run::<f64>();
}

/// A uniform 1.40 mm layer at 35° (below h_start = 1.469 mm) across the four edges of a
/// patch stays exactly at rest for 10⁴ steps: every momentum zero and every thickness
/// unchanged, on both levels (tolerance zero: the ghost interpolation, the time
/// interpolation and the registers reproduce a uniform static layer exactly).
#[test]
fn static_layer_across_a_patch_edge_stays_exactly_static() {
    for threads in [1, 2] {
        let mut cfg = periodic_box(35.0, 32, 16, 1.40e-3, 0.0);
        cfg.refinement = vec![rect(8, 4, 20, 12)];
        let mut s = Solver::<f32>::with_threads(&cfg, threads).unwrap();
        let h_before = s.fields().h;
        let fine_before = s.patch_fields(0).unwrap().h;
        s.run_steps(10_000).unwrap();
        assert!(s.all_static(), "base grid moved");
        let (f, p) = (s.fields(), s.patch_fields(0).unwrap());
        assert_eq!(f.h, h_before, "base thickness changed");
        assert_eq!(p.h, fine_before, "patch thickness changed");
        assert!(p.u.iter().chain(&p.v).all(|x| *x == 0.0), "patch moved");
        assert!(
            s.skipped_cell_steps() > 0,
            "static tiles are skipped on both levels"
        );
    }
}

fn g_normal() -> f64 {
    9.81 * 35f64.to_radians().cos()
}

/// Ritter's solution for a dam at x0 holding depth h_l over a dry bed, at time t.
fn ritter(x: f64, t: f64, x0: f64, h_l: f64) -> f64 {
    let c0 = (g_normal() * h_l).sqrt();
    let xi = (x - x0) / t;
    if xi <= -c0 {
        h_l
    } else if xi < 2.0 * c0 {
        (2.0 * c0 - xi).powi(2) / (9.0 * g_normal())
    } else {
        0.0
    }
}

/// The frictionless, inviscid 1-D dam break of `tests/solver_exact.rs` (walls at the ends,
/// 40 periodic rows) on `nx` cells, refined over the base columns `patch` if given.
fn dam_break(nx: usize, patch: Option<(usize, usize)>) -> SolverConfig {
    let ny = 40;
    let (length, x0, h_l) = (2.0, 1.0, 0.01);
    let mut cfg = periodic_box(35.0, nx, ny, 0.0, 0.0);
    cfg.length_m = length;
    cfg.width_m = ny as f64 * length / nx as f64;
    cfg.ends = EndBoundary::Wall;
    cfg.numerics.sources = false;
    cfg.numerics.viscosity = false;
    cfg.numerics.max_time_step_s = None;
    cfg.numerics.precursor_thickness_m = 0.0;
    let dx = length / nx as f64;
    let row: Vec<f64> = (0..nx)
        .map(|i| if (i as f64 + 0.5) * dx < x0 { h_l } else { 0.0 })
        .collect();
    let h: Vec<f64> = (0..ny).flat_map(|_| row.clone()).collect();
    cfg.initial = InitialState::Fields {
        u: vec![0.0; h.len()],
        v: vec![0.0; h.len()],
        h,
    };
    cfg.refinement = patch
        .map(|(i0, i1)| vec![rect(i0, 3, i1, ny - 3)])
        .unwrap_or_default();
    cfg
}

/// L1 error of h on a middle row (relative to h_l · length of the window) over x in
/// [x_lo, x_hi] at t = 0.6 s: of the composite solution (fine cells in the patch).
fn dam_break_error(cfg: &SolverConfig, window: [f64; 2]) -> f64 {
    let (t_end, x0, h_l) = (0.6, 1.0, 0.01);
    let mut s = Solver::<f64>::new(cfg).unwrap();
    while s.time_s() < t_end - 1e-12 {
        s.step_until(t_end).unwrap();
    }
    let j = cfg.cells_y / 2;
    let dx = cfg.length_m / cfg.cells_x as f64;
    let in_window = |x: f64| (window[0]..window[1]).contains(&x);
    let f = s.fields();
    let mut err = 0.0;
    for i in 0..cfg.cells_x {
        let x = (i as f64 + 0.5) * dx;
        let patch = cfg.refinement.first().filter(|r| r.contains(i, j));
        if let Some(r) = patch {
            let p = s.patch_fields(0).unwrap();
            let fj = 2 * (j - r.j0);
            for a in 0..2 {
                let fx = x - 0.25 * dx + 0.5 * dx * a as f64;
                let fi = 2 * (i - r.i0) + a;
                if in_window(fx) {
                    err += 0.5
                        * dx
                        * (p.h[fj * p.cells_x + fi] as f64 - ritter(fx, t_end, x0, h_l)).abs();
                }
            }
        } else if in_window(x) {
            err += dx * (f.h[j * cfg.cells_x + i] as f64 - ritter(x, t_end, x0, h_l)).abs();
        }
    }
    err / (h_l * (window[1] - window[0]))
}

/// The dam break's rarefaction and front (x from 0.83 to 1.34 m at t = 0.6 s) inside a
/// patch over x in [0.6, 1.6] m (rows 3 .. 37 of 40, so that the coarse rows beside it
/// reach the middle row only through ~17 coarse cells): the L1 error over [0.65, 1.55] m is
/// no worse than the uniform coarse grid's and within 1 % of the uniform fine grid's
/// (measured: 5.6592e-3 against 5.6595e-3 fine and 1.0819e-2 coarse). With the patch over
/// [0.6, 1.2] m the front crosses its edge into the base grid: the error over the window is
/// still below the coarse grid's.
#[test]
fn dam_break_through_a_patch() {
    let nx = 100;
    let window = [0.65, 1.55];
    let coarse = dam_break_error(&dam_break(nx, None), window);
    let fine = dam_break_error(&dam_break(2 * nx, None), window);
    let refined = dam_break_error(&dam_break(nx, Some((30, 80))), window);
    eprintln!(
        "L1 error in the window: coarse {coarse:.4e}, refined {refined:.4e}, fine {fine:.4e}"
    );
    assert!(
        refined <= coarse,
        "refined {refined:e} vs coarse {coarse:e}"
    );
    assert!(
        refined <= 1.01 * fine,
        "refined {refined:e} vs fine {fine:e}"
    );
    let crossing = dam_break_error(&dam_break(nx, Some((30, 60))), window);
    eprintln!("front crossing the patch edge: refined {crossing:.4e}");
    assert!(
        crossing <= coarse,
        "crossing {crossing:e} vs coarse {coarse:e}"
    );
}

/// A refined run resumed from a checkpoint steps exactly as the run that went on: base and
/// patch fields and the patch's peak fields bit for bit after 150 + 150 steps (the
/// checkpoint carries the patches' fine states and peak fields after the base grid's
/// fields and peaks, and the base grid's wave-speed maxima as the reflux and averaging down
/// widened them), with CFL-limited steps and under a cap.
#[test]
fn refined_checkpoint_resumes_bit_for_bit() {
    for cap in [None, Some(2e-5)] {
        let mut cfg = bump_box(48, 16);
        cfg.numerics.max_time_step_s = cap;
        cfg.refinement = vec![rect(18, 4, 34, 12)];
        let mut a = Solver::<f32>::with_threads(&cfg, 2).unwrap();
        a.run_steps(150).unwrap();
        let (state, bytes) = a.save();
        let mut b = Solver::<f32>::with_threads(&cfg, 2).unwrap();
        b.restore(&state, &bytes).unwrap();
        a.run_steps(150).unwrap();
        b.run_steps(150).unwrap();
        assert_eq!(a.fields(), b.fields(), "{cap:?}");
        assert_eq!(a.patch_fields(0), b.patch_fields(0), "{cap:?}");
        assert_eq!(
            a.finest_peaks(),
            b.finest_peaks(),
            "{cap:?}: the patch's peak fields"
        );
        assert_eq!(a.time_s(), b.time_s());
        // Two sub-steps per CFL-limited base step, one under the cap (which the fine grid's
        // CFL step allows), counted on across the restore.
        let (base, fine) = (48 * 16, 4 * 16 * 8);
        let sub_steps = if cap.is_some() { 1 } else { 2 };
        assert_eq!(
            a.cell_updates(),
            300 * (base + sub_steps * fine) as u64,
            "{cap:?}"
        );
        assert_eq!(a.cell_updates(), b.cell_updates());
        // A checkpoint of another length is refused.
        assert!(b.restore(&state, &bytes[..bytes.len() - 8]).is_err());
        // One made before the patches' peak fields were kept (16 bytes per fine cell)
        // restores them as zero.
        b.restore(&state, &bytes[..bytes.len() - 16 * fine])
            .unwrap();
    }
}

/// One thread, two and three agree bit for bit on a refined grid, whose patch's averaging
/// down is shared among the base grid's team in blocks of rows (`Engine::set_cells`; 28
/// patch rows make 4 blocks): base and patch fields and time after 200 base steps.
#[test]
fn refined_runs_agree_on_any_number_of_threads() {
    let mut cfg = bump_box(48, 40);
    cfg.refinement = vec![rect(10, 6, 34, 34)];
    let run = |threads| {
        let mut s = Solver::<f32>::with_threads(&cfg, threads).unwrap();
        s.run_steps(200).unwrap();
        (s.fields(), s.patch_fields(0), s.time_s())
    };
    let one = run(1);
    assert!(one.2 > 0.0);
    for threads in [2, 3] {
        assert!(run(threads) == one, "{threads} threads part from one");
    }
}

/// The stream of `exact.rs`'s reflected-shock test (h0 = 2.6 mm, Fr 2.35, frictionless,
/// inviscid) into a full-width wall at x = 0.9 m on `nx` cells over 1 m (40 periodic rows),
/// refined over the base columns `patch` (rows 3 .. 37) if given; the L1 error of h on a
/// middle row over x in `window` at `t_end` (s) against the exact bore of (7.14) (h0
/// upstream of x = 0.9 − S t, h1 behind it), relative to h1 · the window's length.
fn reflected_bore_error(
    nx: usize,
    patch: Option<(usize, usize)>,
    t_end: f64,
    window: [f64; 2],
) -> f64 {
    let (ny, wall_x) = (40, 0.9);
    let g = g_normal();
    let (h0, fr0) = (2.6e-3, 2.35);
    let u0 = fr0 * (g * h0).sqrt();
    let (speed, h1) = crate::exact::reflected_shock(h0, u0);
    let mut cfg = periodic_box(35.0, nx, ny, h0, u0);
    cfg.length_m = 1.0;
    cfg.width_m = ny as f64 / nx as f64;
    cfg.ends = EndBoundary::Open;
    cfg.numerics.sources = false;
    cfg.numerics.viscosity = false;
    cfg.numerics.max_time_step_s = None;
    cfg.initial = InitialState::UniformFlow;
    cfg.obstacles = vec![chuteflow::solver::geometry::Obstacle::Rectangle {
        front_x_m: wall_x,
        center_y_m: 0.0,
        length_m: 0.05,
        width_m: 2.0,
    }];
    cfg.refinement = patch
        .map(|(i0, i1)| vec![rect(i0, 3, i1, ny - 3)])
        .unwrap_or_default();
    let mut s = Solver::<f64>::new(&cfg).unwrap();
    while s.time_s() < t_end - 1e-12 {
        s.step_until(t_end).unwrap();
    }
    let exact = |x: f64| if x < wall_x - speed * t_end { h0 } else { h1 };
    let j = ny / 2;
    let dx = 1.0 / nx as f64;
    let in_window = |x: f64| (window[0]..window[1]).contains(&x);
    let f = s.fields();
    let mut err = 0.0;
    for i in 0..nx {
        let x = (i as f64 + 0.5) * dx;
        match cfg.refinement.first().filter(|r| r.contains(i, j)) {
            Some(r) => {
                let p = s.patch_fields(0).unwrap();
                let fj = 2 * (j - r.j0);
                for a in 0..2 {
                    let fx = x - 0.25 * dx + 0.5 * dx * a as f64;
                    let h = p.h[fj * p.cells_x + 2 * (i - r.i0) + a] as f64;
                    if in_window(fx) {
                        err += 0.5 * dx * (h - exact(fx)).abs();
                    }
                }
            }
            None if in_window(x) => err += dx * (f.h[j * nx + i] as f64 - exact(x)).abs(),
            None => {}
        }
    }
    err / (h1 * (window[1] - window[0]))
}

/// The bore reflected from the wall (speed S = 0.14 m/s upstream) inside a patch over
/// x in [0.6, 0.97] m (the wall and its obstacle inside too): at t = 1.5 s (bore at
/// ~0.69 m) the L1 error over [0.62, 0.895] m is no worse than the uniform fine grid's
/// (1 % allowed, as for the dam break; measured 9.015e-3 against 9.150e-3 fine and
/// 1.514e-2 coarse); at t = 2.6 s it has crossed the patch's upstream edge into the base
/// grid (at ~0.53 m) and the error over [0.4, 0.895] m is no worse than the uniform coarse
/// grid's and within 2 % of the fine grid's (measured 5.735e-3 against 5.717e-3 fine and
/// 1.034e-2 coarse: the bore keeps its fine-grid profile through the coarse–fine face).
#[test]
fn reflected_bore_through_a_patch() {
    let nx = 100;
    let patch = Some((60, 97));
    let inside = [0.62, 0.895];
    let coarse = reflected_bore_error(nx, None, 1.5, inside);
    let fine = reflected_bore_error(2 * nx, None, 1.5, inside);
    let refined = reflected_bore_error(nx, patch, 1.5, inside);
    eprintln!("bore in the patch: L1 coarse {coarse:.4e}, refined {refined:.4e}, fine {fine:.4e}");
    assert!(
        refined <= 1.01 * fine,
        "refined {refined:e} vs fine {fine:e}"
    );
    assert!(
        refined <= coarse,
        "refined {refined:e} vs coarse {coarse:e}"
    );
    let beyond = [0.4, 0.895];
    let coarse = reflected_bore_error(nx, None, 2.6, beyond);
    let fine = reflected_bore_error(2 * nx, None, 2.6, beyond);
    let refined = reflected_bore_error(nx, patch, 2.6, beyond);
    eprintln!(
        "bore past the patch: L1 coarse {coarse:.4e}, refined {refined:.4e}, fine {fine:.4e}"
    );
    assert!(
        refined <= coarse,
        "refined {refined:e} vs coarse {coarse:e}"
    );
    assert!(
        refined <= 1.02 * fine,
        "refined {refined:e} vs fine {fine:e}"
    );
}
