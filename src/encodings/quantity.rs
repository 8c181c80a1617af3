//! What a field's numbers are: the label and SI units that pictures and exports state.

/// A field's name for readers and its units (SI; empty for pure numbers).
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    pub label: String,
    pub units: &'static str,
}

impl Quantity {
    /// The quantity of a stored field by name: h, u, v, static, and the peak fields
    /// (speed, pressure, time_*); another name is shown as itself, without units.
    pub fn of_field(name: &str) -> Quantity {
        let (label, units) = match name {
            "h" | "thickness" => ("thickness h", "m"),
            "u" => ("downslope velocity u", "m/s"),
            "v" => ("cross-slope velocity v", "m/s"),
            "speed" => ("speed |u|", "m/s"),
            "pressure" => ("pressure \u{3c1}|u|\u{b2}", "Pa"),
            "static" | "static_mask" => ("at rest (1) or moving (0)", ""),
            t if t.starts_with("time_") => ("time of the maximum", "s"),
            other => (other, ""),
        };
        Quantity {
            label: label.to_string(),
            units,
        }
    }

    /// The units to show values up to `max_abs` in, and the factor from SI to them:
    /// thicknesses below 0.1 m in mm, pressures of 10 kPa and more in kPa.
    pub fn display_units(&self, max_abs: f32) -> (&'static str, f64) {
        match self.units {
            "m" if max_abs < 0.1 => ("mm", 1e3),
            "Pa" if max_abs >= 1e4 => ("kPa", 1e-3),
            units => (units, 1.0),
        }
    }

    /// "label (units)" with `units` given, or the label alone for pure numbers.
    pub fn axis_label(&self, units: &str) -> String {
        if units.is_empty() {
            self.label.clone()
        } else {
            format!("{} ({units})", self.label)
        }
    }
}
