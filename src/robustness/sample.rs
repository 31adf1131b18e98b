//! One sample: its `[perturbation]` table (the scenario's own with the drawn
//! keys replaced), its physics, and its row (parameters, then the outcome of
//! the nominal plan simulated on the perturbed robot).

use super::rows::{OUTCOME_COLUMNS, parameter_fields};
use super::setup::Setup;
use crate::scenario::Scenario;
use crate::scenario::uncertainty::{Uncertainty, perturbation_table, resolve_perturbation};
use crate::store::fixed6 as num;
use std::collections::BTreeMap;

/// Sample `i`'s `[perturbation]` table: the scenario's own, with the sampled keys replaced.
pub fn perturbation_of(setup: &Setup, i: usize) -> BTreeMap<String, toml::Value> {
    sample_table(setup.toml.perturbation.as_ref(), &setup.scenario.uncertainty, setup.spec.seed, i)
}

/// `own` (a scenario's `[perturbation]`, if any) with sample `i`'s keys of `u` replaced.
pub fn sample_table(
    own: Option<&BTreeMap<String, toml::Value>>,
    u: &Uncertainty,
    seed: u64,
    i: usize,
) -> BTreeMap<String, toml::Value> {
    let mut table = own.cloned().unwrap_or_default();
    table.extend(perturbation_table(&u.sample(seed, i as u64)));
    table
}

/// The physics of sample `i` of `scenario` (its own `[perturbation]` table
/// `own`): the scenario's physics with the perturbed robot and world. The error
/// (a drawn value the physics cannot take) names `origin`.
pub fn sample_physics(
    scenario: &Scenario,
    own: Option<&BTreeMap<String, toml::Value>>,
    seed: u64,
    i: usize,
    origin: &str,
) -> Result<crate::scenario::PhysicsSpec, String> {
    let table = sample_table(own, &scenario.uncertainty, seed, i);
    let p = resolve_perturbation(origin, &table, &scenario.physics.servo.model).map_err(|e| e.to_string())?;
    let mut physics = scenario.physics.clone();
    physics.perturbation = Some(p);
    Ok(physics)
}

/// Plans nothing (the plan is shared), simulates sample `i`: its row and its class.
pub fn run_sample(setup: &Setup, i: usize) -> (Vec<String>, String) {
    let u = &setup.scenario.uncertainty;
    let mut row = vec![i.to_string()];
    row.extend(parameter_fields(u, setup.spec.seed, i));
    let origin = format!("{} sample {i}", setup.spec.scenario_source);
    let result = sample_physics(&setup.scenario, setup.toml.perturbation.as_ref(), setup.spec.seed, i, &origin)
        .and_then(|physics| {
            let engine = crate::sweep::Engine::from_spec_name(setup.spec.engine.as_deref())?;
            crate::sweep::simulate_in(engine, &setup.robot, &setup.plan, &physics).map_err(|e| format!("{origin}: {e}"))
        });
    let b = |x: bool| if x { "1".to_string() } else { "0".to_string() };
    let o = |x: Option<f64>| x.map(num).unwrap_or_default();
    let class = match result {
        Ok(run) => {
            let r = &run.report;
            let class = if r.numerical_failure {
                "numerical_failure"
            } else if r.fell {
                "fell"
            } else {
                "upright"
            };
            row.extend([
                class.to_string(),
                b(r.fell),
                o(r.fall_time_s),
                b(r.numerical_failure),
                num(r.distance_mm),
                num(r.lateral_drift_mm),
                num(r.max_tilt_deg),
                num(r.max_slip_mm.left.max(r.max_slip_mm.right)),
                o(r.simulated_min_margin_mm),
                b(r.prediction_held),
                b(r.balance.balance_lost_s.is_some()),
                o(r.balance.balance_lost_s),
                String::new(),
            ]);
            class
        }
        Err(e) => {
            row.push("error".into());
            row.extend(std::iter::repeat_n(String::new(), OUTCOME_COLUMNS.len() - 2));
            row.push(e);
            "error"
        }
    };
    (row, class.to_string())
}
