//! Job callbacks (OGC `subscriber`, issue 14): each status change is POSTed as the statusInfo
//! to an allow-listed host (here a tiny HTTP listener in the test process), once; hosts off
//! the allow-list are refused with 422; a subscriber that is down changes nothing.

use crate::common;

use std::net::SocketAddr;
use std::time::Duration;

use common::{config, scenario_until, small_scenario, spawn, temp_db};
use serde_json::{Value, json};
use tokio::io::{AsyncRead, AsyncReadExt, AsyncWrite, AsyncWriteExt};
use tokio::net::TcpListener;
use tokio::sync::mpsc;

/// A callback as received: the request path and its JSON body.
pub(crate) type Callback = (String, Value);

/// Listens on 127.0.0.1 and reports every POST it answers (204).
async fn listener() -> (SocketAddr, mpsc::UnboundedReceiver<Callback>) {
    let listener = TcpListener::bind("127.0.0.1:0").await.unwrap();
    let address = listener.local_addr().unwrap();
    let (tx, rx) = mpsc::unbounded_channel();
    tokio::spawn(async move {
        while let Ok((stream, _)) = listener.accept().await {
            let tx = tx.clone();
            tokio::spawn(async move {
                if let Some(callback) = answer(stream).await {
                    let _ = tx.send(callback);
                }
            });
        }
    });
    (address, rx)
}

/// Reads one HTTP/1.1 request (headers, then `Content-Length` bytes) and answers 204.
pub(crate) async fn answer<S: AsyncRead + AsyncWrite + Unpin>(mut stream: S) -> Option<Callback> {
    let mut request = Vec::new();
    let mut buffer = [0u8; 4096];
    let header_end = loop {
        let n = stream.read(&mut buffer).await.ok()?;
        if n == 0 {
            return None;
        }
        request.extend_from_slice(&buffer[..n]);
        if let Some(end) = request.windows(4).position(|w| w == b"\r\n\r\n") {
            break end + 4;
        }
    };
    let head = String::from_utf8_lossy(&request[..header_end]).to_string();
    let length: usize = head
        .lines()
        .find_map(|l| {
            l.to_ascii_lowercase()
                .strip_prefix("content-length:")
                .map(|v| v.trim().parse().unwrap())
        })
        .unwrap_or(0);
    while request.len() < header_end + length {
        let n = stream.read(&mut buffer).await.ok()?;
        if n == 0 {
            return None;
        }
        request.extend_from_slice(&buffer[..n]);
    }
    let _ = stream
        .write_all(b"HTTP/1.1 204 No Content\r\ncontent-length: 0\r\nconnection: close\r\n\r\n")
        .await;
    let path = head.split_whitespace().nth(1)?.to_string();
    assert!(head.starts_with("POST "), "{head}");
    let body = serde_json::from_slice(&request[header_end..header_end + length]).ok()?;
    Some((path, body))
}

pub(crate) async fn next(rx: &mut mpsc::UnboundedReceiver<Callback>) -> Callback {
    tokio::time::timeout(Duration::from_secs(30), rx.recv())
        .await
        .expect("a callback within 30 s")
        .expect("the listener runs")
}

/// The test configuration with callbacks allowed to 127.0.0.1.
fn calling_back(db: &std::path::Path) -> chuteflow::config::ServeArgs {
    let mut cfg = config(db);
    cfg.callback_hosts = vec!["127.0.0.1".into()];
    cfg
}

fn subscriber(address: SocketAddr) -> Value {
    json!({
        "successUri": format!("http://{address}/success"),
        "inProgressUri": format!("http://{address}/progress"),
        "failedUri": format!("http://{address}/failed"),
    })
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn subscribers_are_told_of_each_status_change_once() {
    let (_dir, db) = temp_db();
    let app = spawn(calling_back(&db)).await;
    let (address, mut rx) = listener().await;

    let body = json!({ "inputs": small_scenario(), "subscriber": subscriber(address) });
    let id = app.execute_ok(&body).await;
    app.wait_status(&id, "successful", Duration::from_secs(60))
        .await;
    // Running (unless the job finished within one poll), then successful.
    let mut told = vec![next(&mut rx).await];
    if told[0].0 == "/progress" {
        assert_eq!(told[0].1["status"], "running", "{:?}", told[0]);
        told.push(next(&mut rx).await);
    }
    let (path, info) = told.last().unwrap();
    assert_eq!(path, "/success");
    assert_eq!(
        (info["jobID"].as_str(), info["status"].as_str()),
        (Some(id.as_str()), Some("successful"))
    );
    assert!(
        info["links"]
            .as_array()
            .unwrap()
            .iter()
            .any(|l| l["href"] == format!("/jobs/{id}/results"))
    );

    // A dismissed job will not succeed: its failedUri is told.
    let body = json!({ "inputs": scenario_until(10_000.0), "subscriber": subscriber(address) });
    let long = app.execute_ok(&body).await;
    let (path, info) = next(&mut rx).await;
    assert_eq!(
        (path.as_str(), info["status"].as_str()),
        ("/progress", Some("running"))
    );
    app.client
        .delete(app.url(&format!("/jobs/{long}")))
        .send()
        .await
        .unwrap();
    let (path, info) = next(&mut rx).await;
    assert_eq!(
        (path.as_str(), info["status"].as_str()),
        ("/failed", Some("dismissed"))
    );
    // Nothing more: each change was told once.
    tokio::time::sleep(Duration::from_secs(1)).await;
    assert!(rx.try_recv().is_err());
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn callbacks_go_only_to_allowed_hosts_over_http_or_https() {
    let (_dir, db) = temp_db();
    // The default: no callback hosts at all.
    let app = spawn(config(&db)).await;
    let body = json!({ "inputs": small_scenario(), "subscriber": { "successUri": "http://127.0.0.1:8080/x" } });
    let r = app.execute(&body).await;
    assert_eq!(r.status(), 422);
    let problem: Value = r.json().await.unwrap();
    assert_eq!(problem["errors"][0]["pointer"], "/subscriber/successUri");
    assert!(
        problem["errors"][0]["reason"]
            .as_str()
            .unwrap()
            .contains("CHUTEFLOW_CALLBACK_HOSTS")
    );
    app.stop().await;

    let (_dir, db) = temp_db();
    let mut cfg = config(&db);
    cfg.callback_hosts = vec!["hooks.example:8080".into(), "127.0.0.1".into()];
    let app = spawn(cfg).await;
    let cases = [
        (
            json!({ "successUri": "http://10.0.0.1/done" }),
            "/subscriber/successUri",
        ),
        (
            json!({ "failedUri": "http://hooks.example:9090/x" }),
            "/subscriber/failedUri",
        ),
        (
            json!({ "inProgressUri": "ftp://127.0.0.1/x" }),
            "/subscriber/inProgressUri",
        ),
        (
            json!({ "successUri": "/relative" }),
            "/subscriber/successUri",
        ),
        (json!({ "successUri": 7 }), "/subscriber/successUri"),
        (
            json!({ "onSuccess": "http://127.0.0.1/x" }),
            "/subscriber/onSuccess",
        ),
        (json!({}), "/subscriber"),
    ];
    for (subscriber, pointer) in cases {
        let body = json!({ "inputs": small_scenario(), "subscriber": subscriber });
        let r = app.execute(&body).await;
        assert_eq!(r.status(), 422, "{body}");
        let problem: Value = r.json().await.unwrap();
        assert_eq!(problem["errors"][0]["pointer"], pointer, "{problem}");
    }
    let body = json!({ "inputs": small_scenario(), "subscriber": { "successUri": "http://HOOKS.example:8080/done" } });
    assert_eq!(app.execute(&body).await.status(), 201);
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_subscriber_that_is_down_changes_nothing_for_the_job() {
    let (_dir, db) = temp_db();
    let app = spawn(calling_back(&db)).await;
    // A port nothing listens on.
    let closed = TcpListener::bind("127.0.0.1:0")
        .await
        .unwrap()
        .local_addr()
        .unwrap();
    let body = json!({ "inputs": small_scenario(), "subscriber": subscriber(closed) });
    let id = app.execute_ok(&body).await;
    app.wait_status(&id, "successful", Duration::from_secs(60))
        .await;
    let (status, result) = app.get_json(&format!("/jobs/{id}/results/result")).await;
    assert_eq!(status, 200);
    assert!(result["run"].is_object());
    // The server still answers while its callbacks fail.
    assert_eq!(app.get("/health").await.status(), 200);
    app.stop().await;
}

/// Marks a running job failed the way a worker does when its solver fails (the test cannot
/// make the solver fail on purpose); the worker then finds it no longer running and stops.
async fn fail_running_job(db: &std::path::Path, id: &str) {
    let pool = sqlx::SqlitePool::connect(&format!("sqlite:{}", db.display()))
        .await
        .unwrap();
    let done = sqlx::query(
        "UPDATE jobs SET status = 'failed', message = 'the solver failed (test)', \
         finished = updated WHERE id = ? AND status = 'running'",
    )
    .bind(id)
    .execute(&pool)
    .await
    .unwrap();
    assert_eq!(done.rows_affected(), 1);
    pool.close().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_failed_job_calls_its_failed_uri_and_its_results_are_409() {
    let (_dir, db) = temp_db();
    let app = spawn(calling_back(&db)).await;
    let (address, mut rx) = listener().await;
    let body = json!({ "inputs": scenario_until(10_000.0), "subscriber": subscriber(address) });
    let id = app.execute_ok(&body).await;
    let (path, _) = next(&mut rx).await;
    assert_eq!(path, "/progress");
    fail_running_job(&db, &id).await;
    let (path, info) = next(&mut rx).await;
    assert_eq!(
        (path.as_str(), info["status"].as_str()),
        ("/failed", Some("failed"))
    );
    assert_eq!(info["message"], "the solver failed (test)");
    let (status, problem) = app.get_json(&format!("/jobs/{id}/results")).await;
    assert_eq!(
        (status, problem["type"].as_str()),
        (409, Some("urn:chuteflow:problem:job-failed"))
    );
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .contains("the solver failed (test)")
    );
    app.stop().await;
}
