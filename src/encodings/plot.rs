//! Charts as SVG or PNG from one drawing code (plotters): point and line charts with a
//! title, axis labels with units, ticks to four significant digits and a legend beside the
//! data (never over it), and small multiples of fields ([`super::panels`]). Raster parts
//! (fields, colour bars) are painted as pixels into PNGs and embedded as one PNG
//! `<image>` each into SVGs, not drawn cell by cell. Text is measured (and drawn in PNGs)
//! with the embedded DejaVu Sans (its licence beside it).

use std::sync::Once;

use base64::Engine;
use plotters::coord::Shift;
use plotters::prelude::*;

pub use super::panels::{Panel, SmallMultiples};
use super::quantity::significant;

/// Picture formats of a chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

/// One series of a chart: points joined by lines or shown as markers.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub joined: bool,
}

/// A chart of series against one x axis, or (with `message`) a panel that says why there
/// is nothing to plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// What the series are told apart by (the legend's title), e.g. "slope angle ζ".
    pub legend_title: String,
    pub series: Vec<Series>,
    /// Draw y = x (for simulated-against-theory charts).
    pub identity_line: bool,
    /// Instead of axes: why the chart is not drawn (a degenerate or empty plot).
    pub message: Option<String>,
}

#[derive(Debug, thiserror::Error)]
#[error("drawing the chart failed: {0}")]
pub struct PlotError(String);

pub(super) fn failed<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError(e.to_string())
}

const FONT: &[u8] = include_bytes!("fonts/DejaVuSans.ttf");

pub(super) fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .unwrap_or_else(|_| panic!("the embedded font is valid"));
    });
}

/// The width of `text` in pixels at `size` in the embedded font.
pub(super) fn text_width(text: &str, size: u32) -> u32 {
    register_font();
    ("sans-serif", size)
        .into_font()
        .box_size(text)
        .map_or(text.len() as u32 * size / 2, |(w, _)| w)
}

/// Pixels painted after the vector drawing: `rgb` is `src` (w, h) pixels, row 0 at the top,
/// stretched over the figure rectangle at (`x`, `y`) of `w` × `h` pixels.
pub(super) struct Raster {
    pub x: i32,
    pub y: i32,
    pub w: u32,
    pub h: u32,
    pub src: (u32, u32),
    pub rgb: Vec<u8>,
}

impl Raster {
    /// Paints the raster into an RGB buffer `width` pixels wide, nearest source pixel.
    pub(super) fn paint(&self, buf: &mut [u8], width: u32) {
        let (sw, sh) = (self.src.0 as usize, self.src.1 as usize);
        for py in 0..self.h as usize {
            let sy = (py * sh / self.h as usize).min(sh - 1);
            for px in 0..self.w as usize {
                let sx = (px * sw / self.w as usize).min(sw - 1);
                let (x, y) = (self.x as usize + px, self.y as usize + py);
                let k = 3 * (y * width as usize + x);
                if x < width as usize
                    && let Some(p) = buf.get_mut(k..k + 3)
                {
                    p.copy_from_slice(&self.rgb[3 * (sy * sw + sx)..3 * (sy * sw + sx) + 3]);
                }
            }
        }
    }

    /// The raster as one SVG `<image>` with the PNG inline (pixels kept sharp).
    fn svg_image(&self) -> String {
        let png = super::png_image::encode_rgb(&self.rgb, self.src.0, self.src.1);
        let data = base64::engine::general_purpose::STANDARD.encode(png);
        format!(
            "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" \
             style=\"image-rendering:pixelated\" href=\"data:image/png;base64,{data}\"/>\n",
            self.x, self.y, self.w, self.h
        )
    }
}

/// Draws onto any backend (one code for SVG and PNG); returns the rasters to paint.
pub(super) trait Drawing {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<Vec<Raster>, PlotError>;
    fn size(&self) -> (u32, u32);
}

pub(super) fn to_format<D: Drawing>(d: &D, format: Format) -> Result<Vec<u8>, PlotError> {
    // Both backends measure text with the registered font.
    register_font();
    let (w, h) = d.size();
    match format {
        Format::Svg => {
            let mut svg = String::new();
            let rasters = {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                let rasters = d.draw(&root)?;
                root.present().map_err(failed)?;
                rasters
            };
            // Beneath the axes and text: right after the background, the first element.
            let images: String = rasters.iter().map(Raster::svg_image).collect();
            let at = svg.find("/>").map_or(svg.len(), |e| e + 2);
            svg.insert_str(at, &format!("\n{images}"));
            Ok(svg.into_bytes())
        }
        Format::Png => {
            let mut rgb = vec![0u8; (w * h * 3) as usize];
            let rasters = {
                let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
                let rasters = d.draw(&root)?;
                root.present().map_err(failed)?;
                rasters
            };
            for r in &rasters {
                r.paint(&mut rgb, w);
            }
            Ok(super::png_image::encode_rgb(&rgb, w, h))
        }
    }
}

impl Chart {
    /// The chart as SVG or PNG bytes.
    pub fn render(&self, format: Format) -> Result<Vec<u8>, PlotError> {
        to_format(self, format)
    }

    /// A chart that says why there is nothing to plot.
    pub fn message(title: impl Into<String>, why: impl Into<String>) -> Chart {
        Chart {
            title: title.into(),
            x_label: String::new(),
            y_label: String::new(),
            legend_title: String::new(),
            series: Vec::new(),
            identity_line: false,
            message: Some(why.into()),
        }
    }
}

/// The range of `xs` widened by 5 % each side (and to a unit span when flat or empty).
fn padded(xs: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = xs
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = if hi > lo { hi - lo } else { lo.abs().max(1e-3) };
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// Okabe & Ito's colour-blind-safe palette (black last: the 1:1 line is grey).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(213, 94, 0),
    RGBColor(86, 180, 233),
    RGBColor(204, 121, 167),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];

/// Marker shapes; series k has colour k mod 8 and shape k mod 5, so within 40 series no
/// two look alike (and up to five differ in both, for grey print).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Marker {
    Circle,
    Square,
    Triangle,
    Diamond,
    Ring,
}

const MARKERS: [Marker; 5] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Diamond,
    Marker::Ring,
];

/// Distinct (colour, marker) pairs.
pub const DISTINCT_SERIES: usize = 40;

fn style_of(k: usize) -> (RGBColor, Marker) {
    (PALETTE[k % PALETTE.len()], MARKERS[k % MARKERS.len()])
}

/// Draws a marker centred at pixel `(x, y)`.
fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    marker: Marker,
    (x, y): (i32, i32),
    colour: RGBColor,
) -> Result<(), PlotError> {
    let fill = colour.filled();
    match marker {
        Marker::Circle => area.draw(&Circle::new((x, y), 4, fill)),
        Marker::Square => area.draw(&Rectangle::new([(x - 4, y - 4), (x + 4, y + 4)], fill)),
        Marker::Triangle => area.draw(&Polygon::new(
            vec![(x, y - 5), (x - 5, y + 4), (x + 5, y + 4)],
            fill,
        )),
        Marker::Diamond => area.draw(&Polygon::new(
            vec![(x, y - 5), (x + 5, y), (x, y + 5), (x - 5, y)],
            fill,
        )),
        Marker::Ring => area.draw(&Circle::new((x, y), 4, colour.stroke_width(2))),
    }
    .map_err(failed)
}

// Chart layout (pixels).
const PLOT_W: u32 = 760;
const CHART_H: u32 = 560;
const LEGEND_ROW: u32 = 22;
const LEGEND_TOP: u32 = 56;

/// A legend entry: its text, its colour and marker (None: the grey 1:1 line), and whether
/// the series is a line.
type LegendEntry = (String, Option<(RGBColor, Marker)>, bool);

impl Chart {
    /// The legend's entries.
    fn legend(&self) -> Vec<LegendEntry> {
        let mut entries = Vec::new();
        if self.identity_line {
            entries.push(("simulated = theory".to_string(), None, true));
        }
        for (k, s) in self.series.iter().enumerate() {
            entries.push((s.label.clone(), Some(style_of(k)), s.joined));
        }
        entries
    }

    fn legend_width(&self) -> u32 {
        let widest = self
            .legend()
            .iter()
            .map(|e| text_width(&e.0, 14) + 40)
            .chain([text_width(&self.legend_title, 14) + 16])
            .max()
            .unwrap_or(0);
        widest.clamp(120, 340)
    }

    fn draw_message<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        why: &str,
    ) -> Result<(), PlotError> {
        let (w, h) = root.dim_in_pixel();
        let title = TextStyle::from(("sans-serif", 22).into_font());
        let tx = (w as i32 - text_width(&self.title, 22) as i32).max(0) / 2;
        root.draw(&Text::new(self.title.clone(), (tx, 16), title))
            .map_err(failed)?;
        root.draw(&Rectangle::new(
            [(40, 60), (w as i32 - 40, h as i32 - 40)],
            BLACK.mix(0.3),
        ))
        .map_err(failed)?;
        let style = TextStyle::from(("sans-serif", 16).into_font());
        // Wrapped at words to the box.
        let mut lines = vec![String::new()];
        for word in why.split_whitespace() {
            let last = lines.last_mut().expect("one line");
            let wider = format!("{last} {word}");
            if !last.is_empty() && text_width(&wider, 16) > w - 140 {
                lines.push(word.to_string());
            } else {
                *last = wider.trim_start().to_string();
            }
        }
        let top = h as i32 / 2 - 12 * lines.len() as i32;
        for (k, line) in lines.iter().enumerate() {
            let x = (w as i32 - text_width(line, 16) as i32) / 2;
            root.draw(&Text::new(
                line.clone(),
                (x, top + 24 * k as i32),
                style.clone(),
            ))
            .map_err(failed)?;
        }
        Ok(())
    }
}

impl Drawing for Chart {
    fn size(&self) -> (u32, u32) {
        if self.message.is_some() {
            return (PLOT_W, CHART_H);
        }
        let rows = self.legend().len() as u32 + 1;
        (
            PLOT_W + self.legend_width(),
            CHART_H.max(LEGEND_TOP + rows * LEGEND_ROW + 20),
        )
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<Vec<Raster>, PlotError> {
        root.fill(&WHITE).map_err(failed)?;
        if let Some(why) = &self.message {
            self.draw_message(root, why)?;
            return Ok(Vec::new());
        }
        let (plot_area, legend_area) = root.split_horizontally(PLOT_W);
        let points = || self.series.iter().flat_map(|s| s.points.iter());
        let (mut x0, mut x1) = padded(points().map(|p| p.0));
        let (mut y0, mut y1) = padded(points().map(|p| p.1));
        if self.identity_line {
            (x0, x1) = (x0.min(y0), x1.max(y1));
            (y0, y1) = (x0, x1);
        }
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(&self.title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(failed)?;
        let ticks = |v: &f64| significant(*v);
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_label_formatter(&ticks)
            .y_label_formatter(&ticks)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .light_line_style(BLACK.mix(0.04))
            .bold_line_style(BLACK.mix(0.1))
            .draw()
            .map_err(failed)?;
        let grey = BLACK.mix(0.5);
        if self.identity_line {
            chart
                .draw_series(LineSeries::new([(x0, x0), (x1, x1)], grey))
                .map_err(failed)?;
        }
        for (k, s) in self.series.iter().enumerate() {
            let (colour, marker) = style_of(k);
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            if s.joined {
                chart
                    .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
                    .map_err(failed)?;
            }
            for p in &pts {
                draw_marker(root, marker, chart.backend_coord(p), colour)?;
            }
        }
        // The legend, beside the plotting area.
        let (lx, _) = legend_area.get_base_pixel();
        let title = TextStyle::from(("sans-serif", 14).into_font());
        root.draw(&Text::new(
            self.legend_title.clone(),
            (lx + 4, LEGEND_TOP as i32),
            title.clone(),
        ))
        .map_err(failed)?;
        for (k, (text, style, joined)) in self.legend().into_iter().enumerate() {
            let y = (LEGEND_TOP + (k as u32 + 1) * LEGEND_ROW) as i32 + 8;
            match style {
                None => root.draw(&PathElement::new([(lx + 4, y), (lx + 26, y)], grey)),
                Some((colour, _)) if joined => root.draw(&PathElement::new(
                    [(lx + 4, y), (lx + 26, y)],
                    colour.stroke_width(2),
                )),
                Some(_) => Ok(()),
            }
            .map_err(failed)?;
            if let Some((colour, marker)) = style {
                draw_marker(root, marker, (lx + 15, y), colour)?;
            }
            root.draw(&Text::new(text, (lx + 34, y - 8), title.clone()))
                .map_err(failed)?;
        }
        Ok(Vec::new())
    }
}

#[cfg(test)]
mod tests;
