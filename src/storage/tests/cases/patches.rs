//! The storage suite's case for a refined run's fields: each patch's fine arrays stored
//! beside the base grid's (snapshot, deposit, peaks; chunked when large), where the patches
//! lie, their removal with the job; a uniform run stores no patch.

use std::sync::Arc;

use super::{LEASES, fields, insert, progress, snapshot};
use crate::run::{FieldPatch, PatchGeometry, PeakPatch, PeakReport};
use crate::scenario::DomainSpec;
use crate::solver::refine::CellRect;
use crate::storage::{BlobKind, Completion, Db, patch_field};

/// A 220 × 170 base grid and one patch over its base cells 10..210 × 10..160: 400 × 300
/// fine cells, 480 kB a field, stored in pieces.
pub(super) fn fine_patch(offset: f32) -> FieldPatch {
    let domain = DomainSpec {
        length_m: 2.2,
        width_m: 1.7,
        cells_x: 220,
        cells_y: 170,
    };
    let rect = CellRect {
        i0: 10,
        j0: 10,
        i1: 210,
        j1: 160,
    };
    FieldPatch {
        geometry: PatchGeometry::of(rect, &domain),
        fields: fields(400, 300, offset),
    }
}

async fn f32s(db: &Db, seq: i64, kind: BlobKind, field: &str) -> Option<Vec<f32>> {
    let blob = db.field_blob(seq, kind, field).await.unwrap()?;
    Some(blob.into_f32().unwrap())
}

pub async fn patch_fields_beside_the_base(db: Db) {
    // A uniform run: no patch rows, no patch blobs.
    insert(&db, "uniform").await;
    let u = db.claim_next_job("w/1", &LEASES).await.unwrap().unwrap();
    let snap = snapshot(0, 0.25, fields(220, 170, 0.5), Vec::new());
    db.store_snapshot(&u.lease, snap, true, 0, &[])
        .await
        .unwrap();
    assert!(db.field_patches(u.lease.seq).await.unwrap().is_empty());
    let kind = BlobKind::Snapshot(0);
    assert_eq!(
        f32s(&db, u.lease.seq, kind, &patch_field(0, "h")).await,
        None
    );

    insert(&db, "refined").await;
    let c = db.claim_next_job("w/1", &LEASES).await.unwrap().unwrap();
    let seq = c.lease.seq;
    let (base, fine) = (fields(220, 170, 0.5), fine_patch(2.5));
    let snap = snapshot(0, 0.25, base.clone(), vec![fine.clone()]);
    db.store_snapshot(&c.lease, snap, true, 0, &[])
        .await
        .unwrap();
    assert_eq!(db.field_patches(seq).await.unwrap(), vec![fine.geometry]);
    assert_eq!(f32s(&db, seq, kind, "h").await, Some(base.h.clone()));
    assert_eq!(
        f32s(&db, seq, kind, &patch_field(0, "h")).await,
        Some(fine.fields.h.clone())
    );
    let v = db
        .field_blob(seq, kind, &patch_field(0, "v"))
        .await
        .unwrap();
    let v = v.expect("stored");
    assert_eq!((v.rows, v.cols), (300, 400));
    assert_eq!(v.into_f32().unwrap(), fine.fields.v);
    // Streamed in pieces as every blob.
    let mut stream = db
        .field_stream(seq, kind, &patch_field(0, "u"))
        .await
        .unwrap()
        .unwrap();
    let mut raw = Vec::new();
    while let Some(piece) = futures_util::StreamExt::next(&mut stream.bytes).await {
        raw.extend_from_slice(&piece.unwrap());
    }
    assert_eq!(raw, crate::encodings::encode_raw_le(&fine.fields.u));
    let solid = db
        .field_blob(seq, BlobKind::Solid, &patch_field(0, "solid"))
        .await
        .unwrap()
        .unwrap();
    assert_eq!(solid.into_mask().unwrap(), fine.fields.solid);

    // The deposit and the peak fields carry the patch too.
    let deposit = fine_patch(7.0);
    let peak_patch = PeakPatch {
        geometry: deposit.geometry,
        peaks: PeakReport {
            arrays: vec![
                ("h", deposit.fields.h.clone()),
                ("speed", fine.fields.u.clone()),
            ],
            patches: Vec::new(),
        },
        solid: deposit.fields.solid.clone(),
    };
    let completion = Arc::new(Completion {
        result_json: "{}".into(),
        series: Vec::new(),
        deposit: base.clone(),
        deposit_patches: vec![deposit.clone()],
        peaks: PeakReport {
            arrays: vec![("h", base.h.clone()), ("speed", base.u.clone())],
            patches: vec![peak_patch],
        },
        end_progress: progress(1.0),
        new_cell_steps: 0,
    });
    db.complete_job(&c.lease, completion).await.unwrap();
    assert_eq!(
        f32s(&db, seq, BlobKind::Deposit, &patch_field(0, "h")).await,
        Some(deposit.fields.h.clone())
    );
    assert_eq!(
        f32s(&db, seq, BlobKind::Peak, &patch_field(0, "speed")).await,
        Some(fine.fields.u.clone())
    );
    assert_eq!(
        f32s(&db, seq, BlobKind::Peak, "speed").await,
        Some(base.u.clone())
    );
    assert_eq!(db.field_patches(seq).await.unwrap(), vec![deposit.geometry]);
    // Dismissal removes the patches with the rest.
    db.dismiss_job("refined").await.unwrap().unwrap();
    assert!(db.field_patches(seq).await.unwrap().is_empty());
    assert_eq!(f32s(&db, seq, kind, &patch_field(0, "h")).await, None);
}
