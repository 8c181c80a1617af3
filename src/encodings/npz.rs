//! NumPy `.npz` of a field with its grid: `np.load(f)` gives the field under its own name
//! (`h`, `u`, …: `<f4`, shape [cells_y, cells_x], as the NPY download) and the 1-D `<f8`
//! arrays `x` (column centres, downslope) and `y` (row centres, across), metres, so that
//! `plt.pcolormesh(z["x"], z["y"], z["h"])` draws the field in place. Entries are stored
//! uncompressed, like `numpy.savez`; the zip container is written by the `zip` crate.

use std::io::{Cursor, Write};

use zip::CompressionMethod;
use zip::write::{SimpleFileOptions, ZipWriter};

use super::{Grid, encode_npy, encode_npy_f64};

/// `.npz` bytes holding `field` (row-major [rows][cols]) as `name`, and `x`, `y`.
///
/// # Panics
/// If `data.len() != grid.rows * grid.cols`, or `name` is `x` or `y`.
pub fn encode_npz(name: &str, data: &[f32], grid: &Grid) -> zip::result::ZipResult<Vec<u8>> {
    assert!(
        name != "x" && name != "y",
        "the field's name is taken by a coordinate"
    );
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Stored);
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    for (entry, bytes) in [
        (name, encode_npy(data, grid.rows, grid.cols)),
        ("x", encode_npy_f64(&grid.x_centres())),
        ("y", encode_npy_f64(&grid.y_centres())),
    ] {
        zip.start_file(format!("{entry}.npy"), options)?;
        zip.write_all(&bytes)?;
    }
    Ok(zip.finish()?.into_inner())
}
