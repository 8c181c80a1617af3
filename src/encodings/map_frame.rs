//! Where a field's raster lies on a map: a projected CRS and the affine map from the local
//! slope frame into it (the scenario's `georeference`), and what the GIS formats make of it.
//!
//! A GeoTIFF carries any affine map (ModelTransformationTag). An ESRI ASCII grid has no
//! rotation: its columns run east and its lines south, so it can be written in map
//! coordinates only when the slope's axes run along the map's ([`MapFrame::ascii_turn`]),
//! the values reordered to north up.

use super::Grid;

/// A projected CRS (`epsg`) and the affine map from the slope frame (x, y; m along the
/// slope) to it (E, N; m): `E = a·x + b·y + c`, `N = d·x + e·y + f` for
/// `slope_to_map = [[a, b, c], [d, e, f]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapFrame {
    pub epsg: u16,
    pub slope_to_map: [[f64; 3]; 2],
}

/// How an ESRI ASCII grid's values are ordered against the field's storage (row j at
/// increasing y, column i at increasing x): where the slope's +x points on the map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AsciiTurn {
    /// +x east, +y north: file lines are storage rows from the last (the local frame too).
    East,
    /// +x west, +y south: storage rows from the first, each reversed.
    West,
    /// +x north, +y west: file lines are storage columns from the last; a line runs from the
    /// largest y (west) to the smallest.
    North,
    /// +x south, +y east: storage columns from the first, a line from the smallest y.
    South,
}

impl AsciiTurn {
    /// (lines, values per line) of a `grid` field's file.
    pub fn shape(self, grid: &Grid) -> (usize, usize) {
        match self {
            AsciiTurn::East | AsciiTurn::West => (grid.rows, grid.cols),
            AsciiTurn::North | AsciiTurn::South => (grid.cols, grid.rows),
        }
    }

    /// The storage index of the value at `line`, `column` of the file.
    pub fn source(self, grid: &Grid, line: usize, column: usize) -> usize {
        let (rows, cols) = (grid.rows, grid.cols);
        let (j, i) = match self {
            AsciiTurn::East => (rows - 1 - line, column),
            AsciiTurn::West => (line, cols - 1 - column),
            AsciiTurn::North => (rows - 1 - column, cols - 1 - line),
            AsciiTurn::South => (column, line),
        };
        j * cols + i
    }
}

impl MapFrame {
    /// The map point (E, N) of the slope point (x, y).
    pub fn map_point(&self, x: f64, y: f64) -> [f64; 2] {
        let m = &self.slope_to_map;
        [
            m[0][0] * x + m[0][1] * y + m[0][2],
            m[1][0] * x + m[1][1] * y + m[1][2],
        ]
    }

    /// The map point of a raster position (column, row; 0, 0 the outer corner of the first
    /// image row's first cell, the row of largest y) of a `grid` field: the GeoTIFF's
    /// ModelTransformation as `[[a, b, c], [d, e, f]]`, `E = a·col + b·row + c`.
    pub fn raster_to_map(&self, grid: &Grid) -> [[f64; 3]; 2] {
        let m = &self.slope_to_map;
        let (x0, y0) = (grid.x_min, grid.y_max());
        let row = |r: &[f64; 3]| {
            [
                r[0] * grid.dx,
                -r[1] * grid.dy,
                r[0] * x0 + r[1] * y0 + r[2],
            ]
        };
        [row(&m[0]), row(&m[1])]
    }

    /// Where the slope's +x points when the slope's axes run along the map's (the azimuth a
    /// multiple of 90°, so the transform has exact zeros); `None` for a rotated slope.
    pub fn ascii_turn(&self) -> Option<AsciiTurn> {
        let [[a, b, _], [d, e, _]] = self.slope_to_map;
        match (a, b, d, e) {
            (a, 0.0, 0.0, e) if a > 0.0 && e > 0.0 => Some(AsciiTurn::East),
            (a, 0.0, 0.0, e) if a < 0.0 && e < 0.0 => Some(AsciiTurn::West),
            (0.0, b, d, 0.0) if d > 0.0 && b < 0.0 => Some(AsciiTurn::North),
            (0.0, b, d, 0.0) if d < 0.0 && b > 0.0 => Some(AsciiTurn::South),
            _ => None,
        }
    }

    /// The downslope azimuth (degrees clockwise from grid north) this frame implies.
    pub fn azimuth_deg(&self) -> f64 {
        let [[a, ..], [d, ..]] = self.slope_to_map;
        a.atan2(d).to_degrees().rem_euclid(360.0)
    }

    /// The ESRI ASCII placement of an axis-aligned `grid` field: the lower-left outer corner
    /// (E, N) of its north-up raster and the cell's east and north extents (m).
    pub fn ascii_placement(&self, grid: &Grid) -> ([f64; 2], [f64; 2]) {
        let corners = [
            (grid.x_min, grid.y_min),
            (grid.x_max(), grid.y_min),
            (grid.x_min, grid.y_max()),
            (grid.x_max(), grid.y_max()),
        ]
        .map(|(x, y)| self.map_point(x, y));
        let min = |k: usize| corners.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min);
        let [[a, b, _], [d, e, _]] = self.slope_to_map;
        let cell = [
            (a * grid.dx).abs() + (b * grid.dy).abs(),
            (d * grid.dx).abs() + (e * grid.dy).abs(),
        ];
        ([min(0), min(1)], cell)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The frame of a 38° slope at a quarter-turn azimuth, origin (1000, 2000).
    fn frame(azimuth: u32) -> MapFrame {
        let k = 38f64.to_radians().cos();
        let (s, c) = match azimuth {
            0 => (0.0, 1.0),
            90 => (1.0, 0.0),
            180 => (0.0, -1.0),
            270 => (-1.0, 0.0),
            _ => (azimuth as f64).to_radians().sin_cos(),
        };
        MapFrame {
            epsg: 2056,
            slope_to_map: [[k * s, -c, 1000.0], [k * c, s, 2000.0]],
        }
    }

    /// For every quarter turn, the file's line `l`, column `c` holds the cell whose centre's
    /// map point is at the centre of that file cell: (E_ll + (c + ½)·ΔE, N_ll + (lines − l −
    /// ½)·ΔN). Checked for every cell of a 3 × 5 grid, so any flip or transposition fails.
    #[test]
    fn ascii_cells_land_where_their_centres_are() {
        let grid = Grid::of_domain(3, 5, 0.5, 0.3);
        for az in [0, 90, 180, 270] {
            let f = frame(az);
            let turn = f.ascii_turn().expect("axis-aligned");
            let (lines, per_line) = turn.shape(&grid);
            let ([e0, n0], [de, dn]) = f.ascii_placement(&grid);
            for l in 0..lines {
                for c in 0..per_line {
                    let k = turn.source(&grid, l, c);
                    let (j, i) = (k / grid.cols, k % grid.cols);
                    let x = grid.x_min + (i as f64 + 0.5) * grid.dx;
                    let y = grid.y_min + (j as f64 + 0.5) * grid.dy;
                    let want = [
                        e0 + (c as f64 + 0.5) * de,
                        n0 + ((lines - l) as f64 - 0.5) * dn,
                    ];
                    let got = f.map_point(x, y);
                    assert!(
                        (got[0] - want[0]).abs() < 1e-9 && (got[1] - want[1]).abs() < 1e-9,
                        "azimuth {az}, line {l}, column {c}: {got:?} != {want:?}"
                    );
                }
            }
        }
        assert_eq!(frame(135).ascii_turn(), None);
        assert_eq!(frame(90).ascii_turn(), Some(AsciiTurn::East));
    }

    /// The GeoTIFF transform puts raster position (i + ½, rows − j − ½) at the map point of
    /// cell (i, j)'s centre, at 135°.
    #[test]
    fn raster_transform_places_cell_centres() {
        let grid = Grid::of_domain(4, 6, 0.6, 0.2);
        let f = frame(135);
        let t = f.raster_to_map(&grid);
        for (i, j) in [(0, 0), (5, 3), (2, 1)] {
            let (col, row) = (i as f64 + 0.5, (grid.rows - j) as f64 - 0.5);
            let got = [
                t[0][0] * col + t[0][1] * row + t[0][2],
                t[1][0] * col + t[1][1] * row + t[1][2],
            ];
            let x = grid.x_centres()[i];
            let y = grid.y_centres()[j];
            let want = f.map_point(x, y);
            assert!((got[0] - want[0]).abs() < 1e-9 && (got[1] - want[1]).abs() < 1e-9);
        }
        assert!((f.azimuth_deg() - 135.0).abs() < 1e-12);
    }
}
