//! The OGC execute request: `inputs` (the scenario's members, each in-line or as a qualified
//! value `{"value": ..., "mediaType": "application/json"}`), `outputs` (which outputs, in
//! which media type, by value or by reference), `response` (`raw`, the default, or
//! `document`) and `subscriber` (callback URLs). Every problem is reported with its JSON
//! pointer in the request body.

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::api::error::ApiError;
use crate::api::jobs::subscriber::{Subscriber, check_uri};
use crate::api::ogc::outputs::Output;
use crate::config::ServeArgs;
use crate::scenario::plan;
use crate::scenario::{FieldError, Scenario, escape_token};

/// How the results of a job are presented.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ResponseMode {
    /// Each output in its own media type (one body, `multipart/related`, or `Link` headers).
    #[default]
    Raw,
    /// One JSON document mapping each output id to its value or a link.
    Document,
}

/// Whether an output is sent itself or as a link.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Transmission {
    #[default]
    Value,
    Reference,
}

/// One output the request asks for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Requested {
    pub output: Output,
    pub media: String,
    pub transmission: Transmission,
}

/// What the request asks for besides the inputs; stored with the job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Execution {
    pub response: ResponseMode,
    pub outputs: Vec<Requested>,
    pub subscriber: Option<Subscriber>,
}

impl Default for Execution {
    /// The OGC defaults: raw, every output by value in its default media type.
    fn default() -> Execution {
        Execution {
            response: ResponseMode::Raw,
            outputs: Output::ALL.map(default_output).to_vec(),
            subscriber: None,
        }
    }
}

fn default_output(output: Output) -> Requested {
    Requested {
        output,
        media: output.media_types()[0].to_string(),
        transmission: Transmission::Value,
    }
}

/// A checked execute request.
#[derive(Debug, Clone)]
pub struct ExecuteRequest {
    pub scenario: Scenario,
    pub execution: Execution,
}

/// Collects the problems of one request.
#[derive(Default)]
struct Problems(Vec<FieldError>);

impl Problems {
    fn add(&mut self, pointer: impl Into<String>, reason: impl Into<String>) {
        self.0.push(FieldError::new(pointer.into(), reason.into()));
    }
}

/// Parses and checks an execute request against this server's limits and callback
/// allow-list.
pub fn parse(config: &ServeArgs, body: &Value) -> Result<ExecuteRequest, ApiError> {
    let mut problems = Problems::default();
    let Some(object) = body.as_object() else {
        problems.add("", "the body must be an object {\"inputs\": {...}}");
        return Err(ApiError::InvalidRequest(problems.0));
    };
    for key in object.keys() {
        if !["inputs", "outputs", "response", "subscriber"].contains(&key.as_str()) {
            problems.add(format!("/{}", escape_token(key)), "unknown member");
        }
    }
    let execution = Execution {
        response: response_mode(object.get("response"), &mut problems),
        outputs: outputs(object.get("outputs"), &mut problems),
        subscriber: object
            .get("subscriber")
            .and_then(|s| subscriber(s, &config.callback_hosts, &mut problems)),
    };
    let envelope_ok = problems.0.is_empty();
    let scenario = match object.get("inputs") {
        None => {
            problems.add("/inputs", "required: the scenario");
            None
        }
        Some(inputs) => scenario(config, inputs, &mut problems),
    };
    match scenario {
        Some(scenario) if problems.0.is_empty() => Ok(ExecuteRequest {
            scenario,
            execution,
        }),
        _ if envelope_ok => Err(ApiError::InvalidScenario(problems.0)),
        _ => Err(ApiError::InvalidRequest(problems.0)),
    }
}

/// The scenario from `inputs`: qualified values are unwrapped, and problems inside them
/// point at their `value`.
fn scenario(config: &ServeArgs, inputs: &Value, problems: &mut Problems) -> Option<Scenario> {
    let Some(members) = inputs.as_object() else {
        problems.add("/inputs", "must be an object of the process inputs");
        return None;
    };
    let before = problems.0.len();
    let mut inline = Map::new();
    let mut qualified = Vec::new();
    for (name, value) in members {
        let at = format!("/inputs/{}", escape_token(name));
        let fields = value.as_object();
        if fields.is_some_and(|f| f.contains_key("href") && !f.contains_key("value")) {
            problems.add(
                at,
                "inputs by reference are not supported: give the value in-line",
            );
            continue;
        }
        let format_only = |f: &Map<String, Value>| {
            f.contains_key("value")
                && f.keys()
                    .all(|k| ["value", "mediaType", "encoding", "schema"].contains(&k.as_str()))
        };
        match fields.filter(|f| format_only(f)) {
            Some(f) => {
                if f.get("mediaType").is_some_and(|m| m != "application/json") {
                    problems.add(format!("{at}/mediaType"), "inputs are application/json");
                }
                format_extras(f, &at, problems);
                qualified.push(at);
                inline.insert(name.clone(), f["value"].clone());
            }
            None => {
                inline.insert(name.clone(), value.clone());
            }
        }
    }
    if problems.0.len() > before {
        // The inputs left out would be checked as their defaults: report these alone.
        return None;
    }
    let point_into_value = |e: FieldError| {
        let mut e = e.under("/inputs");
        let inside = |q: &String| e.pointer == *q || e.pointer.starts_with(&format!("{q}/"));
        if let Some(q) = qualified.iter().find(|q| inside(q)) {
            e.pointer = format!("{q}/value{}", &e.pointer[q.len()..]);
        }
        e
    };
    match plan::accept(&Value::Object(inline), &config.limits()) {
        Ok(scenario) => Some(scenario),
        Err(errors) => {
            problems.0.extend(errors.into_iter().map(point_into_value));
            None
        }
    }
}

fn response_mode(value: Option<&Value>, problems: &mut Problems) -> ResponseMode {
    match value.map(|v| serde_json::from_value::<ResponseMode>(v.clone())) {
        None => ResponseMode::default(),
        Some(Ok(mode)) => mode,
        Some(Err(_)) => {
            problems.add("/response", "must be \"raw\" or \"document\"");
            ResponseMode::default()
        }
    }
}

/// The requested outputs, in the description's order; all of them when `outputs` is absent.
fn outputs(value: Option<&Value>, problems: &mut Problems) -> Vec<Requested> {
    let Some(value) = value else {
        return Execution::default().outputs;
    };
    let Some(requested) = value.as_object() else {
        problems.add("/outputs", "must be an object of output ids");
        return Vec::new();
    };
    if requested.is_empty() {
        problems.add(
            "/outputs",
            "names no output; leave it out to get every output",
        );
    }
    let ids: Vec<&str> = Output::ALL.iter().map(|o| o.id()).collect();
    for id in requested.keys().filter(|id| Output::parse(id).is_none()) {
        let reason = format!("no such output; this process has {}", ids.join(", "));
        problems.add(format!("/outputs/{}", escape_token(id)), reason);
    }
    Output::ALL
        .into_iter()
        .filter_map(|o| Some(output(o, requested.get(o.id())?, problems)))
        .collect()
}

/// One entry of `outputs`: `{"format": {"mediaType": ...}, "transmissionMode": ...}`.
fn output(output: Output, spec: &Value, problems: &mut Problems) -> Requested {
    let at = format!("/outputs/{}", output.id());
    let mut requested = default_output(output);
    let Some(spec) = spec.as_object() else {
        problems.add(
            at,
            "must be an object {\"format\": ..., \"transmissionMode\": ...}",
        );
        return requested;
    };
    for (key, value) in spec {
        match key.as_str() {
            "transmissionMode" => match serde_json::from_value(value.clone()) {
                Ok(mode) => requested.transmission = mode,
                Err(_) => problems.add(
                    format!("{at}/transmissionMode"),
                    "must be \"value\" or \"reference\"",
                ),
            },
            "format" => match value.as_object() {
                Some(format) => {
                    if let Some(media) = media_type(output, format, &at, problems) {
                        requested.media = media;
                    }
                }
                None => problems.add(
                    format!("{at}/format"),
                    "must be an object {\"mediaType\": ...}",
                ),
            },
            _ => problems.add(format!("{at}/{}", escape_token(key)), "unknown member"),
        }
    }
    requested
}

/// The media type an output's `format` asks for (`encoding` and `schema` are accepted and
/// change nothing: each media type has one encoding here).
fn media_type(
    output: Output,
    format: &Map<String, Value>,
    at: &str,
    problems: &mut Problems,
) -> Option<String> {
    for key in format.keys() {
        if !["mediaType", "encoding", "schema"].contains(&key.as_str()) {
            problems.add(
                format!("{at}/format/{}", escape_token(key)),
                "unknown member",
            );
        }
    }
    format_extras(format, &format!("{at}/format"), problems);
    let media = format.get("mediaType")?;
    match media.as_str().filter(|m| output.media_types().contains(m)) {
        Some(m) => Some(m.to_string()),
        None => {
            let offered = output.media_types().join(", ");
            problems.add(
                format!("{at}/format/mediaType"),
                format!("offered as {offered}"),
            );
            None
        }
    }
}

/// `encoding` (a string) and `schema` (a URL or an object) of an OGC format: accepted, and
/// of no effect here.
fn format_extras(format: &Map<String, Value>, at: &str, problems: &mut Problems) {
    if format.get("encoding").is_some_and(|e| !e.is_string()) {
        problems.add(format!("{at}/encoding"), "must be a string");
    }
    if format
        .get("schema")
        .is_some_and(|s| !(s.is_string() || s.is_object()))
    {
        problems.add(format!("{at}/schema"), "must be a URL or a schema object");
    }
}

/// The subscriber: at least one callback URL, each to an allowed host.
fn subscriber(value: &Value, allowed: &[String], problems: &mut Problems) -> Option<Subscriber> {
    let Some(members) = value.as_object() else {
        problems.add("/subscriber", "must be an object of callback URLs");
        return None;
    };
    if members.is_empty() {
        problems.add("/subscriber", "names no callback URL");
    }
    let mut uris = Vec::new();
    for (key, uri) in members {
        let at = format!("/subscriber/{}", escape_token(key));
        if !Subscriber::MEMBERS.contains(&key.as_str()) {
            problems.add(at, "unknown member");
            continue;
        }
        match uri.as_str().map(|u| check_uri(u, allowed)) {
            Some(Ok(())) => uris.push((key.as_str(), uri.as_str().unwrap_or_default())),
            Some(Err(reason)) => problems.add(at, reason),
            None => problems.add(at, "must be a URL"),
        }
    }
    let uri = |name: &str| {
        uris.iter()
            .find(|(k, _)| *k == name)
            .map(|(_, u)| u.to_string())
    };
    Some(Subscriber {
        success_uri: uri("successUri"),
        in_progress_uri: uri("inProgressUri"),
        failed_uri: uri("failedUri"),
    })
}
