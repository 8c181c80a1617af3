//! The cases of the storage suite: each takes a fresh [`Db`] of either back end.

use std::sync::Arc;
use std::time::Duration;

use crate::run::{FieldPatch, Progress, Snapshot};
use crate::solver::Fields;
use crate::storage::{
    Db, JobStatus, LeaseSettings, NewJob, NewMember, NewStudy, StorageError, WorkerInfo,
};

mod copy;
mod data;
mod patches;

pub use copy::*;
pub use data::*;
pub use patches::*;

pub(super) const LEASES: LeaseSettings = LeaseSettings {
    lease: Duration::from_secs(30),
    renew: Duration::from_secs(5),
    max_lost_leases: 3,
};

pub(super) fn job<'a>(id: &'a str, scenario: &'a str) -> NewJob<'a> {
    NewJob {
        id,
        process_id: "obstacle-flow",
        scenario_json: scenario,
        end_time_s: 1.0,
        execution_json: "{}",
        subscribed: false,
        owner: None,
    }
}

pub(super) async fn insert(db: &Db, id: &str) -> i64 {
    let scenario = format!("{{\"name\":\"{id}\"}}");
    db.insert_job(&job(id, &scenario), 100)
        .await
        .unwrap()
        .expect("stored")
        .seq
}

/// Snapshot `index` at `time_s` of `fields`, with a refined run's `patches`.
pub(super) fn snapshot(
    index: usize,
    time_s: f64,
    fields: Fields,
    patches: Vec<FieldPatch>,
) -> Arc<Snapshot> {
    Arc::new(Snapshot {
        index,
        time_s,
        fields,
        patches,
    })
}

/// A `nx` × `ny` state whose values encode their position (so a mix-up shows).
pub(super) fn fields(nx: usize, ny: usize, offset: f32) -> Fields {
    let n = nx * ny;
    let ramp = |k: f32| (0..n).map(|i| offset + k * i as f32).collect::<Vec<f32>>();
    Fields {
        cells_x: nx,
        cells_y: ny,
        h: ramp(1e-3),
        u: ramp(2e-3),
        v: ramp(-1e-3),
        static_mask: (0..n).map(|i| (i % 3 == 0) as u8 as f32).collect(),
        solid: (0..n).map(|i| i % 7 == 0).collect(),
    }
}

pub(super) fn progress(t: f64) -> Progress {
    Progress {
        time_s: t,
        end_time_s: 1.0,
        step: (t * 100.0) as u64,
        percent: t * 100.0,
        cell_steps_per_s: 1e6,
        eta_s: Some(1.0 - t),
        cell_steps: (t * 1e6) as u64,
    }
}

pub async fn insert_claim_and_fairness(db: Db) {
    // Three single jobs, then a study of two: the study is served before the second single
    // job (groups take turns), FIFO within each group.
    let a = insert(&db, "a").await;
    let b = insert(&db, "b").await;
    study(&db, "s", &["m0", "m1"]).await;
    let order: Vec<String> = {
        let mut v = Vec::new();
        while let Some(c) = db.claim_next_job("host/1", &LEASES).await.unwrap() {
            assert_eq!(c.row.status, JobStatus::Running);
            assert_eq!(c.row.worker.as_deref(), Some("host/1"));
            assert_eq!(c.row.attempts, 1);
            v.push(c.row.study_id.clone().unwrap_or_else(|| c.row.id.clone()));
        }
        v
    };
    assert_eq!(order, ["a", "s", "b", "s"], "fair between groups");
    let row = db.job("a").await.unwrap().unwrap();
    assert_eq!((row.seq, row.status), (a, JobStatus::Running));
    assert!(db.job("b").await.unwrap().unwrap().seq == b);
    assert!(db.job("missing").await.unwrap().is_none());
}

pub async fn queue_limit_and_counts(db: Db) {
    for i in 0..3 {
        let id = format!("q{i}");
        let scenario = format!("{{\"i\":{i}}}");
        assert!(
            db.insert_job(&job(&id, &scenario), 3)
                .await
                .unwrap()
                .is_some()
        );
    }
    assert!(
        db.insert_job(&job("q3", "{}"), 3).await.unwrap().is_none(),
        "queue full"
    );
    db.claim_next_job("w/1", &LEASES).await.unwrap().unwrap();
    assert_eq!(db.job_counts().await.unwrap(), (2, 1));
}

pub async fn lease_expiry_requeues_and_fails(db: Db) {
    insert(&db, "x").await;
    let short = LeaseSettings {
        lease: Duration::from_millis(300),
        renew: Duration::from_millis(100),
        max_lost_leases: 2,
    };
    let first = db.claim_next_job("w/1", &short).await.unwrap().unwrap();
    assert!(
        db.claim_next_job("w/2", &short).await.unwrap().is_none(),
        "held"
    );
    assert!(db.renew_lease(&first.lease, &short).await.unwrap());
    tokio::time::sleep(Duration::from_millis(450)).await;
    // Expired: another worker takes it over, and the first one's lease no longer holds.
    let second = db.claim_next_job("w/2", &short).await.unwrap().unwrap();
    assert_eq!(second.row.id, "x");
    assert_eq!(second.row.attempts, 2);
    assert_eq!(second.row.attempt_workers.as_deref(), Some("w/1, w/2"));
    assert!(!db.renew_lease(&first.lease, &short).await.unwrap());
    // Lost a second time: with max_lost_leases 2 the job fails, naming its workers.
    tokio::time::sleep(Duration::from_millis(450)).await;
    assert!(db.claim_next_job("w/3", &short).await.unwrap().is_none());
    let row = db.job("x").await.unwrap().unwrap();
    assert_eq!(row.status, JobStatus::Failed);
    let message = row.message.unwrap();
    assert!(
        message.contains("lost 2 times") && message.contains("w/1, w/2"),
        "{message}"
    );
    // A graceful requeue is not a lost lease: the job is claimable at once.
    insert(&db, "y").await;
    let c = db.claim_next_job("w/1", &short).await.unwrap().unwrap();
    db.requeue(&c.lease, "shutdown").await.unwrap();
    let again = db.claim_next_job("w/2", &short).await.unwrap().unwrap();
    assert_eq!(again.row.id, "y");
}

pub async fn fencing_after_loss(db: Db) {
    insert(&db, "f").await;
    let short = LeaseSettings {
        lease: Duration::from_millis(200),
        ..LEASES
    };
    let stale = db.claim_next_job("w/1", &short).await.unwrap().unwrap();
    tokio::time::sleep(Duration::from_millis(300)).await;
    let fresh = db.claim_next_job("w/2", &LEASES).await.unwrap().unwrap();
    // Every write of the stale holder is refused and changes nothing.
    assert!(
        !db.record_progress(&stale.lease, &progress(0.5), 500, "stale")
            .await
            .unwrap()
    );
    let snap = snapshot(0, 0.5, fields(4, 3, 0.0), Vec::new());
    fn lost<T>(r: Result<T, StorageError>) -> bool {
        matches!(r, Err(StorageError::Lost(_)))
    }
    assert!(lost(
        db.store_snapshot(&stale.lease, snap.clone(), true, 0, &[])
            .await
    ));
    assert!(lost(
        db.store_checkpoint(&stale.lease, 0.5, bytes::Bytes::from_static(b"x"))
            .await
    ));
    assert!(lost(db.requeue(&stale.lease, "stale").await));
    assert!(lost(db.mark_failed(&stale.lease, "stale").await));
    assert!(db.list_snapshots(stale.lease.seq).await.unwrap().is_empty());
    assert!(db.checkpoint(stale.lease.seq).await.unwrap().is_none());
    // The new holder writes.
    assert!(
        db.record_progress(&fresh.lease, &progress(0.25), 1000, "fresh")
            .await
            .unwrap()
    );
    db.record_progress(&fresh.lease, &progress(0.3), 234, "fresh")
        .await
        .unwrap();
    assert_eq!(
        db.cell_steps_total().await.unwrap(),
        1234,
        "the fresh holder's cell updates count, the stale one's do not"
    );
    let row = db.job("f").await.unwrap().unwrap();
    assert_eq!(
        (row.status, row.message.as_deref()),
        (JobStatus::Running, Some("fresh"))
    );
}

pub(super) fn member(id: &str, scenario: &str) -> NewMember {
    NewMember {
        job_id: id.into(),
        scenario_json: scenario.into(),
        end_time_s: 1.0,
        values_json: format!("{{\"/x\":\"{id}\"}}"),
        what: format!("x {id}"),
    }
}

pub(super) async fn study(db: &Db, id: &str, members: &[&str]) {
    let s = NewStudy {
        id,
        name: id,
        spec_json: "{}",
        parameters_json: "[\"/x\"]",
        search_json: None,
        process_id: "obstacle-flow",
        members: members
            .iter()
            .map(|m| member(m, &format!("{{\"m\":\"{m}\"}}")))
            .collect(),
        owner: Some("alice"),
    };
    db.insert_study(s).await.unwrap();
}

pub async fn workers_heartbeats(db: Db) {
    let me = WorkerInfo {
        id: "h/1/abc".into(),
        host: "h".into(),
        pid: 1,
        version: "0.1.0".into(),
        cpu_level: "generic".into(),
        role: "worker".into(),
        slots: 2,
    };
    db.worker_heartbeat(&me, 0).await.unwrap();
    db.worker_heartbeat(&me, 1).await.unwrap();
    let live = db.live_workers(30.0).await.unwrap();
    assert_eq!(live.len(), 1);
    assert_eq!((live[0].jobs, live[0].slots, live[0].pid), (1, 2, 1));
    assert!(live[0].heartbeat_age_s >= 0.0 && live[0].heartbeat_age_s < 5.0);
    tokio::time::sleep(Duration::from_millis(300)).await;
    assert!(
        db.live_workers(0.1).await.unwrap().is_empty(),
        "stale heartbeats are not live"
    );
    db.worker_gone(&me.id).await.unwrap();
    assert!(db.live_workers(30.0).await.unwrap().is_empty());
}

pub async fn competing_claims_never_double(db: Db) {
    for i in 0..24 {
        insert(&db, &format!("c{i}")).await;
    }
    // Eight claimers at once: every job is claimed exactly once.
    let claimers: Vec<_> = (0..8)
        .map(|w| {
            let db = db.clone();
            tokio::spawn(async move {
                let mut got = Vec::new();
                loop {
                    match db.claim_next_job(&format!("w/{w}"), &LEASES).await {
                        Ok(Some(c)) => got.push(c.row.id),
                        Ok(None) => break,
                        Err(e) if e.is_transient() => continue,
                        Err(e) => panic!("claim failed: {e}"),
                    }
                }
                got
            })
        })
        .collect();
    let mut all = Vec::new();
    for c in claimers {
        all.extend(c.await.unwrap());
    }
    all.sort();
    let mut expected: Vec<String> = (0..24).map(|i| format!("c{i}")).collect();
    expected.sort();
    assert_eq!(all, expected);
}
