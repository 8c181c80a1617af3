//! The GeoTIFF of a field as a stream (issue 31.2): a head written here, then the stored
//! little-endian f32 values as they are, in storage order, so that a download never holds
//! the field whole.
//!
//! The file is the GeoTIFF of [`super::geotiff`] (one band of f32 samples, the same geo
//! tags), laid out for streaming: one strip per image row, the IFD and its arrays first. The
//! image is north up (its first row the field's last), which is the reverse of storage order;
//! instead of reordering the values, the strip offsets point backwards: strip k (image row
//! k) is stored row `rows - 1 - k`. TIFF places strips anywhere in the file, so readers
//! (GDAL, the `tiff` crate) see the same image.

use super::Grid;
use super::geotiff::CITATION;

const SHORT: u16 = 3;
const LONG: u16 = 4;
const ASCII: u16 = 2;
const DOUBLE: u16 = 12;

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
/// streamed GeoTIFF of a `grid` field.
pub fn geotiff_head(grid: &Grid) -> Result<Vec<u8>, TooLarge> {
    let (rows, cols) = (grid.rows, grid.cols);
    let too_large = || TooLarge { rows, cols };
    let row_bytes = u32::try_from(4 * cols).map_err(|_| too_large())?;
    let height = u32::try_from(rows).map_err(|_| too_large())?;
    let mut citation = CITATION.as_bytes().to_vec();
    citation.push(0);
    #[rustfmt::skip]
    let geo_keys: [u16; 20] = [
        1, 1, 0, 4,
        1024, 0, 1, 32767,      // GTModelType: user-defined
        1025, 0, 1, 1,          // GTRasterType: pixel is area
        1026, 34737, CITATION.len() as u16, 0, // GTCitation, in GeoAsciiParams
        3076, 0, 1, 9001,       // ProjLinearUnits: metre
    ];
    // Strip offsets are filled in once the data's start is known.
    let mut entries = vec![
        longs(256, &[row_bytes / 4]),
        longs(257, &[height]),
        shorts(258, &[32]),
        shorts(259, &[1]),
        shorts(262, &[1]),
        longs(273, &vec![0; rows]),
        shorts(277, &[1]),
        longs(278, &[1]),
        longs(279, &vec![row_bytes; rows]),
        shorts(284, &[1]),
        shorts(339, &[3]),
        doubles(33550, &[grid.dx, grid.dy, 0.0]),
        doubles(33922, &[0.0, 0.0, 0.0, grid.x_min, grid.y_max(), 0.0]),
        shorts(34735, &geo_keys),
        Entry {
            tag: 34737,
            kind: ASCII,
            count: citation.len() as u32,
            bytes: citation,
        },
    ];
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
    entries[5] = longs(273, &offsets);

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

#[cfg(test)]
mod tests {
    use super::*;
    use tiff::decoder::{Decoder, DecodingResult};
    use tiff::tags::Tag;

    /// The streamed file decodes to the same image and geo tags as the whole one.
    #[test]
    fn reads_as_the_whole_geotiff() {
        for (rows, cols) in [(1, 1), (1, 5), (3, 5), (7, 2)] {
            let grid = Grid::of_domain(rows, cols, 0.6, 0.2);
            let data: Vec<f32> = (0..rows * cols).map(|k| k as f32 * 0.5 - 3.0).collect();
            let mut file = geotiff_head(&grid).unwrap();
            file.extend(data.iter().flat_map(|v| v.to_le_bytes()));
            let whole = super::super::geotiff::encode_geotiff(&data, &grid).unwrap();
            let mut a = Decoder::new(std::io::Cursor::new(file)).unwrap();
            let mut b = Decoder::new(std::io::Cursor::new(whole)).unwrap();
            assert_eq!(a.dimensions().unwrap(), b.dimensions().unwrap());
            let (DecodingResult::F32(x), DecodingResult::F32(y)) =
                (a.read_image().unwrap(), b.read_image().unwrap())
            else {
                panic!("not f32 samples");
            };
            assert_eq!(x, y, "{rows} × {cols}");
            for tag in [Tag::ModelPixelScaleTag, Tag::ModelTiepointTag] {
                assert_eq!(
                    a.get_tag_f64_vec(tag).unwrap(),
                    b.get_tag_f64_vec(tag).unwrap()
                );
            }
            assert_eq!(
                a.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).unwrap(),
                b.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).unwrap()
            );
            assert_eq!(
                a.get_tag_ascii_string(Tag::GeoAsciiParamsTag).unwrap(),
                CITATION
            );
        }
    }
}
