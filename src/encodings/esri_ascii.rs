//! ESRI ASCII grid (the "AAIGrid" of GDAL, ArcGIS's ASCII raster): a six-line header
//! (`ncols`, `nrows`, `xllcorner`, `yllcorner`, `cellsize`, `NODATA_value`) and the values
//! row by row, the first line the row of largest y ("north" up, as GIS tools draw it).
//!
//! Values are written in Rust's shortest round-trip form, so reading them back as f32 gives
//! exactly the stored numbers. Non-finite values are written as [`NODATA`]. The format has one
//! `cellsize`; for non-square cells the `dx`/`dy` header lines that GDAL reads (and writes
//! for such rasters) take its place, since stretching the cells would misplace the flow.
//!
//! With a georeference the grid is written in map coordinates when the slope's axes run
//! along the map's (azimuth 0, 90, 180 or 270°: the values reordered north up, the cells'
//! map extents in the header; a horizontal projection makes them oblong, dx cos ζ by dy). A
//! rotated slope is refused ([`Rotated`]): the format has no rotation, and a grid in the
//! local frame would pass for one in the CRS. The format has no CRS either: it is the
//! scenario's `georeference.epsg` (a `.prj` sidecar is not part of one download).

use std::fmt::Write;

use super::Grid;
use super::map_frame::{AsciiTurn, MapFrame};

/// The no-data value written for non-finite samples.
pub const NODATA: f32 = -9999.0;

/// A georeferenced field whose grid is rotated against the map: an ESRI ASCII grid has no
/// rotation, so it is not written (a GeoTIFF carries the rotation).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "an ESRI ASCII grid cannot be rotated: this scenario's georeference puts the downslope direction at {azimuth_deg}° from grid north, so the grid's axes do not run along the map's (only 0, 90, 180 and 270° do); download the GeoTIFF (?f=tiff), which carries the rotation"
)]
pub struct Rotated {
    pub azimuth_deg: f64,
}

/// How a field's file is laid out: its order of values and its header's placement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AsciiLayout {
    pub turn: AsciiTurn,
    /// The lower-left outer corner (E, N or x, y) and the cell's extents along them (m).
    pub corner: [f64; 2],
    pub cell: [f64; 2],
}

impl AsciiLayout {
    /// The layout of a `grid` field: in the local slope frame without a `frame` (x east, y
    /// north, as before), else in map coordinates when the grid is axis-aligned with the map.
    pub fn of(grid: &Grid, frame: Option<&MapFrame>) -> Result<AsciiLayout, Rotated> {
        let Some(frame) = frame else {
            return Ok(AsciiLayout {
                turn: AsciiTurn::East,
                corner: [grid.x_min, grid.y_min],
                cell: [grid.dx, grid.dy],
            });
        };
        let turn = frame.ascii_turn().ok_or(Rotated {
            azimuth_deg: (frame.azimuth_deg() * 1e6).round() / 1e6,
        })?;
        let (corner, cell) = frame.ascii_placement(grid);
        Ok(AsciiLayout { turn, corner, cell })
    }
}

/// The grid as ESRI ASCII text laid out as `frame` says ([`AsciiLayout::of`]); `data` is
/// row-major [rows][cols], row 0 at the smallest y.
///
/// # Panics
/// If `data.len() != grid.rows * grid.cols`.
pub fn encode_esri_ascii(
    data: &[f32],
    grid: &Grid,
    frame: Option<&MapFrame>,
) -> Result<Vec<u8>, Rotated> {
    let layout = AsciiLayout::of(grid, frame)?;
    let mut out = esri_ascii_header(grid, &layout);
    let (lines, _) = layout.turn.shape(grid);
    out.push_str(&esri_ascii_lines(data, grid, layout.turn, 0..lines));
    Ok(out.into_bytes())
}

/// The header lines of a `grid` field's ESRI ASCII text (a streamed download sends them,
/// then [`esri_ascii_lines`] piece by piece).
pub fn esri_ascii_header(grid: &Grid, layout: &AsciiLayout) -> String {
    let (lines, per_line) = layout.turn.shape(grid);
    let [east, north] = layout.cell;
    let mut out = String::with_capacity(200);
    let _ = writeln!(out, "ncols        {per_line}");
    let _ = writeln!(out, "nrows        {lines}");
    let _ = writeln!(out, "xllcorner    {}", layout.corner[0]);
    let _ = writeln!(out, "yllcorner    {}", layout.corner[1]);
    if (east - north).abs() <= 1e-9 * east.abs().max(north.abs()) {
        let _ = writeln!(out, "cellsize     {east}");
    } else {
        let _ = writeln!(out, "dx           {east}");
        let _ = writeln!(out, "dy           {north}");
    }
    let _ = writeln!(out, "NODATA_value {NODATA}");
    out
}

/// The file's lines `lines` (0 the northernmost), turned `turn`.
///
/// # Panics
/// If `data.len() != grid.rows * grid.cols` or `lines` reaches past the file.
pub fn esri_ascii_lines(
    data: &[f32],
    grid: &Grid,
    turn: AsciiTurn,
    lines: std::ops::Range<usize>,
) -> String {
    assert_eq!(
        data.len(),
        grid.rows * grid.cols,
        "field length does not match its grid"
    );
    let (_, per_line) = turn.shape(grid);
    // About 10 characters a value.
    let mut out = String::with_capacity(11 * lines.len() * per_line);
    for line in lines {
        for c in 0..per_line {
            let v = data[turn.source(grid, line, c)];
            let v = if v.is_finite() { v } else { NODATA };
            let sep = if c + 1 == per_line { '\n' } else { ' ' };
            let _ = write!(out, "{v}{sep}");
        }
    }
    out
}

/// Errors of reading an ESRI ASCII grid.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum EsriAsciiError {
    #[error("the header lacks {0}")]
    MissingKey(&'static str),
    #[error("header line {0:?} is not `key value`")]
    BadHeader(String),
    #[error("value {0:?} is not a number")]
    BadValue(String),
    #[error("{actual} values for a {rows} × {cols} grid")]
    Count {
        rows: usize,
        cols: usize,
        actual: usize,
    },
}

/// A parsed ESRI ASCII grid: its grid, no-data value and values row-major, row 0 at the
/// smallest y (the storage order of the fields, the reverse of the file's line order).
#[derive(Debug, Clone, PartialEq)]
pub struct EsriAsciiGrid {
    pub grid: Grid,
    pub nodata: Option<f32>,
    pub values: Vec<f32>,
}

impl EsriAsciiGrid {
    /// Reads the header (keys in any case, `cellsize` or `dx` and `dy`) and the values.
    pub fn parse(text: &str) -> Result<EsriAsciiGrid, EsriAsciiError> {
        let mut lines = text.lines().peekable();
        let mut header = std::collections::HashMap::new();
        while let Some(line) = lines.peek() {
            let first = line.split_whitespace().next().unwrap_or("");
            if first.is_empty() || first.parse::<f64>().is_ok() {
                break;
            }
            let mut parts = line.split_whitespace();
            let (Some(key), Some(value), None) = (parts.next(), parts.next(), parts.next()) else {
                return Err(EsriAsciiError::BadHeader(line.to_string()));
            };
            let value: f64 = value
                .parse()
                .map_err(|_| EsriAsciiError::BadHeader(line.to_string()))?;
            header.insert(key.to_ascii_lowercase(), value);
            lines.next();
        }
        let get = |key: &'static str| {
            header
                .get(key)
                .copied()
                .ok_or(EsriAsciiError::MissingKey(key))
        };
        let (rows, cols) = (get("nrows")? as usize, get("ncols")? as usize);
        let (dx, dy) = match get("cellsize") {
            Ok(c) => (c, c),
            Err(_) => (get("dx")?, get("dy")?),
        };
        let grid = Grid {
            rows,
            cols,
            dx,
            dy,
            x_min: get("xllcorner")?,
            y_min: get("yllcorner")?,
        };
        let file_order = lines
            .flat_map(str::split_whitespace)
            .map(|v| {
                v.parse::<f32>()
                    .map_err(|_| EsriAsciiError::BadValue(v.to_string()))
            })
            .collect::<Result<Vec<f32>, _>>()?;
        if file_order.len() != rows * cols {
            return Err(EsriAsciiError::Count {
                rows,
                cols,
                actual: file_order.len(),
            });
        }
        let values = (0..rows)
            .rev()
            .flat_map(|line| file_order[line * cols..(line + 1) * cols].iter().copied())
            .collect();
        Ok(EsriAsciiGrid {
            grid,
            nodata: header.get("nodata_value").map(|v| *v as f32),
            values,
        })
    }
}
