//! zlib compression of blobs at rest (fast level: blobs are written often, read rarely).

use std::io::{Read, Write};

use super::StorageError;

/// zlib-compressed bytes.
pub fn compress(bytes: &[u8]) -> Vec<u8> {
    let mut enc = flate2::write::ZlibEncoder::new(
        Vec::with_capacity(bytes.len() / 2 + 64),
        flate2::Compression::fast(),
    );
    enc.write_all(bytes).expect("writing to a Vec cannot fail");
    enc.finish().expect("writing to a Vec cannot fail")
}

/// Inverse of [`compress`].
pub fn decompress(bytes: &[u8]) -> Result<Vec<u8>, StorageError> {
    let mut out = Vec::with_capacity(bytes.len() * 3);
    flate2::read::ZlibDecoder::new(bytes)
        .read_to_end(&mut out)
        .map_err(|e| StorageError::Corrupt(format!("decompression failed: {e}")))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let data: Vec<u8> = (0..40_000u32)
            .flat_map(|i| (i % 97).to_le_bytes())
            .collect();
        let z = compress(&data);
        assert!(z.len() < data.len());
        assert_eq!(decompress(&z).unwrap(), data);
        assert_eq!(decompress(&compress(&[])).unwrap(), Vec::<u8>::new());
        assert!(matches!(
            decompress(b"definitely not zlib"),
            Err(StorageError::Corrupt(_))
        ));
    }
}
