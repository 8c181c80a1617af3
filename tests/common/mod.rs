//! Shared helpers of the API integration tests: a real server on 127.0.0.1:0 with a
//! temporary SQLite database, an HTTP client, and small scenarios.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use chuteflow::app::Application;
use chuteflow::config::ServeArgs;
use chuteflow::run::{Advance, Run};
use chuteflow::scenario::parse_scenario;
use chuteflow::solver::Fields;
use serde_json::{Value, json};

/// Test configuration: free port, one worker, one solver thread, given database.
pub fn config(db: &Path) -> ServeArgs {
    let mut c = ServeArgs::from_env();
    c.bind = "127.0.0.1:0".into();
    c.store.database = db.display().to_string();
    c.workers = 1;
    c.work.solver_threads = Some(1);
    c.token = None;
    c.cors_origins = Vec::new();
    c.callback_hosts = Vec::new();
    c.callback_ca_file = None;
    c.max_cells = 20_000;
    c.max_queued = 100;
    c.work.max_snapshots = 200;
    c.work.checkpoint_interval_s = 30.0;
    c
}

/// An HTTP client for a server at `base`.
#[derive(Clone)]
pub struct Api {
    pub base: String,
    pub client: reqwest::Client,
}

/// A running in-process server and a client for it.
pub struct TestApp {
    pub app: Application,
    pub api: Api,
    pub db: PathBuf,
}

impl std::ops::Deref for TestApp {
    type Target = Api;
    fn deref(&self) -> &Api {
        &self.api
    }
}

/// A fresh temporary directory for a test database.
pub fn temp_db() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("temp dir");
    let db = dir.path().join("chuteflow.db");
    (dir, db)
}

pub async fn spawn(config: ServeArgs) -> TestApp {
    let db = std::path::PathBuf::from(&config.store.database);
    let app = Application::build(config)
        .await
        .expect("application starts");
    let api = Api::new(&format!("http://{}", app.address()));
    TestApp { app, api, db }
}

impl TestApp {
    pub async fn stop(self) {
        self.app.shutdown().await.expect("clean shutdown");
    }
}

/// Installs the crypto provider that reqwest's TLS (which the service's `https://` callbacks
/// enable) needs before a client is built: ring, as the service's own TLS uses.
pub fn tls_provider() {
    #[allow(deprecated)] // ring has no post-quantum key exchange; the service uses it too
    let _ = rustls::crypto::ring::default_provider().install_default();
}

/// An HTTP client for the tests.
pub fn client() -> reqwest::Client {
    tls_provider();
    reqwest::Client::new()
}

impl Api {
    pub fn new(base: &str) -> Api {
        Api {
            base: base.to_string(),
            client: client(),
        }
    }

    pub fn url(&self, path: &str) -> String {
        format!("{}{path}", self.base)
    }

    pub async fn get(&self, path: &str) -> reqwest::Response {
        self.client.get(self.url(path)).send().await.expect("GET")
    }

    pub async fn get_json(&self, path: &str) -> (u16, Value) {
        let r = self.get(path).await;
        let status = r.status().as_u16();
        (status, r.json().await.expect("JSON body"))
    }

    /// POSTs a JSON body; returns status and the JSON answer.
    pub async fn post_json(&self, path: &str, body: &Value) -> (u16, Value) {
        let r = self
            .client
            .post(self.url(path))
            .json(body)
            .send()
            .await
            .expect("POST");
        (r.status().as_u16(), r.json().await.expect("JSON body"))
    }

    /// GETs `path` as CSV (`Accept: text/csv`); the body, after checking the status and
    /// the content type.
    pub async fn get_csv(&self, path: &str) -> String {
        let r = self
            .client
            .get(self.url(path))
            .header("accept", "text/csv")
            .send()
            .await
            .expect("GET");
        assert_eq!(r.status().as_u16(), 200, "GET {path} as CSV");
        let kind = r.headers()["content-type"].to_str().unwrap().to_owned();
        assert!(kind.starts_with("text/csv"), "GET {path}: {kind}");
        r.text().await.expect("CSV body")
    }

    /// POSTs `{"inputs": scenario}` for execution; returns status and body.
    pub async fn submit(&self, scenario: &Value) -> (u16, Value) {
        let r = self
            .client
            .post(self.url("/processes/obstacle-flow/execution"))
            .json(&json!({ "inputs": scenario }))
            .send()
            .await
            .expect("POST");
        let status = r.status().as_u16();
        (status, r.json().await.expect("JSON body"))
    }

    /// POSTs an execute request as it is.
    pub async fn execute(&self, body: &Value) -> reqwest::Response {
        self.client
            .post(self.url("/processes/obstacle-flow/execution"))
            .json(body)
            .send()
            .await
            .expect("POST")
    }

    /// POSTs an execute request and returns the job id (asserting 201).
    pub async fn execute_ok(&self, body: &Value) -> String {
        let r = self.execute(body).await;
        assert_eq!(r.status(), 201, "{body}");
        let created: Value = r.json().await.expect("JSON body");
        created["jobID"].as_str().expect("jobID").to_string()
    }

    /// Submits and returns the job id (asserting 201).
    pub async fn submit_ok(&self, scenario: &Value) -> String {
        let (status, body) = self.submit(scenario).await;
        assert_eq!(status, 201, "{body}");
        body["jobID"].as_str().expect("jobID").to_string()
    }

    /// Polls the job's status until `done` holds (panics after `timeout`).
    pub async fn wait_for(
        &self,
        id: &str,
        timeout: Duration,
        done: impl Fn(&Value) -> bool,
    ) -> Value {
        let start = Instant::now();
        loop {
            let (status, body) = self.get_json(&format!("/jobs/{id}")).await;
            assert_eq!(status, 200, "{body}");
            if done(&body) {
                return body;
            }
            assert!(
                start.elapsed() < timeout,
                "timed out waiting for job {id}; last status {body}"
            );
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }

    /// Polls study `id` until its search is done (a search not done is queued or running,
    /// between members too); the study's status document then.
    pub async fn wait_search(&self, id: &str, timeout: Duration) -> Value {
        let start = Instant::now();
        loop {
            let (code, body) = self.get_json(&format!("/studies/{id}")).await;
            assert_eq!(code, 200, "{body}");
            if body["search"]["done"] == true {
                return body;
            }
            assert!(
                body["status"] == "accepted" || body["status"] == "running",
                "{body}"
            );
            assert!(start.elapsed() < timeout, "search did not finish: {body}");
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    }

    pub async fn wait_status(&self, id: &str, status: &str, timeout: Duration) -> Value {
        self.wait_for(id, timeout, |b| {
            let s = b["status"].as_str().unwrap_or_default();
            assert!(s != "failed" || status == "failed", "job failed: {b}");
            s == status
        })
        .await
    }
}

/// The groups of the `result` output.
/// (`loads`, a list with one entry per obstacle, is checked in `api_loads.rs`.)
pub const RESULT_GROUPS: [&str; 6] = [
    "inflow",
    "deposit",
    "theory",
    "mass_balance",
    "run",
    "storage",
];

/// A small scenario that finishes in well under a second: 0.6 × 0.2 m at 48 × 16 cells,
/// a 3 × 8 cm block at x = 0.2 m, 0.5 s simulated, CFL-limited steps.
pub fn small_scenario() -> Value {
    json!({
        "name": "small",
        "domain": { "length_m": 0.6, "width_m": 0.2, "cells_x": 48, "cells_y": 16 },
        "obstacles": [{ "type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08 }],
        "schedule": { "end_time_s": 0.5, "drain_start_s": null, "snapshot_interval_s": 0.25 },
        "numerics": { "max_time_step_s": null }
    })
}

/// The small scenario simulated for `end_time_s` (a longer run for cancel/restart tests).
pub fn scenario_until(end_time_s: f64) -> Value {
    let mut s = small_scenario();
    s["schedule"]["end_time_s"] = json!(end_time_s);
    s["schedule"]["snapshot_interval_s"] = json!(end_time_s / 4.0);
    s
}

/// Runs a scenario directly with the runner (what the service must reproduce): the final
/// fields and the snapshots' fields.
pub fn run_directly(scenario: &Value, threads: usize) -> (Fields, Vec<Fields>) {
    let scenario = parse_scenario(scenario).expect("valid scenario");
    let mut run = Run::new(&scenario, threads).expect("run starts");
    let mut snapshots = Vec::new();
    loop {
        match run.advance().expect("solver step") {
            Advance::Running => {}
            Advance::Snapshot(s) => snapshots.push(s.fields),
            Advance::Finished => break,
        }
    }
    (run.fields(), snapshots)
}

/// Reads an NPY 1.0 `<f4` C-order 2-D array: (values, rows, cols), checking the header.
pub fn read_npy(bytes: &[u8]) -> (Vec<f32>, usize, usize) {
    assert_eq!(&bytes[..6], b"\x93NUMPY", "NPY magic");
    assert_eq!(&bytes[6..8], &[1, 0], "NPY version 1.0");
    let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + header_len) % 64, 0, "header padded to 64 bytes");
    let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
    assert!(header.contains("'descr': '<f4'"), "{header}");
    assert!(header.contains("'fortran_order': False"), "{header}");
    let shape = header
        .split("'shape': (")
        .nth(1)
        .unwrap()
        .split(')')
        .next()
        .unwrap();
    let dims: Vec<usize> = shape
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect();
    assert_eq!(dims.len(), 2, "{header}");
    let values = f32_le(&bytes[10 + header_len..]);
    assert_eq!(values.len(), dims[0] * dims[1]);
    (values, dims[0], dims[1])
}

pub fn f32_le(bytes: &[u8]) -> Vec<f32> {
    assert_eq!(bytes.len() % 4, 0);
    bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

/// Asserts that job `id`'s deposit thickness equals an uninterrupted run of `scenario` on
/// one thread to 1e-6 relative: a resumed run is the same sequence of f32 operations as an
/// uninterrupted one (checkpoints hold the exact state; every CPU level gives the same bits).
pub async fn assert_deposit_as_offline(api: &Api, id: &str, scenario: &Value, what: &str) {
    let npy = api
        .get(&format!("/jobs/{id}/results/deposit"))
        .await
        .bytes()
        .await
        .unwrap();
    let (h, _, _) = read_npy(&npy);
    let (expected, _) = run_directly(scenario, 1);
    assert_close(&h, &expected.h, 1e-6, what);
}

/// Asserts two fields agree to `rel` relative tolerance (exactly when `rel == 0`).
pub fn assert_close(actual: &[f32], expected: &[f32], rel: f32, what: &str) {
    assert_eq!(actual.len(), expected.len(), "{what}: length");
    for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
        let tol = rel * e.abs().max(1e-12);
        assert!((a - e).abs() <= tol, "{what}[{i}]: {a} vs {e}");
    }
}
