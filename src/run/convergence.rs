//! Grid convergence of one result quantity: the observed order, the Richardson-extrapolated
//! value and the grid convergence index (GCI) from its values on two or three grids, each
//! coarser than the last by the ratio r = 2.
//!
//! The procedure is Roache's (P. J. Roache 1994, "Perspective: a method for uniform
//! reporting of grid refinement studies", J. Fluids Eng. 116, 405–413) as the ASME
//! guideline states it (I. B. Celik et al. 2008, "Procedure for estimation and reporting of
//! uncertainty due to discretization in CFD applications", J. Fluids Eng. 130, 078001),
//! specialised to a constant ratio, so that no fixed-point iteration is needed. With f1 the
//! finest grid's value, f2 and f3 the coarser ones:
//!
//! * observed order p = ln((f3 − f2)/(f2 − f1)) / ln r;
//! * extrapolated value f_ext = f1 + (f1 − f2)/(r^p − 1);
//! * GCI_fine = Fs |(f1 − f2)/f1| / (r^p − 1), with the safety factor Fs = 1.25 for three
//!   grids. The fine value's uncertainty band is f1 ± GCI_fine |f1|.
//!
//! Convergence is monotone when both differences have the same sign and shrink under
//! refinement (p > 0); oscillatory when they have opposite signs ((f3 − f2)(f2 − f1) < 0);
//! then p, f_ext and the GCI are not defined and are reported as `null`, with the reason.
//! With two grids there is no observed order: the scheme's formal order p = 2 (the
//! second-order MUSCL/SSP-RK2 finite-volume scheme) is assumed, with Roache's safety factor
//! Fs = 3 for two-grid studies.

use serde::{Deserialize, Serialize};

/// Ratio of the cell sizes of successive grids.
pub const REFINEMENT_RATIO: f64 = 2.0;
/// The scheme's formal order of accuracy, assumed when only two grids are available.
pub const FORMAL_ORDER: f64 = 2.0;
/// Roache's safety factor when the order is observed on three grids.
pub const SAFETY_FACTOR_THREE_GRIDS: f64 = 1.25;
/// Roache's safety factor for two grids (the order is assumed, not observed).
pub const SAFETY_FACTOR_TWO_GRIDS: f64 = 3.0;

/// How the values behave under refinement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConvergenceStatus {
    /// Three grids, differences of one sign shrinking under refinement: p is observed.
    Monotone,
    /// Two grids: the formal order is assumed.
    AssumedOrder,
    /// The differences change sign: no order, no extrapolation.
    Oscillatory,
    /// Differences of one sign that do not shrink under refinement (p ≤ 0).
    Divergent,
    /// The values agree on every grid: no discretisation error shows.
    Converged,
    /// One difference is zero and the other not: the order is undefined.
    Indeterminate,
    /// The quantity has no value on some grid (e.g. no dead zone formed there).
    Missing,
}

/// One grid of a convergence study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LevelResult {
    pub cells_x: usize,
    pub cells_y: usize,
    /// Cell size along x and y (m).
    pub dx_m: f64,
    pub dy_m: f64,
    pub steps: u64,
    /// Wall time of this grid's run (s; the fine grid's includes time before a resume).
    pub wall_time_s: f64,
}

/// The four quantities whose grid uncertainty is reported, named as in the `steady` and
/// `deposit` groups they come from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceMetrics {
    /// `steady.dead_zone_length_m`.
    pub dead_zone_length_m: MetricConvergence,
    /// `steady.vacuum_length_m`.
    pub vacuum_length_m: MetricConvergence,
    /// `steady.stagnation_thickness_m`.
    pub stagnation_thickness_m: MetricConvergence,
    /// `deposit.far_field_thickness_m`.
    pub far_field_thickness_m: MetricConvergence,
}

/// What one obstacle carries and how high the flow runs up it, named as in its `loads`
/// entry: the barrier's design loads, with the same procedure as [`ConvergenceMetrics`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObstacleConvergence {
    /// The obstacle's index in the scenario (that of its `loads` entry).
    pub index: usize,
    /// `loads[k].force_x_n`: the steady downslope force (N).
    pub force_x_n: MetricConvergence,
    /// The steady force's magnitude |(force_x_n, force_y_n)| (N).
    pub force_magnitude_n: MetricConvergence,
    /// `loads[k].peak_force_x_n`: the largest downslope force over the run (N).
    pub peak_force_x_n: MetricConvergence,
    /// `loads[k].max_run_up_m`: the largest thickness beside the obstacle's faces (m).
    pub max_run_up_m: MetricConvergence,
}

impl ObstacleConvergence {
    /// The quantities with their member names, in field order.
    pub fn quantities(&self) -> [(&'static str, &MetricConvergence); 4] {
        [
            ("force_x_n", &self.force_x_n),
            ("force_magnitude_n", &self.force_magnitude_n),
            ("peak_force_x_n", &self.peak_force_x_n),
            ("max_run_up_m", &self.max_run_up_m),
        ]
    }
}

/// The `convergence` result group.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Convergence {
    /// Cell-size ratio of successive grids (2).
    pub refinement_ratio: f64,
    /// The grids, finest (the scenario's own) first.
    pub levels: Vec<LevelResult>,
    pub metrics: ConvergenceMetrics,
    /// One entry per obstacle, scenario order (empty in results stored before the loads had
    /// an uncertainty, and without obstacles).
    #[serde(default)]
    pub obstacles: Vec<ObstacleConvergence>,
}

impl Convergence {
    /// Every assessed quantity by its result name, the four metrics first
    /// (`steady.dead_zone_length_m`, …, `deposit.far_field_thickness_m`), then each
    /// obstacle's (`loads.k.force_x_n`, …): the names the `high_gci` warning gives.
    pub fn named(&self) -> Vec<(String, &MetricConvergence)> {
        let m = &self.metrics;
        let metrics = [
            ("steady.dead_zone_length_m", &m.dead_zone_length_m),
            ("steady.vacuum_length_m", &m.vacuum_length_m),
            ("steady.stagnation_thickness_m", &m.stagnation_thickness_m),
            ("deposit.far_field_thickness_m", &m.far_field_thickness_m),
        ]
        .map(|(name, c)| (name.to_string(), c));
        let obstacles = self.obstacles.iter().flat_map(|o| {
            o.quantities()
                .map(|(name, c)| (format!("loads.{}.{name}", o.index), c))
        });
        metrics.into_iter().chain(obstacles).collect()
    }
}

/// The `convergence` entry of one quantity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricConvergence {
    /// The value on each grid, finest first (`null` where the quantity is undefined).
    pub values: Vec<Option<f64>>,
    /// The order observed on three grids; `null` with two grids or without monotone
    /// convergence.
    pub observed_order: Option<f64>,
    /// The order used for the extrapolation and the GCI: observed (three grids) or the
    /// formal order 2 (two grids); `null` when none applies.
    pub order: Option<f64>,
    /// The Richardson-extrapolated value (the grid-independent estimate).
    pub extrapolated: Option<f64>,
    /// The fine grid's grid convergence index: a relative uncertainty (0.05 = 5 %).
    pub gci_fine: Option<f64>,
    /// Fs of the GCI: 1.25 with three grids, 3 with two.
    pub safety_factor: f64,
    pub status: ConvergenceStatus,
    /// Why `order`, `extrapolated` or `gci_fine` are `null`, or what was assumed.
    pub reason: Option<String>,
}

impl MetricConvergence {
    /// The assessment of `values` on two or three grids, finest first, each coarser than
    /// the last by [`REFINEMENT_RATIO`].
    pub fn assess(values: &[Option<f64>]) -> MetricConvergence {
        assert!(
            (2..=3).contains(&values.len()),
            "a convergence study needs 2 or 3 grids, got {}",
            values.len()
        );
        let three = values.len() == 3;
        let safety_factor = if three {
            SAFETY_FACTOR_THREE_GRIDS
        } else {
            SAFETY_FACTOR_TWO_GRIDS
        };
        let base = MetricConvergence {
            values: values.to_vec(),
            observed_order: None,
            order: None,
            extrapolated: None,
            gci_fine: None,
            safety_factor,
            status: ConvergenceStatus::Missing,
            reason: None,
        };
        if let Some(k) = values.iter().position(|v| v.is_none_or(|x| !x.is_finite())) {
            return base.unresolved(
                ConvergenceStatus::Missing,
                format!("no value on grid {k} (0 = finest): the quantity is undefined there"),
            );
        }
        let f: Vec<f64> = values.iter().flatten().copied().collect();
        let d21 = f[1] - f[0];
        if !three {
            if d21 == 0.0 {
                let why = "the values agree on both grids: no discretisation error shows";
                return base.unresolved(ConvergenceStatus::Converged, why.into());
            }
            let assumed = format!(
                "two grids give no observed order: the scheme's formal order {FORMAL_ORDER} is \
                 assumed, with Fs = {SAFETY_FACTOR_TWO_GRIDS}"
            );
            return base.with_order(FORMAL_ORDER, ConvergenceStatus::AssumedOrder, Some(assumed));
        }
        let d32 = f[2] - f[1];
        let (status, reason) = match (d21 == 0.0, d32 == 0.0) {
            (true, true) => (
                ConvergenceStatus::Converged,
                "the values agree on all three grids: no discretisation error shows at this resolution",
            ),
            (true, false) | (false, true) => (
                ConvergenceStatus::Indeterminate,
                "one of the differences between successive grids is zero and the other is not: the order is undefined",
            ),
            _ if d21 * d32 < 0.0 => (
                ConvergenceStatus::Oscillatory,
                "the differences between successive grids change sign (oscillatory convergence): no order or extrapolation",
            ),
            _ if d21.abs() >= d32.abs() => (
                ConvergenceStatus::Divergent,
                "the differences between successive grids do not shrink under refinement (observed order <= 0): not in the asymptotic range",
            ),
            _ => {
                let p = (d32 / d21).ln() / REFINEMENT_RATIO.ln();
                let mut m = base.with_order(p, ConvergenceStatus::Monotone, None);
                m.observed_order = Some(p);
                return m;
            }
        };
        base.unresolved(status, reason.into())
    }

    fn unresolved(self, status: ConvergenceStatus, reason: String) -> MetricConvergence {
        MetricConvergence {
            status,
            reason: Some(reason),
            ..self
        }
    }

    /// Richardson extrapolation and the GCI at order `p` (> 0) from the two finest values.
    fn with_order(
        self,
        p: f64,
        status: ConvergenceStatus,
        reason: Option<String>,
    ) -> MetricConvergence {
        let (f1, f2) = (self.values[0].unwrap_or(0.0), self.values[1].unwrap_or(0.0));
        let denominator = REFINEMENT_RATIO.powf(p) - 1.0;
        let gci = (f1 != 0.0).then(|| self.safety_factor * ((f1 - f2) / f1).abs() / denominator);
        let reason = match (reason, gci) {
            (r, Some(_)) => r,
            (Some(r), None) => Some(format!(
                "{r}; the fine value is 0, so a relative GCI is undefined"
            )),
            (None, None) => Some("the fine value is 0, so a relative GCI is undefined".into()),
        };
        MetricConvergence {
            order: Some(p),
            extrapolated: Some(f1 + (f1 - f2) / denominator),
            gci_fine: gci,
            status,
            reason,
            ..self
        }
    }
}

#[cfg(test)]
mod tests;
