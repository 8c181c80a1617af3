//! A vertical colour bar with a value axis: the one drawing of the study figures
//! ([`super::panels`]) and the field figures ([`super::figure`]).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot::{PlotError, Raster, failed};
use super::png_image::{ColourScale, GRAIN_FREE};
use super::quantity::significant;

/// Steps of the bar's ramp.
const STEPS: u32 = 256;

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
    /// Draws the frame and axis; returns the ramp as a raster to paint into the bar (one
    /// image, no seams between steps).
    pub fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<Raster, PlotError> {
        let (lo, hi) = (f64::from(self.range.0), f64::from(self.range.1));
        let hi = hi.max(lo + 1e-9);
        let k = self.factor;
        let mut chart = ChartBuilder::on(area)
            .margin_top(self.margins.0)
            .margin_bottom(self.margins.1)
            .margin_right(8)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, lo * k..hi * k)
            .map_err(failed)?;
        let ticks = |v: &f64| significant(*v);
        chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(self.label)
            .y_label_formatter(&ticks)
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 14))
            .draw()
            .map_err(failed)?;
        let grain_top = match self.scale {
            ColourScale::Thickness {
                grain_free_below_m, ..
            } if self.grain_free_band => {
                Some(f64::from(grain_free_below_m).max(lo + 0.02 * (hi - lo)))
            }
            _ => None,
        };
        // Row 0 of the ramp is the bar's head.
        let rgb: Vec<u8> = (0..STEPS)
            .flat_map(|s| {
                let v = hi - (hi - lo) * (f64::from(s) + 0.5) / f64::from(STEPS);
                match grain_top {
                    Some(top) if v < top => GRAIN_FREE,
                    _ => self.scale.ramp(v as f32),
                }
            })
            .collect();
        let (xs, ys) = chart.plotting_area().get_pixel_range();
        Ok(Raster {
            x: xs.start,
            y: ys.start,
            w: (xs.end - xs.start).max(1) as u32,
            h: (ys.end - ys.start).max(1) as u32,
            src: (1, STEPS),
            rgb,
        })
    }
}
