//! A study's report: one self-contained, print-ready HTML page (no external resources; the
//! plots are embedded PNGs; page breaks before each section that fills a page). The question
//! (base scenario, varied parameters or the search's target), the results table with units,
//! the plots, each member's warnings and grid-convergence figures, the theory compared with
//! and where it does not apply, and the provenance that reproduces it (version, git revision,
//! CPU level, settings, each member's canonical scenario hash). `GET /studies/{id}/report`
//! and `chuteflow study … --report` build it from the same [`ReportInput`].

use std::fmt::Write as _;

use base64::Engine;

pub use super::report_input::{
    GIT_REVISION, Provenance, ReportInput, ReportMember, number, scenario_hash,
};
use super::report_input::{esc, pointer_unit, value_text};
use super::report_members;
use crate::encodings::Quantity;
use crate::encodings::csv::Cell;

/// The columns of the report's main table, in order (those the table has); headers from
/// the table of quantities.
const MAIN_COLUMNS: [&str; 11] = [
    "dead_zone_length_m",
    "theory_dead_zone_length_m",
    "dead_zone_ratio",
    "dead_zone_cells",
    "vacuum_length_m",
    "theory_vacuum_length_m",
    "vacuum_ratio",
    "stagnation_thickness_m",
    "theory_stagnation_thickness_m",
    "force_x_n",
    "warnings",
];

fn cell_text(c: &Cell) -> String {
    match c {
        Cell::Empty => "—".into(),
        Cell::Integer(i) => i.to_string(),
        Cell::Number(x) => number(*x),
        Cell::Text(s) => s.clone(),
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
    report_members::members(&mut h, r);
    report_members::theory(&mut h);
    report_members::provenance(&mut h, r);
    h.push_str("</body></html>\n");
    h
}

fn question(h: &mut String, r: &ReportInput) {
    h.push_str("<h2>The question</h2>\n");
    if let Some(s) = &r.search {
        let t = &s.target;
        let metric = Quantity::of_column(&t.metric);
        let goal = match (t.at_least, t.at_most) {
            (Some(x), _) => format!("{} ≥ {}", metric.label, number(x)),
            (_, Some(x)) => format!("{} ≤ {}", metric.label, number(x)),
            _ => metric.label.clone(),
        };
        let unit = pointer_unit(&s.pointer);
        let _ = writeln!(
            h,
            "<p>The smallest <b>{p}</b> ({unit}, <span class=\"mono\">{ptr}</span>) in [{lo}, {hi}] for which <b>{goal}</b>, to within {tol} {unit}, by bisection.</p>",
            p = esc(&Quantity::of_column(&s.pointer).label),
            ptr = esc(&s.pointer),
            lo = number(s.range[0]),
            hi = number(s.range[1]),
            goal = esc(&goal),
            tol = number(s.tolerance),
        );
        let answer = match (s.done, s.answer) {
            (false, _) => "still searching".to_string(),
            (true, Some(a)) => format!(
                "{} = {} {unit}",
                Quantity::of_column(&s.pointer).label,
                number(a)
            ),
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
                "<li><b>{}</b> ({}, <span class=\"mono\">{}</span>): {}</li>",
                esc(&Quantity::of_column(p).label),
                pointer_unit(p),
                esc(p),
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
    let names = ["index", "status"]
        .iter()
        .map(|n| n.to_string())
        .chain(r.parameters.iter().cloned())
        .chain(MAIN_COLUMNS.iter().map(|n| n.to_string()));
    let cols: Vec<(usize, String, String)> = names
        .filter_map(|name| {
            let q = Quantity::of_column(&name);
            col(&name).map(|k| (k, q.short, q.units.to_string()))
        })
        .collect();
    h.push_str("<h2>Results</h2>\n<p class=\"muted\">Steady values (just before drainage, or at the end) beside the paper's theory; ratios simulated / theory. Every column is in the downloadable table:");
    for (k, (label, href)) in r.downloads.iter().enumerate() {
        let sep = if k == 0 { " " } else { " · " };
        let _ = write!(h, "{sep}<a href=\"{}\">{}</a>", esc(href), esc(label));
    }
    h.push_str(".</p>\n<table class=\"main\"><thead><tr>");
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hash_is_sha256() {
        assert_eq!(
            scenario_hash(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
    }
}
