//! SHIM: temporary stand-in for `crate::fields` (branch `pure`), same signatures.
#![allow(dead_code)]
use std::io::{Read, Write};

#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct FieldsError(String);

#[derive(Debug, Clone, Copy)]
pub struct ColourScale;

pub fn encode_npy(data: &[f32], rows: usize, cols: usize) -> Vec<u8> {
    let mut header =
        format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    let unpadded = 10 + header.len() + 1;
    let padded = unpadded.div_ceil(64) * 64;
    header.extend(std::iter::repeat_n(' ', padded - unpadded));
    header.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend(encode_raw_le(data));
    out
}
pub fn encode_raw_le(data: &[f32]) -> Vec<u8> {
    data.iter().flat_map(|v| v.to_le_bytes()).collect()
}
pub fn auto_scale(_field: &str, _data: &[f32], _d: f64) -> ColourScale {
    ColourScale
}
pub fn encode_png(
    data: &[f32],
    rows: usize,
    cols: usize,
    _solid: &[bool],
    _s: ColourScale,
) -> Vec<u8> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, cols as u32, rows as u32);
    enc.set_color(png::ColorType::Grayscale);
    let mut w = enc.write_header().unwrap();
    let max = data.iter().cloned().fold(1e-12f32, f32::max);
    let px: Vec<u8> = data.iter().map(|v| (v / max * 255.0) as u8).collect();
    w.write_image_data(&px).unwrap();
    drop(w);
    out
}
pub fn compress(bytes: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::fast());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}
pub fn decompress(bytes: &[u8]) -> Result<Vec<u8>, FieldsError> {
    let mut out = Vec::new();
    flate2::read::ZlibDecoder::new(bytes)
        .read_to_end(&mut out)
        .map_err(|e| FieldsError(e.to_string()))?;
    Ok(out)
}
