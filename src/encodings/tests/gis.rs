//! GeoTIFF and ESRI ASCII in the local frame and in a map frame, read back with the `tiff`
//! crate and the ASCII parser.

use tiff::decoder::{Decoder, DecodingResult};
use tiff::tags::Tag;

use super::{grid, ramp};
use crate::encodings::geotiff::{self, FieldInfo};
use crate::encodings::geotiff_stream;
use crate::encodings::{Grid, MapFrame, esri_ascii};

/// A 38° slope's frame at a quarter-turn or other azimuth, origin (2 600 000, 1 200 000).
fn frame(azimuth: u32) -> MapFrame {
    let k = 38f64.to_radians().cos();
    let (s, c) = match azimuth {
        0 => (0.0, 1.0),
        90 => (1.0, 0.0),
        _ => (azimuth as f64).to_radians().sin_cos(),
    };
    MapFrame {
        epsg: 2056,
        slope_to_map: [[k * s, -c, 2_600_000.0], [k * c, s, 1_200_000.0]],
    }
}

fn info(frame: Option<MapFrame>) -> FieldInfo {
    FieldInfo::of_field("h", "final deposit", frame)
}

fn decoder(bytes: Vec<u8>) -> Decoder<std::io::Cursor<Vec<u8>>> {
    Decoder::new(std::io::Cursor::new(bytes)).unwrap()
}

fn samples(d: &mut Decoder<std::io::Cursor<Vec<u8>>>) -> Vec<f32> {
    let DecodingResult::F32(samples) = d.read_image().unwrap() else {
        panic!("not f32 samples");
    };
    samples
}

#[test]
fn geotiff_in_the_local_frame_has_the_values_north_up_and_the_tags() {
    let (rows, cols) = (3, 5);
    let data = ramp(rows, cols);
    let g = grid(rows, cols);
    let mut d = decoder(geotiff_stream::encode_geotiff(&data, &g, &info(None)).unwrap());
    assert_eq!(d.dimensions().unwrap(), (cols as u32, rows as u32));
    let s = samples(&mut d);
    for j in 0..rows {
        let line = &s[(rows - 1 - j) * cols..(rows - j) * cols];
        assert_eq!(line, &data[j * cols..(j + 1) * cols], "row {j}");
    }
    let f64s = |d: &mut Decoder<_>, t: u16| d.get_tag_f64_vec(Tag::Unknown(t)).unwrap();
    assert_eq!(f64s(&mut d, 33550), [0.25, 0.25, 0.0]);
    assert_eq!(f64s(&mut d, 33922), [0.0, 0.0, 0.0, 0.0, 0.375, 0.0]);
    assert!(d.find_tag(Tag::Unknown(34264)).unwrap().is_none());
    let keys = d.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).unwrap();
    assert_eq!(&keys[..8], &[1, 1, 0, 4, 1024, 0, 1, 32767]);
    assert_eq!(
        d.get_tag_ascii_string(Tag::GeoAsciiParamsTag).unwrap(),
        geotiff::CITATION
    );
    let metadata = d.get_tag_ascii_string(Tag::Unknown(42112)).unwrap();
    assert_eq!(
        metadata,
        "<GDALMetadata><Item name=\"DESCRIPTION\" sample=\"0\" role=\"description\">thickness h, final deposit</Item><Item name=\"UNITTYPE\" sample=\"0\" role=\"unittype\">m</Item></GDALMetadata>"
    );
    assert_eq!(d.get_tag_ascii_string(Tag::Unknown(42113)).unwrap(), "nan");
}

/// The decimal cell size reaches the file: 0.6 m over 48 cells is 0.0125 in the pixel scale
/// (the float quotient 0.012499999999999999 is not).
#[test]
fn geotiff_cell_sizes_are_the_decimal_ones() {
    let g = Grid::of_domain(48, 8, 0.1, 0.6);
    let mut d = decoder(geotiff_stream::encode_geotiff(&[0.0; 384], &g, &info(None)).unwrap());
    let scale = d.get_tag_f64_vec(Tag::Unknown(33550)).unwrap();
    assert_eq!(scale[1], 0.0125);
}

/// With a map frame: projected, the EPSG code, and a transform that puts every cell centre
/// at its map point (within 1e-6 m: the doubles of 2.6e6 m resolve 5e-10 m).
#[test]
fn geotiff_in_a_map_frame_carries_the_crs_and_the_rotation() {
    let (rows, cols) = (4, 6);
    let g = Grid::of_domain(rows, cols, 0.6, 0.2);
    let data = ramp(rows, cols);
    let f = frame(135);
    let mut d = decoder(geotiff_stream::encode_geotiff(&data, &g, &info(Some(f))).unwrap());
    let keys = d.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).unwrap();
    assert_eq!(keys[4..8], [1024, 0, 1, 1], "GTModelType projected");
    assert_eq!(
        keys[16..20],
        [3072, 0, 1, 2056],
        "ProjectedCSType EPSG:2056"
    );
    assert!(d.find_tag(Tag::Unknown(33550)).unwrap().is_none());
    assert!(d.find_tag(Tag::Unknown(33922)).unwrap().is_none());
    let m = d.get_tag_f64_vec(Tag::Unknown(34264)).unwrap();
    assert_eq!(m.len(), 16);
    assert_eq!(m[12..], [0.0, 0.0, 0.0, 1.0]);
    let s = samples(&mut d);
    for j in 0..rows {
        for i in 0..cols {
            // Image row r = rows − 1 − j holds storage row j.
            let (col, row) = (i as f64 + 0.5, (rows - 1 - j) as f64 + 0.5);
            let e = m[0] * col + m[1] * row + m[3];
            let n = m[4] * col + m[5] * row + m[7];
            let want = f.map_point(g.x_centres()[i], g.y_centres()[j]);
            assert!((e - want[0]).abs() < 1e-6 && (n - want[1]).abs() < 1e-6);
            assert_eq!(s[(rows - 1 - j) * cols + i], data[j * cols + i]);
        }
    }
}

/// Azimuth 90°: x east, y north; the header in map coordinates, cells dx cos ζ by dy.
#[test]
fn esri_ascii_in_a_map_frame_is_placed_on_the_map() {
    let (rows, cols) = (3, 4);
    let data = ramp(rows, cols);
    let g = grid(rows, cols);
    let k = 38f64.to_radians().cos();
    let text = esri_ascii::encode_esri_ascii(&data, &g, Some(&frame(90))).unwrap();
    let back = esri_ascii::EsriAsciiGrid::parse(&String::from_utf8(text).unwrap()).unwrap();
    assert_eq!(back.grid.x_min, 2_600_000.0);
    assert_eq!(back.grid.y_min, 1_200_000.0 - 0.375);
    assert_eq!((back.grid.dx, back.grid.dy), (0.25 * k, 0.25));
    assert_eq!(back.values, data, "storage order read back");
    // Azimuth 0: x north, y west: 4 lines of 3, the first line the last column (largest x)
    // from the largest y (west) to the smallest.
    let text = esri_ascii::encode_esri_ascii(&data, &g, Some(&frame(0))).unwrap();
    let text = String::from_utf8(text).unwrap();
    let back = esri_ascii::EsriAsciiGrid::parse(&text).unwrap();
    assert_eq!((back.grid.rows, back.grid.cols), (cols, rows));
    assert_eq!((back.grid.dx, back.grid.dy), (0.25, 0.25 * k));
    assert_eq!(back.grid.x_min, 2_600_000.0 - 0.375);
    // Seven header lines: the cells are oblong (dx and dy).
    let first: Vec<f32> = text
        .lines()
        .nth(7)
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(first, [data[2 * cols + 3], data[cols + 3], data[3]]);
    // A rotated slope is refused, naming its azimuth and the GeoTIFF.
    let e = esri_ascii::encode_esri_ascii(&data, &g, Some(&frame(135))).unwrap_err();
    assert_eq!(e.azimuth_deg, 135.0);
    assert!(e.to_string().contains("GeoTIFF"), "{e}");
}
