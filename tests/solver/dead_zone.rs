//! The two dead-zone lengths on a constructed centre line (issue 13): `dead_zone_length_m`
//! runs from the front face to where the speed crosses 1 mm/s (material creeping slower
//! counts as static), `exactly_static_dead_zone_length_m` only over the cells at exactly
//! zero momentum. Fields are written by hand on a real solver's grid and obstacle frame, so
//! the expected lengths are known to the cell.

use chuteflow::scenario::parse_scenario;
use chuteflow::solver::diagnostics::{self, STATIC_SPEED_M_S};
use chuteflow::solver::{Fields, Solver};

/// A 0.6 × 0.2 m chute at 3.33 mm cells with a 3 × 8 cm block at x = 0.3 m; its fields and
/// the diagnostics' context.
fn chute() -> (Fields, diagnostics::Context) {
    let json = serde_json::json!({
        "name": "dead zone lengths",
        "domain": {"length_m": 0.6, "width_m": 0.2, "cells_x": 180, "cells_y": 60},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.3, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08}],
        "schedule": {"end_time_s": 1.0, "drain_start_s": null, "snapshot_interval_s": 1.0}
    });
    let scenario = parse_scenario(&json).unwrap();
    let solver = Solver::<f64>::new(&scenario.solver_config()).unwrap();
    (solver.fields(), solver.diagnostics_context())
}

/// Every row upstream of the block: `exact` cells at rest against the face, then `creeping`
/// cells at `creep_m_s`, then flow at 0.3 m/s; all 10 mm thick (above 2 h_stop).
fn set_centre_line(
    f: &mut Fields,
    front_col: usize,
    exact: usize,
    creeping: usize,
    creep_m_s: f32,
) {
    let nx = f.cells_x;
    for j in 0..f.cells_y {
        for i in 0..front_col {
            let k = j * nx + i;
            let from_face = front_col - i;
            let (u, at_rest) = if from_face <= exact {
                (0.0, true)
            } else if from_face <= exact + creeping {
                (creep_m_s, false)
            } else {
                (0.3, false)
            };
            f.h[k] = 0.01;
            f.u[k] = u;
            f.v[k] = 0.0;
            f.static_mask[k] = if at_rest { 1.0 } else { 0.0 };
        }
    }
}

#[test]
fn the_exactly_static_length_leaves_out_the_creeping_band() {
    let (mut f, ctx) = chute();
    let frame = ctx.frames[0].as_ref().unwrap();
    let (front, dx) = (frame.front_col, ctx.grid.dx);
    for (exact, creeping) in [(12, 5), (12, 0), (0, 4)] {
        set_centre_line(&mut f, front, exact, creeping, 5e-4);
        let d = diagnostics::flow(&f, &ctx);
        let exact_m = d.exactly_static_dead_zone_length_m.unwrap();
        assert!(
            (exact_m - exact as f64 * dx).abs() < 1e-12,
            "{exact} exactly static cells: {exact_m} m"
        );
        // The thresholded tip lies between the last slow cell's centre and the first fast
        // cell's (linear in speed between them): within one cell of the band's edge.
        let length = d.dead_zone_length_m.unwrap();
        let band = (exact + creeping) as f64 * dx;
        assert!(
            length > band - dx && length <= band + 0.5 * dx,
            "{exact} + {creeping} cells: dead zone {length} m, band {band} m"
        );
        // The thresholded length is interpolated between cell centres, the exact one counts
        // whole cells to the face: it can be up to half a cell shorter.
        assert!(
            length >= exact_m - 0.5 * dx,
            "{length} vs exactly static {exact_m}"
        );
        assert_eq!(
            d.obstacles[0].exactly_static_dead_zone_length_m,
            Some(exact_m)
        );
    }
    // Creeping faster than the threshold is flow: only the exactly static part remains.
    set_centre_line(&mut f, front, 12, 5, 2.0 * STATIC_SPEED_M_S as f32);
    let d = diagnostics::flow(&f, &ctx);
    assert!((d.exactly_static_dead_zone_length_m.unwrap() - 12.0 * dx).abs() < 1e-12);
    assert!(
        (d.dead_zone_length_m.unwrap() - 12.0 * dx).abs() < dx,
        "{d:?}"
    );
}
