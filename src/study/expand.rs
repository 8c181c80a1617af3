//! A study body → its members: each a complete, validated scenario with the values that were
//! varied. Every member is built and checked before anything is queued; each problem names a
//! pointer into the study body (`/vary/1/values/2`, `/members/3/slope_deg`, …) and, for a
//! varied value, what it produced.

use serde_json::{Map, Value};

use super::pointer;
use super::search::{self, Search};
use crate::scenario::plan::{self, CostEstimate, Limits};
use crate::scenario::{FieldError, Scenario};

/// Most characters of a study name.
pub const MAX_NAME_CHARS: usize = 200;

/// One member of a study: its scenario and the varied values (pointer, value), in the
/// order of the study's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    pub scenario: Scenario,
    pub values: Vec<(String, Value)>,
}

/// A study ready to be queued.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    pub name: String,
    /// The varied pointers (empty for a list of members).
    pub parameters: Vec<String>,
    pub members: Vec<Member>,
    /// The one-parameter search, when the study is one (its members so far: the range's ends).
    pub search: Option<Search>,
}

/// What a server allows a study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyLimits {
    /// Limits on every member.
    pub member: Limits,
    /// Most members.
    pub max_members: usize,
    /// Largest estimated wall time of all members together (s).
    pub max_seconds: f64,
    /// Solver threads per job, for the cost estimate.
    pub solver_threads: usize,
}

impl Study {
    /// The estimated wall time of all members (s) on `solver_threads` threads per job.
    /// A search is costed at its most evaluations, each the mean of its ends.
    pub fn estimated_seconds(&self, solver_threads: usize) -> f64 {
        let sum: f64 = self
            .members
            .iter()
            .map(|m| CostEstimate::of(&m.scenario, solver_threads).estimated_seconds)
            .sum();
        match &self.search {
            Some(s) => sum / 2.0 * search::evaluations_needed(s.range, s.tolerance) as f64,
            None => sum,
        }
    }
}

pub(super) fn problem(pointer: impl Into<String>, reason: impl Into<String>) -> FieldError {
    FieldError {
        pointer: pointer.into(),
        reason: reason.into(),
    }
}

const MEMBERS: [&str; 6] = ["name", "base", "vary", "combine", "members", "search"];

/// Builds and checks every member of a study body.
pub fn expand(body: &Value, limits: &StudyLimits) -> Result<Study, Vec<FieldError>> {
    let Some(obj) = body.as_object() else {
        return Err(vec![problem(
            "",
            "a study is an object {\"name\", \"base\", \"vary\"}, {\"name\", \"base\", \"search\"} or {\"name\", \"members\"}",
        )]);
    };
    let mut errors: Vec<FieldError> = obj
        .keys()
        .filter(|k| !MEMBERS.contains(&k.as_str()))
        .map(|k| {
            problem(
                format!("/{}", crate::scenario::escape_token(k)),
                format!("unknown member; a study has {}", MEMBERS.join(", ")),
            )
        })
        .collect();
    let name = match obj.get("name") {
        None => "study".to_string(),
        Some(Value::String(s)) if (1..=MAX_NAME_CHARS).contains(&s.chars().count()) => s.clone(),
        Some(_) => {
            errors.push(problem(
                "/name",
                format!("must be a string of 1 to {MAX_NAME_CHARS} characters"),
            ));
            String::new()
        }
    };
    let mut search = None;
    let built = match (obj.get("members"), obj.get("base")) {
        _ if obj.contains_key("search")
            && ["vary", "combine", "members"]
                .iter()
                .any(|k| obj.contains_key(*k)) =>
        {
            Err(vec![problem(
                "/search",
                "a search study has name, base and search: no vary, combine or members",
            )])
        }
        (None, Some(base)) if obj.contains_key("search") => {
            searched(obj, base, limits).map(|(s, m)| {
                let parameters = vec![s.pointer.clone()];
                search = Some(s);
                (parameters, m)
            })
        }
        (Some(_), Some(_)) => Err(vec![problem(
            "/members",
            "give either members or base with vary, not both",
        )]),
        (Some(members), None) => listed(members, limits),
        (None, Some(base)) => varied(obj, base, limits),
        (None, None) => Err(vec![problem(
            "",
            "required: members (a list of scenarios) or base (a scenario) with vary",
        )]),
    };
    let study = built.map(|(parameters, members)| Study {
        name,
        parameters,
        members,
        search,
    });
    match study {
        Ok(study) if errors.is_empty() => {
            let problems = study_limit_problems(&study, limits);
            if problems.is_empty() {
                Ok(study)
            } else {
                Err(problems)
            }
        }
        Ok(_) => Err(errors),
        Err(more) => {
            errors.extend(more);
            Err(errors)
        }
    }
}

/// The members count and the estimated cost of the whole study.
fn study_limit_problems(study: &Study, limits: &StudyLimits) -> Vec<FieldError> {
    let at = if study.search.is_some() {
        "/search"
    } else if study.parameters.is_empty() {
        "/members"
    } else {
        "/vary"
    };
    let n = study.members.len();
    if n > limits.max_members {
        return vec![problem(
            at,
            format!(
                "the study has {n} members, more than this server's limit of {}",
                limits.max_members
            ),
        )];
    }
    let seconds = study.estimated_seconds(limits.solver_threads);
    if seconds > limits.max_seconds {
        return vec![problem(
            at,
            format!(
                "the study's estimated wall time is {seconds:.0} s, more than this server's limit of {:.0} s",
                limits.max_seconds
            ),
        )];
    }
    Vec::new()
}

type Built = Result<(Vec<String>, Vec<Member>), Vec<FieldError>>;

/// `"members": [<scenario>, …]`.
fn listed(members: &Value, limits: &StudyLimits) -> Built {
    let Some(list) = members.as_array().filter(|l| !l.is_empty()) else {
        return Err(vec![problem(
            "/members",
            "must be a non-empty list of scenarios",
        )]);
    };
    let mut errors = Vec::new();
    let mut out = Vec::new();
    for (i, json) in list.iter().enumerate() {
        match plan::accept(json, &limits.member) {
            Ok(scenario) => out.push(Member {
                scenario,
                values: Vec::new(),
            }),
            Err(e) => errors.extend(e.into_iter().map(|e| e.under(&format!("/members/{i}")))),
        }
    }
    if errors.is_empty() {
        Ok((Vec::new(), out))
    } else {
        Err(errors)
    }
}

/// `"base": <scenario>, "search": {...}`: the search and the ends of its range.
fn searched(
    obj: &Map<String, Value>,
    base: &Value,
    limits: &StudyLimits,
) -> Result<(Search, Vec<Member>), Vec<FieldError>> {
    let base = plan::accept(base, &limits.member)
        .map_err(|e| e.into_iter().map(|e| e.under("/base")).collect::<Vec<_>>())?;
    let canonical = serde_json::to_value(&base).expect("a scenario serialises");
    search::parse(
        &obj["search"],
        &canonical,
        &limits.member,
        limits.max_members,
    )
}

/// One `vary` axis: a pointer and its values.
struct Axis<'a> {
    pointer: String,
    values: &'a [Value],
}

/// `"base": <scenario>, "vary": [{"pointer", "values"}, …], "combine": "grid" | "zip"`.
fn varied(obj: &Map<String, Value>, base: &Value, limits: &StudyLimits) -> Built {
    let base = plan::accept(base, &limits.member)
        .map_err(|e| e.into_iter().map(|e| e.under("/base")).collect::<Vec<_>>())?;
    // The canonical base (every member present) is what the pointers address.
    let canonical = serde_json::to_value(&base).expect("a scenario serialises");
    let axes = axes(obj.get("vary"), &canonical)?;
    let zip = match obj.get("combine") {
        None => false,
        Some(Value::String(s)) if s == "grid" => false,
        Some(Value::String(s)) if s == "zip" => true,
        Some(_) => return Err(vec![problem("/combine", "must be \"grid\" or \"zip\"")]),
    };
    let combos = if zip {
        let n = axes[0].values.len();
        if let Some((k, a)) = axes.iter().enumerate().find(|(_, a)| a.values.len() != n) {
            return Err(vec![problem(
                format!("/vary/{k}/values"),
                format!(
                    "combine \"zip\" needs lists of equal length: {} values here, {n} in /vary/0/values",
                    a.values.len()
                ),
            )]);
        }
        (0..n).map(|i| vec![i; axes.len()]).collect()
    } else {
        grid(&axes, limits.max_members)?
    };
    let mut errors: Vec<FieldError> = Vec::new();
    let mut members = Vec::new();
    for combo in combos {
        let mut doc = canonical.clone();
        for (axis, &i) in axes.iter().zip(&combo) {
            pointer::set(&mut doc, &axis.pointer, axis.values[i].clone())
                .expect("checked against the base");
        }
        match plan::accept(&doc, &limits.member) {
            Ok(scenario) => members.push(Member {
                scenario,
                values: axes
                    .iter()
                    .zip(&combo)
                    .map(|(a, &i)| (a.pointer.clone(), a.values[i].clone()))
                    .collect(),
            }),
            Err(problems) => {
                for p in problems {
                    let e = blame(&axes, &combo, p);
                    if !errors.contains(&e) {
                        errors.push(e);
                    }
                }
            }
        }
    }
    if errors.is_empty() {
        Ok((axes.into_iter().map(|a| a.pointer).collect(), members))
    } else {
        Err(errors)
    }
}

fn axes<'a>(vary: Option<&'a Value>, canonical: &Value) -> Result<Vec<Axis<'a>>, Vec<FieldError>> {
    let Some(list) = vary.and_then(Value::as_array).filter(|l| !l.is_empty()) else {
        return Err(vec![problem(
            "/vary",
            "required with base: a non-empty list of {\"pointer\": \"/slope_deg\", \"values\": [32, 34]}",
        )]);
    };
    let mut errors = Vec::new();
    let mut axes: Vec<Axis> = Vec::new();
    for (k, item) in list.iter().enumerate() {
        let at = format!("/vary/{k}");
        let (Some(p), Some(values)) = (
            item.get("pointer").and_then(Value::as_str),
            item.get("values")
                .and_then(Value::as_array)
                .filter(|v| !v.is_empty()),
        ) else {
            errors.push(problem(
                at,
                "must be {\"pointer\": <JSON pointer into the scenario>, \"values\": [non-empty list]}",
            ));
            continue;
        };
        if let Some(extra) = item
            .as_object()
            .and_then(|o| o.keys().find(|k| *k != "pointer" && *k != "values"))
        {
            errors.push(problem(format!("{at}/{extra}"), "unknown member"));
        }
        let mut probe = canonical.clone();
        if let Err(why) = pointer::member_mut(&mut probe, p) {
            errors.push(problem(format!("{at}/pointer"), why));
        } else if let Some(j) = axes.iter().position(|a| pointer::overlaps(&a.pointer, p)) {
            errors.push(problem(
                format!("{at}/pointer"),
                format!("overlaps /vary/{j}/pointer ({})", axes[j].pointer),
            ));
        }
        axes.push(Axis {
            pointer: p.to_string(),
            values,
        });
    }
    if errors.is_empty() {
        Ok(axes)
    } else {
        Err(errors)
    }
}

/// Every combination of the axes' value indices, the first axis slowest; refused early when
/// it would exceed `max_members` (a grid can be huge).
fn grid(axes: &[Axis], max_members: usize) -> Result<Vec<Vec<usize>>, Vec<FieldError>> {
    let n = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .unwrap_or(usize::MAX);
    if n > max_members {
        return Err(vec![problem(
            "/vary",
            format!("the grid has {n} members, more than this server's limit of {max_members}"),
        )]);
    }
    let mut combos = vec![Vec::new()];
    for a in axes {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                (0..a.values.len()).map(move |i| {
                    let mut c = c.clone();
                    c.push(i);
                    c
                })
            })
            .collect();
    }
    Ok(combos)
}

/// A member's problem, named at the varied value that produced it (the axis whose pointer
/// overlaps the problem's), or at `/vary` with the member's values when no single axis did.
fn blame(axes: &[Axis], combo: &[usize], p: FieldError) -> FieldError {
    let shown = |a: &Axis, i: usize| format!("{} = {}", a.pointer, a.values[i]);
    match axes
        .iter()
        .zip(combo)
        .enumerate()
        .find(|(_, (a, _))| pointer::overlaps(&a.pointer, &p.pointer))
    {
        Some((k, (a, &i))) => problem(
            format!("/vary/{k}/values/{i}"),
            format!("{} gives {}: {}", shown(a, i), p.pointer, p.reason),
        ),
        None => {
            let values: Vec<String> = axes.iter().zip(combo).map(|(a, &i)| shown(a, i)).collect();
            problem(
                "/vary",
                format!(
                    "the member with {} is invalid at {}: {}",
                    values.join(", "),
                    p.pointer,
                    p.reason
                ),
            )
        }
    }
}
