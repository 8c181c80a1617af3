//! Structural parsing of the scenario JSON with a pointer for every problem.
//!
//! serde stops at the first error and says little about untagged enums, so the document is
//! walked section by section: plain structs (`domain`, `schedule`, `numerics`) are checked
//! one field at a time by overlaying that field on the section's defaults and deserialising
//! with `serde_path_to_error`; `material`, `inflow`, `initial` and each obstacle are
//! inspected key by key.

use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};

mod obstacle;

use obstacle::obstacle;

use crate::solver::geometry::Obstacle;

use super::{FieldError, escape_token};
use crate::scenario::{
    DomainSpec, InflowSpec, InitialSpec, MaterialPreset, MaterialSpec, NumericsSpec, Scenario,
    ScheduleSpec,
};
use crate::solver::material::Material;

/// The result of the structural pass: the scenario (defaults where a section failed), the
/// errors, the sections that failed, and the obstacles that parsed with their indices.
pub(super) struct Parsed {
    pub scenario: Scenario,
    pub errors: Vec<FieldError>,
    pub broken: Vec<String>,
    pub obstacles: Vec<(usize, Obstacle)>,
}

const TOP_LEVEL: [&str; 10] = [
    "name",
    "slope_deg",
    "material",
    "inflow",
    "domain",
    "obstacles",
    "schedule",
    "initial",
    "numerics",
    "georeference",
];
const PRESETS: [(&str, MaterialPreset); 2] = [
    ("masonry_sand", MaterialPreset::MasonrySand),
    ("glass_beads", MaterialPreset::GlassBeads),
];
const INITIAL_TYPES: [&str; 2] = ["precursor", "uniform_flow"];

fn err(pointer: impl Into<String>, reason: impl Into<String>) -> FieldError {
    FieldError::new(pointer, reason)
}

fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("\"{n}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Deserialises `value` as T; an error names `pointer` plus the path inside `value`.
fn de<T: DeserializeOwned>(value: &Value, pointer: &str) -> Result<T, FieldError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let mut p = pointer.to_string();
        for seg in e.path().iter() {
            match seg {
                serde_path_to_error::Segment::Seq { index } => p.push_str(&format!("/{index}")),
                serde_path_to_error::Segment::Map { key } => {
                    p.push('/');
                    p.push_str(&escape_token(key));
                }
                _ => {}
            }
        }
        let reason = e.into_inner().to_string();
        let reason = reason
            .replace("expected usize", "expected a non-negative integer")
            .replace("expected f64", "expected a number");
        err(p, reason)
    })
}

fn object<'a>(
    value: &'a Value,
    pointer: &str,
    what: &str,
    errors: &mut Vec<FieldError>,
) -> Option<&'a Map<String, Value>> {
    let o = value.as_object();
    if o.is_none() {
        errors.push(err(pointer, format!("must be a JSON object: {what}")));
    }
    o
}

pub(super) fn parse(json: &Value) -> Parsed {
    let mut s = Scenario::default();
    let mut errors = Vec::new();
    let mut broken = Vec::new();
    let mut obstacles: Vec<(usize, Obstacle)> = s.obstacles.iter().cloned().enumerate().collect();
    let Some(top) = object(json, "", "the scenario", &mut errors) else {
        return Parsed {
            scenario: s,
            errors,
            broken: TOP_LEVEL.map(String::from).to_vec(),
            obstacles: vec![],
        };
    };
    for (key, value) in top {
        let ptr = format!("/{}", escape_token(key));
        let before = errors.len();
        match key.as_str() {
            "name" => de(value, &ptr)
                .map(|v| s.name = v)
                .unwrap_or_else(|e| errors.push(e)),
            "slope_deg" => de(value, &ptr)
                .map(|v| s.slope_deg = v)
                .unwrap_or_else(|e| errors.push(e)),
            "material" => {
                if let Some(m) = material(value, &mut errors) {
                    s.material = m;
                }
            }
            "inflow" => {
                if let Some(i) = inflow(value, &mut errors) {
                    s.inflow = i;
                }
            }
            "domain" => {
                if let Some(d) = overlay::<DomainSpec>(value, &ptr, &[], &mut errors) {
                    s.domain = d;
                }
            }
            "schedule" => {
                if let Some(d) = overlay::<ScheduleSpec>(value, &ptr, &[], &mut errors) {
                    s.schedule = d;
                }
            }
            "numerics" => {
                // `refinement` is left out of the defaults' JSON when it is "none".
                if let Some(d) = overlay::<NumericsSpec>(value, &ptr, &["refinement"], &mut errors)
                {
                    s.numerics = d;
                }
            }
            "initial" => {
                if let Some(i) = initial(value, &mut errors) {
                    s.initial = i;
                }
            }
            "georeference" => match value {
                Value::Null => s.georeference = None,
                Value::Object(_) => de(value, &ptr)
                    .map(|g| s.georeference = Some(g))
                    .unwrap_or_else(|e| errors.push(e)),
                _ => errors.push(err(
                    &ptr,
                    "must be a JSON object {\"epsg\", \"origin\", \"azimuth_deg\"} or null",
                )),
            },
            "obstacles" => match value.as_array() {
                Some(list) => {
                    obstacles = list
                        .iter()
                        .enumerate()
                        .filter_map(|(i, o)| obstacle(o, i, &mut errors).map(|o| (i, o)))
                        .collect();
                    s.obstacles = obstacles.iter().map(|(_, o)| o.clone()).collect();
                    // Individual failures are not "broken": the others are still checked.
                    continue;
                }
                None => errors.push(err(&ptr, "must be an array of obstacles")),
            },
            _ => errors.push(err(
                &ptr,
                format!("unknown field; expected one of {}", quoted(&TOP_LEVEL)),
            )),
        }
        if errors.len() > before {
            broken.push(key.clone());
        }
    }
    if broken.iter().any(|b| b == "obstacles") {
        obstacles.clear();
    }
    Parsed {
        scenario: s,
        errors,
        broken,
        obstacles,
    }
}

/// A plain struct section: every field checked on its own over the section's defaults;
/// `skipped` names the fields its defaults' JSON leaves out (skipped when at their default).
fn overlay<T: Serialize + DeserializeOwned + Default>(
    value: &Value,
    ptr: &str,
    skipped: &[&str],
    errors: &mut Vec<FieldError>,
) -> Option<T> {
    let obj = object(value, ptr, "see the documented fields", errors)?;
    let Value::Object(base) = serde_json::to_value(T::default()).expect("defaults serialise")
    else {
        unreachable!("a struct serialises to an object")
    };
    let mut names: Vec<&str> = base.keys().map(String::as_str).collect();
    names.extend(skipped.iter().filter(|s| !base.contains_key(**s)));
    let before = errors.len();
    for (k, v) in obj {
        let field_ptr = format!("{ptr}/{}", escape_token(k));
        if !names.contains(&k.as_str()) {
            errors.push(err(
                field_ptr,
                format!("unknown field; expected one of {}", quoted(&names)),
            ));
            continue;
        }
        let mut trial = base.clone();
        trial.insert(k.clone(), v.clone());
        if let Err(mut e) = de::<T>(&Value::Object(trial), ptr) {
            if e.pointer == ptr {
                e.pointer = field_ptr;
            }
            errors.push(e);
        }
    }
    if errors.len() > before {
        return None;
    }
    let mut merged = base.clone();
    merged.extend(obj.iter().map(|(k, v)| (k.clone(), v.clone())));
    de::<T>(&Value::Object(merged), ptr)
        .map_err(|e| errors.push(e))
        .ok()
}

/// Custom-material fields that may be left out (they have defaults in [`Material`]).
const OPTIONAL_MATERIAL_FIELDS: [&str; 1] = ["bulk_density_kg_m3"];

fn material(value: &Value, errors: &mut Vec<FieldError>) -> Option<MaterialSpec> {
    let preset_names: Vec<&str> = PRESETS.iter().map(|p| p.0).collect();
    let what = format!(
        "{{\"preset\": one of {}}} or a full set of custom parameters",
        quoted(&preset_names)
    );
    let obj = object(value, "/material", &what, errors)?;
    let before = errors.len();
    if let Some(p) = obj.get("preset") {
        for k in obj.keys().filter(|k| *k != "preset") {
            errors.push(err(
                format!("/material/{}", escape_token(k)),
                "cannot be combined with \"preset\": give either a preset or a full custom parameter set",
            ));
        }
        let preset = match p.as_str() {
            Some(name) => PRESETS
                .iter()
                .find(|(n, _)| *n == name)
                .map(|p| p.1)
                .or_else(|| {
                    errors.push(err(
                        "/material/preset",
                        format!(
                            "unknown preset \"{name}\"; expected one of {}",
                            quoted(&preset_names)
                        ),
                    ));
                    None
                }),
            None => {
                errors.push(err(
                    "/material/preset",
                    format!("must be a string, one of {}", quoted(&preset_names)),
                ));
                None
            }
        };
        return preset
            .filter(|_| errors.len() == before)
            .map(|preset| MaterialSpec::Preset { preset });
    }
    let Value::Object(base) =
        serde_json::to_value(Material::MASONRY_SAND).expect("material serialises")
    else {
        unreachable!("a struct serialises to an object")
    };
    let names: Vec<&str> = base.keys().map(String::as_str).collect();
    for k in obj.keys().filter(|k| !base.contains_key(*k)) {
        errors.push(err(
            format!("/material/{}", escape_token(k)),
            format!(
                "unknown field; a material is {{\"preset\": …}} or the custom parameters {}",
                quoted(&names)
            ),
        ));
    }
    for name in &names {
        let ptr = format!("/material/{name}");
        match obj.get(*name) {
            None if OPTIONAL_MATERIAL_FIELDS.contains(name) => {}
            None => errors.push(err(ptr, format!("missing custom material parameter (a custom material needs all of {}; or use {{\"preset\": …}})", quoted(&names)))),
            Some(v) => {
                if let Err(e) = de::<f64>(v, &ptr) {
                    errors.push(e);
                }
            }
        }
    }
    if errors.len() > before {
        return None;
    }
    de::<Material>(value, "/material")
        .map(MaterialSpec::Custom)
        .map_err(|e| errors.push(e))
        .ok()
}

fn inflow(value: &Value, errors: &mut Vec<FieldError>) -> Option<InflowSpec> {
    let what = "{\"froude\": Fr} or {\"thickness_m\": h0}";
    let obj = object(value, "/inflow", what, errors)?;
    let before = errors.len();
    for k in obj.keys().filter(|k| *k != "froude" && *k != "thickness_m") {
        errors.push(err(
            format!("/inflow/{}", escape_token(k)),
            "unknown field; expected \"froude\" or \"thickness_m\"",
        ));
    }
    let number = |k: &str, errors: &mut Vec<FieldError>| {
        obj.get(k).and_then(|v| {
            de::<f64>(v, &format!("/inflow/{k}"))
                .map_err(|e| errors.push(e))
                .ok()
        })
    };
    let spec = match (obj.contains_key("froude"), obj.contains_key("thickness_m")) {
        (true, true) => {
            errors.push(err(
                "/inflow",
                "give either froude or thickness_m, not both",
            ));
            None
        }
        (false, false) => {
            errors.push(err("/inflow", format!("must give the inflow as {what}")));
            None
        }
        (true, false) => number("froude", errors).map(|froude| InflowSpec::Froude { froude }),
        (false, true) => {
            number("thickness_m", errors).map(|thickness_m| InflowSpec::Thickness { thickness_m })
        }
    };
    spec.filter(|_| errors.len() == before)
}

fn initial(value: &Value, errors: &mut Vec<FieldError>) -> Option<InitialSpec> {
    let obj = object(
        value,
        "/initial",
        &format!("{{\"type\": one of {}}}", quoted(&INITIAL_TYPES)),
        errors,
    )?;
    let before = errors.len();
    for k in obj.keys().filter(|k| *k != "type") {
        errors.push(err(
            format!("/initial/{}", escape_token(k)),
            "unknown field; expected only \"type\"",
        ));
    }
    let spec = match obj.get("type").map(|t| t.as_str()) {
        Some(Some("precursor")) => Some(InitialSpec::Precursor),
        Some(Some("uniform_flow")) => Some(InitialSpec::UniformFlow),
        Some(Some(other)) => {
            errors.push(err(
                "/initial/type",
                format!(
                    "unknown initial state \"{other}\"; expected one of {}",
                    quoted(&INITIAL_TYPES)
                ),
            ));
            None
        }
        Some(None) => {
            errors.push(err(
                "/initial/type",
                format!("must be a string, one of {}", quoted(&INITIAL_TYPES)),
            ));
            None
        }
        None => {
            errors.push(err(
                "/initial/type",
                format!("missing; expected one of {}", quoted(&INITIAL_TYPES)),
            ));
            None
        }
    };
    spec.filter(|_| errors.len() == before)
}
