//! The API definition, `openapi.yaml`, served as it is (`/openapi.yaml`), as JSON
//! (`/openapi.json`) and as an HTML overview of its operations (`/openapi.html`), with the
//! media types OGC API – Processes names for them.

use axum::extract::State;
use axum::http::header;
use axum::response::{IntoResponse, Response};
use serde_json::Value;

use crate::api::AppState;

/// The OpenAPI document.
pub const OPENAPI_YAML: &str = include_str!("../../../openapi.yaml");
pub const YAML_TYPE: &str = "application/vnd.oai.openapi;version=3.0";
pub const JSON_TYPE: &str = "application/vnd.oai.openapi+json;version=3.0";
pub const HTML_TYPE: &str = "text/html";

const METHODS: [&str; 5] = ["get", "put", "post", "patch", "delete"];

/// The parsed document and its JSON and HTML forms, made once at start-up.
pub struct Documents {
    pub doc: Value,
    json: String,
    html: String,
}

impl Documents {
    pub fn new() -> anyhow::Result<Documents> {
        let doc: Value = serde_yaml_ng::from_str(OPENAPI_YAML)?;
        Ok(Documents {
            json: serde_json::to_string(&doc)?,
            html: overview(&doc),
            doc,
        })
    }
}

pub async fn yaml() -> Response {
    ([(header::CONTENT_TYPE, YAML_TYPE)], OPENAPI_YAML).into_response()
}

pub async fn json(State(state): State<AppState>) -> Response {
    let body = state.openapi().json.clone();
    ([(header::CONTENT_TYPE, JSON_TYPE)], body).into_response()
}

pub async fn html(State(state): State<AppState>) -> Response {
    let body = state.openapi().html.clone();
    ([(header::CONTENT_TYPE, "text/html; charset=utf-8")], body).into_response()
}

/// A page listing every operation with its summary, and links to the full definition.
fn overview(doc: &Value) -> String {
    let text = |v: &Value| escape(v.as_str().unwrap_or_default());
    let info = &doc["info"];
    let mut rows = String::new();
    for (path, item) in doc["paths"].as_object().into_iter().flatten() {
        for method in METHODS {
            if let Some(op) = item.get(method) {
                rows.push_str(&format!(
                    "<tr><td>{}</td><td><code>{}</code></td><td>{}</td></tr>\n",
                    method.to_uppercase(),
                    escape(path),
                    text(&op["summary"])
                ));
            }
        }
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title} API</title>\
         <style>body{{font-family:sans-serif;max-width:60em;margin:auto}}td{{padding:.2em .6em;vertical-align:top}}\
         p{{white-space:pre-wrap}}</style></head>\n<body><h1>{title} {version}</h1>\n<p>{description}</p>\n\
         <p>The complete definition: <a href=\"/openapi.json\">JSON</a>, <a href=\"/openapi.yaml\">YAML</a>.</p>\n\
         <table><tr><th>method</th><th>path</th><th>what</th></tr>\n{rows}</table></body></html>\n",
        title = text(&info["title"]),
        version = text(&info["version"]),
        description = text(&info["description"]),
    )
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_overview_lists_the_operations() {
        let docs = super::Documents::new().unwrap();
        assert!(docs.html.contains("<code>/jobs/{jobId}/results</code>"));
        assert!(!docs.html.contains("<script"));
        let back: serde_json::Value = serde_json::from_str(&docs.json).unwrap();
        assert_eq!(back, docs.doc);
    }
}
