//! Storage faults on the real binary: a full disk (a small tmpfs filled up), an external
//! write lock, a second server on the same database. No job is confirmed and then lost,
//! none is failed or stranded for a storage fault, none is solved twice.

mod common;
mod faults_common;

use std::time::Duration;

use common::Api;
use faults_common::{Tmpfs, bulky, start, tiny};

/// Issue 15.1: on a full disk a submission is either stored (201 and readable) or refused
/// with 503 problem+json; never 201 and then lost. After space is freed, submissions work.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn disk_full_submission_is_stored_or_refused() {
    let Some(fs) = Tmpfs::mount(8) else { return };
    let db = fs.path("chuteflow.db");
    let server = start(&db, &[]);
    let api = Api::new(&server.base);
    fs.fill();
    let scenario = bulky(3000);
    let mut refused = 0;
    for _ in 0..6 {
        let r = api
            .client
            .post(api.url("/processes/obstacle-flow/execution"))
            .json(&serde_json::json!({ "inputs": scenario }))
            .send()
            .await
            .unwrap();
        let status = r.status().as_u16();
        let kind = r.headers()["content-type"].to_str().unwrap().to_string();
        let body: serde_json::Value = r.json().await.unwrap();
        match status {
            201 => {
                let id = body["jobID"].as_str().unwrap();
                let (got, row) = api.get_json(&format!("/jobs/{id}")).await;
                assert_eq!(got, 200, "confirmed job {id} is lost: {row}");
            }
            503 => {
                assert_eq!(kind, "application/problem+json", "{body}");
                refused += 1;
            }
            other => panic!("unexpected {other}: {body}"),
        }
    }
    assert!(refused > 0, "the disk never filled up");
    fs.free();
    let id = api.submit_ok(&tiny(0.2)).await;
    api.wait_status(&id, "successful", Duration::from_secs(60)).await;
    drop(server);
}
