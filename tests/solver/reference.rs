//! The fast path against a plain reference: `Solver::<f64>` (one and two threads, static-tile
//! skipping on and off) and the cell-by-cell f64 implementation of the same scheme in
//! `solver_reference/` (limiter with the wall treatment, KT central fluxes with
//! desingularised face velocities and the static-face switch, viscous stresses, gravity and
//! the hysteretic friction projection, SSP-RK2, ghost cells of every boundary kind), step by
//! step from non-trivial fields: smooth non-uniform h, u, v, cells at rest (thick ones that
//! may yield, a thin layer that holds), dry cells, and an obstacle.
//!
//! Tolerance: 1e-12 of each field's largest magnitude (and of dt and the budgets). The two
//! implementations evaluate the same formulas in different orders (one division for both
//! sides' desingularisation, the friction law's one-division closed form, flux differences
//! pre-multiplied by dt/dx), so a cell differs by a few ulps of the terms that enter it,
//! ~1e-16 of the field's scale, carried over the stages and steps with a factor ~1 (the
//! scheme is stable at CFL 0.25): measured ≤ 3e-15 over the six steps here. A different
//! discretisation differs at O(dt |∂L|) ≳ 1e-6 of the scale: the test can fail.
//! `a_changed_scheme_is_detected` checks that the reference with θ = 1.49 instead of 1.5,
//! without the static-face switch, with h_ε doubled or ν 1 % larger is 3e-5 to 2e-3 off.

#[path = "reference_impl/mod.rs"]
mod naive;
use crate::solver_common;

use chuteflow::solver::config::{Drainage, EndBoundary, InitialState, SolverConfig};
use chuteflow::solver::geometry::Obstacle;
use chuteflow::solver::{MassBudget, Solver};
use naive::{Cell, Field, Scheme};
use solver_common::{periodic_box, uniform_flow};

const NX: usize = 112;
const NY: usize = 24;
/// Steps compared: skipping starts on the second (the first finds the quiet tiles).
const STEPS: usize = 6;
const TOLERANCE: f64 = 1e-12;

/// (h, u, v) at cell (i, j): a flowing layer (≈ 4 mm, 0.3 m/s, smooth in x and y) over the
/// first 36 columns that tapers to a static thin layer (≈ 0.1 mm, non-uniform) beyond, with a
/// thick patch at rest in the flow, and dry patches in the flow and in the thin layer.
fn initial(i: usize, j: usize) -> (f64, f64, f64) {
    use std::f64::consts::{PI, TAU};
    let (x, y) = ((i as f64 + 0.5) / NX as f64, (j as f64 + 0.5) / NY as f64);
    let in_box =
        |i0: usize, i1: usize, j0: usize, j1: usize| (i0..i1).contains(&i) && (j0..j1).contains(&j);
    if in_box(20, 25, 2, 6) || in_box(70, 75, 10, 14) {
        return (0.0, 0.0, 0.0);
    }
    if i >= 36 {
        return (
            1e-4 * (1.0 + 0.3 * (TAU * y).sin() * (PI * x).sin()),
            0.0,
            0.0,
        );
    }
    // Flow, tapering smoothly to zero from column 24 to 36.
    let taper = 0.5 + 0.5 * (PI * (i as f64 - 24.0).max(0.0) / 12.0).cos();
    let h = 1e-4 + 4e-3 * taper * (1.0 + 0.25 * (TAU * y).sin() * (3.0 * PI * x).cos());
    if in_box(4, 9, 16, 20) {
        return (h, 0.0, 0.0);
    }
    let u = 0.3 * taper * (1.0 + 0.2 * (TAU * y).cos());
    let v = 0.05 * taper * (TAU * (x + y)).sin();
    (h, u, v)
}

/// The boundary set-ups compared.
#[derive(Debug, Clone, Copy)]
enum Case {
    /// Inflow and outflow, periodic sides; CFL steps until the inflow starts to drain (at
    /// 4 ms, during the second step), then the deposit cap.
    Open,
    /// Walls all round, dt capped.
    Closed,
    /// Periodic in x and y, CFL steps.
    Periodic,
}

/// 5 mm cells at 35°, masonry sand, the fields of `initial`, a 4 × 6-cell block in the flow.
fn config(case: Case) -> SolverConfig {
    let mut cfg = periodic_box(35.0, NX, NY, 0.0, 0.0);
    let (h0, u0) = uniform_flow(35.0, 2.35);
    (cfg.inflow_thickness_m, cfg.inflow_velocity_m_s) = (h0, u0);
    let cells: Vec<_> = (0..NX * NY).map(|k| initial(k % NX, k / NX)).collect();
    cfg.initial = InitialState::Fields {
        h: cells.iter().map(|c| c.0).collect(),
        u: cells.iter().map(|c| c.1).collect(),
        v: cells.iter().map(|c| c.2).collect(),
    };
    cfg.obstacles = vec![Obstacle::Rectangle {
        front_x_m: 0.05,
        center_y_m: -0.005,
        length_m: 0.02,
        width_m: 0.03,
    }];
    cfg.numerics.max_time_step_s = None;
    match case {
        Case::Open => {
            cfg.ends = EndBoundary::Open;
            cfg.drainage = Some(Drainage {
                start_s: 0.004,
                duration_s: 0.5,
            });
        }
        Case::Closed => {
            cfg.ends = EndBoundary::Wall;
            cfg.periodic_sides = false;
            cfg.numerics.max_time_step_s = Some(5e-4);
        }
        Case::Periodic => {}
    }
    cfg
}

/// States (after each step), the steps' dt, the budget, and the cell-steps skipped.
struct Run {
    states: Vec<Field>,
    dts: Vec<f64>,
    budget: MassBudget,
    skipped: u64,
}

impl Run {
    fn empty() -> Self {
        Run {
            states: Vec::new(),
            dts: Vec::new(),
            budget: MassBudget::default(),
            skipped: 0,
        }
    }
}

/// `Solver::<f64>` on `threads` threads, static-tile skipping on or off.
fn fast_path(cfg: &SolverConfig, threads: usize, skipping: bool) -> Run {
    let mut s = Solver::<f64>::with_threads(cfg, threads).unwrap();
    s.set_static_tile_skipping(skipping);
    let mut run = Run::empty();
    for _ in 0..STEPS {
        run.dts.push(s.step().unwrap());
        let cells = (0..NX * NY).map(|k| {
            let (h, hu, hv) = s.cell(k % NX, k / NX);
            Cell { h, hu, hv }
        });
        run.states.push(cells.collect());
    }
    run.budget = s.mass_budget();
    run.skipped = s.skipped_cell_steps();
    run
}

/// The reference run of `scheme` from the configuration's initial fields.
fn reference_run(cfg: &SolverConfig, scheme: &Scheme) -> Run {
    let InitialState::Fields { h, u, v } = &cfg.initial else {
        unreachable!()
    };
    let mut field: Field = (0..NX * NY)
        .map(|k| match scheme.solid[k] {
            true => Cell::default(),
            false => Cell {
                h: h[k],
                hu: h[k] * u[k],
                hv: h[k] * v[k],
            },
        })
        .collect();
    let (mut run, mut t) = (Run::empty(), 0.0);
    for _ in 0..STEPS {
        let step = naive::step(scheme, &field, t);
        t += step.dt;
        run.dts.push(step.dt);
        run.budget.inflow_m3 += step.inflow_m3;
        run.budget.outflow_m3 += step.outflow_m3;
        run.budget.clamp_m3 += step.clamp_m3;
        field = step.field;
        run.states.push(field.clone());
    }
    let thickness: f64 = field.iter().map(|c| c.h).sum();
    run.budget.in_domain_m3 = thickness * scheme.dx * scheme.dy;
    run
}

/// The largest difference of `run` from `reference` relative to the scale of what is
/// compared: each field's largest magnitude at that step, dt, and for the volumes of the
/// budget the volume in the domain and through its ends.
fn worst_difference(run: &Run, reference: &Run) -> f64 {
    let relative = |a: f64, b: f64, scale: f64| (a - b).abs() / scale.max(1e-300);
    let mut worst = 0.0f64;
    for (a, b) in run.states.iter().zip(&reference.states) {
        let fields: [fn(&Cell) -> f64; 3] = [|c| c.h, |c| c.hu, |c| c.hv];
        for q in fields {
            let scale = b.iter().map(|c| q(c).abs()).fold(0.0, f64::max);
            for (x, y) in a.iter().zip(b) {
                worst = worst.max(relative(q(x), q(y), scale));
            }
        }
    }
    for (a, b) in run.dts.iter().zip(&reference.dts) {
        worst = worst.max(relative(*a, *b, *b));
    }
    let (a, b) = (&run.budget, &reference.budget);
    let scale = b.in_domain_m3 + b.inflow_m3.abs() + b.outflow_m3.abs();
    for (x, y) in [
        (a.in_domain_m3, b.in_domain_m3),
        (a.inflow_m3, b.inflow_m3),
        (a.outflow_m3, b.outflow_m3),
        (a.clamp_m3, b.clamp_m3),
    ] {
        worst = worst.max(relative(x, y, scale));
    }
    worst
}

#[test]
fn the_fast_path_matches_the_reference_to_round_off() {
    for case in [Case::Open, Case::Closed, Case::Periodic] {
        let cfg = config(case);
        let expected = reference_run(&cfg, &Scheme::of(&cfg));
        for threads in [1, 2] {
            for skipping in [false, true] {
                let run = fast_path(&cfg, threads, skipping);
                let worst = worst_difference(&run, &expected);
                eprintln!(
                    "{case:?}, {threads} thread(s), skipping {skipping}: worst relative \
                     difference {worst:.1e}, {} cell-steps skipped",
                    run.skipped
                );
                assert!(worst <= TOLERANCE, "{case:?}, {threads} threads: {worst:e}");
                assert_eq!(run.skipped > 0, skipping, "{case:?}: skipping exercised");
            }
        }
    }
}

/// The comparison sees a small change of the scheme (the limiter's θ, the static-face
/// switch, h_ε, ν), so the agreement of the fast path is not vacuous.
#[test]
fn a_changed_scheme_is_detected() {
    let cfg = config(Case::Open);
    let run = fast_path(&cfg, 1, false);
    type Change = fn(&mut Scheme);
    let changes: [(&str, Change); 4] = [
        ("θ 1.5 -> 1.49", |s| s.theta -= 0.01),
        ("no static-face switch", |s| s.static_face_switch = false),
        ("h_ε × 2", |s| s.h_eps *= 2.0),
        ("ν × 1.01", |s| s.nu *= 1.01),
    ];
    for (what, change) in changes {
        let mut scheme = Scheme::of(&cfg);
        change(&mut scheme);
        let worst = worst_difference(&run, &reference_run(&cfg, &scheme));
        eprintln!("{what}: worst relative difference {worst:.1e}");
        assert!(worst > 1e3 * TOLERANCE, "{what}: only {worst:e}");
    }
}
