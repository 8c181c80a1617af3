//! Landing page, conformance, the process list and description, and the health check.

use axum::Json;
use axum::extract::State;
use axum::http::HeaderMap;
use serde::Deserialize;
use serde_json::{Value, json};

use crate::api::error::ApiError;
use crate::api::extract::{KnownProcess, Query};
use crate::api::negotiate;
use crate::api::ogc::openapi::{HTML_TYPE, JSON_TYPE, YAML_TYPE};
use crate::api::ogc::outputs::Output;
use crate::api::{AppState, PROCESS_ID};

fn link(href: &str, rel: &str, kind: &str, title: &str) -> Value {
    json!({ "href": href, "rel": rel, "type": kind, "title": title })
}

/// The landing page. Its links are absolute (clients such as OWSLib fetch the API
/// definition from the `service-desc` href as it is); the rest of the API links relative
/// to the server root.
pub async fn landing(headers: HeaderMap) -> Json<Value> {
    let base = base_url(&headers);
    let link = |path: &str, rel: &str, kind: &str, title: &str| {
        link(&format!("{base}{path}"), rel, kind, title)
    };
    Json(json!({
        "title": "chuteflow",
        "description": "Granular avalanches flowing around obstacles on rough slopes \
                        (Tregaskis, Johnson, Cui & Gray, J. Fluid Mech. 933, 2022), as OGC API – Processes.",
        "links": [
            link("/", "self", "application/json", "this document"),
            link("/openapi.json", "service-desc", JSON_TYPE, "the API definition (JSON)"),
            link("/openapi.yaml", "service-desc", YAML_TYPE, "the API definition (YAML)"),
            link("/openapi.html", "service-doc", HTML_TYPE, "the API's operations"),
            link("/conformance", "http://www.opengis.net/def/rel/ogc/1.0/conformance", "application/json", "conformance classes"),
            link("/processes", "http://www.opengis.net/def/rel/ogc/1.0/processes", "application/json", "processes"),
            link("/jobs", "http://www.opengis.net/def/rel/ogc/1.0/job-list", "application/json", "jobs"),
            link("/health", "service", "application/json", "health check"),
            link("/dashboard", "alternate", "text/html", "web dashboard: jobs, studies, fields and plots"),
        ],
    }))
}

/// `scheme://host` as the client reached the server (`X-Forwarded-Host`/`-Proto` from a
/// proxy first, then `Host`; `http` by default); empty (relative links) without a usable
/// host.
fn base_url(headers: &HeaderMap) -> String {
    let get = |name: &str| {
        let value = headers.get(name)?.to_str().ok()?;
        value.split(',').next().map(str::trim)
    };
    let scheme = match get("x-forwarded-proto") {
        Some(p) if p.eq_ignore_ascii_case("https") => "https",
        _ => "http",
    };
    let host_chars = |h: &str| {
        !h.is_empty()
            && h.chars()
                .all(|c| c.is_ascii_alphanumeric() || ".-:[]".contains(c))
    };
    match get("x-forwarded-host").or_else(|| get("host")) {
        Some(host) if host_chars(host) => format!("{scheme}://{host}"),
        _ => String::new(),
    }
}

pub async fn conformance() -> Json<Value> {
    let base = "http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf";
    let classes = [
        "core",
        "ogc-process-description",
        "json",
        "job-list",
        "dismiss",
        "callback",
        "oas30",
    ]
    .map(|c| format!("{base}/{c}"));
    Json(json!({ "conformsTo": classes }))
}

pub async fn health(State(state): State<AppState>) -> Result<Json<Value>, ApiError> {
    state.db().check()?;
    let (queued, running) = state.db().job_counts().await?;
    let live = state
        .db()
        .live_workers(crate::api::fleet::fresh_s(&state))
        .await?;
    let degraded = crate::api::fleet::health_probe::write_problem(state.db()).await;
    let mut health = json!({
        "status": if degraded.is_some() { "degraded" } else { "ok" },
        "version": env!("CARGO_PKG_VERSION"),
        "backend": state.db().backend(),
        "queued_jobs": queued,
        "running_jobs": running,
        "workers": state.config().workers,
        "live_workers": live.len(),
        "solver_threads_per_job": state.threads_per_job(),
        "cpu_level": state.cpu_level().name(),
    });
    if let Some(reason) = degraded {
        health["reason"] = json!(reason);
    }
    Ok(Json(health))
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

/// `/processes?limit=&f=json`: the one process fits any page.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProcessesQuery {
    limit: Option<u32>,
    f: Option<String>,
}

pub const MAX_PROCESSES_LIMIT: u32 = 10_000;

pub async fn processes(Query(q): Query<ProcessesQuery>) -> Result<Json<Value>, ApiError> {
    if q.limit
        .is_some_and(|l| !(1..=MAX_PROCESSES_LIMIT).contains(&l))
    {
        let message = format!("limit must be between 1 and {MAX_PROCESSES_LIMIT}");
        return Err(ApiError::BadRequest(message));
    }
    negotiate::json_only(q.f.as_deref())?;
    Ok(Json(json!({
        "processes": [process_summary()],
        "links": [link("/processes", "self", "application/json", "processes")],
    })))
}

pub async fn process(State(state): State<AppState>, _process: KnownProcess) -> Json<Value> {
    Json(state.process_description().clone())
}

pub async fn not_found() -> ApiError {
    ApiError::NotFound("no such resource".into())
}

/// The process description: its inputs are the properties of the `Scenario` schema of the
/// OpenAPI document `doc` (references resolved), so the two cannot disagree; so are the
/// schemas of its JSON outputs.
pub fn process_description(doc: &Value) -> anyhow::Result<Value> {
    let schemas = &doc["components"]["schemas"];
    let scenario = resolve(&schemas["Scenario"], doc, 0)?;
    let properties = scenario["properties"]
        .as_object()
        .ok_or_else(|| anyhow::anyhow!("Scenario has no properties"))?;
    let inputs: serde_json::Map<String, Value> = properties
        .iter()
        .map(|(name, schema)| {
            let mut input =
                json!({ "title": name, "minOccurs": 0, "maxOccurs": 1, "schema": schema });
            // OGC's description is a string: left out where the schema has none.
            if let Some(description) = schema.get("description") {
                input["description"] = description.clone();
            }
            (name.clone(), input)
        })
        .collect();
    let mut description = process_summary();
    description["inputs"] = Value::Object(inputs);
    let mut outputs = serde_json::Map::new();
    for output in Output::ALL {
        let schema = match output {
            Output::Result => resolve(&schemas["Result"], doc, 0)?,
            Output::Snapshots => resolve(&schemas["SnapshotList"], doc, 0)?,
            Output::Deposit => Value::Null,
        };
        outputs.insert(output.id().to_string(), output.description(&schema));
    }
    description["outputs"] = Value::Object(outputs);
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
        let doc = serde_yaml_ng::from_str(crate::api::OPENAPI_YAML).unwrap();
        let d = super::process_description(&doc).unwrap();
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
