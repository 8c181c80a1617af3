//! The convective core against exact shallow-water solutions: the Ritter dam break (issue
//! test 4) and a normal shock reflected from a wall (issue test 5, jump conditions 7.13/7.14).
//! Gravity along the slope, friction and viscosity are switched off (`numerics.sources`,
//! `numerics.viscosity`), leaving ∂t U + ∇·F(U) = 0 with g' = g cos ζ. Each face flux of
//! `numerics.flux` is checked; a shear layer (a contact) separates them.

use crate::solver_common;

use chuteflow::solver::Solver;
use chuteflow::solver::config::{EndBoundary, FluxScheme, InitialState, SolverConfig};
use chuteflow::solver::geometry::Obstacle;
use solver_common::periodic_box;

const ZETA_DEG: f64 = 35.0;

const FLUXES: [FluxScheme; 3] = [
    FluxScheme::KurganovTadmor,
    FluxScheme::CentralUpwind,
    FluxScheme::CentralUpwindContact,
];

fn g_normal() -> f64 {
    9.81 * ZETA_DEG.to_radians().cos()
}

/// A frictionless, inviscid 1-D channel (4 periodic rows) of `nx` cells over `length_m`,
/// with the face flux `flux`.
fn channel(nx: usize, length_m: f64, ends: EndBoundary, flux: FluxScheme) -> SolverConfig {
    let mut cfg = periodic_box(ZETA_DEG, nx, 4, 0.0, 0.0);
    cfg.length_m = length_m;
    cfg.width_m = 4.0 * length_m / nx as f64;
    cfg.ends = ends;
    cfg.numerics.sources = false;
    cfg.numerics.viscosity = false;
    cfg.numerics.max_time_step_s = None;
    cfg.numerics.flux = flux;
    cfg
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

/// L1 error of h (relative to h_l) at t = 1 s on `nx` cells.
fn dam_break_error(nx: usize, flux: FluxScheme) -> f64 {
    let (length, x0, h_l, t_end) = (2.0, 1.0, 0.01, 1.0);
    let mut cfg = channel(nx, length, EndBoundary::Wall, flux);
    let dx = length / nx as f64;
    let row: Vec<f64> = (0..nx)
        .map(|i| if (i as f64 + 0.5) * dx < x0 { h_l } else { 0.0 })
        .collect();
    let h: Vec<f64> = (0..4).flat_map(|_| row.clone()).collect();
    cfg.initial = InitialState::Fields {
        u: vec![0.0; h.len()],
        v: vec![0.0; h.len()],
        h,
    };
    cfg.numerics.precursor_thickness_m = 0.0;
    let mut s = Solver::<f64>::new(&cfg).unwrap();
    while s.time_s() < t_end - 1e-12 {
        s.step_until(t_end).unwrap();
    }
    let f = s.fields();
    let err: f64 = (0..nx)
        .map(|i| (f.h[nx + i] as f64 - ritter((i as f64 + 0.5) * dx, t_end, x0, h_l)).abs())
        .sum();
    assert!(
        s.mass_budget().clamp_m3 == 0.0,
        "positivity clamp must not act at CFL 0.25"
    );
    err * dx / (h_l * length)
}

/// Issue test 4: the L1 error falls under refinement (by ≥ 1.5× per doubling: the scheme is
/// second order in smooth parts, first order at the kinks and the wet/dry front), and is below
/// 0.5 % of the dam depth on the finest grid, with every face flux. The central-upwind
/// fluxes' one-sided speeds diffuse less at the wet/dry front, so their error is no larger
/// than Kurganov–Tadmor's on any grid.
#[test]
fn dam_break_converges_to_ritter() {
    let errors = |flux| -> Vec<f64> {
        [100, 200, 400, 800]
            .iter()
            .map(|&n| dam_break_error(n, flux))
            .collect()
    };
    let kt = errors(FluxScheme::KurganovTadmor);
    for flux in FLUXES {
        let errors = errors(flux);
        eprintln!("{flux:?}: Ritter L1 errors (100, 200, 400, 800 cells): {errors:?}");
        for w in errors.windows(2) {
            assert!(
                w[0] / w[1] > 1.5,
                "{flux:?}: errors {errors:?} must fall by 1.5x per refinement"
            );
        }
        assert!(
            errors[3] < 5e-3,
            "{flux:?}: finest-grid L1 error {:e}",
            errors[3]
        );
        for (e, e_kt) in errors.iter().zip(&kt) {
            assert!(e <= e_kt, "{flux:?}: errors {errors:?} above KT's {kt:?}");
        }
    }
}

/// Shock speed S (upstream, wall frame) and depth h1 of the shock reflected from a wall by a
/// stream (h0, u0): in the shock frame the upstream velocity is u0 + S, the downstream one S,
/// so (7.14) with Fr = (u0 + S)/√(g' h0) and mass h0 (u0 + S) = h1 S fix S (bisection).
pub(crate) fn reflected_shock(h0: f64, u0: f64) -> (f64, f64) {
    let g = g_normal();
    let residual = |s: f64| {
        let fr = (u0 + s) / (g * h0).sqrt();
        let h1 = 0.5 * h0 * ((1.0 + 8.0 * fr * fr).sqrt() - 1.0);
        h0 * (u0 + s) - h1 * s
    };
    let (mut lo, mut hi) = (1e-6, 10.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if residual(lo) * residual(mid) <= 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let s = 0.5 * (lo + hi);
    (s, h0 * (u0 + s) / s)
}

/// The stream of issue test 5 into a full-width wall, run to `t_end` with the face flux
/// `flux`: the solver, (h0, u0).
fn stream_against_wall(t_end: f64, flux: FluxScheme) -> (Solver<f64>, f64, f64) {
    let (h0, fr0) = (2.6e-3, 2.35);
    let u0 = fr0 * (g_normal() * h0).sqrt();
    let mut cfg = channel(400, 1.0, EndBoundary::Open, flux);
    cfg.inflow_thickness_m = h0;
    cfg.inflow_velocity_m_s = u0;
    cfg.initial = InitialState::UniformFlow;
    cfg.obstacles = vec![Obstacle::Rectangle {
        front_x_m: 0.9,
        center_y_m: 0.0,
        length_m: 0.05,
        width_m: 1.0,
    }];
    let mut s = Solver::<f64>::new(&cfg).unwrap();
    while s.time_s() < t_end - 1e-12 {
        s.step_until(t_end).unwrap();
    }
    (s, h0, u0)
}

/// Issue 12: the wall holding the reflected shock's plateau (at rest, depth h1 of the jump
/// conditions) carries the hydrostatic force ½ ρ g cos ζ h1² per unit width (no weight
/// component: gravity along the slope is off). Tolerance 2.5 %: h1 itself is matched within
/// 1 % (test above), so h1² within 2 %, plus 0.5 % for the plateau's residual motion (the
/// dynamic part h u (u + a) of the wall flux; |u| < 2 % u0 by the test above).
#[test]
fn wall_force_is_the_hydrostatic_thrust_of_the_reflected_shock() {
    let (s, h0, u0) = stream_against_wall(1.5, FluxScheme::KurganovTadmor);
    let (_, h1) = reflected_shock(h0, u0);
    let rho = s.config().material.bulk_density_kg_m3;
    let width = s.config().width_m;
    let exact = 0.5 * rho * g_normal() * h1 * h1;
    let force = s.forces()[0];
    let per_width = force.force_x_n / width;
    eprintln!("wall force {per_width:e} N/m (exact {exact:e})");
    assert!(
        (per_width - exact).abs() / exact < 0.025,
        "wall force {per_width:e} N/m vs ½ ρ g' h1² = {exact:e}"
    );
    assert!(force.force_y_n.abs() <= 1e-9 * force.force_x_n);
    // The peak came with the impact, before the plateau settled, and is at least as large.
    let peak = s.peak_forces()[0];
    assert!(peak.force_x_n >= force.force_x_n && peak.time_s <= s.time_s());
    // Run-up: the thickest flow beside the front face is the plateau's depth or more.
    let run_up = s.run_up(0).expect("the flow reached the wall");
    assert!(
        run_up.thickness_m >= 0.99 * h1,
        "run-up {run_up:?} vs h1 {h1}"
    );
    assert!((run_up.at_m[0] - (0.9 - 0.5 * 1.0 / 400.0)).abs() < 1e-12);
}

/// Issue test 5: a supercritical stream (Fr 2.35) into a wall — an obstacle across the whole
/// width — makes a shock whose depth and speed match the jump conditions within 1 % and 2 %,
/// with every face flux.
#[test]
fn normal_shock_against_a_wall_matches_jump_conditions() {
    for flux in FLUXES {
        reflected_shock_matches_jump_conditions(flux);
    }
}

fn reflected_shock_matches_jump_conditions(flux: FluxScheme) {
    let (nx, length, wall_x) = (400, 1.0, 0.9);
    let t_end = 1.5;
    let (s, h0, u0) = stream_against_wall(t_end, flux);
    let (speed, h1) = reflected_shock(h0, u0);
    let f = s.fields();
    let dx = length / nx as f64;
    let row = &f.h[nx..2 * nx];
    // Depth: mean over the plateau between the wall and halfway to the shock.
    let x_shock_exact = wall_x - speed * t_end;
    let plateau: Vec<f64> = (0..nx)
        .filter(|&i| {
            let x = (i as f64 + 0.5) * dx;
            x > 0.5 * (x_shock_exact + wall_x) && x < wall_x
        })
        .map(|i| row[i] as f64)
        .collect();
    let h1_sim = plateau.iter().sum::<f64>() / plateau.len() as f64;
    eprintln!("{flux:?}: reflected shock: h1 {h1_sim:e} (exact {h1:e})");
    assert!(
        (h1_sim - h1).abs() / h1 < 0.01,
        "h1 simulated {h1_sim:e} vs exact {h1:e}"
    );
    // Position: where h crosses the mid-jump depth, walking upstream from the wall.
    let mid = 0.5 * (h0 + h1);
    let i = (0..(wall_x / dx) as usize)
        .rev()
        .find(|&i| (row[i] as f64) < mid)
        .unwrap();
    let frac = (mid - row[i] as f64) / (row[i + 1] - row[i]) as f64;
    let x_sim = (i as f64 + 0.5 + frac) * dx;
    let speed_sim = (wall_x - x_sim) / t_end;
    eprintln!("{flux:?}: reflected shock: speed {speed_sim} m/s (exact {speed})");
    assert!(
        (speed_sim - speed).abs() / speed < 0.02,
        "shock speed {speed_sim} vs exact {speed}"
    );
    // Behind the shock the material is at rest against the wall.
    let near_wall = (wall_x / dx) as usize - 2;
    assert!((f.u[nx + near_wall] as f64).abs() < 0.02 * u0);
}

/// A stationary shear layer — uniform thickness, u = U on one half of the width and 0 on the
/// other, v = 0 — is an exact steady solution (a contact). Kurganov–Tadmor and plain
/// central-upwind diffuse it (their y-face flux of hu carries a (hu⁺ − hu⁻)/2 term at the
/// gravity-wave speed); the contact-preserving flux moves hu only with the mass flux, which
/// is zero here, so the layer stays exactly as it started.
#[test]
fn a_shear_layer_is_kept_sharp_only_by_the_contact_flux() {
    let (nx, ny, h, speed) = (4, 32, 5e-3, 0.5);
    let smeared = |flux: FluxScheme| -> f64 {
        let mut cfg = channel(nx, 4.0 * 5e-3, EndBoundary::Periodic, flux);
        cfg.cells_y = ny;
        cfg.width_m = ny as f64 * 5e-3;
        let u: Vec<f64> = (0..ny)
            .flat_map(|j| [if (8..24).contains(&j) { speed } else { 0.0 }; 4])
            .collect();
        cfg.initial = InitialState::Fields {
            h: vec![h; nx * ny],
            v: vec![0.0; nx * ny],
            u: u.clone(),
        };
        let mut s = Solver::<f64>::new(&cfg).unwrap();
        s.run_steps(200).unwrap();
        let f = s.fields();
        // Largest change of u anywhere, relative to U.
        f.u.iter()
            .zip(&u)
            .map(|(a, b)| (*a as f64 - b).abs() / speed)
            .fold(0.0, f64::max)
    };
    for flux in FLUXES {
        let change = smeared(flux);
        eprintln!("{flux:?}: largest change of u in the shear layer {change:e} U");
        if flux == FluxScheme::CentralUpwindContact {
            assert!(
                change < 1e-12,
                "{flux:?} smeared the contact by {change:e} U"
            );
        } else {
            assert!(
                change > 1e-2,
                "{flux:?} is expected to diffuse the contact ({change:e} U)"
            );
        }
    }
}
