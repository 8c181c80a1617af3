//! Loads, run-up and peak fields through the API (issue 12): the `loads` group, the forces
//! in the time series, and the peak-field downloads, against the solver's own numbers and
//! against each other (pressure = ρ × speed²).

use crate::common;

use std::time::Duration;

use common::{config, read_npy, scenario_until, spawn, temp_db};
use serde_json::Value;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_finished_job_reports_loads_run_up_and_peak_fields() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    // 1.5 s: the flow (0.34 m/s) reaches the block at x = 0.2 m and wraps around it.
    let id = app.submit_ok(&scenario_until(1.5)).await;
    app.wait_status(&id, "successful", Duration::from_secs(120))
        .await;

    let (code, result) = app.get_json(&format!("/jobs/{id}/results/result")).await;
    assert_eq!(code, 200, "{result}");
    let loads = result["loads"].as_array().expect("loads group");
    assert_eq!(loads.len(), 1, "one entry per obstacle: {loads:?}");
    let load = &loads[0];
    assert_eq!(load["index"], 0);
    let (fx, peak) = (num(load, "force_x_n"), num(load, "peak_force_x_n"));
    assert!(fx > 0.0 && peak >= fx, "steady {fx} N, peak {peak} N");
    assert!(num(load, "force_y_n").abs() < 0.05 * fx, "{load}");
    assert!(
        load["deposit_force_x_n"].is_null(),
        "no drainage, no deposit force"
    );
    let run_up = num(load, "max_run_up_m");
    assert!(run_up > num(&result["inflow"], "thickness_m"), "{load}");
    let at = load["max_run_up_at_m"].as_array().unwrap();
    assert!(
        num(&at[0], "") < 0.2,
        "run-up upstream of the block's rear: {at:?}"
    );
    assert!(result["steady"]["obstacles"].as_array().unwrap().len() == 1);

    // The time series carries the force; its last sample is the steady force.
    let csv = app.get_csv(&format!("/jobs/{id}/timeseries")).await;
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|c| *c == "force_x_n_0")
        .expect("force column");
    let last: Vec<&str> = csv.lines().last().unwrap().split(',').collect();
    let last_fx: f64 = last[col].parse().unwrap();
    assert!((last_fx - fx).abs() <= 1e-9 * fx, "{last_fx} vs {fx}");

    // Peak fields: the run-up is the peak thickness beside the block; pressure = ρ speed².
    let field = |name: &str| {
        let path = format!("/jobs/{id}/results/peak?field={name}");
        let app = &app;
        async move {
            let r = app.get(&path).await;
            assert_eq!(r.status(), 200, "{path}");
            read_npy(&r.bytes().await.unwrap())
        }
    };
    let (h, rows, cols) = field("h").await;
    assert_eq!((rows, cols), (16, 48));
    // In f32, the fields' precision: the run-up is an f32 peak written to JSON, and serde_json
    // may read it back one f64 ulp off.
    let max_h = h.iter().fold(0f32, |m, x| m.max(*x));
    assert!(max_h >= run_up as f32, "peak h {max_h} ≥ run-up {run_up}");
    let (speed, ..) = field("speed").await;
    let (pressure, ..) = field("pressure").await;
    let rho = 1600.0f32;
    for k in 0..speed.len() {
        let expected = rho * speed[k] * speed[k];
        assert!(
            (pressure[k] - expected).abs() <= 1e-5 * expected.max(1e-3),
            "cell {k}"
        );
    }
    assert!(
        speed.iter().any(|s| *s > 0.2),
        "the inflow speed shows in the peak speed"
    );
    let (times, ..) = field("time_h").await;
    assert!(times.iter().all(|t| (0.0..=1.5 + 1e-6).contains(t)));

    let r = app
        .get(&format!("/jobs/{id}/results/peak?field=depth"))
        .await;
    assert_eq!(r.status(), 400);
    let problem: Value = r.json().await.unwrap();
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .contains("time_pressure"),
        "{problem}"
    );
    app.stop().await;
}

fn num(v: &Value, key: &str) -> f64 {
    let v = if key.is_empty() { v } else { &v[key] };
    v.as_f64().unwrap_or_else(|| panic!("{key}: {v}"))
}
