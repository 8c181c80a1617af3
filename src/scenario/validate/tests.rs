use serde_json::json;

use super::*;
use crate::scenario::InflowSpec;

pub(super) fn errors(json: serde_json::Value) -> Vec<FieldError> {
    match parse_scenario(&json) {
        Ok(_) => panic!("expected errors for {json}"),
        Err(ValidationErrors(e)) => e,
    }
}

pub(super) fn pointers(json: serde_json::Value) -> Vec<String> {
    errors(json).into_iter().map(|e| e.pointer).collect()
}

#[test]
fn defaults_are_valid() {
    let s = parse_scenario(&json!({})).unwrap();
    assert_eq!(s, Scenario::default());
    Scenario::default().validate().unwrap();
}

#[test]
fn paper_subcritical_case_is_valid() {
    let s = parse_scenario(&json!({"slope_deg": 32, "inflow": {"froude": 0.77}})).unwrap();
    assert_eq!(s.inflow, InflowSpec::Froude { froude: 0.77 });
    let (h0, _, _) = s.inflow_state();
    assert!((h0 - 4.361e-3).abs() < 2e-6);
    // Also with the thickness given, glass beads, a polygon and a circle.
    parse_scenario(&json!({
        "name": "wedge",
        "slope_deg": 30,
        "material": {"preset": "glass_beads"},
        "inflow": {"thickness_m": 0.004},
        "obstacles": [
            {"type": "polygon", "vertices_m": [[0.5, 0.0], [0.6, 0.05], [0.6, -0.05]]},
            {"type": "circle", "center_x_m": 1.2, "center_y_m": 0.1, "radius_m": 0.02}
        ],
        "schedule": {"drain_start_s": null, "end_time_s": 10, "snapshot_interval_s": 1},
        "initial": {"type": "uniform_flow"},
        "numerics": {"cfl": 0.4, "max_time_step_s": null, "limiter_theta": 2}
    }))
    .unwrap();
}

#[test]
fn type_errors_and_unknown_fields_name_their_pointer() {
    assert_eq!(
        pointers(json!({"domain": {"cells_x": "many"}})),
        ["/domain/cells_x"]
    );
    assert_eq!(
        pointers(json!({"domain": {"cells_x": -3}})),
        ["/domain/cells_x"]
    );
    assert_eq!(
        pointers(json!({"domain": {"cellsx": 10}})),
        ["/domain/cellsx"]
    );
    assert_eq!(pointers(json!({"slope": 32})), ["/slope"]);
    assert_eq!(pointers(json!({"a/b~": 1})), ["/a~1b~0"]);
    assert_eq!(pointers(json!({"name": 5})), ["/name"]);
    assert_eq!(
        pointers(json!({"schedule": {"drain_start_s": "soon"}})),
        ["/schedule/drain_start_s"]
    );
    assert_eq!(pointers(json!({"numerics": 3})), ["/numerics"]);
    assert_eq!(
        pointers(json!({"initial": {"type": "dam_break"}})),
        ["/initial/type"]
    );
    assert_eq!(
        pointers(json!({"obstacles": {"type": "circle"}})),
        ["/obstacles"]
    );
    assert_eq!(pointers(json!([1, 2])), [""]);
    let e = errors(json!({"domain": {"cellsx": 10}}));
    assert!(
        e[0].reason.contains("cells_x"),
        "lists the known fields: {}",
        e[0].reason
    );
}

#[test]
fn material_errors() {
    let e = errors(json!({"material": {"preset": "unobtanium"}}));
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].pointer, "/material/preset");
    assert!(
        e[0].reason.contains("masonry_sand") && e[0].reason.contains("glass_beads"),
        "{}",
        e[0].reason
    );
    assert_eq!(
        pointers(json!({"material": {"preset": "glass_beads", "kappa": 2}})),
        ["/material/kappa"]
    );
    assert_eq!(pointers(json!({"material": "sand"})), ["/material"]);

    let mut custom = serde_json::to_value(crate::solver::material::Material::MASONRY_SAND).unwrap();
    assert!(parse_scenario(&json!({"material": custom.clone()})).is_ok());
    custom.as_object_mut().unwrap().remove("kappa");
    assert_eq!(
        pointers(json!({"material": custom.clone()})),
        ["/material/kappa"]
    );
    custom["kappa"] = json!(1.0);
    custom["beta"] = json!("big");
    assert_eq!(
        pointers(json!({"material": custom.clone()})),
        ["/material/beta"]
    );

    // Semantic: ζ3 outside (ζ1, ζ2), negative friction length; no follow-on slope error.
    custom["beta"] = json!(1.07);
    custom["zeta3_deg"] = json!(50.0);
    custom["friction_length_m"] = json!(-1.0);
    let e = errors(json!({"material": custom.clone()}));
    let ptrs: Vec<&str> = e.iter().map(|e| e.pointer.as_str()).collect();
    assert_eq!(ptrs, ["/material/zeta3_deg", "/material/friction_length_m"]);
    assert!(e[0].reason.contains("between"), "{}", e[0].reason);
    custom["zeta3_deg"] = json!(31.81);
    custom["friction_length_m"] = json!(0.35e-3);
    custom["zeta2_deg"] = json!(95.0);
    assert_eq!(
        pointers(json!({"material": custom})),
        ["/material/zeta2_deg"]
    );
}

#[test]
fn slope_must_lie_inside_the_material_range() {
    for slope in [50.0, 28.0, 28.95] {
        let e = errors(json!({"slope_deg": slope}));
        assert_eq!(e.len(), 1);
        assert_eq!(e[0].pointer, "/slope_deg");
        assert!(
            e[0].reason.contains("28.95") && e[0].reason.contains("44.09"),
            "{}",
            e[0].reason
        );
    }
    let s = Scenario {
        slope_deg: f64::INFINITY,
        ..Scenario::default()
    };
    let e = s.validate().unwrap_err().0;
    assert_eq!(e[0].pointer, "/slope_deg");
    assert!(e[0].reason.contains("finite"));
}

#[test]
fn inflow_errors() {
    let e = errors(json!({"inflow": {"froude": -1}}));
    assert_eq!(e[0].pointer, "/inflow/froude");
    assert!(e[0].reason.contains("> 0"), "{}", e[0].reason);
    assert_eq!(
        pointers(json!({"inflow": {"froude": 11}})),
        ["/inflow/froude"]
    );
    assert_eq!(
        pointers(json!({"inflow": {"froude": 1, "thickness_m": 0.003}})),
        ["/inflow"]
    );
    assert_eq!(pointers(json!({"inflow": {}})), ["/inflow"]);
    assert_eq!(
        pointers(json!({"inflow": {"froude": 1, "speed": 2}})),
        ["/inflow/speed"]
    );
    assert_eq!(
        pointers(json!({"inflow": {"thickness_m": "thick"}})),
        ["/inflow/thickness_m"]
    );
    assert_eq!(
        pointers(json!({"inflow": {"thickness_m": 0}})),
        ["/inflow/thickness_m"]
    );
    // Below Γ h_stop/β = 2.01 · 0.639 mm / 1.07 = 1.2 mm at 35° the flow rule gives Fr ≤ 0.
    let e = errors(json!({"inflow": {"thickness_m": 0.001}}));
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].pointer, "/inflow/thickness_m");
    assert!(e[0].reason.contains("Froude"), "{}", e[0].reason);
    assert!(parse_scenario(&json!({"inflow": {"thickness_m": 0.003}})).is_ok());
}

#[test]
fn domain_errors() {
    let e = errors(json!({"domain": {"cells_x": 2, "length_m": 0, "width_m": -1}}));
    let ptrs: Vec<&str> = e.iter().map(|e| e.pointer.as_str()).collect();
    assert_eq!(
        ptrs,
        ["/domain/length_m", "/domain/width_m", "/domain/cells_x"]
    );
    assert!(e[2].reason.contains(">= 4"));
    // Obstacle checks that need the domain are skipped while it is invalid.
    assert_eq!(
        pointers(json!({"domain": {"cells_x": 20000, "cells_y": 20000}})),
        ["/domain"]
    );
}

#[test]
fn obstacle_errors() {
    let obstacles = json!([
        {"type": "circle", "center_x_m": 0.5, "center_y_m": 0.0, "radius_m": -1},
        {"type": "circle", "center_x_m": 0.5, "center_y_m": 0.0},
        {"type": "triangle"},
        {"center_x_m": 1.0},
        {"type": "rectangle", "front_x_m": 1.99, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08},
        {"type": "rectangle", "front_x_m": 1.0, "center_y_m": 0.29, "length_m": 0.03, "width_m": 0.08},
        {"type": "polygon", "vertices_m": [[0.5, 0.0], [0.6, 0.05], [0.6, -0.05], [0.5, 0.05]]},
        {"type": "polygon", "vertices_m": [[0.5, 0.0], [0.6, 0.05]]},
        {"type": "polygon", "vertices_m": [[0.5, 0.0], [0.6, "x"], [0.6, -0.05]]},
        {"type": "circle", "center_x_m": 1.0, "center_y_m": 0.0, "radius_m": 1e-4},
        {"type": "circle", "center_x_m": 3.0, "center_y_m": 0.0, "radius_m": 0.01},
        {"type": "circle", "center_x_m": 1.0, "center_y_m": 0.0, "radius_m": 0.01, "height_m": 1},
        {"type": "polygon", "vertices_m": [[0.5, 0.0], [0.6, 0.0], [0.7, 0.0]]},
        {"type": "rectangle", "front_x_m": 1.0, "center_y_m": 0.0, "length_m": 0.0, "width_m": 0.08}
    ]);
    let e = errors(json!({ "obstacles": obstacles }));
    let ptrs: Vec<&str> = e.iter().map(|e| e.pointer.as_str()).collect();
    assert_eq!(
        ptrs,
        [
            "/obstacles/1/radius_m",
            "/obstacles/2/type",
            "/obstacles/3/type",
            "/obstacles/8/vertices_m/1/1",
            "/obstacles/11/height_m",
            "/obstacles/0/radius_m",
            "/obstacles/4/front_x_m",
            "/obstacles/5/center_y_m",
            "/obstacles/6/vertices_m",
            "/obstacles/7/vertices_m",
            "/obstacles/10/center_x_m",
            "/obstacles/12/vertices_m",
            "/obstacles/13/length_m",
            "/obstacles/9",
        ],
        "{e:#?}"
    );
    let reason = |p: &str| e.iter().find(|e| e.pointer == p).unwrap().reason.clone();
    assert!(reason("/obstacles/2/type").contains("rectangle"));
    assert!(reason("/obstacles/6/vertices_m").contains("simple"));
    assert!(reason("/obstacles/9").contains("no cell centre"));
    assert!(
        reason("/obstacles/12/vertices_m").contains("intersect")
            || reason("/obstacles/12/vertices_m").contains("zero area")
    );
}

#[test]
fn schedule_and_numerics_errors() {
    let e = errors(json!({
        "schedule": {"end_time_s": 10, "snapshot_interval_s": 0.0001, "drain_start_s": 10, "drain_duration_s": 0},
        "numerics": {"cfl": 0.6, "max_time_step_s": -1, "deposit_max_time_step_s": 0, "precursor_thickness_m": 0.01, "limiter_theta": 3}
    }));
    let ptrs: Vec<&str> = e.iter().map(|e| e.pointer.as_str()).collect();
    assert_eq!(
        ptrs,
        [
            "/schedule/snapshot_interval_s",
            "/schedule/drain_start_s",
            "/schedule/drain_duration_s",
            "/numerics/cfl",
            "/numerics/max_time_step_s",
            "/numerics/deposit_max_time_step_s",
            "/numerics/precursor_thickness_m",
            "/numerics/limiter_theta",
        ]
    );
    assert!(e[3].reason.contains("0.5"));
    assert!(e[6].reason.contains("inflow"));
    assert_eq!(
        pointers(json!({"schedule": {"end_time_s": 2e4}})),
        ["/schedule/end_time_s"]
    );
    assert_eq!(
        pointers(json!({"schedule": {"end_time_s": 0}})),
        ["/schedule/end_time_s"]
    );
    assert_eq!(pointers(json!({"numerics": {"cfl": 0}})), ["/numerics/cfl"]);
    assert!(parse_scenario(&json!({"numerics": {"cfl": 0.5}})).is_ok());
}

#[test]
fn names_are_checked() {
    assert_eq!(pointers(json!({"name": "  "})), ["/name"]);
    assert_eq!(pointers(json!({"name": "x".repeat(201)})), ["/name"]);
    assert!(parse_scenario(&json!({"name": "é".repeat(200)})).is_ok());
}

#[test]
fn all_problems_are_reported_at_once() {
    let e = errors(json!({
        "name": "",
        "slope_deg": 60,
        "inflow": {"froude": 0},
        "domain": {"cells_y": "wide"},
        "obstacles": [{"type": "circle", "center_x_m": 0.5, "center_y_m": 0.0, "radius_m": 0}],
        "numerics": {"limiter_theta": 0.5},
        "colour": "red"
    }));
    let ptrs: Vec<&str> = e.iter().map(|e| e.pointer.as_str()).collect();
    for p in [
        "/name",
        "/slope_deg",
        "/inflow/froude",
        "/domain/cells_y",
        "/obstacles/0/radius_m",
        "/numerics/limiter_theta",
        "/colour",
    ] {
        assert!(ptrs.contains(&p), "{p} missing from {ptrs:?}");
    }
    // The obstacle placement depends on the broken domain and is not reported twice.
    assert_eq!(ptrs.len(), 7, "{e:#?}");
}

#[test]
fn validate_rejects_non_finite_values() {
    let mut s = Scenario::default();
    s.domain.length_m = f64::NAN;
    s.schedule.drain_duration_s = f64::INFINITY;
    s.obstacles = vec![crate::solver::geometry::Obstacle::Polygon {
        vertices_m: vec![[0.5, 0.0], [f64::NAN, 0.05], [0.6, -0.05]],
    }];
    let e = s.validate().unwrap_err().0;
    let ptrs: Vec<&str> = e.iter().map(|e| e.pointer.as_str()).collect();
    assert_eq!(
        ptrs,
        [
            "/domain/length_m",
            "/obstacles/0/vertices_m/1",
            "/schedule/drain_duration_s"
        ]
    );
    // JSON itself cannot carry NaN or overflowing numbers: serde_json refuses them.
    assert!(serde_json::from_str::<serde_json::Value>(r#"{"slope_deg": 1e999}"#).is_err());
}
