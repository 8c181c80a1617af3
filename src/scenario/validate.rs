//! Parsing and semantic validation of scenarios. Every problem names the JSON pointer of
//! the offending field and the reason, so the API can answer 422 with a complete list.
//!
//! [`parse_scenario`] walks the JSON itself (see [`parse`]), so that type errors, unknown
//! fields, unknown presets and obstacle types are all reported with their pointers, then
//! runs the semantic checks of [`Scenario::validate`] on every part that parsed. Checks that
//! depend on another section (the slope range on the material, the precursor on the inflow,
//! obstacle placement on the domain) are skipped while that section is itself invalid, so
//! one mistake is reported once.

mod cells;
mod connectivity;
mod georeference;
mod levels;
mod material;
mod obstacles;
mod parse;
mod polygon;
mod raster;

use serde::Serialize;

use super::Scenario;
use crate::solver::geometry::Obstacle;

pub use cells::cite_server_limit;
pub use georeference::EPSG_RANGE;
pub use levels::{MAX_LEVELS, MIN_CELLS_PER_AXIS, MIN_LEVELS};
pub use material::{MATERIAL_BOUNDS, MIN_ZETA_GAP_DEG, MaterialBound};

/// One invalid field: RFC 6901 JSON pointer (e.g. `/domain/cells_x`) and a reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldError {
    pub pointer: String,
    pub reason: String,
}

impl FieldError {
    /// The problem `reason` at `pointer`.
    pub fn new(pointer: impl Into<String>, reason: impl Into<String>) -> FieldError {
        FieldError {
            pointer: pointer.into(),
            reason: reason.into(),
        }
    }

    /// The same problem with its pointer under `prefix` (a pointer into an enclosing
    /// document, e.g. `/inputs`).
    pub fn under(self, prefix: &str) -> FieldError {
        FieldError {
            pointer: format!("{prefix}{}", self.pointer),
            reason: self.reason,
        }
    }
}

/// All problems found in one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[error("invalid scenario: {} problem(s)", .0.len())]
pub struct ValidationErrors(pub Vec<FieldError>);

/// Largest grid accepted here (the service enforces its own, smaller, limits).
pub const MAX_CELLS: usize = 100_000_000;
/// Longest scenario name (characters).
pub const MAX_NAME_CHARS: usize = 200;
/// Largest inflow Froude number.
pub const MAX_FROUDE: f64 = 10.0;
/// Longest simulated time (s) and most snapshots per run.
pub const MAX_END_TIME_S: f64 = 1e4;
pub const MAX_SNAPSHOTS: f64 = 10_000.0;
/// Most vertices of one polygon obstacle (the simplicity check is quadratic).
pub const MAX_POLYGON_VERTICES: usize = 10_000;
/// Most polygon vertices of all obstacles together (bounds the validation's CPU time).
pub const MAX_TOTAL_VERTICES: usize = 20_000;

/// Parses a scenario from JSON (absent fields take their defaults) and validates it,
/// reporting every problem found.
pub fn parse_scenario(json: &serde_json::Value) -> Result<Scenario, ValidationErrors> {
    let parsed = parse::parse(json);
    let mut checker = Checker {
        errors: parsed.errors,
        broken: parsed.broken,
    };
    checker.scenario(&parsed.scenario, &parsed.obstacles);
    if checker.errors.is_empty() {
        Ok(parsed.scenario)
    } else {
        Err(ValidationErrors(checker.errors))
    }
}

impl Scenario {
    /// Checks every field; returns all problems at once.
    pub fn validate(&self) -> Result<(), ValidationErrors> {
        let mut checker = Checker {
            errors: Vec::new(),
            broken: Vec::new(),
        };
        let obstacles: Vec<(usize, Obstacle)> =
            self.obstacles.iter().cloned().enumerate().collect();
        checker.scenario(self, &obstacles);
        if checker.errors.is_empty() {
            Ok(())
        } else {
            Err(ValidationErrors(checker.errors))
        }
    }
}

/// Escapes one JSON-pointer reference token (RFC 6901 §3).
pub fn escape_token(token: &str) -> String {
    token.replace('~', "~0").replace('/', "~1")
}

/// A number as messages show it: plain from 0.1 to 1e4, else in exponent form (5e-324, not
/// 324 digits).
fn show(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(0.1..1e4).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The top-level section a pointer lies in (`/domain/cells_x` → `domain`).
fn section(pointer: &str) -> &str {
    pointer
        .trim_start_matches('/')
        .split('/')
        .next()
        .unwrap_or("")
}

/// Collects errors; skips checks on sections that failed to parse (`broken`: their values
/// are defaults, not the user's) and checks whose dependencies already have errors.
struct Checker {
    errors: Vec<FieldError>,
    broken: Vec<String>,
}

impl Checker {
    fn failed(&self, sec: &str) -> bool {
        self.broken.iter().any(|b| b == sec)
            || self.errors.iter().any(|e| section(&e.pointer) == sec)
    }

    /// Whether the checks of `pointer` that depend on `deps` should run.
    fn applies(&self, pointer: &str, deps: &[&str]) -> bool {
        let sec = section(pointer);
        !self.broken.iter().any(|b| b == sec) && !deps.iter().any(|d| self.failed(d))
    }

    fn push(&mut self, pointer: impl Into<String>, reason: impl Into<String>) {
        let pointer = pointer.into();
        if !self.broken.iter().any(|b| b == section(&pointer)) {
            self.errors.push(FieldError::new(pointer, reason));
        }
    }

    /// Pushes unless `ok`; returns `ok`.
    fn require(&mut self, ok: bool, pointer: &str, reason: impl FnOnce() -> String) -> bool {
        if !ok {
            self.push(pointer, reason());
        }
        ok
    }

    /// A finite number satisfying `ok` (described by `range`, e.g. "> 0").
    fn number(&mut self, pointer: &str, x: f64, range: &str, ok: bool) -> bool {
        if !x.is_finite() {
            self.push(
                pointer,
                format!("must be a finite number {range} (got {x})"),
            );
            false
        } else {
            self.require(ok, pointer, || format!("must be {range} (got {})", show(x)))
        }
    }

    fn scenario(&mut self, s: &Scenario, obstacles: &[(usize, Obstacle)]) {
        self.name(&s.name);
        self.material(&s.material);
        self.slope(s);
        self.inflow(s);
        self.domain(s);
        for (i, o) in obstacles {
            self.obstacle(s, *i, o);
        }
        self.obstacles_on_grid(s, obstacles);
        self.schedule(s);
        self.numerics(s);
        self.convergence_levels(s, obstacles);
        if let Some(g) = &s.georeference {
            self.georeference(g);
        }
    }

    fn name(&mut self, name: &str) {
        self.require(!name.trim().is_empty(), "/name", || {
            "must not be empty".into()
        });
        let n = name.chars().count();
        self.require(n <= MAX_NAME_CHARS, "/name", || {
            format!("must be at most {MAX_NAME_CHARS} characters (got {n})")
        });
        if let Some((k, c)) = name.chars().enumerate().find(|(_, c)| c.is_control()) {
            let at = k + 1;
            let reason = format!(
                "must not contain control characters (U+{:04X} at character {at})",
                c as u32
            );
            self.push("/name", reason);
        }
    }

    fn domain(&mut self, s: &Scenario) {
        let d = &s.domain;
        self.number("/domain/length_m", d.length_m, "> 0 (m)", d.length_m > 0.0);
        self.number("/domain/width_m", d.width_m, "> 0 (m)", d.width_m > 0.0);
        let x_ok = self.require(d.cells_x >= 4, "/domain/cells_x", || {
            format!("must be >= 4 (got {})", d.cells_x)
        });
        let y_ok = self.require(d.cells_y >= 4, "/domain/cells_y", || {
            format!("must be >= 4 (got {})", d.cells_y)
        });
        if x_ok && y_ok {
            let n = d.cells_x.checked_mul(d.cells_y);
            self.require(n.is_some_and(|n| n <= MAX_CELLS), "/domain", || {
                format!(
                    "cells_x × cells_y = {} × {} exceeds {MAX_CELLS} cells",
                    d.cells_x, d.cells_y
                )
            });
        }
    }

    fn schedule(&mut self, s: &Scenario) {
        let c = &s.schedule;
        let end_ok = self.number(
            "/schedule/end_time_s",
            c.end_time_s,
            &format!("> 0 and <= {MAX_END_TIME_S} (s)"),
            c.end_time_s > 0.0 && c.end_time_s <= MAX_END_TIME_S,
        );
        let dt = c.snapshot_interval_s;
        if self.number("/schedule/snapshot_interval_s", dt, "> 0 (s)", dt > 0.0) && end_ok {
            let n = c.end_time_s / dt;
            self.require(n <= MAX_SNAPSHOTS, "/schedule/snapshot_interval_s", || {
                format!("end_time_s / snapshot_interval_s = {n:.0} exceeds {MAX_SNAPSHOTS} snapshots; use an interval >= {} s", c.end_time_s / MAX_SNAPSHOTS)
            });
        }
        if let Some(start) = c.drain_start_s {
            let range = if end_ok {
                format!(">= 0 and < end_time_s = {} (s), or null", c.end_time_s)
            } else {
                ">= 0 (s), or null".into()
            };
            self.number(
                "/schedule/drain_start_s",
                start,
                &range,
                start >= 0.0 && (!end_ok || start < c.end_time_s),
            );
        }
        self.number(
            "/schedule/drain_duration_s",
            c.drain_duration_s,
            "> 0 (s)",
            c.drain_duration_s > 0.0,
        );
        if let Some(t) = c.peaks_from_s {
            let ok = t >= 0.0 && (!end_ok || t < c.end_time_s);
            self.number(
                "/schedule/peaks_from_s",
                t,
                ">= 0 and < end_time_s (s), or null",
                ok,
            );
        }
    }

    fn numerics(&mut self, s: &Scenario) {
        let n = &s.numerics;
        self.number(
            "/numerics/cfl",
            n.cfl,
            "> 0 and <= 0.5 (above 0.25 positivity is not guaranteed)",
            n.cfl > 0.0 && n.cfl <= 0.5,
        );
        for (pointer, cap) in [
            ("/numerics/max_time_step_s", n.max_time_step_s),
            (
                "/numerics/deposit_max_time_step_s",
                n.deposit_max_time_step_s,
            ),
        ] {
            if let Some(dt) = cap {
                self.number(pointer, dt, "> 0 (s), or null", dt > 0.0);
            }
        }
        let ptr = "/numerics/precursor_thickness_m";
        let h = n.precursor_thickness_m;
        if self.number(ptr, h, "> 0 (m)", h > 0.0)
            && self.applies(ptr, &["material", "slope_deg", "inflow"])
        {
            let (h0, _, _) = s.inflow_state();
            self.require(h < h0, ptr, || {
                format!("must be thinner than the inflow, h0 = {h0:.4e} m (got {h})")
            });
        }
        let t = n.limiter_theta;
        self.number(
            "/numerics/limiter_theta",
            t,
            "in [1, 2]",
            (1.0..=2.0).contains(&t),
        );
        if let crate::scenario::RefinementSpec::Obstacles(r) = n.refinement {
            let m = r.margin_obstacle_widths;
            self.number(
                "/numerics/refinement/margin_obstacle_widths",
                m,
                "in [0, 10]",
                (0.0..=10.0).contains(&m),
            );
        }
    }
}

#[cfg(test)]
mod material_tests;
#[cfg(test)]
mod tests;
