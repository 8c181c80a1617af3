//! Large blobs in pieces: a blob's stored bytes (zlib or raw) longer than [`CHUNK_BYTES`] go
//! to `blob_chunks` rows of at most that size, and a download streams them: one piece read
//! from the database at a time, decoded in [`PIECE_BYTES`] steps, so that a response holds a
//! few hundred KiB whatever the field's size and however slowly its client reads. Blobs with
//! `chunks = 0` keep their bytes in `blobs.data` (small ones, and those stored before the
//! pieces existed).

use bytes::Bytes;
use futures_util::stream::{self, BoxStream, StreamExt};
use sqlx::{AnyConnection, AnyPool};

use super::StorageError;

/// Largest piece stored in one `blob_chunks` row.
pub const CHUNK_BYTES: usize = 256 * 1024;
/// Largest piece of decoded bytes a stream yields.
pub const PIECE_BYTES: usize = 64 * 1024;

/// The key of a blob: (job_seq, kind, idx, field).
pub type BlobKey<'a> = (i64, &'static str, i64, &'a str);

/// Stores `data` as pieces of `key` (replacing any), returning how many; nothing and 0 when
/// it fits one row.
pub(super) async fn put(
    conn: &mut AnyConnection,
    key: BlobKey<'_>,
    data: &[u8],
) -> sqlx::Result<i64> {
    let (job_seq, kind, idx, field) = key;
    sqlx::query(
        "DELETE FROM blob_chunks WHERE job_seq = $1 AND kind = $2 AND idx = $3 AND field = $4",
    )
    .bind(job_seq)
    .bind(kind)
    .bind(idx)
    .bind(field)
    .execute(&mut *conn)
    .await?;
    if data.len() <= CHUNK_BYTES {
        return Ok(0);
    }
    let mut n = 0;
    for piece in data.chunks(CHUNK_BYTES) {
        sqlx::query(
            "INSERT INTO blob_chunks (job_seq, kind, idx, field, chunk, data) VALUES ($1, $2, $3, $4, $5, $6)",
        )
        .bind(job_seq)
        .bind(kind)
        .bind(idx)
        .bind(field)
        .bind(n)
        .bind(piece)
        .execute(&mut *conn)
        .await?;
        n += 1;
    }
    Ok(n)
}

/// Piece `chunk` of blob `key`.
async fn piece(pool: &AnyPool, key: BlobKey<'_>, chunk: i64) -> Result<Vec<u8>, StorageError> {
    let (job_seq, kind, idx, field) = key;
    let row: Option<(Vec<u8>,)> = sqlx::query_as(
        "SELECT data FROM blob_chunks WHERE job_seq = $1 AND kind = $2 AND idx = $3 AND field = $4 AND chunk = $5",
    )
    .bind(job_seq)
    .bind(kind)
    .bind(idx)
    .bind(field)
    .bind(chunk)
    .fetch_optional(pool)
    .await?;
    row.map(|(d,)| d).ok_or_else(|| {
        StorageError::Corrupt(format!(
            "piece {chunk} of a blob is missing (removed while read$6)"
        ))
    })
}

/// All pieces of blob `key` joined (for the readers that need the whole blob).
pub(super) async fn joined(
    pool: &AnyPool,
    key: BlobKey<'_>,
    chunks: i64,
) -> Result<Vec<u8>, StorageError> {
    let mut out = Vec::new();
    for chunk in 0..chunks {
        out.extend_from_slice(&piece(pool, key, chunk).await?);
    }
    Ok(out)
}

/// Where a stream of stored bytes comes from.
pub(super) enum Source {
    /// The bytes of a one-row blob.
    Whole(Vec<u8>),
    /// `n` pieces of a blob, read one by one.
    Pieces {
        pool: AnyPool,
        key: (i64, &'static str, i64, String),
        n: i64,
    },
}

/// The stored bytes of a blob as a stream of pieces.
fn stored(source: Source) -> BoxStream<'static, Result<Vec<u8>, StorageError>> {
    match source {
        Source::Whole(data) => stream::once(async move { Ok(data) }).boxed(),
        Source::Pieces { pool, key, n } => stream::iter(0..n)
            .then(move |chunk| {
                let (pool, key) = (pool.clone(), key.clone());
                async move { piece(&pool, (key.0, key.1, key.2, &key.3), chunk).await }
            })
            .boxed(),
    }
}

/// A blob's stored bytes being decoded.
struct Decoding {
    input: BoxStream<'static, Result<Vec<u8>, StorageError>>,
    input_done: bool,
    inflate: Option<flate2::Decompress>,
    pending: Vec<u8>,
    at: usize,
    produced: u64,
    raw_len: u64,
    done: bool,
}

fn corrupt(what: impl std::fmt::Display) -> StorageError {
    StorageError::Corrupt(what.to_string())
}

impl Decoding {
    /// Decodes up to [`PIECE_BYTES`] of the pending input (once the input has ended, drains
    /// the inflater); `None` when that made no progress.
    fn step(&mut self) -> Result<Option<Vec<u8>>, StorageError> {
        let rest = &self.pending[self.at..];
        let (piece, used) = match &mut self.inflate {
            None => {
                let n = rest.len().min(PIECE_BYTES);
                (rest[..n].to_vec(), n)
            }
            Some(z) => {
                let flush = match self.input_done {
                    true => flate2::FlushDecompress::Finish,
                    false => flate2::FlushDecompress::None,
                };
                let mut out = Vec::with_capacity(PIECE_BYTES);
                let before = z.total_in();
                z.decompress_vec(rest, &mut out, flush)
                    .map_err(|e| corrupt(format!("decompression failed: {e}")))?;
                (out, (z.total_in() - before) as usize)
            }
        };
        self.at += used;
        Ok((used > 0 || !piece.is_empty()).then_some(piece))
    }

    /// The next decoded piece, `None` at the end.
    async fn next(&mut self) -> Result<Option<Bytes>, StorageError> {
        while !self.done {
            let progress = self.step()?;
            match progress {
                Some(piece) if !piece.is_empty() => {
                    self.produced += piece.len() as u64;
                    if self.produced > self.raw_len {
                        return Err(corrupt(format!(
                            "stored blob has more than {} bytes",
                            self.raw_len
                        )));
                    }
                    return Ok(Some(Bytes::from(piece)));
                }
                Some(_) => {}
                None if self.input_done => {
                    if self.produced != self.raw_len {
                        return Err(corrupt(format!(
                            "stored blob has {} bytes, expected {}",
                            self.produced, self.raw_len
                        )));
                    }
                    self.done = true;
                }
                None if self.at < self.pending.len() => {
                    return Err(corrupt("stored blob has bytes after its zlib stream"));
                }
                None => match self.input.next().await {
                    Some(next) => (self.pending, self.at) = (next?, 0),
                    None => self.input_done = true,
                },
            }
        }
        Ok(None)
    }
}

/// The decoded bytes of a blob (`raw_len` of them) as a stream of pieces of at most
/// [`PIECE_BYTES`]; zlib is inflated as the stored pieces arrive. A length other than
/// `raw_len`, or bad zlib, ends the stream with [`StorageError::Corrupt`].
pub(super) fn decoded(
    source: Source,
    compressed: bool,
    raw_len: u64,
) -> BoxStream<'static, Result<Bytes, StorageError>> {
    let state = Decoding {
        input: stored(source),
        input_done: false,
        inflate: compressed.then(|| flate2::Decompress::new(true)),
        pending: Vec::new(),
        at: 0,
        produced: 0,
        raw_len,
        done: false,
    };
    stream::try_unfold(state, |mut s| async move {
        Ok(s.next().await?.map(|piece| (piece, s)))
    })
    .boxed()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::storage::compress::compress;

    async fn collect(
        source: Source,
        compressed: bool,
        raw_len: u64,
    ) -> Result<Vec<u8>, StorageError> {
        let mut out = Vec::new();
        let mut s = decoded(source, compressed, raw_len);
        while let Some(piece) = s.next().await {
            let piece = piece?;
            assert!(piece.len() <= PIECE_BYTES);
            out.extend_from_slice(&piece);
        }
        Ok(out)
    }

    #[tokio::test]
    async fn decodes_in_pieces() {
        let raw: Vec<u8> = (0..300_000u32)
            .flat_map(|i| (i % 1013).to_le_bytes())
            .collect();
        let n = raw.len() as u64;
        let z = compress(&raw);
        assert_eq!(
            collect(Source::Whole(z.clone()), true, n).await.unwrap(),
            raw
        );
        assert_eq!(
            collect(Source::Whole(raw.clone()), false, n).await.unwrap(),
            raw
        );
        assert!(matches!(
            collect(Source::Whole(z.clone()), true, n + 1).await,
            Err(StorageError::Corrupt(_))
        ));
        assert!(matches!(
            collect(Source::Whole(z[..z.len() / 2].to_vec()), true, n).await,
            Err(StorageError::Corrupt(_))
        ));
        assert!(
            collect(Source::Whole(b"not zlib".to_vec()), true, 8)
                .await
                .is_err()
        );
    }
}
