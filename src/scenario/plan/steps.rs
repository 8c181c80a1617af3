//! The time steps a scenario will take: the solver's own rule ([`StepLimits`]) at the inflow
//! state with safety factors for what the flow does near the obstacle, on each level of a
//! refined grid as the solver steps them (`solver::refine`).

use super::Scenario;
use crate::solver::config::StepLimits;
use crate::solver::material::GRAVITY;
use crate::solver::refine::{self, RATIO};

/// Wave speeds near the obstacle exceed the inflow's (the flow thickens there).
pub const WAVE_SPEED_SAFETY: f64 = 1.5;
/// Thickness near the obstacle relative to the inflow's, for the viscous time-step limit
/// (the paper's cases reach 3–4 h0 against the block).
pub const THICKENING: f64 = 4.0;

/// The time steps a scenario will take (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeSteps {
    /// The solver's limits at the thickened, faster inflow state.
    pub limits: StepLimits,
    /// The step before drainage: the smaller limit under `max_time_step_s`.
    pub dt_s: f64,
    /// The step from the drainage start on, also under `deposit_max_time_step_s`.
    pub deposit_dt_s: f64,
    /// A refinement patch's sub-steps per base step before drainage and from it on: two,
    /// or one where its own step allows the whole base step (a cap that binds on both
    /// levels, as the deposit cap does; `solver::refine`).
    pub patch_sub_steps: [usize; 2],
}

impl TimeSteps {
    /// The steps of a valid scenario: on a refined grid the base step is also at most
    /// twice the fine grid's (`solver::refine`), whose viscous limit is a quarter of the
    /// base grid's.
    pub fn of(s: &Scenario) -> TimeSteps {
        let (h0, u0, _) = s.inflow_state();
        let wave = WAVE_SPEED_SAFETY * (u0.abs() + (GRAVITY * h0 * s.zeta().cos()).sqrt());
        let (dx, dy) = s.domain.cell_size_m();
        let nu = s.material.material().nu(s.zeta());
        let at = |dx: f64, dy: f64| {
            StepLimits::new(s.numerics.cfl, dx, dy, [wave, wave], nu, THICKENING * h0)
        };
        let limits = at(dx, dy);
        let fine = (!s.refinement_patches().is_empty()).then(|| at(0.5 * dx, 0.5 * dy));
        let cap = s.numerics.max_time_step_s;
        let phase = |caps: [Option<f64>; 2]| {
            let base = limits.step_s(caps);
            let Some(fine) = fine.map(|f| f.step_s(caps)) else {
                return (base, RATIO);
            };
            let dt = base.min(refine::base_step_allowed_s(fine));
            (dt, refine::sub_steps(fine, dt))
        };
        let (dt_s, fed) = phase([cap, None]);
        let (deposit_dt_s, deposit) = phase([cap, s.numerics.deposit_max_time_step_s]);
        TimeSteps {
            limits,
            dt_s,
            deposit_dt_s,
            patch_sub_steps: [fed, deposit],
        }
    }

    /// Steps before the drainage and from it on to `end_time_s` (where a deposit cap
    /// binds, it sets the deposit phase's cost).
    pub fn phase_steps(&self, s: &Scenario) -> [f64; 2] {
        let deposit = deposit_phase_s(s);
        [
            (s.schedule.end_time_s - deposit) / self.dt_s,
            deposit / self.deposit_dt_s,
        ]
    }

    /// Steps to `end_time_s`.
    pub fn steps_to_end(&self, s: &Scenario) -> f64 {
        self.phase_steps(s).iter().sum()
    }
}

/// Duration of the deposit phase (s): from the drainage start to the end.
pub(super) fn deposit_phase_s(s: &Scenario) -> f64 {
    let end = s.schedule.end_time_s;
    s.schedule
        .drain_start_s
        .map_or(0.0, |start| (end - start).max(0.0))
}
