//! Many processes on one PostgreSQL database, on the real binary: an API-only server
//! (`serve --workers 0`) and `chuteflow worker` processes sharing the queue; a worker killed
//! with SIGKILL, paused past its lease with SIGSTOP, stopped with SIGTERM; a dismissal from
//! the API reaching the worker that solves the job.
//!
//! Needs a PostgreSQL server named by `CHUTEFLOW_TEST_POSTGRES` (`.ci/run` starts one); each
//! test makes a database of its own there.

use std::time::{Duration, Instant};

use serde_json::{Value, json};
use sqlx::Connection;

use crate::common::{Api, assert_deposit_as_offline};
use crate::faults_common::{Server, signal, start, start_worker, watch};

const NEEDS: &str = "CHUTEFLOW_TEST_POSTGRES must name a PostgreSQL server (.ci/run starts one)";

/// Short leases so that a lost worker's job moves on within seconds.
const FAST_LEASES: [(&str, &str); 3] = [
    ("CHUTEFLOW_LEASE_S", "2"),
    ("CHUTEFLOW_LEASE_RENEW_S", "0.5"),
    ("CHUTEFLOW_CHECKPOINT_INTERVAL_S", "0.3"),
];

/// A database of its own on the test server: its URL.
pub(crate) async fn fresh_database() -> String {
    let url = std::env::var("CHUTEFLOW_TEST_POSTGRES").expect(NEEDS);
    sqlx::any::install_default_drivers();
    let name = format!("f_{}", uuid::Uuid::new_v4().simple());
    let mut admin = sqlx::AnyConnection::connect(&url)
        .await
        .expect("the test server");
    sqlx::query(sqlx::AssertSqlSafe(format!("CREATE DATABASE {name}")))
        .execute(&mut admin)
        .await
        .expect("CREATE DATABASE");
    let mut url = url::Url::parse(&url).unwrap();
    url.set_path(&format!("/{name}"));
    url.to_string()
}

/// An API-only server and worker processes on one fresh database.
struct Fleet {
    db: String,
    _api_server: Server,
    workers: Vec<Server>,
    api: Api,
}

/// An API-only server and `workers` worker processes on a fresh database.
async fn fleet(workers: usize, env: &[(&str, &str)]) -> Fleet {
    let db = fresh_database().await;
    let mut settings = vec![("CHUTEFLOW_WORKERS", "0")];
    settings.extend_from_slice(env);
    let api_server = start(std::path::Path::new(&db), &settings);
    let api = Api::new(&api_server.base);
    let workers = (0..workers).map(|_| start_worker(&db, env)).collect();
    Fleet {
        db,
        _api_server: api_server,
        workers,
        api,
    }
}

/// The worker (host/pid) a status names, as a pid.
fn worker_pid(status: &Value) -> u32 {
    let worker = status["worker"].as_str().expect("a worker holds the job");
    worker.rsplit('/').next().unwrap().parse().unwrap()
}

/// A run of about 5 s on one thread with a snapshot every simulated second.
fn medium() -> Value {
    crate::faults_common::medium()
}

/// A job of about half a second on one thread (the medium grid, 1 s simulated): long
/// enough that one worker cannot drain a batch before the other polls.
fn short(i: usize) -> Value {
    let mut s = medium();
    s["name"] = json!(format!("short {i}"));
    s["schedule"] = json!({ "end_time_s": 0.8 + 0.05 * i as f64, "drain_start_s": null, "snapshot_interval_s": 0.4 });
    s
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs PostgreSQL: set CHUTEFLOW_TEST_POSTGRES (.ci/run does)"]
async fn an_api_and_two_workers_share_the_queue() {
    let f = fleet(2, &[]).await;
    let (workers, api) = (&f.workers, &f.api);
    let ids: Vec<String> = futures_util::future::join_all((0..6).map(|i| {
        let s = short(i);
        async move { api.submit_ok(&s).await }
    }))
    .await;
    let mut solvers = std::collections::BTreeSet::new();
    for id in &ids {
        let (done, _) = watch(api, id, Duration::from_secs(90), |b| {
            b["status"] == "successful"
        })
        .await;
        solvers.insert(worker_pid(&done));
        assert_eq!(done["attempts"].as_array().unwrap().len(), 1, "{done}");
    }
    let pids: std::collections::BTreeSet<u32> = workers.iter().map(Server::pid).collect();
    assert_eq!(solvers, pids, "both workers solved some of the six jobs");
    let (_, listed) = api.get_json("/workers").await;
    let listed: Vec<u64> = listed["workers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["pid"].as_u64().unwrap())
        .collect();
    assert_eq!(listed.len(), 2, "{listed:?}");
    let (_, health) = api.get_json("/health").await;
    assert_eq!(
        (health["backend"].as_str(), health["live_workers"].as_u64()),
        (Some("postgres"), Some(2))
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs PostgreSQL: set CHUTEFLOW_TEST_POSTGRES (.ci/run does)"]
async fn a_killed_worker_is_resumed_elsewhere_from_its_checkpoint() {
    // The two workers run at different CPU levels: a checkpoint made at one resumes at the
    // other with the same deposit.
    let f = fleet(0, &FAST_LEASES).await;
    let (db, api) = (&f.db, &f.api);
    let mut generic = FAST_LEASES.to_vec();
    generic.push(("CHUTEFLOW_CPU_LEVEL", "generic"));
    let mut first = start_worker(db, &generic);
    let scenario = medium();
    let id = api.submit_ok(&scenario).await;
    let (running, _) = watch(api, &id, Duration::from_secs(60), |b| {
        b["status"] == "running" && b["progress"].as_i64().unwrap() >= 20
    })
    .await;
    assert_eq!(worker_pid(&running), first.pid());
    signal(first.pid(), "KILL");
    let _ = first.child.wait();
    let second = start_worker(db, &FAST_LEASES);
    let (done, _) = watch(api, &id, Duration::from_secs(120), |b| {
        b["status"] == "successful"
    })
    .await;
    assert_eq!(worker_pid(&done), second.pid(), "{done}");
    let resumed = done["resumed_from_s"]
        .as_f64()
        .expect("resumed from a checkpoint");
    assert!(resumed > 0.0, "{done}");
    assert_eq!(done["attempts"].as_array().unwrap().len(), 2, "{done}");
    assert_deposit_as_offline(
        api,
        &id,
        &scenario,
        "deposit h resumed at another CPU level",
    )
    .await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs PostgreSQL: set CHUTEFLOW_TEST_POSTGRES (.ci/run does)"]
async fn a_worker_paused_past_its_lease_writes_nothing_after_waking() {
    let mut f = fleet(1, &FAST_LEASES).await;
    let api = f.api.clone();
    let id = api.submit_ok(&medium()).await;
    watch(&api, &id, Duration::from_secs(60), |b| {
        b["status"] == "running" && b["progress"].as_i64().unwrap() >= 10
    })
    .await;
    let paused = f.workers.remove(0);
    signal(paused.pid(), "STOP");
    // Another worker claims the job once the paused one's lease (2 s) expires and finishes.
    let other = start_worker(&f.db, &FAST_LEASES);
    let (done, _) = watch(&api, &id, Duration::from_secs(120), |b| {
        b["status"] == "successful"
    })
    .await;
    assert_eq!(worker_pid(&done), other.pid());
    let before = api
        .get(&format!("/jobs/{id}/results/deposit"))
        .await
        .bytes()
        .await
        .unwrap();
    let (_, snaps_before) = api.get_json(&format!("/jobs/{id}/snapshots")).await;
    signal(paused.pid(), "CONT");
    // It notices at its next renewal or write (0.5 s) and stops; give it several periods.
    tokio::time::sleep(Duration::from_secs(3)).await;
    let (_, after) = api.get_json(&format!("/jobs/{id}")).await;
    assert_eq!(
        after["updated"], done["updated"],
        "the row is unchanged: {after}"
    );
    assert_eq!(after["status"], "successful");
    let deposit = api
        .get(&format!("/jobs/{id}/results/deposit"))
        .await
        .bytes()
        .await
        .unwrap();
    assert_eq!(deposit, before, "the deposit is unchanged");
    let (_, snaps_after) = api.get_json(&format!("/jobs/{id}/snapshots")).await;
    assert_eq!(snaps_after, snaps_before);
    let stopped = paused.log_text();
    assert!(
        stopped.contains("no longer holds") || stopped.contains("left to its new state"),
        "the woken worker stopped the job: {stopped}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs PostgreSQL: set CHUTEFLOW_TEST_POSTGRES (.ci/run does)"]
async fn a_dismissal_stops_the_job_on_another_process_within_two_seconds() {
    let f = fleet(1, &[]).await;
    let (workers, api) = (&f.workers, &f.api);
    let id = api.submit_ok(&medium()).await;
    watch(api, &id, Duration::from_secs(60), |b| {
        b["status"] == "running" && b["progress"].as_i64().unwrap() >= 5
    })
    .await;
    let t = Instant::now();
    let r = crate::common::client()
        .delete(api.url(&format!("/jobs/{id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    // The solver stops at the first write that finds the job no longer held: a progress
    // write ("job stopped") or a fenced snapshot or checkpoint ("job left to its new state").
    let stopped = [
        "job stopped: dismissed or claimed again",
        "job left to its new state",
    ];
    loop {
        if stopped.iter().any(|l| !workers[0].log_lines(l).is_empty()) {
            break;
        }
        assert!(
            t.elapsed() < Duration::from_secs(2),
            "the worker did not stop within 2 s: {}",
            workers[0].log_text()
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs PostgreSQL: set CHUTEFLOW_TEST_POSTGRES (.ci/run does)"]
async fn sigterm_hands_the_job_back_at_once() {
    // A long lease: the job must come back by the worker's own requeue, not by expiry.
    let env = [
        ("CHUTEFLOW_LEASE_S", "600"),
        ("CHUTEFLOW_CHECKPOINT_INTERVAL_S", "0.3"),
    ];
    let mut f = fleet(1, &env).await;
    let api = f.api.clone();
    let workers = &mut f.workers;
    let id = api.submit_ok(&medium()).await;
    watch(&api, &id, Duration::from_secs(60), |b| {
        b["status"] == "running" && b["progress"].as_i64().unwrap() >= 10
    })
    .await;
    let (status, took) = workers[0].terminate(Duration::from_secs(10));
    assert!(
        status.is_some_and(|s| s.success()),
        "exited within 10 s: {}",
        workers[0].log_text()
    );
    assert!(took < Duration::from_secs(10));
    let (_, row) = api.get_json(&format!("/jobs/{id}")).await;
    assert_eq!(row["status"], "accepted", "requeued at once: {row}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs PostgreSQL: set CHUTEFLOW_TEST_POSTGRES (.ci/run does)"]
async fn a_grid_study_spreads_over_both_workers() {
    let f = fleet(2, &[]).await;
    let (workers, api) = (&f.workers, &f.api);
    let study = json!({
        "name": "spread",
        "base": short(0),
        "vary": [
            {"pointer": "/slope_deg", "values": [34.0, 35.0]},
            {"pointer": "/obstacles/0/width_m", "values": [0.05, 0.06, 0.07, 0.08]},
        ],
    });
    let (code, created) = api.post_json("/studies", &study).await;
    assert_eq!(code, 201, "{created}");
    let members: Vec<String> = created["members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["jobID"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(members.len(), 8);
    let mut solvers = std::collections::BTreeSet::new();
    for id in &members {
        let (done, _) = watch(api, id, Duration::from_secs(120), |b| {
            b["status"] == "successful"
        })
        .await;
        solvers.insert(worker_pid(&done));
    }
    let pids: std::collections::BTreeSet<u32> = workers.iter().map(Server::pid).collect();
    assert_eq!(solvers, pids, "both workers solved members");
}

/// A search study's status once its search is done.
async fn searched(api: &Api, study: &Value) -> Value {
    let (code, created) = api.post_json("/studies", study).await;
    assert_eq!(code, 201, "{created}");
    let id = created["studyID"].as_str().unwrap();
    api.wait_search(id, Duration::from_secs(240)).await
}

/// The search-mode twin of the grid study: two workers and an API process on PostgreSQL
/// advance the bisection exactly once per finished member, and find the same answer, bracket
/// and evaluations as one SQLite server.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs PostgreSQL: set CHUTEFLOW_TEST_POSTGRES (.ci/run does)"]
async fn a_search_study_on_two_workers_finds_what_one_sqlite_server_finds() {
    let mut base = short(0);
    base["schedule"] =
        json!({ "end_time_s": 0.3, "drain_start_s": null, "snapshot_interval_s": 0.15 });
    // The theory's vacuum length (8.8) grows as w²: the threshold is its value at 0.08 m.
    let mut at = base.clone();
    at["obstacles"][0]["width_m"] = json!(0.08);
    let scenario = chuteflow::scenario::parse_scenario(&at).expect("a valid base");
    let threshold = chuteflow::theory::predict(&scenario.theory_input())
        .vacuum_length_m
        .expect("a vacuum length");
    let study = json!({
        "name": "twin",
        "base": base,
        "search": {
            "pointer": "/obstacles/0/width_m",
            "range": [0.04, 0.12],
            "target": {"metric": "theory_vacuum_length_m", "at_least": threshold},
            "tolerance": 0.01,
        },
    });
    let f = fleet(2, &[]).await;
    let on_postgres = searched(&f.api, &study).await;

    let dir = tempfile::tempdir().unwrap();
    let server = start(&dir.path().join("twin.db"), &[]);
    let on_sqlite = searched(&Api::new(&server.base), &study).await;

    let (pg, lite) = (&on_postgres["search"], &on_sqlite["search"]);
    assert_eq!(pg["found"], true, "{on_postgres}");
    for key in ["answer", "bracket", "evaluations", "found"] {
        assert_eq!(pg[key], lite[key], "{key}: {pg} against {lite}");
    }
    let members = |s: &Value| s["members"].as_array().map_or(0, Vec::len);
    assert_eq!(
        members(&on_postgres),
        members(&on_sqlite),
        "one member per evaluation"
    );
}
