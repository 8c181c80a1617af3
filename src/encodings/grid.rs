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
    pub fn of_domain(rows: usize, cols: usize, length_m: f64, width_m: f64) -> Grid {
        Grid {
            rows,
            cols,
            dx: length_m / cols as f64,
            dy: width_m / rows as f64,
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
