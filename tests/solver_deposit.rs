//! Issue test 6: after drainage on an obstacle-free plane, the deposit far from the edges is
//! close to h_stop(ζ) (the paper §5, Edwards et al. 2019: a steady flow brought to rest leaves
//! an h_stop layer).

mod solver_common;

use chuteflow::solver::Solver;
use chuteflow::solver::config::{Drainage, EndBoundary, InitialState};
use chuteflow::solver::material::Material;
use solver_common::{periodic_box, uniform_flow};

fn deposit_thickness(slope_deg: f64, froude: f64) -> (f64, f64) {
    let (h0, u0) = uniform_flow(slope_deg, froude);
    let nx = 200;
    let mut cfg = periodic_box(slope_deg, nx, 4, h0, u0);
    cfg.ends = EndBoundary::Open;
    cfg.initial = InitialState::UniformFlow;
    cfg.drainage = Some(Drainage {
        start_s: 0.2,
        duration_s: 0.5,
    });
    cfg.numerics.max_time_step_s = None;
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

/// The median deposit lies between h_stop and h* = (β* + Γ) h_stop / β: with this friction
/// law no steady flow exists below h* (it stops) and a stopping layer keeps thinning only
/// while it still moves (so it ends near, not below, h_stop). At the paper's supercritical
/// slope (35°) it is within 15 % of h_stop, about one precursor thickness.
#[test]
fn drained_deposit_is_close_to_h_stop() {
    let m = Material::MASONRY_SAND;
    for (deg, fr) in [(35.0, 2.35), (32.0, 0.77)] {
        let (h, h_stop) = deposit_thickness(deg, fr);
        let h_star = (m.beta_star + m.gamma) * h_stop / m.beta;
        eprintln!(
            "{deg}°: deposit {h:e} m, h_stop {h_stop:e} m ({:+.1} %), h* {h_star:e} m",
            100.0 * (h / h_stop - 1.0)
        );
        assert!(
            h > h_stop && h < h_star,
            "{deg}°: deposit {h:e} outside (h_stop, h*) = ({h_stop:e}, {h_star:e})"
        );
        if deg == 35.0 {
            assert!(
                (h - h_stop).abs() / h_stop < 0.15,
                "{deg}°: deposit {h:e} vs h_stop {h_stop:e}"
            );
        }
    }
}
