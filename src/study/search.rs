//! The one-parameter search of a study: `"search": {"pointer", "range": [lo, hi], "target":
//! {"metric", "at_least" | "at_most"}, "tolerance"}` finds the smallest value of the parameter
//! in the range that meets the target, by bisection (the metric is assumed monotone in the
//! parameter). Each evaluation is a member job; the study's first two members are the ends of
//! the range, lo and hi. A tighter starting bracket from the theory was not chosen: it is only
//! available for `theory_…` metrics, whose own search costs no solver time anyway, and the ends
//! of the range are what the user asked to be valid and checked.
//!
//! [`Search`] is both the question and its state, stored as one JSON document with the study
//! and reported by `GET /studies/{id}`; [`Search::update`] recomputes the state from all the
//! evaluations so far and names the next value to evaluate.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::member::Member;
use super::{pointer, report};
use crate::encodings::significant;
use crate::scenario::FieldError;
use crate::scenario::plan::{self, Limits};

/// The target a metric must meet: `at_least` or `at_most` a threshold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Target {
    pub metric: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_least: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_most: Option<f64>,
}

impl Target {
    /// Does the metric value `v` meet the target?
    pub fn met_by(&self, v: f64) -> bool {
        match (self.at_least, self.at_most) {
            (Some(t), _) => v >= t,
            (None, Some(t)) => v <= t,
            (None, None) => false,
        }
    }
}

/// A search and its state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Search {
    pub pointer: String,
    pub range: [f64; 2],
    pub target: Target,
    pub tolerance: f64,
    /// The search has ended (found or not, or stopped by a failed member).
    pub done: bool,
    /// A value meeting the target was found.
    pub found: bool,
    /// The smallest value found to meet the target (when found).
    pub answer: Option<f64>,
    /// The largest value evaluated that does not meet the target and the smallest that does
    /// (`null` where there is none); the range before its ends are evaluated.
    pub bracket: [Option<f64>; 2],
    /// Members evaluated so far.
    pub evaluations: usize,
    pub message: Option<String>,
    /// Values not solved because their obstacle covers the same cells as a member's:
    /// `[value, that member's value]`; they count as evaluated with its metric.
    #[serde(default)]
    pub snapped: Vec<[f64; 2]>,
}

/// Relative slack on the tolerance, so that a bracket of width `tolerance` up to rounding is
/// narrow enough.
const SLACK: f64 = 1e-9;

/// Most evaluations a search of `range` to `tolerance` needs: the two ends and the midpoints
/// until the bracket is no wider than the tolerance.
pub fn evaluations_needed(range: [f64; 2], tolerance: f64) -> usize {
    let halvings = ((range[1] - range[0]) / tolerance).log2() - SLACK;
    2 + halvings.ceil().max(0.0) as usize
}

impl Search {
    /// A new search (nothing evaluated).
    pub fn new(pointer: String, range: [f64; 2], target: Target, tolerance: f64) -> Search {
        Search {
            pointer,
            range,
            target,
            tolerance,
            done: false,
            found: false,
            answer: None,
            bracket: [Some(range[0]), Some(range[1])],
            evaluations: 0,
            message: None,
            snapped: Vec::new(),
        }
    }

    /// The evaluations of the members (value, metric) with the snapped values added, each
    /// with its member's metric.
    pub fn with_snapped(&self, members: &[(f64, f64)]) -> Vec<(f64, f64)> {
        let mut all = members.to_vec();
        for [x, like] in &self.snapped {
            if let Some(&(_, m)) = all.iter().find(|(v, _)| v == like) {
                all.push((*x, m));
            }
        }
        all
    }

    /// Ends the search unfound with `message`.
    pub fn fail(&mut self, message: String) {
        self.done = true;
        self.found = false;
        self.answer = None;
        self.message = Some(message);
    }

    /// Recomputes the state from every evaluation so far, (parameter value, metric value),
    /// the ends of the range among them; the next value to evaluate, if the search goes on.
    pub fn update(&mut self, evaluated: &[(f64, f64)]) -> Option<f64> {
        let [lo, hi] = self.range;
        self.evaluations = evaluated.len().saturating_sub(self.snapped.len());
        let meeting = evaluated
            .iter()
            .filter(|(_, m)| self.target.met_by(*m))
            .map(|e| e.0)
            .reduce(f64::min);
        let below = evaluated
            .iter()
            .filter(|(x, m)| !self.target.met_by(*m) && meeting.is_none_or(|b| *x < b))
            .map(|e| e.0)
            .reduce(f64::max);
        self.bracket = [below, meeting];
        let found = |s: &mut Search, b: f64, why: &str| {
            s.done = true;
            s.found = true;
            s.answer = Some(b);
            s.message = Some(why.to_string());
            None
        };
        match (below, meeting) {
            (_, Some(b)) if b <= lo => found(self, b, "the low end of the range meets the target"),
            (Some(a), None) if a >= hi => {
                self.fail("the high end of the range does not meet the target".into());
                None
            }
            (Some(a), Some(b)) if b - a <= self.tolerance * (1.0 + SLACK) => {
                let snapped = self.snapped.iter().any(|[x, _]| *x == a || *x == b);
                let why = if snapped {
                    let (a, b) = (significant(a), significant(b));
                    format!(
                        "the bracket [{a}, {b}] is within the tolerance and within one cell of the obstacle's geometry: every value in it covers the same cells as one of its ends, so the grid cannot tell them apart; {b} is the smallest value covering the cells of the member that meets the target"
                    )
                } else {
                    "the bracket is within the tolerance".to_string()
                };
                found(self, b, &why)
            }
            (Some(a), Some(b)) => Some(0.5 * (a + b)),
            _ if evaluated.len() < 2 => None,
            _ => {
                self.fail("the evaluations do not bracket the target".into());
                None
            }
        }
    }
}

/// The scenario JSON `canonical` with the searched parameter set to `x`.
pub fn scenario_at(canonical: &Value, pointer: &str, x: f64) -> Result<Value, String> {
    let mut doc = canonical.clone();
    pointer::set(&mut doc, pointer, Value::from(x))?;
    Ok(doc)
}

/// The member with the searched parameter at `x`: `canonical` (the base scenario as
/// canonical JSON) with that value, validated and planned under `limits`. The one way a
/// search member is made: the range's ends when the study is created, each midpoint after.
pub fn member_at(
    canonical: &Value,
    pointer: &str,
    x: f64,
    limits: &Limits,
) -> Result<Member, Vec<FieldError>> {
    let doc = scenario_at(canonical, pointer, x).map_err(|e| vec![FieldError::new(pointer, e)])?;
    Ok(Member {
        scenario: plan::accept(&doc, limits)?,
        values: vec![(pointer.to_string(), Value::from(x))],
    })
}

/// Checks `"search"` of a study body against the canonical base: the search and its first two
/// members, the ends of the range.
pub fn parse(
    search: &Value,
    canonical: &Value,
    limits: &Limits,
    max_members: usize,
) -> Result<(Search, Vec<Member>), Vec<FieldError>> {
    const KEYS: [&str; 4] = ["pointer", "range", "target", "tolerance"];
    let Some(obj) = search.as_object() else {
        return Err(vec![FieldError::new(
            "/search",
            "must be {\"pointer\", \"range\": [lo, hi], \"target\": {\"metric\", \"at_least\" | \"at_most\"}, \"tolerance\"}",
        )]);
    };
    let mut errors: Vec<FieldError> = obj
        .keys()
        .filter(|k| !KEYS.contains(&k.as_str()))
        .map(|k| FieldError::new(format!("/search/{k}"), "unknown member"))
        .collect();
    let pointer = match obj.get("pointer").and_then(Value::as_str) {
        None => {
            errors.push(FieldError::new(
                "/search/pointer",
                "required: a JSON pointer into the scenario",
            ));
            None
        }
        Some(p) => match pointer::member_mut(&mut canonical.clone(), p) {
            Err(why) => {
                errors.push(FieldError::new("/search/pointer", why));
                None
            }
            Ok(v) if !v.is_number() => {
                errors.push(FieldError::new(
                    "/search/pointer",
                    format!("{p} is {v} in the base, not a number"),
                ));
                None
            }
            Ok(_) => Some(p.to_string()),
        },
    };
    let range = match obj
        .get("range")
        .and_then(Value::as_array)
        .map(|r| r.as_slice())
    {
        Some([a, b]) => match (a.as_f64(), b.as_f64()) {
            (Some(lo), Some(hi)) if lo < hi => Some([lo, hi]),
            _ => {
                errors.push(FieldError::new(
                    "/search/range",
                    "must be two numbers [lo, hi] with lo < hi",
                ));
                None
            }
        },
        _ => {
            errors.push(FieldError::new(
                "/search/range",
                "required: two numbers [lo, hi] with lo < hi",
            ));
            None
        }
    };
    let target = parse_target(obj.get("target"), &mut errors);
    let tolerance = match obj.get("tolerance").and_then(Value::as_f64) {
        Some(t) if t > 0.0 && t.is_finite() => Some(t),
        _ => {
            errors.push(FieldError::new(
                "/search/tolerance",
                "required: a number > 0",
            ));
            None
        }
    };
    let (Some(pointer), Some(range), Some(target), Some(tolerance)) =
        (pointer, range, target, tolerance)
    else {
        return Err(errors);
    };
    let needed = evaluations_needed(range, tolerance);
    if needed > max_members {
        errors.push(FieldError::new(
            "/search/tolerance",
            format!("the search needs up to {needed} evaluations, more than this server's limit of {max_members} members"),
        ));
    }
    let mut members = Vec::new();
    for (i, x) in range.into_iter().enumerate() {
        match member_at(canonical, &pointer, x, limits) {
            Ok(member) => members.push(member),
            Err(problems) => errors.extend(problems.into_iter().map(|p| {
                FieldError::new(
                    format!("/search/range/{i}"),
                    format!(
                        "{pointer} = {} gives {}: {}",
                        significant(x),
                        p.pointer,
                        p.reason
                    ),
                )
            })),
        }
    }
    if errors.is_empty() {
        Ok((Search::new(pointer, range, target, tolerance), members))
    } else {
        Err(errors)
    }
}

fn parse_target(target: Option<&Value>, errors: &mut Vec<FieldError>) -> Option<Target> {
    let Some(obj) = target.and_then(Value::as_object) else {
        errors.push(FieldError::new(
            "/search/target",
            "required: {\"metric\": <results column>, \"at_least\" | \"at_most\": <number>}",
        ));
        return None;
    };
    let before = errors.len();
    for k in obj
        .keys()
        .filter(|k| !["metric", "at_least", "at_most"].contains(&k.as_str()))
    {
        errors.push(FieldError::new(
            format!("/search/target/{k}"),
            "unknown member",
        ));
    }
    let metric = obj.get("metric").and_then(Value::as_str);
    if !metric.is_some_and(|m| report::metric_columns().any(|c| c == m)) {
        let columns: Vec<&str> = report::metric_columns().collect();
        errors.push(FieldError::new(
            "/search/target/metric",
            format!(
                "must be one of the results table's metrics: {}",
                columns.join(", ")
            ),
        ));
    }
    let bound = |k: &str| obj.get(k).map(|v| v.as_f64().filter(|x| x.is_finite()));
    let (at_least, at_most) = (bound("at_least"), bound("at_most"));
    for (k, v) in [("at_least", at_least), ("at_most", at_most)] {
        if v == Some(None) {
            errors.push(FieldError::new(
                format!("/search/target/{k}"),
                "must be a number",
            ));
        }
    }
    if at_least.is_some() == at_most.is_some() {
        errors.push(FieldError::new(
            "/search/target",
            "give exactly one of at_least and at_most",
        ));
    }
    (errors.len() == before).then(|| Target {
        metric: metric.unwrap_or_default().to_string(),
        at_least: at_least.flatten(),
        at_most: at_most.flatten(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn search() -> Search {
        let target = Target {
            metric: "froude".into(),
            at_least: Some(3.3),
            at_most: None,
        };
        Search::new("/inflow/froude".into(), [2.0, 6.0], target, 0.5)
    }

    /// Bisection on the identity metric: the smallest value ≥ 3.3 to within 0.5.
    #[test]
    fn bisection_brackets_the_crossing() {
        let mut s = search();
        let mut evaluated = vec![(2.0, 2.0), (6.0, 6.0)];
        let mut xs = Vec::new();
        while let Some(x) = s.update(&evaluated) {
            xs.push(x);
            evaluated.push((x, x));
        }
        assert_eq!(xs, [4.0, 3.0, 3.5]);
        assert!(s.done && s.found);
        assert_eq!(s.answer, Some(3.5));
        assert_eq!(s.bracket, [Some(3.0), Some(3.5)]);
        assert_eq!(s.evaluations, evaluations_needed([2.0, 6.0], 0.5));
        assert_eq!(s.evaluations, 5);
    }

    /// Values that snap to a member's cells count with its metric and are not members.
    #[test]
    fn snapped_values_narrow_the_bracket() {
        let mut s = search();
        s.snapped = vec![[4.0, 6.0], [3.0, 2.0]];
        let all = s.with_snapped(&[(2.0, 2.0), (6.0, 6.0)]);
        assert_eq!(all, [(2.0, 2.0), (6.0, 6.0), (4.0, 6.0), (3.0, 2.0)]);
        assert_eq!(s.update(&all), Some(3.5));
        assert_eq!(s.evaluations, 2);
        s.snapped.push([3.5, 6.0]);
        assert_eq!(s.update(&s.with_snapped(&[(2.0, 2.0), (6.0, 6.0)])), None);
        assert!(s.found && s.message.as_deref().unwrap().contains("one cell"));
        assert_eq!(s.answer, Some(3.5));
    }

    /// The bisection's first midpoint of [0.02, 0.1] is 0.060000000000000005 in f64; the
    /// message writes it as the tables do, 0.06.
    #[test]
    fn messages_write_values_without_float_noise() {
        let target = Target {
            metric: "vacuum_length_m".into(),
            at_least: Some(0.05),
            at_most: None,
        };
        let mut s = Search::new("/obstacles/0/width_m".into(), [0.02, 0.1], target, 0.04);
        let ends = [(0.02, 0.0), (0.1, 0.2)];
        let mid = s.update(&ends).unwrap();
        assert_eq!(mid, 0.060000000000000005);
        s.snapped.push([mid, 0.02]);
        assert_eq!(s.update(&s.with_snapped(&ends)), None);
        let message = s.message.unwrap();
        assert!(
            message.starts_with("the bracket [0.06, 0.1] is within"),
            "{message}"
        );
        assert!(!message.contains("0.060000000000000005"), "{message}");
    }

    #[test]
    fn ends_decide_early() {
        let mut s = search();
        assert_eq!(s.update(&[(2.0, 4.0), (6.0, 6.0)]), None);
        assert!(s.found && s.done);
        assert_eq!(s.answer, Some(2.0));
        let mut s = search();
        assert_eq!(s.update(&[(2.0, 1.0), (6.0, 2.0)]), None);
        assert!(s.done && !s.found);
        assert_eq!(s.bracket, [Some(6.0), None]);
    }
}
