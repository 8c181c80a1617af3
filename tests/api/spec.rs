//! The router and `openapi.yaml` must not drift apart: same paths and methods, declared
//! path parameters, problem+json error responses, and a Scenario schema that lists exactly
//! the scenario's fields with the same defaults, and custom-material bounds that are the
//! validation's.

use std::collections::BTreeSet;

use chuteflow::api::OPENAPI_YAML;
use chuteflow::api::route_table;
use chuteflow::scenario::validate::{EPSG_RANGE, MATERIAL_BOUNDS, MIN_ZETA_GAP_DEG};
use chuteflow::scenario::{Georeference, Scenario};
use chuteflow::solver::material::Material;
use serde_json::{Value, json};

const METHODS: [&str; 8] = [
    "get", "put", "post", "delete", "patch", "head", "options", "trace",
];

fn spec() -> Value {
    serde_yaml_ng::from_str(OPENAPI_YAML).expect("openapi.yaml parses")
}

fn operations(doc: &Value) -> Vec<(String, String, Value)> {
    let paths = doc["paths"].as_object().expect("paths");
    paths
        .iter()
        .flat_map(|(path, item)| {
            METHODS.iter().filter_map(move |m| {
                item.get(*m)
                    .map(|op| (m.to_uppercase(), path.clone(), op.clone()))
            })
        })
        .collect()
}

#[test]
fn router_routes_and_openapi_operations_agree() {
    let doc = spec();
    assert!(
        doc["openapi"].as_str().unwrap().starts_with("3.0"),
        "OpenAPI 3.0.x"
    );
    let in_spec: BTreeSet<(String, String)> = operations(&doc)
        .into_iter()
        .map(|(m, p, _)| (m, p))
        .collect();
    let in_router: BTreeSet<(String, String)> = route_table()
        .into_iter()
        .map(|(m, p)| (m, p.to_string()))
        .collect();
    let missing_in_spec: Vec<_> = in_router.difference(&in_spec).collect();
    let missing_in_router: Vec<_> = in_spec.difference(&in_router).collect();
    assert!(
        missing_in_spec.is_empty() && missing_in_router.is_empty(),
        "routes not in openapi.yaml: {missing_in_spec:?}; operations not routed: {missing_in_router:?}"
    );
}

#[test]
fn path_parameters_are_declared_and_errors_are_problems() {
    let doc = spec();
    for (method, path, op) in operations(&doc) {
        let names: Vec<&str> = path
            .split('/')
            .filter_map(|seg| seg.strip_prefix('{')?.strip_suffix('}'))
            .collect();
        let declared: Vec<String> = doc["paths"][&path]["parameters"]
            .as_array()
            .into_iter()
            .flatten()
            .chain(op["parameters"].as_array().into_iter().flatten())
            .map(|p| match p.get("$ref").and_then(Value::as_str) {
                Some(r) => doc
                    .pointer(r.trim_start_matches('#'))
                    .expect("parameter ref")["name"]
                    .as_str()
                    .unwrap()
                    .to_string(),
                None => p["name"].as_str().unwrap().to_string(),
            })
            .collect();
        for name in names {
            assert!(
                declared.iter().any(|d| d == name),
                "{method} {path}: path parameter {name} not declared"
            );
        }
        let responses = op["responses"]
            .as_object()
            .unwrap_or_else(|| panic!("{method} {path}: no responses"));
        assert!(
            responses.contains_key("default"),
            "{method} {path}: no default (problem) response"
        );
        for (code, response) in responses {
            if code.starts_with('4') || code.starts_with('5') || code == "default" {
                let r = response["$ref"]
                    .as_str()
                    .map(|r| doc.pointer(r.trim_start_matches('#')).unwrap())
                    .unwrap_or(response);
                assert!(
                    r["content"].get("application/problem+json").is_some(),
                    "{method} {path} {code}: not problem+json"
                );
            }
        }
    }
}

/// The properties and defaults of a schema in the spec against a serialised default value.
fn assert_schema_matches(doc: &Value, schema: &str, value: &Value, check_defaults: bool) {
    let props = doc["components"]["schemas"][schema]["properties"]
        .as_object()
        .unwrap_or_else(|| panic!("{schema}"));
    let fields = value.as_object().unwrap();
    let spec_keys: BTreeSet<&String> = props.keys().collect();
    let value_keys: BTreeSet<&String> = fields.keys().collect();
    assert_eq!(
        spec_keys, value_keys,
        "{schema}: spec properties vs. struct fields"
    );
    if check_defaults {
        for (k, v) in fields {
            let prop = &props[k];
            let default = match prop.get("$ref").and_then(Value::as_str) {
                Some(r) => doc.pointer(r.trim_start_matches('#')).unwrap()["default"].clone(),
                None => prop["default"].clone(),
            };
            assert_eq!(&default, v, "{schema}.{k}: documented default");
        }
    }
}

#[test]
fn scenario_schema_lists_the_scenario_fields_and_defaults() {
    let doc = spec();
    let mut s = serde_json::to_value(Scenario::default()).unwrap();
    // Absent from a serialised scenario without one; documented as null by default.
    s["georeference"] = Value::Null;
    assert_schema_matches(&doc, "Scenario", &s, true);
    let placed = Georeference {
        epsg: 2056,
        origin: [0.0, 0.0],
        azimuth_deg: 0.0,
    };
    let placed = serde_json::to_value(placed).unwrap();
    assert_schema_matches(&doc, "Georeference", &placed, false);
    let epsg = &doc["components"]["schemas"]["Georeference"]["properties"]["epsg"];
    assert_eq!(epsg["minimum"], json!(EPSG_RANGE.start()));
    assert_eq!(epsg["maximum"], json!(EPSG_RANGE.end()));
    assert_schema_matches(&doc, "Domain", &s["domain"], true);
    assert_schema_matches(&doc, "Schedule", &s["schedule"], true);
    assert_schema_matches(&doc, "Numerics", &s["numerics"], true);
    assert_schema_matches(
        &doc,
        "CustomMaterial",
        &serde_json::to_value(Material::MASONRY_SAND).unwrap(),
        false,
    );
}

/// `minimum`/`maximum` with OpenAPI 3.0 `exclusiveMinimum`/`exclusiveMaximum: true` of every
/// CustomMaterial field are the bounds the validation enforces.
#[test]
fn custom_material_bounds_match_the_validation() {
    let doc = spec();
    let props = doc["components"]["schemas"]["CustomMaterial"]["properties"]
        .as_object()
        .unwrap();
    assert_eq!(props.len(), MATERIAL_BOUNDS.len());
    for b in &MATERIAL_BOUNDS {
        let p = &props[b.field];
        let num = |k: &str| {
            p[k].as_f64()
                .unwrap_or_else(|| panic!("CustomMaterial.{}: no {k}", b.field))
        };
        let flag = |k: &str| p.get(k).map(|v| v.as_bool().expect("a boolean"));
        assert_eq!(num("minimum"), b.min, "CustomMaterial.{}.minimum", b.field);
        assert_eq!(num("maximum"), b.max, "CustomMaterial.{}.maximum", b.field);
        assert_eq!(
            flag("exclusiveMinimum").unwrap_or(false),
            b.exclusive_min,
            "CustomMaterial.{}.exclusiveMinimum",
            b.field
        );
        assert_eq!(
            flag("exclusiveMaximum").unwrap_or(false),
            b.exclusive_max,
            "CustomMaterial.{}.exclusiveMaximum",
            b.field
        );
    }
    let description = doc["components"]["schemas"]["CustomMaterial"]["description"]
        .as_str()
        .unwrap();
    assert!(
        description.contains(&format!("ζ2 − ζ1 ≥ {MIN_ZETA_GAP_DEG}°")),
        "{description}"
    );
}

/// `?strict=`'s pattern in openapi.yaml names exactly the warning codes the server knows, so
/// a value the document calls valid is never refused as an unknown code.
#[test]
fn the_strict_pattern_lists_every_warning_code() {
    use chuteflow::scenario::warnings::Code;
    let doc = spec();
    let pattern = doc["components"]["parameters"]["strict"]["schema"]["pattern"]
        .as_str()
        .expect("the strict parameter's pattern");
    let listed: std::collections::BTreeSet<&str> = pattern
        .split(['(', ')', '|', ',', '^', '$', '*'])
        .filter(|w| !w.is_empty() && *w != "true" && *w != "false")
        .collect();
    let known: std::collections::BTreeSet<&str> = Code::ALL.iter().map(|c| c.as_str()).collect();
    assert_eq!(listed, known, "{pattern}");
}
