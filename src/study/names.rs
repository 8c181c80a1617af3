//! What a study member is called wherever it is shown (the job list, the plots, the
//! report): the study's name, its index and its varied values in words with units,
//! `width_slope #4: slope 35°, width 0.08 m`.

use serde_json::Value;

use crate::encodings::Quantity;
use crate::scenario::validate::MAX_NAME_CHARS;

/// The varied values of a member in parameter order: `slope 35°, width 0.08 m`
/// (a value that is not a number as itself: `material masonry_sand`).
pub fn values_text(parameters: &[String], values: &Value) -> String {
    parameters
        .iter()
        .map(|p| {
            let q = Quantity::of_column(p);
            match values.get(p) {
                Some(Value::Number(n)) if n.as_f64().is_some() => {
                    q.value_text(n.as_f64().unwrap_or_default())
                }
                Some(Value::String(s)) => format!("{} {s}", q.short),
                Some(other) => format!("{} {other}", q.short),
                None => format!("{} –", q.short),
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// What a member is beside its study and index: its varied values in words, or, for a listed
/// member (a study varying nothing), its own scenario name `own`.
pub fn member_what(parameters: &[String], values: &Value, own: &str) -> String {
    if parameters.is_empty() {
        own.to_string()
    } else {
        values_text(parameters, values)
    }
}

/// A member's name: `study #index: what` (`what` the varied values, or a listed member's
/// own name), within the scenario name's limit of characters.
pub fn member_name(study: &str, index: usize, what: &str) -> String {
    let name = if what.is_empty() {
        format!("{study} #{index}")
    } else {
        format!("{study} #{index}: {what}")
    };
    if name.chars().count() <= MAX_NAME_CHARS {
        return name;
    }
    let mut cut: String = name.chars().take(MAX_NAME_CHARS - 1).collect();
    cut.push('…');
    cut
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn named_after_the_study_and_the_values() {
        let parameters = ["/slope_deg".to_string(), "/obstacles/0/width_m".to_string()];
        let values = json!({"/slope_deg": 35.0, "/obstacles/0/width_m": 0.08000000000000002});
        assert_eq!(
            member_name("width_slope", 4, &values_text(&parameters, &values)),
            "width_slope #4: slope 35°, width 0.08 m"
        );
        assert_eq!(member_what(&[], &json!({}), "paper case"), "paper case");
        assert_eq!(
            member_name("listed", 0, &member_what(&[], &json!({}), "paper case")),
            "listed #0: paper case"
        );
        let long = "x".repeat(250);
        assert_eq!(member_name(&long, 1, "").chars().count(), MAX_NAME_CHARS);
    }
}
