use super::*;

fn chart() -> Chart {
    Chart {
        title: "dead-zone length".into(),
        x_label: "theory (m)".into(),
        y_label: "simulated (m)".into(),
        legend_title: "slope angle".into(),
        series: vec![Series {
            label: "35°".into(),
            points: vec![(0.1, 0.09), (0.2, 0.21), (f64::NAN, 1.0)],
            joined: false,
        }],
        identity_line: true,
        message: None,
    }
}

#[test]
fn svg_has_title_labels_and_points() {
    let svg = String::from_utf8(chart().render(Format::Svg).unwrap()).unwrap();
    assert!(svg.starts_with("<svg"));
    for text in [
        "dead-zone length",
        "theory (m)",
        "simulated (m)",
        "35°",
        "slope angle",
        "simulated = theory",
    ] {
        assert!(svg.contains(text), "{text} missing");
    }
    // Two points and the legend's marker.
    assert_eq!(svg.matches("<circle").count(), 3);
}

#[test]
fn the_legend_is_beside_the_data() {
    // Every marker of the data lies left of the legend column.
    let c = chart();
    let (w, _) = c.size();
    assert!(w > PLOT_W);
    let svg = String::from_utf8(c.render(Format::Svg).unwrap()).unwrap();
    let xs: Vec<f64> = svg
        .match_indices("<circle cx=\"")
        .map(|(k, m)| {
            let rest = &svg[k + m.len()..];
            rest[..rest.find('"').unwrap()].parse().unwrap()
        })
        .collect();
    assert_eq!(xs.iter().filter(|&&x| x >= f64::from(PLOT_W)).count(), 1);
}

#[test]
fn forty_series_look_different() {
    let styles: std::collections::HashSet<_> = (0..DISTINCT_SERIES)
        .map(|k| {
            let (c, m) = style_of(k);
            ((c.0, c.1, c.2), m as u8)
        })
        .collect();
    assert_eq!(styles.len(), DISTINCT_SERIES);
}

#[test]
fn ticks_have_no_float_noise() {
    let mut c = chart();
    c.series[0].points = vec![(0.07, 0.09000000000000001), (0.09000000000000001, 0.1)];
    let svg = String::from_utf8(c.render(Format::Svg).unwrap()).unwrap();
    assert!(!svg.contains("0000000"), "float noise in the ticks");
}

#[test]
fn a_message_instead_of_axes() {
    let c = Chart::message("vacuum against Fr", "Fr is 2.35 in every member");
    let svg = String::from_utf8(c.render(Format::Svg).unwrap()).unwrap();
    assert!(svg.contains("Fr is 2.35 in every member"));
    assert_eq!(svg.matches("<circle").count(), 0);
}

#[test]
fn png_is_a_picture_with_ink() {
    let c = chart();
    let png = c.render(Format::Png).unwrap();
    let decoder = png::Decoder::new(std::io::Cursor::new(png));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), c.size());
    // Text and markers leave non-white pixels.
    let ink = buf.chunks(3).filter(|p| p.iter().any(|&c| c < 128)).count();
    assert!(ink > 1000, "{ink} dark pixels");
}
