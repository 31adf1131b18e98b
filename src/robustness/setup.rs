//! What a robustness run is ([`RobustnessSpec`]: the scenario's text, the
//! uncertainty's, seed and sample count) and everything its samples share, made
//! once and checked ([`Setup`]: the scenario, the nominal robot, its plan); an
//! `--uncertainty` file's table in place of the scenario's.

use crate::scenario::uncertainty::{uncertainty_file, use_uncertainty_file};
use crate::scenario::{Scenario, ScenarioToml};
use biped_gait::Plan;
use biped_model::Robot;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// What identifies a robustness run; shards of one run have the same spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobustnessSpec {
    /// Where the scenario came from.
    pub scenario_source: String,
    /// The scenario file's text.
    pub scenario_toml: String,
    /// The folder its relative paths (`urdf`) are relative to.
    pub scenario_dir: Option<PathBuf>,
    /// Where the `[uncertainty]` came from when not the scenario (`--uncertainty`).
    pub uncertainty_source: Option<String>,
    /// That file's text.
    pub uncertainty_toml: Option<String>,
    /// The seed.
    pub seed: u64,
    /// Number of samples.
    pub samples: usize,
    /// The engine the samples run in (`None` = rapier: a spec as before the option).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<String>,
}

/// Everything a sample needs, made once: the scenario, the nominal robot and its plan.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The run.
    pub spec: RobustnessSpec,
    /// The scenario file as parsed (its `[uncertainty]` replaced by the one in use).
    pub toml: ScenarioToml,
    /// The scenario validated, with the uncertainty in use.
    pub scenario: Scenario,
    /// The nominal robot: the plan's, and the one every sample perturbs.
    pub robot: Robot,
    /// The plan, shared by every sample.
    pub plan: Plan,
}

/// Validates a run: the scenario, the uncertainty, the plan. Bad input is an
/// error naming the file and key; `Ok(Err(..))` is a plan with violations (the
/// robot cannot follow it: nothing to simulate).
pub fn setup(spec: RobustnessSpec) -> anyhow::Result<Result<Setup, String>> {
    let mut toml = ScenarioToml::parse(&spec.scenario_toml, &spec.scenario_source)?;
    let other = match (&spec.uncertainty_source, &spec.uncertainty_toml) {
        (Some(src), Some(text)) => {
            // --uncertainty replaces the scenario's own table.
            toml.uncertainty = None;
            Some((src, uncertainty_file(src, text)?))
        }
        _ => None,
    };
    let mut scenario = Scenario::resolve(toml.clone(), &spec.scenario_source, spec.scenario_dir.as_deref())?;
    if let Some((src, table)) = other {
        use_uncertainty_file(&mut scenario, src, &table)?;
        toml.uncertainty = Some(table);
    }
    if scenario.uncertainty.is_empty() {
        anyhow::bail!(
            "{}: no [uncertainty] table (or an empty one): nothing to vary; add one or give --uncertainty FILE \
             (scenarios/uncertainty/thesis-robot.toml)",
            spec.uncertainty_source.as_deref().unwrap_or(&spec.scenario_source)
        );
    }
    let robot = crate::runner::robot_for(&scenario)?;
    let plan =
        biped_gait::plan(&robot, &scenario.plan).map_err(|e| anyhow::anyhow!("{}: {e}", spec.scenario_source))?;
    if !plan.feasible() {
        return Ok(Err(format!(
            "{}: the plan has {} violations (IK or joint range): the robot cannot follow it, nothing to simulate",
            spec.scenario_source,
            plan.violations.len()
        )));
    }
    Ok(Ok(Setup { spec, toml, scenario, robot, plan }))
}
