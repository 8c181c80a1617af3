use super::*;
use crate::encodings::plot::Format;

fn table() -> Table {
    let mut t = Table::new(
        [
            "index",
            "jobID",
            "status",
            "/slope_deg",
            "/obstacles/0/width_m",
            "froude",
            "dead_zone_length_m",
            "theory_dead_zone_length_m",
            "vacuum_length_m",
            "theory_vacuum_length_m",
        ]
        .map(String::from)
        .to_vec(),
    );
    for (k, (slope, w, l)) in [
        (34.0, 0.06, 0.1),
        (34.0, 0.08, 0.12),
        (35.0, 0.06, 0.08),
        (35.0, 0.08, 0.1),
    ]
    .into_iter()
    .enumerate()
    {
        t.push(vec![
            Cell::Integer(k as i64),
            Cell::Text(format!("j{k}")),
            Cell::Text("successful".into()),
            Cell::Number(slope),
            Cell::Number(w),
            Cell::Number(2.35),
            Cell::Number(l),
            Cell::Number(l * 1.1),
            Cell::Number(3.0 * l),
            Cell::Number(2.5 * l),
        ]);
    }
    t
}

fn svg(c: &Chart) -> String {
    String::from_utf8(c.render(Format::Svg).unwrap()).unwrap()
}

#[test]
fn collapse_groups_by_the_first_parameter_in_words() {
    let c = dead_zone_collapse(&table()).unwrap();
    assert_eq!(c.series.len(), 2);
    assert_eq!(c.series[0].label, "slope 34°");
    assert_eq!(c.legend_title, "slope angle ζ");
    assert_eq!(c.x_label, "dead-zone length L, theory (7.23) (m)");
    assert_eq!(c.y_label, "dead-zone length L, simulated (m)");
    assert_eq!(
        c.series[0].points,
        vec![(0.11000000000000001, 0.1), (0.132, 0.12)]
    );
    let drawn = svg(&c);
    assert!(!drawn.contains("dead_zone_length_m") && !drawn.contains("/slope_deg"));
}

#[test]
fn metric_against_a_parameter_one_line_per_other_value() {
    let c = metric_vs_parameter(&table(), "dead_zone_length_m", "/obstacles/0/width_m").unwrap();
    assert_eq!(c.series.len(), 2);
    assert_eq!(c.series[1].points, vec![(0.06, 0.08), (0.08, 0.1)]);
    assert_eq!(c.x_label, "obstacle width w (m)");
    assert_eq!(c.title, "Dead-zone length L against obstacle width w");
    assert!(metric_vs_parameter(&table(), "nope", "/slope_deg").is_err());
}

#[test]
fn froude_that_does_not_vary_gives_a_message() {
    // Every member has Fr = 2.35: a vertical line would tell nothing.
    let c = vacuum_froude(&table()).unwrap();
    let why = c.message.as_deref().expect("a message, not a chart");
    assert!(
        why.contains("Froude number Fr is 2.35 in every member"),
        "{why}"
    );
    let drawn = svg(&c);
    assert!(drawn.contains("in every member"));
    assert_eq!(drawn.matches("<circle").count(), 0);
    // With Fr varying, the chart is drawn.
    let mut t = table();
    let fr = column(&t, "froude").unwrap();
    t.rows[0][fr] = Cell::Number(2.0);
    let c = vacuum_froude(&t).unwrap();
    assert!(c.message.is_none());
    assert_eq!(c.series.len(), 2);
    // Several members share Fr = 2.35 (other parameters vary): the theory is drawn as points,
    // not a line zigzagging through them.
    let theory = c.series.iter().find(|s| s.label.contains("(8.8)")).unwrap();
    assert!(theory.points.len() > 2, "{theory:?}");
    assert!(!theory.joined);
}

#[test]
fn no_values_yet_gives_a_message() {
    let mut t = table();
    let l = column(&t, "dead_zone_length_m").unwrap();
    for row in t.rows.iter_mut() {
        row[l] = Cell::Empty;
    }
    let c = dead_zone_collapse(&t).unwrap();
    assert!(c.message.as_deref().unwrap().contains("dead-zone length L"));
}

fn deposit_figure(panels: usize) -> SmallMultiples {
    let scenario = Scenario {
        domain: crate::scenario::DomainSpec {
            length_m: 0.6,
            width_m: 0.2,
            cells_x: 120,
            cells_y: 40,
        },
        ..Scenario::default()
    };
    let (rows, cols) = (40, 120);
    let h: Vec<f32> = (0..rows * cols)
        .map(|k| 1e-3 * (k % cols) as f32 / cols as f32)
        .collect();
    let solid: Vec<bool> = (0..rows * cols).map(|k| k % cols == 30).collect();
    let panels = (0..panels)
        .map(|k| deposit_panel(format!("study #{k}"), &scenario, h.clone(), solid.clone()))
        .collect();
    deposits("study", panels, 0.35e-3, false)
}

#[test]
fn svg_deposits_embed_each_field_as_one_image() {
    let figure = deposit_figure(4);
    let svg = String::from_utf8(figure.render(Format::Svg).unwrap()).unwrap();
    // 4 × 4800 cells, drawn as 4 images and the colour bar's ramp: a handful of rects
    // (frames, legend swatches), not one a cell.
    let rects = svg.matches("<rect").count();
    assert!(rects < 50, "{rects} <rect> elements");
    assert_eq!(svg.matches("<image").count(), 5);
    assert_eq!(svg.matches("href=\"data:image/png;base64,").count(), 5);
    assert!(svg.contains("final state (no drainage)"));
    assert!(
        svg.contains("thickness h (mm)"),
        "the bar's label in display units"
    );
    assert!(
        svg.contains("grain-free (h &lt; one grain, 0.35 mm)")
            || svg.contains("grain-free (h < one grain, 0.35 mm)")
    );
}

/// (x, y, width, height) of every `<image>` of an SVG.
fn images(svg: &str) -> Vec<[f64; 4]> {
    let attr = |s: &str, name: &str| -> f64 {
        let k = s.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        s[k..k + s[k..].find('"').unwrap()].parse().unwrap()
    };
    svg.split("<image")
        .skip(1)
        .map(|s| {
            [
                attr(s, "x"),
                attr(s, "y"),
                attr(s, "width"),
                attr(s, "height"),
            ]
        })
        .collect()
}

#[test]
fn panels_are_drawn_to_scale_and_the_bar_beside_them() {
    let figure = deposit_figure(5);
    let svg = String::from_utf8(figure.render(Format::Svg).unwrap()).unwrap();
    let all = images(&svg);
    let (fields, bar) = all.split_at(5);
    for [_, _, w, h] in fields {
        // 0.6 m × 0.2 m: three times as wide as tall, to within a pixel's rounding.
        assert!((w / h - 3.0).abs() < 3.0 / h, "{w} × {h}");
        assert_eq!(
            (*w, *h),
            (fields[0][2], fields[0][3]),
            "one scale for every panel"
        );
    }
    let right = fields.iter().map(|f| f[0] + f[2]).fold(0.0, f64::max);
    assert!(
        bar[0][0] > right + 40.0,
        "the colour bar and its label right of the panels"
    );
    // The PNG has the same layout (one drawing code).
    let png = figure.render(Format::Png).unwrap();
    assert!(png.len() > 1000);
}
