//! The grid a field lives on, in the local engineering frame every export uses: x downslope
//! from the inflow edge, y across the slope from the centre line, both in metres along the
//! slope plane. GIS formats place the raster by its outer corner; NPY users get cell centres.

/// A regular grid of `rows` × `cols` cells of `dx` × `dy` metres whose lower-left outer
/// corner (smallest x, smallest y) is at (`x_min`, `y_min`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub rows: usize,
    pub cols: usize,
    pub dx: f64,
    pub dy: f64,
    pub x_min: f64,
    pub y_min: f64,
}

impl Grid {
    /// The grid of a scenario's domain: `length_m` downslope from x = 0, `width_m` across
    /// centred on y = 0.
    /// The cells are [`cell_size`]s, so a file states 0.6 m / 48 as 0.0125, not as the
    /// float quotient 0.012499999999999999.
    pub fn of_domain(rows: usize, cols: usize, length_m: f64, width_m: f64) -> Grid {
        Grid {
            rows,
            cols,
            dx: cell_size(length_m, cols),
            dy: cell_size(width_m, rows),
            x_min: 0.0,
            y_min: -0.5 * width_m,
        }
    }

    pub fn x_max(&self) -> f64 {
        self.x_min + self.cols as f64 * self.dx
    }

    pub fn y_max(&self) -> f64 {
        self.y_min + self.rows as f64 * self.dy
    }

    /// x of the centres of the columns, downslope.
    pub fn x_centres(&self) -> Vec<f64> {
        (0..self.cols)
            .map(|i| self.x_min + (i as f64 + 0.5) * self.dx)
            .collect()
    }

    /// y of the centres of the rows, in storage order (increasing y).
    pub fn y_centres(&self) -> Vec<f64> {
        (0..self.rows)
            .map(|j| self.y_min + (j as f64 + 0.5) * self.dy)
            .collect()
    }

    /// True when the cells are square to a relative 1e-9 (what one `cellsize` can state).
    pub fn square_cells(&self) -> bool {
        (self.dx - self.dy).abs() <= 1e-9 * self.dx.abs().max(self.dy.abs())
    }
}

/// `length_m / cells` as the nearest double to the decimal quotient of `length_m` as written
/// (its shortest round-trip decimal) and `cells`, when that quotient has at most 17
/// significant digits (0.6 / 48 = 0.0125 exactly); else the float quotient (1 / 3: no
/// decimal is exact, and the two differ by at most an ulp). Either way within an ulp of
/// `length_m / cells`.
pub fn cell_size(length_m: f64, cells: usize) -> f64 {
    let q = length_m / cells as f64;
    let Some((m, e)) = decimal(length_m) else {
        return q;
    };
    for digits in 1..=17 {
        let text = format!("{:.*e}", digits - 1, q);
        if let Some((qm, qe)) = decimal(text.parse().unwrap_or(f64::NAN))
            && exact_product(qm, qe, cells as u128, m, e)
        {
            return text.parse().unwrap_or(q);
        }
    }
    q
}

/// A finite positive `x`'s shortest round-trip decimal as (mantissa, exponent): x = m·10^e.
fn decimal(x: f64) -> Option<(u128, i32)> {
    if !(x.is_finite() && x > 0.0) {
        return None;
    }
    let text = format!("{x:e}");
    let (mantissa, exp) = text.split_once('e')?;
    let exp: i32 = exp.parse().ok()?;
    let fraction = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
    let digits: u128 = mantissa.replace('.', "").parse().ok()?;
    Some((digits, exp - fraction))
}

/// Whether qm·10^qe · n = m·10^e exactly (in integers; false when they overflow).
fn exact_product(qm: u128, qe: i32, n: u128, m: u128, e: i32) -> bool {
    let low = qe.min(e);
    let scale = |v: u128, by: i32| 10u128.checked_pow(by as u32).and_then(|p| v.checked_mul(p));
    match (
        qm.checked_mul(n).and_then(|v| scale(v, qe - low)),
        scale(m, e - low),
    ) {
        (Some(a), Some(b)) => a == b,
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_sizes_are_the_decimal_quotients() {
        // 0.6 / 48 in floats is 0.012499999999999999; the decimal 0.0125 exactly.
        assert_ne!(0.6 / 48.0, 0.0125);
        assert_eq!(cell_size(0.6, 48), 0.0125);
        assert_eq!(format!("{}", cell_size(0.6, 48)), "0.0125");
        assert_eq!(cell_size(2.0, 1200), 2.0 / 1200.0);
        assert_eq!(cell_size(0.6, 360), 0.6 / 360.0);
        assert_eq!(format!("{}", cell_size(0.3, 3)), "0.1");
        assert_eq!(format!("{}", cell_size(2.0, 160)), "0.0125");
        assert_eq!(format!("{}", cell_size(0.6, 120)), "0.005");
        // Within an ulp of the float quotient, for many lengths and counts.
        for cells in [3, 7, 48, 96, 160, 360, 1200, 4096] {
            for length in [0.1, 0.2, 0.3, 0.6, 0.7, 1.0, 2.0, 2.5, 12.3] {
                let q = length / cells as f64;
                let c = cell_size(length, cells);
                assert!(
                    (c - q).abs() <= q * f64::EPSILON,
                    "{length} / {cells}: {c} vs {q}"
                );
            }
        }
    }
}
