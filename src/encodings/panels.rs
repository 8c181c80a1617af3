//! Small multiples: fields side by side on one colour scale, every panel drawn to the same
//! scale (equal metres per pixel across and along the slope, and between panels), one
//! shared colour bar beside them and a legend row for the grey cells. Each field is one
//! raster (an embedded PNG in SVG), not a rectangle a cell.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::colour_bar::ColourBar;
use super::plot::{Drawing, Format, PlotError, Raster, failed, text_width, to_format};
use super::png_image::{ColourScale, GRAIN_FREE, SOLID};
use super::quantity::{Quantity, significant};

/// One field of a small-multiples figure, row-major [rows][cols], y up.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub title: String,
    pub values: Vec<f32>,
    pub solid: Vec<bool>,
    pub rows: usize,
    pub cols: usize,
    /// Domain extent (m): x from 0 to `length_m`, y from −width/2 to +width/2.
    pub length_m: f64,
    pub width_m: f64,
}

/// Fields on one shared colour scale.
#[derive(Debug, Clone, PartialEq)]
pub struct SmallMultiples {
    pub title: String,
    pub panels: Vec<Panel>,
    pub scale: ColourScale,
    /// Colour-bar range (SI).
    pub range: (f32, f32),
    /// What the values are (the colour bar's label and display units).
    pub quantity: Quantity,
    /// The legend's words for the light-grey cells, e.g. "grain-free (h < 0.35 mm)"
    /// (empty: no such entry).
    pub grain_free_note: String,
}

// Layout (pixels).
const TITLE: u32 = 44;
const CAPTION: u32 = 22;
const LEFT: u32 = 62;
const RIGHT: u32 = 18;
const BOTTOM: u32 = 44;
const BAR: u32 = 124;
const LEGEND: u32 = 34;
/// The longest domain is drawn this many pixels, the widest at most `MAX_PLOT_H`.
const PLOT_W: f64 = 360.0;
const MAX_PLOT_H: f64 = 300.0;
const MIN_BODY: u32 = 220;

impl SmallMultiples {
    /// The figure as SVG or PNG bytes.
    pub fn render(&self, format: Format) -> Result<Vec<u8>, PlotError> {
        to_format(self, format)
    }

    fn grid(&self) -> (u32, u32) {
        let n = self.panels.len().max(1) as u32;
        let cols = n.min(3);
        (cols, n.div_ceil(cols))
    }

    /// Pixels a metre, the same for every panel and both directions.
    fn pixels_per_m(&self) -> f64 {
        let longest = self.panels.iter().map(|p| p.length_m).fold(1e-6, f64::max);
        let widest = self.panels.iter().map(|p| p.width_m).fold(1e-6, f64::max);
        (PLOT_W / longest).min(MAX_PLOT_H / widest)
    }

    /// A panel cell's size: the largest domain's drawing and its margins.
    fn cell(&self) -> (u32, u32) {
        let ppm = self.pixels_per_m();
        let longest = self.panels.iter().map(|p| p.length_m).fold(1e-6, f64::max);
        let widest = self.panels.iter().map(|p| p.width_m).fold(1e-6, f64::max);
        (
            LEFT + (longest * ppm).round() as u32 + RIGHT,
            CAPTION + (widest * ppm).round() as u32 + BOTTOM,
        )
    }

    fn body_height(&self) -> u32 {
        (self.grid().1 * self.cell().1).max(MIN_BODY)
    }
}

impl Drawing for SmallMultiples {
    fn size(&self) -> (u32, u32) {
        let (cols, _) = self.grid();
        let (cw, _) = self.cell();
        let width = (cols * cw + BAR).max(text_width(&self.title, 20) + 40);
        (width, TITLE + self.body_height() + LEGEND)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<Vec<Raster>, PlotError> {
        root.fill(&WHITE).map_err(failed)?;
        let (w, _) = root.dim_in_pixel();
        let style = TextStyle::from(("sans-serif", 20).into_font());
        let tx = (w as i32 - text_width(&self.title, 20) as i32).max(0) / 2;
        root.draw(&Text::new(self.title.clone(), (tx, 14), style))
            .map_err(failed)?;
        let (cols, rows) = self.grid();
        let (cw, ch) = self.cell();
        let mut rasters = Vec::new();
        for (k, panel) in self.panels.iter().enumerate() {
            let (c, r) = (k as u32 % cols, k as u32 / cols);
            let (x, y) = ((c * cw) as i32, (TITLE + r * ch) as i32);
            let area = root.clone().shrink((x, y), (cw, ch));
            rasters.push(self.draw_panel(panel, &area)?);
        }
        // The shared colour bar, beside the panels' rows.
        let bar_area = root.clone().shrink(
            ((cols * cw) as i32, TITLE as i32),
            (BAR, self.body_height()),
        );
        let (units, factor) = self
            .quantity
            .display_units(self.range.0.abs().max(self.range.1.abs()));
        let label = self.quantity.axis_label(units);
        rasters.push(
            ColourBar {
                scale: self.scale,
                range: self.range,
                factor,
                label: &label,
                grain_free_band: false,
                margins: (CAPTION, BOTTOM),
            }
            .draw(&bar_area)?,
        );
        let legend_y = (TITLE + rows * ch).max(TITLE + self.body_height()) as i32 + 6;
        self.draw_legend(root, legend_y)?;
        Ok(rasters)
    }
}

/// A panel title within `width` pixels: whole, or from the member's index on (`#4: …`, the
/// figure's title names the study), or cut with an ellipsis.
fn fitted(title: &str, width: u32) -> String {
    let fits = |s: &str| text_width(s, 13) <= width;
    if fits(title) {
        return title.to_string();
    }
    let short = title.find(" #").map_or(title, |k| &title[k + 1..]);
    let mut cut = short.to_string();
    while !fits(&cut) && cut.chars().count() > 1 {
        cut.pop();
        cut.pop();
        cut.push('…');
    }
    cut
}

impl SmallMultiples {
    /// One panel's frame and axes in `area` (its cell); returns its field as a raster.
    fn draw_panel<DB: DrawingBackend>(
        &self,
        p: &Panel,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<Raster, PlotError> {
        let ppm = self.pixels_per_m();
        let (pw, ph) = (
            (p.length_m * ppm).round() as u32,
            (p.width_m * ppm).round() as u32,
        );
        let (cw, ch) = area.dim_in_pixel();
        let caption = TextStyle::from(("sans-serif", 13).into_font());
        let title = fitted(&p.title, cw.saturating_sub(LEFT + 4));
        area.draw(&Text::new(title, (LEFT as i32, 4), caption))
            .map_err(failed)?;
        let half = p.width_m / 2.0;
        let mut chart = ChartBuilder::on(area)
            .margin_top(CAPTION)
            .margin_right(cw.saturating_sub(LEFT + pw))
            .margin_bottom(ch.saturating_sub(CAPTION + ph + BOTTOM))
            .x_label_area_size(BOTTOM)
            .y_label_area_size(LEFT)
            .build_cartesian_2d(0.0..p.length_m, -half..half)
            .map_err(failed)?;
        let ticks = |v: &f64| significant(*v);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x, downslope (m)")
            .y_desc("y (m)")
            .x_label_formatter(&ticks)
            .y_label_formatter(&ticks)
            .label_style(("sans-serif", 11))
            .axis_desc_style(("sans-serif", 12))
            .x_labels(5)
            .y_labels(3)
            .draw()
            .map_err(failed)?;
        let (xs, ys) = chart.plotting_area().get_pixel_range();
        let (w, h) = (
            (xs.end - xs.start).max(1) as u32,
            (ys.end - ys.start).max(1) as u32,
        );
        // At most two source pixels a figure pixel: the data, or enough of it to look sharp.
        let (sw, sh) = ((p.cols as u32).min(2 * w), (p.rows as u32).min(2 * h));
        let mut rgb = Vec::with_capacity(3 * (sw * sh) as usize);
        for sy in 0..sh as usize {
            // Source row 0 is the top: the largest y.
            let j = p.rows - 1 - (sy * p.rows / sh as usize).min(p.rows - 1);
            for sx in 0..sw as usize {
                let i = (sx * p.cols / sw as usize).min(p.cols - 1);
                let k = j * p.cols + i;
                let colour = if p.solid.get(k).copied().unwrap_or(false) {
                    SOLID
                } else {
                    self.scale.colour(p.values[k])
                };
                rgb.extend_from_slice(&colour);
            }
        }
        Ok(Raster {
            x: xs.start,
            y: ys.start,
            w,
            h,
            src: (sw, sh),
            rgb,
        })
    }

    /// The legend row: the grain-free and obstacle swatches.
    fn draw_legend<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        y: i32,
    ) -> Result<(), PlotError> {
        let style = TextStyle::from(("sans-serif", 13).into_font());
        let mut x = LEFT as i32;
        let mut entries = vec![(SOLID, "obstacle")];
        if !self.grain_free_note.is_empty() {
            entries.insert(0, (GRAIN_FREE, self.grain_free_note.as_str()));
        }
        for ([r, g, b], text) in entries {
            root.draw(&Rectangle::new(
                [(x, y), (x + 15, y + 15)],
                RGBColor(r, g, b).filled(),
            ))
            .map_err(failed)?;
            root.draw(&Rectangle::new([(x, y), (x + 15, y + 15)], BLACK.mix(0.5)))
                .map_err(failed)?;
            root.draw(&Text::new(text.to_string(), (x + 21, y + 1), style.clone()))
                .map_err(failed)?;
            x += 21 + text_width(text, 13) as i32 + 28;
        }
        Ok(())
    }
}
