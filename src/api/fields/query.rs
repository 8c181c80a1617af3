//! The query of a field download: `f` (the media type, overriding `Accept`) and, for PNG
//! pictures, `style` (`figure`, the default, or `bare`), `vmin`/`vmax` (a fixed colour
//! range, so that pictures compare) and `scale` (pixels a cell). Values are parsed here, not
//! by serde, so that every refusal names its parameter.

use serde::Deserialize;

use crate::api::error::ApiError;
use crate::encodings::figure::{CellSize, MAX_CELL_PX};

/// The raw query; `field` is the deposit route's (a snapshot names its field in the path).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldQuery {
    pub field: Option<String>,
    pub f: Option<String>,
    vmin: Option<String>,
    vmax: Option<String>,
    scale: Option<String>,
    style: Option<String>,
}

/// How a PNG is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Style {
    /// For readers: axes, colour bar, title, outline ([`crate::encodings::figure`]).
    #[default]
    Figure,
    /// For programs: one pixel (or `scale` × `scale` pixels) a cell, nothing else.
    Bare,
}

/// The picture options of a download, checked (a non-PNG download ignores them).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PictureOptions {
    pub style: Style,
    pub vmin: Option<f32>,
    pub vmax: Option<f32>,
    pub cell: Option<u32>,
}

impl PictureOptions {
    pub fn cell_size(&self) -> CellSize {
        self.cell.map_or(CellSize::Auto, CellSize::Pixels)
    }
}

impl FieldQuery {
    /// The picture options, or 400 naming the first bad parameter.
    pub fn picture(&self) -> Result<PictureOptions, ApiError> {
        let style = match self.style.as_deref() {
            None | Some("figure") => Style::Figure,
            Some("bare") => Style::Bare,
            Some(other) => {
                return Err(ApiError::BadRequest(format!(
                    "style must be figure or bare, not {other:?}"
                )));
            }
        };
        let vmin = finite("vmin", self.vmin.as_deref())?;
        let vmax = finite("vmax", self.vmax.as_deref())?;
        if let (Some(lo), Some(hi)) = (vmin, vmax)
            && lo >= hi
        {
            return Err(ApiError::BadRequest(format!(
                "vmin ({lo}) must be below vmax ({hi})"
            )));
        }
        let cell = match self.scale.as_deref() {
            None => None,
            Some(s) => Some(
                s.parse::<u32>()
                    .ok()
                    .filter(|n| (1..=MAX_CELL_PX).contains(n))
                    .ok_or_else(|| {
                        ApiError::BadRequest(format!(
                            "scale must be a whole number of pixels a cell from 1 to \
                             {MAX_CELL_PX}, not {s:?}"
                        ))
                    })?,
            ),
        };
        Ok(PictureOptions {
            style,
            vmin,
            vmax,
            cell,
        })
    }
}

/// A finite number that fits f32 (the fields' precision), or 400 naming `name`: as not a
/// finite number, or, finite, as out of the range of f32.
fn finite(name: &str, raw: Option<&str>) -> Result<Option<f32>, ApiError> {
    let Some(raw) = raw else { return Ok(None) };
    let value = raw
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| {
            ApiError::BadRequest(format!("{name} must be a finite number, not {raw:?}"))
        })?;
    if value.abs() > f64::from(f32::MAX) {
        return Err(ApiError::BadRequest(format!(
            "{name} = {raw} is out of range: the fields are f32, so |{name}| must be at most {:e}",
            f32::MAX
        )));
    }
    Ok(Some(value as f32))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn query(pairs: &[(&str, &str)]) -> FieldQuery {
        let text: Vec<String> = pairs.iter().map(|(k, v)| format!("{k}={v}")).collect();
        serde_urlencoded_like(&text.join("&"))
    }

    /// Parses `a=b&c=d` into a FieldQuery the way the extractor does.
    fn serde_urlencoded_like(q: &str) -> FieldQuery {
        let value: serde_json::Map<String, serde_json::Value> = q
            .split('&')
            .filter_map(|kv| kv.split_once('='))
            .map(|(k, v)| (k.to_string(), serde_json::Value::String(v.to_string())))
            .collect();
        serde_json::from_value(serde_json::Value::Object(value)).unwrap()
    }

    fn refusal(pairs: &[(&str, &str)]) -> String {
        match query(pairs).picture() {
            Err(ApiError::BadRequest(m)) => m,
            other => panic!("{pairs:?} accepted: {other:?}"),
        }
    }

    #[test]
    fn good_options_parse() {
        let o = query(&[
            ("vmin", "0"),
            ("vmax", "0.02"),
            ("scale", "4"),
            ("style", "bare"),
        ])
        .picture()
        .unwrap();
        assert_eq!(o.style, Style::Bare);
        assert_eq!((o.vmin, o.vmax, o.cell), (Some(0.0), Some(0.02), Some(4)));
        assert_eq!(query(&[]).picture().unwrap(), PictureOptions::default());
    }

    #[test]
    fn bad_options_name_their_parameter() {
        assert!(refusal(&[("vmin", "NaN")]).starts_with("vmin"));
        assert!(refusal(&[("vmax", "inf")]).starts_with("vmax"));
        assert!(refusal(&[("vmax", "1e39")]).starts_with("vmax = 1e39 is out of range"));
        let range = refusal(&[("vmin", "-1e308"), ("vmax", "1e308")]);
        assert!(
            range.starts_with("vmin = -1e308 is out of range"),
            "{range}"
        );
        assert!(refusal(&[("vmin", "2"), ("vmax", "1")]).starts_with("vmin (2)"));
        assert!(refusal(&[("vmin", "1"), ("vmax", "1")]).contains("below vmax"));
        for s in ["0", "17", "-1", "2.5", "x"] {
            assert!(refusal(&[("scale", s)]).starts_with("scale"), "{s}");
        }
        assert!(refusal(&[("style", "fancy")]).starts_with("style"));
    }
}
