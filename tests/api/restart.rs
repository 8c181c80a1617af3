//! Restart safety: a graceful shutdown checkpoints and requeues running jobs; a killed
//! server's running jobs are requeued at start-up and resume from their latest checkpoint;
//! SIGTERM stops the binary cleanly. Resumed jobs finish with the same deposit.

use crate::common;

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

use common::{config, spawn, temp_db};
use serde_json::{Value, json};

/// Simulated end time of [`restart_scenario`] (s).
const END_TIME_S: f64 = 4.0;

/// A run long enough (about 5 s on one thread here) to be interrupted mid-way.
fn restart_scenario() -> Value {
    json!({
        "name": "restart",
        "domain": { "length_m": 0.6, "width_m": 0.2, "cells_x": 96, "cells_y": 32 },
        "obstacles": [{ "type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08 }],
        "schedule": { "end_time_s": END_TIME_S, "drain_start_s": null, "snapshot_interval_s": 1.0 },
        "numerics": { "max_time_step_s": 0.0001 }
    })
}

/// Waits until the job has run for a while and a checkpoint (interval 0.2 s) was taken.
async fn wait_mid_run(app: &common::Api, id: &str) -> Value {
    let status = app
        .wait_for(id, Duration::from_secs(60), |b| {
            assert_ne!(
                b["status"], "successful",
                "the job finished before it could be interrupted: {b}"
            );
            b["status"] == "running" && b["progress"].as_i64().unwrap() >= 5
        })
        .await;
    tokio::time::sleep(Duration::from_millis(500)).await;
    status
}

async fn check_finished_like_the_solver(app: &common::Api, id: &str, scenario: &Value) {
    let done = app
        .wait_status(id, "successful", Duration::from_secs(120))
        .await;
    let resumed = done["resumed_from_s"]
        .as_f64()
        .expect("the job was resumed from a checkpoint");
    assert!(resumed > 0.0 && resumed < END_TIME_S, "{done}");
    let (_, result) = app.get_json(&format!("/jobs/{id}/results/result")).await;
    assert!(
        (result["run"]["simulated_time_s"].as_f64().unwrap() - END_TIME_S).abs() < 1e-9,
        "{result}"
    );
    let (_, snaps) = app.get_json(&format!("/jobs/{id}/snapshots")).await;
    assert_eq!(snaps["snapshots"].as_array().unwrap().len(), 5, "{snaps}");
    common::assert_deposit_as_offline(app, id, scenario, "resumed deposit h").await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn graceful_restart_resumes_from_the_checkpoint() {
    let (_dir, db) = temp_db();
    let mut cfg = config(&db);
    cfg.work.checkpoint_interval_s = 0.2;
    let app = spawn(cfg.clone()).await;
    let scenario = restart_scenario();
    let id = app.submit_ok(&scenario).await;
    wait_mid_run(&app, &id).await;
    app.stop().await;

    let app = spawn(cfg).await;
    check_finished_like_the_solver(&app, &id, &scenario).await;
    app.stop().await;
}

/// The `chuteflow` binary serving on a free port.
struct Server {
    child: Child,
    base: String,
}

/// A failing test must not leave the server running.
impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start_binary(db: &Path) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_chuteflow"))
        .arg("serve")
        .env("CHUTEFLOW_BIND", "127.0.0.1:0")
        .env("CHUTEFLOW_DATABASE", db)
        .env("CHUTEFLOW_WORKERS", "1")
        .env("CHUTEFLOW_SOLVER_THREADS", "1")
        .env("CHUTEFLOW_CHECKPOINT_INTERVAL_S", "0.2")
        .env("RUST_LOG", "info")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary starts");
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if let Some(rest) = line.split("listening on http://").nth(1) {
                let _ = tx.send(
                    rest.split_whitespace()
                        .next()
                        .unwrap_or_default()
                        .to_string(),
                );
            }
        }
    });
    let address = rx
        .recv_timeout(Duration::from_secs(30))
        .expect("server reports its address");
    Server {
        child,
        base: format!("http://{address}"),
    }
}

/// Runs the restart scenario on the binary, stops it mid-run with `stop` (which waits for the
/// process to end), starts it again on the same database and checks the job finishes.
async fn interrupt_and_resume(stop: fn(&mut Child)) {
    let (_dir, db) = temp_db();
    let scenario = restart_scenario();
    let server = start_binary(&db);
    let client = common::Api::new(&server.base);
    let id = client.submit_ok(&scenario).await;
    wait_mid_run(&client, &id).await;
    tokio::task::spawn_blocking(move || {
        let mut server = server;
        stop(&mut server.child);
    })
    .await
    .unwrap();

    let server = start_binary(&db);
    let client = common::Api::new(&server.base);
    check_finished_like_the_solver(&client, &id, &scenario).await;
    drop(server);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn killed_server_resumes_the_running_job() {
    interrupt_and_resume(|child| {
        child.kill().expect("SIGKILL");
        child.wait().unwrap();
    })
    .await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_checkpoints_and_requeues() {
    interrupt_and_resume(|child| {
        let status = Command::new("kill")
            .args(["-TERM", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let exit = child.wait().unwrap();
        assert!(exit.success(), "graceful exit on SIGTERM: {exit:?}");
    })
    .await;
}
