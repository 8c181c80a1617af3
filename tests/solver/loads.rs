//! Loads on obstacles and peak fields (issue 12): symmetry of the force on centred symmetric
//! obstacles of every shape, and the peak fields against a naive oracle that takes the
//! maxima of the fields after every step. The exact wall-force case is in `solver_exact.rs`.

use crate::solver_common;

use chuteflow::solver::Solver;
use chuteflow::solver::config::{EndBoundary, InitialState, SolverConfig};
use chuteflow::solver::geometry::Obstacle;
use solver_common::{periodic_box, uniform_flow};

/// Supercritical inflow (35°, Fr 2.35) over a precursor on a 0.6 m × 0.24 m chute of 5 mm
/// cells, onto a block, a circle and a wedge, all centred on y = 0.
fn three_obstacles() -> SolverConfig {
    let (h0, u0) = uniform_flow(35.0, 2.35);
    let mut cfg = periodic_box(35.0, 120, 48, h0, u0);
    cfg.ends = EndBoundary::Open;
    cfg.initial = InitialState::Precursor;
    cfg.numerics.max_time_step_s = None;
    cfg.obstacles = vec![
        Obstacle::Rectangle {
            front_x_m: 0.15,
            center_y_m: 0.0,
            length_m: 0.03,
            width_m: 0.06,
        },
        Obstacle::Circle {
            center_x_m: 0.3,
            center_y_m: 0.0,
            radius_m: 0.03,
        },
        Obstacle::Polygon {
            vertices_m: vec![[0.42, 0.0], [0.48, 0.04], [0.48, -0.04]],
        },
    ];
    cfg
}

/// A mirror-symmetric state gives mirror-symmetric wall fluxes, so the cross-slope forces
/// cancel to f64 round-off of the sums (≈ 1e-16 relative per face); 1e-6 leaves a wide
/// margin while any asymmetry of the face bookkeeping (a missed or doubled face, a wrong
/// sign) shows up at order one.
#[test]
fn centred_symmetric_obstacles_feel_no_cross_slope_force() {
    let mut s = Solver::<f64>::new(&three_obstacles()).unwrap();
    while s.time_s() < 1.6 {
        s.step().unwrap();
    }
    for (k, f) in s.forces().iter().enumerate() {
        eprintln!("obstacle {k}: F = ({:e}, {:e}) N", f.force_x_n, f.force_y_n);
        assert!(f.force_x_n > 1e-4, "obstacle {k} is loaded: {f:?}");
        assert!(
            f.force_y_n.abs() <= 1e-6 * f.force_x_n,
            "obstacle {k}: |F_y| {:e} vs F_x {:e}",
            f.force_y_n,
            f.force_x_n
        );
        let run_up = s.run_up(k).expect("the flow reached every obstacle");
        assert!(
            run_up.at_m[1].abs() < 0.04,
            "run-up beside obstacle {k}: {run_up:?}"
        );
    }
}

/// The peak fields equal the maxima of the fields taken after every step (a naive oracle):
/// the thickness exactly (the same f64 → f32 conversion), the speed to 1e-6 relative (the
/// solver's velocity pass and `fields()` desingularise by the same formula in a different
/// order of operations). Also checked: the times are those of the steps where the maxima
/// occurred. On 1 and 2 threads (the second stage's chunks take the maxima of their own
/// rows), with static-tile skipping on (skipped cells keep a state already counted).
#[test]
fn peak_fields_are_the_maxima_over_every_step() {
    for threads in [1, 2] {
        peak_fields_match_the_oracle(threads);
    }
}

/// The oracle's peak thickness with the current state taken in.
fn h_max_after(s: &Solver<f64>, h_max: &[f32]) -> Vec<f32> {
    let f = s.fields();
    h_max.iter().zip(&f.h).map(|(a, b)| a.max(*b)).collect()
}

fn peak_fields_match_the_oracle(threads: usize) {
    let mut cfg = three_obstacles();
    cfg.cells_x = 60;
    cfg.cells_y = 24;
    cfg.length_m = 0.6;
    cfg.width_m = 0.24;
    let mut s = Solver::<f64>::with_threads(&cfg, threads).unwrap();
    let grain = cfg.material.grain_diameter_m as f32;
    let n = cfg.cells_x * cfg.cells_y;
    let (mut h_max, mut h_time) = (vec![0f32; n], vec![0f32; n]);
    let mut speed_max = vec![0f32; n];
    // The initial state counts (at t = 0), then every state after a step.
    let mut first = true;
    while s.time_s() < 1.2 {
        if !first {
            s.step().unwrap();
        }
        first = false;
        if [7, 8].contains(&s.steps()) {
            // The peaks are read after a step whose state the sweep has not counted yet
            // (one of 7 and 8) as well as after one it has.
            assert_eq!(
                s.peaks().h,
                h_max_after(&s, &h_max),
                "after step {}",
                s.steps()
            );
        }
        let f = s.fields();
        let t = s.time_s() as f32;
        for k in 0..n {
            if f.h[k] > h_max[k] {
                (h_max[k], h_time[k]) = (f.h[k], t);
            }
            let speed = f.u[k].hypot(f.v[k]);
            if f.h[k] >= grain && speed > speed_max[k] {
                speed_max[k] = speed;
            }
        }
    }
    let p = s.peaks();
    assert_eq!(p.h, h_max, "peak thickness");
    assert_eq!(p.h_time, h_time, "time of the peak thickness");
    let mut reached = 0;
    for (k, &oracle) in speed_max.iter().enumerate().take(n) {
        let speed = p.speed_sq[k].sqrt();
        assert!(
            (speed - oracle).abs() <= 1e-6 * oracle.max(1e-6),
            "cell {k}: peak speed {speed} vs oracle {oracle}"
        );
        reached += usize::from(oracle > 0.0);
    }
    assert!(
        reached > n / 2,
        "the flow covered most of the chute: {reached} of {n} cells"
    );
}
