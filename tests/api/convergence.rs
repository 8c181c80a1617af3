//! Grid convergence through the API (issue 13): `numerics.convergence_levels` 2 and 3 run
//! the scenario on grids coarser by 2 and 4 and report the `convergence` group; its values
//! on the coarse grids are those of separate jobs on those grids, its fine values the job's
//! own `steady`/`deposit` values, and each obstacle's loads and run-up likewise (issue 29);
//! bad levels and grids that do not nest are 422 with their pointers; the cost estimate
//! grows by the coarse grids' share.

use crate::common;

use std::time::Duration;

use common::{config, spawn, temp_db};
use serde_json::{Value, json};

/// The four quantities of the group and where each job's result holds them.
const METRICS: [(&str, &str); 4] = [
    ("dead_zone_length_m", "steady"),
    ("vacuum_length_m", "steady"),
    ("stagnation_thickness_m", "steady"),
    ("far_field_thickness_m", "deposit"),
];

/// A tiny case with a dead zone, a vacuum and a deposit: 0.6 × 0.2 m at 64 × 32 cells
/// (coarsest 16 × 8), the 3 × 8 cm block at x = 0.2 m, fed for 1.5 s then drained for 0.5 s,
/// CFL-limited; `levels` grids.
fn scenario(cells_x: usize, cells_y: usize, levels: u32) -> Value {
    json!({
        "name": "convergence",
        "domain": { "length_m": 0.6, "width_m": 0.2, "cells_x": cells_x, "cells_y": cells_y },
        "obstacles": [{ "type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08 }],
        "schedule": { "end_time_s": 2.0, "drain_start_s": 1.5, "drain_duration_s": 0.5, "snapshot_interval_s": 1.0 },
        "numerics": { "max_time_step_s": null, "deposit_max_time_step_s": null, "convergence_levels": levels }
    })
}

async fn result_of(app: &common::TestApp, id: &str) -> Value {
    app.wait_status(id, "successful", Duration::from_secs(300))
        .await;
    let (code, result) = app.get_json(&format!("/jobs/{id}/results/result")).await;
    assert_eq!(code, 200, "{result}");
    result
}

async fn dry_run(app: &common::TestApp, s: &Value) -> Value {
    let (code, body) = app
        .post_json("/scenarios/validate", &json!({ "inputs": s }))
        .await;
    assert_eq!(code, 200, "{body}");
    body
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn three_levels_report_the_values_of_separate_coarse_jobs() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let three = app.submit_ok(&scenario(64, 32, 3)).await;
    let two = app.submit_ok(&scenario(64, 32, 2)).await;
    let fine = app.submit_ok(&scenario(64, 32, 1)).await;
    let half = app.submit_ok(&scenario(32, 16, 1)).await;
    let quarter = app.submit_ok(&scenario(16, 8, 1)).await;
    let three = result_of(&app, &three).await;
    let two = result_of(&app, &two).await;
    let alone = [
        result_of(&app, &fine).await,
        result_of(&app, &half).await,
        result_of(&app, &quarter).await,
    ];
    assert!(alone[0].get("convergence").is_none(), "one level: no group");

    let group = &three["convergence"];
    assert_eq!(group["refinement_ratio"], 2.0, "{group}");
    let levels = group["levels"].as_array().expect("levels");
    let grids: Vec<(u64, u64)> = levels
        .iter()
        .map(|l| {
            (
                l["cells_x"].as_u64().unwrap(),
                l["cells_y"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(grids, [(64, 32), (32, 16), (16, 8)]);
    for (k, level) in levels.iter().enumerate() {
        assert!((num(&level["dx_m"]) - 0.6 / grids[k].0 as f64).abs() < 1e-15);
        // Each grid took the steps of its separate job (the same run).
        assert_eq!(level["steps"], alone[k]["run"]["steps"], "grid {k}");
    }
    assert_eq!(levels[0]["steps"], three["run"]["steps"]);
    let walls: Vec<f64> = levels.iter().map(|l| num(&l["wall_time_s"])).collect();
    eprintln!(
        "wall time of the grids: {walls:?} s; of the single-grid job: {} s",
        num(&alone[0]["run"]["wall_time_s"])
    );

    for (metric, group_name) in METRICS {
        let m = &group["metrics"][metric];
        let values = m["values"].as_array().expect("values");
        assert_eq!(values.len(), 3, "{metric}: {m}");
        // Exactly equal: every grid is the same deterministic run (same configuration,
        // same code, one solver thread) as its separate job, and the values pass through
        // the same f64 → JSON serialisation.
        assert_eq!(
            values[0], three[group_name][metric],
            "{metric}: the job's own"
        );
        for k in 0..3 {
            assert_eq!(
                values[k], alone[k][group_name][metric],
                "{metric} on grid {k}"
            );
        }
        assert_eq!(m["safety_factor"], 1.25, "{metric}");
        check_arithmetic(metric, m);
        // Two levels: the same two finest values, the formal order and Fs = 3.
        let m2 = &two["convergence"]["metrics"][metric];
        assert_eq!(
            m2["values"].as_array().unwrap()[..],
            values[..2],
            "{metric}"
        );
        assert_eq!(m2["observed_order"], Value::Null, "{metric}");
        assert_eq!(m2["safety_factor"], 3.0, "{metric}");
        if values[..2].iter().all(Value::is_number) && values[0] != values[1] {
            assert_eq!(
                (&m2["status"], &m2["order"]),
                (&json!("assumed_order"), &json!(2.0))
            );
        }
        eprintln!("{metric}: {m}");
    }
    // Each obstacle's loads and run-up: the separate jobs' `loads` values on every grid,
    // Roache's arithmetic on them, Fs = 3 and the formal order with two grids.
    let obstacles = group["obstacles"].as_array().expect("obstacles");
    assert_eq!(obstacles.len(), 1, "{group}");
    let o = &obstacles[0];
    assert_eq!(o["index"], 0);
    for key in [
        "force_x_n",
        "force_magnitude_n",
        "peak_force_x_n",
        "max_run_up_m",
    ] {
        let m = &o[key];
        let values = m["values"].as_array().expect("values");
        assert_eq!(values.len(), 3, "{key}: {m}");
        for k in 0..3 {
            let load = &alone[k]["loads"][0];
            if key == "force_magnitude_n" {
                // From the parsed components: within a few ulps of the service's own
                // hypot of the unrounded ones (JSON parsing need not round-trip the last bit).
                let magnitude = num(&load["force_x_n"]).hypot(num(&load["force_y_n"]));
                assert!(
                    (num(&values[k]) - magnitude).abs() <= 1e-14 * magnitude,
                    "grid {k}"
                );
            } else {
                assert_eq!(values[k], load[key], "{key} on grid {k}");
            }
        }
        assert_eq!(m["safety_factor"], 1.25, "{key}");
        check_arithmetic(key, m);
        let m2 = &two["convergence"]["obstacles"][0][key];
        assert_eq!(m2["values"].as_array().unwrap()[..], values[..2], "{key}");
        assert_eq!(m2["safety_factor"], 3.0, "{key}");
        if values[..2].iter().all(Value::is_number) && values[0] != values[1] {
            let f: Vec<f64> = values[..2].iter().map(num).collect();
            assert_eq!(m2["status"], "assumed_order", "{key}: {m2}");
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
            assert!(
                close(num(&m2["extrapolated"]), f[0] + (f[0] - f[1]) / 3.0),
                "{key}: {m2}"
            );
            let gci = 3.0 * ((f[0] - f[1]) / f[0]).abs() / 3.0;
            assert!(close(num(&m2["gci_fine"]), gci), "{key}: {m2}");
        }
        eprintln!("obstacle 0 {key}: {m}");
    }
    // A GCI above 10 % is a high_gci warning naming the quantity and the obstacle.
    for (result, levels) in [(&three, 3), (&two, 2)] {
        let o = &result["convergence"]["obstacles"][0];
        for key in [
            "force_x_n",
            "force_magnitude_n",
            "peak_force_x_n",
            "max_run_up_m",
        ] {
            let name = format!("loads.0.{key}");
            let warned = result["warnings"].as_array().unwrap().iter().any(|w| {
                w["code"] == "high_gci"
                    && w["message"]
                        .as_str()
                        .unwrap()
                        .contains(&format!("of {name} is"))
            });
            let high = o[key]["gci_fine"].as_f64().is_some_and(|g| g > 0.10);
            assert_eq!(warned, high, "{levels} levels, {name}: {}", o[key]);
        }
    }
    // The fine result itself is the single-grid job's.
    for (metric, group_name) in METRICS {
        assert_eq!(three[group_name][metric], alone[0][group_name][metric]);
    }
    app.stop().await;
}

/// p, f_ext and the GCI recomputed from the reported values; nulls with a reason otherwise.
fn check_arithmetic(metric: &str, m: &Value) {
    let status = m["status"].as_str().unwrap();
    if status != "monotone" {
        for key in ["observed_order", "order", "extrapolated", "gci_fine"] {
            assert_eq!(m[key], Value::Null, "{metric}: {m}");
        }
        assert!(m["reason"].is_string(), "{metric}: {m}");
        return;
    }
    let f: Vec<f64> = m["values"].as_array().unwrap().iter().map(num).collect();
    let p = ((f[2] - f[1]) / (f[1] - f[0])).ln() / 2f64.ln();
    let denominator = 2f64.powf(p) - 1.0;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    assert!(close(num(&m["observed_order"]), p), "{metric}: {m}");
    assert!(
        close(num(&m["extrapolated"]), f[0] + (f[0] - f[1]) / denominator),
        "{metric}: {m}"
    );
    let gci = 1.25 * ((f[0] - f[1]) / f[0]).abs() / denominator;
    assert!(close(num(&m["gci_fine"]), gci), "{metric}: {m}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bad_levels_and_grids_that_do_not_nest_are_422_with_their_pointers() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let cases = [
        (scenario(64, 32, 0), "/inputs/numerics/convergence_levels"),
        (scenario(64, 32, 4), "/inputs/numerics/convergence_levels"),
        (
            {
                let mut s = scenario(64, 32, 1);
                s["numerics"]["convergence_levels"] = json!("3");
                s
            },
            "/inputs/numerics/convergence_levels",
        ),
        (scenario(66, 32, 3), "/inputs/domain/cells_x"),
        (scenario(64, 12, 3), "/inputs/domain/cells_y"),
    ];
    for (s, pointer) in cases {
        for path in ["/processes/obstacle-flow/execution", "/scenarios/validate"] {
            let r = app
                .client
                .post(app.url(path))
                .json(&json!({ "inputs": s }))
                .send()
                .await
                .unwrap();
            assert_eq!(r.status(), 422, "{path}: {s}");
            assert_eq!(r.headers()["content-type"], "application/problem+json");
            let problem: Value = r.json().await.unwrap();
            let errors = problem["errors"].as_array().unwrap();
            assert_eq!(errors.len(), 1, "{path}: {problem}");
            assert_eq!(errors[0]["pointer"], pointer, "{path}: {problem}");
            assert!(!errors[0]["reason"].as_str().unwrap().is_empty());
        }
    }
    let (_, list) = app.get_json("/jobs").await;
    assert_eq!(
        list["jobs"].as_array().unwrap().len(),
        0,
        "no job was created"
    );
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_cost_estimate_grows_by_the_coarse_levels() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    // On the uniform grid: refinement patches snap to each grid's cells and its nesting
    // margin, so refined levels cost about, not exactly, 1/8^k.
    let uniform = |levels| {
        let mut s = scenario(64, 32, levels);
        s["numerics"]["refinement"] = json!("none");
        s
    };
    let one = dry_run(&app, &uniform(1)).await["cost"].clone();
    assert_eq!(one["convergence_levels"], json!([]));
    assert_eq!(one["convergence_seconds"], 0.0);
    assert_eq!(one["cell_updates_per_step"], one["cells"]);
    let three = dry_run(&app, &uniform(3)).await["cost"].clone();
    // The fine grid's own figures are unchanged.
    for key in ["cells", "time_step_s", "estimated_steps", "setup_seconds"] {
        assert_eq!(three[key], one[key], "{key}");
    }
    let coarse = three["convergence_levels"].as_array().expect("levels");
    assert_eq!(coarse.len(), 2, "{three}");
    // Refined (the default), a step's cost counts the patches' fine updates too.
    let fine_cell_steps = num(&one["cell_updates_per_step"]) * num(&one["estimated_steps"]);
    let mut added = 0.0;
    for (k, level) in coarse.iter().enumerate() {
        let factor = 2u64.pow(k as u32 + 1);
        assert_eq!(level["cells_x"], 64 / factor);
        assert_eq!(level["cells_y"], 32 / factor);
        // CFL-limited: the step grows with the cell size, so a level costs about 1/8^k.
        let dt_ratio = num(&level["time_step_s"]) / num(&one["time_step_s"]);
        assert!((dt_ratio - factor as f64).abs() < 1e-9, "{level}");
        let cell_steps = num(&level["cell_updates_per_step"]) * num(&level["estimated_steps"]);
        let relative = num(&level["relative_cost"]);
        assert!(
            (relative - cell_steps / fine_cell_steps).abs() < 1e-12,
            "{level}"
        );
        let eighth = 8f64.powi(-(k as i32 + 1));
        assert!((relative / eighth - 1.0).abs() < 0.05, "{level}");
        added += num(&level["estimated_seconds"]);
    }
    assert!((num(&three["convergence_seconds"]) - added).abs() < 1e-12);
    let grown = num(&three["estimated_seconds"]) - num(&one["estimated_seconds"]);
    assert!((grown - added).abs() < 1e-9 * added, "{grown} vs {added}");
    app.stop().await;
}
