//! One variant of a sweep, planned and simulated: the library half of `biped
//! sweep`, deterministic in its input (no clock, no thread identity reaches a
//! result), so a library test reaches every verdict a sweep row carries.
//!
//! [`run_variant`] plans the variant, counts its IK and joint-range violations and,
//! when the plan is executable, simulates it in the [`Engine`] asked for;
//! [`run_samples`] walks the same plan with N perturbed robots (`--samples`).

use super::{SampleCounts, SimFields, SweepSamples, VariantError, VariantResult};
use crate::scenario::{Scenario, ScenarioToml};
use anyhow::Result;
use biped_gait::ViolationKind;
use biped_model::Robot;
use std::path::Path;

/// The physics engine of a many-runs command's runs (`biped sweep --engine`,
/// `biped robustness --engine`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Engine {
    /// rapier3d (the default).
    #[default]
    Rapier,
    /// MuJoCo (feature `mujoco`, the loop `biped crosscheck` runs).
    Mujoco,
    /// Drake 1.51 (`.ci/install-drake.sh`): its discrete plant at the
    /// scenario's `dt`, the ideal servo and the stated sole law only; a
    /// DX-117 run is refused with the reason, per row.
    Drake,
    /// Both: rapier's verdict in the usual columns, MuJoCo's beside it.
    Both,
}

impl Engine {
    /// The sweep spec's `engine` (`None` for rapier: a spec as before the option).
    pub fn spec_name(self) -> Option<String> {
        match self {
            Engine::Rapier => None,
            Engine::Mujoco => Some("mujoco".into()),
            Engine::Drake => Some("drake".into()),
            Engine::Both => Some("both".into()),
        }
    }

    /// The engine a stored spec names ([`Self::spec_name`]); `None` is rapier.
    /// An unknown name is an error naming it.
    pub fn from_spec_name(name: Option<&str>) -> Result<Self, String> {
        match name {
            None | Some("rapier") => Ok(Engine::Rapier),
            Some("mujoco") => Ok(Engine::Mujoco),
            Some("drake") => Ok(Engine::Drake),
            Some("both") => Ok(Engine::Both),
            Some(other) => Err(format!("engine = {other:?}: expected rapier, mujoco, drake or both")),
        }
    }

    /// Whether this engine can run here: MuJoCo's library, Drake's Python (the
    /// error says how to install it). rapier always can.
    pub fn check_available(self) -> Result<(), crate::crosscheck::CrosscheckError> {
        match self {
            Engine::Rapier => Ok(()),
            Engine::Mujoco | Engine::Both => crate::crosscheck::mujoco_available().map(|_| ()),
            Engine::Drake => {
                let python = biped_sim::engine::drake::drake_python();
                biped_sim::engine::drake::drake_available(&python)
                    .map_err(|reason| crate::crosscheck::CrosscheckError::DrakeMissing { reason })
            }
        }
    }
}

impl Engine {
    /// Whether this engine can run a scenario's physics at all (Drake's plant
    /// has no DX-117, no friction strips, no fixed torso; the error says
    /// which): checked on the base scenario before any work.
    pub fn check_scenario(self, physics: &crate::scenario::PhysicsSpec) -> Result<(), biped_sim::SimError> {
        match self {
            Engine::Drake => biped_sim::engine::drake::check_supported(&crate::runner::sim_config(physics)),
            _ => Ok(()),
        }
    }
}

/// A scenario's physics run in one engine and judged by the same monitors:
/// the one place a many-runs command (sweep, robustness) picks its engine.
/// [`Engine::Both`] is two engines and is refused here (its callers run
/// rapier and MuJoCo each). The error is one line.
pub fn simulate_in(
    engine: Engine,
    robot: &Robot,
    plan: &biped_gait::Plan,
    physics: &crate::scenario::PhysicsSpec,
) -> Result<biped_sim::SimRun, String> {
    match engine {
        Engine::Rapier => crate::runner::simulate_physics(robot, plan, physics, None).map_err(|e| e.to_string()),
        Engine::Mujoco => crate::crosscheck::simulate_mujoco(robot, plan, physics, &Default::default(), None)
            .map(|(run, _, _)| run)
            .map_err(|e| format!("MuJoCo: {e}")),
        Engine::Drake => {
            let settings = biped_sim::engine::drake::DrakeSettings {
                plant: biped_sim::engine::drake::DrakePlant::Discrete,
                ..Default::default()
            };
            crate::crosscheck::simulate_drake(robot, plan, physics, &settings)
                .map(|(run, _)| run)
                .map_err(|e| format!("Drake: {e}"))
        }
        Engine::Both => Err("--engine both runs two engines: call simulate_in for each".into()),
    }
}

/// Plans and simulates one variant. Deterministic in its input: no clock, no
/// thread identity reaches the result.
pub fn run_variant(
    robot: &Robot,
    toml: &ScenarioToml,
    origin: &str,
    dir: Option<&Path>,
    engine: Engine,
) -> VariantResult {
    let failed = |e: String| VariantResult { error: Some(VariantError::Plan(e)), ..Default::default() };
    let scenario = match Scenario::resolve(toml.clone(), origin, dir) {
        Ok(s) => s,
        Err(e) => return failed(e.to_string()),
    };
    let plan = match biped_gait::plan(robot, &scenario.plan) {
        Ok(p) => p,
        Err(e) => return failed(format!("{origin}: {e}")),
    };
    let min = |f: fn(&biped_gait::Stability) -> Option<f64>| {
        plan.samples.iter().filter_map(|s| f(&s.stability)).reduce(f64::min)
    };
    let mut r = VariantResult {
        predicted_statically_stable: plan.statically_stable(),
        predicted_min_margin_mm: plan.min_margin_m() * 1e3,
        min_stable_x: min(|s| s.stable_x),
        min_stable_y: min(|s| s.stable_y),
        ik_violations: plan.violations.iter().filter(|v| matches!(v.kind, ViolationKind::Ik { .. })).count(),
        range_violations: plan.violations.iter().filter(|v| matches!(v.kind, ViolationKind::JointRange { .. })).count(),
        sim: None,
        error: None,
        samples: None,
        mujoco: (engine == Engine::Both).then_some(None),
    };
    if !plan.feasible() {
        // IK failures or joint ranges: the robot cannot follow this plan; no physics.
        return r;
    }
    let first = if engine == Engine::Both { Engine::Rapier } else { engine };
    match simulate_in(first, robot, &plan, &scenario.physics) {
        Ok(run) => r.sim = Some(sim_fields(&run.report)),
        Err(e) => r.error = Some(VariantError::Simulation(format!("{origin}: {e}"))),
    }
    if engine == Engine::Both {
        // No MuJoCo verdict: empty columns.
        r.mujoco =
            Some(simulate_in(Engine::Mujoco, robot, &plan, &scenario.physics).ok().map(|run| sim_fields(&run.report)));
    }
    r
}

/// A run's sweep columns.
pub fn sim_fields(s: &biped_sim::SimReport) -> SimFields {
    SimFields {
        fell: s.fell,
        fall_time_s: s.fall_time_s,
        numerical_failure: s.numerical_failure,
        distance_mm: s.distance_mm,
        max_tilt_deg: s.max_tilt_deg,
        max_slip_mm: s.max_slip_mm.left.max(s.max_slip_mm.right),
        simulated_min_margin_mm: s.simulated_min_margin_mm,
        prediction_held: s.prediction_held,
    }
}

/// An `--uncertainty` file's `[uncertainty]` table, by parameter.
pub type UncertaintyTable = std::collections::BTreeMap<String, crate::scenario::uncertainty::DistToml>;

/// The `--uncertainty` file's table, if one is given.
pub fn uncertainty_table(samples: Option<&SweepSamples>) -> Result<Option<UncertaintyTable>> {
    match samples {
        Some(SweepSamples { uncertainty_source: Some(src), uncertainty_toml: Some(text), .. }) => {
            Ok(Some(crate::scenario::uncertainty::uncertainty_file(src, text)?))
        }
        _ => Ok(None),
    }
}

/// A variant's uncertainty: its own `[uncertainty]`, or the `--uncertainty` file's.
pub fn with_uncertainty(
    variant: &mut Scenario,
    samples: &SweepSamples,
    table: Option<&UncertaintyTable>,
) -> Result<(), crate::scenario::ScenarioError> {
    match (table, &samples.uncertainty_source) {
        (Some(t), Some(src)) => crate::scenario::uncertainty::use_uncertainty_file(variant, src, t),
        _ => Ok(()),
    }
}

/// The perturbed robots of one variant (sample j drawn from (seed, j), the same in
/// every variant), each walking the variant's plan for the nominal robot, in
/// `engine` (with [`Engine::Both`] each robot in both: rapier's counts, and
/// MuJoCo's in [`SampleCounts::mujoco`]). A variant with no executable plan has
/// no verdicts.
pub fn run_samples(
    robot: &Robot,
    toml: &ScenarioToml,
    origin: &str,
    dir: Option<&Path>,
    samples: &SweepSamples,
    table: Option<&UncertaintyTable>,
    engine: Engine,
) -> SampleCounts {
    let mut counts = SampleCounts { samples: samples.samples, ..Default::default() };
    let Ok(mut scenario) = Scenario::resolve(toml.clone(), origin, dir) else { return counts };
    if with_uncertainty(&mut scenario, samples, table).is_err() {
        return counts;
    }
    let Ok(plan) = biped_gait::plan(robot, &scenario.plan) else { return counts };
    if !plan.feasible() {
        return counts;
    }
    // The samples of a variant in parallel too (in the sweep's thread pool): a
    // grid with fewer variants than threads keeps every thread busy. The counts
    // are sums, the same in any order.
    use rayon::prelude::*;
    let count = |s: Option<SimFields>| match s {
        Some(s) if !s.numerical_failure => (1, usize::from(s.fell)),
        _ => (0, 0),
    };
    // Per sample: (verdicts, falls) in the first engine, and in MuJoCo with `Both`.
    let (first, second) = (0..samples.samples)
        .into_par_iter()
        .map(|j| {
            let origin = format!("{origin} sample {j}");
            let Ok(physics) =
                crate::robustness::sample_physics(&scenario, toml.perturbation.as_ref(), samples.seed, j, &origin)
            else {
                return ((0, 0), (0, 0));
            };
            let run = |e: Engine| simulate_in(e, robot, &plan, &physics).ok().map(|run| sim_fields(&run.report));
            match engine {
                Engine::Both => (count(run(Engine::Rapier)), count(run(Engine::Mujoco))),
                one => (count(run(one)), (0, 0)),
            }
        })
        .reduce(|| ((0, 0), (0, 0)), |a, b| ((a.0.0 + b.0.0, a.0.1 + b.0.1), (a.1.0 + b.1.0, a.1.1 + b.1.1)));
    (counts.verdicts, counts.falls) = first;
    if engine == Engine::Both {
        counts.mujoco = Some(second);
    }
    counts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Class;

    fn thesis_walk_with(extra_gait: &str) -> ScenarioToml {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/thesis-walk.toml")).unwrap();
        let mut t = ScenarioToml::parse(&text, "thesis-walk.toml").unwrap();
        let g = ScenarioToml::parse(&format!("[gait]\n{extra_gait}\n"), "test").unwrap();
        t.gait.overlay(&g.gait);
        t
    }

    #[test]
    fn an_unreachable_step_is_an_infeasible_plan_and_is_not_simulated() {
        // The stretched leg is 266.5 mm from hip to sole (eqs. 5.3-5.5); with the
        // thesis walk's 40 mm lowering the hip stands ~226 mm above the ground, so
        // a 300 mm step (a foot 150 mm ahead of the hip or more) is at least
        // sqrt(150^2 + 226^2) = 271 mm away: out of reach. IK fails, no physics runs.
        let robot = Robot::thesis();
        let r = run_variant(&robot, &thesis_walk_with("step_length_mm = 300.0"), "test", None, Engine::Rapier);
        assert!(r.ik_violations > 0, "{r:?}");
        assert_eq!(r.sim, None);
        assert_eq!(r.class(), Class::InfeasiblePlan);
    }

    #[test]
    fn a_variant_gives_the_same_result_twice() {
        // Two steps of the thesis walk, simulated twice in one process: the row
        // depends only on the variant (no clock, no thread identity).
        let robot = Robot::thesis();
        let t = thesis_walk_with("steps = 1");
        let a = run_variant(&robot, &t, "test", None, Engine::Rapier);
        let b = run_variant(&robot, &t, "test", None, Engine::Rapier);
        assert!(a.sim.is_some(), "{a:?}");
        assert_eq!(a, b);
    }
}
