//! The storage suite's cases on stored data: snapshots and chunked blobs, checkpoints,
//! completion and dismissal, studies and reuse, the search state, listings, notifications.

use std::sync::Arc;

use super::{LEASES, fields, insert, job, member, progress, snapshot};
use crate::run::PeakReport;
use crate::storage::{BlobKind, Completion, Db, JobFilter, JobStatus, NewStudy, StorageError};

pub async fn snapshots_blobs_and_chunks(db: Db) {
    insert(&db, "s").await;
    let c = db.claim_next_job("w/1", &LEASES).await.unwrap().unwrap();
    // 300 × 250 cells: 300 kB per field, stored in several 256 KiB pieces (incompressible
    // enough that zlib does not fit them in one).
    let big = fields(300, 250, 0.5);
    let snap = snapshot(0, 0.25, big.clone(), Vec::new());
    db.store_snapshot(&c.lease, snap, true, 0, &[])
        .await
        .unwrap();
    assert_eq!(
        db.list_snapshots(c.lease.seq).await.unwrap(),
        vec![(0, 0.25)]
    );
    assert!(db.snapshot_exists(c.lease.seq, 0).await.unwrap());
    let h = db
        .field_blob(c.lease.seq, BlobKind::Snapshot(0), "h")
        .await
        .unwrap()
        .unwrap();
    assert_eq!((h.rows, h.cols), (250, 300));
    assert_eq!(h.into_f32().unwrap(), big.h);
    let mut stream = db
        .field_stream(c.lease.seq, BlobKind::Snapshot(0), "u")
        .await
        .unwrap()
        .unwrap();
    let mut raw = Vec::new();
    while let Some(piece) = futures_util::StreamExt::next(&mut stream.bytes).await {
        raw.extend_from_slice(&piece.unwrap());
    }
    assert_eq!(raw, crate::encodings::encode_raw_le(&big.u));
    let solid = db
        .field_blob(c.lease.seq, BlobKind::Solid, "solid")
        .await
        .unwrap()
        .unwrap();
    assert_eq!(solid.into_mask().unwrap(), big.solid);
    // Storing the same index again replaces it.
    let again = snapshot(0, 0.3, fields(300, 250, 1.5), Vec::new());
    db.store_snapshot(&c.lease, again, true, 0, &[])
        .await
        .unwrap();
    assert_eq!(
        db.list_snapshots(c.lease.seq).await.unwrap(),
        vec![(0, 0.3)]
    );
    let h = db
        .field_blob(c.lease.seq, BlobKind::Snapshot(0), "h")
        .await
        .unwrap()
        .unwrap();
    assert_eq!(h.into_f32().unwrap()[0], 1.5);
}

pub async fn checkpoints_replace(db: Db) {
    insert(&db, "c").await;
    let c = db.claim_next_job("w/1", &LEASES).await.unwrap().unwrap();
    let first: Vec<u8> = (0..200_000u32)
        .flat_map(|i| (i % 251).to_le_bytes())
        .collect();
    db.store_checkpoint(&c.lease, 0.5, first.clone().into())
        .await
        .unwrap();
    assert_eq!(
        db.checkpoint(c.lease.seq).await.unwrap(),
        Some((0.5, first))
    );
    db.store_checkpoint(&c.lease, 0.75, bytes::Bytes::from_static(b"later"))
        .await
        .unwrap();
    assert_eq!(
        db.checkpoint(c.lease.seq).await.unwrap(),
        Some((0.75, b"later".to_vec()))
    );
}

pub async fn complete_and_dismiss(db: Db) {
    insert(&db, "d").await;
    let c = db.claim_next_job("w/1", &LEASES).await.unwrap().unwrap();
    db.store_checkpoint(&c.lease, 0.5, bytes::Bytes::from_static(b"cp"))
        .await
        .unwrap();
    let deposit = fields(8, 5, 0.0);
    let peaks = PeakReport {
        arrays: vec![("h", deposit.h.clone()), ("speed", deposit.u.clone())],
        patches: Vec::new(),
    };
    let completion = Arc::new(Completion {
        result_json: "{\"ok\":true}".into(),
        series: Vec::new(),
        deposit: deposit.clone(),
        deposit_patches: Vec::new(),
        peaks,
        end_progress: progress(1.0),
        new_cell_steps: 0,
    });
    db.complete_job(&c.lease, completion.clone()).await.unwrap();
    let row = db.job("d").await.unwrap().unwrap();
    assert_eq!((row.status, row.progress), (JobStatus::Successful, 100.0));
    assert_eq!(
        db.job_result(row.seq).await.unwrap().as_deref(),
        Some("{\"ok\":true}")
    );
    assert!(
        db.checkpoint(row.seq).await.unwrap().is_none(),
        "checkpoint dropped"
    );
    let h = db
        .field_blob(row.seq, BlobKind::Deposit, "h")
        .await
        .unwrap()
        .unwrap();
    assert_eq!(h.into_f32().unwrap(), deposit.h);
    let speed = db
        .field_blob(row.seq, BlobKind::Peak, "speed")
        .await
        .unwrap()
        .unwrap();
    assert_eq!(speed.into_f32().unwrap(), deposit.u);
    // A second completion under the same lease is refused: the job is no longer running.
    assert!(matches!(
        db.complete_job(&c.lease, completion).await,
        Err(StorageError::Lost(_))
    ));
    let dismissed = db.dismiss_job("d").await.unwrap().unwrap();
    assert_eq!(dismissed.status, JobStatus::Dismissed);
    assert!(db.job_result(row.seq).await.unwrap().is_none());
    assert!(
        db.field_blob(row.seq, BlobKind::Deposit, "h")
            .await
            .unwrap()
            .is_none()
    );
    assert!(db.dismiss_job("nope").await.unwrap().is_none());
}

pub async fn studies_members_and_reuse(db: Db) {
    // A finished job whose scenario a later member repeats: the member reuses it.
    insert(&db, "solo").await;
    let c = db.claim_next_job("w/1", &LEASES).await.unwrap().unwrap();
    let completion = Arc::new(Completion {
        result_json: "{\"r\":1}".into(),
        series: Vec::new(),
        deposit: fields(4, 4, 0.0),
        deposit_patches: Vec::new(),
        peaks: PeakReport {
            arrays: Vec::new(),
            patches: Vec::new(),
        },
        end_progress: progress(1.0),
        new_cell_steps: 0,
    });
    db.complete_job(&c.lease, completion).await.unwrap();
    let s = NewStudy {
        id: "st",
        name: "study",
        spec_json: "{\"base\":{}}",
        parameters_json: "[\"/x\"]",
        search_json: None,
        process_id: "obstacle-flow",
        members: vec![
            member("m0", "{\"name\":\"solo\"}"),
            member("m1", "{\"new\":1}"),
        ],
        owner: Some("bob"),
    };
    let row = db.insert_study(s).await.unwrap();
    assert!(!row.dismissed);
    assert_eq!(row.owner.as_deref(), Some("bob"));
    let members = db.study_members("st", true).await.unwrap();
    assert_eq!(members.len(), 2);
    assert_eq!(members[0].job.status, JobStatus::Successful);
    assert_eq!(members[0].reused_from.as_deref(), Some("solo"));
    assert_eq!(members[0].result_json.as_deref(), Some("{\"r\":1}"));
    assert_eq!(
        members[0].job.owner.as_deref(),
        Some("bob"),
        "members carry the study's owner"
    );
    let h = db
        .field_blob(members[0].job.seq, BlobKind::Deposit, "h")
        .await
        .unwrap();
    assert!(h.is_some(), "the reused outputs are copied");
    assert_eq!(members[1].job.status, JobStatus::Accepted);
    assert!(
        db.study_members("st", false).await.unwrap()[0]
            .result_json
            .is_none()
    );
    let running = db.dismiss_study("st").await.unwrap().unwrap();
    assert!(running.is_empty());
    assert!(db.study("st").await.unwrap().unwrap().dismissed);
    assert_eq!(
        db.job("m1").await.unwrap().unwrap().status,
        JobStatus::Dismissed
    );
    assert_eq!(
        db.job("solo").await.unwrap().unwrap().status,
        JobStatus::Successful,
        "dismissing a member leaves the job it reused"
    );
    assert!(db.dismiss_study("none").await.unwrap().is_none());
}

pub async fn search_state_advances_once(db: Db) {
    let s = NewStudy {
        id: "se",
        name: "search",
        spec_json: "{\"base\":{}}",
        parameters_json: "[\"/x\"]",
        search_json: Some("{\"done\":false,\"n\":0}"),
        process_id: "obstacle-flow",
        members: vec![member("a0", "{\"a\":0}")],
        owner: None,
    };
    db.insert_study(s).await.unwrap();
    let active = db.active_searches().await.unwrap();
    assert_eq!(active.len(), 1);
    let (id, _, previous) = &active[0];
    // Two processes saw the same state: only the first advance lands.
    let one = db
        .advance_search(
            id,
            "obstacle-flow",
            previous,
            "{\"done\":false,\"n\":1}",
            Some(member("a1", "{\"a\":1}")),
        )
        .await
        .unwrap();
    let two = db
        .advance_search(
            id,
            "obstacle-flow",
            previous,
            "{\"done\":false,\"n\":1}",
            Some(member("a1b", "{\"a\":2}")),
        )
        .await
        .unwrap();
    assert!(one && !two);
    let members = db.study_members("se", false).await.unwrap();
    let ids: Vec<&str> = members.iter().map(|m| m.job.id.as_str()).collect();
    assert_eq!(ids, ["a0", "a1"]);
    assert_eq!(members[1].job.study_index, Some(1));
    // Labelled with the study's name and the index the insert gave it (the member's `what`
    // is `x <id>` in these cases).
    let labels: Vec<Option<&str>> = members
        .iter()
        .map(|m| m.job.study_label.as_deref())
        .collect();
    assert_eq!(labels, [Some("search #0: x a0"), Some("search #1: x a1")]);
    let now = &db.active_searches().await.unwrap()[0].2;
    assert!(
        db.advance_search("se", "obstacle-flow", now, "{\"done\":true}", None)
            .await
            .unwrap()
    );
    assert!(
        db.active_searches().await.unwrap().is_empty(),
        "done searches are not active"
    );
}

pub async fn listing_filters_and_owners(db: Db) {
    for (id, owner) in [("l0", Some("ann")), ("l1", None), ("l2", Some("ann"))] {
        let scenario = format!("{{\"id\":\"{id}\"}}");
        let mut j = job(id, &scenario);
        j.owner = owner;
        db.insert_job(&j, 100).await.unwrap().unwrap();
    }
    db.claim_next_job("w/1", &LEASES).await.unwrap().unwrap();
    let all = db.list_jobs(&JobFilter::default(), None, 10).await.unwrap();
    let ids: Vec<&str> = all.iter().map(|r| r.id.as_str()).collect();
    assert_eq!(ids, ["l2", "l1", "l0"], "newest first");
    let page = db
        .list_jobs(&JobFilter::default(), Some(all[0].seq), 1)
        .await
        .unwrap();
    assert_eq!(page[0].id, "l1");
    let running = JobFilter {
        statuses: vec![JobStatus::Running, JobStatus::Failed],
        ..JobFilter::default()
    };
    let r = db.list_jobs(&running, None, 10).await.unwrap();
    assert_eq!(r.iter().map(|r| r.id.as_str()).collect::<Vec<_>>(), ["l0"]);
    let ann = JobFilter {
        owner: Some("ann".into()),
        process_ids: vec!["obstacle-flow".into(), "other".into()],
        ..JobFilter::default()
    };
    assert_eq!(db.list_jobs(&ann, None, 10).await.unwrap().len(), 2);
    let other = JobFilter {
        process_ids: vec!["other".into()],
        ..JobFilter::default()
    };
    assert!(db.list_jobs(&other, None, 10).await.unwrap().is_empty());
    // Duration bounds: only started jobs have one.
    let long = JobFilter {
        min_duration_s: Some(0.0),
        max_duration_s: Some(3600.0),
        ..JobFilter::default()
    };
    let timed = db.list_jobs(&long, None, 10).await.unwrap();
    assert_eq!(
        timed.iter().map(|r| r.id.as_str()).collect::<Vec<_>>(),
        ["l0"]
    );
    let future = JobFilter {
        created_from: Some(chrono::Utc::now() + chrono::Duration::hours(1)),
        ..JobFilter::default()
    };
    assert!(db.list_jobs(&future, None, 10).await.unwrap().is_empty());
}

pub async fn notifications_claimed_once(db: Db) {
    let mut j = job("n", "{\"n\":1}");
    j.subscribed = true;
    j.execution_json = "{\"subscriber\":{}}";
    db.insert_job(&j, 100).await.unwrap().unwrap();
    let seq = db.job("n").await.unwrap().unwrap().seq;
    assert_eq!(
        db.execution(seq).await.unwrap().as_deref(),
        Some("{\"subscriber\":{}}")
    );
    assert!(
        db.pending_notifications().await.unwrap().is_empty(),
        "told of 'accepted' already"
    );
    db.claim_next_job("w/1", &LEASES).await.unwrap().unwrap();
    let pending = db.pending_notifications().await.unwrap();
    assert_eq!(pending.len(), 1);
    assert_eq!(pending[0].notified, "accepted");
    // Two notifiers race for the change: one wins.
    let a = db
        .claim_notification(seq, "accepted", "running")
        .await
        .unwrap();
    let b = db
        .claim_notification(seq, "accepted", "running")
        .await
        .unwrap();
    assert!(a && !b);
    assert!(db.pending_notifications().await.unwrap().is_empty());
}
