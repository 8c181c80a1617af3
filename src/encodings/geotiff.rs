//! GeoTIFF of a field: one band of 32-bit float samples (the stored f32 values exactly), the
//! first image row the row of largest y. This file owns what the tags say
//! ([`geo_tags`]); [`super::geotiff_stream`] lays the file out, for a whole download
//! ([`super::geotiff_stream::encode_geotiff`]) and a streamed one alike, so the two cannot
//! disagree.
//!
//! - Without a georeference, the raster is placed in the local slope frame (x downslope, y
//!   across the slope, metres along the slope) by ModelPixelScale (33550: dx, dy, 0) and
//!   ModelTiepoint (33922: raster corner (0, 0) at (x_min, y_max)); the frame is declared
//!   user-defined (GTModelTypeGeoKey 32767, metres).
//! - With one ([`MapFrame`]), GTModelType is projected, ProjectedCSTypeGeoKey the EPSG code,
//!   and ModelTransformation (34264) holds the rotation and the cells' map extents (the
//!   slope's horizontal projection).
//! - Both: GDAL_METADATA (42112) names the band and its unit (GDAL's `description` and
//!   `unittype` items, what rasterio's `descriptions` and `units` read) and GDAL_NODATA
//!   (42113) declares NaN as no data. No stored value is NaN: obstacle and grain-free cells
//!   keep their stored numbers (exactly), so the file is the field; the obstacles' footprint
//!   is the scenario's, and grain-free is a threshold of the user's choice.

use super::Grid;
use super::map_frame::MapFrame;
use super::quantity::Quantity;

/// GeoKey ids and values (GeoTIFF 1.1, OGC 19-008r4).
const GT_MODEL_TYPE: u16 = 1024;
const GT_RASTER_TYPE: u16 = 1025;
const GT_CITATION: u16 = 1026;
const PROJECTED_CS_TYPE: u16 = 3072;
const PROJ_LINEAR_UNITS: u16 = 3076;
const MODEL_TYPE_PROJECTED: u16 = 1;
const USER_DEFINED: u16 = 32767;
const RASTER_PIXEL_IS_AREA: u16 = 1;
const LINEAR_METER: u16 = 9001;

/// TIFF tags of the geo information.
pub const MODEL_PIXEL_SCALE: u16 = 33550;
pub const MODEL_TIEPOINT: u16 = 33922;
pub const MODEL_TRANSFORMATION: u16 = 34264;
pub const GEO_KEY_DIRECTORY: u16 = 34735;
pub const GEO_ASCII_PARAMS: u16 = 34737;
pub const GDAL_METADATA: u16 = 42112;
pub const GDAL_NODATA: u16 = 42113;

/// What GTCitationGeoKey says of the local frame ('|' ends a GeoAscii parameter).
pub const CITATION: &str =
    "chuteflow local slope frame: x downslope, y across the slope, metres along the slope|";

/// What GTCitationGeoKey says of a map frame.
pub const MAP_CITATION: &str = "chuteflow slope, horizontal projection|";

/// The no-data value GDAL_NODATA declares.
pub const NODATA: &str = "nan";

/// What a field's file says of it: the band's description and unit, and where it lies.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldInfo {
    pub description: String,
    /// SI unit (empty for pure numbers).
    pub unit: String,
    /// The map frame of a georeferenced scenario; `None`: the local slope frame.
    pub frame: Option<MapFrame>,
}

impl FieldInfo {
    /// The stored field `name` (its [`Quantity`]), of `what` (e.g. "final deposit").
    pub fn of_field(name: &str, what: &str, frame: Option<MapFrame>) -> FieldInfo {
        let q = Quantity::of_field(name);
        FieldInfo {
            description: format!("{}, {what}", q.label),
            unit: q.units.to_string(),
            frame,
        }
    }
}

/// One tag's value.
#[derive(Debug, Clone, PartialEq)]
pub enum TagValue {
    Shorts(Vec<u16>),
    Doubles(Vec<f64>),
    /// Without the terminating NUL.
    Ascii(String),
}

/// The geo and GDAL tags of a `grid` field, ascending by tag.
pub fn geo_tags(grid: &Grid, info: &FieldInfo) -> Vec<(u16, TagValue)> {
    let citation = if info.frame.is_some() {
        MAP_CITATION
    } else {
        CITATION
    };
    let cite = [GT_CITATION, GEO_ASCII_PARAMS, citation.len() as u16, 0];
    let mut tags = Vec::new();
    match &info.frame {
        None => {
            #[rustfmt::skip]
            let keys = [
                1, 1, 0, 4, // directory version 1, revision 1.0, 4 keys
                GT_MODEL_TYPE, 0, 1, USER_DEFINED,
                GT_RASTER_TYPE, 0, 1, RASTER_PIXEL_IS_AREA,
                cite[0], cite[1], cite[2], cite[3],
                PROJ_LINEAR_UNITS, 0, 1, LINEAR_METER,
            ];
            let scale = vec![grid.dx, grid.dy, 0.0];
            let tiepoint = vec![0.0, 0.0, 0.0, grid.x_min, grid.y_max(), 0.0];
            tags.push((MODEL_PIXEL_SCALE, TagValue::Doubles(scale)));
            tags.push((MODEL_TIEPOINT, TagValue::Doubles(tiepoint)));
            tags.push((GEO_KEY_DIRECTORY, TagValue::Shorts(keys.to_vec())));
        }
        Some(frame) => {
            #[rustfmt::skip]
            let keys = [
                1, 1, 0, 4,
                GT_MODEL_TYPE, 0, 1, MODEL_TYPE_PROJECTED,
                GT_RASTER_TYPE, 0, 1, RASTER_PIXEL_IS_AREA,
                cite[0], cite[1], cite[2], cite[3],
                PROJECTED_CS_TYPE, 0, 1, frame.epsg,
            ];
            let [[a, b, c], [d, e, f]] = frame.raster_to_map(grid);
            #[rustfmt::skip]
            let matrix = vec![
                a, b, 0.0, c,
                d, e, 0.0, f,
                0.0, 0.0, 0.0, 0.0,
                0.0, 0.0, 0.0, 1.0,
            ];
            tags.push((MODEL_TRANSFORMATION, TagValue::Doubles(matrix)));
            tags.push((GEO_KEY_DIRECTORY, TagValue::Shorts(keys.to_vec())));
        }
    }
    tags.push((GEO_ASCII_PARAMS, TagValue::Ascii(citation.to_string())));
    tags.push((GDAL_METADATA, TagValue::Ascii(gdal_metadata(info))));
    tags.push((GDAL_NODATA, TagValue::Ascii(NODATA.to_string())));
    tags
}

/// GDAL's metadata XML with the band's description and unit.
fn gdal_metadata(info: &FieldInfo) -> String {
    let item = |name: &str, role: &str, text: &str| {
        format!(
            "<Item name=\"{name}\" sample=\"0\" role=\"{role}\">{}</Item>",
            xml_text(text)
        )
    };
    let mut xml = String::from("<GDALMetadata>");
    xml.push_str(&item("DESCRIPTION", "description", &info.description));
    if !info.unit.is_empty() {
        xml.push_str(&item("UNITTYPE", "unittype", &info.unit));
    }
    xml.push_str("</GDALMetadata>");
    xml
}

fn xml_text(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
