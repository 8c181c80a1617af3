//! Parsing and semantic validation of scenarios. Every problem names the JSON pointer of
//! the offending field and the reason, so the API can answer 422 with a complete list.

use serde::Serialize;

use super::Scenario;

/// One invalid field: RFC 6901 JSON pointer (e.g. `/domain/cells_x`) and a reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldError {
    pub pointer: String,
    pub reason: String,
}

/// All problems found in one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[error("invalid scenario: {} problem(s)", .0.len())]
pub struct ValidationErrors(pub Vec<FieldError>);

/// Parses a scenario from JSON (absent fields take their defaults) and validates it.
pub fn parse_scenario(json: &serde_json::Value) -> Result<Scenario, ValidationErrors> {
    let scenario: Scenario = serde_json::from_value(json.clone()).map_err(|e| {
        ValidationErrors(vec![FieldError {
            pointer: String::new(),
            reason: e.to_string(),
        }])
    })?;
    scenario.validate()?;
    Ok(scenario)
}

impl Scenario {
    /// Checks every field; returns all problems at once.
    pub fn validate(&self) -> Result<(), ValidationErrors> {
        let mut errors = Vec::new();
        let m = self.material.material();
        if !m.slope_in_range(self.zeta()) {
            errors.push(FieldError {
                pointer: "/slope_deg".into(),
                reason: format!(
                    "must lie strictly between zeta1 = {}° and zeta2 = {}° of the material (nu of eq. 2.11 is undefined outside)",
                    m.zeta1_deg, m.zeta2_deg
                ),
            });
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(ValidationErrors(errors))
        }
    }
}
