//! The kernel's closed forms against the textbook formulas of `Material` (the oracle).

use super::*;
use crate::solver::material::Material;

/// The one-division thresholds equal the textbook formulas of `Material` (the oracle).
#[test]
fn thresholds_match_the_friction_law() {
    for m in [Material::MASONRY_SAND, Material::GLASS_BEADS] {
        let c = FrictionCoeffs::<f64>::of(&m);
        for h in [1e-5, 1e-4, 1.5e-3, 4e-3, 3e-2, 1.0] {
            for fr in [0.0, 0.01, 0.5 * m.beta_star, m.beta_star, 0.77, 2.35, 8.0] {
                let hs = 0.7 * h;
                let (mu_s, mu) = c.thresholds::<true>(h, fr, hs);
                assert!((mu - m.mu_moving(h, fr)).abs() < 1e-13, "h {h} Fr {fr}");
                assert!((mu_s - m.mu_static_max(hs)).abs() < 1e-13, "h {h}");
            }
        }
    }
}

#[test]
fn inv_thickness_is_one_over_h_above_eps_and_vanishes_at_zero() {
    let eps = 1e-5f64;
    for h in [1e-5, 1e-4, 1e-3, 0.1] {
        assert!((inv_thickness(h, eps * eps) * h - 1.0).abs() < 1e-15);
    }
    assert_eq!(inv_thickness(0.0, eps * eps), 0.0);
    // Below h_ε the velocity of a fixed momentum falls to zero with h (no blow-up).
    let w = inv_thickness(1e-7, eps * eps);
    assert!(w * 1e-7 < 2e-4 && w > 0.0);
}
