//! Moving up (`chuteflow copy-store`): a store's jobs, run on the embedded SQLite file,
//! copied to PostgreSQL and served from there, reading back as they did; a second copy
//! changes nothing; a store in use by a server is refused.

use std::process::{Command, Output};
use std::time::Duration;

use serde_json::Value;

use crate::common::Api;
use crate::faults_common::{start, tiny, watch};
use crate::fleet::fresh_database;

fn copy_store(from: &str, to: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_chuteflow"))
        .args(["copy-store", "--from", from, "--to", to])
        .env("RUST_LOG", "warn")
        .output()
        .expect("the binary runs")
}

/// What a client reads of a job: its status, its `result` output, deposit and time series.
async fn read_back(api: &Api, id: &str) -> (Value, Value, Vec<u8>, String) {
    // Everything, `updated` included: the copy writes the row as stored.
    let (code, status) = api.get_json(&format!("/jobs/{id}")).await;
    assert_eq!(code, 200);
    let (code, results) = api.get_json(&format!("/jobs/{id}/results/result")).await;
    assert_eq!(code, 200, "{results}");
    let deposit = api.get(&format!("/jobs/{id}/results/deposit?f=npy")).await;
    assert_eq!(deposit.status(), 200);
    let deposit = deposit.bytes().await.unwrap().to_vec();
    let series = api.get_csv(&format!("/jobs/{id}/timeseries")).await;
    (status, results, deposit, series)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs PostgreSQL: set CHUTEFLOW_TEST_POSTGRES (.ci/run does)"]
async fn copy_store_moves_sqlite_jobs_to_postgres_and_they_read_back_identically() {
    let dir = tempfile::tempdir().unwrap();
    let sqlite = dir.path().join("local.db");
    let mut server = start(&sqlite, &[]);
    let api = Api::new(&server.base);
    let id = api.submit_ok(&tiny(0.3)).await;
    watch(&api, &id, Duration::from_secs(60), |s| {
        s["status"] == "successful"
    })
    .await;
    let before = read_back(&api, &id).await;

    let postgres = fresh_database().await;
    let sqlite_arg = sqlite.to_str().unwrap();
    let refused = copy_store(sqlite_arg, &postgres);
    assert!(
        !refused.status.success(),
        "a store in use by a server is refused"
    );
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(
        stderr.contains("in use by another chuteflow server"),
        "{stderr}"
    );
    server.terminate(Duration::from_secs(10));

    let first = copy_store(sqlite_arg, &postgres);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let report: Value = serde_json::from_slice(&first.stdout).expect("a JSON report");
    assert_eq!(report["copied"]["jobs_copied"], 1, "{report}");
    assert!(
        report["copied"]["rows"]["blobs"].as_u64().unwrap() > 0,
        "{report}"
    );
    let password = url::Url::parse(&postgres)
        .unwrap()
        .password()
        .unwrap_or("")
        .to_string();
    let shown = String::from_utf8_lossy(&first.stdout);
    assert!(
        password.is_empty() || !shown.contains(&password),
        "no password shown: {shown}"
    );
    let again = copy_store(sqlite_arg, &postgres);
    assert!(again.status.success());
    let report: Value = serde_json::from_slice(&again.stdout).unwrap();
    assert_eq!(
        (
            &report["copied"]["jobs_copied"],
            &report["copied"]["jobs_present"]
        ),
        (&Value::from(0), &Value::from(1)),
        "{report}"
    );

    let moved = start(
        std::path::Path::new(&postgres),
        &[("CHUTEFLOW_WORKERS", "0")],
    );
    let after = read_back(&Api::new(&moved.base), &id).await;
    assert_eq!(after.0, before.0, "statusInfo");
    assert_eq!(after.1, before.1, "the result output");
    assert!(after.2 == before.2, "deposit bytes");
    assert_eq!(after.3, before.3, "time series");
}
