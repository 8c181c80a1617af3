//! Obstacles and their rasterisation onto the grid as solid cells.
//!
//! Coordinates: x downslope from the inflow boundary (m), y cross-slope with y = 0 on the
//! centre line of the plane (m). A cell is solid when its centre lies inside an obstacle.

use serde::{Deserialize, Serialize};

/// An impermeable, infinitely tall obstacle (paper §4: no penetration u·n = 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Obstacle {
    /// Axis-aligned block; `front_x_m` is its upstream face.
    Rectangle {
        front_x_m: f64,
        center_y_m: f64,
        length_m: f64,
        width_m: f64,
    },
    Circle {
        center_x_m: f64,
        center_y_m: f64,
        radius_m: f64,
    },
    /// Simple polygon (wedges, V-shaped deflectors), vertices in order.
    Polygon { vertices_m: Vec<[f64; 2]> },
}

impl Obstacle {
    /// Whether the point (x, y) lies inside the obstacle.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        match self {
            Obstacle::Rectangle {
                front_x_m,
                center_y_m,
                length_m,
                width_m,
            } => {
                x > *front_x_m && x < front_x_m + length_m && (y - center_y_m).abs() < 0.5 * width_m
            }
            Obstacle::Circle {
                center_x_m,
                center_y_m,
                radius_m,
            } => (x - center_x_m).powi(2) + (y - center_y_m).powi(2) < radius_m * radius_m,
            Obstacle::Polygon { vertices_m } => point_in_polygon(vertices_m, x, y),
        }
    }

    /// Bounding box (x_min, x_max, y_min, y_max) in metres.
    pub fn bounds(&self) -> (f64, f64, f64, f64) {
        match self {
            Obstacle::Rectangle {
                front_x_m,
                center_y_m,
                length_m,
                width_m,
            } => (
                *front_x_m,
                front_x_m + length_m,
                center_y_m - 0.5 * width_m,
                center_y_m + 0.5 * width_m,
            ),
            Obstacle::Circle {
                center_x_m,
                center_y_m,
                radius_m,
            } => (
                center_x_m - radius_m,
                center_x_m + radius_m,
                center_y_m - radius_m,
                center_y_m + radius_m,
            ),
            Obstacle::Polygon { vertices_m } => vertices_m.iter().fold(
                (
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ),
                |(a, b, c, d), p| (a.min(p[0]), b.max(p[0]), c.min(p[1]), d.max(p[1])),
            ),
        }
    }
}

/// Even–odd ray casting test.
fn point_in_polygon(vertices: &[[f64; 2]], x: f64, y: f64) -> bool {
    let n = vertices.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (xi, yi) = (vertices[i][0], vertices[i][1]);
        let (xj, yj) = (vertices[j][0], vertices[j][1]);
        if (yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// Uniform cell-centred grid on [0, L] × [−W/2, W/2].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub cells_x: usize,
    pub cells_y: usize,
    pub dx: f64,
    pub dy: f64,
    pub width_m: f64,
}

impl Grid {
    /// x of the centre of column `i` (m).
    pub fn x_center(&self, i: usize) -> f64 {
        (i as f64 + 0.5) * self.dx
    }
    /// y of the centre of row `j` (m).
    pub fn y_center(&self, j: usize) -> f64 {
        -0.5 * self.width_m + (j as f64 + 0.5) * self.dy
    }
    /// The grid twice as fine each way (a refinement patch's cells are some of its cells).
    pub fn refined(&self) -> Grid {
        Grid {
            cells_x: 2 * self.cells_x,
            cells_y: 2 * self.cells_y,
            dx: 0.5 * self.dx,
            dy: 0.5 * self.dy,
            width_m: self.width_m,
        }
    }
    /// Row whose centre is nearest to y (clamped to the grid).
    pub fn row_at(&self, y: f64) -> usize {
        (((y + 0.5 * self.width_m) / self.dy - 0.5).round().max(0.0) as usize).min(self.cells_y - 1)
    }

    /// Solid mask, row-major [cells_y][cells_x]: true where a cell centre is inside any obstacle.
    pub fn solid_mask(&self, obstacles: &[Obstacle]) -> Vec<bool> {
        self.obstacle_labels(obstacles)
            .iter()
            .map(|l| *l != NO_OBSTACLE)
            .collect()
    }

    /// Which obstacle each cell belongs to, row-major [cells_y][cells_x]: the index of the
    /// first obstacle (scenario order) containing the cell centre, or [`NO_OBSTACLE`].
    pub fn obstacle_labels(&self, obstacles: &[Obstacle]) -> Vec<u32> {
        let mut labels = vec![NO_OBSTACLE; self.cells_x * self.cells_y];
        for j in 0..self.cells_y {
            let y = self.y_center(j);
            for i in 0..self.cells_x {
                let x = self.x_center(i);
                if let Some(o) = obstacles.iter().position(|o| o.contains(x, y)) {
                    labels[j * self.cells_x + i] = o as u32;
                }
            }
        }
        labels
    }
}

/// The label of a fluid cell in [`Grid::obstacle_labels`].
pub const NO_OBSTACLE: u32 = u32::MAX;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_block_falls_on_cell_faces() {
        // 2 m × 0.6 m at 1200 × 360: the 3 × 8 cm block at x = 0.70 m covers 18 × 48 cells.
        let grid = Grid {
            cells_x: 1200,
            cells_y: 360,
            dx: 2.0 / 1200.0,
            dy: 0.6 / 360.0,
            width_m: 0.6,
        };
        let block = Obstacle::Rectangle {
            front_x_m: 0.7,
            center_y_m: 0.0,
            length_m: 0.03,
            width_m: 0.08,
        };
        let n = grid.solid_mask(&[block]).iter().filter(|s| **s).count();
        assert_eq!(n, 18 * 48);
    }

    #[test]
    fn polygon_wedge_contains_its_interior() {
        let wedge = Obstacle::Polygon {
            vertices_m: vec![[0.5, 0.0], [0.6, 0.05], [0.6, -0.05]],
        };
        assert!(wedge.contains(0.58, 0.0));
        assert!(!wedge.contains(0.52, 0.04));
        assert!(!wedge.contains(0.65, 0.0));
    }
}
