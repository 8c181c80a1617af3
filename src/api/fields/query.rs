//! The query of a field download: `f` (the media type, overriding `Accept`) and, for PNG
//! pictures, `style` (`figure`, the default, or `bare`), `vmin`/`vmax` (a fixed colour
//! range, so that pictures compare) and `scale` (pixels a cell); `grid` (`base`, the default,
//! or `finest`: the uniform finest grid of a refined run, issue 29) for every format. Values are parsed here, not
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
    grid: Option<String>,
}

/// Which grid a download gives a field on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GridChoice {
    /// The base grid (under a refinement patch: the average of its fine cells): the bytes
    /// every download gave before refinement.
    #[default]
    Base,
    /// The uniform finest grid: each patch's fine cells, each base cell elsewhere copied
    /// into its ratio² fine cells; the base grid for a uniform run.
    Finest,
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
    /// The grid asked for, or 400 naming `grid`.
    pub fn grid(&self) -> Result<GridChoice, ApiError> {
        match self.grid.as_deref() {
            None | Some("base") => Ok(GridChoice::Base),
            Some("finest") => Ok(GridChoice::Finest),
            Some(other) => Err(ApiError::BadRequest(format!(
                "grid must be base or finest, not {other:?}"
            ))),
        }
    }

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
        for g in ["fine", "BASE", ""] {
            match query(&[("grid", g)]).grid() {
                Err(ApiError::BadRequest(m)) => assert!(m.starts_with("grid must be"), "{m}"),
                other => panic!("grid={g:?} accepted: {other:?}"),
            }
        }
        assert_eq!(query(&[]).grid().unwrap(), GridChoice::Base);
        assert_eq!(query(&[("grid", "base")]).grid().unwrap(), GridChoice::Base);
        assert_eq!(
            query(&[("grid", "finest")]).grid().unwrap(),
            GridChoice::Finest
        );
    }
}
