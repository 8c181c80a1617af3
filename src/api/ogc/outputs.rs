//! The process's outputs: the one list the process description, the execute request's
//! `outputs` and the results all read, with the media types each is offered in and the URL
//! that serves each by reference.

use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use crate::api::negotiate::{FIELD_TYPES, JSON, field_format};

/// An output of the `obstacle-flow` process.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Output {
    /// The result groups (inflow, steady, deposit, theory, mass_balance, loads, run, storage,
    /// and convergence with `numerics.convergence_levels` > 1, per obstacle its loads too).
    Result,
    /// The final deposit thickness h.
    Deposit,
    /// The index of the stored snapshots, with links to their fields.
    Snapshots,
}

impl Output {
    /// Every output, in the order the description lists them and results present them.
    pub const ALL: [Output; 3] = [Output::Result, Output::Deposit, Output::Snapshots];

    pub fn id(self) -> &'static str {
        match self {
            Output::Result => "result",
            Output::Deposit => "deposit",
            Output::Snapshots => "snapshots",
        }
    }

    pub fn parse(id: &str) -> Option<Output> {
        Output::ALL.into_iter().find(|o| o.id() == id)
    }

    /// The media types the output is offered in, the default first.
    pub fn media_types(self) -> &'static [&'static str] {
        match self {
            Output::Deposit => &FIELD_TYPES,
            Output::Result | Output::Snapshots => &[JSON],
        }
    }

    /// The offered media type named `media`, or the default one.
    pub fn media(self, media: &str) -> &'static str {
        let offered = self.media_types();
        offered.iter().find(|m| **m == media).unwrap_or(&offered[0])
    }

    pub fn title(self) -> &'static str {
        match self {
            Output::Result => {
                "result groups: inflow, steady, deposit, theory, mass_balance, loads, run, storage \
                 (and convergence with numerics.convergence_levels > 1), with links to every field \
                 download"
            }
            Output::Deposit => "final deposit thickness h (m), float32 [cells_y, cells_x]",
            Output::Snapshots => "stored snapshots, with links to their fields h, u, v, static",
        }
    }

    /// Where the output of job `id` is served in `media` (by reference).
    pub fn href(self, id: &str, media: &str) -> String {
        match self {
            Output::Result => format!("/jobs/{id}/results/result"),
            Output::Deposit => {
                let f = field_format(media).unwrap_or("npy");
                format!("/jobs/{id}/results/deposit?field=h&f={f}")
            }
            Output::Snapshots => format!("/jobs/{id}/snapshots"),
        }
    }

    /// The output's description; `schema` is the JSON schema of a JSON output.
    pub fn description(self, schema: &Value) -> Value {
        let schema = match self {
            Output::Deposit => json!({
                "oneOf": FIELD_TYPES.map(|media| json!({
                    "type": "string", "contentMediaType": media, "contentEncoding": "binary",
                })),
            }),
            Output::Result | Output::Snapshots => {
                let mut schema = schema.clone();
                schema["contentMediaType"] = json!(JSON);
                schema
            }
        };
        json!({ "title": self.title(), "schema": schema })
    }

    /// A link to the output of job `id` in `media`.
    pub fn link(self, id: &str, media: &str) -> Value {
        json!({ "href": self.href(id, media), "type": media, "title": self.id() })
    }
}
