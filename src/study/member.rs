//! A member of a study: a scenario and the values of the varied parameters that made it from
//! the study's base. Grids and zips ([`super::expand`]) and searches ([`super::search`])
//! make them.

use serde_json::Value;

use crate::scenario::Scenario;

/// One member of a study: its scenario and the varied values (pointer, value), in the
/// order of the study's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    pub scenario: Scenario,
    pub values: Vec<(String, Value)>,
}
