//! What a study report is built from ([`ReportInput`]: the question, the members, the
//! provenance) and how its values are written (escaped, four significant digits, members by
//! study and values): shared by the report's page ([`super::report_html`]) and its member,
//! theory and provenance sections ([`super::report_members`]).

use serde_json::Value;
use sha2::{Digest, Sha256};

use super::plots;
use super::search::Search;
use crate::encodings::Quantity;
use crate::encodings::csv::Table;

/// One member as the report shows it.
pub struct ReportMember {
    pub index: usize,
    pub job_id: String,
    pub status: String,
    /// pointer → value.
    pub values: Value,
    /// The stored result (successful members).
    pub result: Option<Value>,
    /// The canonical scenario JSON, as stored with the job.
    pub scenario_json: Option<String>,
}

/// What the report is built from.
pub struct ReportInput {
    pub name: String,
    /// The study body as submitted.
    pub spec: Value,
    pub parameters: Vec<String>,
    pub search: Option<Search>,
    pub table: Table,
    pub members: Vec<ReportMember>,
    /// (title, PNG bytes, or why the plot was not drawn).
    pub plots: Vec<(String, Result<Vec<u8>, String>)>,
    /// The table's downloads: (format, link), e.g. ("XLSX", "results.xlsx").
    pub downloads: Vec<(String, String)>,
    pub provenance: Provenance,
}

/// How the report can be reproduced.
pub struct Provenance {
    pub version: String,
    pub git_revision: String,
    pub cpu_level: String,
    /// (setting, value), e.g. solver threads per job.
    pub settings: Vec<(String, String)>,
    pub generated: String,
}

/// The git revision the binary was built from (`unknown` outside a git checkout).
pub const GIT_REVISION: &str = env!("CHUTEFLOW_GIT_REVISION");

/// The SHA-256 of a canonical scenario JSON, hex.
pub fn scenario_hash(json: &str) -> String {
    Sha256::digest(json.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

pub(super) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A number to four significant digits (no float noise such as 0.09000000000000001).
pub fn number(x: f64) -> String {
    crate::encodings::significant(x)
}

pub(super) fn value_text(v: &Value) -> String {
    match v {
        Value::Number(n) => n.as_f64().map_or(n.to_string(), number),
        Value::Null => "—".into(),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The units of a parameter (° for angles, – for pure numbers), from the table of
/// quantities.
pub(super) fn pointer_unit(pointer: &str) -> &'static str {
    match Quantity::of_column(pointer).units {
        "" => "–",
        units => units,
    }
}

/// A member's title: the study's name, the member's index and varied values.
pub(super) fn member_title(r: &ReportInput, m: &ReportMember) -> String {
    let own = m
        .scenario_json
        .as_deref()
        .and_then(|s| serde_json::from_str::<Value>(s).ok())
        .and_then(|s| s["name"].as_str().map(String::from))
        .unwrap_or_default();
    plots::member_label(&r.name, m.index, &r.parameters, &m.values, &own)
}
