//! Shared set-up of the solver tests: small periodic or closed boxes on a slope.
#![allow(dead_code)]

use chuteflow::solver::config::{EndBoundary, InitialState, Numerics, SolverConfig};
use chuteflow::solver::geometry::Obstacle;
use chuteflow::solver::material::Material;

/// A periodic box of `nx` × `ny` cells of 5 mm at `slope_deg`, filled with a uniform layer of
/// thickness `h` (m) and downslope velocity `u` (m/s); no obstacles, no drainage.
pub fn periodic_box(slope_deg: f64, nx: usize, ny: usize, h: f64, u: f64) -> SolverConfig {
    let n = nx * ny;
    SolverConfig {
        slope_deg,
        material: Material::MASONRY_SAND,
        length_m: nx as f64 * 5e-3,
        width_m: ny as f64 * 5e-3,
        cells_x: nx,
        cells_y: ny,
        obstacles: vec![],
        inflow_thickness_m: h,
        inflow_velocity_m_s: u,
        ends: EndBoundary::Periodic,
        periodic_sides: true,
        drainage: None,
        initial: InitialState::Fields {
            h: vec![h; n],
            u: vec![u; n],
            v: vec![0.0; n],
        },
        numerics: Numerics::default(),
        refinement: Vec::new(),
    }
}

/// Steady uniform flow (h0, u0) of Froude number `froude` at `slope_deg` (flow rule 2.9).
pub fn uniform_flow(slope_deg: f64, froude: f64) -> (f64, f64) {
    let m = Material::MASONRY_SAND;
    let z = slope_deg.to_radians();
    let h0 = m.flow_rule_thickness(z, froude);
    (h0, froude * (9.81 * h0 * z.cos()).sqrt())
}

/// One obstacle of each shape (rectangle, circle, polygon) in the first 0.15 m.
pub fn obstacles() -> Vec<Obstacle> {
    vec![
        Obstacle::Rectangle {
            front_x_m: 0.05,
            center_y_m: 0.0,
            length_m: 0.03,
            width_m: 0.04,
        },
        Obstacle::Circle {
            center_x_m: 0.14,
            center_y_m: 0.02,
            radius_m: 0.012,
        },
        Obstacle::Polygon {
            vertices_m: vec![[0.09, -0.03], [0.11, -0.015], [0.11, -0.045]],
        },
    ]
}
