//! Stopping during a job's set-up (issue 15.7): a dismissal is seen as soon as the set-up
//! ends (set-up is capped by admission), and SIGTERM exits within 10 s.

use crate::common;
use crate::faults_common;

use std::time::{Duration, Instant};

use common::Api;
use faults_common::{ring, start, tiny, watch};
use serde_json::json;

/// 1000 × 400 cells and a 1400-vertex polygon: about 1.9 s of obstacle set-up, under the
/// admission cap of 2 s.
fn slow_setup() -> serde_json::Value {
    let mut s = tiny(0.5);
    s["domain"]["cells_x"] = json!(1000);
    s["domain"]["cells_y"] = json!(400);
    s["obstacles"] = json!([ring(0.3, 0.0, 0.05, 1400)]);
    s
}

const ENV: [(&str, &str); 1] = [("CHUTEFLOW_MAX_CELLS", "400000")];

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn delete_during_setup_stops_the_solver() {
    let (_dir, db) = common::temp_db();
    let server = start(&db, &ENV);
    let api = Api::new(&server.base);
    let id = api.submit_ok(&slow_setup()).await;
    watch(&api, &id, Duration::from_secs(30), |b| {
        b["status"] == "running"
    })
    .await;
    let t = Instant::now();
    let r = api
        .client
        .delete(api.url(&format!("/jobs/{id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    while server.log_lines("job stopped").is_empty() {
        assert!(
            t.elapsed() < Duration::from_secs(10),
            "{}",
            server.log_text()
        );
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    eprintln!(
        "solver stopped {:?} after DELETE during set-up",
        t.elapsed()
    );
    assert!(t.elapsed() < Duration::from_secs(4), "{:?}", t.elapsed());
    drop(server);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_during_setup_exits_in_time() {
    let (_dir, db) = common::temp_db();
    let mut server = start(&db, &ENV);
    let api = Api::new(&server.base);
    let id = api.submit_ok(&slow_setup()).await;
    watch(&api, &id, Duration::from_secs(30), |b| {
        b["status"] == "running"
    })
    .await;
    let (status, took) = tokio::task::spawn_blocking(move || {
        let r = server.terminate(Duration::from_secs(15));
        drop(server);
        r
    })
    .await
    .unwrap();
    eprintln!("exit {took:?} after SIGTERM during set-up");
    assert!(
        status.is_some_and(|s| s.success()),
        "{status:?} after {took:?}"
    );
    assert!(took < Duration::from_secs(10), "{took:?}");
    // The job is queued again for the next start.
    let server = start(
        &db,
        &[
            ("CHUTEFLOW_MAX_CELLS", "400000"),
            ("CHUTEFLOW_WORKERS", "1"),
        ],
    );
    let api = Api::new(&server.base);
    let (_, row) = api.get_json(&format!("/jobs/{id}")).await;
    assert!(
        row["status"] == "accepted" || row["status"] == "running",
        "{row}"
    );
    drop(server);
}
