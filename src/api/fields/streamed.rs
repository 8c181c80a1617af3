//! Field downloads streamed (issue 15.6, 31.2). NPY, raw f32 and GeoTIFF bodies are the
//! stored little-endian bytes after a head (NPY's preamble; the GeoTIFF head of
//! [`encodings::geotiff_stream`], whose strips point at the stored rows), so they are sent as
//! storage decodes them, a piece at a time ([`crate::storage::FieldStream`]), never whole in
//! memory. An ESRI ASCII grid goes north first, the reverse of the stored order: its
//! downloads share the field decoded once ([`crate::api::fields::whole`]) and each formats its text
//! a piece at a time, off the async runtime. Pictures and `.npz` are encoded whole
//! (`downloads.rs`), bounded in number.
//!
//! A client that stops reading holds its response's current piece only, and its connection
//! is dropped after the idle timeout ([`crate::app`]).

use axum::body::Body;
use axum::response::Response;
use bytes::Bytes;
use futures_util::StreamExt;

use crate::api::AppState;
use crate::api::error::ApiError;
use crate::api::fields::response::field_response;
use crate::api::fields::stored;
use crate::api::negotiate::{ASC, NPY, RAW, TIFF};
use crate::encodings::{self, Grid, esri_ascii, geotiff_stream::geotiff_head};
use crate::storage::BlobKind;

/// The download of a stored field as NPY, raw f32 or GeoTIFF (`media`), named `name`,
/// streamed.
pub(super) async fn download(
    state: &AppState,
    seq: i64,
    kind: BlobKind,
    field: &str,
    media: &'static str,
    name: &str,
) -> Result<Response, ApiError> {
    debug_assert!(
        [NPY, RAW, TIFF].contains(&media),
        "only NPY, raw f32 and GeoTIFF stream from storage"
    );
    let (stored, rows, cols) = stored::f32_stream(state, seq, kind, field).await?;
    let scenario = stored::scenario(state, seq).await?;
    let d = &scenario.domain;
    let grid = Grid::of_domain(rows, cols, d.length_m, d.width_m);
    let header = match media {
        NPY => Bytes::from(encodings::npy_f32_preamble(rows, cols)),
        TIFF => Bytes::from(geotiff_head(&grid).map_err(anyhow::Error::from)?),
        _ => Bytes::new(),
    };
    let body = futures_util::stream::once(async move { Ok(header) })
        .chain(stored.bytes)
        .map(|piece| {
            piece.inspect_err(|e| tracing::warn!(error = %e, "a field download broke off"))
        });
    field_response(Body::from_stream(body), media, &grid, name)
}

/// Values of an ESRI ASCII grid formatted per piece of its body (about 80 KiB of text).
const ASCII_PIECE_VALUES: usize = 8192;

/// The download of a stored field as an ESRI ASCII grid, named `name`: the field decoded
/// once for all its concurrent downloads, each body formatted a few rows at a time.
pub(super) async fn ascii(
    state: &AppState,
    seq: i64,
    kind: BlobKind,
    field: &str,
    name: &str,
) -> Result<Response, ApiError> {
    let shared = state.whole_fields().shared(state, seq, kind, field).await?;
    let decoded = shared
        .get()
        .ok_or_else(|| anyhow::anyhow!("field not decoded"))?;
    let grid = decoded.grid;
    let header = Bytes::from(esri_ascii::esri_ascii_header(&grid));
    let rows_per_piece = (ASCII_PIECE_VALUES / grid.cols.max(1)).max(1);
    // From the last stored row (the file's first line) down.
    let pieces = futures_util::stream::unfold(grid.rows, move |end| {
        let shared = shared.clone();
        async move {
            if end == 0 {
                return None;
            }
            let start = end.saturating_sub(rows_per_piece);
            let text = tokio::task::spawn_blocking(move || {
                let d = shared.get().expect("decoded before streaming");
                esri_ascii::esri_ascii_rows(&d.values, &d.grid, start..end)
            })
            .await
            .map(Bytes::from)
            .map_err(std::io::Error::other);
            Some((text, start))
        }
    });
    let body = futures_util::stream::once(async move { Ok(header) }).chain(pieces);
    field_response(Body::from_stream(body), ASC, &grid, name)
}
