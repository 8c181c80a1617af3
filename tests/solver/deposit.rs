//! Issue test 6, as settled by issue 13: after drainage on an obstacle-free plane, the deposit
//! far from the edges is that of the deposition wave, h0 / (1 + Fr0), not the h_stop the paper
//! calls it "close to" (§5; docs/deposit.md has the derivation and the converged values).

use crate::solver_common;

use chuteflow::solver::Solver;
use chuteflow::solver::config::{Drainage, EndBoundary, InitialState};
use chuteflow::solver::material::Material;
use chuteflow::theory::drained_deposit_thickness;
use solver_common::{periodic_box, uniform_flow};

/// Median far-field deposit after drainage (m) and h_stop (m), with CFL-limited steps and
/// the given deposit-phase cap and overall cap (s).
fn deposit_thickness(slope_deg: f64, froude: f64) -> (f64, f64) {
    deposit_with_caps(slope_deg, froude, Some(3e-4), None)
}

fn deposit_with_caps(
    slope_deg: f64,
    froude: f64,
    deposit_cap: Option<f64>,
    cap: Option<f64>,
) -> (f64, f64) {
    let (h0, u0) = uniform_flow(slope_deg, froude);
    let nx = 200;
    let mut cfg = periodic_box(slope_deg, nx, 4, h0, u0);
    cfg.ends = EndBoundary::Open;
    cfg.initial = InitialState::UniformFlow;
    cfg.drainage = Some(Drainage {
        start_s: 0.2,
        duration_s: 0.5,
    });
    cfg.numerics.max_time_step_s = cap;
    cfg.numerics.deposit_max_time_step_s = deposit_cap;
    let mut s = Solver::<f32>::new(&cfg).unwrap();
    let mut t_check = 1.0;
    while s.time_s() < 60.0 {
        s.step().unwrap();
        if s.time_s() > t_check {
            t_check += 1.0;
            if s.all_static() {
                break;
            }
        }
    }
    assert!(
        s.all_static(),
        "the deposit must come to rest (t = {} s)",
        s.time_s()
    );
    // Far from the inflow and the outflow: the middle half of the plane.
    let f = s.fields();
    let mut mid: Vec<f64> = (nx / 4..3 * nx / 4).map(|i| f.h[nx + i] as f64).collect();
    mid.sort_by(f64::total_cmp);
    let h_stop = Material::MASONRY_SAND.h_stop(slope_deg.to_radians());
    (mid[mid.len() / 2], h_stop)
}

/// The far-field deposit is the deposition wave's h0 / (1 + Fr0) (`theory::
/// drained_deposit_thickness`, docs/deposit.md), not h_stop: within 5 % at both paper slopes.
/// Measured +1.0 % (35°) and −3.1 % (32°): at 5 mm cells the grid error is positive (+2 … +4 %
/// at 35°), partly offset by the dt error of the 3e-4 s deposit cap (−1.2 %), and at 32° the
/// deposit still rises towards its plateau over this 1 m plane. h_stop is 22 % (35°) and 47 %
/// (32°) below h0 / (1 + Fr0), so a 5 % tolerance tells the two apart. The deposit also lies
/// below h* = (β* + Γ) h_stop / β, the thinnest steady flow of this friction law.
#[test]
fn drained_deposit_is_the_deposition_waves() {
    let m = Material::MASONRY_SAND;
    for (deg, fr) in [(35.0, 2.35), (32.0, 0.77)] {
        let (h, h_stop) = deposit_thickness(deg, fr);
        let wave = drained_deposit_thickness(uniform_flow(deg, fr).0, fr);
        let h_star = (m.beta_star + m.gamma) * h_stop / m.beta;
        eprintln!(
            "{deg}°: deposit {h:e} m, h0/(1+Fr0) {wave:e} m ({:+.2} %), h_stop {h_stop:e} m ({:+.1} %)",
            100.0 * (h / wave - 1.0),
            100.0 * (h / h_stop - 1.0)
        );
        assert!(
            (h - wave).abs() < 0.05 * wave,
            "{deg}°: deposit {h:e} vs h0/(1+Fr0) {wave:e}"
        );
        assert!(h < h_star, "{deg}°: deposit {h:e} above h* {h_star:e}");
    }
}

/// Issue 4, target 4 on the far-field deposit: CFL-limited steps with the default deposit
/// cap (3e-4 s from the drainage start) give the deposit of the paper's 1e-4 s cap within
/// 2 % (measured −0.8 %; at the bare CFL step, ~7.5 ms here, it is −15 %: the deposit
/// converges at first order in dt, 3.2 % per ms).
#[test]
fn deposit_cap_gives_the_capped_runs_deposit() {
    let (capped, _) = deposit_with_caps(35.0, 2.35, None, Some(1e-4));
    let (cfl, _) = deposit_with_caps(35.0, 2.35, Some(3e-4), None);
    let (bare, _) = deposit_with_caps(35.0, 2.35, None, None);
    let rel = |h: f64| 100.0 * (h / capped - 1.0);
    eprintln!(
        "deposit: 1e-4 s cap {capped:e} m; CFL + deposit cap {:+.2} %; bare CFL {:+.2} %",
        rel(cfl),
        rel(bare)
    );
    assert!(
        rel(cfl).abs() < 2.0,
        "CFL + deposit cap: {:+.2} %",
        rel(cfl)
    );
}
