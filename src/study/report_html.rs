//! A study's report: one self-contained, print-ready HTML page (no external resources; the
//! plots are embedded PNGs; page breaks before each section that fills a page). The question
//! (base scenario, varied parameters or the search's target), the results table with units,
//! the plots, each member's warnings and grid-convergence figures, the theory compared with
//! and where it does not apply, and the provenance that reproduces it (version, git revision,
//! CPU level, settings, each member's canonical scenario hash). `GET /studies/{id}/report`
//! and `chuteflow study … --report` build it from the same [`ReportInput`].

use std::fmt::Write as _;

use base64::Engine;
use serde_json::Value;
use sha2::{Digest, Sha256};

use super::search::Search;
use crate::encodings::csv::{Cell, Table};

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

/// The columns of the report's main table, with their labels and units, in order (those
/// the table has).
const MAIN_COLUMNS: [(&str, &str, &str); 11] = [
    ("dead_zone_length_m", "dead zone L", "m"),
    ("theory_dead_zone_length_m", "theory (7.23)", "m"),
    ("dead_zone_ratio", "ratio", "–"),
    ("dead_zone_cells", "cells along (7.23)", "–"),
    ("vacuum_length_m", "vacuum x_v", "m"),
    ("theory_vacuum_length_m", "theory (8.8)", "m"),
    ("vacuum_ratio", "ratio", "–"),
    ("stagnation_thickness_m", "stagnation h", "m"),
    ("theory_stagnation_thickness_m", "theory (7.16)", "m"),
    ("force_x_n", "force F_x", "N"),
    ("warnings", "warnings", ""),
];

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A number to four significant digits (no float noise such as 0.09000000000000001).
pub fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 12) as usize;
    if x.abs() >= 1e-3 && x.abs() < 1e6 {
        let s = format!("{x:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.3e}")
    }
}

fn cell_text(c: &Cell) -> String {
    match c {
        Cell::Empty => "—".into(),
        Cell::Integer(i) => i.to_string(),
        Cell::Number(x) => number(*x),
        Cell::Text(s) => s.clone(),
    }
}

fn value_text(v: &Value) -> String {
    match v {
        Value::Number(n) => n.as_f64().map_or(n.to_string(), number),
        Value::Null => "—".into(),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The unit of a parameter from its pointer's last token.
fn pointer_unit(pointer: &str) -> &'static str {
    let last = pointer.rsplit('/').next().unwrap_or("");
    match last {
        _ if last.ends_with("_deg") => "deg",
        _ if last.ends_with("_m_s") => "m/s",
        _ if last.ends_with("_m") => "m",
        _ if last.ends_with("_s") => "s",
        _ => "–",
    }
}

const STYLE: &str = "
body { font-family: 'DejaVu Sans', Arial, sans-serif; font-size: 10pt; color: #222; margin: 1.5em; }
h1 { font-size: 18pt; margin-bottom: 0.2em; } h2 { font-size: 13pt; border-bottom: 1px solid #999; margin-top: 1.2em; }
h3 { font-size: 11pt; margin: 0.8em 0 0.3em; }
table { border-collapse: collapse; margin: 0.4em 0; font-size: 8.5pt; }
th, td { border: 1px solid #bbb; padding: 2px 5px; text-align: right; vertical-align: top; }
th { background: #eee; } td.text, th.text { text-align: left; }
.muted { color: #666; } .mono { font-family: 'DejaVu Sans Mono', monospace; font-size: 8pt; }
.badge { display: inline-block; padding: 0 4px; border-radius: 7px; background: #b35900; color: #fff; font-size: 6.5pt; margin: 1px; }
table.main { width: 100%; } td.codes { max-width: 3cm; text-align: left; }
td.codes .badge { white-space: normal; }
pre.base { white-space: pre-wrap; word-break: break-all; }
figure { margin: 0.6em 0; break-inside: avoid; } figure img { max-width: 100%; max-height: 20cm; }
figcaption { font-size: 9pt; color: #444; }
.member { break-inside: avoid; margin-bottom: 0.6em; }
.page { break-before: page; }
@page { size: A4; margin: 14mm; }
@media print { body { margin: 0; } a { color: inherit; text-decoration: none; } }
";

/// The report page.
pub fn render(r: &ReportInput) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><link rel=\"icon\" href=\"data:,\"><title>{name} — chuteflow study report</title><style>{STYLE}</style></head><body>\n<h1>{name}</h1>\n<p class=\"muted\">chuteflow study report · generated {gen} · chuteflow {ver} ({rev})</p>\n",
        name = esc(&r.name),
        gen = esc(&r.provenance.generated),
        ver = esc(&r.provenance.version),
        rev = esc(&r.provenance.git_revision),
    );
    question(&mut h, r);
    main_table(&mut h, r);
    plots(&mut h, r);
    members(&mut h, r);
    theory(&mut h);
    provenance(&mut h, r);
    h.push_str("</body></html>\n");
    h
}

fn question(h: &mut String, r: &ReportInput) {
    h.push_str("<h2>The question</h2>\n");
    if let Some(s) = &r.search {
        let t = &s.target;
        let goal = match (t.at_least, t.at_most) {
            (Some(x), _) => format!("{} ≥ {}", t.metric, number(x)),
            (_, Some(x)) => format!("{} ≤ {}", t.metric, number(x)),
            _ => t.metric.clone(),
        };
        let unit = pointer_unit(&s.pointer);
        let _ = writeln!(
            h,
            "<p>The smallest <b>{p}</b> ({unit}) in [{lo}, {hi}] for which <b>{goal}</b>, to within {tol} {unit}, by bisection.</p>",
            p = esc(&s.pointer),
            lo = number(s.range[0]),
            hi = number(s.range[1]),
            goal = esc(&goal),
            tol = number(s.tolerance),
        );
        let answer = match (s.done, s.answer) {
            (false, _) => "still searching".to_string(),
            (true, Some(a)) => format!("{} = {} {unit}", s.pointer, number(a)),
            (true, None) => "no value in the range meets the target".into(),
        };
        let bracket: Vec<String> = s
            .bracket
            .iter()
            .map(|b| b.map_or("—".into(), number))
            .collect();
        let _ = writeln!(
            h,
            "<p><b>Answer: {}</b> · bracket [{}] · {} member(s) solved, {} value(s) not solved (same cells as a member)<br><span class=\"muted\">{}</span></p>",
            esc(&answer),
            bracket.join(", "),
            s.evaluations,
            s.snapped.len(),
            esc(s.message.as_deref().unwrap_or(""))
        );
    } else if !r.parameters.is_empty() {
        let combine = r.spec["combine"].as_str().unwrap_or("grid");
        h.push_str("<p>Varied (");
        h.push_str(&esc(combine));
        h.push_str("):</p><ul>");
        for v in r.spec["vary"].as_array().into_iter().flatten() {
            let p = v["pointer"].as_str().unwrap_or("");
            let values: Vec<String> = v["values"]
                .as_array()
                .into_iter()
                .flatten()
                .map(value_text)
                .collect();
            let _ = write!(
                h,
                "<li><b>{}</b> ({}): {}</li>",
                esc(p),
                pointer_unit(p),
                esc(&values.join(", "))
            );
        }
        h.push_str("</ul>\n");
    } else {
        let _ = writeln!(h, "<p>A list of {} scenarios.</p>", r.members.len());
    }
    if let Some(base) = r.spec.get("base") {
        let _ = writeln!(
            h,
            "<p>Base scenario (as submitted; every other member takes the paper's supercritical defaults):</p><pre class=\"mono base\">{}</pre>",
            esc(&serde_json::to_string(base).unwrap_or_default())
        );
    }
}

fn main_table(h: &mut String, r: &ReportInput) {
    let t = &r.table;
    let col = |name: &str| t.columns.iter().position(|c| c == name);
    let mut cols: Vec<(usize, String, String)> = Vec::new();
    for name in ["index", "status"] {
        if let Some(k) = col(name) {
            cols.push((
                k,
                if name == "index" {
                    "#".into()
                } else {
                    name.into()
                },
                String::new(),
            ));
        }
    }
    for p in &r.parameters {
        if let Some(k) = col(p) {
            let label = p.rsplit('/').next().unwrap_or(p).to_string();
            cols.push((k, label, pointer_unit(p).to_string()));
        }
    }
    for (name, label, unit) in MAIN_COLUMNS {
        if let Some(k) = col(name) {
            cols.push((k, label.into(), unit.into()));
        }
    }
    h.push_str("<h2>Results</h2>\n<p class=\"muted\">Steady values (just before drainage, or at the end) beside the paper's theory; ratios simulated / theory. Every column is in the CSV (<span class=\"mono\">/results</span>).</p>\n<table class=\"main\"><thead><tr>");
    for (_, label, unit) in &cols {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!("<br>({unit})")
        };
        let _ = write!(h, "<th>{}{unit}</th>", esc(label));
    }
    h.push_str("</tr></thead><tbody>\n");
    for row in &t.rows {
        h.push_str("<tr>");
        for (k, label, _) in &cols {
            let c = &row[*k];
            if label == "warnings" {
                let codes = cell_text(c);
                h.push_str("<td class=\"codes\">");
                for code in codes.split(' ').filter(|c| *c != "—" && !c.is_empty()) {
                    let words = code.replace('_', " ");
                    let _ = write!(h, "<span class=\"badge\">{}</span>", esc(&words));
                }
                h.push_str("</td>");
            } else {
                let _ = write!(h, "<td>{}</td>", esc(&cell_text(c)));
            }
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</tbody></table>\n");
}

fn plots(h: &mut String, r: &ReportInput) {
    h.push_str("<h2 class=\"page\">Plots</h2>\n");
    for (title, png) in &r.plots {
        match png {
            Ok(bytes) => {
                let data = base64::engine::general_purpose::STANDARD.encode(bytes);
                let _ = writeln!(
                    h,
                    "<figure><img alt=\"{t}\" src=\"data:image/png;base64,{data}\"><figcaption>{t}</figcaption></figure>",
                    t = esc(title)
                );
            }
            Err(why) => {
                let _ = writeln!(
                    h,
                    "<p class=\"muted\">{}: not drawn ({})</p>",
                    esc(title),
                    esc(why)
                );
            }
        }
    }
}

fn members(h: &mut String, r: &ReportInput) {
    h.push_str("<h2 class=\"page\">Members: warnings and grid convergence</h2>\n");
    for m in &r.members {
        let values: Vec<String> = m
            .values
            .as_object()
            .into_iter()
            .flatten()
            .map(|(p, v)| {
                format!(
                    "{} = {} {}",
                    p.rsplit('/').next().unwrap_or(p),
                    value_text(v),
                    pointer_unit(p)
                )
            })
            .collect();
        let _ = write!(
            h,
            "<div class=\"member\"><h3>#{} {} · {}</h3><p class=\"mono\">job {}</p>",
            m.index,
            esc(&values.join(", ")),
            esc(&m.status),
            esc(&m.job_id)
        );
        let warnings = m
            .result
            .as_ref()
            .and_then(|r| r["warnings"].as_array())
            .cloned()
            .unwrap_or_default();
        if warnings.is_empty() {
            h.push_str("<p class=\"muted\">No warnings.</p>");
        } else {
            h.push_str("<ul>");
            for w in &warnings {
                let _ = write!(
                    h,
                    "<li><span class=\"badge\">{}</span> {}</li>",
                    esc(w["code"].as_str().unwrap_or("")),
                    esc(w["message"].as_str().unwrap_or(""))
                );
            }
            h.push_str("</ul>");
        }
        match m.result.as_ref().map(|r| &r["convergence"]["metrics"]) {
            Some(Value::Object(metrics)) => {
                h.push_str("<table><thead><tr><th class=\"text\">quantity</th><th>values, finest first (m)</th><th>order</th><th>extrapolated (m)</th><th>GCI fine</th><th class=\"text\">status</th></tr></thead><tbody>");
                for (name, c) in metrics {
                    let vals: Vec<String> = c["values"].as_array().into_iter().flatten().map(value_text).collect();
                    let gci = c["gci_fine"].as_f64().map_or("—".into(), |g| format!("{:.1} %", 100.0 * g));
                    let _ = write!(
                        h,
                        "<tr><td class=\"text\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{gci}</td><td class=\"text\">{}</td></tr>",
                        esc(name),
                        esc(&vals.join(", ")),
                        value_text(&c["order"]),
                        value_text(&c["extrapolated"]),
                        esc(c["status"].as_str().unwrap_or(""))
                    );
                }
                h.push_str("</tbody></table>");
            }
            _ => h.push_str("<p class=\"muted\">No grid-convergence estimate (numerics.convergence_levels 1).</p>"),
        }
        h.push_str("</div>\n");
    }
}

fn theory(h: &mut String) {
    h.push_str("<h2 class=\"page\">The theory compared with, and where it does not apply</h2>\n<ul>\
<li><b>Stagnation thickness (7.16)</b>: the thickness where the flow (behind the normal shock (7.14) for Fr &gt; 1) is brought to rest against the block's face.</li>\
<li><b>Dead-zone length (7.23)</b>: the maximal static pile (the Eikonal equation, static friction μ_S = tan ζ3) partially submerged by a uniform flowing layer. It takes the <i>first rectangular</i> obstacle's width, a face normal to the flow; it predicts no length for ζ ≤ ζ3 (μ ≤ μ_S) and does not describe circles, wedges or several interacting obstacles. The paper shows it collapses its simulations over slopes, Froude numbers and widths (figure 20b).</li>\
<li><b>Vacuum length (8.8)</b>, x_v = μ w² / (4 η0² h0), η0 ≈ −1.2385: a similarity solution for the wake far downstream with constant friction μ = tan ζ and |v/u| ≪ 1. It under-predicts the vacuum at low Froude numbers, where levees along the vacuum extend it (the paper, §8), and it is a far-field theory: for vacuums of a few block widths it is an estimate. A vacuum that does not close inside the domain has no simulated length (warning <span class=\"badge\">open_vacuum</span>).</li>\
<li>Simulated values are read on the obstacle's centre line; their resolution and grid dependence are in each member's warnings and convergence table (docs/warnings.md, docs/validation.md).</li>\
</ul>\n");
}

fn provenance(h: &mut String, r: &ReportInput) {
    let p = &r.provenance;
    h.push_str("<h2 class=\"page\">Provenance</h2>\n<table><tbody>");
    let mut rows = vec![
        ("chuteflow version".to_string(), p.version.clone()),
        ("git revision".to_string(), p.git_revision.clone()),
        ("CPU level of the solvers".to_string(), p.cpu_level.clone()),
        ("generated".to_string(), p.generated.clone()),
    ];
    rows.extend(p.settings.iter().cloned());
    for (k, v) in &rows {
        let _ = write!(
            h,
            "<tr><td class=\"text\">{}</td><td class=\"text mono\">{}</td></tr>",
            esc(k),
            esc(v)
        );
    }
    h.push_str("</tbody></table>\n<p>Each member's scenario as the service stored it (every default filled in), by its SHA-256; submitting that JSON reproduces the member.</p>\n<table><thead><tr><th>#</th><th class=\"text\">job</th><th class=\"text\">SHA-256 of the canonical scenario</th></tr></thead><tbody>");
    for m in &r.members {
        let hash = m.scenario_json.as_deref().map_or("—".into(), scenario_hash);
        let _ = write!(
            h,
            "<tr><td>{}</td><td class=\"text mono\">{}</td><td class=\"text mono\">{}</td></tr>",
            m.index,
            esc(&m.job_id),
            hash
        );
    }
    h.push_str("</tbody></table>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_without_float_noise() {
        assert_eq!(number(0.09000000000000001), "0.09");
        assert_eq!(number(0.07125), "0.07125");
        assert_eq!(number(35.0), "35");
        assert_eq!(number(184.93), "184.9");
        assert_eq!(number(2.5e-4), "2.500e-4");
    }

    #[test]
    fn the_hash_is_sha256() {
        assert_eq!(
            scenario_hash(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
    }
}
