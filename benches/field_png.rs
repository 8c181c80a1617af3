//! Criterion benchmark of the field downloads' encoders on the paper's 1200 × 360 grid: the
//! PNG figure at the default scale, the bare PNG, the ESRI ASCII grid and the GeoTIFF, on a
//! deposit-like field (a pile upstream of a block, a grain-free wake).
//! `cargo bench --bench field_png`.

use criterion::{Criterion, criterion_group, criterion_main};

use chuteflow::encodings::figure::{CellSize, FieldFigure, plot_size};
use chuteflow::encodings::{
    ColourScale, Grid, Quantity, auto_scale, encode_png, esri_ascii, geotiff, geotiff_stream,
};

fn field(grid: &Grid) -> (Vec<f32>, Vec<bool>) {
    let (xs, ys) = (grid.x_centres(), grid.y_centres());
    let mut h = Vec::with_capacity(grid.rows * grid.cols);
    let mut solid = Vec::with_capacity(grid.rows * grid.cols);
    for y in &ys {
        for x in &xs {
            let block = (0.5..0.53).contains(x) && y.abs() < 0.04;
            let pile = 0.016 * (-((x - 0.49) / 0.05).powi(2) - (y / 0.04).powi(2)).exp();
            let wake = (0.53..0.6).contains(x) && y.abs() < 0.03;
            solid.push(block);
            h.push(if block || wake {
                0.0
            } else {
                (8e-4 + pile) as f32
            });
        }
    }
    (h, solid)
}

fn encoders(c: &mut Criterion) {
    let grid = Grid::of_domain(360, 1200, 1.2, 0.36);
    let (h, solid) = field(&grid);
    let grain = 3.5e-4;
    let scale: ColourScale = auto_scale("h", &h, grain);
    let grain_free: Vec<bool> = h
        .iter()
        .zip(&solid)
        .map(|(v, s)| *v < 3.5e-4 && !s)
        .collect();
    let quantity = Quantity::of_field("h");
    let figure = FieldFigure {
        values: &h,
        solid: &solid,
        grain_free: &grain_free,
        grid,
        scale,
        quantity: &quantity,
        title: "thickness h, final deposit, t = 20.00 s",
        grain_free_note: "grain-free: h < 0.35 mm (one grain)",
        plot_px: plot_size(&grid, CellSize::Auto).unwrap(),
        patches: &[],
    };
    let bytes = figure.render_png(&[]).unwrap();
    eprintln!("figure PNG: {} bytes", bytes.len());
    let mut group = c.benchmark_group("field_png");
    group.sample_size(10);
    group.bench_function("figure_1200x360_default_scale", |b| {
        b.iter(|| figure.render_png(&[]).unwrap())
    });
    group.bench_function("bare_png_1200x360", |b| {
        b.iter(|| encode_png(&h, grid.rows, grid.cols, &solid, scale))
    });
    group.bench_function("esri_ascii_1200x360", |b| {
        b.iter(|| esri_ascii::encode_esri_ascii(&h, &grid, None).unwrap())
    });
    let info = geotiff::FieldInfo::of_field("h", "final deposit", None);
    group.bench_function("geotiff_1200x360", |b| {
        b.iter(|| geotiff_stream::encode_geotiff(&h, &grid, &info).unwrap())
    });
    group.finish();
}

criterion_group!(benches, encoders);
criterion_main!(benches);
