//! Encodings of a 2-D f32 field for download and for the offline command:
//! NPY 1.0 (`<f4`, C order, shape [cells_y, cells_x]), raw little-endian f32, PNG pictures
//! (one pixel a cell for programs, or a figure with axes, colour bar and title for readers:
//! [`figure`]), the GIS formats ESRI ASCII grid ([`esri_ascii`]) and GeoTIFF ([`geotiff`]),
//! NumPy `.npz` with coordinates ([`npz`]), and tables as CSV ([`csv`]).
//!
//! Fields are row-major `[rows = cells_y][cols = cells_x]`: element `j * cols + i` is the
//! cell at column i (x increasing downslope) and row j (y increasing across the slope).

mod colour_bar;
pub mod csv;
pub mod esri_ascii;
pub mod figure;
pub mod geotiff;
pub mod geotiff_stream;
mod grid;
pub mod map_frame;
pub mod npz;
mod panels;
pub mod plot;
mod png_image;
mod quantity;
pub mod xlsx;

pub use grid::{Grid, cell_size};
pub use map_frame::MapFrame;
pub use png_image::{
    ColourScale, auto_scale, encode_png, encode_png_with_text, encode_rgb, encode_rgb_with_text,
};
pub use quantity::{Quantity, significant};

/// Errors of decoding field blobs.
#[derive(Debug, thiserror::Error)]
pub enum FieldsError {
    #[error("not an NPY file (bad magic bytes)")]
    NotNpy,
    #[error("unsupported NPY version {major}.{minor} (only 1.0 and 2.0 are read)")]
    UnsupportedVersion { major: u8, minor: u8 },
    #[error("malformed NPY header: {0}")]
    BadHeader(String),
    #[error("unsupported NPY dtype {0:?} (only '<f4' is accepted)")]
    UnsupportedDtype(String),
    #[error("Fortran-order NPY arrays are not accepted (C order only)")]
    FortranOrder,
    #[error("NPY array has shape {0:?}; a 2-D array is required")]
    NotTwoDimensional(Vec<usize>),
    #[error("data has {actual} bytes, expected {expected}")]
    LengthMismatch { expected: usize, actual: usize },
}

const NPY_MAGIC: &[u8; 6] = b"\x93NUMPY";

/// NPY 1.0 bytes of a row-major field of shape [rows, cols]: dtype `<f4`, C order, header
/// padded with spaces and ended by `\n` so that magic + version + length + header is a
/// multiple of 64 bytes.
///
/// # Panics
/// If `data.len() != rows * cols`.
pub fn encode_npy(data: &[f32], rows: usize, cols: usize) -> Vec<u8> {
    assert_eq!(
        data.len(),
        rows * cols,
        "field length does not match its shape"
    );
    let mut out = npy_header("<f4", &format!("({rows}, {cols})"), 4 * data.len());
    out.extend(data.iter().flat_map(|v| v.to_le_bytes()));
    out
}

/// NPY 1.0 bytes of a 1-D `<f8` array (the coordinate vectors of an `.npz`).
pub fn encode_npy_f64(data: &[f64]) -> Vec<u8> {
    let mut out = npy_header("<f8", &format!("({},)", data.len()), 8 * data.len());
    out.extend(data.iter().flat_map(|v| v.to_le_bytes()));
    out
}

/// The NPY 1.0 preamble of a `rows` × `cols` `<f4` C-order array: what precedes its
/// little-endian values (a streamed download sends it, then the stored bytes).
pub fn npy_f32_preamble(rows: usize, cols: usize) -> Vec<u8> {
    npy_header("<f4", &format!("({rows}, {cols})"), 0)
}

/// Magic, version 1.0, header length and the padded header dict of an NPY file, in a
/// buffer with room for `body_bytes` more.
fn npy_header(descr: &str, shape: &str, body_bytes: usize) -> Vec<u8> {
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    // 6 magic + 2 version + 2 length bytes precede the header; the header ends with '\n'.
    let unpadded = 10 + header.len() + 1;
    let padded = unpadded.div_ceil(64) * 64;
    header.extend(std::iter::repeat_n(' ', padded - unpadded));
    header.push('\n');
    let header_len = u16::try_from(header.len()).expect("NPY 1.0 header fits in 65535 bytes");
    let mut out = Vec::with_capacity(padded + body_bytes);
    out.extend_from_slice(NPY_MAGIC);
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&header_len.to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out
}

/// Reads an NPY file holding a 2-D `<f4` C-order array: (data, rows, cols).
pub fn decode_npy(bytes: &[u8]) -> Result<(Vec<f32>, usize, usize), FieldsError> {
    if bytes.len() < 10 || &bytes[..6] != NPY_MAGIC {
        return Err(FieldsError::NotNpy);
    }
    let (major, minor) = (bytes[6], bytes[7]);
    let (header_len, start) = match (major, minor) {
        (1, 0) => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        (2, 0) if bytes.len() >= 12 => (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        ),
        _ => return Err(FieldsError::UnsupportedVersion { major, minor }),
    };
    let header = bytes
        .get(start..start + header_len)
        .ok_or_else(|| FieldsError::BadHeader("truncated header".into()))?;
    let header =
        std::str::from_utf8(header).map_err(|_| FieldsError::BadHeader("not ASCII".into()))?;

    let descr = header_value(header, "descr")?;
    let descr = descr
        .strip_prefix('\'')
        .and_then(|d| d.split('\'').next())
        .ok_or_else(|| FieldsError::BadHeader("descr is not a string".into()))?;
    if descr != "<f4" {
        return Err(FieldsError::UnsupportedDtype(descr.to_string()));
    }
    let fortran = header_value(header, "fortran_order")?;
    if fortran.starts_with("True") {
        return Err(FieldsError::FortranOrder);
    } else if !fortran.starts_with("False") {
        return Err(FieldsError::BadHeader(
            "fortran_order is not a boolean".into(),
        ));
    }
    let shape = header_value(header, "shape")?;
    let inner = shape
        .strip_prefix('(')
        .and_then(|s| s.split(')').next())
        .ok_or_else(|| FieldsError::BadHeader("shape is not a tuple".into()))?;
    let dims = inner
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse::<usize>()
                .map_err(|_| FieldsError::BadHeader(format!("bad dimension {s:?}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let [rows, cols] = dims[..] else {
        return Err(FieldsError::NotTwoDimensional(dims));
    };
    let body = &bytes[start + header_len..];
    let expected = rows
        .checked_mul(cols)
        .and_then(|n| n.checked_mul(4))
        .ok_or_else(|| FieldsError::BadHeader("shape overflows".into()))?;
    if body.len() != expected {
        return Err(FieldsError::LengthMismatch {
            expected,
            actual: body.len(),
        });
    }
    Ok((decode_f32_le(body), rows, cols))
}

/// The text following `'key':` in an NPY header dict, leading spaces trimmed.
fn header_value<'a>(header: &'a str, key: &str) -> Result<&'a str, FieldsError> {
    let pattern = format!("'{key}':");
    let at = header
        .find(&pattern)
        .ok_or_else(|| FieldsError::BadHeader(format!("no '{key}' entry")))?;
    Ok(header[at + pattern.len()..].trim_start())
}

fn decode_f32_le(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

/// Raw little-endian f32 bytes, row-major.
pub fn encode_raw_le(data: &[f32]) -> Vec<u8> {
    data.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// Inverse of [`encode_raw_le`].
pub fn decode_raw_le(bytes: &[u8]) -> Result<Vec<f32>, FieldsError> {
    if !bytes.len().is_multiple_of(4) {
        return Err(FieldsError::LengthMismatch {
            expected: bytes.len() / 4 * 4,
            actual: bytes.len(),
        });
    }
    Ok(decode_f32_le(bytes))
}

#[cfg(test)]
mod tests;
