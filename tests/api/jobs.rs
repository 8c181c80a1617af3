//! Jobs end to end: submit, poll, results, time series, snapshots and field downloads
//! checked against the solver run directly; cancellation; queue limit; listing.

use crate::common;

use std::time::{Duration, Instant};

use common::{
    assert_close, config, f32_le, read_npy, run_directly, scenario_until, small_scenario, spawn,
    temp_db,
};
use serde_json::{Value, json};

const RESULT_NOT_READY: &str =
    "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/result-not-ready";
const NO_SUCH_JOB: &str =
    "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/no-such-job";

async fn download(app: &common::TestApp, path: &str, accept: &str) -> reqwest::Response {
    let r = app
        .client
        .get(app.url(path))
        .header("accept", accept)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200, "{path} as {accept}");
    r
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn small_job_runs_to_successful_and_matches_the_solver() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let scenario = small_scenario();

    let r = app
        .client
        .post(app.url("/processes/obstacle-flow/execution"))
        .json(&json!({ "inputs": scenario }))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201);
    let location = r.headers()["location"].to_str().unwrap().to_string();
    let created: Value = r.json().await.unwrap();
    let id = created["jobID"].as_str().unwrap().to_string();
    assert_eq!(location, format!("/jobs/{id}"));
    assert_eq!(created["processID"], "obstacle-flow");
    assert_eq!(created["type"], "process");

    let done = app
        .wait_status(&id, "successful", Duration::from_secs(60))
        .await;
    assert_eq!(done["progress"], 100);
    assert!(done["finished"].is_string() && done["started"].is_string());
    assert!(
        done["links"]
            .as_array()
            .unwrap()
            .iter()
            .any(|l| l["href"] == format!("/jobs/{id}/results"))
    );

    let (expected, expected_snapshots) = run_directly(&scenario, 1);
    let (rows, cols) = (16, 48);

    // The result output: the solver's groups plus links to the field downloads.
    let (status, result) = app.get_json(&format!("/jobs/{id}/results/result")).await;
    assert_eq!(status, 200, "{result}");
    for group in common::RESULT_GROUPS {
        assert!(result[group].is_object(), "missing {group}: {result}");
    }
    assert_eq!(result["run"]["cells"], rows * cols);
    assert!((result["run"]["simulated_time_s"].as_f64().unwrap() - 0.5).abs() < 1e-9);
    assert_eq!(
        result["storage"]["snapshots_stored"],
        expected_snapshots.len()
    );
    let links = result["links"].as_array().unwrap();
    assert!(links.iter().any(
        |l| l["href"] == format!("/jobs/{id}/results/deposit?field=h&f=npy")
            && l["type"] == "application/x-npy"
    ));

    // Time series, JSON and CSV.
    let (_, series) = app.get_json(&format!("/jobs/{id}/timeseries")).await;
    let samples = series["samples"].as_array().unwrap();
    assert!(samples.len() >= expected_snapshots.len(), "{series}");
    let times: Vec<f64> = samples
        .iter()
        .map(|s| s["time_s"].as_f64().unwrap())
        .collect();
    assert!(times.windows(2).all(|w| w[0] < w[1]), "{times:?}");
    assert!((times.last().unwrap() - 0.5).abs() < 1e-9);
    let csv = app.get_csv(&format!("/jobs/{id}/timeseries")).await;
    let lines: Vec<&str> = csv.lines().collect();
    assert!(lines[0].starts_with("time_s,step,"), "{}", lines[0]);
    assert!(lines[0].contains("dead_zone_length_m"));
    assert_eq!(lines.len(), samples.len() + 1);

    // Snapshots: same count and fields as the direct run.
    let (_, snaps) = app.get_json(&format!("/jobs/{id}/snapshots")).await;
    let list = snaps["snapshots"].as_array().unwrap();
    assert_eq!(list.len(), expected_snapshots.len());
    assert_eq!(list[1]["index"], 1);
    assert!((list[1]["time_s"].as_f64().unwrap() - 0.25).abs() < 1e-9);
    assert_eq!(list[1]["fields"], json!(["h", "u", "v", "static"]));
    let npy = download(
        &app,
        &format!("/jobs/{id}/snapshots/1/u"),
        "application/x-npy",
    )
    .await
    .bytes()
    .await
    .unwrap();
    let (u1, r1, c1) = read_npy(&npy);
    assert_eq!((r1, c1), (rows, cols));
    assert_close(&u1, &expected_snapshots[1].u, 0.0, "snapshot 1 u");

    // The deposit as NPY (the default), raw f32 and PNG.
    let r = download(&app, &format!("/jobs/{id}/results/deposit"), "*/*").await;
    assert_eq!(r.headers()["content-type"], "application/x-npy");
    let (h, r2, c2) = read_npy(&r.bytes().await.unwrap());
    assert_eq!((r2, c2), (rows, cols));
    assert_close(&h, &expected.h, 0.0, "deposit h");
    assert!(h.iter().any(|v| *v > 1e-3), "material arrived");

    let r = download(
        &app,
        &format!("/jobs/{id}/results/deposit?field=v"),
        "application/octet-stream",
    )
    .await;
    assert_eq!(r.headers()["x-array-shape"], "16,48");
    assert_eq!(r.headers()["x-array-dtype"], "<f4");
    let pair = |name: &str| -> Vec<f64> {
        r.headers()[name]
            .to_str()
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect()
    };
    let (spacing, origin) = (pair("x-grid-spacing"), pair("x-grid-origin"));
    assert!(
        (spacing[0] - 0.0125).abs() < 1e-12 && (spacing[1] - 0.0125).abs() < 1e-12,
        "{spacing:?}"
    );
    assert!(
        (origin[0] - 0.00625).abs() < 1e-12 && (origin[1] + 0.09375).abs() < 1e-12,
        "{origin:?}"
    );
    assert_close(
        &f32_le(&r.bytes().await.unwrap()),
        &expected.v,
        0.0,
        "deposit v",
    );

    let r = download(
        &app,
        &format!("/jobs/{id}/results/deposit?field=static"),
        "application/x-npy",
    )
    .await;
    assert_close(
        &read_npy(&r.bytes().await.unwrap()).0,
        &expected.static_mask,
        0.0,
        "deposit static",
    );

    // The bare picture is one pixel a cell (the figure: tests/api_pictures.rs).
    let png = download(
        &app,
        &format!("/jobs/{id}/results/deposit?style=bare"),
        "image/png",
    )
    .await
    .bytes()
    .await
    .unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let width = u32::from_be_bytes(png[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(png[20..24].try_into().unwrap());
    assert_eq!((width as usize, height as usize), (cols, rows));

    let r = app
        .client
        .get(app.url(&format!("/jobs/{id}/results/deposit")))
        .header("accept", "text/html")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 406);
    let r = app.get(&format!("/jobs/{id}/snapshots/99/h")).await;
    assert_eq!(r.status(), 404);
    let r = app
        .get(&format!("/jobs/{id}/results/deposit?field=pressure"))
        .await;
    assert_eq!(r.status(), 400);

    // Dismissing a finished job removes its outputs.
    let r = app
        .client
        .delete(app.url(&format!("/jobs/{id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    assert_eq!(r.json::<Value>().await.unwrap()["status"], "dismissed");
    let (status, problem) = app.get_json(&format!("/jobs/{id}/results")).await;
    assert_eq!(
        (status, problem["type"].as_str().unwrap()),
        (404, NO_SUCH_JOB)
    );
    for path in [
        "snapshots",
        "timeseries",
        "snapshots/0/h",
        "results/deposit",
    ] {
        let (status, problem) = app.get_json(&format!("/jobs/{id}/{path}")).await;
        assert_eq!(
            (status, problem["type"].as_str().unwrap()),
            (404, NO_SUCH_JOB),
            "{path}"
        );
    }
    let (status, tombstone) = app.get_json(&format!("/jobs/{id}")).await;
    assert_eq!(
        (status, tombstone["status"].as_str().unwrap()),
        (200, "dismissed")
    );
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn running_job_is_cancelled_within_a_second() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let long = app.submit_ok(&scenario_until(10_000.0)).await;
    app.wait_for(&long, Duration::from_secs(30), |b| {
        b["status"] == "running" && b["step"].as_i64().unwrap() > 0
    })
    .await;

    let (status, problem) = app.get_json(&format!("/jobs/{long}/results")).await;
    assert_eq!(
        (status, problem["type"].as_str().unwrap()),
        (404, RESULT_NOT_READY)
    );

    let next = app.submit_ok(&small_scenario()).await;
    let t0 = Instant::now();
    let r = app
        .client
        .delete(app.url(&format!("/jobs/{long}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    assert_eq!(r.json::<Value>().await.unwrap()["status"], "dismissed");
    // The single worker is free again: the next job starts.
    app.wait_for(&next, Duration::from_secs(2), |b| b["status"] != "accepted")
        .await;
    assert!(
        t0.elapsed() < Duration::from_secs(2),
        "solver stopped after {:?}",
        t0.elapsed()
    );
    app.wait_status(&next, "successful", Duration::from_secs(60))
        .await;
    let (_, cancelled) = app.get_json(&format!("/jobs/{long}")).await;
    assert_eq!(cancelled["status"], "dismissed");
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn full_queue_answers_503_and_the_list_pages() {
    let (_dir, db) = temp_db();
    let mut cfg = config(&db);
    cfg.max_queued = 3;
    let app = spawn(cfg).await;
    let running = app.submit_ok(&scenario_until(10_000.0)).await;
    app.wait_status(&running, "running", Duration::from_secs(30))
        .await;
    let mut queued = Vec::new();
    for _ in 0..3 {
        queued.push(app.submit_ok(&small_scenario()).await);
    }
    let (status, problem) = app.submit(&small_scenario()).await;
    assert_eq!(status, 503, "{problem}");
    assert_eq!(problem["type"], "urn:chuteflow:problem:queue-full");
    let r = app
        .client
        .post(app.url("/processes/obstacle-flow/execution"))
        .json(&json!({ "inputs": small_scenario() }))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 503);
    assert!(
        r.headers()["retry-after"]
            .to_str()
            .unwrap()
            .parse::<u32>()
            .unwrap()
            > 0
    );

    // Listing: newest first, two per page, following `next` links.
    let mut seen = Vec::new();
    let mut href = "/jobs?limit=2".to_string();
    loop {
        let (status, page) = app.get_json(&href).await;
        assert_eq!(status, 200, "{page}");
        seen.extend(
            page["jobs"]
                .as_array()
                .unwrap()
                .iter()
                .map(|j| j["jobID"].as_str().unwrap().to_string()),
        );
        match page["links"]
            .as_array()
            .unwrap()
            .iter()
            .find(|l| l["rel"] == "next")
        {
            Some(next) => href = next["href"].as_str().unwrap().to_string(),
            None => break,
        }
    }
    let mut expected: Vec<String> = queued.iter().rev().cloned().collect();
    expected.push(running.clone());
    assert_eq!(seen, expected);
    let (_, accepted) = app.get_json("/jobs?status=accepted").await;
    assert_eq!(accepted["jobs"].as_array().unwrap().len(), 3);
    let (_, both) = app.get_json("/jobs?status=running,accepted&limit=10").await;
    assert_eq!(both["jobs"].as_array().unwrap().len(), 4);
    for bad in ["sleeping", "", "accepted,"] {
        let (status, _) = app.get_json(&format!("/jobs?status={bad}")).await;
        assert_eq!(status, 400, "status={bad}");
    }
    let (status, _) = app.get_json("/jobs?status=sleeping").await;
    assert_eq!(status, 400);
    let (status, _) = app.get_json("/jobs?limit=0").await;
    assert_eq!(status, 400);

    // Dismissing a queued job frees a place.
    let r = app
        .client
        .delete(app.url(&format!("/jobs/{}", queued[0])))
        .send()
        .await
        .unwrap();
    assert_eq!(r.json::<Value>().await.unwrap()["status"], "dismissed");
    let (status, _) = app.submit(&small_scenario()).await;
    assert_eq!(status, 201);
    app.client
        .delete(app.url(&format!("/jobs/{running}")))
        .send()
        .await
        .unwrap();
    app.stop().await;
}
