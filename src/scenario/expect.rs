//! A scenario's `[expect]` block checked against what a run produced.

use crate::scenario::ExpectToml;
use serde::Serialize;

/// What the plan (and, when simulated, the physics) produced, in the units the
/// `[expect]` keys use.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Outcome {
    /// Statically stable at every sample.
    pub statically_stable: bool,
    /// Every IK converged.
    pub ik_ok: bool,
    /// Every joint in range.
    pub limits_ok: bool,
    /// Smallest static margin of the plan, mm.
    pub min_margin_mm: f64,
    /// The physics, when it ran.
    pub sim: Option<SimOutcome>,
}

/// The physics' verdict, in `[expect]` units.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SimOutcome {
    /// The robot fell.
    pub fell: bool,
    /// The simulation blew up.
    pub numerical_failure: bool,
    /// Torso forward travel during the walk, mm.
    pub distance_mm: f64,
    /// Torso sideways drift, mm.
    pub lateral_drift_mm: f64,
    /// Largest torso tilt, deg.
    pub max_tilt_deg: f64,
    /// Largest slip of either foot, mm.
    pub max_slip_mm: f64,
    /// The static prediction held.
    pub prediction_held: bool,
}

/// One checked expectation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// The `[expect]` key.
    pub key: &'static str,
    /// What the scenario expects, in words.
    pub expected: String,
    /// What the run gave.
    pub actual: String,
    /// Whether it held; `None` when the run did not produce the quantity (plan only).
    pub ok: Option<bool>,
}

fn flag(key: &'static str, want: Option<bool>, got: Option<bool>) -> Option<Check> {
    let want = want?;
    Some(Check {
        key,
        expected: want.to_string(),
        actual: got.map_or("not simulated".into(), |g| g.to_string()),
        ok: got.map(|g| g == want),
    })
}

fn at_least(key: &'static str, bound: Option<f64>, got: Option<f64>, unit: &str) -> Option<Check> {
    let bound = bound?;
    Some(Check {
        key,
        expected: format!(">= {bound} {unit}"),
        actual: got.map_or("not simulated".into(), |g| format!("{g:.3} {unit}")),
        ok: got.map(|g| g >= bound),
    })
}

fn at_most(key: &'static str, bound: Option<f64>, got: Option<f64>, unit: &str) -> Option<Check> {
    let bound = bound?;
    Some(Check {
        key,
        expected: format!("<= {bound} {unit}"),
        actual: got.map_or("not simulated".into(), |g| format!("{g:.3} {unit}")),
        ok: got.map(|g| g <= bound),
    })
}

/// Checks every key the scenario sets.
pub fn check(expect: &ExpectToml, outcome: &Outcome) -> Vec<Check> {
    let sim = outcome.sim.as_ref();
    [
        flag("statically_stable", expect.statically_stable, Some(outcome.statically_stable)),
        flag("ik_ok", expect.ik_ok, Some(outcome.ik_ok)),
        flag("limits_ok", expect.limits_ok, Some(outcome.limits_ok)),
        at_least("min_margin_mm_at_least", expect.min_margin_mm_at_least, Some(outcome.min_margin_mm), "mm"),
        at_most("min_margin_mm_at_most", expect.min_margin_mm_at_most, Some(outcome.min_margin_mm), "mm"),
        flag("fell", expect.fell, sim.map(|s| s.fell)),
        flag("numerical_failure", expect.numerical_failure, sim.map(|s| s.numerical_failure)),
        flag("prediction_held", expect.prediction_held, sim.map(|s| s.prediction_held)),
        at_least("distance_mm_at_least", expect.distance_mm_at_least, sim.map(|s| s.distance_mm), "mm"),
        at_most("distance_mm_at_most", expect.distance_mm_at_most, sim.map(|s| s.distance_mm), "mm"),
        at_most(
            "lateral_drift_mm_at_most",
            expect.lateral_drift_mm_at_most,
            sim.map(|s| s.lateral_drift_mm.abs()),
            "mm",
        ),
        at_most("max_tilt_deg_at_most", expect.max_tilt_deg_at_most, sim.map(|s| s.max_tilt_deg), "deg"),
        at_least("max_slip_mm_at_least", expect.max_slip_mm_at_least, sim.map(|s| s.max_slip_mm), "mm"),
        at_most("max_slip_mm_at_most", expect.max_slip_mm_at_most, sim.map(|s| s.max_slip_mm), "mm"),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// True when no checked expectation failed (unchecked ones do not count).
pub fn all_hold(checks: &[Check]) -> bool {
    checks.iter().all(|c| c.ok != Some(false))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_and_unchecked_expectations_are_told_apart() {
        let expect = ExpectToml {
            statically_stable: Some(true),
            fell: Some(false),
            min_margin_mm_at_least: Some(10.0),
            ..Default::default()
        };
        let plan_only = Outcome { statically_stable: true, min_margin_mm: 5.0, ..Default::default() };
        let checks = check(&expect, &plan_only);
        assert_eq!(checks.len(), 3);
        assert_eq!(checks.iter().find(|c| c.key == "fell").unwrap().ok, None);
        assert_eq!(checks.iter().find(|c| c.key == "min_margin_mm_at_least").unwrap().ok, Some(false));
        assert!(!all_hold(&checks));
        let good = Outcome {
            statically_stable: true,
            min_margin_mm: 12.0,
            sim: Some(SimOutcome { fell: false, ..Default::default() }),
            ..Default::default()
        };
        assert!(all_hold(&check(&expect, &good)));
        let fell = Outcome { sim: Some(SimOutcome { fell: true, ..Default::default() }), ..good };
        assert!(!all_hold(&check(&expect, &fell)));
    }
}
