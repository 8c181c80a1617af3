//! Content negotiation on the `Accept` header (RFC 9110 §12.5.1): q-values, `type/*` and
//! `*/*` wildcards; without an `Accept` header the first offered type wins.

use axum::http::{HeaderMap, header};

use crate::api::error::ApiError;

/// Media types of field downloads, the default first.
pub const NPY: &str = "application/x-npy";
pub const RAW: &str = "application/octet-stream";
pub const PNG: &str = "image/png";
/// ESRI ASCII grid: plain text, shown by a browser and read by GIS tools.
pub const ASC: &str = "text/plain";
/// GeoTIFF (OGC 19-008r4 media type).
pub const TIFF: &str = "image/tiff; application=geotiff";
/// NumPy `.npz`: a zip of `.npy` entries.
pub const NPZ: &str = "application/zip";
pub const FIELD_TYPES: [&str; 6] = [NPY, RAW, PNG, ASC, TIFF, NPZ];
/// Short names of the field media types (the `f` query parameter and file extensions).
const FIELD_FORMATS: [(&str, &str); 6] = [
    ("npy", NPY),
    ("f32", RAW),
    ("png", PNG),
    ("asc", ASC),
    ("tiff", TIFF),
    ("npz", NPZ),
];

pub const JSON: &str = "application/json";
pub const CSV: &str = "text/csv";
/// An Excel workbook (Office Open XML spreadsheet).
pub const XLSX: &str = "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet";

/// The offered type the client prefers, or 406.
pub fn choose(headers: &HeaderMap, offered: &[&'static str]) -> Result<&'static str, ApiError> {
    let accept = headers
        .get_all(header::ACCEPT)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .collect::<Vec<_>>()
        .join(",");
    preferred(&accept, offered).ok_or_else(|| {
        ApiError::NotAcceptable(format!(
            "this resource is available as {}",
            offered.join(", ")
        ))
    })
}

/// `f=json` (or no `f`): the only format of the JSON documents.
pub fn json_only(f: Option<&str>) -> Result<(), ApiError> {
    match f {
        None | Some("json") => Ok(()),
        Some(_) => Err(ApiError::BadRequest(
            "f: this resource is offered as json only".into(),
        )),
    }
}

/// The short name of a field media type.
pub fn field_format(media: &str) -> Option<&'static str> {
    FIELD_FORMATS
        .iter()
        .find(|(_, m)| *m == media)
        .map(|(f, _)| *f)
}

/// The field media type `f` names (the query parameter, which overrides `Accept`), or the one
/// the `Accept` header prefers.
pub fn choose_field(f: Option<&str>, headers: &HeaderMap) -> Result<&'static str, ApiError> {
    let Some(f) = f else {
        return choose(headers, &FIELD_TYPES);
    };
    FIELD_FORMATS
        .iter()
        .find(|(name, _)| *name == f)
        .map(|(_, media)| *media)
        .ok_or_else(|| {
            let names: Vec<&str> = FIELD_FORMATS.iter().map(|(n, _)| *n).collect();
            ApiError::BadRequest(format!("f must be one of {}", names.join(", ")))
        })
}

/// The offered type with the highest quality in `accept` (ties: the earlier offered type).
pub fn preferred(accept: &str, offered: &[&'static str]) -> Option<&'static str> {
    if accept.trim().is_empty() {
        return offered.first().copied();
    }
    let ranges: Vec<(String, f32)> = accept.split(',').filter_map(parse_range).collect();
    let mut best: Option<(&'static str, f32)> = None;
    for &candidate in offered {
        // The most specific matching range decides the candidate's quality.
        let q = ranges
            .iter()
            .filter_map(|(range, q)| specificity(range, candidate).map(|s| (s, *q)))
            .max_by_key(|(s, _)| *s)
            .map(|(_, q)| q);
        if let Some(q) = q.filter(|q| *q > 0.0)
            && best.is_none_or(|(_, bq)| q > bq)
        {
            best = Some((candidate, q));
        }
    }
    best.map(|(t, _)| t)
}

/// `(media range, q)` of one Accept element.
fn parse_range(element: &str) -> Option<(String, f32)> {
    let mut parts = element.split(';');
    let range = parts.next()?.trim().to_ascii_lowercase();
    if range.is_empty() {
        return None;
    }
    let mut q = 1.0;
    for p in parts {
        if let Some((k, v)) = p.split_once('=')
            && k.trim().eq_ignore_ascii_case("q")
        {
            q = v.trim().parse().unwrap_or(0.0);
        }
    }
    Some((range, q))
}

/// How specifically `range` matches `media_type` (its parameters aside: `image/tiff` asks
/// for the GeoTIFF): 2 exact, 1 `type/*`, 0 `*/*`.
fn specificity(range: &str, media_type: &str) -> Option<u8> {
    let media_type = media_type.split(';').next().unwrap_or(media_type).trim();
    if range == media_type {
        return Some(2);
    }
    if range == "*/*" || range == "*" {
        return Some(0);
    }
    let (rt, rs) = range.split_once('/')?;
    let (mt, _) = media_type.split_once('/')?;
    (rs == "*" && rt == mt).then_some(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_the_first_offer() {
        assert_eq!(preferred("", &FIELD_TYPES), Some(NPY));
        assert_eq!(preferred("*/*", &FIELD_TYPES), Some(NPY));
    }

    #[test]
    fn exact_and_wildcards() {
        assert_eq!(preferred("image/png", &FIELD_TYPES), Some(PNG));
        assert_eq!(preferred("image/*", &FIELD_TYPES), Some(PNG));
        assert_eq!(
            preferred("text/html,image/avif,image/webp,*/*;q=0.8", &FIELD_TYPES),
            Some(NPY)
        );
        assert_eq!(
            preferred(
                "application/octet-stream;q=0.9, application/x-npy;q=0.5",
                &FIELD_TYPES
            ),
            Some(RAW)
        );
        assert_eq!(preferred("text/csv", &[JSON, CSV]), Some(CSV));
        assert_eq!(preferred("image/tiff", &FIELD_TYPES), Some(TIFF));
        assert_eq!(
            preferred("image/tiff; application=geotiff", &FIELD_TYPES),
            Some(TIFF)
        );
        assert_eq!(preferred("text/plain", &FIELD_TYPES), Some(ASC));
        assert_eq!(preferred("application/zip", &FIELD_TYPES), Some(NPZ));
    }

    #[test]
    fn refusals() {
        assert_eq!(preferred("text/html", &FIELD_TYPES), None);
        assert_eq!(preferred("image/png;q=0, */*;q=0", &FIELD_TYPES), None);
        assert_eq!(
            preferred("*/*, application/x-npy;q=0", &FIELD_TYPES),
            Some(RAW)
        );
    }
}
