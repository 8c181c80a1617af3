//! Loads, run-up and peak fields of a refined run are read on the finest level that holds
//! the obstacle (`solver/readings.rs`, `solver/refine/read.rs`): with a patch over the whole
//! grid they are the uniform fine grid's bit for bit; with a patch around the obstacle the
//! steady force and the run-up are within a few per cent of the uniform fine grid's, closer
//! than the uniform coarse grid's.

use crate::solver_common;

use chuteflow::solver::config::{CellRect, EndBoundary, InitialState, SolverConfig};
use chuteflow::solver::geometry::Obstacle;
use chuteflow::solver::{Real, Solver};
use solver_common::{periodic_box, uniform_flow};

/// Supercritical inflow (35°, Fr 2.35) over a precursor onto a 1.5 × 3 cm block centred on
/// a chute of `nx` × `ny` cells of `5 mm × scale`, 0.3 m × 0.12 m for scale 1.
fn block_chute(nx: usize, ny: usize, scale: f64) -> SolverConfig {
    let (h0, u0) = uniform_flow(35.0, 2.35);
    let mut cfg = periodic_box(35.0, nx, ny, h0, u0);
    (cfg.length_m, cfg.width_m) = (nx as f64 * 5e-3 * scale, ny as f64 * 5e-3 * scale);
    cfg.ends = EndBoundary::Open;
    cfg.periodic_sides = false;
    cfg.initial = InitialState::Precursor;
    cfg.numerics.max_time_step_s = None;
    cfg.obstacles = vec![Obstacle::Rectangle {
        front_x_m: 0.6 * cfg.length_m - 0.015,
        center_y_m: 0.0,
        length_m: 0.015,
        width_m: 0.03,
    }];
    cfg
}

/// Runs `s` to `t_end` (s).
fn run_to<R: Real>(s: &mut Solver<R>, t_end: f64) {
    while s.time_s() < t_end - 1e-12 {
        s.step_until(t_end).unwrap();
    }
}

/// A patch over the whole grid of a 40 × 16 chute (the block at x = 0.105 m) steps as the
/// uniform 80 × 32 grid (steps fixed by a 2e-4 s cap on both, which the fine grid's CFL
/// step allows: one patch sub-step per base step): after 0.5 s (2 500 steps) its force and
/// peak force, the run-up (thickness and where), the peak fields on the finest grid and
/// the flow diagnostics on the finest grid are the uniform fine run's bit for bit, in f32
/// and f64. Tolerance zero: the same engine, wall faces and peak sweeps run on the same
/// states. The peak force's time may differ by f64 round-off of the clock (1e-12 s
/// allowed). Two sub-steps per base step are held to the uniform fine grid bit for bit by
/// `refinement::whole_grid_patch_is_the_uniform_fine_grid`.
#[test]
fn whole_grid_patch_reads_the_uniform_fine_loads() {
    fn run<R: Real>() {
        let (nx, ny) = (40, 16);
        let mut cfg = block_chute(nx, ny, 1.0);
        cfg.numerics.max_time_step_s = Some(2e-4);
        let mut fine = block_chute(2 * nx, 2 * ny, 0.5);
        fine.numerics.max_time_step_s = Some(2e-4);
        cfg.refinement = vec![CellRect {
            i0: 0,
            j0: 0,
            i1: nx,
            j1: ny,
        }];
        let mut refined = Solver::<R>::with_threads(&cfg, 2).unwrap();
        let mut uniform = Solver::<R>::with_threads(&fine, 2).unwrap();
        assert_eq!(refined.obstacle_levels(), &[Some(0)]);
        refined.run_steps(2_500).unwrap();
        uniform.run_steps(2_500).unwrap();
        let name = R::NAME;
        assert!(
            uniform.forces()[0].force_x_n > 0.0,
            "{name}: the block is loaded"
        );
        assert_eq!(refined.forces(), uniform.forces(), "{name}: force");
        let (a, b) = (refined.peak_forces()[0], uniform.peak_forces()[0]);
        assert_eq!(
            [a.force_x_n, a.force_y_n],
            [b.force_x_n, b.force_y_n],
            "{name}: peak"
        );
        assert!(
            (a.time_s - b.time_s).abs() < 1e-12,
            "{name}: {a:?} vs {b:?}"
        );
        assert_eq!(refined.run_up(0), uniform.run_up(0), "{name}: run-up");
        assert!(uniform.run_up(0).is_some());
        let peaks = refined.finest_peaks().unwrap();
        assert_eq!(peaks, *uniform.peaks(), "{name}: peak fields");
        let (f, ctx) = (
            refined.finest_fields().unwrap(),
            refined.finest_diagnostics_context().unwrap(),
        );
        let flow = chuteflow::solver::diagnostics::flow(&f, &ctx);
        let flow_uniform =
            chuteflow::solver::diagnostics::flow(&uniform.fields(), &uniform.diagnostics_context());
        assert_eq!(flow, flow_uniform, "{name}: flow diagnostics");
    }
    run::<f32>();
    run::<f64>();
}

/// The 60 × 24 chute (5 mm cells, the block at x = 0.165 m) refined by a patch of base cells
/// 15–45 × 4–20 around the block, against the uniform 120 × 48 and 60 × 24 grids, at 1.0 s
/// (steady: the bow shock and dead zone formed by ~0.4 s), CFL-limited steps, f64: the
/// steady force within 4.5 % of the fine grid's and closer than the coarse grid's, the peak
/// force within 7 % and the run-up within 3.5 %, each at most half the coarse grid's error.
/// The steady force is the static pile's that the impact left (docs/validation.md, "The
/// default numerics"), and the refined run's impact comes through the 5 mm base cells: it
/// keeps to the fine grid's less tightly than the flow's peak and run-up do.
#[test]
fn patch_around_the_block_reads_the_fine_loads() {
    let read = |cfg: &SolverConfig| {
        let mut s = Solver::<f64>::with_threads(cfg, 2).unwrap();
        run_to(&mut s, 1.0);
        (s.forces()[0], s.peak_forces()[0], s.run_up(0).unwrap())
    };
    let coarse_cfg = block_chute(60, 24, 1.0);
    let mut refined_cfg = coarse_cfg.clone();
    refined_cfg.refinement = vec![CellRect {
        i0: 15,
        j0: 4,
        i1: 45,
        j1: 20,
    }];
    let (coarse, refined, fine) = (
        read(&coarse_cfg),
        read(&refined_cfg),
        read(&block_chute(120, 48, 0.5)),
    );
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    eprintln!(
        "steady F_x (N): coarse {:.5e}, refined {:.5e}, fine {:.5e}",
        coarse.0.force_x_n, refined.0.force_x_n, fine.0.force_x_n
    );
    eprintln!(
        "peak F_x (N): coarse {:.5e}, refined {:.5e}, fine {:.5e}",
        coarse.1.force_x_n, refined.1.force_x_n, fine.1.force_x_n
    );
    eprintln!(
        "run-up (mm): coarse {:.4} at {:?}, refined {:.4} at {:?}, fine {:.4} at {:?}",
        1e3 * coarse.2.thickness_m,
        coarse.2.at_m,
        1e3 * refined.2.thickness_m,
        refined.2.at_m,
        1e3 * fine.2.thickness_m,
        fine.2.at_m
    );
    let steady = rel(refined.0.force_x_n, fine.0.force_x_n);
    let peak = rel(refined.1.force_x_n, fine.1.force_x_n);
    let run_up = rel(refined.2.thickness_m, fine.2.thickness_m);
    eprintln!("refined vs fine: steady {steady:.2e}, peak {peak:.2e}, run-up {run_up:.2e}");
    // Measured: 3.9 %, 5.5 % and 2.4 % (coarse: 6.8 %, 14 %, 6.4 %); before the floor for
    // rest (`kernel::update::REST_SPEED_M_S`) 2.0 %, 5.5 %, 2.4 % (coarse 9.7 %, 14 %,
    // 5.8 %). The rest is the base grid's: the front and the flow reach the patch through
    // 5 mm cells.
    let coarse_err = [
        rel(coarse.0.force_x_n, fine.0.force_x_n),
        rel(coarse.1.force_x_n, fine.1.force_x_n),
        rel(coarse.2.thickness_m, fine.2.thickness_m),
    ];
    for ((what, err, tol, share), coarse) in [
        ("steady force", steady, 0.045, 1.0),
        ("peak force", peak, 0.07, 0.5),
        ("run-up", run_up, 0.035, 0.5),
    ]
    .into_iter()
    .zip(coarse_err)
    {
        assert!(err <= tol, "{what}: {err:e} from the fine grid's");
        assert!(err <= share * coarse, "{what}: {err:e}, coarse {coarse:e}");
    }
}
