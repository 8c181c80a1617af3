//! Peak fields with a uniform start (issue 30): the initial layer in the obstacle's lee must
//! not show up as peaks at t = 0; they count from `schedule.peaks_from_s`.

use chuteflow::run::{Advance, Run};
use chuteflow::scenario::{Scenario, parse_scenario};

fn scenario(peaks_from_s: Option<f64>) -> Scenario {
    parse_scenario(&serde_json::json!({
        "domain": {"length_m": 0.6, "width_m": 0.2, "cells_x": 120, "cells_y": 40},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08}],
        "schedule": {"end_time_s": 2.5, "drain_start_s": null, "snapshot_interval_s": 0.5, "peaks_from_s": peaks_from_s},
        "initial": {"type": "uniform_flow"},
        "numerics": {"max_time_step_s": null}
    }))
    .unwrap()
}

/// (peak pressure (Pa), its time (s)) in the lee: 5 cm behind the block's rear face, across
/// the middle half of its width.
fn lee_peaks(s: &Scenario) -> (Vec<(f32, f32)>, chuteflow::run::RunResult) {
    let mut run = Run::new(s, 1).unwrap();
    while !matches!(run.advance().unwrap(), Advance::Finished) {}
    let peaks = run.peaks();
    let (pressure, time) = (
        peaks.get("pressure").unwrap(),
        peaks.get("time_pressure").unwrap(),
    );
    let (nx, ny) = (s.domain.cells_x, s.domain.cells_y);
    let (dx, dy) = s.domain.cell_size_m();
    let mut lee = Vec::new();
    for j in 0..ny {
        let y = -0.5 * s.domain.width_m + (j as f64 + 0.5) * dy;
        for i in 0..nx {
            let x = (i as f64 + 0.5) * dx;
            if x > 0.23 && x < 0.28 && y.abs() < 0.02 {
                lee.push((pressure[j * nx + i], time[j * nx + i]));
            }
        }
    }
    (lee, run.finish())
}

#[test]
fn a_uniform_start_shows_no_initial_peaks_in_the_lee() {
    let s = scenario(None);
    let from = s.peaks_window().from_s;
    // 1.5 × (0.6 − 0.23) m / 0.34 m/s.
    assert!((from - 1.63).abs() < 0.02, "{from}");
    let rho = s.material.material().bulk_density_kg_m3;
    let (_, u0, _) = s.inflow_state();
    let free_stream = (rho * u0 * u0) as f32;
    let (lee, result) = lee_peaks(&s);
    assert!(lee.len() >= 20, "{} cells", lee.len());
    let peaks = result.peaks.expect("the peaks group");
    assert_eq!(peaks.from_s, from);
    assert!(peaks.rule.starts_with("uniform start"), "{}", peaks.rule);
    for (p, t) in &lee {
        assert!(
            *t == 0.0 && *p == 0.0 || *t as f64 >= from - 1e-6,
            "peak {p} Pa at t = {t} s"
        );
        assert!(
            *p < 0.5 * free_stream,
            "peak {p} Pa against rho u0^2 = {free_stream} Pa"
        );
    }

    // Counted from t = 0 (the old behaviour) the lee shows the initial state: ρu0² at t = 0.
    let (lee0, _) = lee_peaks(&scenario(Some(0.0)));
    let at_start = lee0
        .iter()
        .filter(|(p, t)| *t == 0.0 && *p > 0.9 * free_stream)
        .count();
    assert!(
        at_start * 2 > lee0.len(),
        "{at_start} of {} cells",
        lee0.len()
    );
}
