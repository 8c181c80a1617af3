use serde_json::json;

use super::*;
use crate::scenario::InflowSpec;
use crate::solver::material::Material;

fn errors(json: serde_json::Value) -> Vec<FieldError> {
    match parse_scenario(&json) {
        Ok(_) => panic!("expected errors for {json}"),
        Err(ValidationErrors(e)) => e,
    }
}

fn pointers(json: serde_json::Value) -> Vec<String> {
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
            "/obstacles/9",
            "/obstacles/10/center_x_m",
            "/obstacles/12/vertices_m",
            "/obstacles/13/length_m",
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

/// Masonry sand as a custom material, as JSON.
fn custom_sand() -> serde_json::Value {
    serde_json::to_value(Material::MASONRY_SAND).unwrap()
}

#[test]
fn every_material_field_outside_its_bound_is_rejected_with_its_pointer() {
    for b in &MATERIAL_BOUNDS {
        let below = if b.exclusive_min {
            vec![b.min, b.min - 1.0]
        } else {
            vec![b.min.next_down(), b.min - 0.5 * b.min.abs().max(1.0)]
        };
        let above = if b.exclusive_max {
            vec![b.max, b.max + 1.0]
        } else {
            vec![b.max.next_up(), 10.0 * b.max]
        };
        for x in below.into_iter().chain(above) {
            let mut m = custom_sand();
            m[b.field] = json!(x);
            let e = errors(json!({ "material": m }));
            let pointer = format!("/material/{}", b.field);
            assert_eq!(e.len(), 1, "{} = {x}: {e:#?}", b.field);
            assert_eq!(e[0].pointer, pointer, "{} = {x}", b.field);
            assert!(
                e[0].reason.starts_with("must be") && e[0].reason.contains("got"),
                "{}",
                e[0].reason
            );
        }
        // The ends themselves, where included, are accepted (the material is; the default
        // precursor may then be too thick for the inflow). Angles move the window: see
        // tests/material_bounds.rs.
        for (x, excluded) in [(b.min, b.exclusive_min), (b.max, b.exclusive_max)] {
            if !excluded && !b.field.starts_with("zeta") {
                let mut m = custom_sand();
                m[b.field] = json!(x);
                if let Err(ValidationErrors(e)) = parse_scenario(&json!({ "material": m })) {
                    assert!(
                        e.iter().all(|e| !e.pointer.starts_with("/material")),
                        "{} = {x}: {e:#?}",
                        b.field
                    );
                }
            }
        }
    }
}

#[test]
fn extreme_materials_of_the_bug_report_are_rejected() {
    let cases = [
        ("beta", json!(5e-324), "[1e-3, 10]"),
        ("friction_length_m", json!(1e-300), "[1e-6 m, 1e-2 m]"),
        ("kappa", json!(1e300), "[0.1, 10]"),
        ("beta_star", json!(1e-9), "[1e-3, 10]"),
        ("grain_diameter_m", json!(3.0), "[1e-6 m, 1e-2 m]"),
        ("gamma", json!(1e6), "[0, 10]"),
    ];
    for (field, value, range) in cases {
        let mut m = custom_sand();
        m[field] = value.clone();
        let e = errors(json!({ "material": m }));
        let ptrs: Vec<&str> = e.iter().map(|e| e.pointer.as_str()).collect();
        assert_eq!(ptrs, [format!("/material/{field}")], "{field} = {value}");
        assert!(e[0].reason.contains(range), "{}", e[0].reason);
    }
    // All at once: each field named once, in field order.
    let mut m = custom_sand();
    m["beta"] = json!(5e-324);
    m["friction_length_m"] = json!(1e-300);
    m["kappa"] = json!(1e300);
    assert_eq!(
        pointers(json!({ "material": m })),
        [
            "/material/beta",
            "/material/friction_length_m",
            "/material/kappa"
        ]
    );
}

#[test]
fn zeta2_must_exceed_zeta1_by_the_minimum_gap() {
    let mut m = custom_sand();
    m["zeta2_deg"] = json!(28.95 + 1e-12);
    let e = errors(json!({ "material": m.clone() }));
    assert_eq!(e.len(), 1, "{e:#?}");
    assert_eq!(e[0].pointer, "/material/zeta2_deg");
    assert!(e[0].reason.contains("0.5°"), "{}", e[0].reason);
    // ζ2 − ζ1 = 0.5° exactly is accepted, with ζ3 and the slope inside the window.
    m["zeta1_deg"] = json!(30.0);
    m["zeta2_deg"] = json!(30.5);
    m["zeta3_deg"] = json!(30.25);
    let s = parse_scenario(&json!({ "material": m.clone(), "slope_deg": 30.3 })).unwrap();
    assert!(s.material.material().h_stop(s.zeta()) > 0.0);
    // ζ3 outside the window is reported on ζ3 only once the window is valid.
    m["zeta3_deg"] = json!(31.0);
    assert_eq!(
        pointers(json!({ "material": m, "slope_deg": 30.3 })),
        ["/material/zeta3_deg"]
    );
}

#[test]
fn derived_quantities_must_be_finite_and_positive() {
    // A few ulps below ζ2 in degrees, tan ζ can round to μ2: then h_stop = 0 and ν = 0
    // although the slope lies inside (ζ1, ζ2). Find such a ζ2 and slope.
    let mut m = Material::MASONRY_SAND;
    m.zeta3_deg = 29.5;
    let (zeta2, slope) = (1..1000)
        .map(|k| 30.0 + 0.001 * k as f64)
        .flat_map(|z2| {
            let below = std::iter::successors(Some(z2), |s: &f64| Some(s.next_down()));
            below.skip(1).take(4).map(move |s| (z2, s))
        })
        .find(|&(z2, s)| {
            let m = Material { zeta2_deg: z2, ..m };
            m.slope_in_range(s.to_radians()) && m.h_stop(s.to_radians()) <= 0.0
        })
        .expect("some slope rounds so");
    m.zeta2_deg = zeta2;
    let e = errors(json!({ "material": m, "slope_deg": slope }));
    assert!(e.iter().all(|e| e.pointer == "/slope_deg"), "{e:#?}");
    let reasons: Vec<&str> = e.iter().map(|e| e.reason.as_str()).collect();
    assert!(
        reasons.iter().any(|r| r.contains("h_stop")) && reasons.iter().any(|r| r.contains("nu =")),
        "{reasons:?}"
    );
    // A Froude number so small that h0 = Fr h_stop/β underflows to 0 (Γ = 0).
    let e = errors(json!({
        "material": {"preset": "glass_beads"},
        "slope_deg": 30,
        "inflow": {"froude": 5e-324}
    }));
    assert_eq!(e.len(), 1, "{e:#?}");
    assert_eq!(e[0].pointer, "/inflow/froude");
    assert!(e[0].reason.contains("h0"), "{}", e[0].reason);
}
