//! The convergence arithmetic against values whose answer is known.

use super::*;

/// f(Δ) = f0 + C Δ^p on cells Δ = h, 2h, 4h, finest first.
fn synthetic(f0: f64, c: f64, h: f64, p: f64) -> Vec<Option<f64>> {
    (0..3)
        .map(|k| Some(f0 + c * (h * 2f64.powi(k)).powf(p)))
        .collect()
}

#[test]
fn recovers_order_and_limit_of_first_and_second_order_series() {
    for (p, c) in [(1.0, 0.3), (2.0, -40.0), (1.0, -2.5), (2.0, 7.0)] {
        let f0 = 0.5;
        let m = MetricConvergence::assess(&synthetic(f0, c, 0.01, p));
        assert_eq!(m.status, ConvergenceStatus::Monotone, "{m:?}");
        let observed = m.observed_order.unwrap();
        assert!((observed - p).abs() < 1e-12, "p = {p}: observed {observed}");
        assert_eq!(m.order, m.observed_order);
        let ext = m.extrapolated.unwrap();
        assert!((ext - f0).abs() < 1e-12, "p = {p}: extrapolated {ext}");
        // GCI = 1.25 |f1 - f2| / |f1| / (2^p - 1) = 1.25 |C| h^p / |f1|.
        let f1 = m.values[0].unwrap();
        let expected = 1.25 * c.abs() * 0.01f64.powf(p) / f1.abs();
        assert!((m.gci_fine.unwrap() - expected).abs() < 1e-12, "{m:?}");
        assert_eq!(m.safety_factor, 1.25);
        assert_eq!(m.reason, None);
    }
}

/// Worked by hand: f1 = 1.00, f2 = 0.96, f3 = 0.80. f2 − f1 = −0.04, f3 − f2 = −0.16,
/// ratio 4, so p = ln 4 / ln 2 = 2; r^p − 1 = 3; f_ext = 1 + 0.04/3 = 1.013 333…;
/// GCI_fine = 1.25 × 0.04 / 1.00 / 3 = 0.016 666… (1.67 %).
#[test]
fn hand_worked_three_grid_example() {
    let m = MetricConvergence::assess(&[Some(1.00), Some(0.96), Some(0.80)]);
    assert_eq!(m.status, ConvergenceStatus::Monotone);
    assert!((m.observed_order.unwrap() - 2.0).abs() < 1e-12, "{m:?}");
    assert!(
        (m.extrapolated.unwrap() - (1.0 + 0.04 / 3.0)).abs() < 1e-12,
        "{m:?}"
    );
    assert!((m.gci_fine.unwrap() - 0.05 / 3.0).abs() < 1e-12, "{m:?}");
}

#[test]
fn oscillatory_values_have_no_order() {
    let m = MetricConvergence::assess(&[Some(1.0), Some(0.9), Some(1.05)]);
    assert_eq!(m.status, ConvergenceStatus::Oscillatory);
    assert_eq!(
        (m.observed_order, m.order, m.extrapolated, m.gci_fine),
        (None, None, None, None)
    );
    assert!(m.reason.unwrap().contains("change sign"));
}

#[test]
fn equal_values_are_converged_and_partial_agreement_indeterminate() {
    let m = MetricConvergence::assess(&[Some(0.25), Some(0.25), Some(0.25)]);
    assert_eq!(m.status, ConvergenceStatus::Converged);
    assert_eq!((m.order, m.extrapolated, m.gci_fine), (None, None, None));
    assert!(m.reason.is_some());
    let m = MetricConvergence::assess(&[Some(0.25), Some(0.25), Some(0.2)]);
    assert_eq!(m.status, ConvergenceStatus::Indeterminate);
    assert_eq!((m.order, m.extrapolated, m.gci_fine), (None, None, None));
    let m = MetricConvergence::assess(&[Some(0.25), Some(0.25)]);
    assert_eq!(m.status, ConvergenceStatus::Converged);
}

#[test]
fn growing_differences_are_divergent() {
    let m = MetricConvergence::assess(&[Some(1.0), Some(0.8), Some(0.7)]);
    assert_eq!(m.status, ConvergenceStatus::Divergent);
    assert_eq!((m.order, m.extrapolated, m.gci_fine), (None, None, None));
}

/// Two grids: the formal order 2 and Fs = 3. f1 = 1.00, f2 = 0.97: f_ext = 1 + 0.03/3 =
/// 1.01; GCI = 3 × 0.03 / 3 = 0.03.
#[test]
fn two_grids_assume_the_formal_order() {
    let m = MetricConvergence::assess(&[Some(1.00), Some(0.97)]);
    assert_eq!(m.status, ConvergenceStatus::AssumedOrder);
    assert_eq!((m.observed_order, m.order), (None, Some(2.0)));
    assert_eq!(m.safety_factor, 3.0);
    assert!((m.extrapolated.unwrap() - 1.01).abs() < 1e-12, "{m:?}");
    assert!((m.gci_fine.unwrap() - 0.03).abs() < 1e-12, "{m:?}");
    assert!(m.reason.unwrap().contains("formal order"));
}

#[test]
fn a_missing_value_leaves_the_entry_empty_with_the_reason() {
    let m = MetricConvergence::assess(&[Some(0.1), None, Some(0.05)]);
    assert_eq!(m.status, ConvergenceStatus::Missing);
    assert_eq!(m.values, vec![Some(0.1), None, Some(0.05)]);
    assert_eq!((m.order, m.extrapolated, m.gci_fine), (None, None, None));
    assert!(m.reason.unwrap().contains("grid 1"));
}

#[test]
fn a_zero_fine_value_has_no_relative_gci() {
    let m = MetricConvergence::assess(&[Some(0.0), Some(0.1), Some(0.5)]);
    assert_eq!(m.status, ConvergenceStatus::Monotone);
    assert!(m.extrapolated.is_some() && m.gci_fine.is_none());
    assert!(m.reason.unwrap().contains("relative GCI"));
}
