//! The GeoTIFF of a field as a stream (issue 31.2): a head written here, then the stored
//! little-endian f32 values as they are, in storage order, so that a download never holds
//! the field whole.
//!
//! The file of every GeoTIFF download, whole ([`encode_geotiff`]) or
//! streamed: one band of f32 samples with the tags of [`super::geotiff::geo_tags`], laid
//! out for streaming: one strip per image row, the IFD and its arrays first. The
//! image is north up (its first row the field's last), which is the reverse of storage order;
//! instead of reordering the values, the strip offsets point backwards: strip k (image row
//! k) is stored row `rows - 1 - k`. TIFF places strips anywhere in the file, so readers
//! (GDAL, the `tiff` crate) see the same image.

use super::Grid;
use super::geotiff::{FieldInfo, TagValue, geo_tags};

const SHORT: u16 = 3;
const LONG: u16 = 4;
const ASCII: u16 = 2;
const DOUBLE: u16 = 12;
const STRIP_OFFSETS: u16 = 273;

/// One IFD entry: tag, type, count and its value's bytes (in the entry when they fit in 4).
struct Entry {
    tag: u16,
    kind: u16,
    count: u32,
    bytes: Vec<u8>,
}

fn shorts(tag: u16, v: &[u16]) -> Entry {
    Entry {
        tag,
        kind: SHORT,
        count: v.len() as u32,
        bytes: v.iter().flat_map(|x| x.to_le_bytes()).collect(),
    }
}

fn longs(tag: u16, v: &[u32]) -> Entry {
    Entry {
        tag,
        kind: LONG,
        count: v.len() as u32,
        bytes: v.iter().flat_map(|x| x.to_le_bytes()).collect(),
    }
}

/// ASCII text with its terminating NUL.
fn ascii(tag: u16, text: &str) -> Entry {
    let mut bytes = text.as_bytes().to_vec();
    bytes.push(0);
    Entry {
        tag,
        kind: ASCII,
        count: bytes.len() as u32,
        bytes,
    }
}

fn doubles(tag: u16, v: &[f64]) -> Entry {
    Entry {
        tag,
        kind: DOUBLE,
        count: v.len() as u32,
        bytes: v.iter().flat_map(|x| x.to_le_bytes()).collect(),
    }
}

/// The file of a `grid` field too large for a classic TIFF (4 GiB offsets).
#[derive(Debug, thiserror::Error)]
#[error("a {rows} × {cols} field does not fit a classic TIFF (4 GiB)")]
pub struct TooLarge {
    pub rows: usize,
    pub cols: usize,
}

/// The bytes that precede the stored values (row 0 first, little-endian f32) in the
/// GeoTIFF of a `grid` field described by `info` (its tags from [`geo_tags`]).
pub fn geotiff_head(grid: &Grid, info: &FieldInfo) -> Result<Vec<u8>, TooLarge> {
    let (rows, cols) = (grid.rows, grid.cols);
    let too_large = || TooLarge { rows, cols };
    let row_bytes = u32::try_from(4 * cols).map_err(|_| too_large())?;
    let height = u32::try_from(rows).map_err(|_| too_large())?;
    // Strip offsets (273) are filled in once the data's start is known.
    let mut entries = vec![
        longs(256, &[row_bytes / 4]),
        longs(257, &[height]),
        shorts(258, &[32]),
        shorts(259, &[1]),
        shorts(262, &[1]),
        longs(STRIP_OFFSETS, &vec![0; rows]),
        shorts(277, &[1]),
        longs(278, &[1]),
        longs(279, &vec![row_bytes; rows]),
        shorts(284, &[1]),
        shorts(339, &[3]),
    ];
    entries.extend(
        geo_tags(grid, info)
            .into_iter()
            .map(|(tag, value)| match value {
                TagValue::Shorts(v) => shorts(tag, &v),
                TagValue::Doubles(v) => doubles(tag, &v),
                TagValue::Ascii(text) => ascii(tag, &text),
            }),
    );
    // TIFF 6.0: the entries of an IFD ascend by tag.
    entries.sort_by_key(|e| e.tag);
    let ifd_len = 2 + 12 * entries.len() + 4;
    let even = |n: usize| n + n % 2;
    let external: usize = entries
        .iter()
        .filter(|e| e.bytes.len() > 4)
        .map(|e| even(e.bytes.len()))
        .sum();
    let data_start = 8 + ifd_len + external;
    let end = data_start as u64 + u64::from(row_bytes) * rows as u64;
    if end > u64::from(u32::MAX) {
        return Err(too_large());
    }
    let offsets: Vec<u32> = (0..rows)
        .map(|k| (data_start + (rows - 1 - k) * row_bytes as usize) as u32)
        .collect();
    let strips = entries
        .iter_mut()
        .find(|e| e.tag == STRIP_OFFSETS)
        .expect("the strip offsets are an entry");
    *strips = longs(STRIP_OFFSETS, &offsets);

    let mut out = Vec::with_capacity(data_start);
    out.extend_from_slice(b"II");
    out.extend_from_slice(&42u16.to_le_bytes());
    out.extend_from_slice(&8u32.to_le_bytes());
    out.extend_from_slice(&(entries.len() as u16).to_le_bytes());
    let mut next_external = 8 + ifd_len;
    for e in &entries {
        out.extend_from_slice(&e.tag.to_le_bytes());
        out.extend_from_slice(&e.kind.to_le_bytes());
        out.extend_from_slice(&e.count.to_le_bytes());
        if e.bytes.len() <= 4 {
            let mut value = [0u8; 4];
            value[..e.bytes.len()].copy_from_slice(&e.bytes);
            out.extend_from_slice(&value);
        } else {
            out.extend_from_slice(&(next_external as u32).to_le_bytes());
            next_external += even(e.bytes.len());
        }
    }
    out.extend_from_slice(&0u32.to_le_bytes());
    for e in entries.iter().filter(|e| e.bytes.len() > 4) {
        out.extend_from_slice(&e.bytes);
        if e.bytes.len() % 2 == 1 {
            out.push(0);
        }
    }
    debug_assert_eq!(out.len(), data_start);
    Ok(out)
}

/// GeoTIFF bytes of a row-major field [rows][cols] (row 0 at the smallest y): the streamed
/// layout's head, then the values in storage order.
///
/// # Panics
/// If `data.len() != grid.rows * grid.cols`.
pub fn encode_geotiff(data: &[f32], grid: &Grid, info: &FieldInfo) -> Result<Vec<u8>, TooLarge> {
    assert_eq!(
        data.len(),
        grid.rows * grid.cols,
        "field length does not match its grid"
    );
    let mut out = geotiff_head(grid, info)?;
    out.reserve(4 * data.len());
    out.extend(data.iter().flat_map(|v| v.to_le_bytes()));
    Ok(out)
}
