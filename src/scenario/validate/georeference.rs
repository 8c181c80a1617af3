//! The georeference's checks: an EPSG code a GeoTIFF can carry, a finite origin, an azimuth
//! in [0, 360).

use super::Checker;
use crate::scenario::Georeference;

/// EPSG codes a GeoTIFF's ProjectedCSTypeGeoKey holds (a SHORT; 32767 means user-defined).
pub const EPSG_RANGE: std::ops::RangeInclusive<u32> = 1024..=32766;

/// Geographic CRSs (degrees, not metres) that are the likeliest mistakes for a projected one.
const GEOGRAPHIC: [(u32, &str); 4] = [
    (4326, "WGS 84"),
    (4258, "ETRS89"),
    (4269, "NAD83"),
    (4150, "CH1903+"),
];

impl Checker {
    pub(super) fn georeference(&mut self, g: &Georeference) {
        let ptr = "/georeference/epsg";
        if self.require(EPSG_RANGE.contains(&g.epsg), ptr, || {
            format!(
                "must be the EPSG code of a projected CRS, {} to {} (got {})",
                EPSG_RANGE.start(),
                EPSG_RANGE.end(),
                g.epsg
            )
        }) && let Some((code, name)) = GEOGRAPHIC.iter().find(|(c, _)| *c == g.epsg)
        {
            self.push(
                ptr,
                format!(
                    "EPSG:{code} ({name}) is a geographic CRS in degrees; give the projected CRS in metres the map uses (e.g. 2056 for CH1903+ / LV95, a UTM zone such as 32632)"
                ),
            );
        }
        for (k, axis) in ["easting", "northing"].iter().enumerate() {
            let v = g.origin[k];
            self.require(v.is_finite(), &format!("/georeference/origin/{k}"), || {
                format!("the origin's {axis} must be a finite number (m) (got {v})")
            });
        }
        let a = g.azimuth_deg;
        self.number(
            "/georeference/azimuth_deg",
            a,
            "in [0, 360) (degrees clockwise from grid north)",
            (0.0..360.0).contains(&a),
        );
    }
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::super::tests::{errors, pointers};
    use crate::scenario::{Georeference, parse_scenario};

    #[test]
    fn a_georeference_parses_with_its_default_azimuth() {
        let g = json!({"epsg": 2056, "origin": [2600000.0, 1200000.0]});
        let s = parse_scenario(&json!({ "georeference": g })).unwrap();
        let want = Georeference {
            epsg: 2056,
            origin: [2_600_000.0, 1_200_000.0],
            azimuth_deg: 0.0,
        };
        assert_eq!(s.georeference, Some(want));
        let none = parse_scenario(&json!({ "georeference": null })).unwrap();
        assert_eq!(none.georeference, None);
        // Left out of the canonical JSON when absent (stored scenarios keep their hashes).
        let text = serde_json::to_string(&none).unwrap();
        assert!(!text.contains("georeference"), "{text}");
    }

    /// Every bad field is named by its own pointer, all at once.
    #[test]
    fn each_bad_field_is_named() {
        let bad =
            json!({"georeference": {"epsg": 70000, "origin": [1.0, 2.0], "azimuth_deg": 360.0}});
        assert_eq!(
            pointers(bad),
            ["/georeference/epsg", "/georeference/azimuth_deg"]
        );
        let negative =
            json!({"georeference": {"epsg": 2056, "origin": [0, 0], "azimuth_deg": -0.5}});
        assert_eq!(pointers(negative), ["/georeference/azimuth_deg"]);
        let wgs84 = errors(json!({"georeference": {"epsg": 4326, "origin": [7.4, 46.9]}}));
        assert_eq!(wgs84[0].pointer, "/georeference/epsg");
        assert!(
            wgs84[0].reason.contains("geographic"),
            "{}",
            wgs84[0].reason
        );
        let missing = errors(json!({"georeference": {"origin": [0, 0]}}));
        assert_eq!(missing[0].pointer, "/georeference");
        assert!(missing[0].reason.contains("epsg"), "{}", missing[0].reason);
        let typed = pointers(json!({"georeference": {"epsg": 2056, "origin": [0, "north"]}}));
        assert_eq!(typed, ["/georeference/origin/1"]);
        assert_eq!(
            pointers(json!({"georeference": "EPSG:2056"})),
            ["/georeference"]
        );
    }

    /// A non-finite origin (possible from Rust, not from JSON) is refused per coordinate.
    #[test]
    fn a_non_finite_origin_is_refused() {
        let s = crate::scenario::Scenario {
            georeference: Some(Georeference {
                epsg: 2056,
                origin: [f64::NAN, 0.0],
                azimuth_deg: 90.0,
            }),
            ..Default::default()
        };
        let e = s.validate().unwrap_err().0;
        let p: Vec<&str> = e.iter().map(|e| e.pointer.as_str()).collect();
        assert_eq!(p, ["/georeference/origin/0"]);
    }
}
