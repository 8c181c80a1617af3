//! The checkpoint byte format: an 8-byte little-endian length, that many bytes of JSON
//! metadata (the runner's and the solver's state), then the solver's field bytes.

use serde::Serialize;
use serde::de::DeserializeOwned;

/// Checkpoint bytes of `meta` and the solver's `fields`.
pub fn encode<M: Serialize>(meta: &M, fields: &[u8]) -> Vec<u8> {
    let meta = serde_json::to_vec(meta).expect("checkpoint metadata serialises");
    let mut out = Vec::with_capacity(8 + meta.len() + fields.len());
    out.extend_from_slice(&(meta.len() as u64).to_le_bytes());
    out.extend_from_slice(&meta);
    out.extend_from_slice(fields);
    out
}

/// The metadata and field bytes of checkpoint bytes made by [`encode`]; why not, if they
/// are not such bytes.
pub fn decode<M: DeserializeOwned>(bytes: &[u8]) -> Result<(M, &[u8]), String> {
    let len_bytes: [u8; 8] = bytes
        .get(..8)
        .and_then(|b| b.try_into().ok())
        .ok_or("too short")?;
    let meta_len = usize::try_from(u64::from_le_bytes(len_bytes)).map_err(|_| "truncated")?;
    let end = 8usize.checked_add(meta_len).ok_or("truncated")?;
    let meta = bytes.get(8..end).ok_or("truncated")?;
    let meta = serde_json::from_slice(meta).map_err(|e| e.to_string())?;
    Ok((meta, &bytes[end..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every f64 of the metadata comes back bit for bit (serde_json's `float_roundtrip`): a
    /// resumed run steps on the restored peak forces and wave-speed maxima. This peak force
    /// came back one ulp low with the default, approximate float parser.
    #[test]
    fn floats_round_trip_exactly() {
        let values = [0.048513781016978924, 1e-300, 0.1 + 0.2, f64::MAX, 5e-324];
        let (back, _): (Vec<f64>, &[u8]) = decode(&encode(&values, &[])).unwrap();
        let bits: Vec<u64> = back.iter().map(|x| x.to_bits()).collect();
        assert_eq!(bits, values.map(f64::to_bits).to_vec());
    }

    #[test]
    fn round_trip_and_truncation() {
        let bytes = encode(&("runner", 42u64), &[1, 2, 3]);
        let ((name, n), fields): ((String, u64), &[u8]) = decode(&bytes).unwrap();
        assert_eq!((name.as_str(), n, fields), ("runner", 42, &[1u8, 2, 3][..]));
        assert_eq!(
            decode::<(String, u64)>(&bytes[..5]).unwrap_err(),
            "too short"
        );
        assert_eq!(
            decode::<(String, u64)>(&bytes[..12]).unwrap_err(),
            "truncated"
        );
    }
}
