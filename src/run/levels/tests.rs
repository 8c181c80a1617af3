//! The coarse grids' runs, the group built from them and the job's overall progress.

use super::*;
use crate::run::convergence::ConvergenceStatus;
use crate::scenario::parse_scenario;

/// A server restart while the coarse grids run resumes the finished fine run from its
/// checkpoint and runs them again: the group comes out the same.
#[test]
fn a_resumed_finished_run_gives_the_same_group() {
    let s = parse_scenario(&serde_json::json!({
        "domain": { "length_m": 0.6, "width_m": 0.2, "cells_x": 64, "cells_y": 32 },
        "obstacles": [{ "type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08 }],
        "schedule": { "end_time_s": 0.6, "drain_start_s": 0.4, "snapshot_interval_s": 0.3 },
        "numerics": { "max_time_step_s": null, "convergence_levels": 3 }
    }))
    .unwrap();
    let mut run = Run::new(&s, 1).unwrap();
    while !matches!(run.advance().unwrap(), Advance::Finished) {}
    let group = |run: &Run| {
        let mut result = run.finish();
        let go = |_, _: &Progress| ControlFlow::Continue(());
        attach_convergence(&s, &mut result, 1, CpuLevel::Generic, go).unwrap();
        let mut group = result.convergence.expect("three levels: a group");
        group.levels.iter_mut().for_each(|l| l.wall_time_s = 0.0);
        group
    };
    let first = group(&run);
    let resumed = Run::resume(&s, 1, &run.checkpoint()).unwrap();
    assert_eq!(group(&resumed), first);
    assert_eq!(first.levels.len(), 3);
    assert_eq!(first.obstacles.len(), 1, "one obstacle: one entry");
    assert_eq!(first.obstacles[0].force_x_n.values.len(), 3);
    assert_eq!((first.levels[2].cells_x, first.levels[2].cells_y), (16, 8));
    let stop = |_, _: &Progress| ControlFlow::Break(());
    let mut result = run.finish();
    let stopped = attach_convergence(&s, &mut result, 1, CpuLevel::Generic, stop);
    assert!(matches!(stopped, Err(LevelError::Stopped)) && result.convergence.is_none());
}

fn progress(percent: f64, eta_s: Option<f64>) -> Progress {
    Progress {
        time_s: 0.0,
        end_time_s: 1.0,
        step: 0,
        percent,
        cell_steps_per_s: 1.0,
        eta_s,
        cell_steps: 0,
    }
}

#[test]
fn overall_progress_weighs_each_grid_by_its_share() {
    let shares = [0.8, 0.15, 0.05];
    let p = overall_progress(&shares, 0, progress(50.0, Some(10.0)));
    assert!((p.percent - 40.0).abs() < 1e-12);
    // 0.4 of the fine share is left in 10 s; 0.6 of all work is left: 15 s.
    assert!((p.eta_s.unwrap() - 15.0).abs() < 1e-9, "{p:?}");
    let p = overall_progress(&shares, 2, progress(100.0, Some(0.0)));
    assert!(
        (p.percent - 100.0).abs() < 1e-9 && p.eta_s.is_none(),
        "{p:?}"
    );
    let alone = progress(30.0, Some(3.0));
    assert_eq!(overall_progress(&[1.0], 0, alone), alone);
}

/// One obstacle's `loads` entry with the given steady force, peak force and run-up; the rest
/// are values no assessment reads.
fn load(index: usize, force_n: [f64; 2], peak_force_x_n: f64, run_up_m: Option<f64>) -> LoadResult {
    LoadResult {
        index,
        force_x_n: force_n[0],
        force_y_n: force_n[1],
        peak_force_x_n,
        peak_force_y_n: 0.0,
        peak_force_time_s: 1.0,
        deposit_force_x_n: None,
        deposit_force_y_n: None,
        max_run_up_m: run_up_m,
        max_run_up_at_m: run_up_m.map(|_| [0.2, 0.0]),
    }
}

/// Roache's three-grid formulas written out (the module's doc): p, f_ext, GCI_fine.
fn roache(f: [f64; 3]) -> (f64, f64, f64) {
    let p = ((f[2] - f[1]) / (f[1] - f[0])).ln() / 2f64.ln();
    let d = 2f64.powf(p) - 1.0;
    (
        p,
        f[0] + (f[0] - f[1]) / d,
        1.25 * ((f[0] - f[1]) / f[0]).abs() / d,
    )
}

/// Hand-made grids, finest first. Obstacle 0: the steady force (60, 80) N scaled by 1, 0.96,
/// 0.80 (magnitude 100, 96, 80 N: differences −4 and −16, so p = 2, f_ext = 100 + 4/3 N,
/// GCI = 1.25 × 0.04 / 3 = 1.67 %), the peak 200, 190, 150 N (p = 2, f_ext = 203.33 N,
/// GCI = 1.25 × 0.05 / 3 = 2.08 %), the run-up 20, 18, 21 mm (oscillatory). Obstacle 1: the
/// flow never reaches it on the coarsest grid (run-up missing).
#[test]
fn obstacle_loads_get_roaches_order_extrapolation_and_gci() {
    let scale = [1.0, 0.96, 0.80];
    let grids: Vec<Vec<LoadResult>> = (0..3)
        .map(|g| {
            let s = scale[g];
            vec![
                load(
                    0,
                    [60.0 * s, 80.0 * s],
                    [200.0, 190.0, 150.0][g],
                    Some([0.020, 0.018, 0.021][g]),
                ),
                load(
                    1,
                    [5.0 + g as f64, 0.0],
                    6.0 - g as f64,
                    (g < 2).then_some(0.01),
                ),
            ]
        })
        .collect();
    let per_grid: Vec<&[LoadResult]> = grids.iter().map(|g| &g[..]).collect();
    let obstacles = obstacle_convergence(&per_grid);
    assert_eq!(obstacles.len(), 2);
    let o = &obstacles[0];
    assert_eq!(o.index, 0);
    let close =
        |a: Option<f64>, b: f64| a.is_some_and(|a| (a - b).abs() <= 1e-12 * b.abs().max(1.0));
    for (m, f, by_hand) in [
        (
            &o.force_magnitude_n,
            [100.0, 96.0, 80.0],
            (2.0, 100.0 + 4.0 / 3.0, 0.05 / 3.0),
        ),
        (
            &o.force_x_n,
            [60.0, 57.6, 48.0],
            (2.0, 60.0 + 2.4 / 3.0, 0.05 / 3.0),
        ),
        (
            &o.peak_force_x_n,
            [200.0, 190.0, 150.0],
            (2.0, 200.0 + 10.0 / 3.0, 1.25 * 0.05 / 3.0),
        ),
    ] {
        for (k, v) in m.values.iter().enumerate() {
            assert!(close(*v, f[k]), "{m:?}");
        }
        assert_eq!(m.status, ConvergenceStatus::Monotone, "{m:?}");
        let (p, ext, gci) = roache(f);
        assert!(
            (p - by_hand.0).abs() < 1e-9
                && (ext - by_hand.1).abs() < 1e-9
                && (gci - by_hand.2).abs() < 1e-12
        );
        assert!(close(m.observed_order, p) && close(m.order, p), "{m:?}");
        assert!(close(m.extrapolated, ext), "{m:?}");
        assert!(close(m.gci_fine, gci), "{m:?}");
        assert_eq!(m.safety_factor, 1.25);
    }
    assert_eq!(o.max_run_up_m.status, ConvergenceStatus::Oscillatory);
    assert_eq!(o.max_run_up_m.gci_fine, None);
    let o = &obstacles[1];
    assert_eq!(o.max_run_up_m.status, ConvergenceStatus::Missing);
    assert_eq!(o.max_run_up_m.values, [Some(0.01), Some(0.01), None]);
    // 5, 6, 7 N: equal differences do not shrink (p = 0): divergent, no GCI.
    assert_eq!(o.force_x_n.status, ConvergenceStatus::Divergent);
}

/// Two grids: the formal order 2 and Fs = 3. Peak 200 and 190 N: f_ext = 200 + 10/3 N,
/// GCI = 3 × 0.05 / 3 = 5 %.
#[test]
fn two_grids_assume_the_formal_order_for_the_loads() {
    let fine = [load(0, [100.0, 0.0], 200.0, Some(0.02))];
    let coarse = [load(0, [100.0, 0.0], 190.0, Some(0.016))];
    let o = &obstacle_convergence(&[&fine, &coarse])[0];
    let peak = &o.peak_force_x_n;
    assert_eq!(peak.status, ConvergenceStatus::AssumedOrder);
    assert_eq!(
        (peak.observed_order, peak.order, peak.safety_factor),
        (None, Some(2.0), 3.0)
    );
    assert!((peak.extrapolated.unwrap() - (200.0 + 10.0 / 3.0)).abs() < 1e-12);
    assert!((peak.gci_fine.unwrap() - 3.0 * (10.0 / 200.0) / 3.0).abs() < 1e-15);
    assert_eq!(o.force_x_n.status, ConvergenceStatus::Converged);
    // Run-up 20 and 16 mm: GCI = 3 × 0.2 / 3 = 20 %, above the warning's 10 %.
    assert!((o.max_run_up_m.gci_fine.unwrap() - 0.2).abs() < 1e-12);
}

/// The names the `high_gci` warning gives, and a group stored before the loads had an
/// uncertainty (no `obstacles` member) still reads back.
#[test]
fn named_quantities_and_old_groups() {
    let fine = [load(0, [100.0, 0.0], 200.0, Some(0.02))];
    let coarse = [load(0, [100.0, 0.0], 190.0, Some(0.016))];
    let metric = MetricConvergence::assess(&[Some(1.0), Some(1.0)]);
    let group = Convergence {
        refinement_ratio: 2.0,
        levels: vec![],
        metrics: ConvergenceMetrics {
            dead_zone_length_m: metric.clone(),
            vacuum_length_m: metric.clone(),
            stagnation_thickness_m: metric.clone(),
            far_field_thickness_m: metric,
        },
        obstacles: obstacle_convergence(&[&fine, &coarse]),
    };
    let names: Vec<String> = group.named().into_iter().map(|(n, _)| n).collect();
    assert_eq!(
        names,
        [
            "steady.dead_zone_length_m",
            "steady.vacuum_length_m",
            "steady.stagnation_thickness_m",
            "deposit.far_field_thickness_m",
            "loads.0.force_x_n",
            "loads.0.force_magnitude_n",
            "loads.0.peak_force_x_n",
            "loads.0.max_run_up_m",
        ]
    );
    let warnings = crate::scenario::warnings::of_gci(
        group.named().iter().map(|(n, c)| (n.as_str(), c.gci_fine)),
    );
    assert_eq!(warnings.len(), 1, "only the run-up's 20 %: {warnings:?}");
    assert!(
        warnings[0].message.contains("loads.0.max_run_up_m"),
        "{warnings:?}"
    );
    let mut json = serde_json::to_value(&group).unwrap();
    json.as_object_mut().unwrap().remove("obstacles");
    let old: Convergence = serde_json::from_value(json).unwrap();
    assert_eq!(old.obstacles, []);
    assert_eq!(old.metrics, group.metrics);
}
