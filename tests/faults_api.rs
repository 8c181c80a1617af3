//! Hostile and odd requests on the real binary: access control (issue 15.13), logging of
//! refusals (15.12), error media types (15.10), costly and senseless scenarios (15.8, 15.9),
//! heavy validation (15.5).

mod common;
mod faults_common;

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
