//! The response of a field download: its body (a whole field sent in chunks, or pieces as
//! storage decodes them) and its headers.

use std::convert::Infallible;

use axum::body::Body;
use axum::http::{HeaderValue, header};
use axum::response::Response;
use bytes::Bytes;
use tokio::sync::OwnedSemaphorePermit;

use crate::api::error::ApiError;
use crate::api::negotiate::{self, PNG};
use crate::encodings::Grid;

/// Download bodies are sent in chunks of this size.
const CHUNK: usize = 64 * 1024;

/// A download of `body` (a field's bytes however they come), named `name` (plus the media
/// type's extension), with the field's headers: its shape, type and grid. A picture is shown
/// in place (`inline`), other formats saved.
pub fn field_response(
    body: Body,
    media: &'static str,
    grid: &Grid,
    name: &str,
) -> Result<Response, ApiError> {
    let extension = negotiate::field_format(media).unwrap_or("bin");
    let mut response = Response::new(body);
    let h = response.headers_mut();
    let value = |s: String| HeaderValue::from_str(&s).map_err(anyhow::Error::from);
    let disposition = if media == PNG { "inline" } else { "attachment" };
    h.insert(header::CONTENT_TYPE, HeaderValue::from_static(media));
    h.insert(
        header::CONTENT_DISPOSITION,
        value(format!("{disposition}; filename=\"{name}.{extension}\""))?,
    );
    h.insert(
        "x-array-shape",
        value(format!("{},{}", grid.rows, grid.cols))?,
    );
    h.insert("x-array-dtype", HeaderValue::from_static("<f4"));
    h.insert("x-grid-spacing", value(format!("{},{}", grid.dx, grid.dy))?);
    let (x0, y0) = (grid.x_min + 0.5 * grid.dx, grid.y_min + 0.5 * grid.dy);
    h.insert("x-grid-origin", value(format!("{x0},{y0}"))?);
    h.insert(header::VARY, HeaderValue::from_static("accept"));
    Ok(response)
}

/// A body that streams `bytes` in [`CHUNK`]-sized pieces, holding `permit` until it has
/// been sent or dropped.
pub fn stream(bytes: Bytes, permit: Option<OwnedSemaphorePermit>) -> Body {
    let pieces = (0..bytes.len()).step_by(CHUNK).map(move |start| {
        let _held = &permit;
        Ok::<_, Infallible>(bytes.slice(start..(start + CHUNK).min(bytes.len())))
    });
    Body::from_stream(futures_util::stream::iter(pieces))
}
