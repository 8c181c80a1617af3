//! The search driver: every [`TICK`], each search study that is neither dismissed nor done and
//! whose members have all finished gets its state recomputed from the members' metric (see
//! [`crate::study::search`]) and either its next member (the bracket's midpoint) or its end.
//! The state lives in the studies table, so a restarted service resumes where it stopped.

use std::sync::Arc;
use std::time::Duration;

use serde_json::Value;
use tokio_util::sync::CancellationToken;

use super::Shared;
use crate::encodings::significant;
use crate::scenario::plan::Limits;
use crate::scenario::warnings;
use crate::scenario::{Scenario, parse_scenario};
use crate::storage::{Db, JobStatus, MemberRow, NewMember};
use crate::study::Member;
use crate::study::report;
use crate::study::search::{self, Search};

/// How often the searches are looked at.
pub const TICK: Duration = Duration::from_millis(500);

/// Drives the searches until `shutdown`.
pub(crate) async fn drive(db: Db, shared: Arc<Shared>, shutdown: CancellationToken) {
    let mut tick = tokio::time::interval(TICK);
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    loop {
        tokio::select! {
            _ = shutdown.cancelled() => return,
            _ = tick.tick() => {}
        }
        if let Err(e) = advance_all(&db, &shared).await {
            tracing::warn!(error = %e, "advancing the searches");
        }
    }
}

async fn advance_all(db: &Db, shared: &Shared) -> anyhow::Result<()> {
    for (id, spec, previous) in db.active_searches().await? {
        let mut search: Search = serde_json::from_str(&previous)?;
        let members = db.study_members(&id, true).await?;
        if members.iter().any(|m| !m.job.status.is_final()) {
            continue;
        }
        let next = match evaluations(&search, &members) {
            Ok(evaluated) => next_on_the_grid(&mut search, &evaluated, &spec),
            Err(why) => {
                // The members that ran were evaluated, whatever their metric (issue 31.6).
                search.evaluations = members
                    .iter()
                    .filter(|m| matches!(m.job.status, JobStatus::Successful | JobStatus::Failed))
                    .count();
                search.fail(why);
                None
            }
        };
        let member = match next.map(|x| member_at(&spec, &search.pointer, x)) {
            Some(Err(why)) => {
                search.fail(why);
                None
            }
            Some(Ok(m)) => Some(m),
            None => None,
        };
        let queued = member.is_some();
        let state = serde_json::to_string(&search)?;
        if db
            .advance_search(&id, crate::scenario::PROCESS_ID, &previous, &state, member)
            .await?
        {
            if queued {
                shared.wake.notify_one();
            }
            tracing::info!(study = %id, evaluations = search.evaluations, done = search.done,
                bracket = ?search.bracket, "search advanced");
        }
    }
    Ok(())
}

/// Most values [`next_on_the_grid`] snaps before it gives up narrowing (each halves the
/// bracket: 60 reach f64 resolution).
const MAX_SNAPS: usize = 60;

/// The next value to solve: the bisection's midpoint, unless the searched member is an
/// obstacle dimension or position, the metric is measured on the grid alone
/// ([`report::measured_on_the_grid`]) and the midpoint's obstacle covers the same cells as an
/// end of the bracket; then it counts as evaluated with that end's metric (`snapped`, not
/// solved) and the bisection goes on, until a midpoint covers new cells or the bracket is
/// within the tolerance.
fn next_on_the_grid(search: &mut Search, members: &[(f64, f64)], spec: &str) -> Option<f64> {
    let mut next = search.update(&search.with_snapped(members));
    let geometric = report::measured_on_the_grid(&search.target.metric)
        && scenario_with(spec, &search.pointer, search.range[0])
            .is_ok_and(|s| warnings::cell_along(&s, &search.pointer).is_some());
    if !geometric {
        return next;
    }
    for _ in 0..MAX_SNAPS {
        let (Some(x), [Some(a), Some(b)]) = (next, search.bracket) else {
            return next;
        };
        let [Ok(mx), Ok(ma), Ok(mb)] = [x, a, b].map(|v| cells_at(spec, &search.pointer, v)) else {
            return next;
        };
        let like = if mx == ma {
            a
        } else if mx == mb {
            b
        } else {
            return next;
        };
        search.snapped.push([x, like]);
        next = search.update(&search.with_snapped(members));
    }
    next
}

/// The solid cells of the study's base with the searched member at `x`.
fn cells_at(spec: &str, pointer: &str, x: f64) -> Result<Vec<bool>, String> {
    let s = scenario_with(spec, pointer, x)?;
    Ok(s.solver_config().grid().solid_mask(&s.obstacles))
}

/// (parameter value, metric value) of every member; why not when a member failed or has no
/// value of the metric.
fn evaluations(search: &Search, members: &[MemberRow]) -> Result<Vec<(f64, f64)>, String> {
    members
        .iter()
        .map(|m| {
            let index = m.job.study_index.unwrap_or(0);
            if m.job.status != JobStatus::Successful {
                return Err(format!("member {index} ({}) is {}", m.job.id, m.job.status));
            }
            let x = m
                .values_json
                .as_deref()
                .and_then(|v| serde_json::from_str::<Value>(v).ok())
                .and_then(|v| v.get(&search.pointer).and_then(Value::as_f64));
            let metric = m
                .result_json
                .as_deref()
                .and_then(|r| serde_json::from_str::<Value>(r).ok())
                .and_then(|r| report::search_metric(&r, &search.target.metric));
            match (x, metric) {
                (Some(x), Some(v)) => Ok((x, v)),
                _ => Err(format!(
                    "member {index} ({}) has no value of {}",
                    m.job.id, search.target.metric
                )),
            }
        })
        .collect()
}

/// The member with the searched parameter at `x`, to queue.
fn member_at(spec: &str, pointer: &str, x: f64) -> Result<NewMember, String> {
    let member = search_member(spec, pointer, x)?;
    super::new_member(&member).map_err(|e| e.to_string())
}

/// The study's base scenario with the searched member at `x`.
fn scenario_with(spec: &str, pointer: &str, x: f64) -> Result<Scenario, String> {
    Ok(search_member(spec, pointer, x)?.scenario)
}

/// [`search::member_at`] on the study's stored body `spec`.
fn search_member(spec: &str, pointer: &str, x: f64) -> Result<Member, String> {
    let body: Value = serde_json::from_str(spec).map_err(|e| e.to_string())?;
    let base = parse_scenario(&body["base"]).map_err(|e| format!("the base: {e:?}"))?;
    let canonical = serde_json::to_value(&base).map_err(|e| e.to_string())?;
    search::member_at(&canonical, pointer, x, &Limits::scenario_only()).map_err(|problems| {
        let problems: Vec<String> = problems
            .iter()
            .map(|p| format!("{}: {}", p.pointer, p.reason))
            .collect();
        format!(
            "{pointer} = {} gives an invalid scenario: {}",
            significant(x),
            problems.join("; ")
        )
    })
}
