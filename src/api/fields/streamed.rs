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
use crate::encodings::esri_ascii::{self, AsciiLayout};
use crate::encodings::geotiff::FieldInfo;
use crate::encodings::{self, Grid, MapFrame, geotiff_stream::geotiff_head};
use crate::scenario::Scenario;
use crate::storage::BlobKind;

/// The map frame of a georeferenced scenario (its `georeference` on its slope).
pub(super) fn map_frame(scenario: &Scenario) -> Option<MapFrame> {
    scenario.georeference.map(|g| MapFrame {
        // Validation keeps the code within a GeoTIFF's SHORT.
        epsg: u16::try_from(g.epsg).unwrap_or(u16::MAX),
        slope_to_map: g.slope_to_map(scenario.zeta()),
    })
}

/// What a GeoTIFF of `field` of `kind` says of it: band description, unit, map frame.
pub(super) fn field_info(scenario: &Scenario, kind: BlobKind, field: &str) -> FieldInfo {
    let what = match kind {
        BlobKind::Snapshot(index) => format!("snapshot {index}"),
        BlobKind::Deposit if scenario.schedule.drain_start_s.is_some() => "final deposit".into(),
        BlobKind::Deposit => "final state".into(),
        BlobKind::Peak => "peak over the run".into(),
        BlobKind::Solid => "obstacles".into(),
    };
    FieldInfo::of_field(field, &what, map_frame(scenario))
}

/// The ESRI ASCII layout of a `grid` field of `scenario`: 406 for a rotated georeference
/// (the format cannot carry the rotation; the message points to the GeoTIFF).
pub(super) fn ascii_layout(scenario: &Scenario, grid: &Grid) -> Result<AsciiLayout, ApiError> {
    AsciiLayout::of(grid, map_frame(scenario).as_ref())
        .map_err(|e| ApiError::NotAcceptable(e.to_string()))
}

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
        TIFF => {
            let info = field_info(&scenario, kind, field);
            Bytes::from(geotiff_head(&grid, &info).map_err(anyhow::Error::from)?)
        }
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
    let scenario = stored::scenario(state, seq).await?;
    let d = &scenario.domain;
    // Refused before the field is decoded.
    ascii_layout(
        &scenario,
        &Grid::of_domain(d.cells_y, d.cells_x, d.length_m, d.width_m),
    )?;
    let shared = state.whole_fields().shared(state, seq, kind, field).await?;
    let decoded = shared
        .get()
        .ok_or_else(|| anyhow::anyhow!("field not decoded"))?;
    let grid = decoded.grid;
    let layout = ascii_layout(&scenario, &grid)?;
    let header = Bytes::from(esri_ascii::esri_ascii_header(&grid, &layout));
    let (lines, per_line) = layout.turn.shape(&grid);
    let lines_per_piece = (ASCII_PIECE_VALUES / per_line.max(1)).max(1);
    // The file's lines from the first (northernmost) on.
    let pieces = futures_util::stream::unfold(0, move |start| {
        let shared = shared.clone();
        async move {
            if start >= lines {
                return None;
            }
            let end = (start + lines_per_piece).min(lines);
            let text = tokio::task::spawn_blocking(move || {
                let d = shared.get().expect("decoded before streaming");
                esri_ascii::esri_ascii_lines(&d.values, &d.grid, layout.turn, start..end)
            })
            .await
            .map(Bytes::from)
            .map_err(std::io::Error::other);
            Some((text, end))
        }
    });
    let body = futures_util::stream::once(async move { Ok(header) }).chain(pieces);
    field_response(Body::from_stream(body), ASC, &grid, name)
}
