use super::*;
use crate::scenario::parse_scenario;
use crate::theory::predict;

fn codes(s: &Scenario) -> Vec<Code> {
    of_scenario(s, &predict(&s.theory_input()))
        .into_iter()
        .map(|w| w.code)
        .collect()
}

/// The paper's supercritical case at its 1.67 mm grid: nothing to warn about.
#[test]
fn the_paper_case_has_no_warnings() {
    assert_eq!(codes(&Scenario::default()), []);
}

#[test]
fn codes_round_trip_and_are_unique() {
    for c in Code::ALL {
        assert_eq!(Code::parse(c.as_str()), Some(c));
        assert_eq!(serde_json::to_value(c).unwrap(), c.as_str());
    }
    assert_eq!(Code::parse("nothing"), None);
}

/// README's first job (12.5 mm cells, refined by 2 round the block by default): the dead
/// zone spans 11.2 fine cells (5.6 base cells), the vacuum 45; its vacuum (0.28 m) closes
/// inside the 0.6 m domain, a 0.12 m wide block's (0.63 m) does not.
#[test]
fn a_coarse_short_domain_warns() {
    let s = parse_scenario(&serde_json::json!({
        "domain": {"length_m": 0.6, "width_m": 0.2, "cells_x": 48, "cells_y": 16},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08}],
        "schedule": {"end_time_s": 1.5, "drain_start_s": null, "snapshot_interval_s": 0.25}
    }))
    .unwrap();
    let w = of_scenario(&s, &predict(&s.theory_input()));
    let dz = w
        .iter()
        .find(|w| w.code == Code::UnderResolvedDeadZone)
        .unwrap();
    assert!((dz.values["dead_zone_cells"] - 11.2).abs() < 0.1, "{dz:?}");
    assert_eq!(dz.pointer, "/domain");
    assert!(w.iter().any(|w| w.code == Code::UnderResolvedVacuum));
    assert!(!w.iter().any(|w| w.code == Code::OpenVacuum));
    let mut wide = s.clone();
    if let Obstacle::Rectangle { width_m, .. } = &mut wide.obstacles[0] {
        *width_m = 0.12;
    }
    let w = of_scenario(&wide, &predict(&wide.theory_input()));
    let open = w.iter().find(|w| w.code == Code::OpenVacuum).unwrap();
    assert!(open.values["closes_at_x_m"] > 0.6, "{open:?}");
}

#[test]
fn thin_inflow_and_small_obstacles_warn() {
    let mut s = Scenario {
        inflow: crate::scenario::InflowSpec::Thickness { thickness_m: 1e-3 },
        ..Default::default()
    };
    if let Obstacle::Rectangle { width_m, .. } = &mut s.obstacles[0] {
        *width_m = 1e-3;
    }
    let c = codes(&s);
    assert!(c.contains(&Code::ThinInflow), "{c:?}");
    let w = of_scenario(&s, &predict(&s.theory_input()));
    let small = w
        .iter()
        .find(|w| w.code == Code::ObstacleFinerThanCell)
        .unwrap();
    assert_eq!(small.pointer, "/obstacles/0/width_m");
}

#[test]
fn steadiness_reads_volume_and_dead_zone() {
    let flow = FlowDiagnostics {
        dead_zone_length_m: Some(0.07),
        vacuum_closed: Some(true),
        ..Default::default()
    };
    let input = |v2: f64, d1: f64| SteadinessInput {
        steady_time_s: 10.0,
        samples: [(9.0, 1.0, Some(d1)), (10.0, v2, Some(0.07))],
        inflow_flux_m3_s: 1.0,
    };
    assert!(of_steadiness(Some(input(1.01, 0.0699)), Some(&flow)).is_none());
    let filling = of_steadiness(Some(input(1.5, 0.0699)), Some(&flow)).unwrap();
    assert_eq!(filling.code, Code::NotSteady);
    assert!((filling.values["volume_change_share"] - 0.5).abs() < 1e-12);
    assert!(of_steadiness(Some(input(1.0, 0.05)), Some(&flow)).is_some());
    let unreached = FlowDiagnostics::default();
    assert!(of_steadiness(Some(input(1.0, 0.07)), Some(&unreached)).is_some());
}

#[test]
fn gci_above_ten_percent_warns() {
    let w = of_gci([("a", Some(0.66)), ("b", Some(0.02)), ("c", None)]);
    assert_eq!(w.len(), 1);
    assert_eq!(w[0].code, Code::HighGci);
    assert!(w[0].message.contains("66 %"), "{}", w[0].message);
}

#[test]
fn search_tolerance_against_the_cell() {
    let s = Scenario::default();
    let (_, dy) = s.domain.cell_size_m();
    assert!(of_search(&s, "/obstacles/0/width_m", dy / 2.0).is_some());
    assert!(of_search(&s, "/obstacles/0/width_m", dy * 2.0).is_none());
    assert!(of_search(&s, "/slope_deg", 1e-9).is_none());
}

#[test]
fn strict_turns_chosen_codes_into_problems() {
    let w = of_gci([("a", Some(0.5))]);
    assert_eq!(strict_problems(&w, None).len(), 1);
    assert_eq!(strict_problems(&w, Some(&[Code::ThinInflow])).len(), 0);
    assert!(
        strict_problems(&w, Some(&[Code::HighGci]))[0]
            .reason
            .starts_with("high_gci")
    );
}
