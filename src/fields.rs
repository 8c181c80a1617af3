//! Encodings of a 2-D f32 field for download and for the offline command:
//! NPY 1.0 (`<f4`, C order, shape [cells_y, cells_x]), raw little-endian f32, and PNG
//! pictures (colour-mapped, obstacle grey, grain-free purple as in the paper's figures).

/// NPY 1.0 bytes of a row-major field of shape [rows, cols].
pub fn encode_npy(data: &[f32], rows: usize, cols: usize) -> Vec<u8> {
    let _ = (data, rows, cols);
    todo!("fields helper")
}
