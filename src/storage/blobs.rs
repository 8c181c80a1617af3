//! Field arrays and time-series samples of jobs (checkpoints: `checkpoints.rs`).
//!
//! Fields are stored as raw little-endian f32 arrays (the solid mask as one byte per cell),
//! zlib-compressed at rest when larger than [`COMPRESS_ABOVE`] bytes ([`super::compress`]).
//! The SQL helpers take a connection so that the operations on [`Db`] can group them in one
//! transaction.

use sqlx::AnyConnection;

use super::chunks;
use super::compress::{compress, decompress};
use super::fence::Lease;
use super::{Db, StorageError};
use crate::run::Sample;

/// Blobs larger than this (bytes) are compressed at rest.
pub const COMPRESS_ABOVE: usize = 16 * 1024;

/// Downloadable fields of a snapshot or deposit, in storage order.
pub const FIELD_NAMES: [&str; 4] = ["h", "u", "v", "static"];

/// What a blob belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlobKind {
    Snapshot(i64),
    Deposit,
    /// The peak fields of a finished run ([`crate::run::PEAK_FIELD_NAMES`]).
    Peak,
    Solid,
}

impl BlobKind {
    fn key(self) -> (&'static str, i64) {
        match self {
            BlobKind::Snapshot(i) => ("snapshot", i),
            BlobKind::Deposit => ("deposit", 0),
            BlobKind::Peak => ("peak", 0),
            BlobKind::Solid => ("solid", 0),
        }
    }
}

/// One stored array.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldBlob {
    pub rows: i64,
    pub cols: i64,
    pub compressed: bool,
    pub raw_len: i64,
    pub data: Vec<u8>,
}

impl FieldBlob {
    /// Packs raw bytes, compressing them when large (and only if that makes them smaller).
    pub fn pack(raw: Vec<u8>, rows: usize, cols: usize) -> FieldBlob {
        let raw_len = raw.len() as i64;
        let (compressed, data) = if raw.len() > COMPRESS_ABOVE {
            let packed = compress(&raw);
            if packed.len() < raw.len() {
                (true, packed)
            } else {
                (false, raw)
            }
        } else {
            (false, raw)
        };
        FieldBlob {
            rows: rows as i64,
            cols: cols as i64,
            compressed,
            raw_len,
            data,
        }
    }

    /// The raw bytes.
    pub fn unpack(self) -> Result<Vec<u8>, StorageError> {
        let raw = if self.compressed {
            decompress(&self.data)?
        } else {
            self.data
        };
        if raw.len() as i64 != self.raw_len {
            return Err(StorageError::Corrupt(format!(
                "stored blob has {} bytes, expected {}",
                raw.len(),
                self.raw_len
            )));
        }
        Ok(raw)
    }

    /// The values of an f32 field.
    pub fn into_f32(self) -> Result<Vec<f32>, StorageError> {
        Ok(self
            .unpack()?
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect())
    }

    /// The solid mask.
    pub fn into_mask(self) -> Result<Vec<bool>, StorageError> {
        Ok(self.unpack()?.into_iter().map(|b| b != 0).collect())
    }
}

/// A stored array's raw bytes (little-endian f32, or the mask's bytes) as a stream.
pub struct FieldStream {
    pub rows: i64,
    pub cols: i64,
    pub raw_len: u64,
    pub bytes: futures_util::stream::BoxStream<'static, Result<bytes::Bytes, StorageError>>,
}

/// Stores one array: in `blobs.data` when small, else in pieces ([`chunks`]).
pub(super) async fn put_blob(
    conn: &mut AnyConnection,
    job_seq: i64,
    kind: BlobKind,
    field: &str,
    blob: &FieldBlob,
) -> sqlx::Result<()> {
    let (kind, idx) = kind.key();
    let pieces = chunks::put(conn, (job_seq, kind, idx, field), &blob.data).await?;
    let data: &[u8] = if pieces > 0 { &[] } else { &blob.data };
    sqlx::query(
        "INSERT INTO blobs (job_seq, kind, idx, field, rows, cols, compressed, raw_len, data, chunks) \
         VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10) \
         ON CONFLICT (job_seq, kind, idx, field) DO UPDATE SET rows = excluded.rows, cols = excluded.cols, \
         compressed = excluded.compressed, raw_len = excluded.raw_len, data = excluded.data, chunks = excluded.chunks",
    )
    .bind(job_seq)
    .bind(kind)
    .bind(idx)
    .bind(field)
    .bind(blob.rows)
    .bind(blob.cols)
    .bind(i64::from(blob.compressed))
    .bind(blob.raw_len)
    .bind(data)
    .bind(pieces)
    .execute(conn)
    .await?;
    Ok(())
}

/// Time-series samples as stored: one JSON object each.
pub(super) fn sample_rows(samples: &[Sample]) -> Result<Vec<String>, StorageError> {
    samples
        .iter()
        .map(|s| serde_json::to_string(s).map_err(|e| StorageError::Corrupt(e.to_string())))
        .collect()
}

/// Writes time-series samples (JSON objects) starting at index `start`.
pub(super) async fn put_samples(
    conn: &mut AnyConnection,
    job_seq: i64,
    start: usize,
    samples: &[String],
) -> sqlx::Result<()> {
    for (i, sample) in samples.iter().enumerate() {
        sqlx::query(
            "INSERT INTO samples (job_seq, idx, data) VALUES ($1, $2, $3) \
             ON CONFLICT (job_seq, idx) DO UPDATE SET data = excluded.data",
        )
        .bind(job_seq)
        .bind((start + i) as i64)
        .bind(sample)
        .execute(&mut *conn)
        .await?;
    }
    Ok(())
}

/// Replaces the whole time series of a job.
pub(super) async fn replace_samples(
    conn: &mut AnyConnection,
    job_seq: i64,
    samples: &[String],
) -> sqlx::Result<()> {
    sqlx::query("DELETE FROM samples WHERE job_seq = $1")
        .bind(job_seq)
        .execute(&mut *conn)
        .await?;
    put_samples(conn, job_seq, 0, samples).await
}

/// Deletes everything stored for a job besides its row: blobs, snapshots, samples and
/// checkpoint.
pub(super) async fn delete_job_data(conn: &mut AnyConnection, job_seq: i64) -> sqlx::Result<()> {
    for sql in [
        "DELETE FROM blobs WHERE job_seq = $1",
        "DELETE FROM blob_chunks WHERE job_seq = $1",
        "DELETE FROM field_patches WHERE job_seq = $1",
        "DELETE FROM snapshots WHERE job_seq = $1",
        "DELETE FROM samples WHERE job_seq = $1",
        "DELETE FROM checkpoints WHERE job_seq = $1",
    ] {
        sqlx::query(sql).bind(job_seq).execute(&mut *conn).await?;
    }
    Ok(())
}

impl Db {
    /// Removes everything a job stored besides its row (a fresh start).
    pub async fn reset_job(&self, lease: &Lease) -> Result<(), StorageError> {
        let mut tx = self.write_tx().await?;
        lease.check(&mut tx).await?;
        delete_job_data(&mut tx, lease.seq).await?;
        tx.commit().await?;
        Ok(())
    }

    /// One stored array's row: the blob (its bytes when in one row) and its number of
    /// pieces.
    async fn blob_row(
        &self,
        job_seq: i64,
        kind: BlobKind,
        field: &str,
    ) -> Result<Option<(FieldBlob, i64)>, StorageError> {
        let (kind, idx) = kind.key();
        let row: Option<(i64, i64, i64, i64, Vec<u8>, i64)> = sqlx::query_as(
            "SELECT rows, cols, compressed, raw_len, data, chunks FROM blobs \
             WHERE job_seq = $1 AND kind = $2 AND idx = $3 AND field = $4",
        )
        .bind(job_seq)
        .bind(kind)
        .bind(idx)
        .bind(field)
        .fetch_optional(&self.pool)
        .await?;
        Ok(row.map(|(rows, cols, compressed, raw_len, data, pieces)| {
            let blob = FieldBlob {
                rows,
                cols,
                compressed: compressed != 0,
                raw_len,
                data,
            };
            (blob, pieces)
        }))
    }

    /// One stored array, whole, if present.
    pub async fn field_blob(
        &self,
        job_seq: i64,
        kind: BlobKind,
        field: &str,
    ) -> Result<Option<FieldBlob>, StorageError> {
        let Some((mut blob, pieces)) = self.blob_row(job_seq, kind, field).await? else {
            return Ok(None);
        };
        if pieces > 0 {
            let (k, idx) = kind.key();
            blob.data = chunks::joined(&self.pool, (job_seq, k, idx, field), pieces).await?;
        }
        Ok(Some(blob))
    }

    /// One stored array's raw bytes as a stream of pieces, if present: read from the
    /// database and decompressed a piece at a time (a download's memory stays small
    /// whatever the field's size and however slowly it is read).
    pub async fn field_stream(
        &self,
        job_seq: i64,
        kind: BlobKind,
        field: &str,
    ) -> Result<Option<FieldStream>, StorageError> {
        let Some((blob, pieces)) = self.blob_row(job_seq, kind, field).await? else {
            return Ok(None);
        };
        let (k, idx) = kind.key();
        let source = match pieces {
            0 => chunks::Source::Whole(blob.data),
            n => chunks::Source::Pieces {
                pool: self.pool.clone(),
                key: (job_seq, k, idx, field.to_string()),
                n,
            },
        };
        Ok(Some(FieldStream {
            rows: blob.rows,
            cols: blob.cols,
            raw_len: blob.raw_len as u64,
            bytes: chunks::decoded(source, blob.compressed, blob.raw_len as u64),
        }))
    }

    /// Stored snapshots of a job: (index, simulated time), in index order.
    pub async fn list_snapshots(&self, job_seq: i64) -> Result<Vec<(i64, f64)>, StorageError> {
        sqlx::query_as("SELECT idx, time_s FROM snapshots WHERE job_seq = $1 ORDER BY idx")
            .bind(job_seq)
            .fetch_all(&self.pool)
            .await
            .map_err(StorageError::from)
    }

    /// Whether snapshot `idx` exists.
    pub async fn snapshot_exists(&self, job_seq: i64, idx: i64) -> Result<bool, StorageError> {
        let row: Option<(i64,)> =
            sqlx::query_as("SELECT idx FROM snapshots WHERE job_seq = $1 AND idx = $2")
                .bind(job_seq)
                .bind(idx)
                .fetch_optional(&self.pool)
                .await?;
        Ok(row.is_some())
    }

    /// The time series of a job (JSON objects), in order.
    pub async fn samples(&self, job_seq: i64) -> Result<Vec<String>, StorageError> {
        let rows: Vec<(String,)> =
            sqlx::query_as("SELECT data FROM samples WHERE job_seq = $1 ORDER BY idx")
                .bind(job_seq)
                .fetch_all(&self.pool)
                .await?;
        Ok(rows.into_iter().map(|(s,)| s).collect())
    }
}
