//! Field pictures and GIS/array exports end to end: the PNG figure's size follows `scale`,
//! its tEXt chunks hold the range `vmin`/`vmax` fix, the bare image is one pixel a cell and
//! honours the range; the ESRI ASCII grid, the GeoTIFF and the `.npz` hold exactly the NPY
//! download's values with the right grid; bad picture parameters are 400 naming them.

use crate::common;

use std::time::Duration;

use chuteflow::encodings::esri_ascii::EsriAsciiGrid;
use chuteflow::encodings::figure::{CellSize, figure_size, plot_size};
use chuteflow::encodings::{Grid, decode_npy};
use common::{TestApp, config, read_npy, small_scenario, spawn, temp_db};
use serde_json::{Value, json};

/// The small scenario's grid: 48 × 16 cells of 12.5 mm, x from 0, y from −0.1 m.
const ROWS: usize = 16;
const COLS: usize = 48;

async fn fetch(app: &TestApp, path: &str) -> (reqwest::header::HeaderMap, Vec<u8>) {
    let r = app.get(path).await;
    assert_eq!(r.status(), 200, "{path}");
    let headers = r.headers().clone();
    (headers, r.bytes().await.unwrap().to_vec())
}

/// (width, height, RGB, tEXt chunks) of a PNG.
fn decode(png: &[u8]) -> (u32, u32, Vec<u8>, Vec<(String, String)>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(png))
        .read_info()
        .unwrap();
    let text = reader
        .info()
        .uncompressed_latin1_text
        .iter()
        .map(|c| (c.keyword.clone(), c.text.clone()))
        .collect();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf, text)
}

fn text_value<'a>(text: &'a [(String, String)], key: &str) -> &'a str {
    let found = text.iter().find(|(k, _)| k == key);
    found
        .map(|(_, v)| v.as_str())
        .unwrap_or_else(|| panic!("no tEXt {key}: {text:?}"))
}

async fn finished_job(app: &TestApp, scenario: &Value) -> String {
    let id = app.submit_ok(scenario).await;
    app.wait_status(&id, "successful", Duration::from_secs(120))
        .await;
    id
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn pictures_and_gis_exports_of_a_real_run() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let id = finished_job(&app, &small_scenario()).await;
    let deposit = format!("/jobs/{id}/results/deposit");
    let grid = Grid::of_domain(ROWS, COLS, 0.6, 0.2);

    // The figure: its size follows scale; shown inline; the range in tEXt.
    let (headers, png) = fetch(&app, &format!("{deposit}?f=png&vmin=0&vmax=0.05")).await;
    assert_eq!(headers["content-type"], "image/png");
    let disposition = headers["content-disposition"].to_str().unwrap();
    assert!(
        disposition.starts_with("inline; filename=\""),
        "{disposition}"
    );
    assert!(disposition.ends_with("-deposit-h.png\""), "{disposition}");
    let (w, h, _, text) = decode(&png);
    assert_eq!(
        (w, h),
        figure_size(plot_size(&grid, CellSize::Auto).unwrap())
    );
    assert_eq!(text_value(&text, "vmin"), "0");
    assert_eq!(text_value(&text, "vmax"), "0.05");
    assert_eq!(text_value(&text, "units"), "m");
    assert_eq!(text_value(&text, "field"), "h");
    // Undrained: the final state, not a deposit (issue 30).
    assert!(text_value(&text, "Title").contains("final state (no drainage), t = 0.50 s"));
    let (_, peak) = fetch(
        &app,
        &format!("/jobs/{id}/results/peak?field=pressure&f=png"),
    )
    .await;
    let peak_text = decode(&peak).3;
    let title = text_value(&peak_text, "Title");
    assert!(title.contains("peak over t = 0.00 to 0.50 s"), "{title}");
    let (_, png2) = fetch(&app, &format!("{deposit}?f=png&scale=2")).await;
    let (_, png3) = fetch(&app, &format!("{deposit}?f=png&scale=3")).await;
    let (w2, _, _, _) = decode(&png2);
    let (w3, _, _, _) = decode(&png3);
    assert_eq!(
        w3 - w2,
        COLS as u32,
        "one pixel a cell more is {COLS} pixels wider"
    );
    assert_eq!(
        (w2, decode(&png2).1),
        figure_size((2 * COLS as u32, 2 * ROWS as u32))
    );
    // A snapshot's figure, by Accept.
    let r = app
        .client
        .get(app.url(&format!("/jobs/{id}/snapshots/1/u")))
        .header("accept", "image/png")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    let (_, _, _, text) = decode(&r.bytes().await.unwrap());
    assert_eq!(text_value(&text, "units"), "m/s");
    assert!(text_value(&text, "Title").starts_with("downslope velocity u, snapshot 1, t = 0.25 s"));

    // Bare: one pixel (or scale × scale) a cell, on the fixed range.
    let (_, bare) = fetch(&app, &format!("{deposit}?f=png&style=bare")).await;
    assert_eq!(decode(&bare).0 as usize, COLS);
    assert_eq!(decode(&bare).1 as usize, ROWS);
    let (_, bare) = fetch(
        &app,
        &format!("{deposit}?f=png&style=bare&scale=3&vmin=1&vmax=2"),
    )
    .await;
    let (bw, bh, rgb, text) = decode(&bare);
    assert_eq!((bw as usize, bh as usize), (3 * COLS, 3 * ROWS));
    assert_eq!(
        (text_value(&text, "vmin"), text_value(&text, "vmax")),
        ("1", "2")
    );
    // Every layer is thinner than 1 m: all flow is viridis' foot, the rest grain-free (light
    // grey) or obstacle (grey).
    let foot = rgb.chunks(3).filter(|p| *p == [68, 1, 84]).count();
    assert!(foot > 9 * 20, "{foot} pixels at the foot");
    let others = [[68, 1, 84], [225, 225, 225], [128, 128, 128]];
    assert!(rgb.chunks(3).all(|p| others.iter().any(|o| p == o)));

    // NPY: the reference values.
    let (npy_headers, npy) = fetch(&app, &format!("{deposit}?f=npy")).await;
    let (values, rows, cols) = read_npy(&npy);
    assert_eq!((rows, cols), (ROWS, COLS));
    let spacing = format!("{},{}", grid.dx, grid.dy);
    assert_eq!(npy_headers["x-grid-spacing"].to_str().unwrap(), spacing);
    assert!((grid.dx - 0.0125).abs() < 1e-15 && (grid.dy - 0.0125).abs() < 1e-15);

    // ESRI ASCII: header from the grid, north (largest y) first, exact values.
    let (headers, asc) = fetch(&app, &format!("{deposit}?f=asc")).await;
    assert_eq!(headers["content-type"], "text/plain");
    let asc = String::from_utf8(asc).unwrap();
    let header: Vec<Vec<&str>> = asc
        .lines()
        .take(6)
        .map(|l| l.split_whitespace().collect())
        .collect();
    assert_eq!(header[0], ["ncols", "48"]);
    assert_eq!(header[1], ["nrows", "16"]);
    assert_eq!(header[2], ["xllcorner", "0"]);
    assert_eq!(header[3], ["yllcorner", "-0.1"]);
    assert_eq!(header[4], ["cellsize", grid.dx.to_string().as_str()]);
    assert_eq!(header[5], ["NODATA_value", "-9999"]);
    let top: Vec<f32> = asc
        .lines()
        .nth(6)
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(
        top,
        values[(ROWS - 1) * COLS..],
        "first data line = row of largest y"
    );
    let parsed = EsriAsciiGrid::parse(&asc).unwrap();
    // One cellsize for square cells (dx and dy differ in the last bit of f64 here).
    assert_eq!(
        parsed.grid,
        Grid {
            dy: grid.dx,
            ..grid
        }
    );
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&parsed.values), bits(&values));

    // GeoTIFF: the same values north-up, pixel scale and tie point of the local frame.
    let r = app
        .client
        .get(app.url(&deposit))
        .header("accept", "image/tiff")
        .send()
        .await
        .unwrap();
    assert_eq!(
        r.headers()["content-type"],
        "image/tiff; application=geotiff"
    );
    let tiff_bytes = r.bytes().await.unwrap();
    let mut decoder = tiff::decoder::Decoder::new(std::io::Cursor::new(tiff_bytes)).unwrap();
    assert_eq!(decoder.dimensions().unwrap(), (COLS as u32, ROWS as u32));
    let tiff::decoder::DecodingResult::F32(samples) = decoder.read_image().unwrap() else {
        panic!("GeoTIFF samples are not f32");
    };
    let north_up: Vec<f32> = (0..ROWS)
        .rev()
        .flat_map(|j| values[j * COLS..(j + 1) * COLS].to_vec())
        .collect();
    assert_eq!(bits(&samples), bits(&north_up));
    use tiff::tags::Tag;
    assert_eq!(
        decoder.get_tag_f64_vec(Tag::Unknown(33550)).unwrap(),
        [grid.dx, grid.dy, 0.0]
    );
    let tiepoint = decoder.get_tag_f64_vec(Tag::Unknown(33922)).unwrap();
    assert_eq!(tiepoint, [0.0, 0.0, 0.0, 0.0, grid.y_max(), 0.0]);
    assert!(
        (tiepoint[4] - 0.1).abs() < 1e-12,
        "raster corner at the top edge, y = +0.1 m"
    );

    // .npz: the field as h with x, y cell centres.
    let (headers, npz) = fetch(&app, &format!("/jobs/{id}/snapshots/1/v?f=npz")).await;
    assert_eq!(headers["content-type"], "application/zip");
    let (_, v_npy) = fetch(&app, &format!("/jobs/{id}/snapshots/1/v")).await;
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(npz)).unwrap();
    let mut entry = |name: &str| {
        let mut out = Vec::new();
        std::io::Read::read_to_end(&mut zip.by_name(name).unwrap(), &mut out).unwrap();
        out
    };
    assert_eq!(
        decode_npy(&entry("v.npy")).unwrap(),
        decode_npy(&v_npy).unwrap()
    );
    let x = entry("x.npy");
    let first_x = f64::from_le_bytes(x[x.len() - 8 * COLS..][..8].try_into().unwrap());
    assert_eq!(first_x, grid.x_centres()[0]);
    assert!((first_x - 0.00625).abs() < 1e-15);
    assert_eq!(x.len() % 64, (8 * COLS) % 64, "x holds {COLS} f64");
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bad_picture_parameters_are_400_naming_them() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    // 300 × 60 cells: scale 16 would draw 4800 pixels wide.
    let mut wide = small_scenario();
    wide["domain"] = json!({ "length_m": 0.6, "width_m": 0.12, "cells_x": 300, "cells_y": 60 });
    wide["schedule"] =
        json!({ "end_time_s": 0.02, "drain_start_s": null, "snapshot_interval_s": 0.02 });
    let id = finished_job(&app, &wide).await;
    for (query, parameter) in [
        ("vmin=abc", "vmin"),
        ("vmin=NaN", "vmin"),
        ("vmax=inf", "vmax"),
        ("vmin=2&vmax=1", "vmin"),
        ("vmin=5", "vmin"),
        ("scale=0", "scale"),
        ("scale=17", "scale"),
        ("scale=1.5", "scale"),
        ("scale=16", "scale"),
        ("style=fancy", "style"),
        ("f=gif", "f"),
    ] {
        let format = if query.starts_with("f=") {
            ""
        } else {
            "f=png&"
        };
        let (status, problem) = app
            .get_json(&format!("/jobs/{id}/results/deposit?{format}{query}"))
            .await;
        assert_eq!(status, 400, "{query}: {problem}");
        let detail = problem["detail"].as_str().unwrap();
        assert!(detail.starts_with(parameter), "{query}: {detail}");
    }
    let (status, _) = app
        .get_json(&format!(
            "/jobs/{id}/snapshots/0/h?f=png&style=bare&scale=14"
        ))
        .await;
    assert_eq!(status, 400, "bare 300 × 14 pixels is over the bound too");
    let r = app
        .get(&format!(
            "/jobs/{id}/results/deposit?f=png&style=bare&scale=13"
        ))
        .await;
    assert_eq!(r.status(), 200);
    app.stop().await;
}
