//! What a field's or a table column's numbers are: the one table of names and units that
//! pictures, plots, tables and exports state (`force_x_n` → "force on obstacle F_x (N)").

/// A quantity's name for readers, a short name (for member labels and table headers) and
/// its units (SI, or ° for angles; empty for pure numbers).
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    pub label: String,
    pub short: String,
    pub units: &'static str,
}

/// The study table's columns: (column, label, short name, units). Parameters (JSON
/// pointers) are named by their last token through [`PARAMETERS`].
const COLUMNS: [(&str, &str, &str, &str); 38] = [
    ("index", "member", "#", ""),
    ("jobID", "job", "job", ""),
    ("status", "status", "status", ""),
    ("froude", "inflow Froude number Fr", "Fr", ""),
    ("inflow_thickness_m", "inflow thickness h_0", "h_0", "m"),
    (
        "dead_zone_length_m",
        "dead-zone length L",
        "dead zone L",
        "m",
    ),
    (
        "theory_dead_zone_length_m",
        "dead-zone length L, theory (7.23)",
        "L, theory (7.23)",
        "m",
    ),
    (
        "dead_zone_cells",
        "cells along (7.23)",
        "cells along (7.23)",
        "",
    ),
    ("vacuum_length_m", "vacuum length x_v", "vacuum x_v", "m"),
    (
        "theory_vacuum_length_m",
        "vacuum length x_v, theory (8.8)",
        "x_v, theory (8.8)",
        "m",
    ),
    (
        "stagnation_thickness_m",
        "stagnation thickness h_s",
        "stagnation h_s",
        "m",
    ),
    (
        "theory_stagnation_thickness_m",
        "stagnation thickness h_s, theory (7.16)",
        "h_s, theory (7.16)",
        "m",
    ),
    (
        "corner_thickness_m",
        "thickness at the obstacle's corner",
        "corner h",
        "m",
    ),
    ("max_thickness_m", "largest thickness h_max", "h_max", "m"),
    ("force_x_n", "force on obstacle F_x", "force F_x", "N"),
    (
        "peak_force_x_n",
        "peak force on obstacle F_x",
        "peak F_x",
        "N",
    ),
    (
        "max_run_up_m",
        "largest run-up on the obstacle",
        "run-up",
        "m",
    ),
    (
        "deposit_pile_length_m",
        "deposit pile length",
        "pile length",
        "m",
    ),
    (
        "deposit_vacuum_length_m",
        "deposit vacuum length",
        "deposit vacuum",
        "m",
    ),
    (
        "deposit_far_field_thickness_m",
        "deposit far-field thickness",
        "deposit far field h",
        "m",
    ),
    ("h_stop_m", "h_stop, theory", "h_stop", "m"),
    (
        "theory_drained_deposit_thickness_m",
        "drained deposit thickness, theory",
        "drained h, theory",
        "m",
    ),
    (
        "mass_balance_relative_error",
        "mass-balance relative error",
        "mass error",
        "",
    ),
    ("wall_time_s", "wall time", "wall time", "s"),
    (
        "dead_zone_ratio",
        "dead-zone length L, simulated / theory (7.23)",
        "L ratio",
        "",
    ),
    (
        "vacuum_ratio",
        "vacuum length x_v, simulated / theory (8.8)",
        "x_v ratio",
        "",
    ),
    (
        "stagnation_ratio",
        "stagnation thickness h_s, simulated / theory (7.16)",
        "h_s ratio",
        "",
    ),
    (
        "deposit_far_field_ratio",
        "deposit far-field thickness / h_stop",
        "deposit / h_stop",
        "",
    ),
    (
        "deposit_drained_ratio",
        "deposit far-field thickness / drained theory",
        "deposit / theory",
        "",
    ),
    // Grid convergence indices: fractions (0.05 = 5 %), no units.
    (
        "gci_dead_zone_length",
        "grid convergence index of L",
        "GCI L",
        "",
    ),
    (
        "gci_vacuum_length",
        "grid convergence index of x_v",
        "GCI x_v",
        "",
    ),
    (
        "gci_stagnation_thickness",
        "grid convergence index of h_s",
        "GCI h_s",
        "",
    ),
    (
        "gci_deposit_far_field_thickness",
        "grid convergence index of the deposit far-field thickness",
        "GCI deposit h",
        "",
    ),
    (
        "gci_force_x",
        "grid convergence index of F_x",
        "GCI F_x",
        "",
    ),
    (
        "gci_peak_force",
        "grid convergence index of the peak F_x",
        "GCI peak F_x",
        "",
    ),
    (
        "gci_run_up",
        "grid convergence index of the run-up",
        "GCI run-up",
        "",
    ),
    ("warnings", "warnings", "warnings", ""),
    ("reused", "results reused", "reused", ""),
];

/// Scenario fields a study varies, by the pointer's last token: (token, label, short).
/// The units come from the token's suffix.
const PARAMETERS: [(&str, &str, &str); 10] = [
    ("slope_deg", "slope angle \u{3b6}", "slope"),
    ("width_m", "obstacle width w", "width"),
    ("length_m", "obstacle length", "length"),
    ("front_x_m", "obstacle front x", "front x"),
    ("center_y_m", "obstacle centre y", "centre y"),
    ("radius_m", "obstacle radius", "radius"),
    ("froude", "inflow Froude number Fr", "Fr"),
    ("thickness_m", "inflow thickness h_0", "h_0"),
    ("speed_m_s", "inflow speed u_0", "u_0"),
    ("end_time_s", "end time", "end time"),
];

/// The units a name's suffix states (`_deg` °, `_m_s` m/s, `_m` m, `_s` s, `_n` N, `_pa`
/// Pa), and the name without it.
fn suffix_units(name: &str) -> (&str, &'static str) {
    for (suffix, units) in [
        ("_deg", "\u{b0}"),
        ("_m_s", "m/s"),
        ("_m", "m"),
        ("_s", "s"),
        ("_n", "N"),
        ("_pa", "Pa"),
    ] {
        if let Some(stem) = name.strip_suffix(suffix) {
            return (stem, units);
        }
    }
    (name, "")
}

impl Quantity {
    fn new(label: &str, short: &str, units: &'static str) -> Quantity {
        Quantity {
            label: label.to_string(),
            short: short.to_string(),
            units,
        }
    }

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
        Quantity::new(label, label, units)
    }

    /// The quantity of a study table column: a metric by its name, a varied parameter by
    /// its JSON pointer (`/obstacles/0/width_m` → "obstacle width w", m); any other name
    /// in words, its units from its suffix.
    pub fn of_column(name: &str) -> Quantity {
        if let Some(&(_, label, short, units)) = COLUMNS.iter().find(|c| c.0 == name) {
            return Quantity::new(label, short, units);
        }
        let token = name.rsplit('/').next().unwrap_or(name);
        let (stem, units) = suffix_units(token);
        match PARAMETERS.iter().find(|p| p.0 == token) {
            Some(&(_, label, short)) => Quantity::new(label, short, units),
            None => {
                let words = stem.replace('_', " ");
                Quantity::new(&words, &words, units)
            }
        }
    }

    /// Whether `name` is a column of the table (not named by the fallback).
    pub fn is_listed_column(name: &str) -> bool {
        COLUMNS.iter().any(|c| c.0 == name)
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

    /// "label (units)" in this quantity's own units.
    pub fn heading(&self) -> String {
        self.axis_label(self.units)
    }

    /// A value with its short name and units, e.g. "slope 35°", "width 0.08 m", "Fr 2.35".
    pub fn value_text(&self, x: f64) -> String {
        let units = match self.units {
            "" => String::new(),
            "\u{b0}" => "\u{b0}".into(),
            u => format!(" {u}"),
        };
        format!("{} {}{units}", self.short, significant(x))
    }
}

/// A number to four significant digits, without float noise (0.09000000000000001 → 0.09):
/// plain notation from 0.001 to 10⁶, else scientific (2.500e-4).
pub fn significant(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 12) as usize;
    if x.abs() >= 1e-3 && x.abs() < 1e6 {
        let s = format!("{x:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_and_parameters_have_names_and_units() {
        assert_eq!(
            Quantity::of_column("force_x_n").heading(),
            "force on obstacle F_x (N)"
        );
        assert_eq!(
            Quantity::of_column("dead_zone_length_m").heading(),
            "dead-zone length L (m)"
        );
        assert_eq!(
            Quantity::of_column("/slope_deg").heading(),
            "slope angle \u{3b6} (\u{b0})"
        );
        assert_eq!(
            Quantity::of_column("/obstacles/0/width_m").value_text(0.08),
            "width 0.08 m"
        );
        assert_eq!(
            Quantity::of_column("/slope_deg").value_text(35.0),
            "slope 35\u{b0}"
        );
        // An unlisted pointer: its last token in words, units from the suffix.
        assert_eq!(
            Quantity::of_column("/material/bed_friction_deg").heading(),
            "bed friction (\u{b0})"
        );
        assert_eq!(
            Quantity::of_column("froude").heading(),
            "inflow Froude number Fr"
        );
    }

    #[test]
    fn numbers_without_float_noise() {
        assert_eq!(significant(0.09000000000000001), "0.09");
        assert_eq!(significant(0.07125), "0.07125");
        assert_eq!(significant(35.0), "35");
        assert_eq!(significant(184.93), "184.9");
        assert_eq!(significant(2.5e-4), "2.500e-4");
    }
}
