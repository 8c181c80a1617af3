//! The fleet as one process shows it: `GET /workers` lists this server's workers (their
//! heartbeat), `/health` names the back end and counts live workers, a job's statusInfo
//! names its worker and attempts, and `GET /metrics` answers in the Prometheus text format
//! with the jobs, the queue per group and the request latency.

use std::time::Duration;

use crate::common::{config, small_scenario, spawn, temp_db};

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn workers_health_status_and_metrics_show_the_fleet() {
    let (_dir, db) = temp_db();
    let mut cfg = config(&db);
    // Heartbeats every 0.2 s, so the first lands at once and is fresh.
    cfg.work.lease_renew_s = 0.2;
    cfg.work.lease_s = 2.0;
    let app = spawn(cfg).await;
    let id = app.api.submit_ok(&small_scenario()).await;
    let done = app
        .api
        .wait_status(&id, "successful", Duration::from_secs(60))
        .await;
    let me = std::process::id();
    let worker = done["worker"].as_str().expect("the job names its worker");
    assert!(worker.ends_with(&format!("/{me}")), "{done}");
    assert_eq!(done["attempts"], serde_json::json!([worker]), "{done}");

    let (code, workers) = app.api.get_json("/workers").await;
    assert_eq!(code, 200, "{workers}");
    let listed = workers["workers"].as_array().unwrap();
    assert_eq!(listed.len(), 1, "{workers}");
    assert_eq!(listed[0]["pid"].as_u64(), Some(u64::from(me)));
    assert_eq!(listed[0]["role"], "serve");
    assert_eq!(listed[0]["slots"], 1);
    let (_, health) = app.api.get_json("/health").await;
    assert_eq!(health["backend"], "sqlite", "{health}");
    assert_eq!(health["live_workers"], 1, "{health}");

    // A queued job that cannot run yet shows in the queue depth: the one worker is busy.
    let mut long = small_scenario();
    long["schedule"]["end_time_s"] = serde_json::json!(30.0);
    long["numerics"]["max_time_step_s"] = serde_json::json!(0.0001);
    let busy = app.api.submit_ok(&long).await;
    app.api
        .wait_status(&busy, "running", Duration::from_secs(30))
        .await;
    let queued = app.api.submit_ok(&long).await;
    let r = app.api.get("/metrics").await;
    assert_eq!(r.status(), 200);
    let content_type = r.headers()["content-type"].to_str().unwrap().to_string();
    assert!(
        content_type.starts_with("text/plain; version=0.0.4"),
        "{content_type}"
    );
    let text = r.text().await.unwrap();
    for line in [
        "chuteflow_jobs{status=\"successful\"} 1",
        "chuteflow_jobs{status=\"running\"} 1",
        "chuteflow_jobs{status=\"accepted\"} 1",
        "chuteflow_queue_depth{group=\"single\"} 1",
        "chuteflow_running_jobs 1",
        "chuteflow_live_workers 1",
    ] {
        assert!(text.lines().any(|l| l == line), "no {line:?} in\n{text}");
    }
    assert!(
        text.contains("chuteflow_http_request_duration_seconds_count{method=\"GET\",route=\"/jobs/{jobId}\",status=\"200\"}"),
        "{text}"
    );
    for job in [busy, queued] {
        let r = crate::common::client()
            .delete(app.api.url(&format!("/jobs/{job}")))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200);
    }
    app.stop().await;
}

/// With named clients `/metrics` needs a token; `CHUTEFLOW_METRICS_BIND` serves it alone on a
/// second address without one. `chuteflow_cell_steps_total` is every cell update solved:
/// for one uninterrupted job on the uniform grid, its steps times its cells, exactly.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn metrics_bind_serves_metrics_alone_and_cell_steps_add_up() {
    let (dir, db) = temp_db();
    let clients = dir.path().join("clients.json");
    let token = "metrics-test-token";
    let entry = serde_json::json!([{ "name": "ops", "token": token, "role": "submitter" }]);
    std::fs::write(&clients, entry.to_string()).unwrap();
    let mut cfg = config(&db);
    cfg.tokens_file = Some(clients);
    cfg.metrics_bind = Some("127.0.0.1:0".into());
    let app = spawn(cfg).await;
    let metrics = format!(
        "http://{}",
        app.app.metrics_address().expect("a metrics address")
    );
    let client = crate::common::client();

    assert_eq!(
        app.api.get("/metrics").await.status(),
        401,
        "the main address needs a token"
    );
    let r = client.get(format!("{metrics}/jobs")).send().await.unwrap();
    assert_eq!(r.status(), 404, "the metrics address serves nothing else");

    let scenario = small_scenario();
    let r = client
        .post(app.api.url("/processes/obstacle-flow/execution"))
        .bearer_auth(token)
        .json(&serde_json::json!({ "inputs": scenario }))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201);
    let id = r.json::<serde_json::Value>().await.unwrap()["jobID"]
        .as_str()
        .unwrap()
        .to_string();
    let done = loop {
        let r = client
            .get(app.api.url(&format!("/jobs/{id}")))
            .bearer_auth(token)
            .send()
            .await
            .unwrap();
        let status: serde_json::Value = r.json().await.unwrap();
        if status["status"] == "successful" {
            break status;
        }
        assert_ne!(status["status"], "failed", "{status}");
        tokio::time::sleep(Duration::from_millis(100)).await;
    };
    // Refined by default: each step also updates every patch's 2 × 2 fine cells per base cell
    // in one or two sub-steps, the patch named in the result; the metric and the result's
    // `cell_updates` count them.
    let result: serde_json::Value = client
        .get(app.api.url(&format!("/jobs/{id}/results/result")))
        .bearer_auth(token)
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    // A patch's fine cells per base step: 4 per base cell in one sub-step (where the patch's
    // own CFL step allows the whole base step, as ahead of the front) or in each of two.
    let fine: u64 = result["patches"]
        .as_array()
        .expect("patches")
        .iter()
        .map(|p| {
            let b = &p["base_cells"];
            let n = |k: &str| b[k].as_u64().unwrap();
            4 * (n("i1") - n("i0")) * (n("j1") - n("j0"))
        })
        .sum();
    assert!(fine > 0, "{result}");
    let cells = scenario["domain"]["cells_x"].as_u64().unwrap()
        * scenario["domain"]["cells_y"].as_u64().unwrap();
    let steps = done["step"].as_u64().expect("steps");
    let updates = result["run"]["cell_updates"]
        .as_u64()
        .expect("cell_updates");
    // Each base step took one or two sub-steps, so the updates lie between the two counts
    // and differ from the one-sub-step count by whole sub-steps.
    let (fewest, most) = (steps * (cells + fine), steps * (cells + 2 * fine));
    assert!(
        (fewest..=most).contains(&updates),
        "{updates} not in {fewest}..={most}: {result}"
    );
    assert_eq!((updates - fewest) % fine, 0, "{result}");
    let text = client
        .get(format!("{metrics}/metrics"))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    let line = format!("chuteflow_cell_steps_total {updates}");
    assert!(text.lines().any(|l| l == line), "no {line:?} in\n{text}");
    app.stop().await;
}
