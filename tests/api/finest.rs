//! Fields of a refined run on the uniform finest grid (`?grid=finest`, issue 29): twice the
//! cells each way, each base value repeated 2 × 2 where no patch is, inside the patch fine
//! cells whose 2 × 2 means are the base values (the solver averages down), the patches in
//! the metadata where the scenario puts them, GIS headers and pictures on the fine cells;
//! `grid=base` and a uniform run's `finest` are the bytes every download gave before.

use crate::common;

use std::time::Duration;

use chuteflow::encodings::Grid;
use chuteflow::encodings::esri_ascii::EsriAsciiGrid;
use chuteflow::encodings::figure::{CellSize, figure_size, plot_size};
use chuteflow::scenario::parse_scenario;
use common::{TestApp, config, read_npy, small_scenario, spawn, temp_db};
use serde_json::{Value, json};

/// The small scenario's base grid: 48 × 16 cells of 12.5 mm.
const ROWS: usize = 16;
const COLS: usize = 48;

async fn bytes(app: &TestApp, path: &str) -> (reqwest::header::HeaderMap, Vec<u8>) {
    let r = app.get(path).await;
    assert_eq!(r.status(), 200, "{path}");
    let headers = r.headers().clone();
    (headers, r.bytes().await.unwrap().to_vec())
}

async fn finished(app: &TestApp, scenario: &Value) -> String {
    let id = app.submit_ok(scenario).await;
    app.wait_status(&id, "successful", Duration::from_secs(180))
        .await;
    id
}

/// The small scenario with `refinement` set (and the flux named: the test does not depend
/// on it, but the default may change).
fn scenario(refinement: &str) -> Value {
    let mut s = small_scenario();
    s["numerics"] = json!({
        "max_time_step_s": null,
        "refinement": refinement,
        "flux": "kurganov_tadmor",
    });
    s
}

/// Asserts the finest download `fine` (2 ROWS × 2 COLS) against the base download `base`:
/// outside `rect` (base cells i0, j0, i1, j1) each base value repeated in its 2 × 2 fine
/// cells, exactly; inside it, with `averaged`, the mean of each fluid base cell's four fine
/// cells equal to its value to f32 round-off: the base cell is the f64 mean of the fine
/// ones rounded to f32, the mean here is taken of four f32 values, so they part by a few
/// ulps of the block's largest value (1e-6 relative is 8 ulps).
fn assert_composed(fine: &[f32], base: &[f32], rect: [usize; 4], averaged: bool, what: &str) {
    let [i0, j0, i1, j1] = rect;
    let at = |fi: usize, fj: usize| fine[fj * 2 * COLS + fi];
    let mut inside = 0;
    for j in 0..ROWS {
        for i in 0..COLS {
            let b = base[j * COLS + i];
            let block = [
                at(2 * i, 2 * j),
                at(2 * i + 1, 2 * j),
                at(2 * i, 2 * j + 1),
                at(2 * i + 1, 2 * j + 1),
            ];
            if !((i0..i1).contains(&i) && (j0..j1).contains(&j)) {
                assert_eq!(block, [b; 4], "{what}: base cell ({i}, {j}) repeated");
            } else if averaged && b != 0.0 {
                let mean = block.iter().map(|v| f64::from(*v)).sum::<f64>() / 4.0;
                let scale = block.iter().fold(0f32, |m, v| m.max(v.abs()));
                let tol = 1e-6 * f64::from(scale) + 1e-12;
                assert!(
                    (mean - f64::from(b)).abs() <= tol,
                    "{what}: ({i}, {j}) mean {mean} vs base {b}"
                );
                inside += 1;
            }
        }
    }
    if averaged {
        assert!(
            inside > 50,
            "{what}: {inside} fluid cells checked inside the patch"
        );
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn finest_grid_downloads_of_a_refined_run() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let s = scenario("obstacles");
    let id = finished(&app, &s).await;

    // The metadata: the scenario's one patch, in base cells and metres.
    let expected = parse_scenario(&s).unwrap().refinement_patches();
    assert_eq!(expected.len(), 1, "{expected:?}");
    let r = expected[0];
    let (_, list) = app.get_json(&format!("/jobs/{id}/snapshots")).await;
    let patches = list["patches"].as_array().expect("patches listed");
    assert_eq!(patches.len(), 1, "{list}");
    let p = &patches[0];
    assert_eq!(
        p["base_cells"],
        json!({ "i0": r.i0, "j0": r.j0, "i1": r.i1, "j1": r.j1 })
    );
    assert_eq!(p["ratio"], 2);
    assert_eq!(p["cells"], json!([2 * (r.i1 - r.i0), 2 * (r.j1 - r.j0)]));
    // The decimal quotients 0.6 m / 96 and 0.2 m / 32, as every header states cell sizes.
    let (dx, dy) = (0.00625, 0.00625);
    let near = |v: &Value, e: f64| (v.as_f64().unwrap() - e).abs() < 1e-12;
    assert!(near(&p["dx_m"], dx) && near(&p["dy_m"], dy), "{p}");
    assert!(near(&p["x0_m"], 2.0 * r.i0 as f64 * dx), "{p}");
    assert!(near(&p["x1_m"], 2.0 * r.i1 as f64 * dx), "{p}");
    assert!(near(&p["y0_m"], -0.1 + 2.0 * r.j0 as f64 * dy), "{p}");
    assert!(near(&p["y1_m"], -0.1 + 2.0 * r.j1 as f64 * dy), "{p}");
    let (_, result) = app.get_json(&format!("/jobs/{id}/results/result")).await;
    assert_eq!(
        result["patches"], list["patches"],
        "the result lists them too"
    );
    let rect = [r.i0, r.j0, r.i1, r.j1];
    // Not the whole grid: there are base cells outside it to compare.
    assert!(r.j0 > 0 && r.j1 < ROWS, "{r:?}");

    // Snapshot 2 (t = 0.5 s) and the deposit: h averaged down, u composed the same way.
    for (path, sep) in [
        (format!("/jobs/{id}/snapshots/2/h"), '?'),
        (format!("/jobs/{id}/snapshots/2/u"), '?'),
        (format!("/jobs/{id}/results/deposit?field=h"), '&'),
    ] {
        let (_, plain) = bytes(&app, &path).await;
        let (_, base) = bytes(&app, &format!("{path}{sep}grid=base")).await;
        assert_eq!(plain, base, "{path}: base is the default");
        let (base, rows, cols) = read_npy(&base);
        assert_eq!((rows, cols), (ROWS, COLS));
        let (headers, fine) = bytes(&app, &format!("{path}{sep}grid=finest")).await;
        let (fine, rows, cols) = read_npy(&fine);
        assert_eq!((rows, cols), (2 * ROWS, 2 * COLS), "{path}");
        assert_eq!(headers["x-array-shape"], "32,96");
        assert_eq!(headers["x-grid-spacing"], format!("{dx},{dy}").as_str());
        let averaged = !path.contains("/u");
        assert_composed(&fine, &base, rect, averaged, &path);
        if !averaged {
            // The velocity is not averaged down, but the patch holds the fine run's own.
            let base_of = |k: usize| base[(k / (2 * COLS) / 2) * COLS + k % (2 * COLS) / 2];
            assert!(
                (0..fine.len()).any(|k| fine[k] != base_of(k)),
                "{path}: the patch's fine cells are its own"
            );
        }
    }

    // The peak fields: on the finest grid too, each base value repeated outside the patch.
    let peak = format!("/jobs/{id}/results/peak?field=speed");
    let (_, base) = bytes(&app, &peak).await;
    let (_, fine) = bytes(&app, &format!("{peak}&grid=finest")).await;
    let ((base, ..), (fine, rows, _)) = (read_npy(&base), read_npy(&fine));
    assert_eq!(rows, 2 * ROWS);
    assert_composed(&fine, &base, rect, false, &peak);

    // GIS formats on the fine cells: the ASCII grid's cell size, the GeoTIFF's pixel scale.
    let deposit = format!("/jobs/{id}/results/deposit?field=h&grid=finest");
    let (headers, asc) = bytes(&app, &format!("{deposit}&f=asc")).await;
    assert_eq!(headers["x-grid-spacing"], format!("{dx},{dy}").as_str());
    let asc = EsriAsciiGrid::parse(&String::from_utf8(asc).unwrap()).unwrap();
    assert_eq!((asc.grid.rows, asc.grid.cols), (2 * ROWS, 2 * COLS));
    assert!((asc.grid.dx - dx).abs() < 1e-15, "{:?}", asc.grid);
    let (_, npy) = bytes(&app, &deposit).await;
    let (h, ..) = read_npy(&npy);
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&asc.values), bits(&h), "the finest NPY's values");
    let (headers, tiff) = bytes(&app, &format!("{deposit}&f=tiff")).await;
    assert_eq!(headers["x-array-shape"], "32,96");
    assert!(tiff.len() > 4 * 32 * 96, "a GeoTIFF of the fine cells");

    // Pictures: the composite at fine resolution (its size follows the fine grid), and the
    // base grid's; both outline the patch.
    let fine_grid = Grid::of_domain(2 * ROWS, 2 * COLS, 0.6, 0.2);
    let base_grid = Grid::of_domain(ROWS, COLS, 0.6, 0.2);
    for (grid, query) in [(fine_grid, "&grid=finest"), (base_grid, "")] {
        let path = format!("/jobs/{id}/results/deposit?field=h&f=png{query}");
        let (headers, png) = bytes(&app, &path).await;
        assert_eq!(headers["content-type"], "image/png");
        let decoder = png::Decoder::new(std::io::Cursor::new(&png[..]));
        let info = decoder.read_info().unwrap();
        let (w, h) = (info.info().width, info.info().height);
        assert_eq!(
            (w, h),
            figure_size(plot_size(&grid, CellSize::Auto).unwrap()),
            "{path}"
        );
    }

    // A bad grid: 400 problem+json naming the parameter.
    for path in [
        format!("/jobs/{id}/snapshots/2/h?grid=fine"),
        format!("/jobs/{id}/results/deposit?grid=coarse"),
        format!("/jobs/{id}/results/peak?field=h&grid="),
    ] {
        let r = app.get(&path).await;
        assert_eq!(r.status(), 400, "{path}");
        assert_eq!(r.headers()["content-type"], "application/problem+json");
        let problem: Value = r.json().await.unwrap();
        let detail = problem["detail"].as_str().unwrap();
        assert!(
            detail.starts_with("grid must be base or finest"),
            "{detail}"
        );
    }
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_uniform_run_gives_the_same_bytes_on_either_grid() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let s = scenario("none");
    let id = finished(&app, &s).await;
    let (_, list) = app.get_json(&format!("/jobs/{id}/snapshots")).await;
    assert_eq!(list["patches"], json!([]), "{list}");
    for path in [
        format!("/jobs/{id}/snapshots/1/h?"),
        format!("/jobs/{id}/results/deposit?field=v&"),
        format!("/jobs/{id}/results/peak?field=pressure&"),
    ] {
        let (_, plain) = bytes(&app, path.trim_end_matches(['?', '&'])).await;
        for f in ["", "&f=asc", "&f=tiff", "&f=png"] {
            let (_, a) = bytes(&app, &format!("{path}grid=base{f}")).await;
            let (_, b) = bytes(&app, &format!("{path}grid=finest{f}")).await;
            assert_eq!(a, b, "{path} {f}: finest is base for a uniform run");
            if f.is_empty() {
                assert_eq!(a, plain, "{path}: base is what the download gave before");
            }
        }
    }
    // The NPY is the offline run's deposit, bit for bit on one thread's sequence of f32
    // operations (as `assert_deposit_as_offline`).
    common::assert_deposit_as_offline(&app, &id, &s, "uniform deposit").await;
    app.stop().await;
}
