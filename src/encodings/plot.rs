//! Charts as SVG or PNG from one drawing code (plotters): line/point charts with titles,
//! axis labels with units and legends, and small multiples of fields on one colour scale
//! with a colour bar. Text is measured (and drawn in PNGs) with the embedded DejaVu Sans
//! (its licence beside it).

use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::png_image::{ColourScale, GRAIN_FREE, SOLID};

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

/// A chart of series against one x axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Draw y = x (for simulated-against-theory charts).
    pub identity_line: bool,
}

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
    /// Colour-bar range and label (with units).
    pub range: (f32, f32),
    pub bar_label: String,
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

/// Draws onto any backend (one code for SVG and PNG).
trait Drawing {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
    fn size(&self) -> (u32, u32);
}

fn to_format<D: Drawing>(d: &D, format: Format) -> Result<Vec<u8>, PlotError> {
    // Both backends measure text with the registered font.
    register_font();
    let (w, h) = d.size();
    match format {
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                d.draw(&root)?;
                root.present().map_err(failed)?;
            }
            Ok(svg.into_bytes())
        }
        Format::Png => {
            let mut rgb = vec![0u8; (w * h * 3) as usize];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
                d.draw(&root)?;
                root.present().map_err(failed)?;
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
}

impl SmallMultiples {
    /// The figure as SVG or PNG bytes.
    pub fn render(&self, format: Format) -> Result<Vec<u8>, PlotError> {
        to_format(self, format)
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

/// Okabe & Ito's colour-blind-safe palette (black last: the 1:1 line is grey). Beyond eight
/// series the colours come from an even walk around the hue circle, so none repeats.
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

/// The colour of series `k` of `n`: the palette's while it lasts, distinct hues beyond.
fn series_colour(k: usize, n: usize) -> RGBColor {
    if n <= PALETTE.len() {
        return PALETTE[k];
    }
    let h = k as f64 / n as f64 * 6.0;
    let x = (1.0 - (h % 2.0 - 1.0).abs()) * 200.0;
    let (r, g, b) = match h as u32 {
        0 => (200.0, x, 0.0),
        1 => (x, 200.0, 0.0),
        2 => (0.0, 200.0, x),
        3 => (0.0, x, 200.0),
        4 => (x, 0.0, 200.0),
        _ => (200.0, 0.0, x),
    };
    RGBColor(r as u8, g as u8, b as u8)
}

impl Drawing for Chart {
    fn size(&self) -> (u32, u32) {
        (800, 560)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE).map_err(failed)?;
        let points = || self.series.iter().flat_map(|s| s.points.iter());
        let (mut x0, mut x1) = padded(points().map(|p| p.0));
        let (mut y0, mut y1) = padded(points().map(|p| p.1));
        if self.identity_line {
            (x0, x1) = (x0.min(y0), x1.max(y1));
            (y0, y1) = (x0, x1);
        }
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(76)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(failed)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .map_err(failed)?;
        if self.identity_line {
            chart
                .draw_series(LineSeries::new([(x0, x0), (x1, x1)], BLACK.mix(0.5)))
                .map_err(failed)?
                .label("simulated = theory")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BLACK.mix(0.5)));
        }
        for (k, s) in self.series.iter().enumerate() {
            let colour = series_colour(k, self.series.len());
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
            chart
                .draw_series(pts.iter().map(|p| Circle::new(*p, 4, colour.filled())))
                .map_err(failed)?
                .label(&s.label)
                .legend(move |(x, y)| Circle::new((x + 9, y), 4, colour.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(failed)?;
        Ok(())
    }
}

impl Drawing for SmallMultiples {
    fn size(&self) -> (u32, u32) {
        let n = self.panels.len().max(1) as u32;
        let cols = n.min(3);
        let rows = n.div_ceil(cols);
        (cols * 380 + 110, rows * 230 + 60)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE).map_err(failed)?;
        let root = root
            .titled(&self.title, ("sans-serif", 22))
            .map_err(failed)?;
        let (w, _) = root.dim_in_pixel();
        let (panels, bar) = root.split_horizontally(w - 110);
        let n = self.panels.len().max(1);
        let cols = n.min(3);
        let areas = panels.split_evenly((n.div_ceil(cols), cols));
        for (panel, area) in self.panels.iter().zip(areas.iter()) {
            self.draw_panel(panel, area)?;
        }
        self.draw_bar(&bar)
    }
}

impl SmallMultiples {
    fn draw_panel<DB: DrawingBackend>(
        &self,
        p: &Panel,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), PlotError> {
        let half = p.width_m / 2.0;
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 14))
            .margin(6)
            .x_label_area_size(34)
            .y_label_area_size(52)
            .build_cartesian_2d(0.0..p.length_m, -half..half)
            .map_err(failed)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style(("sans-serif", 11))
            .x_labels(5)
            .y_labels(3)
            .draw()
            .map_err(failed)?;
        let (dx, dy) = (p.length_m / p.cols as f64, p.width_m / p.rows as f64);
        let cells = (0..p.rows).flat_map(|j| (0..p.cols).map(move |i| (i, j)));
        chart
            .draw_series(cells.map(|(i, j)| {
                let k = j * p.cols + i;
                let [r, g, b] = if p.solid[k] {
                    SOLID
                } else {
                    self.scale.colour(p.values[k])
                };
                let (x, y) = (i as f64 * dx, -half + j as f64 * dy);
                Rectangle::new([(x, y), (x + dx, y + dy)], RGBColor(r, g, b).filled())
            }))
            .map_err(failed)?;
        Ok(())
    }

    fn draw_bar<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        ColourBar {
            scale: self.scale,
            range: self.range,
            factor: 1.0,
            label: &self.bar_label,
            grain_free_band: true,
            margins: (30, 40),
        }
        .draw(area)
    }
}

/// A vertical colour bar with a value axis: the one drawing of the study figures and the
/// field figures ([`super::figure`]).
pub(super) struct ColourBar<'a> {
    pub scale: ColourScale,
    /// The values at the bar's foot and head (SI).
    pub range: (f32, f32),
    /// Axis values are SI values × `factor` (e.g. 1e-3 for kPa).
    pub factor: f64,
    /// The axis title, with units.
    pub label: &'a str,
    /// Paint the thickness scale's grain-free values at the foot of the bar.
    pub grain_free_band: bool,
    /// Space above and below the bar (pixels).
    pub margins: (u32, u32),
}

impl ColourBar<'_> {
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (lo, hi) = (f64::from(self.range.0), f64::from(self.range.1));
        let hi = hi.max(lo + 1e-9);
        let k = self.factor;
        let mut chart = ChartBuilder::on(area)
            .margin_top(self.margins.0)
            .margin_bottom(self.margins.1)
            .margin_right(8)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..1.0, lo * k..hi * k)
            .map_err(failed)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(self.label)
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 14))
            .draw()
            .map_err(failed)?;
        let steps = 64;
        chart
            .draw_series((0..steps).map(|s| {
                let a = lo + (hi - lo) * s as f64 / steps as f64;
                let b = lo + (hi - lo) * (s + 1) as f64 / steps as f64;
                let [r, g, bl] = self.scale.ramp((0.5 * (a + b)) as f32);
                Rectangle::new([(0.0, a * k), (1.0, b * k)], RGBColor(r, g, bl).filled())
            }))
            .map_err(failed)?;
        if let ColourScale::Thickness {
            grain_free_below_m, ..
        } = self.scale
            && self.grain_free_band
        {
            let [r, g, b] = GRAIN_FREE;
            let top = f64::from(grain_free_below_m).max(lo + 0.02 * (hi - lo));
            chart
                .draw_series([Rectangle::new(
                    [(0.0, lo * k), (1.0, top * k)],
                    RGBColor(r, g, b).filled(),
                )])
                .map_err(failed)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart() -> Chart {
        Chart {
            title: "dead-zone length".into(),
            x_label: "theory (m)".into(),
            y_label: "simulated (m)".into(),
            series: vec![Series {
                label: "35°".into(),
                points: vec![(0.1, 0.09), (0.2, 0.21), (f64::NAN, 1.0)],
                joined: false,
            }],
            identity_line: true,
        }
    }

    #[test]
    fn svg_has_title_labels_and_points() {
        let svg = String::from_utf8(chart().render(Format::Svg).unwrap()).unwrap();
        assert!(svg.starts_with("<svg"));
        for text in [
            "dead-zone length",
            "theory (m)",
            "simulated (m)",
            "35°",
            "simulated = theory",
        ] {
            assert!(svg.contains(text), "{text} missing");
        }
        assert!(svg.matches("<circle").count() >= 2);
    }

    #[test]
    fn png_is_a_picture_with_ink() {
        let png = chart().render(Format::Png).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(png));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (800, 560));
        // Text and markers leave non-white pixels.
        let ink = buf.chunks(3).filter(|p| p.iter().any(|&c| c < 128)).count();
        assert!(ink > 1000, "{ink} dark pixels");
    }
}
