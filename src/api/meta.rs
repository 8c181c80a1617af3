//! Landing page, conformance, the process list and description, the OpenAPI document and
//! the health check.

use axum::Json;
use axum::extract::State;
use axum::http::header;
use axum::response::{IntoResponse, Response};
use serde_json::{Value, json};

use super::error::ApiError;
use super::{AppState, PROCESS_ID};

/// The OpenAPI document served at `/openapi.yaml`.
pub const OPENAPI_YAML: &str = include_str!("../../openapi.yaml");
pub const OPENAPI_MEDIA_TYPE: &str = "application/yaml";

fn link(href: &str, rel: &str, kind: &str, title: &str) -> Value {
    json!({ "href": href, "rel": rel, "type": kind, "title": title })
}

pub async fn landing() -> Json<Value> {
    Json(json!({
        "title": "chuteflow",
        "description": "Granular avalanches flowing around obstacles on rough slopes \
                        (Tregaskis, Johnson, Cui & Gray, J. Fluid Mech. 933, 2022), as OGC API – Processes.",
        "links": [
            link("/", "self", "application/json", "this document"),
            link("/openapi.yaml", "service-desc", OPENAPI_MEDIA_TYPE, "the API definition"),
            link("/conformance", "http://www.opengis.net/def/rel/ogc/1.0/conformance", "application/json", "conformance classes"),
            link("/processes", "http://www.opengis.net/def/rel/ogc/1.0/processes", "application/json", "processes"),
            link("/jobs", "http://www.opengis.net/def/rel/ogc/1.0/job-list", "application/json", "jobs"),
            link("/health", "service", "application/json", "health check"),
        ],
    }))
}

pub async fn conformance() -> Json<Value> {
    let base = "http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf";
    let classes = [
        "core",
        "ogc-process-description",
        "json",
        "job-list",
        "dismiss",
        "oas30",
    ]
    .map(|c| format!("{base}/{c}"));
    Json(json!({ "conformsTo": classes }))
}

pub async fn openapi() -> Response {
    ([(header::CONTENT_TYPE, OPENAPI_MEDIA_TYPE)], OPENAPI_YAML).into_response()
}

pub async fn health(State(state): State<AppState>) -> Result<Json<Value>, ApiError> {
    state.db().check()?;
    let (queued, running) = state.db().job_counts().await?;
    Ok(Json(json!({
        "status": "ok",
        "version": env!("CARGO_PKG_VERSION"),
        "queued_jobs": queued,
        "running_jobs": running,
        "workers": state.config().workers,
        "solver_threads_per_job": state.threads_per_job(),
    })))
}

fn process_summary() -> Value {
    json!({
        "id": PROCESS_ID,
        "title": "Granular flow around obstacles",
        "description": "Depth-averaged granular avalanche on a rough incline flowing past obstacles: \
                        dead zone, vacuum and deposit diagnostics beside the theory of Tregaskis et al. (2022).",
        "version": env!("CARGO_PKG_VERSION"),
        "jobControlOptions": ["async-execute", "dismiss"],
        "outputTransmission": ["value", "reference"],
        "links": [
            link(&format!("/processes/{PROCESS_ID}"), "self", "application/json", "process description"),
            link(&format!("/processes/{PROCESS_ID}/execution"), "http://www.opengis.net/def/rel/ogc/1.0/execute",
                 "application/json", "execute"),
        ],
    })
}

pub async fn processes() -> Json<Value> {
    Json(json!({
        "processes": [process_summary()],
        "links": [link("/processes", "self", "application/json", "processes")],
    }))
}

pub async fn process(State(state): State<AppState>) -> Json<Value> {
    Json(state.process_description().clone())
}

pub async fn not_found() -> ApiError {
    ApiError::NotFound("no such resource".into())
}

/// The process description: its inputs are the properties of the `Scenario` schema of the
/// OpenAPI document (references resolved), so the two cannot disagree.
pub fn process_description() -> anyhow::Result<Value> {
    let doc: Value = serde_yaml_ng::from_str(OPENAPI_YAML)?;
    let schemas = &doc["components"]["schemas"];
    let scenario = resolve(&schemas["Scenario"], &doc, 0)?;
    let properties = scenario["properties"]
        .as_object()
        .ok_or_else(|| anyhow::anyhow!("Scenario has no properties"))?;
    let inputs: serde_json::Map<String, Value> = properties
        .iter()
        .map(|(name, schema)| {
            let description = schema.get("description").cloned().unwrap_or(Value::Null);
            let input = json!({ "title": name, "description": description, "minOccurs": 0, "maxOccurs": 1, "schema": schema });
            (name.clone(), input)
        })
        .collect();
    let field = |title: &str| {
        json!({
            "title": title,
            "schema": { "type": "string", "contentMediaType": "application/x-npy" },
        })
    };
    let mut description = process_summary();
    description["inputs"] = Value::Object(inputs);
    description["outputs"] = json!({
        "result": { "title": "result groups (inflow, steady, deposit, theory, mass_balance, run)",
                    "schema": resolve(&schemas["Result"], &doc, 0)? },
        "deposit": field("final deposit fields h, u, v, static (NPY, raw f32 or PNG)"),
        "snapshots": field("snapshot fields h, u, v, static (NPY, raw f32 or PNG)"),
    });
    Ok(description)
}

/// Inlines `#/...` references.
fn resolve(v: &Value, doc: &Value, depth: usize) -> anyhow::Result<Value> {
    anyhow::ensure!(depth < 32, "schema references nest too deeply");
    Ok(match v {
        Value::Object(map) => {
            if let Some(Value::String(r)) = map.get("$ref") {
                let pointer = r
                    .strip_prefix('#')
                    .ok_or_else(|| anyhow::anyhow!("external $ref {r}"))?;
                let target = doc
                    .pointer(pointer)
                    .ok_or_else(|| anyhow::anyhow!("dangling $ref {r}"))?;
                resolve(target, doc, depth + 1)?
            } else {
                Value::Object(
                    map.iter()
                        .map(|(k, v)| Ok((k.clone(), resolve(v, doc, depth + 1)?)))
                        .collect::<anyhow::Result<_>>()?,
                )
            }
        }
        Value::Array(items) => Value::Array(
            items
                .iter()
                .map(|v| resolve(v, doc, depth + 1))
                .collect::<anyhow::Result<_>>()?,
        ),
        other => other.clone(),
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn process_description_lists_the_scenario_inputs() {
        let d = super::process_description().unwrap();
        for input in [
            "slope_deg",
            "material",
            "inflow",
            "domain",
            "obstacles",
            "schedule",
            "numerics",
        ] {
            assert!(d["inputs"][input]["schema"].is_object(), "{input} missing");
        }
        assert!(!d.to_string().contains("$ref"));
    }
}
