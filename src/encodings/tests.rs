use super::png_image::{GRAIN_FREE, SOLID};
use super::*;

mod figures;
mod gis;

fn ramp(rows: usize, cols: usize) -> Vec<f32> {
    (0..rows * cols).map(|k| k as f32 * 0.25 - 3.0).collect()
}

/// Decodes a PNG into (width, height, RGB bytes).
fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// The tEXt chunks of a PNG as (keyword, text).
fn png_text(bytes: &[u8]) -> Vec<(String, String)> {
    let reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    reader
        .info()
        .uncompressed_latin1_text
        .iter()
        .map(|c| (c.keyword.clone(), c.text.clone()))
        .collect()
}

fn pixel(rgb: &[u8], width: u32, x: u32, y: u32) -> [u8; 3] {
    let k = 3 * (y * width + x) as usize;
    [rgb[k], rgb[k + 1], rgb[k + 2]]
}

#[test]
fn npy_round_trip_and_header() {
    for (rows, cols) in [(3, 5), (1, 1), (360, 1200), (17, 4)] {
        let data = ramp(rows, cols);
        let bytes = encode_npy(&data, rows, cols);
        assert_eq!(&bytes[..6], b"\x93NUMPY");
        assert_eq!(&bytes[6..8], &[1, 0], "version 1.0");
        let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + header_len) % 64, 0, "header padded to 64 bytes");
        let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
        assert!(header.contains("'descr': '<f4'"), "{header}");
        assert!(header.contains("'fortran_order': False"), "{header}");
        assert!(
            header.contains(&format!("'shape': ({rows}, {cols})")),
            "{header}"
        );
        assert!(header.ends_with('\n'));
        assert_eq!(bytes.len(), 10 + header_len + 4 * rows * cols);
        let (back, r, c) = decode_npy(&bytes).unwrap();
        assert_eq!((r, c), (rows, cols));
        assert_eq!(back, data);
    }
}

#[test]
fn npy_decoder_rejects_other_arrays() {
    let good = encode_npy(&[1.0, 2.0], 1, 2);
    assert!(matches!(
        decode_npy(b"not an npy file"),
        Err(FieldsError::NotNpy)
    ));
    // Same-length byte replacements inside the header.
    let swap = |from: &str, to: &str| {
        assert_eq!(from.len(), to.len());
        let mut b = good.clone();
        let at = b
            .windows(from.len())
            .position(|w| w == from.as_bytes())
            .unwrap();
        b[at..at + to.len()].copy_from_slice(to.as_bytes());
        b
    };
    assert!(matches!(
        decode_npy(&swap("'<f4'", "'<f8'")),
        Err(FieldsError::UnsupportedDtype(_))
    ));
    assert!(matches!(
        decode_npy(&swap("False", "True ")),
        Err(FieldsError::FortranOrder)
    ));
    assert!(matches!(
        decode_npy(&swap("(1, 2)", "(2,)  ")),
        Err(FieldsError::NotTwoDimensional(_))
    ));
    assert!(matches!(
        decode_npy(&good[..good.len() - 1]),
        Err(FieldsError::LengthMismatch { .. })
    ));
}

#[test]
fn raw_little_endian_round_trip() {
    let data = [1.5f32, -0.0, f32::MAX, 3.25e-7];
    let bytes = encode_raw_le(&data);
    assert_eq!(bytes.len(), 16);
    assert_eq!(&bytes[..4], &1.5f32.to_le_bytes());
    assert_eq!(decode_raw_le(&bytes).unwrap(), data);
    assert!(decode_raw_le(&bytes[..5]).is_err());
}

#[test]
fn png_has_grid_size_orientation_and_special_colours() {
    let (rows, cols) = (4, 6);
    let grain = 1e-3;
    let mut h = vec![5e-3f32; rows * cols];
    let mut solid = vec![false; rows * cols];
    solid[cols + 2] = true; // row 1, column 2
    h[3 * cols] = 1e-4; // last row (top of the image), column 0: grain-free
    h[5] = 1e-2; // row 0 (bottom of the image), column 5: the maximum
    let scale = auto_scale("h", &h, grain);
    assert_eq!(
        scale,
        ColourScale::Thickness {
            min_m: 0.0,
            max_m: 1e-2,
            grain_free_below_m: 1e-3
        }
    );
    let (w, ht, rgb) = decode_png(&encode_png(&h, rows, cols, &solid, scale));
    assert_eq!((w, ht), (cols as u32, rows as u32));
    // Grid row j is image row rows − 1 − j.
    assert_eq!(pixel(&rgb, w, 2, 2), SOLID);
    assert_eq!(pixel(&rgb, w, 0, 0), GRAIN_FREE);
    assert_eq!(
        pixel(&rgb, w, 5, 3),
        [253, 231, 37],
        "maximum = top of viridis"
    );
    assert_eq!(pixel(&rgb, w, 1, 1), scale.colour(5e-3));
    // Upscaled: every cell a 3 × 3 block.
    let (w3, h3, rgb3) = decode_png(&encode_png_with_text(&h, rows, cols, &solid, scale, 3, &[]));
    assert_eq!((w3, h3), (18, 12));
    assert_eq!(pixel(&rgb3, w3, 7, 7), SOLID);
    assert_eq!(pixel(&rgb3, w3, 2, 2), GRAIN_FREE);
}

#[test]
fn png_velocity_and_mask_scales() {
    let u = [-2.0f32, 0.0, 1.0, 2.0];
    let scale = auto_scale("u", &u, 1e-3);
    assert_eq!(
        scale,
        ColourScale::Diverging {
            min: -2.0,
            max: 2.0
        }
    );
    assert_eq!(scale.colour(0.0), [247, 247, 247]);
    assert_eq!(scale.colour(-2.0), [33, 102, 172]);
    assert_eq!(scale.colour(2.0), [178, 24, 43]);
    assert_eq!(scale.colour(f32::NAN), [0, 0, 0]);
    assert_eq!(auto_scale("static", &[0.0, 1.0], 1e-3), ColourScale::Mask);
    assert_eq!(ColourScale::Mask.colour(0.0), [255, 255, 255]);
    assert_eq!(ColourScale::Mask.colour(1.0), [40, 40, 40]);
    let (w, h, rgb) = decode_png(&encode_png(&[0.0, 1.0], 1, 2, &[], ColourScale::Mask));
    assert_eq!((w, h), (2, 1));
    assert_eq!(pixel(&rgb, w, 0, 0), [255, 255, 255]);
    assert_eq!(pixel(&rgb, w, 1, 0), [40, 40, 40]);
    // An all-zero velocity field still gets a usable scale.
    assert_eq!(
        auto_scale("v", &[0.0; 4], 1e-3).colour(0.0),
        [247, 247, 247]
    );
}

#[test]
fn fixed_range_and_grain_free_apart_from_the_colour_map() {
    let auto = auto_scale("h", &[0.0, 0.004], 1e-3);
    let fixed = auto.with_range(0.002, 0.01);
    assert_eq!(fixed.range(), (0.002, 0.01));
    // 0.002 is the foot of the fixed range, 0.004 no longer the top.
    assert_eq!(fixed.colour(0.002), [68, 1, 84]);
    assert_ne!(fixed.colour(0.004), [253, 231, 37]);
    assert_eq!(auto.colour(0.004), [253, 231, 37]);
    // Grain-free is far from viridis' dark purple foot.
    let distance = |a: [u8; 3], b: [u8; 3]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (i32::from(*x) - i32::from(y)).abs())
            .sum::<i32>()
    };
    assert_eq!(fixed.colour(1e-4), GRAIN_FREE);
    assert!(distance(GRAIN_FREE, [68, 1, 84]) > 300);
    assert_eq!(
        fixed.ramp(1e-4),
        [68, 1, 84],
        "the colour bar shows the map itself"
    );
    let u = auto_scale("u", &[-1.0, 1.0], 1e-3).with_range(0.0, 4.0);
    assert_eq!(u.colour(2.0), [247, 247, 247], "white at the midpoint");
}

#[test]
fn png_text_chunks_hold_the_range() {
    let text = vec![
        ("vmin".to_string(), "0".to_string()),
        ("vmax".to_string(), "0.02".to_string()),
        ("units".to_string(), "m".to_string()),
    ];
    let scale = auto_scale("h", &[0.0, 1.0], 1e-3);
    let png = encode_png_with_text(&[0.0, 1.0], 1, 2, &[], scale, 2, &text);
    assert_eq!(png_text(&png), text);
    assert_eq!(decode_png(&png).0, 4);
}

fn grid(rows: usize, cols: usize) -> Grid {
    Grid::of_domain(rows, cols, 0.25 * cols as f64, 0.25 * rows as f64)
}

#[test]
fn esri_ascii_round_trip_header_and_row_order() {
    let (rows, cols) = (3, 4);
    let mut data: Vec<f32> = (0..rows * cols).map(|k| k as f32 / 3.0 + 1e-7).collect();
    data[1] = f32::NAN;
    let g = grid(rows, cols);
    let text = String::from_utf8(esri_ascii::encode_esri_ascii(&data, &g, None).unwrap()).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "ncols        4");
    assert_eq!(lines[1], "nrows        3");
    assert_eq!(lines[2], "xllcorner    0");
    assert_eq!(lines[3], "yllcorner    -0.375");
    assert_eq!(lines[4], "cellsize     0.25");
    assert_eq!(lines[5], "NODATA_value -9999");
    // The first data line is the row of largest y (row 2), the last one row 0.
    assert!(
        lines[6].starts_with(&format!("{} ", data[8])),
        "{}",
        lines[6]
    );
    assert_eq!(lines[8].split(' ').nth(1), Some("-9999"));
    let back = esri_ascii::EsriAsciiGrid::parse(&text).unwrap();
    assert_eq!(back.grid, g);
    assert_eq!(back.nodata, Some(esri_ascii::NODATA));
    for (k, (a, b)) in back.values.iter().zip(&data).enumerate() {
        if k == 1 {
            assert_eq!(*a, esri_ascii::NODATA);
        } else {
            assert_eq!(a.to_bits(), b.to_bits(), "cell {k}");
        }
    }
    // Non-square cells: GDAL's dx/dy lines, no stretched cellsize.
    let oblong = Grid { dy: 0.5, ..g };
    let text =
        String::from_utf8(esri_ascii::encode_esri_ascii(&data, &oblong, None).unwrap()).unwrap();
    assert!(!text.contains("cellsize"));
    assert!(text.contains("dx           0.25\ndy           0.5\n"));
    assert_eq!(
        esri_ascii::EsriAsciiGrid::parse(&text).unwrap().grid,
        oblong
    );
    assert!(matches!(
        esri_ascii::EsriAsciiGrid::parse(
            "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1\n"
        ),
        Err(esri_ascii::EsriAsciiError::Count { actual: 1, .. })
    ));
}

#[test]
fn npz_holds_the_field_and_its_coordinates() {
    use std::io::Read;
    let (rows, cols) = (2, 3);
    let data = ramp(rows, cols);
    let g = grid(rows, cols);
    let bytes = npz::encode_npz("u", &data, &g).unwrap();
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut names: Vec<String> = zip.file_names().map(|n| n.unwrap().into_owned()).collect();
    names.sort();
    assert_eq!(names, ["u.npy", "x.npy", "y.npy"]);
    let mut entry = |name: &str| {
        let mut out = Vec::new();
        zip.by_name(name).unwrap().read_to_end(&mut out).unwrap();
        out
    };
    assert_eq!(decode_npy(&entry("u.npy")).unwrap(), (data, rows, cols));
    let f64s = |npy: Vec<u8>| -> Vec<f64> {
        let header_len = u16::from_le_bytes([npy[8], npy[9]]) as usize;
        let header = std::str::from_utf8(&npy[10..10 + header_len])
            .unwrap()
            .to_string();
        assert!(
            header.contains("'descr': '<f8'") && header.contains("'shape': ("),
            "{header}"
        );
        npy[10 + header_len..]
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect()
    };
    assert_eq!(f64s(entry("x.npy")), [0.125, 0.375, 0.625]);
    assert_eq!(f64s(entry("y.npy")), [-0.125, 0.125]);
}
