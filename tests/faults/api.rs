//! Hostile and odd requests on the real binary: access control (issue 15.13), logging of
//! refusals (15.12), error media types (15.10), costly and senseless scenarios (15.8, 15.9),
//! heavy validation (15.5).

use crate::common;
use crate::faults_common;

use std::time::Duration;

use common::Api;
use faults_common::{medium, start, tiny, watch};
use serde_json::json;

async fn post_with(api: &Api, authorization: Option<&str>) -> u16 {
    let mut r = api
        .client
        .post(api.url("/processes/obstacle-flow/execution"))
        .json(&json!({ "inputs": tiny(0.1) }));
    if let Some(a) = authorization {
        r = r.header("authorization", a);
    }
    r.send().await.unwrap().status().as_u16()
}

/// Issue 15.13: the Bearer scheme in any case, the configured token trimmed like the
/// presented one; anything else is 401.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bearer_tokens() {
    let (_dir, db) = common::temp_db();
    let server = start(&db, &[("CHUTEFLOW_TOKEN", "  s3cret-token \n")]);
    let api = Api::new(&server.base);
    for good in [
        "Bearer s3cret-token",
        "bearer s3cret-token",
        "BEARER  s3cret-token ",
        "BeArEr\ts3cret-token",
    ] {
        assert_eq!(post_with(&api, Some(good)).await, 201, "{good:?}");
    }
    for bad in [
        None,
        Some("Bearer"),
        Some("Bearer "),
        Some("Basic s3cret-token"),
        Some("Bearer s3cret-toke"),
        Some("Bearer s3cret-token2"),
        Some("Bearers3cret-token"),
        Some("s3cret-token"),
    ] {
        assert_eq!(post_with(&api, bad).await, 401, "{bad:?}");
    }
    drop(server);
}

/// Issue 15.12: a full queue's 503 is logged once, and not as an ERROR.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn queue_full_is_logged_once_below_error() {
    let (_dir, db) = common::temp_db();
    let server = start(&db, &[("CHUTEFLOW_MAX_QUEUED", "1")]);
    let api = Api::new(&server.base);
    let first = api.submit_ok(&medium()).await;
    watch(&api, &first, Duration::from_secs(30), |b| {
        b["status"] == "running"
    })
    .await;
    api.submit_ok(&medium()).await;
    let (status, body) = api.submit(&medium()).await;
    assert_eq!(status, 503, "{body}");
    tokio::time::sleep(Duration::from_millis(300)).await;
    let lines = server.log_lines("queue is full");
    assert_eq!(lines.len(), 1, "{lines:#?}");
    assert!(!lines[0].contains("ERROR"), "{lines:#?}");
    assert!(
        server.log_lines("ERROR").is_empty(),
        "{}",
        server.log_text()
    );
    drop(server);
}

/// Issue 15.10: a path segment that is not UTF-8 gets problem+json like every error; a JSON
/// route answers 406 to an Accept without JSON, before doing anything.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_error_is_problem_json_and_json_routes_negotiate() {
    let (_dir, db) = common::temp_db();
    let server = start(&db, &[]);
    let api = Api::new(&server.base);
    let id = "00000000-0000-4000-8000-000000000000";
    for path in [
        "/jobs/%ff",
        &format!("/jobs/{id}/snapshots/%ff/h"),
        &format!("/jobs/{id}/snapshots/0/%ff"),
        "/jobs/%ff/results/deposit?field=%ff",
    ] {
        let r = api.get(path).await;
        assert!(r.status().is_client_error(), "{path}: {}", r.status());
        assert_eq!(
            r.headers()["content-type"],
            "application/problem+json",
            "{path}"
        );
    }
    let r = api
        .client
        .get(api.url("/jobs"))
        .header("accept", "text/csv")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 406);
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    let r = api
        .client
        .post(api.url("/processes/obstacle-flow/execution"))
        .header("accept", "image/png")
        .json(&json!({ "inputs": tiny(0.1) }))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 406);
    let (status, list) = api.get_json("/jobs").await;
    assert_eq!(
        (status, list["jobs"].as_array().unwrap().len()),
        (200, 0),
        "{list}"
    );
    let r = api
        .client
        .get(api.url("/jobs"))
        .header("accept", "application/json")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    drop(server);
}

/// The pointers of a 422 answer.
async fn pointers_of(api: &Api, path: &str, scenario: &serde_json::Value) -> Vec<String> {
    let r = api
        .client
        .post(api.url(path))
        .json(&json!({ "inputs": scenario }))
        .send()
        .await
        .unwrap();
    let status = r.status().as_u16();
    let body: serde_json::Value = r.json().await.unwrap();
    assert_eq!(status, 422, "{body}");
    body["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["pointer"].as_str().unwrap().to_string())
        .collect()
}

/// Issue 15.8: a run estimated over CHUTEFLOW_MAX_JOB_SECONDS is refused, naming the
/// members that drive the cost.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn too_costly_jobs_are_refused() {
    let (_dir, db) = common::temp_db();
    let server = start(
        &db,
        &[
            ("CHUTEFLOW_MAX_JOB_SECONDS", "60"),
            ("CHUTEFLOW_MAX_CELLS", "4000000"),
        ],
    );
    let api = Api::new(&server.base);
    let mut s = tiny(100.0);
    s["domain"]["cells_x"] = json!(400);
    s["domain"]["cells_y"] = json!(100);
    s["numerics"]["max_time_step_s"] = json!(1e-4);
    for path in ["/processes/obstacle-flow/execution", "/scenarios/validate"] {
        let p = pointers_of(&api, path, &s).await;
        assert_eq!(
            p,
            [
                "/inputs/domain",
                "/inputs/schedule/end_time_s",
                "/inputs/numerics/max_time_step_s"
            ]
        );
    }
    api.submit_ok(&tiny(0.1)).await;
    drop(server);
}

/// Issue 15.9: obstacles that leave nothing to simulate are refused with their pointer.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn senseless_obstacles_are_refused() {
    let (_dir, db) = common::temp_db();
    let server = start(&db, &[]);
    let api = Api::new(&server.base);
    let rect = |front: f64, length: f64, width: f64| json!({ "type": "rectangle", "front_x_m": front, "center_y_m": 0.0, "length_m": length, "width_m": width });
    // A closed chute points at the obstacle that closes it (issue 31.4); one that covers
    // the inflow is refused for that, the root cause, and not again as closing the chute.
    let cases = [
        (rect(0.0, 0.6, 0.2), vec!["/inputs/obstacles/0"]),
        (rect(0.3, 0.05, 0.2), vec!["/inputs/obstacles/0"]),
        (rect(0.0, 0.05, 0.05), vec!["/inputs/obstacles/0"]),
        (
            json!({ "type": "circle", "center_x_m": 0.3, "center_y_m": 0.0, "radius_m": 1e308 }),
            vec!["/inputs/obstacles/0"],
        ),
        (
            json!({ "type": "polygon", "vertices_m": [[0.0, -0.1], [0.6, -0.1], [0.6, 0.1], [0.0, 0.1]] }),
            vec!["/inputs/obstacles/0"],
        ),
        // Large and many-sided, yet between the cell centres: still checked.
        (
            faults_common::ring(0.3, 0.0, 1e-4, 10_000),
            vec!["/inputs/obstacles/0"],
        ),
    ];
    for (obstacle, expected) in cases {
        let mut s = tiny(0.1);
        s["obstacles"] = json!([obstacle]);
        assert_eq!(pointers_of(&api, "/scenarios/validate", &s).await, expected);
    }
    drop(server);
}

/// Issue 15.5: heavy validations run off the async runtime (the health check stays fast
/// while six run at once), and the polygons' vertices are capped in total.
#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn heavy_validation_does_not_stall_the_runtime() {
    let (_dir, db) = common::temp_db();
    let server = start(&db, &[]);
    let api = Api::new(&server.base);
    let mut s = tiny(0.1);
    s["obstacles"] = json!([
        faults_common::ring(0.2, 0.0, 0.05, 10_000),
        faults_common::ring(0.4, 0.0, 0.05, 10_000)
    ]);
    let mut too_many = s.clone();
    too_many["obstacles"]
        .as_array_mut()
        .unwrap()
        .push(faults_common::ring(0.5, 0.0, 0.02, 10));
    assert_eq!(
        pointers_of(&api, "/scenarios/validate", &too_many).await,
        ["/inputs/obstacles"]
    );
    let heavy: Vec<_> = (0..6)
        .map(|_| {
            let (client, url, body) = (
                api.client.clone(),
                api.url("/scenarios/validate"),
                json!({ "inputs": s }),
            );
            tokio::spawn(async move {
                client
                    .post(url)
                    .json(&body)
                    .send()
                    .await
                    .unwrap()
                    .status()
                    .as_u16()
            })
        })
        .collect();
    tokio::time::sleep(Duration::from_millis(100)).await;
    let mut worst = Duration::ZERO;
    while heavy.iter().any(|h| !h.is_finished()) {
        let t = std::time::Instant::now();
        assert_eq!(api.get("/health").await.status(), 200);
        worst = worst.max(t.elapsed());
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    for h in heavy {
        assert_eq!(h.await.unwrap(), 200);
    }
    eprintln!("worst /health latency during 6 heavy validations: {worst:?}");
    assert!(worst < Duration::from_secs(1), "/health stalled {worst:?}");
    drop(server);
}
