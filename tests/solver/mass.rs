//! Issue 13: exact mass with f32 fields. The thickness is a compensated pair updated in f64
//! (`layout::State`), so over 10⁵ steps of f32 flow a closed box keeps its volume, and an open
//! domain closes its inflow − outflow budget, to far below the 1e-9 target.
//!
//! Why 1e-9 can fail: an f32 thickness alone rounds each cell's update to 2⁻²⁴ relative and
//! drops every change below half an ulp (1.5e-4 … 5e-4 relative after 10⁵ steps of the paper
//! cases before the pair existed). The pair rounds to 2⁻⁴⁸ ≈ 3.6e-15 per cell and step: even
//! if every rounding went the same way, 10⁵ steps give 3.6e-10 < 1e-9.

use crate::solver_common;

use chuteflow::solver::Solver;
use chuteflow::solver::config::{Drainage, EndBoundary, InitialState};
use solver_common::{obstacles, periodic_box, uniform_flow};

const STEPS: u64 = 100_000;
const TARGET: f64 = 1e-9;

/// Periodic box and walled box with obstacles: a thick, fast stream that sloshes against
/// every face for 10⁵ f32 steps keeps its volume to 1e-9 relative.
#[test]
fn f32_closed_box_keeps_its_volume_over_1e5_steps() {
    let (h0, u0) = uniform_flow(35.0, 2.35);
    for (ends, periodic_sides) in [(EndBoundary::Periodic, true), (EndBoundary::Wall, false)] {
        let mut cfg = periodic_box(35.0, 40, 20, h0, u0);
        cfg.obstacles = obstacles();
        (cfg.ends, cfg.periodic_sides) = (ends, periodic_sides);
        let n = 40 * 20;
        // A non-uniform start (thickness varying across the box) so that no cell is steady.
        cfg.initial = InitialState::Fields {
            h: (0..n)
                .map(|c| h0 * (2.0 + (c % 40) as f64 / 20.0))
                .collect(),
            u: vec![u0; n],
            v: vec![0.1 * u0; n],
        };
        let mut s = Solver::<f32>::with_threads(&cfg, 2).unwrap();
        let before = s.mass_budget();
        s.run_steps(STEPS).unwrap();
        let b = s.mass_budget();
        let rel = (b.in_domain_m3 - before.in_domain_m3).abs() / before.in_domain_m3;
        eprintln!(
            "{ends:?}: relative volume change {rel:e}, clamp {:e} m3",
            b.clamp_m3
        );
        assert_eq!((b.inflow_m3, b.outflow_m3), (0.0, 0.0));
        assert!(rel < TARGET, "{ends:?}: relative volume change {rel:e}");
        // Still moving at the end: the budget was tested on flow, not on a settled pile.
        let f = s.fields();
        assert!(f.static_mask.contains(&0.0));
    }
}

/// Open domain, f32: inflow − outflow + clamp closes the budget with the in-domain volume over
/// 10⁵ steps through a fill, steady flow past three obstacles and a drainage.
#[test]
fn f32_open_domain_budget_closes_over_1e5_steps() {
    let (h0, u0) = uniform_flow(35.0, 2.35);
    let mut cfg = periodic_box(35.0, 60, 16, h0, u0);
    cfg.ends = EndBoundary::Open;
    cfg.obstacles = obstacles();
    cfg.initial = InitialState::Precursor;
    // 10⁵ steps of 1e-4 s: drainage from 7 s, so the outflow runs thin for the last 2.5 s.
    cfg.drainage = Some(Drainage {
        start_s: 7.0,
        duration_s: 0.5,
    });
    let mut s = Solver::<f32>::new(&cfg).unwrap();
    s.run_steps(STEPS).unwrap();
    let b = s.mass_budget();
    let error = (b.in_domain_m3 - (b.initial_m3 + b.inflow_m3 - b.outflow_m3 + b.clamp_m3)).abs()
        / (b.initial_m3 + b.inflow_m3);
    eprintln!(
        "budget {b:?}: error {error:e} with the clamp, {:e} without",
        b.relative_error()
    );
    assert!(
        b.inflow_m3 > 0.0 && b.outflow_m3 > 0.5 * b.inflow_m3,
        "{b:?}"
    );
    assert!(error < TARGET, "budget error {error:e}");
    assert!(
        b.relative_error() < TARGET,
        "error without the clamp {:e}",
        b.relative_error()
    );
}
