//! Where the diagnostics look for each obstacle, found once from the grid's obstacle labels:
//! its centre-line row, the columns of its front and rear faces on that row, the corner
//! cells of a block, and the fluid cells beside its faces.

use crate::solver::geometry::{Grid, NO_OBSTACLE, Obstacle};

/// The cells the diagnostics of one obstacle read (row-major interior indices).
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleFrame {
    /// The middle of the obstacle's extent across the slope (m).
    pub centre_y_m: f64,
    /// The centre-line row: through the middle of the obstacle's extent across the slope
    /// (for the paper's block, its centre y), or the nearest row holding obstacle cells.
    pub row: usize,
    /// First obstacle column on the centre line (the front face) and the first column
    /// behind it that is not the obstacle's (`cells_x` if the obstacle reaches the end).
    pub front_col: usize,
    pub rear_col: usize,
    /// A block's corner cells: the fluid cells diagonally upstream of its two upstream
    /// corners, i.e. column `front_col − 1` in the first rows outside the block on each side
    /// (the upstream corner on the flow side). Empty for other shapes.
    pub corners: Vec<usize>,
    /// The fluid cells sharing a face with the obstacle: it has been reached when one of
    /// them holds a grain diameter.
    pub touching: Vec<usize>,
}

impl ObstacleFrame {
    /// The frame of obstacle `index` on `grid` with `labels` ([`Grid::obstacle_labels`]);
    /// `None` if it covers no cell.
    pub fn of(grid: &Grid, labels: &[u32], obstacles: &[Obstacle], index: usize) -> Option<Self> {
        let (nx, ny) = (grid.cells_x, grid.cells_y);
        let o = index as u32;
        let mine = |i: usize, j: usize| labels[j * nx + i] == o;
        let has_cells = |j: usize| (0..nx).any(|i| mine(i, j));
        let (_, _, y_min, y_max) = obstacles[index].bounds();
        let centre = grid.row_at(0.5 * (y_min + y_max));
        let row = (0..ny)
            .filter(|&j| has_cells(j))
            .min_by_key(|&j| j.abs_diff(centre))?;
        let front_col = (0..nx).find(|&i| mine(i, row))?;
        let rear_col = (front_col..nx).find(|&i| !mine(i, row)).unwrap_or(nx);
        let corners = match obstacles[index] {
            Obstacle::Rectangle { .. } if front_col > 0 => {
                let outside = |j: &usize| !mine(front_col, *j);
                let below = (0..row).rev().find(outside);
                let above = (row + 1..ny).find(outside);
                [below, above]
                    .into_iter()
                    .flatten()
                    .map(|j| j * nx + front_col - 1)
                    .filter(|&c| labels[c] == NO_OBSTACLE)
                    .collect()
            }
            _ => Vec::new(),
        };
        let mut touching = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let c = j * nx + i;
                let beside = (i > 0 && mine(i - 1, j))
                    || (i + 1 < nx && mine(i + 1, j))
                    || (j > 0 && mine(i, j - 1))
                    || (j + 1 < ny && mine(i, j + 1));
                if labels[c] == NO_OBSTACLE && beside {
                    touching.push(c);
                }
            }
        }
        Some(ObstacleFrame {
            centre_y_m: 0.5 * (y_min + y_max),
            row,
            front_col,
            rear_col,
            corners,
            touching,
        })
    }
}
