//! The fields of one state packed for storage, with a refined run's patches (issue 29).
//!
//! A patch's fine arrays are blobs beside the base grid's, under the same kind and index,
//! the field keyed by the patch: `p{k}:{field}` ([`patch_field`]; its obstacle cells
//! `p{k}:solid` of kind `solid`), so that they are chunked, copied and deleted as every
//! blob. Where each patch lies is one row of `field_patches` per patch of the job (the
//! patches are static over a run, so one set serves its snapshots, deposit and peaks). A
//! uniform run stores no patch rows and exactly the bytes it stored before.

use sqlx::AnyConnection;

use super::blobs::{BlobKind, FIELD_NAMES, FieldBlob, put_blob};
use super::{Db, StorageError};
use crate::encodings;
use crate::run::{FieldPatch, PatchGeometry, PeakReport};
use crate::solver::Fields;
use crate::solver::refine::CellRect;

/// The stored field name of array `field` of patch `patch`.
pub fn patch_field(patch: usize, field: &str) -> String {
    format!("p{patch}:{field}")
}

/// Named arrays packed on one grid, with its obstacle mask.
pub struct PackedArrays {
    pub fields: Vec<(&'static str, FieldBlob)>,
    pub solid: FieldBlob,
}

/// The fields of one state, packed for storage: the base grid's (name, blob) in
/// [`FIELD_NAMES`] order (or the peak fields') and the solid mask, and each patch's.
pub struct PackedFields {
    pub base: PackedArrays,
    pub patches: Vec<(PatchGeometry, PackedArrays)>,
}

impl PackedArrays {
    fn pack<'a>(
        arrays: impl Iterator<Item = (&'static str, &'a [f32])>,
        (rows, cols): (usize, usize),
        solid: &[bool],
    ) -> PackedArrays {
        let fields = arrays
            .map(|(name, data)| {
                let raw = encodings::encode_raw_le(data);
                (name, FieldBlob::pack(raw, rows, cols))
            })
            .collect();
        let mask = solid.iter().map(|s| u8::from(*s)).collect();
        PackedArrays {
            fields,
            solid: FieldBlob::pack(mask, rows, cols),
        }
    }

    fn of_fields(f: &Fields) -> PackedArrays {
        let arrays: [&[f32]; 4] = [&f.h, &f.u, &f.v, &f.static_mask];
        let arrays = FIELD_NAMES.iter().copied().zip(arrays);
        Self::pack(arrays, (f.cells_y, f.cells_x), &f.solid)
    }

    fn of_peaks(peaks: &PeakReport, shape: (usize, usize), solid: &[bool]) -> PackedArrays {
        let arrays = peaks.arrays.iter().map(|(name, a)| (*name, &a[..]));
        Self::pack(arrays, shape, solid)
    }

    fn stored_bytes(&self) -> usize {
        self.solid.data.len() + self.fields.iter().map(|(_, b)| b.data.len()).sum::<usize>()
    }
}

impl PackedFields {
    /// Encodes and compresses the base fields `f` and each patch's (CPU work: call it off the
    /// async threads).
    pub fn pack(f: &Fields, patches: &[FieldPatch]) -> PackedFields {
        PackedFields {
            base: PackedArrays::of_fields(f),
            patches: patches
                .iter()
                .map(|p| (p.geometry, PackedArrays::of_fields(&p.fields)))
                .collect(),
        }
    }

    /// The peak fields of a run, with the solid mask of its final `fields`, and each patch's
    /// with its own.
    pub fn pack_peaks(peaks: &PeakReport, f: &Fields) -> PackedFields {
        let patches = peaks.patches.iter().map(|p| {
            let (cols, rows) = p.geometry.fine_cells();
            let arrays = PackedArrays::of_peaks(&p.peaks, (rows, cols), &p.solid);
            (p.geometry, arrays)
        });
        PackedFields {
            base: PackedArrays::of_peaks(peaks, (f.cells_y, f.cells_x), &f.solid),
            patches: patches.collect(),
        }
    }

    /// Stored bytes (after compression).
    pub fn stored_bytes(&self) -> usize {
        let patches = self.patches.iter().map(|(_, a)| a.stored_bytes());
        self.base.stored_bytes() + patches.sum::<usize>()
    }

    /// Writes the fields under `kind` and the job's solid masks, and where the patches lie.
    pub(super) async fn write(
        &self,
        conn: &mut AnyConnection,
        job_seq: i64,
        kind: BlobKind,
    ) -> sqlx::Result<()> {
        let b = &self.base;
        for (name, blob) in &b.fields {
            put_blob(conn, job_seq, kind, name, blob).await?;
        }
        put_blob(conn, job_seq, BlobKind::Solid, "solid", &b.solid).await?;
        for (k, (geometry, arrays)) in self.patches.iter().enumerate() {
            for (name, blob) in &arrays.fields {
                put_blob(conn, job_seq, kind, &patch_field(k, name), blob).await?;
            }
            let solid = patch_field(k, "solid");
            put_blob(conn, job_seq, BlobKind::Solid, &solid, &arrays.solid).await?;
            put_patch(conn, job_seq, k, geometry).await?;
        }
        Ok(())
    }
}

/// Records where patch `k` of job `job_seq` lies.
async fn put_patch(
    conn: &mut AnyConnection,
    job_seq: i64,
    k: usize,
    g: &PatchGeometry,
) -> sqlx::Result<()> {
    let r = g.rect;
    sqlx::query(
        "INSERT INTO field_patches (job_seq, patch, i0, j0, i1, j1, ratio, x0_m, y0_m, dx_m, dy_m) \
         VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11) \
         ON CONFLICT (job_seq, patch) DO UPDATE SET i0 = excluded.i0, j0 = excluded.j0, \
         i1 = excluded.i1, j1 = excluded.j1, ratio = excluded.ratio, x0_m = excluded.x0_m, \
         y0_m = excluded.y0_m, dx_m = excluded.dx_m, dy_m = excluded.dy_m",
    )
    .bind(job_seq)
    .bind(k as i64)
    .bind(r.i0 as i64)
    .bind(r.j0 as i64)
    .bind(r.i1 as i64)
    .bind(r.j1 as i64)
    .bind(g.ratio as i64)
    .bind(g.x0_m)
    .bind(g.y0_m)
    .bind(g.dx_m)
    .bind(g.dy_m)
    .execute(conn)
    .await?;
    Ok(())
}

/// A `field_patches` row: patch, i0, j0, i1, j1, ratio, x0_m, y0_m, dx_m, dy_m.
type PatchRow = (i64, i64, i64, i64, i64, i64, f64, f64, f64, f64);

impl Db {
    /// Where the refinement patches of job `seq`'s stored fields lie, in patch order (empty:
    /// a uniform run, or one stored before patches were).
    pub async fn field_patches(&self, seq: i64) -> Result<Vec<PatchGeometry>, StorageError> {
        let rows: Vec<PatchRow> = sqlx::query_as(
            "SELECT patch, i0, j0, i1, j1, ratio, x0_m, y0_m, dx_m, dy_m FROM field_patches \
             WHERE job_seq = $1 ORDER BY patch",
        )
        .bind(seq)
        .fetch_all(&self.pool)
        .await?;
        let size = |v: i64| {
            usize::try_from(v).map_err(|_| StorageError::Corrupt(format!("patch cell {v}")))
        };
        rows.into_iter()
            .enumerate()
            .map(
                |(k, (patch, i0, j0, i1, j1, ratio, x0_m, y0_m, dx_m, dy_m))| {
                    if patch != k as i64 {
                        return Err(StorageError::Corrupt(format!(
                            "patch {patch} stored where patch {k} was expected"
                        )));
                    }
                    Ok(PatchGeometry {
                        rect: CellRect {
                            i0: size(i0)?,
                            j0: size(j0)?,
                            i1: size(i1)?,
                            j1: size(j1)?,
                        },
                        ratio: size(ratio)?,
                        x0_m,
                        y0_m,
                        dx_m,
                        dy_m,
                    })
                },
            )
            .collect()
    }
}
