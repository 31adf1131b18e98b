//! `biped crosscheck --probe N`: is each engine's verdict firm, or does a
//! perturbation far below anything a real robot is built to decide it?
//!
//! A walk at the edge of falling can meet every step-convergence test and
//! still be a coin flip: the servo sweep's one converged disagreement (slope
//! 8, 4 s per step, no backlash) falls in 25 of 40 MuJoCo runs under a start
//! pose off by at most 0.01 deg per joint, and in none of 40 in rapier
//! (docs/crosscheck.md). The probe runs the scenario `N` times per engine with
//! such an error (uniform in `+-amplitude` on every joint, seeds `0..N`, the
//! same robots in both engines) and calls an engine's verdict **firm** when
//! all `N` agree with each other, **marginal** otherwise. Two marginal or
//! disagreeing-but-firm engines are then told apart: a firm disagreement is a
//! model difference; a marginal one is a question for P(fall) over perturbed
//! robots (`biped robustness --engine both`), not for one run.

use crate::scenario::Scenario;
use crate::scenario::uncertainty::{uncertainty_file, use_uncertainty_file};
use crate::sweep::Engine;
use biped_gait::Plan;
use biped_model::Robot;
use rayon::prelude::*;
use serde::Serialize;

/// The default amplitude of the probe's start-pose error (deg per joint).
pub const PROBE_AMPLITUDE_DEG: f64 = 0.01;

/// One engine's probe.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EngineProbe {
    /// Runs.
    pub runs: usize,
    /// Of those, the ones that fell.
    pub fell: usize,
    /// Of those, numerical failures (counted apart from falls).
    pub numerical_failures: usize,
    /// The fall times (s into the walk), sorted.
    pub fall_times_s: Vec<f64>,
    /// Every run the same verdict (and no numerical failure).
    pub firm: bool,
}

/// Whether `fell` falls of `runs` (none numerical) is one verdict.
pub fn firm(fell: usize, runs: usize, numerical_failures: usize) -> bool {
    runs > 0 && numerical_failures == 0 && (fell == 0 || fell == runs)
}

impl EngineProbe {
    /// The probe of these outcomes (`Some(t)`: fell at `t`; `None`: did not;
    /// `Err`: a numerical failure or another error, named).
    pub fn of(outcomes: &[Result<Option<f64>, String>]) -> Self {
        let mut fall_times_s: Vec<f64> = outcomes.iter().filter_map(|o| o.clone().ok().flatten()).collect();
        fall_times_s.sort_by(f64::total_cmp);
        let numerical_failures = outcomes.iter().filter(|o| o.is_err()).count();
        let fell = fall_times_s.len();
        EngineProbe {
            runs: outcomes.len(),
            fell,
            numerical_failures,
            fall_times_s,
            firm: firm(fell, outcomes.len(), numerical_failures),
        }
    }

    /// One line for the terminal.
    pub fn line(&self) -> String {
        let times = match (self.fall_times_s.first(), self.fall_times_s.last()) {
            (Some(a), Some(b)) => format!(" ({a:.2}-{b:.2} s)"),
            _ => String::new(),
        };
        let blown = if self.numerical_failures > 0 {
            format!(", {} numerical failures", self.numerical_failures)
        } else {
            String::new()
        };
        format!("{} of {} fall{times}{blown}", self.fell, self.runs)
    }
}

/// Runs the probe in `engine`: `n` runs of `scenario` (its plan `plan`, robot
/// `robot`), each with a start-pose error uniform in `+-amplitude_deg` per
/// joint (sample `i` of seed 0). `own` is the scenario file's
/// `[perturbation]` table, kept under the probe's error.
pub fn run(
    engine: Engine,
    scenario: &Scenario,
    own: Option<&std::collections::BTreeMap<String, toml::Value>>,
    robot: &Robot,
    plan: &Plan,
    n: usize,
    amplitude_deg: f64,
) -> Result<EngineProbe, String> {
    if !(amplitude_deg.is_finite() && amplitude_deg > 0.0 && amplitude_deg <= 1.0) {
        return Err(format!("--probe-deg {amplitude_deg}: expected 0 < deg <= 1 (a probe, not an uncertainty)"));
    }
    let text = format!("[uncertainty]\nstart_pose_error_deg = {{ min = {}, max = {amplitude_deg} }}\n", -amplitude_deg);
    let table = uncertainty_file("--probe", &text).map_err(|e| e.to_string())?;
    let mut probed = scenario.clone();
    use_uncertainty_file(&mut probed, "--probe", &table).map_err(|e| e.to_string())?;
    let outcomes: Vec<Result<Option<f64>, String>> = (0..n)
        .into_par_iter()
        .map(|i| {
            let origin = format!("{} probe {i}", scenario.source);
            let physics = crate::robustness::sample_physics(&probed, own, 0, i, &origin)?;
            let run = crate::sweep::simulate_in(engine, robot, plan, &physics)?;
            if run.report.numerical_failure {
                Err(format!("{origin}: numerical failure"))
            } else {
                Ok(run.report.fall_time_s.filter(|_| run.report.fell))
            }
        })
        .collect();
    Ok(EngineProbe::of(&outcomes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_verdict_is_firm_only_when_every_run_gives_it() {
        assert!(firm(0, 8, 0) && firm(8, 8, 0));
        assert!(!firm(1, 8, 0) && !firm(7, 8, 0));
        assert!(!firm(0, 8, 1), "a numerical failure is no verdict");
        assert!(!firm(0, 0, 0), "no run, no verdict");
        let p = EngineProbe::of(&[Ok(Some(7.4)), Ok(None), Ok(Some(5.9))]);
        assert_eq!((p.fell, p.runs, p.firm), (2, 3, false));
        assert_eq!(p.fall_times_s, [5.9, 7.4]);
        assert_eq!(p.line(), "2 of 3 fall (5.90-7.40 s)");
        let q = EngineProbe::of(&[Ok(None), Err("blew up".into())]);
        assert_eq!((q.numerical_failures, q.firm), (1, false));
        assert_eq!(q.line(), "0 of 2 fall, 1 numerical failures");
    }
}
