//! Issue 17: every CPU level this machine supports gives the same run, bit for bit. The
//! levels execute the same IEEE operations in the same order (no FMA contraction, reductions
//! with a fixed lane order), so the deposit fields, the time series and every diagnostic must
//! be identical, not merely close; the run reports the level it ran at, so a level that was
//! silently not used shows too.

use chuteflow::run::{Advance, Run};
use chuteflow::scenario::parse_scenario;
use chuteflow::solver::{CpuLevel, CpuLevelChoice, CpuLevelError, Fields};
use serde_json::Value;

/// What a run produced that must not depend on the level: the result document without its
/// wall-clock figures, the time series, and the bits of the final fields.
#[derive(Debug, PartialEq)]
struct Outcome {
    result: Value,
    series: Value,
    fields: [Vec<u32>; 4],
    solid: Vec<bool>,
}

fn bits(f: &Fields) -> [Vec<u32>; 4] {
    [&f.h, &f.u, &f.v, &f.static_mask].map(|x| x.iter().map(|v| v.to_bits()).collect())
}

/// The quick supercritical example shrunk (obstacle, friction, viscosity, open ends, drainage
/// and the deposit) on two threads at `level`.
fn run_at(level: CpuLevel) -> Outcome {
    let json = serde_json::json!({
        "slope_deg": 35.0,
        "inflow": {"froude": 2.35},
        "domain": {"length_m": 0.6, "width_m": 0.2, "cells_x": 120, "cells_y": 40},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.25, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.06}],
        "schedule": {"end_time_s": 3.0, "drain_start_s": 1.5, "drain_duration_s": 0.3, "snapshot_interval_s": 1.0},
        "initial": {"type": "uniform_flow"},
        "numerics": {"max_time_step_s": null}
    });
    let scenario = parse_scenario(&json).unwrap();
    let mut run = Run::new(&scenario, 2).unwrap();
    run.set_cpu_level(level).unwrap();
    while !matches!(run.advance().unwrap(), Advance::Finished) {}
    assert_eq!(
        run.solver().cpu_level(),
        level,
        "the run must report its level"
    );
    let mut result = serde_json::to_value(run.finish()).unwrap();
    let stats = result["run"].as_object_mut().unwrap();
    for timing in ["wall_time_s", "cell_steps_per_s"] {
        assert!(stats.remove(timing).is_some(), "{timing} in the result");
    }
    let series = serde_json::to_value(run.series()).unwrap();
    let fields = run.fields();
    Outcome {
        result,
        series,
        fields: bits(&fields),
        solid: fields.solid,
    }
}

#[test]
fn every_supported_level_gives_bit_identical_results() {
    let levels = CpuLevel::supported();
    eprintln!("levels supported here: {levels:?}");
    assert_eq!(levels.first(), Some(&CpuLevel::Generic));
    let reference = run_at(CpuLevel::Generic);
    assert!(
        reference.result["deposit"].is_object() && reference.fields[0].iter().any(|&b| b != 0),
        "the scenario leaves a deposit"
    );
    for &level in &levels[1..] {
        let outcome = run_at(level);
        assert!(
            outcome.result == reference.result,
            "{level}: result differs from generic:\n{}\nvs\n{}",
            outcome.result,
            reference.result
        );
        assert!(
            outcome.series == reference.series,
            "{level}: time series differs"
        );
        for (k, name) in ["h", "u", "v", "static"].iter().enumerate() {
            let differing = (outcome.fields[k].iter())
                .zip(&reference.fields[k])
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(differing, 0, "{level}: {differing} cells of {name} differ");
        }
        assert_eq!(outcome.solid, reference.solid);
    }
}

#[test]
fn a_level_this_cpu_lacks_is_refused() {
    assert_eq!(CpuLevelChoice::Auto.resolve(), Ok(CpuLevel::best()));
    for level in CpuLevel::ALL {
        let choice = CpuLevelChoice::Level(level);
        if level.is_supported() {
            assert_eq!(choice.resolve(), Ok(level));
        } else {
            let err = choice.resolve().unwrap_err();
            assert!(
                matches!(err, CpuLevelError::Unsupported { requested, .. } if requested == level)
            );
            assert!(err.to_string().contains(level.name()), "{err}");
        }
    }
}
