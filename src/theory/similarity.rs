//! η0 of the lee-side similarity solution (8.6): ηH′ + (H²)″ = 0 with H(η0) = 0,
//! H′(η0) = −η0/2 and H → 1 as η → ∞, found by shooting on η0 with an adaptive
//! Dormand–Prince 5(4) integrator.
//!
//! Unknowns y = (H, G′) with G = H², so that the system is
//!   H′ = G′ / (2H),   G″ = −η H′ = −η G′ / (2H),
//! which is singular at H = 0. The integration therefore starts a small distance δ past η0
//! from the series H = s δ + c δ² + d δ³ + O(δ⁴), δ = η − η0. Substituting into (8.6):
//!   (H²)″ = 2s² + 12 s c δ + 12 (c² + 2 s d) δ² + …,
//!   η H′  = η0 s + (s + 2 c η0) δ + (2c + 3 d η0) δ² + …,
//! so order δ⁰: s (η0 + 2s) = 0 ⇒ s = −η0/2 (the kinematic condition);
//! order δ¹: 12 s c + s + 2 c η0 = 0 ⇒ c = −s/(2η0 + 12 s) = −1/8;
//! order δ²: 12 c² + 24 s d + 2c + 3 d η0 = 0 ⇒ d = −(12c² + 2c)/(24 s + 3 η0) = −1/(144 η0).
//!
//! The far-field value H∞(η0) = lim H is monotone in η0 (by the scaling symmetry
//! H_λ(η) = λ² H(η/λ) of (8.6), H∞(η0) = η0² H∞(−1)), and η0 is the root of H∞(η0) = 1.
//! The shooting does not use the symmetry; the tests check against it.

use std::sync::OnceLock;

type State = [f64; 2];

fn rhs(eta: f64, y: State) -> State {
    let dh = y[1] / (2.0 * y[0]);
    [dh, -eta * dh]
}

/// Series start a distance δ past η0: (H, G′ = 2 H H′).
fn series_start(eta0: f64, delta: f64) -> State {
    let s = -0.5 * eta0;
    let c = -s / (2.0 * eta0 + 12.0 * s);
    let d = -(12.0 * c * c + 2.0 * c) / (24.0 * s + 3.0 * eta0);
    let h = delta * (s + delta * (c + delta * d));
    let dh = s + delta * (2.0 * c + 3.0 * d * delta);
    [h, 2.0 * h * dh]
}

// Dormand–Prince 5(4) tableau.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order weights (= last row of A, FSAL) and 4th-order embedded weights.
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// One Dormand–Prince step: (5th-order solution, error estimate).
fn dp_step(x: f64, y: State, h: f64) -> (State, State) {
    let mut k = [[0.0; 2]; 7];
    for i in 0..7 {
        let mut yi = y;
        for (j, kj) in k.iter().enumerate().take(i) {
            for n in 0..2 {
                yi[n] += h * A[i][j] * kj[n];
            }
        }
        k[i] = rhs(x + C[i] * h, yi);
    }
    let mut y5 = y;
    let mut err = [0.0; 2];
    for i in 0..7 {
        for n in 0..2 {
            y5[n] += h * B5[i] * k[i][n];
            err[n] += h * (B5[i] - B4[i]) * k[i][n];
        }
    }
    (y5, err)
}

/// Integrates from (x0, y0) to x1 with relative/absolute tolerances; returns y(x1).
fn integrate(x0: f64, y0: State, x1: f64, rtol: f64, atol: f64) -> State {
    let (mut x, mut y) = (x0, y0);
    let mut h = (x1 - x0) * 1e-6;
    while x < x1 {
        h = h.min(x1 - x);
        let (y_new, err) = dp_step(x, y, h);
        let norm = err
            .iter()
            .zip(y.iter().zip(y_new.iter()))
            .map(|(e, (a, b))| (e / (atol + rtol * a.abs().max(b.abs()))).powi(2))
            .sum::<f64>()
            .sqrt()
            / std::f64::consts::SQRT_2;
        if norm <= 1.0 && y_new[0] > 0.0 {
            x += h;
            y = y_new;
            let factor = if norm > 0.0 {
                0.9 * norm.powf(-0.2)
            } else {
                5.0
            };
            h *= factor.clamp(0.2, 5.0);
        } else if norm <= 1.0 {
            // Stepped through H = 0: far too long a step near the singular start.
            h *= 0.2;
        } else {
            h *= (0.9 * norm.powf(-0.25)).clamp(0.2, 1.0);
        }
        if h.is_nan() || h <= 1e-14 * x1.abs().max(1.0) {
            // Cannot happen for the η0 range the shooting explores; stop rather than loop.
            break;
        }
    }
    y
}

/// H∞(η0): the far-field value of the solution of (8.6) that leaves H = 0 at η0 < 0 with
/// slope −η0/2. (8.6) has solutions with H → 1 only for η0 = [`eta0`].
pub fn similarity_far_field(eta0: f64) -> f64 {
    let scale = eta0.abs();
    let delta = 1e-5 * scale;
    let y0 = series_start(eta0, delta);
    // The solution scales with |η0| and approaches H∞ like exp(−η²/(4H∞)): by η = 15|η0|
    // the tail is below 1e-20.
    let y = integrate(eta0 + delta, y0, 15.0 * scale, 1e-13, 1e-16);
    y[0]
}

/// Shooting: the root of H∞(η0) − 1 on a bracket, by the Illinois variant of regula falsi.
fn shoot() -> f64 {
    let f = |e: f64| similarity_far_field(e) - 1.0;
    // H∞ grows as η0 becomes more negative.
    let (mut a, mut b) = (-2.0_f64, -0.5_f64);
    let (mut fa, mut fb) = (f(a), f(b));
    assert!(
        fa > 0.0 && fb < 0.0,
        "η0 bracket does not straddle the root"
    );
    let mut side = 0;
    for _ in 0..200 {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = f(c);
        if fc == 0.0 || (b - a).abs() < 1e-14 {
            return c;
        }
        if (fc > 0.0) == (fa > 0.0) {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
        if (b - a).abs() < 1e-13 {
            break;
        }
    }
    if fa.abs() < fb.abs() { a } else { b }
}

/// η0 of (8.6), computed once by shooting and cached (≈ −1.238494).
pub fn eta0() -> f64 {
    static ETA0: OnceLock<f64> = OnceLock::new();
    *ETA0.get_or_init(shoot)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eta0_matches_paper() {
        let e = eta0();
        assert!((e - (-1.2385)).abs() < 1e-4, "η0 = {e}");
        assert!((e - (-1.238494)).abs() < 1e-6, "η0 = {e}");
        assert!((similarity_far_field(e) - 1.0).abs() < 1e-10);
    }

    #[test]
    fn eta0_agrees_with_scaling_symmetry() {
        // H_λ(η) = λ² H(η/λ) ⇒ H∞(η0) = η0² H∞(−1); the root is −1/√H∞(−1).
        let h1 = similarity_far_field(-1.0);
        assert!((eta0() - (-1.0 / h1.sqrt())).abs() < 1e-9);
        assert!((similarity_far_field(-1.5) - 2.25 * h1).abs() < 1e-9);
    }

    #[test]
    fn series_satisfies_ode_to_third_order() {
        // Residual of ηH′ + (H²)″ for the truncated series is O(δ³).
        let e0: f64 = -1.3;
        let s = -0.5 * e0;
        let c = -s / (2.0 * e0 + 12.0 * s);
        assert!((c + 0.125).abs() < 1e-15, "c = −1/8 for any η0");
        let d = -1.0 / (144.0 * e0);
        for delta in [1e-2f64, 1e-3] {
            let h = s * delta + c * delta * delta + d * delta.powi(3);
            let dh = s + 2.0 * c * delta + 3.0 * d * delta * delta;
            let ddh = 2.0 * c + 6.0 * d * delta;
            let residual = (e0 + delta) * dh + 2.0 * dh * dh + 2.0 * h * ddh;
            assert!(
                residual.abs() < 5.0 * delta.powi(3),
                "δ = {delta}: {residual}"
            );
        }
    }

    #[test]
    fn start_distance_does_not_matter() {
        let e = eta0();
        let far = |delta: f64| {
            let y0 = series_start(e, delta);
            integrate(e + delta, y0, 15.0 * e.abs(), 1e-13, 1e-16)[0]
        };
        assert!((far(1e-3) - far(1e-6)).abs() < 1e-9);
    }
}
