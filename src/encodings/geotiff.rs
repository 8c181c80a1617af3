//! GeoTIFF of a field: one band of 32-bit float samples (the stored f32 values exactly), the
//! first image row the row of largest y, placed in the local engineering frame (x downslope,
//! y across the slope, metres) by the GeoTIFF tags ModelPixelScale (33550: dx, dy, 0) and
//! ModelTiepoint (33922: raster corner (0, 0) at (x_min, y_max)). Written by the `tiff`
//! crate; the frame is declared user-defined (GTModelTypeGeoKey 32767, metres) so that a
//! user assigns their slope's real coordinate system (see the README).

use std::io::Cursor;

use tiff::encoder::{TiffEncoder, colortype::Gray32Float};
use tiff::tags::Tag;

use super::Grid;

/// GeoKey ids and values (GeoTIFF 1.1, OGC 19-008r4).
const GT_MODEL_TYPE: u16 = 1024;
const GT_RASTER_TYPE: u16 = 1025;
const GT_CITATION: u16 = 1026;
const PROJ_LINEAR_UNITS: u16 = 3076;
const USER_DEFINED: u16 = 32767;
const RASTER_PIXEL_IS_AREA: u16 = 1;
const LINEAR_METER: u16 = 9001;

/// What GTCitationGeoKey says of the frame ('|' ends a GeoAscii parameter).
pub const CITATION: &str =
    "chuteflow local slope frame: x downslope, y across the slope, metres along the slope|";

/// GeoTIFF bytes of a row-major field [rows][cols] (row 0 at the smallest y).
///
/// # Panics
/// If `data.len() != grid.rows * grid.cols`.
pub fn encode_geotiff(data: &[f32], grid: &Grid) -> Result<Vec<u8>, tiff::TiffError> {
    let (rows, cols) = (grid.rows, grid.cols);
    assert_eq!(
        data.len(),
        rows * cols,
        "field length does not match its grid"
    );
    let north_up: Vec<f32> = (0..rows)
        .rev()
        .flat_map(|j| data[j * cols..(j + 1) * cols].iter().copied())
        .collect();
    let citation_len = CITATION.len() as u16;
    #[rustfmt::skip]
    let geo_keys: [u16; 20] = [
        1, 1, 0, 4, // directory version 1, revision 1.0, 4 keys
        GT_MODEL_TYPE, 0, 1, USER_DEFINED,
        GT_RASTER_TYPE, 0, 1, RASTER_PIXEL_IS_AREA,
        GT_CITATION, Tag::GeoAsciiParamsTag.to_u16(), citation_len, 0,
        PROJ_LINEAR_UNITS, 0, 1, LINEAR_METER,
    ];
    let mut out = Cursor::new(Vec::new());
    {
        let mut encoder = TiffEncoder::new(&mut out)?;
        let (width, height) = (dimension(cols)?, dimension(rows)?);
        let mut image = encoder.new_image::<Gray32Float>(width, height)?;
        let tags = image.encoder();
        tags.write_tag(Tag::ModelPixelScaleTag, &[grid.dx, grid.dy, 0.0][..])?;
        tags.write_tag(
            Tag::ModelTiepointTag,
            &[0.0, 0.0, 0.0, grid.x_min, grid.y_max(), 0.0][..],
        )?;
        tags.write_tag(Tag::GeoKeyDirectoryTag, &geo_keys[..])?;
        tags.write_tag(Tag::GeoAsciiParamsTag, CITATION)?;
        image.write_data(&north_up)?;
    }
    Ok(out.into_inner())
}

fn dimension(n: usize) -> Result<u32, tiff::TiffError> {
    u32::try_from(n).map_err(|_| tiff::TiffError::IntSizeError)
}
