//! Custom materials: every bound of `MATERIAL_BOUNDS`, the ζ gap and the derived quantities.

use serde_json::json;

use super::tests::{errors, pointers};
use super::*;
use crate::solver::material::Material;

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
