//! Field downloads streamed from storage (issue 15.6): NPY and raw f32 bodies are the stored
//! little-endian bytes (after an NPY header), so they are sent as storage decodes them, a
//! piece at a time ([`crate::storage::FieldStream`]), never whole in memory. Pictures and the
//! GIS formats need the whole field and are encoded whole (`downloads.rs`).
//!
//! A client that stops reading holds its response's current piece only, and its connection
//! is dropped after the idle timeout ([`crate::app`]).

use axum::body::Body;
use axum::response::Response;
use bytes::Bytes;
use futures_util::StreamExt;

use super::AppState;
use super::downloads::EncodedField;
use super::error::ApiError;
use super::negotiate::{NPY, RAW};
use crate::encodings;
use crate::scenario::Scenario;
use crate::storage::BlobKind;

/// The scenario a job stored (its grid sizes the fields).
pub(super) async fn stored_scenario(state: &AppState, seq: i64) -> Result<Scenario, ApiError> {
    Ok(state
        .db()
        .job_scenario(seq)
        .await?
        .and_then(|s| serde_json::from_str(&s).ok())
        .ok_or_else(|| anyhow::anyhow!("the job's scenario is unreadable"))?)
}

/// The download of a stored field as NPY or raw f32 (`media`), named `name`, streamed.
pub(super) async fn download(
    state: &AppState,
    seq: i64,
    kind: BlobKind,
    field: &str,
    media: &'static str,
    name: &str,
) -> Result<Response, ApiError> {
    debug_assert!(media == NPY || media == RAW, "only NPY and raw f32 stream");
    let gone = || ApiError::NotFound(format!("field {field} is no longer stored"));
    let stored = state
        .db()
        .field_stream(seq, kind, field)
        .await?
        .ok_or_else(gone)?;
    let (rows, cols) = (stored.rows as usize, stored.cols as usize);
    if stored.raw_len != 4 * (rows * cols) as u64 {
        return Err(anyhow::anyhow!(
            "stored field has {} bytes, expected 4 × {rows} × {cols}",
            stored.raw_len
        )
        .into());
    }
    let scenario = stored_scenario(state, seq).await?;
    let header = match media {
        NPY => Bytes::from(encodings::npy_f32_preamble(rows, cols)),
        _ => Bytes::new(),
    };
    let body = futures_util::stream::once(async move { Ok(header) })
        .chain(stored.bytes)
        .map(|piece| {
            piece.inspect_err(|e| tracing::warn!(error = %e, "a field download broke off"))
        });
    EncodedField::described(media, rows, cols, &scenario).respond(Body::from_stream(body), name)
}
