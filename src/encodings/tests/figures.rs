//! The field figures: sizes that follow `scale` within bounds, and what is drawn where.

use super::{decode_png, pixel, png_text};
use crate::encodings::figure::*;
use crate::encodings::png_image::SOLID;
use crate::encodings::{ColourScale, Grid, Quantity};

fn square(rows: usize, cols: usize) -> Grid {
    Grid::of_domain(rows, cols, cols as f64 * 1e-3, rows as f64 * 1e-3)
}

#[test]
fn plot_size_follows_scale_within_bounds() {
    let g = square(120, 360);
    assert_eq!(plot_size(&g, CellSize::Pixels(3)), Ok((1080, 360)));
    assert_eq!(plot_size(&g, CellSize::Pixels(1)), Ok((360, 120)));
    assert_eq!(plot_size(&g, CellSize::Auto), Ok((1080, 360)));
    assert_eq!(
        plot_size(&g, CellSize::Pixels(0)),
        Err(SizeError::OutOfRange)
    );
    assert_eq!(
        plot_size(&g, CellSize::Pixels(17)),
        Err(SizeError::OutOfRange)
    );
    let big = square(360, 1200);
    assert_eq!(plot_size(&big, CellSize::Auto), Ok((1200, 360)));
    assert!(matches!(
        plot_size(&big, CellSize::Pixels(4)),
        Err(SizeError::TooLarge { width: 4800, .. })
    ));
    // A 4M-cell grid: one pixel a cell fits; a longer one is downsampled by default.
    assert_eq!(
        plot_size(&square(1000, 4000), CellSize::Auto),
        Ok((4000, 1000))
    );
    assert_eq!(
        plot_size(&square(500, 8192), CellSize::Auto),
        Ok((4096, 250))
    );
    // Oblong cells keep the domain's proportions.
    let oblong = Grid { dy: 2e-3, ..g };
    assert_eq!(plot_size(&oblong, CellSize::Pixels(2)), Ok((720, 480)));
    assert_eq!(check_bare_scale(&square(10, 10_000), 1), Ok(()));
    assert!(check_bare_scale(&square(10, 3000), 2).is_err());
    assert_eq!(check_bare_scale(&square(10, 300), 13), Ok(()));
}

/// A 40 × 20-cell thickness field: its first 10 columns grain-free, the rest at the top of
/// the scale, a 4 × 4-cell obstacle in the upper half.
fn figure_png(scale: u32) -> (Vec<u8>, (u32, u32)) {
    figure_png_with(scale, &[])
}

/// [`figure_png`] with refinement `patches` outlined.
fn figure_png_with(scale: u32, patches: &[[f64; 4]]) -> (Vec<u8>, (u32, u32)) {
    let (rows, cols) = (20, 40);
    let g = square(rows, cols);
    let mut h = vec![0.01f32; rows * cols];
    let mut solid = vec![false; rows * cols];
    for j in 0..rows {
        for i in 0..cols {
            if i < 10 {
                h[j * cols + i] = 0.0;
            }
            if (20..24).contains(&i) && (12..16).contains(&j) {
                solid[j * cols + i] = true;
            }
        }
    }
    let grain_free: Vec<bool> = h.iter().map(|v| *v < 1e-3).collect();
    let plot_px = plot_size(&g, CellSize::Pixels(scale)).unwrap();
    let quantity = Quantity::of_field("h");
    let figure = FieldFigure {
        values: &h,
        solid: &solid,
        grain_free: &grain_free,
        grid: g,
        scale: ColourScale::Thickness {
            min_m: 0.0,
            max_m: 0.01,
            grain_free_below_m: 1e-3,
        },
        quantity: &quantity,
        title: "thickness h, final deposit, t = 1.00 s",
        grain_free_note: "grain-free: h < 1.00 mm",
        plot_px,
        patches,
    };
    let text = vec![("vmin".to_string(), "0".to_string())];
    (figure.render_png(&text).unwrap(), plot_px)
}

#[test]
fn figure_draws_field_outline_hatch_and_frame() {
    let (png, plot_px) = figure_png(4);
    assert_eq!(plot_px, (160, 80));
    assert_eq!(png_text(&png), [("vmin".to_string(), "0".to_string())]);
    let (w, h, rgb) = decode_png(&png);
    assert_eq!((w, h), figure_size(plot_px));
    // The field's drawing starts below the title, right of the y axis.
    let (x0, y0) = (LEFT_PX, TITLE_PX + TOP_PX);
    let at = |px: u32, py: u32| pixel(&rgb, w, x0 + px, y0 + py);
    let hatch = [HATCH_INK, HATCH_PAPER];
    assert!(
        hatch.contains(&at(1, 1)),
        "grain-free top-left: {:?}",
        at(1, 1)
    );
    assert!(hatch.contains(&at(39, 78)));
    assert_eq!(at(45, 40), [253, 231, 37], "top of viridis");
    assert_eq!(at(159, 79), [253, 231, 37]);
    // Obstacle: columns 20..24 = pixels 80..96; rows 12..16 = pixels 16..32 from the top.
    assert_eq!(at(88, 24), SOLID, "inside the obstacle");
    assert_eq!(at(80, 24), OUTLINE, "its outline");
    assert_eq!(at(88, 16), OUTLINE);
    assert_eq!(at(88, 34), [253, 231, 37], "below it: flow");
    let count = |c: [u8; 3]| rgb.chunks(3).filter(|p| *p == c).count();
    assert!(count(HATCH_INK) + count(HATCH_PAPER) >= 40 * 80);
    assert_eq!(
        count([68, 1, 84]),
        0,
        "no pixel is viridis' foot: grain-free is apart"
    );
    // Text and ticks outside the field.
    let ink = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| !(x0..x0 + 160).contains(&x) || !(y0..y0 + 80).contains(&y))
        .filter(|&(x, y)| pixel(&rgb, w, x, y).iter().all(|&c| c < 100))
        .count();
    assert!(ink > 500, "{ink} dark pixels of text");
    // One more pixel a cell: 40 columns wider.
    let (bigger, _) = figure_png(5);
    assert_eq!(decode_png(&bigger).0, w + 40);
}

#[test]
fn figure_outlines_refinement_patches() {
    // A patch over cells 28..36 × 2..8 of the 1 mm cells (x 28–36 mm, y −8 to −2 mm): at 4
    // pixels a cell, pixels 112..144 across and 48..72 down from the top.
    let patch = [28e-3, -8e-3, 36e-3, -2e-3];
    let (png, _) = figure_png_with(4, &[patch]);
    let (w, _, rgb) = decode_png(&png);
    let (x0, y0) = (LEFT_PX, TITLE_PX + TOP_PX);
    let at = |px: u32, py: u32| pixel(&rgb, w, x0 + px, y0 + py);
    for (px, py) in [(112, 60), (113, 60), (143, 60), (128, 48), (128, 71)] {
        assert!(PATCH_DASH.contains(&at(px, py)), "edge ({px}, {py})");
    }
    // Inside and outside it: the field (top of viridis), unchanged.
    for (px, py) in [(128, 60), (114, 60), (110, 60), (128, 46), (128, 74)] {
        assert_eq!(at(px, py), [253, 231, 37], "({px}, {py})");
    }
    // Without the patch those edge pixels are the field too.
    let (plain, _) = figure_png(4);
    let (_, _, plain) = decode_png(&plain);
    assert_eq!(pixel(&plain, w, x0 + 112, y0 + 60), [253, 231, 37]);
}
