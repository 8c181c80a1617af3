//! Field figures a reader understands on their own: the field drawn to scale with axes in
//! metres (x downslope, y across), a colour bar with units, a title, the obstacles filled
//! grey with a dark outline, and grain-free cells hatched light grey (apart from every
//! colour map's low end). The frame, ticks and text are drawn by plotters with the embedded
//! font ([`super::plot`], the one home of chart drawing); the field itself is copied into the
//! plotting area pixel by pixel afterwards, so a cell is exactly `scale` pixels wide.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::colour_bar::ColourBar;
use super::plot::{PlotError, Raster, failed, register_font};
use super::png_image::{ColourScale, SOLID, encode_rgb_with_text};
use super::{Grid, Quantity};

/// Largest `scale` (pixels a cell side).
pub const MAX_CELL_PX: u32 = 16;
/// Largest side of a field's drawing (pixels): bounds the memory and time of a picture of a
/// large grid (a 4M-cell grid is drawn downsampled by default).
pub const MAX_SIDE_PX: u32 = 4096;
/// The width a default figure's field is drawn near (whole pixels a cell, up to the bound).
const DEFAULT_WIDTH_PX: f64 = 1100.0;

// Layout (pixels).
pub(super) const TITLE_PX: u32 = 40;
pub(super) const TOP_PX: u32 = 12;
pub(super) const LEFT_PX: u32 = 80;
const BOTTOM_PX: u32 = 52;
const GAP_PX: u32 = 28;
const BAR_PX: u32 = 112;
const LEGEND_PX: u32 = 30;
/// The colour bar is at least this tall, however thin the domain.
pub(super) const MIN_BODY_PX: u32 = 240;

pub(super) const OUTLINE: [u8; 3] = [20, 20, 20];
pub(super) const HATCH_INK: [u8; 3] = [175, 175, 175];
pub(super) const HATCH_PAPER: [u8; 3] = [238, 238, 238];
/// The two colours of a refinement patch's dashed outline (visible on every colour map).
pub const PATCH_DASH: [[u8; 3]; 2] = [[0, 0, 0], [255, 255, 255]];
/// Pixels of one dash of a patch outline, and the outline's width.
const DASH_PX: i64 = 5;
const PATCH_LINE_PX: i64 = 2;

/// The hatch of grain-free cells at pixel (x, y) of the figure: thin diagonal lines.
fn hatch(x: i64, y: i64) -> [u8; 3] {
    if (x + y).rem_euclid(7) < 2 {
        HATCH_INK
    } else {
        HATCH_PAPER
    }
}

/// Pixels a cell is drawn with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellSize {
    /// Whole pixels a cell so that the field is about 1100 pixels wide; downsampled when
    /// even one pixel a cell passes [`MAX_SIDE_PX`].
    Auto,
    /// This many pixels a cell side (1 ..= [`MAX_CELL_PX`]).
    Pixels(u32),
}

/// A requested picture size that is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SizeError {
    #[error("scale must be a whole number of pixels a cell from 1 to {MAX_CELL_PX}")]
    OutOfRange,
    #[error(
        "scale {scale} draws this {cols} × {rows}-cell grid {width} × {height} pixels; at most \
         {MAX_SIDE_PX} a side (omit scale for a picture that fits)"
    )]
    TooLarge {
        scale: u32,
        cols: usize,
        rows: usize,
        width: u64,
        height: u64,
    },
}

/// Checks `scale` against the size bounds for a picture of `grid`: (width, height) in
/// pixels of the field, the cells' proportions kept (`dy / dx`).
pub fn plot_size(grid: &Grid, cell: CellSize) -> Result<(u32, u32), SizeError> {
    let aspect = grid.dy / grid.dx;
    let size = |px_per_cell: f64| {
        let w = (grid.cols as f64 * px_per_cell).round().max(1.0) as u64;
        let h = (grid.rows as f64 * aspect * px_per_cell).round().max(1.0) as u64;
        (w, h)
    };
    let fits = |(w, h): (u64, u64)| w <= u64::from(MAX_SIDE_PX) && h <= u64::from(MAX_SIDE_PX);
    let (w, h) = match cell {
        CellSize::Pixels(s) if !(1..=MAX_CELL_PX).contains(&s) => {
            return Err(SizeError::OutOfRange);
        }
        CellSize::Pixels(s) => {
            let (width, height) = size(f64::from(s));
            if !fits((width, height)) {
                return Err(SizeError::TooLarge {
                    scale: s,
                    cols: grid.cols,
                    rows: grid.rows,
                    width,
                    height,
                });
            }
            (width, height)
        }
        CellSize::Auto => {
            let longest = (grid.cols as f64).max(grid.rows as f64 * aspect);
            let whole = (DEFAULT_WIDTH_PX / longest)
                .floor()
                .clamp(1.0, f64::from(MAX_CELL_PX));
            let wanted = size(whole);
            if fits(wanted) {
                wanted
            } else {
                size(f64::from(MAX_SIDE_PX) / longest)
            }
        }
    };
    Ok((
        w.min(u64::from(MAX_SIDE_PX)) as u32,
        h.min(u64::from(MAX_SIDE_PX)) as u32,
    ))
}

/// Checks the `scale` of a bare picture (one block of `scale` pixels a cell): one pixel a
/// cell always; larger blocks within [`MAX_SIDE_PX`] a side.
pub fn check_bare_scale(grid: &Grid, scale: u32) -> Result<(), SizeError> {
    if scale == 1 {
        return Ok(());
    }
    let square = Grid {
        dy: grid.dx,
        ..*grid
    };
    plot_size(&square, CellSize::Pixels(scale)).map(|_| ())
}

/// The size of a figure whose field is drawn `plot_px` pixels: margins for the title, the
/// axes, the colour bar and the legend around it.
pub fn figure_size((pw, ph): (u32, u32)) -> (u32, u32) {
    (
        LEFT_PX + pw + GAP_PX + BAR_PX,
        TITLE_PX + TOP_PX + ph.max(MIN_BODY_PX) + BOTTOM_PX + LEGEND_PX,
    )
}

/// A field drawn as a figure.
pub struct FieldFigure<'a> {
    /// Row-major [rows][cols], row 0 at the smallest y.
    pub values: &'a [f32],
    /// Obstacle cells (empty: none).
    pub solid: &'a [bool],
    /// Grain-free cells (empty: none marked).
    pub grain_free: &'a [bool],
    pub grid: Grid,
    pub scale: ColourScale,
    pub quantity: &'a Quantity,
    pub title: &'a str,
    /// The legend's words for the hatch, e.g. "grain-free (h < 0.50 mm)".
    pub grain_free_note: &'a str,
    /// Pixels of the field's drawing, from [`plot_size`].
    pub plot_px: (u32, u32),
    /// The refinement patches to outline, each [x0, y0, x1, y1] (m) on the grid's axes
    /// (empty: a uniform run).
    pub patches: &'a [[f64; 4]],
}

impl FieldFigure<'_> {
    /// The figure as PNG bytes with `text` as tEXt chunks.
    pub fn render_png(&self, text: &[(String, String)]) -> Result<Vec<u8>, PlotError> {
        let (rows, cols) = (self.grid.rows, self.grid.cols);
        assert_eq!(
            self.values.len(),
            rows * cols,
            "field length does not match its grid"
        );
        register_font();
        let body = self.plot_px.1.max(MIN_BODY_PX);
        let (width, height) = figure_size(self.plot_px);
        let mut rgb = vec![255u8; width as usize * height as usize * 3];
        let (plot, swatch, bar) = {
            let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
            let drawn = self.draw_frame(&root, body)?;
            root.present().map_err(failed)?;
            drawn
        };
        self.paint_field(&mut rgb, width, plot);
        self.paint_patches(&mut rgb, width, plot);
        bar.paint(&mut rgb, width);
        if let Some((x0, y0, side)) = swatch {
            for y in y0..y0 + side {
                for x in x0..x0 + side {
                    put(&mut rgb, width, x, y, hatch(x, y));
                }
            }
        }
        Ok(encode_rgb_with_text(&rgb, width, height, text))
    }

    /// Title, axes, colour bar and legend; returns the plotting area (x, y, w, h), the
    /// grain-free swatch (x, y, side) to paint, in figure pixels, and the colour bar's ramp.
    #[allow(clippy::type_complexity)]
    fn draw_frame<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        body: u32,
    ) -> Result<((i64, i64, i64, i64), Option<(i64, i64, i64)>, Raster), PlotError> {
        let (pw, ph) = self.plot_px;
        root.fill(&WHITE).map_err(failed)?;
        let (title, rest) = root.split_vertically(TITLE_PX);
        let font = TextStyle::from(("sans-serif", 20).into_font());
        let (tw, _) = title
            .estimate_text_size(self.title, &font)
            .map_err(failed)?;
        let left = (i64::from(root.dim_in_pixel().0) - i64::from(tw)).max(0) / 2;
        title
            .draw(&Text::new(self.title, (left as i32, 12), font))
            .map_err(failed)?;
        let (main_and_bar, legend) = rest.split_vertically(TOP_PX + body + BOTTOM_PX);
        let (main, bar) = main_and_bar.split_horizontally(LEFT_PX + pw + GAP_PX);
        let (main, _) = main.split_vertically(TOP_PX + ph + BOTTOM_PX);
        let g = &self.grid;
        let mut chart = ChartBuilder::on(&main)
            .margin_top(TOP_PX)
            .margin_right(GAP_PX)
            .x_label_area_size(BOTTOM_PX)
            .y_label_area_size(LEFT_PX)
            .build_cartesian_2d(g.x_min..g.x_max(), g.y_min..g.y_max())
            .map_err(failed)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x, downslope (m)")
            .y_desc("y, across the slope (m)")
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .x_labels((pw / 90).clamp(3, 12) as usize)
            .y_labels((ph / 45).clamp(2, 8) as usize)
            .draw()
            .map_err(failed)?;
        let (xs, ys) = chart.plotting_area().get_pixel_range();
        let plot = (
            i64::from(xs.start),
            i64::from(ys.start),
            i64::from(xs.end - xs.start),
            i64::from(ys.end - ys.start),
        );
        let (lo, hi) = self.scale.range();
        let (units, factor) = self.quantity.display_units(lo.abs().max(hi.abs()));
        let bar = ColourBar {
            scale: self.scale,
            range: (lo, hi),
            factor,
            label: &self.quantity.axis_label(units),
            grain_free_band: false,
            margins: (TOP_PX, BOTTOM_PX),
        }
        .draw(&bar)?;
        let swatch = self.draw_legend(&legend)?;
        Ok((plot, swatch, bar))
    }

    /// The legend row: the hatch (painted later), the obstacle, the grid's resolution.
    fn draw_legend<DB: DrawingBackend>(
        &self,
        legend: &DrawingArea<DB, Shift>,
    ) -> Result<Option<(i64, i64, i64)>, PlotError> {
        const SIDE: i32 = 15;
        let mut x = LEFT_PX as i32;
        let (bx, by) = legend.get_base_pixel();
        let mut swatch = None;
        if self.grain_free.contains(&true) {
            legend
                .draw(&Rectangle::new(
                    [(x - 1, 5), (x + SIDE, 6 + SIDE)],
                    BLACK.mix(0.6),
                ))
                .map_err(failed)?;
            swatch = Some((i64::from(bx + x), i64::from(by + 6), i64::from(SIDE)));
            x += SIDE + 6;
            x += self.legend_text(legend, self.grain_free_note, x)? + 28;
        }
        if self.solid.contains(&true) {
            let [r, g, b] = SOLID;
            legend
                .draw(&Rectangle::new(
                    [(x, 6), (x + SIDE, 6 + SIDE)],
                    RGBColor(r, g, b).filled(),
                ))
                .map_err(failed)?;
            let [r, g, b] = OUTLINE;
            legend
                .draw(&Rectangle::new(
                    [(x, 6), (x + SIDE, 6 + SIDE)],
                    RGBColor(r, g, b).stroke_width(2),
                ))
                .map_err(failed)?;
            x += SIDE + 6;
            x += self.legend_text(legend, "obstacle", x)? + 28;
        }
        if !self.patches.is_empty() {
            legend
                .draw(&Rectangle::new([(x, 6), (x + SIDE, 6 + SIDE)], BLACK))
                .map_err(failed)?;
            x += SIDE + 6;
            x += self.legend_text(legend, "refinement patch (dashed)", x)? + 28;
        }
        let g = &self.grid;
        let cells = if g.square_cells() {
            format!("{} × {} cells of {:.3} mm", g.cols, g.rows, 1e3 * g.dx)
        } else {
            format!(
                "{} × {} cells of {:.3} × {:.3} mm",
                g.cols,
                g.rows,
                1e3 * g.dx,
                1e3 * g.dy
            )
        };
        self.legend_text(legend, &cells, x)?;
        Ok(swatch)
    }

    /// Draws `s` at `x` of the legend row; returns its width.
    fn legend_text<DB: DrawingBackend>(
        &self,
        legend: &DrawingArea<DB, Shift>,
        s: &str,
        x: i32,
    ) -> Result<i32, PlotError> {
        let style = TextStyle::from(("sans-serif", 13).into_font());
        let (w, _) = legend.estimate_text_size(s, &style).map_err(failed)?;
        legend
            .draw(&Text::new(s.to_string(), (x, 7), style))
            .map_err(failed)?;
        Ok(w as i32)
    }

    /// Copies the field into the plotting area (x, y, w, h) of the figure `width` pixels
    /// wide: each pixel the colour of the cell under its centre.
    fn paint_field(&self, rgb: &mut [u8], width: u32, (x0, y0, w, h): (i64, i64, i64, i64)) {
        let (rows, cols) = (self.grid.rows, self.grid.cols);
        if w <= 0 || h <= 0 {
            return;
        }
        let col_of: Vec<usize> = (0..w)
            .map(|px| (((px as f64 + 0.5) * cols as f64 / w as f64) as usize).min(cols - 1))
            .collect();
        let row_of: Vec<usize> = (0..h)
            .map(|py| {
                rows - 1 - (((py as f64 + 0.5) * rows as f64 / h as f64) as usize).min(rows - 1)
            })
            .collect();
        let flag = |mask: &[bool], k: usize| mask.get(k).copied().unwrap_or(false);
        let solid_at = |px: i64, py: i64| {
            // Outside the field counts as solid: the domain's edge is not an outline.
            !(0..w).contains(&px)
                || !(0..h).contains(&py)
                || flag(self.solid, row_of[py as usize] * cols + col_of[px as usize])
        };
        for py in 0..h {
            for px in 0..w {
                let k = row_of[py as usize] * cols + col_of[px as usize];
                let colour = if flag(self.solid, k) {
                    let edge = [-2, -1, 1, 2]
                        .iter()
                        .any(|d| !solid_at(px + d, py) || !solid_at(px, py + d));
                    if edge { OUTLINE } else { SOLID }
                } else if flag(self.grain_free, k) {
                    hatch(x0 + px, y0 + py)
                } else {
                    self.scale.colour(self.values[k])
                };
                put(rgb, width, x0 + px, y0 + py, colour);
            }
        }
    }
}

impl FieldFigure<'_> {
    /// Outlines each refinement patch in the plotting area (x, y, w, h): a dashed line of
    /// [`PATCH_DASH`] [`PATCH_LINE_PX`] pixels wide just inside its edge.
    fn paint_patches(&self, rgb: &mut [u8], width: u32, (x0, y0, w, h): (i64, i64, i64, i64)) {
        let g = &self.grid;
        let px_of = |x: f64| ((x - g.x_min) / (g.x_max() - g.x_min) * w as f64).round() as i64;
        // Pixel rows go down from the largest y.
        let py_of = |y: f64| ((g.y_max() - y) / (g.y_max() - g.y_min) * h as f64).round() as i64;
        for &[xa, ya, xb, yb] in self.patches {
            let (left, right) = (px_of(xa).clamp(0, w), px_of(xb).clamp(0, w));
            let (top, bottom) = (py_of(yb).clamp(0, h), py_of(ya).clamp(0, h));
            for py in top..bottom {
                for px in left..right {
                    let inside = px - left >= PATCH_LINE_PX
                        && right - 1 - px >= PATCH_LINE_PX
                        && py - top >= PATCH_LINE_PX
                        && bottom - 1 - py >= PATCH_LINE_PX;
                    if !inside {
                        let dash = PATCH_DASH[((px + py) / DASH_PX % 2) as usize];
                        put(rgb, width, x0 + px, y0 + py, dash);
                    }
                }
            }
        }
    }
}

/// Sets pixel (x, y) of an RGB buffer `width` pixels wide (outside it: nothing).
fn put(rgb: &mut [u8], width: u32, x: i64, y: i64, colour: [u8; 3]) {
    if x < 0 || y < 0 || x >= i64::from(width) {
        return;
    }
    let k = 3 * (y as usize * width as usize + x as usize);
    if let Some(p) = rgb.get_mut(k..k + 3) {
        p.copy_from_slice(&colour);
    }
}
