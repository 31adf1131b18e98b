//! One study's setup and one trial's physics: the scenario with the trial's
//! point applied, planned, and its M perturbed robots walked in each engine.

use super::space::{Param, Space, Value, apply};
use crate::robustness::stats::{Z95, wilson};
use crate::scenario::uncertainty::use_uncertainty_file;
use crate::scenario::{Scenario, ScenarioToml};
use crate::sweep::variant::UncertaintyTable;
use crate::sweep::{Engine, simulate_in};
use biped_model::Robot;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// What identifies a study: the same spec resumes, another is refused.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuneSpec {
    /// Where the base scenario came from.
    pub scenario_source: String,
    /// Its text.
    pub scenario_toml: String,
    /// The folder its relative paths are relative to.
    pub scenario_dir: Option<PathBuf>,
    /// Where the space came from, and its text.
    pub space_source: String,
    /// The space file's text.
    pub space_toml: String,
    /// `--uncertainty`: where from and the text, if given.
    pub uncertainty_source: Option<String>,
    /// That file's text.
    pub uncertainty_toml: Option<String>,
    /// Perturbed robots per trial.
    pub samples: usize,
    /// The seed of the sampler and of the robots.
    pub seed: u64,
    /// The engines (`rapier`, `mujoco`, or both).
    pub engines: Vec<String>,
    /// The sampler.
    pub sampler: super::Sampler,
}

/// A trial's outcome class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Walked by the physics.
    Ok,
    /// The robot cannot follow the plan (IK, joint ranges): no physics.
    Infeasible,
    /// The plan is not statically stable: no physics.
    StaticallyUnstable,
    /// The scenario with this point is not valid (a value its keys refuse).
    Error,
}

impl Status {
    /// Its name in trials.csv.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Infeasible => "infeasible",
            Status::StaticallyUnstable => "statically_unstable",
            Status::Error => "error",
        }
    }
}

/// One engine's walks in a trial.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EngineWalks {
    /// Robots that walked (completed: no fall, no blow-up).
    pub walks: usize,
    /// Robots run.
    pub n: usize,
}

impl EngineWalks {
    /// The 95 % Wilson interval of P(walk).
    pub fn interval(&self) -> (f64, f64) {
        wilson(self.walks, self.n, Z95).unwrap_or((0.0, 1.0))
    }
}

/// What a trial scored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Score {
    /// Its class.
    pub status: Status,
    /// The objective: the worst engine's lower 95 % bound of P(walk); -1 without physics.
    pub objective: f64,
    /// Per engine, in the study's engine order.
    pub engines: Vec<EngineWalks>,
    /// The plan's speed: step length over step duration (m/s).
    pub speed_m_per_s: f64,
    /// The plan's smallest static stability margin (m).
    pub margin_m: f64,
    /// The trial stopped before its M samples (its upper bound below the best's lower).
    pub stopped_early: bool,
    /// Why there was no physics, or a sample's error.
    pub note: String,
}

impl Score {
    /// A score with no physics.
    pub fn without_physics(status: Status, note: String) -> Score {
        Score {
            status,
            objective: -1.0,
            engines: Vec::new(),
            speed_m_per_s: 0.0,
            margin_m: 0.0,
            stopped_early: false,
            note,
        }
    }

    /// A score of a synthetic objective (tests of the search).
    pub fn synthetic(objective: f64) -> Score {
        Score { objective, ..Score::without_physics(Status::Ok, String::new()) }
    }
}

/// One trial: its index, the sampler's coordinates, the point and its score.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    /// The trial's index (0 first).
    pub trial: usize,
    /// The sampler's coordinates (what resuming replays).
    pub raw: Vec<f64>,
    /// The parameters' values.
    pub point: Vec<Value>,
    /// What it scored.
    pub score: Score,
}

/// Everything a study's trials share, made once and checked.
pub struct TuneSetup {
    /// The study.
    pub spec: TuneSpec,
    /// The space.
    pub space: Space,
    /// The base scenario as parsed.
    pub toml: ScenarioToml,
    /// The `--uncertainty` table, if given.
    pub uncertainty: Option<(String, UncertaintyTable)>,
    /// The robot (the scenario's URDF, or the thesis robot).
    pub robot: Robot,
    /// The engines, in order.
    pub engines: Vec<Engine>,
}

impl TuneSetup {
    /// Checks the study: the scenario, the space, the uncertainty, and every
    /// extreme of every parameter applied to the scenario (an out-of-range
    /// bound is bad input naming its key, before any work).
    pub fn new(spec: TuneSpec) -> anyhow::Result<TuneSetup> {
        let toml = ScenarioToml::parse(&spec.scenario_toml, &spec.scenario_source)?;
        let space = Space::parse(&spec.space_toml, &spec.space_source)?;
        let uncertainty = match (&spec.uncertainty_source, &spec.uncertainty_toml) {
            (Some(src), Some(text)) => Some((src.clone(), crate::scenario::uncertainty::uncertainty_file(src, text)?)),
            _ => None,
        };
        let engines = spec
            .engines
            .iter()
            .map(|e| Engine::from_spec_name(Some(e)).map_err(anyhow::Error::msg))
            .collect::<anyhow::Result<Vec<_>>>()?;
        let base = Scenario::resolve(toml.clone(), &spec.scenario_source, spec.scenario_dir.as_deref())?;
        let robot = crate::runner::robot_for(&base)?;
        let setup = TuneSetup { spec, space, toml, uncertainty, robot, engines };
        for (key, v) in setup.space.extremes() {
            let params: Vec<Param> = setup.space.params.iter().filter(|p| p.key == key).cloned().collect();
            let origin = format!("{} (params.{key} = {v})", setup.spec.space_source);
            let s = setup.scenario(&params, &[v], &origin)?;
            if s.uncertainty.is_empty() {
                anyhow::bail!(
                    "{}: no [uncertainty] to draw the robots from; add one or give --uncertainty FILE \
                     (scenarios/uncertainty/thesis-robot.toml)",
                    setup.spec.scenario_source
                );
            }
            for e in &setup.engines {
                e.check_scenario(&s.physics).map_err(|err| anyhow::anyhow!("{origin}: --engine: {err}"))?;
            }
        }
        Ok(setup)
    }

    /// The base scenario with `point` applied and the study's uncertainty.
    pub fn scenario(&self, params: &[Param], point: &[Value], origin: &str) -> anyhow::Result<Scenario> {
        let t = apply(&self.toml, params, point);
        let mut s = Scenario::resolve(t, origin, self.spec.scenario_dir.as_deref())?;
        if let Some((src, table)) = &self.uncertainty {
            use_uncertainty_file(&mut s, src, table)?;
        }
        Ok(s)
    }

    /// The base scenario's TOML with `point` applied (what `best.toml` holds).
    pub fn scenario_toml(&self, point: &[Value]) -> ScenarioToml {
        apply(&self.toml, &self.space.params, point)
    }
}

/// One trial's physics: `samples` robots drawn from `seed` (the same robots
/// for every point with the same seed), each in every engine; stops early
/// when `best` is given and an engine's upper bound falls below it (checked
/// every [`super::EARLY_STOP_BATCH`] samples).
pub fn evaluate(setup: &TuneSetup, point: &[Value], samples: usize, seed: u64, best: Option<f64>) -> Score {
    let origin = format!(
        "{} with {}",
        setup.spec.scenario_source,
        setup.space.params.iter().zip(point).map(|(p, v)| format!("{} = {v}", p.key)).collect::<Vec<_>>().join(", ")
    );
    let scenario = match setup.scenario(&setup.space.params, point, &origin) {
        Ok(s) => s,
        Err(e) => return Score::without_physics(Status::Error, format!("{e:#}")),
    };
    let plan = match biped_gait::plan(&setup.robot, &scenario.plan) {
        Ok(p) => p,
        Err(e) => return Score::without_physics(Status::Infeasible, e.to_string()),
    };
    if !plan.feasible() {
        return Score::without_physics(
            Status::Infeasible,
            format!("{} IK or joint-range violations", plan.violations.len()),
        );
    }
    if !plan.statically_stable() {
        return Score::without_physics(
            Status::StaticallyUnstable,
            format!("static margin {:.1} mm", plan.min_margin_m() * 1e3),
        );
    }
    let params = &scenario.plan.params;
    let mut score = Score {
        status: Status::Ok,
        objective: 0.0,
        engines: setup.engines.iter().map(|_| EngineWalks { walks: 0, n: 0 }).collect(),
        speed_m_per_s: params.step_length_m / params.step_duration_s,
        margin_m: plan.min_margin_m(),
        stopped_early: false,
        note: String::new(),
    };
    use rayon::prelude::*;
    let mut j = 0;
    while j < samples {
        let batch: Vec<usize> = (j..(j + super::EARLY_STOP_BATCH).min(samples)).collect();
        j += batch.len();
        let results: Vec<Vec<Result<bool, String>>> = batch
            .par_iter()
            .map(|&k| {
                let o = format!("{origin} sample {k}");
                let physics =
                    crate::robustness::sample_physics(&scenario, setup.toml.perturbation.as_ref(), seed, k, &o);
                setup
                    .engines
                    .iter()
                    .map(|&e| {
                        let physics = physics.as_ref().map_err(Clone::clone)?;
                        simulate_in(e, &setup.robot, &plan, physics).map(|run| run.report.completed)
                    })
                    .collect()
            })
            .collect();
        for per_engine in results {
            for (w, r) in score.engines.iter_mut().zip(per_engine) {
                w.n += 1;
                match r {
                    Ok(walked) => w.walks += usize::from(walked),
                    Err(e) if score.note.is_empty() => score.note = e,
                    Err(_) => {}
                }
            }
        }
        if let Some(b) = best
            && j < samples
            && score.engines.iter().any(|w| w.interval().1 < b)
        {
            score.stopped_early = true;
            break;
        }
    }
    score.objective = score.engines.iter().map(|w| w.interval().0).fold(f64::INFINITY, f64::min);
    score
}
