//! The report's sections after the plots: each member's warnings and grid-convergence
//! figures, the theory compared with (and where it does not apply), and the provenance
//! that reproduces the report.

use std::fmt::Write as _;

use serde_json::Value;

use super::report_input::{ReportInput, esc, member_title, scenario_hash, value_text};
use crate::encodings::Quantity;

pub(super) fn members(h: &mut String, r: &ReportInput) {
    h.push_str("<h2 class=\"page\">Members: warnings and grid convergence</h2>\n");
    for m in &r.members {
        let _ = write!(
            h,
            "<div class=\"member\"><h3>{} · {}</h3><p class=\"mono\">job {}</p>",
            esc(&member_title(r, m)),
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
        match m.result.as_ref().map(|r| &r["convergence"]) {
            Some(c @ Value::Object(_)) => convergence_table(h, c),
            _ => h.push_str("<p class=\"muted\">No grid-convergence estimate (numerics.convergence_levels 1).</p>"),
        }
        h.push_str("</div>\n");
    }
}

/// A member's `convergence` group as a table: the four metrics, then each obstacle's loads
/// and run-up (`obstacles`, absent in results stored before them), one row per quantity
/// with its name and units from the table of quantities.
fn convergence_table(h: &mut String, group: &Value) {
    let metrics = group["metrics"].as_object().into_iter().flatten();
    let mut rows: Vec<(String, &Value)> = metrics
        .map(|(key, c)| (Quantity::of_column(key).heading(), c))
        .collect();
    for o in group["obstacles"].as_array().into_iter().flatten() {
        let index = o["index"].as_u64().unwrap_or(0);
        for (key, c) in o
            .as_object()
            .into_iter()
            .flatten()
            .filter(|(_, c)| c.is_object())
        {
            let name = format!("obstacle {index}: {}", Quantity::of_column(key).heading());
            rows.push((name, c));
        }
    }
    h.push_str("<table><thead><tr><th class=\"text\">quantity</th><th>values, finest first</th><th>order</th><th>extrapolated</th><th>GCI fine</th><th class=\"text\">status</th></tr></thead><tbody>");
    for (name, c) in rows {
        let vals: Vec<String> = c["values"]
            .as_array()
            .into_iter()
            .flatten()
            .map(value_text)
            .collect();
        let gci = c["gci_fine"]
            .as_f64()
            .map_or("—".into(), |g| format!("{:.1} %", 100.0 * g));
        let _ = write!(
            h,
            "<tr><td class=\"text\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{gci}</td><td class=\"text\">{}</td></tr>",
            esc(&name),
            esc(&vals.join(", ")),
            value_text(&c["order"]),
            value_text(&c["extrapolated"]),
            esc(c["status"].as_str().unwrap_or(""))
        );
    }
    h.push_str("</tbody></table>");
}

pub(super) fn theory(h: &mut String) {
    h.push_str("<h2 class=\"page\">The theory compared with, and where it does not apply</h2>\n<ul>\
<li><b>Stagnation thickness (7.16)</b>: the thickness where the flow (behind the normal shock (7.14) for Fr &gt; 1) is brought to rest against the block's face.</li>\
<li><b>Dead-zone length (7.23)</b>: the maximal static pile (the Eikonal equation, static friction μ_S = tan ζ3) partially submerged by a uniform flowing layer. It takes the <i>first rectangular</i> obstacle's width, a face normal to the flow; it predicts no length for ζ ≤ ζ3 (μ ≤ μ_S) and does not describe circles, wedges or several interacting obstacles. The paper shows it collapses its simulations over slopes, Froude numbers and widths (figure 20b).</li>\
<li><b>Vacuum length (8.8)</b>, x_v = μ w² / (4 η0² h0), η0 ≈ −1.2385: a similarity solution for the wake far downstream with constant friction μ = tan ζ and |v/u| ≪ 1. It under-predicts the vacuum at low Froude numbers, where levees along the vacuum extend it (the paper, §8), and it is a far-field theory: for vacuums of a few block widths it is an estimate. A vacuum that does not close inside the domain has no simulated length (warning <span class=\"badge\">open_vacuum</span>).</li>\
<li>Simulated values are read on the obstacle's centre line; their resolution and grid dependence are in each member's warnings and convergence table (docs/warnings.md, docs/validation.md).</li>\
</ul>\n");
}

pub(super) fn provenance(h: &mut String, r: &ReportInput) {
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
