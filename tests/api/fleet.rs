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
        let r = reqwest::Client::new()
            .delete(app.api.url(&format!("/jobs/{job}")))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200);
    }
    app.stop().await;
}
