//! Verdicts that converge in the time step (`biped crosscheck --convergence`).
//!
//! Each engine runs the scenario at its `dt`, `dt/2` and `dt/4`, and rapier
//! also at twice its solver iterations (MuJoCo's Newton solver iterates to
//! convergence inside a step; it has no such knob). An engine's verdict is
//! **converged** when every refined run gives the same verdict as the run at
//! `dt` by the agreement criteria of [`super::compare`], stated before any
//! run: the same `fell` and no blow-up, fall times within
//! [`FALL_TIME_WINDOW_S`] when both fall, distances within
//! [`DISTANCE_FRACTION`] of the planned distance when both complete. A verdict
//! that changes with the step is reported as *not converged*, never as a
//! verdict, and the engines' agreement is then not decided.

use serde::Serialize;

use super::compare::{DISTANCE_FRACTION, FALL_TIME_WINDOW_S};

/// One run of the ladder: the step it ran with and what it gave.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StepRun {
    /// Physics step (s).
    pub dt_s: f64,
    /// Solver iterations per step (rapier's substeps; 1 for MuJoCo).
    pub solver_iterations: usize,
    /// The robot fell.
    pub fell: bool,
    /// When (walk time, s).
    pub fall_time_s: Option<f64>,
    /// The simulation blew up.
    pub numerical_failure: bool,
    /// Distance walked (mm).
    pub distance_mm: f64,
}

impl StepRun {
    /// The run's row from its report.
    pub fn of(report: &biped_sim::SimReport, dt_s: f64, solver_iterations: usize) -> Self {
        Self {
            dt_s,
            solver_iterations,
            fell: report.fell,
            fall_time_s: report.fall_time_s,
            numerical_failure: report.numerical_failure,
            distance_mm: report.distance_mm,
        }
    }
}

/// One engine's runs and whether its verdict converged.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EngineConvergence {
    /// The runs, the base step first.
    pub runs: Vec<StepRun>,
    /// Every refined run gives the base run's verdict.
    pub converged: bool,
    /// Why not, for each refined run that differs.
    pub reasons: Vec<String>,
}

/// Why `run` does not give `base`'s verdict, if it does not (planned distance
/// `planned_mm`; `None` where it is not known, as in a sweep's rows: then
/// distances are not judged).
pub fn differs(base: &StepRun, run: &StepRun, planned_mm: Option<f64>) -> Option<String> {
    let at = format!("dt {:.4} ms x {} iterations", run.dt_s * 1e3, run.solver_iterations);
    if base.numerical_failure || run.numerical_failure {
        return Some(format!(
            "{at}: a numerical failure (base {}, here {})",
            base.numerical_failure, run.numerical_failure
        ));
    }
    if base.fell != run.fell {
        return Some(format!("{at}: fell {} where the base step gives {}", run.fell, base.fell));
    }
    match (base.fall_time_s, run.fall_time_s) {
        (Some(a), Some(b)) if (a - b).abs() > FALL_TIME_WINDOW_S => {
            return Some(format!("{at}: falls at {b:.3} s, the base step at {a:.3} s (window {FALL_TIME_WINDOW_S} s)"));
        }
        _ => {}
    }
    let planned_mm = planned_mm?;
    if !base.fell && (base.distance_mm - run.distance_mm).abs() > DISTANCE_FRACTION * planned_mm.abs() {
        return Some(format!(
            "{at}: walks {:.1} mm, the base step {:.1} mm (bar {:.0} % of the planned {planned_mm:.1} mm)",
            run.distance_mm,
            base.distance_mm,
            DISTANCE_FRACTION * 100.0
        ));
    }
    None
}

/// Judges an engine's ladder (`runs[0]` the base step; `planned_mm` as in [`differs`]).
pub fn judge(runs: Vec<StepRun>, planned_mm: Option<f64>) -> EngineConvergence {
    let reasons: Vec<String> = runs.iter().skip(1).filter_map(|r| differs(&runs[0], r, planned_mm)).collect();
    EngineConvergence { converged: reasons.is_empty(), reasons, runs }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(dt_ms: f64, fell: bool, t: Option<f64>, d: f64) -> StepRun {
        StepRun {
            dt_s: dt_ms * 1e-3,
            solver_iterations: 1,
            fell,
            fall_time_s: t,
            numerical_failure: false,
            distance_mm: d,
        }
    }

    #[test]
    fn a_verdict_that_holds_at_every_step_is_converged() {
        let c = judge(vec![run(1.0, true, Some(0.80), -2.0), run(0.5, true, Some(0.95), 5.0)], Some(90.0));
        assert!(c.converged, "{:?}", c.reasons);
        let c = judge(vec![run(1.0, false, None, 90.0), run(0.5, false, None, 82.0)], Some(90.0));
        assert!(c.converged, "8 mm of 90 is within 10 %: {:?}", c.reasons);
    }

    #[test]
    fn a_verdict_that_changes_with_the_step_is_not_converged() {
        // fell / walked
        let c = judge(
            vec![run(1.0, false, None, 90.0), run(0.5, false, None, 90.0), run(0.25, true, Some(2.6), 0.0)],
            Some(90.0),
        );
        assert!(!c.converged);
        assert_eq!(c.reasons.len(), 1);
        assert!(c.reasons[0].contains("dt 0.2500 ms"), "{}", c.reasons[0]);
        // fall times 0.3 s apart (window 0.25 s)
        assert!(!judge(vec![run(1.0, true, Some(1.0), 0.0), run(0.5, true, Some(1.3), 0.0)], Some(90.0)).converged);
        // distances 10 mm apart of a planned 90 mm (bar 9 mm)
        assert!(!judge(vec![run(1.0, false, None, 90.0), run(0.5, false, None, 80.0)], Some(90.0)).converged);
        // a blow-up is never a converged verdict
        let mut blown = run(0.5, false, None, 90.0);
        blown.numerical_failure = true;
        assert!(!judge(vec![run(1.0, false, None, 90.0), blown], Some(90.0)).converged);
        // without a planned distance, distances are not judged; the rest is
        assert!(judge(vec![run(1.0, false, None, 90.0), run(0.5, false, None, 10.0)], None).converged);
        assert!(!judge(vec![run(1.0, true, Some(1.0), 0.0), run(0.5, true, Some(1.3), 0.0)], None).converged);
    }
}
