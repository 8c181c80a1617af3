//! The corners of the custom-material box of `MATERIAL_BOUNDS`: every scenario validation
//! accepts with a corner material must run 20 solver steps (f32, the product's precision)
//! with finite, non-negative fields and speeds a correct solution could reach. A corner that
//! fails means a bound is too wide or the scheme is unstable there (a kilometre-thick inflow
//! beside a precursor cell once gave 1e6 m/s through the face viscous stress, and a face
//! thickness near zero beside the block 4699 m/s through KT's diffusion speed).
//!
//! Each corner runs at slopes 5 %, 50 % and 95 % of the way from ζ1 to ζ2, at inflow Froude
//! numbers 0.1 and 10, from the precursor and from the uniform inflow state, with every face
//! flux, CFL-limited,
//! on a 16 × 8 grid of 1 cm cells around a small block. (Slopes within a hair of ζ1 are a
//! matter of the slope, not of the material: h_stop and ν diverge there for any material.)

use chuteflow::scenario::validate::{MATERIAL_BOUNDS, MIN_ZETA_GAP_DEG, MaterialBound};
use chuteflow::scenario::{Scenario, parse_scenario};
use chuteflow::solver::Solver;
use chuteflow::solver::material::{GRAVITY, Material};
use serde_json::{Value, json};

/// The bound's end, or the closest value inside it where the end is excluded.
fn end(b: &MaterialBound, at_max: bool) -> f64 {
    match (at_max, b.exclusive_min, b.exclusive_max) {
        (false, true, _) => b.min.next_up(),
        (false, false, _) => b.min,
        (true, _, true) => b.max.next_down(),
        (true, _, false) => b.max,
    }
}

fn bound(field: &str) -> &'static MaterialBound {
    MATERIAL_BOUNDS.iter().find(|b| b.field == field).unwrap()
}

/// (ζ1, ζ2, ζ3) at the corners of the angle box: the narrowest window at the bottom and at
/// the top, the widest window, each with ζ3 just above ζ1 and just below ζ2.
fn angle_corners() -> Vec<[f64; 3]> {
    let lo = end(bound("zeta1_deg"), false);
    let hi = end(bound("zeta2_deg"), true);
    let windows = [
        (lo, lo + MIN_ZETA_GAP_DEG),
        (hi - MIN_ZETA_GAP_DEG, hi),
        (lo, hi),
    ];
    windows
        .into_iter()
        .flat_map(|(z1, z2)| [[z1, z2, z1.next_up()], [z1, z2, z2.next_down()]])
        .collect()
}

/// The six other fields at every combination of their ends (2⁶ materials per angle corner).
fn corners() -> Vec<Material> {
    let others = &MATERIAL_BOUNDS[3..];
    let mut out = Vec::new();
    for [z1, z2, z3] in angle_corners() {
        for bits in 0..1u32 << others.len() {
            let mut m = serde_json::to_value(Material::MASONRY_SAND).unwrap();
            m["zeta1_deg"] = json!(z1);
            m["zeta2_deg"] = json!(z2);
            m["zeta3_deg"] = json!(z3);
            for (k, b) in others.iter().enumerate() {
                m[b.field] = json!(end(b, bits >> k & 1 == 1));
            }
            out.push(serde_json::from_value(m).unwrap());
        }
    }
    out
}

/// A 16 × 8 scenario (1 cm cells, one small block) on `slope_deg` with `material`.
fn scenario(material: &Material, slope_deg: f64, froude: f64, initial: &str) -> Value {
    json!({
        "name": "corner",
        "slope_deg": slope_deg,
        "material": material,
        "inflow": {"froude": froude},
        "domain": {"length_m": 0.16, "width_m": 0.08, "cells_x": 16, "cells_y": 8},
        "obstacles": [
            {"type": "rectangle", "front_x_m": 0.08, "center_y_m": 0.0, "length_m": 0.02, "width_m": 0.02}
        ],
        "schedule": {"end_time_s": 1.0, "drain_start_s": null, "snapshot_interval_s": 0.5},
        "initial": {"type": initial},
        "numerics": {"max_time_step_s": null}
    })
}

/// The largest speed a correct solution can reach in its first steps, with room for the
/// scheme's overshoot: twice the inflow's u0 + 2 c0 (the front of a dam break into a dry bed,
/// Ritter) plus what gravity along the slope adds by `t_s`.
fn speed_bound_m_s(s: &Scenario, t_s: f64) -> f64 {
    let (h0, u0, _) = s.inflow_state();
    let c0 = (GRAVITY * s.zeta().cos() * h0).sqrt();
    2.0 * (u0 + 2.0 * c0) + GRAVITY * s.zeta().sin() * t_s
}

/// Why 20 steps of `s` fail, if they do; else the largest speed reached over its bound.
fn run(s: &Scenario) -> Result<f64, String> {
    let mut solver = Solver::<f32>::new(&s.solver_config()).map_err(|e| format!("set-up: {e}"))?;
    solver.run_steps(20).map_err(|e| e.to_string())?;
    let f = solver.fields();
    let bad = f.h.iter().any(|h| !(h.is_finite() && *h >= 0.0))
        || f.u.iter().chain(&f.v).any(|x| !x.is_finite());
    if bad || !solver.mass_budget().in_domain_m3.is_finite() {
        return Err("non-finite fields after 20 steps".into());
    }
    // Not in cells thinner than the precursor (the lee of the block empties), where the
    // desingularised velocity of a vanishing layer means nothing.
    let layer = s.numerics.precursor_thickness_m;
    let cells = f.h.iter().zip(f.u.iter().zip(&f.v));
    let speed = cells
        .filter(|(h, _)| f64::from(**h) >= layer)
        .map(|(_, (u, v))| f64::from(u.hypot(*v)))
        .fold(0.0, f64::max);
    Ok(speed / speed_bound_m_s(s, solver.time_s()))
}

/// Every corner with every face flux, since the fluxes differ most where the inflow meets
/// the precursor.
#[test]
fn every_accepted_corner_runs_20_finite_bounded_steps() {
    let mut accepted = 0;
    let mut failures = Vec::new();
    let mut worst: f64 = 0.0;
    let materials = corners();
    for m in &materials {
        let mut runs = 0;
        for frac in [0.05, 0.5, 0.95] {
            let slope = m.zeta1_deg + frac * (m.zeta2_deg - m.zeta1_deg);
            for (froude, initial, flux) in cases() {
                let mut json = scenario(m, slope, froude, initial);
                json["numerics"]["flux"] = json!(flux);
                // The precursor must be thinner than the inflow; keep it so.
                let unchecked: Scenario = serde_json::from_value(json.clone()).unwrap();
                let (h0, _, _) = unchecked.inflow_state();
                json["numerics"]["precursor_thickness_m"] = json!((h0 / 10.0).min(1e-4));
                let Ok(s) = parse_scenario(&json) else {
                    continue;
                };
                runs += 1;
                let why = match run(&s) {
                    Ok(ratio) if ratio <= 1.0 => {
                        worst = worst.max(ratio);
                        continue;
                    }
                    Ok(ratio) => format!("speed {ratio:.2} times its bound after 20 steps"),
                    Err(why) => why,
                };
                failures.push(format!(
                    "{why}: slope {slope}°, Fr {froude}, {initial}, {flux}, {m:?}"
                ));
            }
        }
        assert!(runs > 0, "validation accepts no slope for corner {m:?}");
        accepted += runs;
    }
    assert!(
        failures.is_empty(),
        "{} of {accepted} accepted corner runs failed, e.g.\n{}",
        failures.len(),
        failures[..failures.len().min(12)].join("\n")
    );
    assert!(materials.len() >= 6 * 64, "{}", materials.len());
    eprintln!("{accepted} corner runs; the fastest reached {worst:.3} of its speed bound");
}

/// (inflow Froude number, initial state, face flux) of every run at one corner and slope.
fn cases() -> impl Iterator<Item = (f64, &'static str, &'static str)> {
    let fluxes = [
        "kurganov_tadmor",
        "central_upwind",
        "central_upwind_contact",
    ];
    [0.1, 10.0].into_iter().flat_map(move |froude| {
        ["precursor", "uniform_flow"]
            .into_iter()
            .flat_map(move |initial| fluxes.map(|flux| (froude, initial, flux)))
    })
}

#[test]
fn the_presets_lie_inside_the_box() {
    for m in [Material::MASONRY_SAND, Material::GLASS_BEADS] {
        for b in &MATERIAL_BOUNDS {
            assert!(b.contains((b.get)(&m)), "{} of {m:?}", b.field);
        }
        assert!(m.zeta2_deg - m.zeta1_deg >= MIN_ZETA_GAP_DEG);
        let custom = json!({"material": m, "slope_deg": 0.5 * (m.zeta1_deg + m.zeta2_deg)});
        parse_scenario(&custom).unwrap();
    }
}
