//! The storage suite's case for moving a store: a SQLite store with a study, a finished job
//! (chunked snapshot fields, deposit, peaks, samples), a running job with a checkpoint and a
//! queued one, copied into a target of either back end that holds a job of its own.

use std::sync::Arc;

use super::{LEASES, fields, insert, progress, snapshot, study};
use crate::run::PeakReport;
use crate::storage::copy::{JOB_ROWS, JOBS, NOT_COPIED, STUDIES};
use crate::storage::{BlobKind, Completion, Db, JobRow, JobStatus, Lease};

/// What a job reads back as, without its store's sequence number.
fn unsequenced(mut row: JobRow) -> JobRow {
    row.seq = 0;
    row
}

/// Every stored field of a job, as bytes, by (kind, field).
async fn stored_fields(db: &Db, seq: i64) -> Vec<(String, Vec<f32>)> {
    let mut out = Vec::new();
    let kinds = [BlobKind::Snapshot(0), BlobKind::Deposit, BlobKind::Peak];
    for kind in kinds {
        for field in ["h", "u", "v", "speed", "p0:h"] {
            if let Some(blob) = db.field_blob(seq, kind, field).await.unwrap() {
                out.push((format!("{kind:?}/{field}"), blob.into_f32().unwrap()));
            }
        }
    }
    out
}

/// Claims the next job, which must be `id`.
async fn claim(db: &Db, id: &str) -> Lease {
    let claimed = db
        .claim_next_job("w/1", &LEASES)
        .await
        .unwrap()
        .expect("a job to claim");
    assert_eq!(claimed.row.id, id);
    claimed.lease
}

async fn source() -> (Db, tempfile::TempDir) {
    let (src, dir) = crate::storage::tests::sqlite().await;
    insert(&src, "done").await;
    let done = claim(&src, "done").await;
    let snap = snapshot(
        0,
        0.25,
        fields(700, 500, 0.5),
        vec![super::patches::fine_patch(2.5)],
    );
    src.store_snapshot(&done, snap, true, 0, &[]).await.unwrap();
    let deposit = fields(8, 5, 0.0);
    let completion = Arc::new(Completion {
        result_json: "{\"ok\":true}".into(),
        series: Vec::new(),
        deposit: deposit.clone(),
        deposit_patches: Vec::new(),
        peaks: PeakReport {
            arrays: vec![("h", deposit.h.clone()), ("speed", deposit.u.clone())],
            patches: Vec::new(),
        },
        end_progress: progress(1.0),
        new_cell_steps: 0,
    });
    src.complete_job(&done, completion).await.unwrap();
    insert(&src, "run").await;
    let run = claim(&src, "run").await;
    let checkpoint: Vec<u8> = (0..100_000u32).flat_map(|i| i.to_le_bytes()).collect();
    src.store_checkpoint(&run, 0.5, checkpoint.into())
        .await
        .unwrap();
    insert(&src, "queued").await;
    study(&src, "st", &["m1", "m2"]).await;
    (src, dir)
}

pub async fn copy_store_moves_everything(db: Db) {
    let own = insert(&db, "own").await;
    let (src, _dir) = source().await;
    let counts = src.copy_into(&db).await.unwrap();
    // The study's two members, and the three jobs.
    assert_eq!((counts.studies_copied, counts.studies_present), (1, 0));
    assert_eq!((counts.jobs_copied, counts.jobs_present), (5, 0));
    assert_eq!(counts.jobs_requeued, 1, "the running job is queued again");
    assert!(counts.rows["blob_chunks"] > 0, "{counts:?}");
    assert_eq!(counts.rows["checkpoints"], 1);
    assert_eq!(counts.rows["snapshots"], 1);
    assert_eq!(counts.rows["field_patches"], 1, "the snapshot's one patch");

    for id in ["m1", "m2", "done", "queued"] {
        let (a, b) = (src.job(id).await.unwrap(), db.job(id).await.unwrap());
        let (a, b) = (a.expect("in the source"), b.expect("copied"));
        assert_eq!(
            stored_fields(&src, a.seq).await,
            stored_fields(&db, b.seq).await
        );
        assert_eq!(
            src.job_result(a.seq).await.unwrap(),
            db.job_result(b.seq).await.unwrap()
        );
        assert_eq!(
            src.list_snapshots(a.seq).await.unwrap(),
            db.list_snapshots(b.seq).await.unwrap()
        );
        assert_eq!(
            src.field_patches(a.seq).await.unwrap(),
            db.field_patches(b.seq).await.unwrap()
        );
        assert_eq!(
            unsequenced(a),
            unsequenced(b),
            "job {id} reads back as stored"
        );
    }
    let done = db.job("done").await.unwrap().unwrap();
    let names: Vec<String> = stored_fields(&db, done.seq)
        .await
        .into_iter()
        .map(|f| f.0)
        .collect();
    for expected in [
        "Snapshot(0)/h",
        "Snapshot(0)/p0:h",
        "Deposit/h",
        "Peak/speed",
    ] {
        assert!(
            names.iter().any(|n| n == expected),
            "{expected} copied: {names:?}"
        );
    }
    let run = db.job("run").await.unwrap().unwrap();
    assert_eq!(run.status, JobStatus::Accepted);
    let src_run = src.job("run").await.unwrap().unwrap();
    assert_eq!(
        db.checkpoint(run.seq).await.unwrap(),
        src.checkpoint(src_run.seq).await.unwrap(),
        "it resumes from its checkpoint"
    );
    let own_row = db.job("own").await.unwrap().unwrap();
    assert_eq!(
        (own_row.seq, own_row.status),
        (own, JobStatus::Accepted),
        "the target's own job is untouched"
    );
    let members = db.study_members("st", false).await.unwrap();
    assert_eq!(members.len(), 2);

    // Again: everything is there already, nothing changes.
    let again = src.copy_into(&db).await.unwrap();
    assert_eq!((again.studies_copied, again.studies_present), (0, 1));
    assert_eq!((again.jobs_copied, again.jobs_present), (0, 5));
    assert!(again.rows.values().all(|&n| n == 0), "{again:?}");

    // The copy's lists cover every table and column of both schemas.
    for store in [&src, &db] {
        let schema = store.table_columns().await.unwrap();
        let mut listed: Vec<(&str, Vec<&str>)> = vec![
            (STUDIES.name, STUDIES.columns.iter().map(|c| c.0).collect()),
            (JOBS.name, JOBS.columns.iter().map(|c| c.0).collect()),
        ];
        for t in &JOB_ROWS {
            listed.push((t.name, t.columns.iter().map(|c| c.0).collect()));
        }
        for (table, columns) in &schema {
            if NOT_COPIED.contains(&table.as_str()) {
                continue;
            }
            let Some((_, copied)) = listed.iter().find(|(name, _)| name == table) else {
                panic!("table {table} is neither copied nor listed as not copied");
            };
            let key = if matches!(table.as_str(), "studies" | "jobs") {
                "seq"
            } else {
                "job_seq"
            };
            let mut expected: Vec<&str> = columns
                .iter()
                .map(String::as_str)
                .filter(|c| *c != key)
                .collect();
            let mut copied = copied.clone();
            expected.sort_unstable();
            copied.sort_unstable();
            assert_eq!(copied, expected, "the columns of {table}");
        }
    }
}
