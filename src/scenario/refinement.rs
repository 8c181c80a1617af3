//! `numerics.refinement`: the `"obstacles"` refinement (the default) or `"none"` (the
//! uniform grid): the former is one level of patches refined by 2 around each obstacle
//! (`solver::refine::patches_around`), sized from the theory's dead-zone (7.23) and vacuum
//! (8.8) lengths plus a margin. JSON: `"none"`, `"obstacles"` (default settings) or
//! `{"mode": "obstacles", "margin_obstacle_widths": 0.5}`.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::solver::config::CellRect;
use crate::solver::refine::{RefinementSettings, TheoryLengths, patches_around};

use super::Scenario;

/// How the grid is refined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RefinementSpec {
    /// The uniform grid of `domain.cells_x` × `domain.cells_y`.
    None,
    /// Patches around every obstacle.
    Obstacles(RefinementSettings),
}

impl RefinementSpec {
    pub fn is_none(&self) -> bool {
        *self == RefinementSpec::None
    }

    /// The uniform grid: what a stored scenario without a `refinement` member ran on.
    pub fn uniform() -> Self {
        RefinementSpec::None
    }
}

#[derive(Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
enum Mode {
    None,
    Obstacles,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Full {
    mode: Mode,
    #[serde(default = "default_margin")]
    margin_obstacle_widths: f64,
}

fn default_margin() -> f64 {
    RefinementSettings::default().margin_obstacle_widths
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Repr {
    Name(Mode),
    Full(Full),
}

impl Serialize for RefinementSpec {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            RefinementSpec::None => Mode::None.serialize(s),
            RefinementSpec::Obstacles(r) => Full {
                mode: Mode::Obstacles,
                margin_obstacle_widths: r.margin_obstacle_widths,
            }
            .serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for RefinementSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (mode, margin) = match Repr::deserialize(d)? {
            Repr::Name(m) => (m, default_margin()),
            Repr::Full(f) => (f.mode, f.margin_obstacle_widths),
        };
        Ok(match mode {
            Mode::None => RefinementSpec::None,
            Mode::Obstacles => RefinementSpec::Obstacles(RefinementSettings {
                margin_obstacle_widths: margin,
            }),
        })
    }
}

/// How far behind an obstacle its patch reaches, in vacuum lengths (8.8): the simulated
/// vacuum is 0.9–1.1 × (8.8) for supercritical inflow but 1.3–1.8 × for subcritical
/// (docs/collapse.md, paper figure 22), and a vacuum that closes on the base grid beyond the
/// patch is read there, on coarse cells (the subcritical case at 600 × 180 with the patch
/// at 1 × (8.8): 19.3 cm against 24.1 cm at 0.83 mm).
fn vacuum_reach(froude: f64) -> f64 {
    if froude < 1.0 { 2.0 } else { 1.25 }
}

impl Scenario {
    /// The refinement patches of this scenario's base grid (empty for `"none"`).
    pub fn refinement_patches(&self) -> Vec<CellRect> {
        let RefinementSpec::Obstacles(settings) = self.numerics.refinement else {
            return Vec::new();
        };
        let theory = crate::theory::predict(&self.theory_input());
        let (dx, dy) = self.domain.cell_size_m();
        let grid = crate::solver::geometry::Grid {
            cells_x: self.domain.cells_x,
            cells_y: self.domain.cells_y,
            dx,
            dy,
            width_m: self.domain.width_m,
        };
        let lengths = TheoryLengths {
            dead_zone_m: theory.dead_zone_length_m,
            vacuum_m: theory
                .vacuum_length_m
                .map(|l| l * vacuum_reach(theory.froude)),
            shock_standoff_m: None,
        };
        patches_around(&grid, &self.obstacles, lengths, &settings)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_names_and_settings() {
        let p = |s: &str| serde_json::from_str::<RefinementSpec>(s).unwrap();
        assert_eq!(p("\"none\""), RefinementSpec::None);
        assert_eq!(
            p("\"obstacles\""),
            RefinementSpec::Obstacles(RefinementSettings::default())
        );
        let r = p(r#"{"mode": "obstacles", "margin_obstacle_widths": 1.0}"#);
        assert_eq!(
            r,
            RefinementSpec::Obstacles(RefinementSettings {
                margin_obstacle_widths: 1.0
            })
        );
        assert_eq!(p(&serde_json::to_string(&r).unwrap()), r);
        assert!(
            serde_json::from_str::<RefinementSpec>(r#"{"mode": "obstacles", "x": 1}"#).is_err()
        );
    }

    /// The canonical JSON of a uniform-grid scenario is what it was before refinement
    /// existed (no `refinement` member: stored results are reused, hashes unchanged); a
    /// stored scenario without the member reads back as uniform, while a submission without
    /// it takes the default (`"obstacles"`), which the canonical JSON then names; each parses
    /// back to itself.
    #[test]
    fn the_canonical_json_names_refinement_only_when_there_is_one() {
        let asked = serde_json::json!({ "numerics": { "refinement": "none" } });
        let uniform = crate::scenario::parse_scenario(&asked).unwrap();
        let text = serde_json::to_string(&uniform).unwrap();
        assert!(!text.contains("refinement"), "{text}");
        let stored: Scenario = serde_json::from_str(&text).unwrap();
        assert_eq!(stored, uniform);
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(
            crate::scenario::parse_scenario(&back)
                .unwrap()
                .numerics
                .refinement,
            RefinementSpec::Obstacles(RefinementSettings::default()),
            "a submission without the member takes the default"
        );
        let refined = crate::scenario::parse_scenario(&serde_json::json!({})).unwrap();
        assert_eq!(
            refined.numerics.refinement,
            RefinementSpec::Obstacles(RefinementSettings::default())
        );
        let text = serde_json::to_string(&refined).unwrap();
        assert!(text.contains("\"refinement\""), "{text}");
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(crate::scenario::parse_scenario(&back).unwrap(), refined);
        let stored: Scenario = serde_json::from_str(&text).unwrap();
        assert_eq!(stored, refined);
    }

    #[test]
    fn paper_case_gets_one_patch_around_the_block() {
        let mut s = Scenario::default();
        (s.domain.cells_x, s.domain.cells_y) = (600, 180);
        s.numerics.refinement = RefinementSpec::Obstacles(RefinementSettings::default());
        let p = s.refinement_patches();
        assert_eq!(p.len(), 1);
        let r = p[0];
        // The block: x 0.70–0.73 m (cells 210–219), y ±0.04 m (cells 78–102).
        assert!(
            r.i0 < 210 && r.i1 > 219 + 70 && r.j0 < 78 && r.j1 > 102,
            "{r:?}"
        );
        // Its fine rows end with two scalar cells (`patches_around`).
        assert_eq!((2 * r.size().0) % 16, 2, "{r:?}");
    }
}
