//! ESRI ASCII grid (the "AAIGrid" of GDAL, ArcGIS's ASCII raster): a six-line header
//! (`ncols`, `nrows`, `xllcorner`, `yllcorner`, `cellsize`, `NODATA_value`) and the values
//! row by row, the first line the row of largest y ("north" up, as GIS tools draw it).
//!
//! Values are written in Rust's shortest round-trip form, so reading them back as f32 gives
//! exactly the stored numbers. Non-finite values are written as [`NODATA`]. The format has one
//! `cellsize`; for non-square cells the `dx`/`dy` header lines that GDAL reads (and writes
//! for such rasters) take its place, since stretching the cells would misplace the flow.

use std::fmt::Write;

use super::Grid;

/// The no-data value written for non-finite samples.
pub const NODATA: f32 = -9999.0;

/// The grid as ESRI ASCII text; `data` is row-major [rows][cols], row 0 at the smallest y.
///
/// # Panics
/// If `data.len() != grid.rows * grid.cols`.
pub fn encode_esri_ascii(data: &[f32], grid: &Grid) -> Vec<u8> {
    let mut out = esri_ascii_header(grid);
    out.push_str(&esri_ascii_rows(data, grid, 0..grid.rows));
    out.into_bytes()
}

/// The header lines of a `grid` field's ESRI ASCII text (a streamed download sends them,
/// then [`esri_ascii_rows`] piece by piece, from the last row down).
pub fn esri_ascii_header(grid: &Grid) -> String {
    let mut out = String::with_capacity(200);
    let _ = writeln!(out, "ncols        {}", grid.cols);
    let _ = writeln!(out, "nrows        {}", grid.rows);
    let _ = writeln!(out, "xllcorner    {}", grid.x_min);
    let _ = writeln!(out, "yllcorner    {}", grid.y_min);
    if grid.square_cells() {
        let _ = writeln!(out, "cellsize     {}", grid.dx);
    } else {
        let _ = writeln!(out, "dx           {}", grid.dx);
        let _ = writeln!(out, "dy           {}", grid.dy);
    }
    let _ = writeln!(out, "NODATA_value {NODATA}");
    out
}

/// The lines of rows `rows` (storage indices) in file order, the largest y first.
///
/// # Panics
/// If `data.len() != grid.rows * grid.cols` or `rows` reaches past the grid.
pub fn esri_ascii_rows(data: &[f32], grid: &Grid, rows: std::ops::Range<usize>) -> String {
    let cols = grid.cols;
    assert_eq!(
        data.len(),
        grid.rows * cols,
        "field length does not match its grid"
    );
    // About 10 characters a value.
    let mut out = String::with_capacity(11 * rows.len() * cols);
    for j in rows.rev() {
        for (i, v) in data[j * cols..(j + 1) * cols].iter().enumerate() {
            let v = if v.is_finite() { *v } else { NODATA };
            let sep = if i + 1 == cols { '\n' } else { ' ' };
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
