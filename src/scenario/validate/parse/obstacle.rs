//! One obstacle of the scenario JSON: its `type` and the fields of that type.

use serde_json::Value;

use super::{FieldError, de, err, escape_token, object, quoted};
use crate::solver::geometry::Obstacle;

const OBSTACLE_FIELDS: [(&str, &[&str]); 3] = [
    (
        "rectangle",
        &["front_x_m", "center_y_m", "length_m", "width_m"],
    ),
    ("circle", &["center_x_m", "center_y_m", "radius_m"]),
    ("polygon", &["vertices_m"]),
];

pub(super) fn obstacle(value: &Value, i: usize, errors: &mut Vec<FieldError>) -> Option<Obstacle> {
    let base = format!("/obstacles/{i}");
    let types: Vec<&str> = OBSTACLE_FIELDS.iter().map(|t| t.0).collect();
    let obj = object(
        value,
        &base,
        &format!("{{\"type\": one of {}, …}}", quoted(&types)),
        errors,
    )?;
    let before = errors.len();
    let ty = match obj.get("type").map(|t| t.as_str()) {
        Some(Some(t)) => t,
        Some(None) => {
            errors.push(err(
                format!("{base}/type"),
                format!("must be a string, one of {}", quoted(&types)),
            ));
            return None;
        }
        None => {
            errors.push(err(
                format!("{base}/type"),
                format!("missing obstacle type; expected one of {}", quoted(&types)),
            ));
            return None;
        }
    };
    let Some((_, fields)) = OBSTACLE_FIELDS.iter().find(|(t, _)| *t == ty) else {
        errors.push(err(
            format!("{base}/type"),
            format!(
                "unknown obstacle type \"{ty}\"; expected one of {}",
                quoted(&types)
            ),
        ));
        return None;
    };
    for k in obj
        .keys()
        .filter(|k| *k != "type" && !fields.contains(&k.as_str()))
    {
        errors.push(err(
            format!("{base}/{}", escape_token(k)),
            format!("unknown field for a {ty}; expected {}", quoted(fields)),
        ));
    }
    for f in *fields {
        let ptr = format!("{base}/{f}");
        let result = match obj.get(*f) {
            None => Err(err(
                ptr,
                format!("missing; a {ty} needs {}", quoted(fields)),
            )),
            Some(v) if *f == "vertices_m" => de::<Vec<[f64; 2]>>(v, &ptr).map(drop),
            Some(v) => de::<f64>(v, &ptr).map(drop),
        };
        if let Err(e) = result {
            errors.push(e);
        }
    }
    if errors.len() > before {
        return None;
    }
    de::<Obstacle>(value, &base)
        .map_err(|e| errors.push(e))
        .ok()
}
