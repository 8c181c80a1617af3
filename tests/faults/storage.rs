//! Storage faults on the real binary: a full disk (a small tmpfs filled up), an external
//! write lock, a second server on the same database. No job is confirmed and then lost,
//! none is failed or stranded for a storage fault, none is solved twice.

use crate::common;
use crate::faults_common;

use std::time::Duration;

use common::Api;
use faults_common::{Tmpfs, bulky, medium, start, tiny, watch};

/// Issue 15.1: on a full disk a submission is either stored (201 and readable) or refused
/// with 503 problem+json; never 201 and then lost. After space is freed, submissions work.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs root: mounts a tmpfs to fill (.ci/run runs it)"]
async fn disk_full_submission_is_stored_or_refused() {
    let fs = Tmpfs::mount(8);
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
    api.wait_status(&id, "successful", Duration::from_secs(60))
        .await;
    drop(server);
}

/// Issue 15.2: the disk fills up while a job runs. Its writes are retried, then it is
/// paused and requeued (not failed, not left `running`); once space is freed it resumes from
/// its checkpoint and finishes.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs root: mounts a tmpfs to fill (.ci/run runs it)"]
async fn disk_full_during_a_run_pauses_and_resumes() {
    let fs = Tmpfs::mount(8);
    let db = fs.path("chuteflow.db");
    let server = start(
        &db,
        &[
            ("CHUTEFLOW_CHECKPOINT_INTERVAL_S", "0.2"),
            ("CHUTEFLOW_STORAGE_RETRY_S", "1"),
        ],
    );
    let api = Api::new(&server.base);
    let id = api.submit_ok(&medium()).await;
    watch(&api, &id, Duration::from_secs(60), |b| {
        b["progress"].as_i64() >= Some(10)
    })
    .await;
    fs.fill();
    let paused = std::time::Instant::now();
    while server.log_lines("job paused").is_empty() {
        assert!(
            paused.elapsed() < Duration::from_secs(30),
            "never paused:\n{}",
            server.log_text()
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    tokio::time::sleep(Duration::from_secs(1)).await;
    fs.free();
    let (done, seen) = watch(&api, &id, Duration::from_secs(120), |b| {
        b["status"] == "successful"
    })
    .await;
    assert!(
        done["resumed_from_s"].as_f64().is_some_and(|t| t > 0.0),
        "{done}"
    );
    // Requeued and claimed again: a second "job started". (Its `accepted` spell between the
    // two can be shorter than the 50 ms polls above, so the statuses seen may skip it.)
    let starts = server.log_lines("job started");
    let starts = starts.iter().filter(|l| l.contains(&id)).count();
    assert!(
        starts >= 2,
        "the job was not requeued and claimed again: {starts} starts, statuses {seen:?}\n{}",
        server.log_text()
    );
    drop(server);
}

/// Issue 15.2: another process holds the write lock longer than the busy timeout. The job's
/// writes wait and retry; it finishes instead of failing with "database is locked".
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn external_lock_is_waited_out() {
    let (_dir, db) = common::temp_db();
    let server = start(
        &db,
        &[
            ("CHUTEFLOW_CHECKPOINT_INTERVAL_S", "0.2"),
            ("CHUTEFLOW_DB_BUSY_TIMEOUT_S", "0.3"),
        ],
    );
    let api = Api::new(&server.base);
    let id = api.submit_ok(&medium()).await;
    watch(&api, &id, Duration::from_secs(60), |b| {
        b["progress"].as_i64() >= Some(10)
    })
    .await;
    {
        use sqlx::Connection;
        let url = format!("sqlite://{}", db.display());
        let mut conn = sqlx::SqliteConnection::connect(&url).await.unwrap();
        sqlx::query("BEGIN IMMEDIATE")
            .execute(&mut conn)
            .await
            .unwrap();
        tokio::time::sleep(Duration::from_secs(3)).await;
        sqlx::query("ROLLBACK").execute(&mut conn).await.unwrap();
    }
    watch(&api, &id, Duration::from_secs(120), |b| {
        b["status"] == "successful"
    })
    .await;
    assert!(
        !server.log_lines("retrying").is_empty(),
        "the lock was never hit"
    );
    drop(server);
}

/// Issue 15.3: a second server on the same database refuses to start, with a clear message,
/// and the first one's job finishes with all its outputs.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn second_server_refuses_a_held_database() {
    let (_dir, db) = common::temp_db();
    let server = start(&db, &[("CHUTEFLOW_CHECKPOINT_INTERVAL_S", "0.2")]);
    let api = Api::new(&server.base);
    let id = api.submit_ok(&medium()).await;
    watch(&api, &id, Duration::from_secs(60), |b| {
        b["progress"].as_i64() >= Some(5)
    })
    .await;
    let (status, log) = tokio::task::spawn_blocking({
        let db = db.clone();
        move || faults_common::run_to_exit(&db, &[])
    })
    .await
    .unwrap();
    assert!(
        status.is_some_and(|s| !s.success()),
        "a second server started:\n{log}"
    );
    assert!(log.contains("in use by another chuteflow server"), "{log}");
    watch(&api, &id, Duration::from_secs(120), |b| {
        b["status"] == "successful"
    })
    .await;
    let (_, snaps) = api.get_json(&format!("/jobs/{id}/snapshots")).await;
    assert_eq!(snaps["snapshots"].as_array().unwrap().len(), 5, "{snaps}");
    assert_eq!(
        api.get(&format!("/jobs/{id}/results/deposit"))
            .await
            .status(),
        200
    );
    drop(server);
}

/// Issue 31.1: a second server on the same file through another name (a symbolic link, a
/// hard link) is refused like one on the same path: the lock is on the file itself.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_second_server_through_a_link_is_refused() {
    let (dir, db) = common::temp_db();
    let server = start(&db, &[]);
    let api = Api::new(&server.base);
    let id = api.submit_ok(&tiny(0.3)).await;
    watch(&api, &id, Duration::from_secs(60), |b| {
        b["status"] == "successful"
    })
    .await;
    let symbolic = dir.path().join("symbolic.db");
    std::os::unix::fs::symlink(&db, &symbolic).unwrap();
    let hard = dir.path().join("hard.db");
    std::fs::hard_link(&db, &hard).unwrap();
    for name in [symbolic, hard] {
        let (status, log) =
            tokio::task::spawn_blocking(move || faults_common::run_to_exit(&name, &[]))
                .await
                .unwrap();
        assert!(
            status.is_some_and(|s| !s.success()),
            "a second server started:\n{log}"
        );
        assert!(log.contains("in use by another chuteflow server"), "{log}");
        assert!(
            !log.contains("requeued"),
            "it touched the first server's jobs: {log}"
        );
    }
    let (_, row) = api.get_json(&format!("/jobs/{id}")).await;
    assert_eq!(row["status"], "successful");
    drop(server);
}

/// Issue 15.3: a worker whose claim was taken over (another server's lease on the row)
/// writes nothing more and deletes nothing: the job is not completed by it and its stored
/// snapshots stay.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_worker_that_lost_its_lease_writes_nothing() {
    use sqlx::Connection;
    let (_dir, db) = common::temp_db();
    let server = start(&db, &[("CHUTEFLOW_CHECKPOINT_INTERVAL_S", "0.2")]);
    let api = Api::new(&server.base);
    let id = api.submit_ok(&medium()).await;
    watch(&api, &id, Duration::from_secs(60), |b| {
        b["progress"].as_i64() >= Some(30)
    })
    .await;
    let mut conn = sqlx::SqliteConnection::connect(&format!("sqlite://{}", db.display()))
        .await
        .unwrap();
    sqlx::query("UPDATE jobs SET lease = 'another-server' WHERE id = ?")
        .bind(&id)
        .execute(&mut conn)
        .await
        .unwrap();
    let count = async |conn: &mut sqlx::SqliteConnection| -> i64 {
        sqlx::query_scalar("SELECT COUNT(*) FROM snapshots")
            .fetch_one(conn)
            .await
            .unwrap()
    };
    let before = count(&mut conn).await;
    assert!(before > 0);
    let t = std::time::Instant::now();
    while server.log_lines("job left to its new state").is_empty()
        && server.log_lines("dismissed or claimed again").is_empty()
    {
        assert!(
            t.elapsed() < Duration::from_secs(30),
            "{}",
            server.log_text()
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    tokio::time::sleep(Duration::from_millis(500)).await;
    let (status, lease): (String, String) =
        sqlx::query_as("SELECT status, lease FROM jobs WHERE id = ?")
            .bind(&id)
            .fetch_one(&mut conn)
            .await
            .unwrap();
    assert_eq!(
        (status.as_str(), lease.as_str()),
        ("running", "another-server")
    );
    assert_eq!(
        count(&mut conn).await,
        before,
        "snapshots changed after the lease was lost"
    );
    drop(server);
}

/// Issue 15.4: the database file is deleted while the server runs. No connection creates
/// an empty database in its place; /health and every request report the failure.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_deleted_database_is_reported_not_recreated() {
    let (_dir, db) = common::temp_db();
    let server = start(&db, &[("CHUTEFLOW_DB_CONNECTIONS", "2")]);
    let api = Api::new(&server.base);
    assert_eq!(api.get("/health").await.status(), 200);
    for suffix in ["", "-wal", "-shm"] {
        let mut name = db.as_os_str().to_owned();
        name.push(suffix);
        let _ = std::fs::remove_file(std::path::PathBuf::from(name));
    }
    let r = api.get("/health").await;
    assert_eq!(r.status(), 503);
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    for _ in 0..10 {
        let (status, body) = api.submit(&tiny(0.1)).await;
        assert_ne!(status, 201, "{body}");
    }
    assert!(
        !db.exists(),
        "an empty database was created in place of the deleted one"
    );
    drop(server);
}
