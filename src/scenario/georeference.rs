//! Where the slope lies on a map: an optional `georeference` that places the scenario's
//! slope frame in a projected coordinate reference system, so that GeoTIFFs and ESRI ASCII
//! grids land on a map.
//!
//! The slope frame is the paper's Oxyz (§2): x downslope from the inflow edge, y across the
//! slope from the centre line, z the upward normal; it is right-handed, so seen from above +y
//! points to the **left** of the downslope direction. A map shows the horizontal projection
//! of the slope: a downslope distance x covers x cos ζ on the map, a cross-slope distance y
//! covers y. With α the downslope azimuth (clockwise from grid north), the map point of the
//! slope point (x, y) is
//!
//!   E = E0 + x cos ζ sin α − y cos α,
//!   N = N0 + x cos ζ cos α + y sin α,
//!
//! (E0, N0) the `origin`. Heights are not modelled: the map is of the plan view only.

use serde::{Deserialize, Serialize};

/// `{"epsg": 2056, "origin": [2600000.0, 1200000.0], "azimuth_deg": 135.0}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Georeference {
    /// EPSG code of a projected coordinate reference system in metres (e.g. 2056, CH1903+ /
    /// LV95); 1024 to 32766, the codes a GeoTIFF's ProjectedCSTypeGeoKey holds.
    pub epsg: u32,
    /// Map position (easting, northing; m in that CRS) of the slope frame's origin: x = 0
    /// (the inflow edge), y = 0 (the centre line).
    pub origin: [f64; 2],
    /// Downslope direction in degrees clockwise from grid north, in [0, 360); 0 when left
    /// out.
    #[serde(default)]
    pub azimuth_deg: f64,
}

/// An affine map of the plane: `[p, q] ↦ [a·p + b·q + c, d·p + e·q + f]`, stored as
/// `[[a, b, c], [d, e, f]]`.
pub type Affine = [[f64; 3]; 2];

impl Georeference {
    /// sin α and cos α, exact at quarter turns (so that an axis-aligned slope has zeros in its
    /// transform, not 6e-17).
    fn sin_cos(&self) -> (f64, f64) {
        let a = self.azimuth_deg;
        match a {
            0.0 => (0.0, 1.0),
            90.0 => (1.0, 0.0),
            180.0 => (0.0, -1.0),
            270.0 => (-1.0, 0.0),
            _ => a.to_radians().sin_cos(),
        }
    }

    /// The slope frame to the map (module docs) on a slope of `zeta_rad`: (x, y) in m along
    /// the slope to (E, N) in m of the CRS.
    pub fn slope_to_map(&self, zeta_rad: f64) -> Affine {
        let (s, c) = self.sin_cos();
        let k = zeta_rad.cos();
        let [e0, n0] = self.origin;
        [[k * s, -c, e0], [k * c, s, n0]]
    }

    /// The map point (E, N) of the slope point (`x_m`, `y_m`) on a slope of `zeta_rad`.
    pub fn map_point(&self, zeta_rad: f64, x_m: f64, y_m: f64) -> [f64; 2] {
        apply(&self.slope_to_map(zeta_rad), x_m, y_m)
    }

    /// The number of quarter turns (0–3) when the azimuth is 0, 90, 180 or 270° (the slope's
    /// axes run along the map's), else `None`.
    pub fn quarter_turns(&self) -> Option<u8> {
        match self.azimuth_deg {
            0.0 => Some(0),
            90.0 => Some(1),
            180.0 => Some(2),
            270.0 => Some(3),
            _ => None,
        }
    }
}

/// `m` applied to (p, q).
pub fn apply(m: &Affine, p: f64, q: f64) -> [f64; 2] {
    [
        m[0][0] * p + m[0][1] * q + m[0][2],
        m[1][0] * p + m[1][1] * q + m[1][2],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(azimuth_deg: f64) -> Georeference {
        Georeference {
            epsg: 2056,
            origin: [2_600_000.0, 1_200_000.0],
            azimuth_deg,
        }
    }

    /// Map metres: 1e-9 m is far below any survey and above the rounding of 2.6e6 (5e-10).
    fn close(a: [f64; 2], b: [f64; 2]) {
        assert!(
            (a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6,
            "{a:?} != {b:?}"
        );
    }

    /// A known cell centre on a 38° slope: 1 m downslope covers cos 38° = 0.788 m of map.
    /// Cell (i = 10, j = 3) of a 0.1 m grid centred across a 1 m wide strip is at
    /// x = 1.05 m, y = −0.5 + 0.35 = −0.15 m.
    #[test]
    fn a_cell_centre_lands_on_its_map_point() {
        let z = 38f64.to_radians();
        let (x, y) = (1.05, -0.15);
        let k = z.cos();
        let (e0, n0) = (2_600_000.0, 1_200_000.0);
        // Downslope north: x goes north, +y (left of north) goes west.
        close(at(0.0).map_point(z, x, y), [e0 - y, n0 + k * x]);
        // Downslope east: x goes east, +y (left of east) goes north.
        close(at(90.0).map_point(z, x, y), [e0 + k * x, n0 + y]);
        // Downslope south-east: x along (1, −1)/√2, +y (left of south-east) north-east.
        let r = 0.5f64.sqrt();
        close(
            at(135.0).map_point(z, x, y),
            [e0 + r * (k * x + y), n0 + r * (-k * x + y)],
        );
    }

    /// +y lies to the left of the downslope direction seen from above: the cross product of
    /// the map images of x̂ and ŷ points up (positive), for every azimuth.
    #[test]
    fn plus_y_is_left_of_downslope() {
        for a in [0.0, 45.0, 90.0, 135.0, 200.0, 270.0, 359.0] {
            let m = at(a).slope_to_map(30f64.to_radians());
            let cross = m[0][0] * m[1][1] - m[1][0] * m[0][1];
            assert!(cross > 0.0, "azimuth {a}: {cross}");
        }
        // The origin's left at azimuth 0 is due west.
        let west = at(0.0).map_point(0.0, 0.0, 1.0);
        assert_eq!(west, [2_600_000.0 - 1.0, 1_200_000.0]);
    }

    /// Quarter turns have exact zeros (no 6e-17 rotation in the files).
    #[test]
    fn quarter_turns_are_exact() {
        for (a, k) in [(0.0, 0), (90.0, 1), (180.0, 2), (270.0, 3)] {
            let g = at(a);
            assert_eq!(g.quarter_turns(), Some(k));
            let m = g.slope_to_map(0.5);
            assert_eq!(
                m[0][0] * m[1][0],
                0.0,
                "azimuth {a}: {m:?} is not axis-aligned"
            );
        }
        assert_eq!(at(135.0).quarter_turns(), None);
    }
}
