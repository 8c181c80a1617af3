//! A stored field as a PNG: the figure for readers (the default) or the bare image for
//! programs, on the automatic colour range or the one `vmin`/`vmax` fix; both carry the
//! range, units and field in tEXt chunks (`field`, `units`, `vmin`, `vmax`, `Title`).

use crate::api::error::ApiError;
use crate::api::fields::query::{PictureOptions, Style};
use crate::encodings::figure::{self, FieldFigure};
use crate::encodings::{ColourScale, Grid, Quantity, auto_scale, encode_png_with_text};

/// Everything a picture of one field needs.
pub struct Picture {
    pub field: String,
    pub values: Vec<f32>,
    pub grid: Grid,
    /// Obstacle cells (empty: none).
    pub solid: Vec<bool>,
    /// The thickness on the same grid, for the grain-free cells (the field itself for h).
    pub thickness: Option<Vec<f32>>,
    pub grain_diameter_m: f64,
    /// What the picture shows, e.g. "final deposit, t = 12.40 s".
    pub when: String,
    pub options: PictureOptions,
    /// The refinement patches to outline, [x0, y0, x1, y1] (m) (empty: a uniform run).
    pub patches: Vec<[f64; 4]>,
}

/// What a picture of a finished run's field shows, for its title: the peak fields' time
/// window (`peaks` group; from 0 in results stored before it), or the final state at its
/// time, named a deposit only when the run drains.
pub fn result_when(peak: bool, drains: bool, result: Option<&serde_json::Value>) -> String {
    let end = result.and_then(|r| r["run"]["simulated_time_s"].as_f64());
    if peak {
        let from = result
            .and_then(|r| r["peaks"]["from_s"].as_f64())
            .unwrap_or(0.0);
        return match end {
            Some(end) => format!("peak over t = {from:.2} to {end:.2} s"),
            None => format!("peak from t = {from:.2} s"),
        };
    }
    let what = if drains {
        "final deposit"
    } else {
        "final state (no drainage)"
    };
    match result.and_then(|r| r["deposit"]["time_s"].as_f64()) {
        Some(t) => format!("{what}, t = {t:.2} s"),
        None => what.to_string(),
    }
}

/// Checks the size `options` ask of a picture of `grid` (before any work is done).
pub fn check_size(grid: &Grid, options: &PictureOptions) -> Result<(), ApiError> {
    let checked = match options.style {
        Style::Figure => figure::plot_size(grid, options.cell_size()).map(|_| ()),
        Style::Bare => figure::check_bare_scale(grid, options.cell.unwrap_or(1)),
    };
    checked.map_err(|e| ApiError::BadRequest(e.to_string()))
}

impl Picture {
    /// The colour scale: the field's automatic one, over `vmin`..`vmax` where given.
    fn scale(&self) -> Result<ColourScale, ApiError> {
        let auto = auto_scale(&self.field, &self.values, self.grain_diameter_m);
        if matches!(auto, ColourScale::Mask) {
            return Ok(auto);
        }
        let (auto_lo, auto_hi) = auto.range();
        let lo = self.options.vmin.unwrap_or(auto_lo);
        let hi = self.options.vmax.unwrap_or(auto_hi);
        if lo >= hi {
            return Err(ApiError::BadRequest(format!(
                "vmin ({lo}) must be below vmax ({hi}); the field's own range is {auto_lo} to \
                 {auto_hi}"
            )));
        }
        Ok(auto.with_range(lo, hi))
    }

    /// PNG bytes.
    pub fn encode(self) -> Result<Vec<u8>, ApiError> {
        let scale = self.scale()?;
        let quantity = Quantity::of_field(&self.field);
        let title = format!("{}, {}", quantity.label, self.when);
        let (lo, hi) = scale.range();
        let mut text = vec![
            ("Title".to_string(), title.clone()),
            ("Software".to_string(), "chuteflow".to_string()),
            ("field".to_string(), self.field.clone()),
            ("units".to_string(), quantity.units.to_string()),
            ("vmin".to_string(), lo.to_string()),
            ("vmax".to_string(), hi.to_string()),
        ];
        let (rows, cols) = (self.grid.rows, self.grid.cols);
        if self.options.style == Style::Bare {
            let k = self.options.cell.unwrap_or(1) as usize;
            return Ok(encode_png_with_text(
                &self.values,
                rows,
                cols,
                &self.solid,
                scale,
                k,
                &text,
            ));
        }
        let grain = self.grain_diameter_m as f32;
        let solid = |k: usize| self.solid.get(k).copied().unwrap_or(false);
        let grain_free: Vec<bool> = self
            .thickness
            .as_deref()
            .map(|h| {
                h.iter()
                    .enumerate()
                    .map(|(k, v)| *v < grain && !solid(k))
                    .collect()
            })
            .unwrap_or_default();
        text.push(("grain_free_below_m".to_string(), grain.to_string()));
        let note = format!("grain-free: h < {:.2} mm (one grain)", 1e3 * grain);
        let figure = FieldFigure {
            values: &self.values,
            solid: &self.solid,
            grain_free: &grain_free,
            grid: self.grid,
            scale,
            quantity: &quantity,
            title: &title,
            grain_free_note: &note,
            plot_px: figure::plot_size(&self.grid, self.options.cell_size())
                .map_err(|e| ApiError::BadRequest(e.to_string()))?,
            patches: &self.patches,
        };
        figure
            .render_png(&text)
            .map_err(|e| ApiError::Internal(e.into()))
    }
}
