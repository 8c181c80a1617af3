use super::*;

const G: f64 = GRAVITY;

fn sand_input(deg: f64, froude: f64, w: Option<f64>) -> TheoryInput {
    let material = Material::MASONRY_SAND;
    let zeta = deg.to_radians();
    let h0 = material.flow_rule_thickness(zeta, froude);
    let u0 = froude * (G * h0 * zeta.cos()).sqrt();
    TheoryInput {
        material,
        zeta,
        h0,
        u0,
        froude,
        obstacle_width_m: w,
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn paper_values_at_32_degrees() {
    let p = predict(&sand_input(32.0, 0.77, Some(0.08)));
    assert!(close(p.h_stop_m, 1.68e-3, 5e-6), "h_stop = {}", p.h_stop_m);
    assert!(
        close(p.inflow_thickness_m, 4.36e-3, 5e-6),
        "h0 = {}",
        p.inflow_thickness_m
    );
    assert!(close(p.inflow_velocity_m_s, 0.1467, 1e-4));
    assert!(
        close(p.h_start_m, 31.26e-3, 1e-5),
        "h_start = {}",
        p.h_start_m
    );
    assert!(close(p.nu, 6.283e-4, 1e-6));
    assert!(close(p.mu_s, 0.620268, 1e-6));
    assert!(close(p.eta0, -1.2385, 1e-4));
    // Subcritical: no shock; h_stag = h0 (1 + Fr²/2) = 5.654 mm.
    assert_eq!(p.shock_thickness_m, None);
    assert_eq!(p.downstream_thickness_m, p.inflow_thickness_m);
    assert!(close(p.stagnation_thickness_m, 5.654e-3, 1e-6));
    // x_v = μ w² / (4 η0² h0) = 0.6249 · 0.0064 / (4 · 1.53387 · 4.361e-3) = 0.1495 m.
    let xv = p.vacuum_length_m.unwrap();
    assert!(close(xv, 0.149, 5e-4), "x_v = {xv}");
    // Dead zone from (7.18)–(7.23): w_eff = 9.98 cm, X_min = −10.25 cm, X_max = 3.0 mm,
    // L = 12.4 cm.
    assert!(close(p.effective_width_m.unwrap(), 0.09982, 1e-4));
    assert!(close(p.dead_zone_x_min_m.unwrap(), -0.10246, 1e-4));
    assert!(close(p.dead_zone_x_max_m.unwrap(), 0.002996, 1e-5));
    assert!(close(p.dead_zone_length_m.unwrap(), 0.12435, 1e-4));
}

#[test]
fn supercritical_case_at_35_degrees() {
    let p = predict(&sand_input(35.0, 2.35, Some(0.08)));
    assert!(close(p.inflow_thickness_m, 2.605e-3, 2e-6));
    assert!(close(p.inflow_velocity_m_s, 0.340, 1e-3));
    assert!(close(p.h_start_m, 1.469e-3, 1e-6));
    // Notes §6: via the shock and Bernoulli, h_stag = 8.33 mm.
    assert!(p.shock_thickness_m.unwrap() > p.inflow_thickness_m);
    assert!(
        close(p.stagnation_thickness_m, 8.33e-3, 1e-5),
        "{}",
        p.stagnation_thickness_m
    );
    assert!(p.dead_zone_length_m.unwrap() > 0.0);
}

#[test]
fn normal_shock_satisfies_jump_conditions() {
    let zeta = 35f64.to_radians();
    let gc = G * zeta.cos();
    for (h0, fr) in [(2.6e-3, 2.35), (1e-2, 1.01), (5e-3, 6.0)] {
        let u0 = fr * (gc * h0).sqrt();
        let (h1, u1) = normal_shock(h0, u0, fr).unwrap();
        // (7.13a) mass and (7.13b) momentum, relative to their magnitudes.
        let mass = (h1 * u1 - h0 * u0) / (h0 * u0);
        let mom0 = h0 * u0 * u0 + 0.5 * gc * h0 * h0;
        let mom1 = h1 * u1 * u1 + 0.5 * gc * h1 * h1;
        assert!(mass.abs() < 1e-14, "mass jump {mass}");
        assert!(
            ((mom1 - mom0) / mom0).abs() < 1e-14,
            "momentum jump {}",
            mom1 - mom0
        );
        // Downstream of the shock the flow is subcritical.
        assert!(u1 / (gc * h1).sqrt() < 1.0);
    }
    assert_eq!(normal_shock(1e-3, 0.1, 1.0), None);
    assert_eq!(normal_shock(1e-3, 0.05, 0.5), None);
}

#[test]
fn effective_width_hand_checked_at_32_degrees() {
    // μ = tan 32° = 0.624869, μ_S = tan 31.81° = 0.620268, cos 32° = 0.848048,
    // √(1/μ_S² − μ²) = √(2.599212 − 0.390462) = √2.208750 = 1.486187.
    // (7.18), h_stag = 5.6 mm: H = 6.6034 mm, w_eff = 0.08 + 2 · 6.6034e-3 · 1.486187 = 0.09963.
    // (7.18), h_stag = 1.68 mm: H = 1.9810 mm, w_eff = 0.08 + 2 · 1.9810e-3 · 1.486187 = 0.08589.
    // Figure 21 quotes 9.4 and 8.4 cm: those follow from the corner on the submerging plane,
    // w + 2 h_stag cos ζ · 1.486187 = 0.08 + 2 · 4.7491e-3 · 1.486187 = 0.09412 and
    // 0.08 + 2 · 1.4247e-3 · 1.486187 = 0.08423 (see `effective_width_fig21`).
    let z = 32f64.to_radians();
    let mu_s = Material::MASONRY_SAND.mu3();
    let printed = |h| effective_width(0.08, h, z, mu_s).unwrap();
    let fig21 = |h| effective_width_fig21(0.08, h, z, mu_s).unwrap();
    assert!(close(printed(5.6e-3), 0.09963, 1e-5), "{}", printed(5.6e-3));
    assert!(
        close(printed(1.68e-3), 0.08589, 1e-5),
        "{}",
        printed(1.68e-3)
    );
    assert!(close(fig21(5.6e-3), 0.094, 5e-4), "{}", fig21(5.6e-3));
    assert!(close(fig21(1.68e-3), 0.084, 5e-4), "{}", fig21(1.68e-3));
    // No submergence: the obstacle's own width.
    assert_eq!(printed(0.0), 0.08);
}

#[test]
fn dead_zone_hand_checked_case() {
    // ζ = 45° (μ = 1, cos ζ = 0.70710678), μ_S = 0.5, w = 0.1 m, h0 = 1 cm, Fr0 = 0.5.
    // u0 = 0.5 √(9.81 · 0.01 · 0.70710678) = 0.13168824 m/s (no shock).
    // h_stag (7.16) = h0 (1 + Fr²/2) = 0.01125 m; H_stag = 0.01125/0.70710678 = 0.01590990.
    // (7.18): √(1/μ_S² − μ²) = √3, w_eff = 0.1 + 2 · 0.01590990 · 1.7320508 = 0.15511352.
    // (7.22): X_max = μ H/(1 + μ²) = H/2 = 0.00795495.
    // (7.21): μ² − μ_S² = 0.75; discriminant 4 · 0.25 · H² + 0.75 · 0.25 · w_eff²
    //   = 2.53125e-4 + 0.1875 · 0.02406020 = 4.76441e-3, √ = 0.06902473;
    //   X_min = (2 · 0.01590990 − 0.06902473)/1.5 = −0.02480328.
    // (7.23): L = (0.00795495 + 0.02480328)/0.70710678 = 0.04632714 m.
    let material = Material {
        zeta1_deg: 20.0,
        zeta2_deg: 50.0,
        zeta3_deg: 0.5f64.atan().to_degrees(),
        ..Material::MASONRY_SAND
    };
    let zeta = 45f64.to_radians();
    let (h0, fr) = (0.01, 0.5);
    let u0 = fr * (G * h0 * zeta.cos()).sqrt();
    let p = predict(&TheoryInput {
        material,
        zeta,
        h0,
        u0,
        froude: fr,
        obstacle_width_m: Some(0.1),
    });
    assert!(close(u0, 0.13168824, 1e-8));
    assert!(close(p.stagnation_thickness_m, 0.01125, 1e-12));
    assert!(close(p.effective_width_m.unwrap(), 0.15511352, 1e-8));
    assert!(close(p.dead_zone_x_max_m.unwrap(), 0.00795495, 1e-8));
    assert!(close(p.dead_zone_x_min_m.unwrap(), -0.02480328, 1e-8));
    assert!(close(p.dead_zone_length_m.unwrap(), 0.04632714, 1e-8));
    // The tip lies on both the pile (7.17) and the submerging plane (7.19).
    let x = p.dead_zone_x_min_m.unwrap();
    let big_h = 0.01125 / zeta.cos();
    let pile = 0.5 * (x * x + (0.5 * p.effective_width_m.unwrap()).powi(2)).sqrt();
    assert!(close(pile, -x + big_h, 1e-12));
}

#[test]
fn no_dead_zone_prediction_below_static_angle() {
    // 31° < ζ3 = 31.81°: the maximal pile never meets the submerging plane upstream, and a
    // static layer never restarts (h_start infinite).
    let p = predict(&sand_input(31.0, 0.77, Some(0.08)));
    assert!(p.effective_width_m.is_some());
    assert_eq!(p.dead_zone_length_m, None);
    assert_eq!(p.dead_zone_x_min_m, None);
    assert!(p.h_start_m.is_infinite());
    // Predictions round-trip through JSON (h_start = ∞ is written as null).
    let json = serde_json::to_string(&p).unwrap();
    assert!(json.contains("\"h_start_m\":null"), "{json}");
    let back: Predictions = serde_json::from_str(&json).unwrap();
    assert!(back.h_start_m.is_infinite());
    assert!(close(
        back.stagnation_thickness_m,
        p.stagnation_thickness_m,
        1e-15
    ));
    assert_eq!(back.dead_zone_length_m, None);
}

#[test]
fn no_obstacle_means_no_obstacle_predictions() {
    let p = predict(&sand_input(35.0, 2.35, None));
    assert_eq!(p.effective_width_m, None);
    assert_eq!(p.dead_zone_length_m, None);
    assert_eq!(p.vacuum_length_m, None);
    assert!(p.stagnation_thickness_m > 0.0);
}

#[test]
fn vacuum_length_reference() {
    let m = Material::MASONRY_SAND;
    let z = 32f64.to_radians();
    let xv = vacuum_length(0.08, m.flow_rule_thickness(z, 0.77), z).unwrap();
    assert!(close(xv, 0.149, 5e-4), "x_v = {xv}");
    // Scales as w²/h0.
    let xv2 = vacuum_length(0.16, 2.0 * m.flow_rule_thickness(z, 0.77), z).unwrap();
    assert!(close(xv2, 2.0 * xv, 1e-12));
}
