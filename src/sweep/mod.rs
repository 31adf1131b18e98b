//! Parameter sweeps: many variants of a base scenario, each planned and simulated,
//! classified by prediction (static check) against outcome (physics).
//!
//! Rows are deterministic: a variant's row depends only on its parameters, never on
//! the number of threads, the shard or the order of completion. Rows are streamed
//! to `rows.csv` as variants finish (flushed one by one, so an interrupted sweep
//! resumes where it stopped); `sweep.csv` (sorted by variant) and `sweep.json` are
//! written at the end by [`finalize`], which `biped sweep merge` uses too, so a
//! merged set of shards gives the same bytes as a single run.
//!
//! Crash safety: every row is appended with one write, flushed and fsynced
//! ([`RowWriter`]); a file that is written whole (the spec, a new `rows.csv`'s
//! header, a repaired `rows.csv`, `sweep.csv`, `sweep.json`) goes to a temporary
//! file beside it, is fsynced and renamed over the old one ([`write_atomic`]), so a
//! kill at any moment leaves the old file or the new one, never a mix. A lock on the
//! output folder ([`lock_folder`]) keeps a second process out.

pub mod pfall;
pub mod plots;
pub mod predictors;
pub mod run;

use crate::scenario::{GaitToml, PhysicsToml, ScenarioToml};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// What can be wrong with a sweep.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SweepError {
    /// A `--grid` argument that is not `KEY=START:STOP:STEP` or `KEY=V1,V2,...`.
    #[error("--grid `{spec}`: {problem}")]
    Grid {
        /// The argument as given.
        spec: String,
        /// What is wrong with it.
        problem: String,
    },
    /// A `--shard` that is not `K/N` with 0 <= K < N.
    #[error("shard `{spec}`: {problem}")]
    Shard {
        /// The value as given (or the environment variables).
        spec: String,
        /// What is wrong with it.
        problem: String,
    },
    /// The operating system refused to read or write a sweep file (permission,
    /// disk full, read-only folder): an environment failure, not bad input.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// A sweep file whose content is not what this program writes (a foreign or
    /// damaged `rows.csv`, a spec file that is not JSON): names the file and line.
    #[error("{path}: {message}")]
    Data {
        /// The file.
        path: String,
        /// What is wrong, with the line where there is one.
        message: String,
    },
    /// Another process holds the output folder's lock.
    #[error(
        "{folder} is in use by another sweep ({holder}, lock file {lock}): wait for it to finish, or use another --out"
    )]
    Locked {
        /// The folder.
        folder: String,
        /// The lock file.
        lock: String,
        /// Who holds it, as far as the lock file says (`pid 1234`).
        holder: String,
    },
    /// Ctrl-C: the run stopped between rows; every finished row is in `rows.csv`.
    #[error("interrupted: {done} of {owned} variants are in {rows}; run the same command again (same --out) to resume")]
    Interrupted {
        /// Variants done (before and during this run).
        done: usize,
        /// Variants this shard owns.
        owned: usize,
        /// The rows file.
        rows: String,
    },
    /// Folders that do not belong to the same sweep, or an incomplete set.
    #[error("{0}")]
    Mismatch(String),
}

impl SweepError {
    /// Whether the error is the environment's (the operating system refused a file,
    /// another run holds the folder) rather than the input's.
    pub fn is_environment(&self) -> bool {
        matches!(self, SweepError::Io { .. } | SweepError::Locked { .. })
    }
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> SweepError {
    SweepError::Io { path: path.display().to_string(), message: e.to_string() }
}

fn data_err(path: &Path, e: impl std::fmt::Display) -> SweepError {
    SweepError::Data { path: path.display().to_string(), message: e.to_string() }
}

/// The keys a grid may vary: the scenario's parameters named as the plan's and
/// simulate's flags with underscores, with the table they live in.
pub const KEYS: &[(&str, &str)] = &[
    ("step_height_mm", "gait"),
    ("step_length_mm", "gait"),
    ("lateral_shift_mm", "gait"),
    ("lowering_mm", "gait"),
    ("step_duration_s", "gait"),
    ("steps", "gait"),
    ("friction", "physics"),
    ("torso_mass_scale", "physics"),
    ("kp_nm_per_rad", "physics"),
    ("kd_nm_s_per_rad", "physics"),
    ("sim_dt_ms", "physics"),
    ("compliance_slope", "servo"),
    ("compliance_margin", "servo"),
    ("punch", "servo"),
    ("torque_limit", "servo"),
    ("supply_v", "servo"),
    ("backlash_deg", "servo"),
    ("armature_kg_m2", "servo"),
    ("friction_nm", "servo"),
    ("moving_speed", "servo"),
    ("command_period_ms", "servo"),
    ("latency_ms", "servo"),
];

/// Servo keys whose values are register contents: whole numbers.
const WHOLE_SERVO_KEYS: [&str; 5] = ["compliance_slope", "compliance_margin", "punch", "torque_limit", "moving_speed"];

/// Most variants one sweep may have (a typo like `:0.0001` should not start a month of work).
pub const MAX_VARIANTS: usize = 1_000_000;

/// One axis of the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The key, e.g. `step_length_mm`.
    pub key: String,
    /// Its values, in order.
    pub values: Vec<f64>,
}

fn number(spec: &str, what: &str, text: &str) -> Result<f64, SweepError> {
    let v: f64 = text.trim().parse().map_err(|_| SweepError::Grid {
        spec: spec.to_string(),
        problem: format!("{what} `{text}` is not a number"),
    })?;
    if !v.is_finite() {
        return Err(SweepError::Grid { spec: spec.to_string(), problem: format!("{what} `{text}` is not finite") });
    }
    Ok(v)
}

/// Rounds away the binary noise of `start + i * step` (12 significant digits).
fn tidy(v: f64) -> f64 {
    if v == 0.0 {
        return 0.0;
    }
    let digits = 12 - v.abs().log10().ceil() as i32;
    let scale = 10f64.powi(digits.clamp(-300, 300));
    (v * scale).round() / scale
}

/// Parses `KEY=START:STOP:STEP` (STOP included when the steps land on it) or `KEY=V1,V2,...`.
pub fn parse_axis(spec: &str) -> Result<Axis, SweepError> {
    let err = |problem: String| SweepError::Grid { spec: spec.to_string(), problem };
    let (key, rest) =
        spec.split_once('=').ok_or_else(|| err("expected KEY=START:STOP:STEP or KEY=V1,V2,...".into()))?;
    let key = key.trim();
    if !KEYS.iter().any(|(k, _)| *k == key) {
        let known: Vec<&str> = KEYS.iter().map(|(k, _)| *k).collect();
        return Err(err(format!("unknown key `{key}`; expected one of {}", known.join(", "))));
    }
    let values = if rest.contains(':') {
        let parts: Vec<&str> = rest.split(':').collect();
        if parts.len() != 3 {
            return Err(err("a range is START:STOP:STEP".into()));
        }
        let (start, stop, step) =
            (number(spec, "START", parts[0])?, number(spec, "STOP", parts[1])?, number(spec, "STEP", parts[2])?);
        if step <= 0.0 {
            return Err(err(format!("STEP must be > 0, got {step}")));
        }
        if stop < start {
            return Err(err(format!("empty range: STOP {stop} is below START {start}")));
        }
        // Count in f64 first: a huge range must be an error, not an overflow.
        let count = ((stop - start) / step + 1e-9).floor() + 1.0;
        if !count.is_finite() || count > MAX_VARIANTS as f64 {
            return Err(err(format!("{count:e} values: at most {MAX_VARIANTS}")));
        }
        let n = count as usize;
        (0..n).map(|i| tidy(start + i as f64 * step)).collect()
    } else {
        let values: Vec<f64> = rest.split(',').map(|t| number(spec, "value", t)).collect::<Result<_, _>>()?;
        if values.is_empty() {
            return Err(err("no values".into()));
        }
        values
    };
    if WHOLE_SERVO_KEYS.contains(&key) && values.iter().any(|v| v.fract() != 0.0) {
        return Err(err(format!("{key} is a servo register: whole numbers only")));
    }
    if key == "steps" && values.iter().any(|v| v.fract() != 0.0 || *v < 1.0) {
        return Err(err("steps must be whole numbers >= 1".into()));
    }
    Ok(Axis { key: key.to_string(), values })
}

/// The whole grid: the cartesian product of its axes, the first axis varying slowest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// The axes, in the order given.
    pub axes: Vec<Axis>,
}

impl Grid {
    /// Parses every `--grid` argument; a key given twice is an error.
    pub fn parse(specs: &[String]) -> Result<Grid, SweepError> {
        if specs.is_empty() {
            return Err(SweepError::Grid { spec: String::new(), problem: "give at least one --grid".into() });
        }
        let mut axes: Vec<Axis> = Vec::new();
        for s in specs {
            let a = parse_axis(s)?;
            if axes.iter().any(|b| b.key == a.key) {
                return Err(SweepError::Grid { spec: s.clone(), problem: format!("key `{}` given twice", a.key) });
            }
            axes.push(a);
        }
        let g = Grid { axes };
        let n = g.axes.iter().try_fold(1usize, |acc, a| acc.checked_mul(a.values.len()));
        match n {
            Some(n) if n <= MAX_VARIANTS => Ok(g),
            _ => Err(SweepError::Grid { spec: specs.join(" "), problem: format!("more than {MAX_VARIANTS} variants") }),
        }
    }

    /// Number of variants.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Whether the grid is empty (never, for a parsed grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values of variant `i`, one per axis.
    pub fn variant(&self, mut i: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            out[k] = a.values[i % a.values.len()];
            i /= a.values.len();
        }
        out
    }

    /// The base scenario with variant `i`'s values set.
    pub fn apply(&self, base: &ScenarioToml, i: usize) -> ScenarioToml {
        let mut s = base.clone();
        let mut gait = GaitToml::default();
        let mut physics = PhysicsToml::default();
        let mut servo = crate::scenario::servo::ServoToml::default();
        for (axis, v) in self.axes.iter().zip(self.variant(i)) {
            match axis.key.as_str() {
                "step_height_mm" => gait.step_height_mm = Some(v),
                "step_length_mm" => gait.step_length_mm = Some(v),
                "lateral_shift_mm" => gait.lateral_shift_mm = Some(v),
                "lowering_mm" => gait.lowering_mm = Some(v),
                "step_duration_s" => gait.step_duration_s = Some(v),
                "steps" => gait.steps = Some(v as i64),
                "friction" => physics.friction = Some(v),
                "torso_mass_scale" => physics.torso_mass_scale = Some(v),
                "kp_nm_per_rad" => physics.kp_nm_per_rad = Some(v),
                "kd_nm_s_per_rad" => physics.kd_nm_s_per_rad = Some(v),
                "sim_dt_ms" => physics.sim_dt_ms = Some(v),
                "compliance_slope" => servo.all.compliance_slope = Some(v as i64),
                "compliance_margin" => servo.all.compliance_margin = Some(v as i64),
                "punch" => servo.all.punch = Some(v as i64),
                "torque_limit" => servo.all.torque_limit = Some(v as i64),
                "supply_v" => servo.all.supply_v = Some(v),
                "backlash_deg" => servo.all.backlash_deg = Some(v),
                "armature_kg_m2" => servo.all.armature_kg_m2 = Some(v),
                "friction_nm" => servo.all.friction_nm = Some(v),
                "moving_speed" => servo.moving_speed = Some(v as i64),
                "command_period_ms" => servo.command_period_ms = Some(v),
                "latency_ms" => servo.latency_ms = Some(v),
                other => unreachable!("key `{other}` was validated against KEYS"),
            }
        }
        s.gait.overlay(&gait);
        s.physics.overlay(&physics);
        s.servo.overlay(&servo);
        s
    }
}

/// A sweep file: a base scenario, grid axes and maps, so that a sweep that answers a
/// question is kept in the repository (`scenarios/sweeps/`) and rerun with one command.
#[derive(Debug, Default, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// What the sweep asks.
    pub name: Option<String>,
    /// In words.
    pub description: Option<String>,
    /// The base scenario, relative to the sweep file [default: the thesis walk].
    pub base: Option<PathBuf>,
    /// Grid axes, as `--grid` takes them.
    pub grid: Vec<String>,
    /// Maps, as `--map` takes them.
    #[serde(default)]
    pub maps: Vec<String>,
}

impl SweepFile {
    /// Parses a sweep file's text; `origin` (the file's name) starts every message.
    /// The grid axes are checked as `--grid` strings ([`Grid::parse`]).
    pub fn parse(text: &str, origin: &str) -> Result<SweepFile, SweepError> {
        let file: SweepFile =
            toml::from_str(text).map_err(|e| SweepError::Data { path: origin.to_string(), message: e.to_string() })?;
        if file.grid.is_empty() {
            return Err(SweepError::Data {
                path: origin.to_string(),
                message: "`grid` is empty: expected at least one axis like \"step_length_mm=10:100:10\"".into(),
            });
        }
        Grid::parse(&file.grid)
            .map_err(|e| SweepError::Data { path: origin.to_string(), message: format!("grid: {e}") })?;
        Ok(file)
    }
}

/// Which part of a sweep this process runs: variants `i` with `i % count == index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based index.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `K/N` (0-based K).
    pub fn parse(spec: &str) -> Result<Shard, SweepError> {
        let err = |p: &str| SweepError::Shard { spec: spec.to_string(), problem: p.to_string() };
        let (k, n) = spec.split_once('/').ok_or_else(|| err("expected K/N, e.g. 0/4 (K counts from 0)"))?;
        let index: usize = k.trim().parse().map_err(|_| err("K is not a whole number"))?;
        let count: usize = n.trim().parse().map_err(|_| err("N is not a whole number"))?;
        if count == 0 || index >= count {
            return Err(err("expected 0 <= K < N"));
        }
        Ok(Shard { index, count })
    }

    /// From the environment of a Slurm job array (`SLURM_ARRAY_TASK_ID`, minus
    /// `SLURM_ARRAY_TASK_MIN` if set, over `SLURM_ARRAY_TASK_COUNT`) or a Kubernetes
    /// indexed Job (`JOB_COMPLETION_INDEX` over `count`, which Kubernetes does not
    /// export: give `--shard-count`). `None` when neither is set.
    pub fn from_env(get: impl Fn(&str) -> Option<String>, count: Option<usize>) -> Result<Option<Shard>, SweepError> {
        let num = |name: &str| -> Result<Option<usize>, SweepError> {
            get(name)
                .map(|v| {
                    v.trim().parse::<usize>().map_err(|_| SweepError::Shard {
                        spec: format!("{name}={v}"),
                        problem: "not a whole number".into(),
                    })
                })
                .transpose()
        };
        if let Some(id) = num("SLURM_ARRAY_TASK_ID")? {
            let min = num("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let n = match num("SLURM_ARRAY_TASK_COUNT")?.or(count) {
                Some(n) => n,
                None => {
                    return Err(SweepError::Shard {
                        spec: format!("SLURM_ARRAY_TASK_ID={id}"),
                        problem: "SLURM_ARRAY_TASK_COUNT is not set; give --shard-count".into(),
                    });
                }
            };
            return Shard::parse(&format!("{}/{n}", id.saturating_sub(min))).map(Some);
        }
        if let Some(idx) = num("JOB_COMPLETION_INDEX")? {
            let Some(n) = count else {
                return Err(SweepError::Shard {
                    spec: format!("JOB_COMPLETION_INDEX={idx}"),
                    problem: "a Kubernetes indexed Job needs --shard-count (the Job's completions)".into(),
                });
            };
            return Shard::parse(&format!("{idx}/{n}")).map(Some);
        }
        Ok(None)
    }

    /// Whether variant `i` is this shard's.
    pub fn owns(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

/// How a variant came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Class {
    /// Predicted statically stable, and the robot stayed upright.
    PredictedStableUpright,
    /// Predicted statically stable, but the robot fell: the static check misled.
    PredictedStableFell,
    /// Predicted unstable, but the robot stayed upright: the static check was conservative.
    PredictedUnstableUpright,
    /// Predicted unstable, and the robot fell.
    PredictedUnstableFell,
    /// No executable plan (IK failure or joint range): not simulated.
    InfeasiblePlan,
    /// The simulation blew up: no verdict.
    NumericalFailure,
    /// The simulation could not run this plan (it returned an error): no verdict.
    SimulationError,
}

impl Class {
    /// All classes, in report order.
    pub const ALL: [Class; 7] = [
        Class::PredictedStableUpright,
        Class::PredictedStableFell,
        Class::PredictedUnstableUpright,
        Class::PredictedUnstableFell,
        Class::InfeasiblePlan,
        Class::NumericalFailure,
        Class::SimulationError,
    ];

    /// The snake_case name used in the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Class::PredictedStableUpright => "predicted_stable_upright",
            Class::PredictedStableFell => "predicted_stable_fell",
            Class::PredictedUnstableUpright => "predicted_unstable_upright",
            Class::PredictedUnstableFell => "predicted_unstable_fell",
            Class::InfeasiblePlan => "infeasible_plan",
            Class::NumericalFailure => "numerical_failure",
            Class::SimulationError => "simulation_error",
        }
    }

    /// Parses a CSV name.
    pub fn from_name(s: &str) -> Option<Class> {
        Class::ALL.into_iter().find(|c| c.name() == s)
    }

    /// A colour for the maps (RGB).
    pub fn rgb(self) -> (u8, u8, u8) {
        match self {
            Class::PredictedStableUpright => (46, 160, 67),
            Class::PredictedStableFell => (214, 39, 40),
            Class::PredictedUnstableUpright => (255, 190, 50),
            Class::PredictedUnstableFell => (120, 60, 160),
            Class::InfeasiblePlan => (150, 150, 150),
            Class::NumericalFailure => (20, 20, 20),
            Class::SimulationError => (230, 0, 230),
        }
    }
}

/// What one variant gave: the plan's verdict and, if simulated, the physics'.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VariantResult {
    /// The plan is statically stable throughout.
    pub predicted_statically_stable: bool,
    /// The plan's smallest margin, mm.
    pub predicted_min_margin_mm: f64,
    /// Smallest stable_x over the plan.
    pub min_stable_x: Option<f64>,
    /// Smallest stable_y over the plan.
    pub min_stable_y: Option<f64>,
    /// Samples with an IK failure (either leg).
    pub ik_violations: usize,
    /// Joint-range violations (joint-samples).
    pub range_violations: usize,
    /// The physics' outcome; `None` when the plan was infeasible.
    pub sim: Option<SimFields>,
    /// Why the variant has no full result, if so.
    pub error: Option<VariantError>,
    /// With `--samples`: the perturbed robots' falls.
    pub samples: Option<SampleCounts>,
    /// With `--engine both`: MuJoCo's outcome beside rapier's (`sim`), `Some(None)`
    /// when MuJoCo gave none (an infeasible plan, or its run failed).
    pub mujoco: Option<Option<SimFields>>,
}

/// How the perturbed robots of one variant came out (`biped sweep --samples N`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SampleCounts {
    /// Samples run.
    pub samples: usize,
    /// Samples with a verdict (upright or fell; not a numerical failure or an error).
    pub verdicts: usize,
    /// Samples that fell.
    pub falls: usize,
}

/// The columns `--samples` adds after [`RESULT_COLUMNS`]: P(fall) over the
/// samples with a verdict, with its 95 % Wilson interval.
pub const SAMPLE_COLUMNS: [&str; 6] =
    ["samples", "sample_verdicts", "sample_falls", "p_fall", "p_fall_lo", "p_fall_hi"];

/// The columns `--engine both` adds after the others: MuJoCo's outcome and
/// whether the engines agree (same `fell`, no blow-up, and fall times within
/// [`crate::crosscheck::compare::FALL_TIME_WINDOW_S`] when both fall; empty
/// when either has no verdict).
pub const ENGINE_COLUMNS: [&str; 6] = [
    "mujoco_fell",
    "mujoco_fall_time_s",
    "mujoco_numerical_failure",
    "mujoco_distance_mm",
    "mujoco_max_tilt_deg",
    "engines_agree",
];

/// Whether two engines' outcomes agree (see [`ENGINE_COLUMNS`]); `None` without a verdict from both.
pub fn engines_agree(rapier: Option<&SimFields>, mujoco: Option<&SimFields>) -> Option<bool> {
    let (r, m) = (rapier?, mujoco?);
    if r.numerical_failure || m.numerical_failure {
        return Some(false);
    }
    Some(
        r.fell == m.fell
            && match (r.fall_time_s, m.fall_time_s) {
                (Some(a), Some(b)) => (a - b).abs() <= crate::crosscheck::compare::FALL_TIME_WINDOW_S,
                _ => true,
            },
    )
}

/// Why a variant has no full result: which stage failed, with its message.
#[derive(Debug, Clone, PartialEq)]
pub enum VariantError {
    /// No plan could be made (the scenario or the planner refused it).
    Plan(String),
    /// The plan was made and is feasible, but the simulation returned an error.
    Simulation(String),
}

impl VariantError {
    /// The message.
    pub fn message(&self) -> &str {
        match self {
            VariantError::Plan(m) | VariantError::Simulation(m) => m,
        }
    }
}

/// The physics columns of a row.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimFields {
    /// The robot fell.
    pub fell: bool,
    /// When, s.
    pub fall_time_s: Option<f64>,
    /// The simulation blew up.
    pub numerical_failure: bool,
    /// Torso forward travel, mm.
    pub distance_mm: f64,
    /// Largest torso tilt, deg.
    pub max_tilt_deg: f64,
    /// Largest slip of either foot, mm.
    pub max_slip_mm: f64,
    /// Smallest simulated margin, mm.
    pub simulated_min_margin_mm: Option<f64>,
    /// The static prediction held.
    pub prediction_held: bool,
}

impl VariantResult {
    /// The class of the row.
    pub fn class(&self) -> Class {
        if let Some(VariantError::Simulation(_)) = self.error {
            return Class::SimulationError;
        }
        let feasible = self.error.is_none() && self.ik_violations == 0 && self.range_violations == 0;
        match &self.sim {
            _ if !feasible => Class::InfeasiblePlan,
            None => Class::InfeasiblePlan,
            Some(s) if s.numerical_failure => Class::NumericalFailure,
            Some(s) => match (self.predicted_statically_stable, s.fell) {
                (true, false) => Class::PredictedStableUpright,
                (true, true) => Class::PredictedStableFell,
                (false, false) => Class::PredictedUnstableUpright,
                (false, true) => Class::PredictedUnstableFell,
            },
        }
    }
}

/// The result columns after the axis values, in order.
pub const RESULT_COLUMNS: [&str; 16] = [
    "predicted_statically_stable",
    "predicted_min_margin_mm",
    "min_stable_x",
    "min_stable_y",
    "ik_violations",
    "range_violations",
    "fell",
    "fall_time_s",
    "numerical_failure",
    "distance_mm",
    "max_tilt_deg",
    "max_slip_mm",
    "simulated_min_margin_mm",
    "prediction_held",
    "class",
    "error",
];

/// The CSV header for a grid.
pub fn header(grid: &Grid) -> Vec<String> {
    let mut h = vec!["variant".to_string()];
    h.extend(grid.axes.iter().map(|a| a.key.clone()));
    h.extend(RESULT_COLUMNS.iter().map(|s| s.to_string()));
    h
}

/// Fixed-precision formatting so rows compare byte for byte whatever the platform's shortest repr.
fn num(v: f64) -> String {
    if v.is_finite() { format!("{:.6}", v) } else { v.to_string() }
}

/// One CSV row.
pub fn row(grid: &Grid, variant: usize, r: &VariantResult) -> Vec<String> {
    let mut out = vec![variant.to_string()];
    out.extend(grid.variant(variant).iter().map(|v| tidy(*v).to_string()));
    let b = |x: bool| if x { "1".to_string() } else { "0".to_string() };
    let o = |x: Option<f64>| x.map(num).unwrap_or_default();
    out.push(b(r.predicted_statically_stable));
    out.push(num(r.predicted_min_margin_mm));
    out.push(o(r.min_stable_x));
    out.push(o(r.min_stable_y));
    out.push(r.ik_violations.to_string());
    out.push(r.range_violations.to_string());
    match &r.sim {
        Some(s) => {
            out.push(b(s.fell));
            out.push(o(s.fall_time_s));
            out.push(b(s.numerical_failure));
            out.push(num(s.distance_mm));
            out.push(num(s.max_tilt_deg));
            out.push(num(s.max_slip_mm));
            out.push(o(s.simulated_min_margin_mm));
            out.push(b(s.prediction_held));
        }
        None => out.extend(std::iter::repeat_n(String::new(), 8)),
    }
    out.push(r.class().name().to_string());
    out.push(r.error.as_ref().map(|e| e.message().to_string()).unwrap_or_default());
    if let Some(c) = &r.samples {
        let p = crate::robustness::stats::Proportion::new(c.falls, c.verdicts);
        out.extend([c.samples.to_string(), c.verdicts.to_string(), c.falls.to_string()]);
        out.extend([p.estimate, p.lo, p.hi].map(o));
    }
    if let Some(m) = &r.mujoco {
        match m {
            Some(s) => out.extend([
                b(s.fell),
                o(s.fall_time_s),
                b(s.numerical_failure),
                num(s.distance_mm),
                num(s.max_tilt_deg),
            ]),
            None => out.extend(std::iter::repeat_n(String::new(), 5)),
        }
        out.push(engines_agree(r.sim.as_ref(), m.as_ref()).map(b).unwrap_or_default());
    }
    out
}

/// What identifies a sweep: the base scenario (as text) and the grid. Shards of the
/// same sweep have the same spec; `sweep-spec.json` in each output folder holds it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSpec {
    /// Where the base scenario came from.
    pub base_source: String,
    /// The base scenario as TOML text.
    pub base_toml: String,
    /// The grid.
    pub grid: Grid,
    /// `--samples`: perturbed robots per variant (absent: none, and the spec
    /// file is that of a sweep without them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<SweepSamples>,
    /// `--engine`: `mujoco` or `both` (absent: rapier, and the spec file is
    /// that of a sweep before the option).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<String>,
}

/// `biped sweep --samples N [--seed S] [--uncertainty FILE]`: N perturbed robots per
/// variant, sample j the same robot in every variant (drawn from (seed, j)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSamples {
    /// Samples per variant.
    pub samples: usize,
    /// Seed of the draws.
    pub seed: u64,
    /// Where the `[uncertainty]` came from, if not the base scenario.
    pub uncertainty_source: Option<String>,
    /// That file's text.
    pub uncertainty_toml: Option<String>,
}

/// The CSV header of a sweep: [`header`], and [`SAMPLE_COLUMNS`] with `--samples`.
pub fn header_for(spec: &SweepSpec) -> Vec<String> {
    let mut h = header(&spec.grid);
    if spec.samples.is_some() {
        h.extend(SAMPLE_COLUMNS.iter().map(|s| s.to_string()));
    }
    if spec.engine.as_deref() == Some("both") {
        h.extend(ENGINE_COLUMNS.iter().map(|s| s.to_string()));
    }
    h
}

/// Output file names in a sweep folder.
pub mod files {
    /// The sweep's identity.
    pub const SPEC: &str = "sweep-spec.json";
    /// Rows as they finish.
    pub const ROWS: &str = "rows.csv";
    /// Rows sorted by variant: the result.
    pub const CSV: &str = "sweep.csv";
    /// Summary.
    pub const JSON: &str = "sweep.json";
    /// The folder's lock (holds the pid of the process writing into the folder).
    pub const LOCK: &str = "sweep.lock";
}

/// Writes `bytes` to `path` whole or not at all: into `path` + `.tmp` beside it,
/// flushed and fsynced, then renamed over `path`, and the folder fsynced (Unix), so
/// a kill or a crash at any moment leaves the old file or the new one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), SweepError> {
    use std::io::Write as _;
    let mut tmp_name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    tmp_name.push(".tmp");
    let tmp = path.with_file_name(tmp_name);
    let mut f = std::fs::File::create(&tmp).map_err(|e| io_err(&tmp, e))?;
    f.write_all(bytes).and_then(|_| f.sync_all()).map_err(|e| io_err(&tmp, e))?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(|e| io_err(path, e))?;
    sync_folder(path.parent().unwrap_or(Path::new(".")));
    Ok(())
}

/// Makes a rename or a new file in `dir` durable (Unix; a no-op elsewhere). Best
/// effort: the file's own data is already fsynced, and a folder that cannot be
/// opened for this is no reason to fail a sweep.
fn sync_folder(dir: &Path) {
    #[cfg(unix)]
    {
        let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
    }
    #[cfg(not(unix))]
    let _ = dir;
}

/// The lock on an output folder, held while this value lives (released by the
/// operating system when the process ends, however it ends).
#[derive(Debug)]
pub struct FolderLock {
    _file: std::fs::File,
    folder: PathBuf,
}

impl FolderLock {
    /// The locked folder.
    pub fn folder(&self) -> &Path {
        &self.folder
    }
}

/// Takes the lock on `folder` (created if missing): `folder/sweep.lock`, locked
/// exclusively (flock on Unix), holding this process's pid. A folder another
/// process holds is [`SweepError::Locked`], naming that process's pid.
pub fn lock_folder(folder: &Path) -> Result<FolderLock, SweepError> {
    use fs4::fs_std::FileExt;
    use std::io::{Read as _, Seek as _, Write as _};
    std::fs::create_dir_all(folder).map_err(|e| io_err(folder, e))?;
    let path = folder.join(files::LOCK);
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| io_err(&path, e))?;
    if !FileExt::try_lock_exclusive(&file).map_err(|e| io_err(&path, e))? {
        let mut text = String::new();
        let _ = file.read_to_string(&mut text);
        return Err(locked(folder, &path, &text));
    }
    file.set_len(0)
        .and_then(|_| file.rewind())
        .and_then(|_| writeln!(file, "pid {}", std::process::id()))
        .and_then(|_| file.flush())
        .map_err(|e| io_err(&path, e))?;
    Ok(FolderLock { _file: file, folder: folder.to_path_buf() })
}

fn locked(folder: &Path, lock: &Path, text: &str) -> SweepError {
    let holder = text.trim();
    SweepError::Locked {
        folder: folder.display().to_string(),
        lock: lock.display().to_string(),
        holder: if holder.starts_with("pid ") { holder.to_string() } else { "pid unknown".to_string() },
    }
}

/// Checks that no process is writing into `folder` (a shard still running), without
/// creating anything there (it may be read-only): a folder without a lock file has
/// no running sweep.
pub fn check_not_locked(folder: &Path) -> Result<(), SweepError> {
    use fs4::fs_std::FileExt;
    use std::io::Read as _;
    let path = folder.join(files::LOCK);
    let Ok(mut file) = std::fs::File::open(&path) else { return Ok(()) };
    if !FileExt::try_lock_shared(&file).map_err(|e| io_err(&path, e))? {
        let mut text = String::new();
        let _ = file.read_to_string(&mut text);
        return Err(locked(folder, &path, &text));
    }
    Ok(())
}

/// Prepares an output folder: writes the spec, or checks that the one already there is
/// the same sweep; returns the variants already done (from `rows.csv`) for resuming.
pub fn prepare(out: &Path, spec: &SweepSpec) -> Result<std::collections::BTreeSet<usize>, SweepError> {
    std::fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    let spec_path = out.join(files::SPEC);
    let text = serde_json::to_string_pretty(spec).map_err(|e| data_err(&spec_path, e))? + "\n";
    if spec_path.exists() {
        let old = std::fs::read(&spec_path).map_err(|e| io_err(&spec_path, e))?;
        let old: SweepSpec = serde_json::from_slice(&old).map_err(|e| {
            data_err(
                &spec_path,
                format!("{e} (not a sweep spec this program wrote; delete the folder or use another --out)"),
            )
        })?;
        if &old != spec {
            return Err(SweepError::Mismatch(format!(
                "{} holds a different sweep (other base scenario or grid); use another --out or delete it",
                out.display()
            )));
        }
    } else {
        write_atomic(&spec_path, text.as_bytes())?;
    }
    let rows_path = out.join(files::ROWS);
    let mut done = std::collections::BTreeSet::new();
    if rows_path.exists() {
        for r in read_rows_for(&rows_path, spec)? {
            done.insert(r.0);
        }
    }
    Ok(done)
}

/// The complete lines of a rows file: up to and including its last newline. What
/// follows it is a line torn by an interrupted write, and is dropped.
fn complete_lines(bytes: &[u8]) -> &[u8] {
    &bytes[..bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1)]
}

/// Reads `rows.csv`: (variant, the row's fields). Checks the header and every row
/// (variant number, its axis values, its class) and names the line of a bad one. A
/// truncated last line (an interrupted write) is dropped; a file with no complete
/// line (killed while its header was written) has no rows.
pub fn read_rows(path: &Path, grid: &Grid) -> Result<Vec<(usize, Vec<String>)>, SweepError> {
    read_rows_with(path, grid, header(grid))
}

/// [`read_rows`] of a sweep with its spec's columns ([`header_for`]).
pub fn read_rows_for(path: &Path, spec: &SweepSpec) -> Result<Vec<(usize, Vec<String>)>, SweepError> {
    read_rows_with(path, &spec.grid, header_for(spec))
}

fn read_rows_with(path: &Path, grid: &Grid, want: Vec<String>) -> Result<Vec<(usize, Vec<String>)>, SweepError> {
    let class_col = want.iter().position(|h| h == "class").expect("the header has a class column");
    let mut out = Vec::new();
    for (line, v, rec) in read_numbered_rows(path, &want, grid.len(), ("variant", "grid", "sweep"))? {
        let bad = |what: String| data_err(path, format!("line {line}: {what} (not a row of this sweep)"));
        for (k, (axis, want_v)) in grid.axes.iter().zip(grid.variant(v)).enumerate() {
            if rec[1 + k] != *tidy(want_v).to_string() {
                return Err(bad(format!("{} = `{}`, but variant {v} has {}", axis.key, &rec[1 + k], tidy(want_v))));
            }
        }
        if Class::from_name(&rec[class_col]).is_none() {
            return Err(bad(format!("unknown class `{}`", &rec[class_col])));
        }
        out.push((v, rec));
    }
    Ok(out)
}

/// Reads a rows file whose header is `want` and whose first column numbers the
/// row below `count`: (line, number, fields). `names` is what a row is, what
/// holds `count` of them and what the file belongs to, for messages
/// (`("variant", "grid", "sweep")`, `("sample", "run", "robustness run")`). Checks
/// the text, the header and the numbers and names the line of a bad one; a
/// truncated last line (an interrupted write) is dropped, a file with no complete
/// line (killed while its header was written) has no rows. [`read_rows`] and the
/// robustness runs' rows use it.
pub fn read_numbered_rows(
    path: &Path,
    want: &[String],
    count: usize,
    names: (&str, &str, &str),
) -> Result<Vec<(u64, usize, Vec<String>)>, SweepError> {
    let (what, whole, this) = names;
    let bytes = std::fs::read(path).map_err(|e| io_err(path, e))?;
    let complete = complete_lines(&bytes);
    if complete.is_empty() {
        return Ok(Vec::new());
    }
    if let Err(e) = std::str::from_utf8(complete) {
        let line = 1 + complete[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count();
        return Err(data_err(path, format!("line {line}: not UTF-8 text (not a row of this {this})")));
    }
    let mut rdr = csv::ReaderBuilder::new().has_headers(true).from_reader(complete);
    let got: Vec<String> =
        rdr.headers().map_err(|e| data_err(path, format!("line 1: {e}")))?.iter().map(String::from).collect();
    if got != want {
        return Err(SweepError::Mismatch(format!(
            "{}: columns {:?} do not match the {this}'s {:?}",
            path.display(),
            got,
            want
        )));
    }
    let mut out = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| data_err(path, csv_problem(&e)))?;
        let line = rec.position().map_or(0, |p| p.line());
        let bad = |problem: String| data_err(path, format!("line {line}: {problem} (not a row of this {this})"));
        let v: usize = rec[0].parse().map_err(|_| bad(format!("bad {what} number `{}`", &rec[0])))?;
        if v >= count {
            return Err(bad(format!("{what} {v}, but the {whole} has {count}")));
        }
        out.push((line, v, rec.iter().map(String::from).collect()));
    }
    Ok(out)
}

/// A CSV reader's error as "line N: what" (the line counted from 1, as an editor does).
fn csv_problem(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths { pos: Some(pos), expected_len, len } => {
            format!("line {}: {len} fields, expected {expected_len} (not a row of this sweep)", pos.line())
        }
        _ => match e.position() {
            Some(pos) => format!("line {}: {e}", pos.line()),
            None => e.to_string(),
        },
    }
}

/// `rows.csv` open for appending: one row per [`RowWriter::append`], written with
/// one write, flushed and (unless turned off) fsynced before it returns.
pub struct RowWriter {
    w: csv::Writer<std::fs::File>,
    path: PathBuf,
    fsync: bool,
}

impl RowWriter {
    /// Appends one row and makes it durable.
    pub fn append(&mut self, record: &[String]) -> Result<(), SweepError> {
        self.w.write_record(record).map_err(|e| io_err(&self.path, e))?;
        self.w.flush().map_err(|e| io_err(&self.path, e))?;
        if self.fsync {
            self.w.get_ref().sync_data().map_err(|e| io_err(&self.path, e))?;
        }
        Ok(())
    }
}

/// Opens `rows.csv` for appending. A new file (or one killed before its header was
/// complete) is created whole with its header; a torn last line is dropped by writing
/// the complete lines to a new file and renaming it over the old one ([`write_atomic`]),
/// so a kill during the repair loses nothing. `fsync`: fsync every row (the default;
/// `BIPED_SWEEP_FSYNC=0` turns it off, see the README's *Reliability*).
pub fn open_rows(out: &Path, grid: &Grid, fsync: bool) -> Result<RowWriter, SweepError> {
    open_rows_with_header(&out.join(files::ROWS), &header(grid), fsync)
}

/// [`open_rows`] for any rows file: `path` with the CSV header `header`.
pub fn open_rows_with_header(path: &Path, header: &[String], fsync: bool) -> Result<RowWriter, SweepError> {
    let path = path.to_path_buf();
    let bytes = match std::fs::read(&path) {
        Ok(b) => Some(b),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(io_err(&path, e)),
    };
    match bytes.as_deref().map(complete_lines) {
        None | Some([]) => {
            let mut head = csv::WriterBuilder::new().has_headers(false).from_writer(Vec::new());
            head.write_record(header).map_err(|e| io_err(&path, e))?;
            let head = head.into_inner().map_err(|e| io_err(&path, e.error()))?;
            write_atomic(&path, &head)?;
        }
        Some(complete) if complete.len() < bytes.as_ref().map_or(0, Vec::len) => write_atomic(&path, complete)?,
        Some(_) => {}
    }
    let file = std::fs::OpenOptions::new().append(true).open(&path).map_err(|e| io_err(&path, e))?;
    let w = csv::WriterBuilder::new().has_headers(false).from_writer(file);
    Ok(RowWriter { w, path, fsync })
}

/// Joins the rows of one or more folders of the same sweep and writes `sweep.csv`,
/// `sweep.json` (and returns the parsed rows for the pictures) into `out`, each
/// whole or not at all ([`write_atomic`]).
pub fn finalize(dirs: &[PathBuf], out: &Path) -> Result<(SweepSpec, Vec<Vec<String>>), SweepError> {
    let mut spec: Option<SweepSpec> = None;
    let mut rows: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    for d in dirs {
        let p = d.join(files::SPEC);
        let s: SweepSpec = serde_json::from_slice(&std::fs::read(&p).map_err(|e| io_err(&p, e))?)
            .map_err(|e| data_err(&p, format!("{e} (not a sweep spec this program wrote)")))?;
        match &spec {
            None => spec = Some(s),
            Some(first) if *first != s => {
                return Err(SweepError::Mismatch(format!(
                    "{} belongs to a different sweep than {}",
                    d.display(),
                    dirs[0].display()
                )));
            }
            _ => {}
        }
        let this = spec.as_ref().expect("set above");
        let rows_path = d.join(files::ROWS);
        if !rows_path.exists() {
            continue;
        }
        for (v, r) in read_rows_for(&rows_path, this)? {
            if let Some(old) = rows.insert(v, r.clone())
                && old != r
            {
                return Err(SweepError::Mismatch(format!("variant {v} has two different rows (in {})", d.display())));
            }
        }
    }
    let spec = spec.ok_or_else(|| SweepError::Mismatch("no sweep folders given".into()))?;
    let n = spec.grid.len();
    let missing: Vec<usize> = (0..n).filter(|v| !rows.contains_key(v)).collect();
    if !missing.is_empty() {
        return Err(SweepError::Mismatch(format!(
            "{} of {n} variants are missing (first: {:?}); run the missing shards or resume the sweep",
            missing.len(),
            &missing[..missing.len().min(5)]
        )));
    }
    std::fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    let csv_path = out.join(files::CSV);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header_for(&spec)).map_err(|e| io_err(&csv_path, e))?;
    for r in rows.values() {
        w.write_record(r).map_err(|e| io_err(&csv_path, e))?;
    }
    let bytes = w.into_inner().map_err(|e| io_err(&csv_path, e.error()))?;
    write_atomic(&csv_path, &bytes)?;
    let rows: Vec<Vec<String>> = rows.into_values().collect();
    let summary = summary_json(&spec, &rows);
    let json_path = out.join(files::JSON);
    let text = serde_json::to_string_pretty(&summary).map_err(|e| data_err(&json_path, e))? + "\n";
    write_atomic(&json_path, text.as_bytes())?;
    Ok((spec, rows))
}

/// Column index of `name` in a row of this grid.
pub fn column(grid: &Grid, name: &str) -> usize {
    header(grid).iter().position(|h| h == name).expect("known column")
}

/// The summary: the grid, the confusion matrix, and per axis where the class changes.
pub fn summary_json(spec: &SweepSpec, rows: &[Vec<String>]) -> Value {
    let g = &spec.grid;
    let ci = column(g, "class");
    let class_of = |r: &Vec<String>| Class::from_name(&r[ci]).expect("rows were written by this program");
    let mut counts: BTreeMap<Class, usize> = BTreeMap::new();
    for r in rows {
        *counts.entry(class_of(r)).or_default() += 1;
    }
    let c = |k: Class| counts.get(&k).copied().unwrap_or(0);
    let confusion = json!({
        "predicted_stable": {"upright": c(Class::PredictedStableUpright), "fell": c(Class::PredictedStableFell)},
        "predicted_unstable": {"upright": c(Class::PredictedUnstableUpright), "fell": c(Class::PredictedUnstableFell)},
        "infeasible_plan": c(Class::InfeasiblePlan),
        "numerical_failure": c(Class::NumericalFailure),
        "simulation_error": c(Class::SimulationError),
    });
    // Boundaries: along each axis, with the other axes fixed, where the class changes.
    let mut boundaries = Vec::new();
    for (k, axis) in g.axes.iter().enumerate() {
        let stride: usize = g.axes[k + 1..].iter().map(|a| a.values.len()).product();
        let len = axis.values.len();
        let mut changes = Vec::new();
        for base in 0..g.len() {
            if !(base / stride).is_multiple_of(len) {
                continue;
            }
            for j in 0..len.saturating_sub(1) {
                let (a, b) = (base + j * stride, base + (j + 1) * stride);
                let (ca, cb) = (class_of(&rows[a]), class_of(&rows[b]));
                if ca != cb {
                    let others: BTreeMap<&str, f64> = g
                        .axes
                        .iter()
                        .enumerate()
                        .filter(|(m, _)| *m != k)
                        .map(|(m, ax)| (ax.key.as_str(), g.variant(a)[m]))
                        .collect();
                    changes.push(json!({
                        "between": [axis.values[j], axis.values[j + 1]],
                        "from": ca.name(),
                        "to": cb.name(),
                        "others": others,
                    }));
                }
            }
        }
        boundaries.push(json!({"axis": axis.key, "changes": changes}));
    }
    let mut text = String::new();
    for a in &g.axes {
        let _ = write!(text, "{} x{} ", a.key, a.values.len());
    }
    json!({
        "base": spec.base_source,
        "grid": g.axes.iter().map(|a| json!({"key": a.key, "values": a.values})).collect::<Vec<_>>(),
        "variants": rows.len(),
        "classes": Class::ALL.iter().map(|k| (k.name().to_string(), json!(c(*k)))).collect::<serde_json::Map<_, _>>(),
        "confusion_matrix": confusion,
        "boundaries": boundaries,
        "predictors": crate::sweep::predictors::summary(spec, rows),
        "engines": engines_summary(spec, rows),
    })
}

/// With `--engine both`: how many variants the engines agree on, and rapier's
/// classes split by it; otherwise only which engine ran.
fn engines_summary(spec: &SweepSpec, rows: &[Vec<String>]) -> Value {
    if spec.engine.as_deref() != Some("both") {
        return json!({"engine": spec.engine.as_deref().unwrap_or("rapier")});
    }
    let h = header_for(spec);
    let col = |name: &str| h.iter().position(|c| c == name).expect("engine columns");
    let (ai, ci) = (col("engines_agree"), col("class"));
    let mut by_class: BTreeMap<String, [usize; 3]> = BTreeMap::new();
    let mut total = [0usize; 3];
    for r in rows {
        let k = match r.get(ai).map(String::as_str) {
            Some("1") => 0,
            Some("0") => 1,
            _ => 2,
        };
        total[k] += 1;
        by_class.entry(r[ci].clone()).or_default()[k] += 1;
    }
    let cell = |c: &[usize; 3]| json!({"agree": c[0], "disagree": c[1], "no_verdict": c[2]});
    json!({
        "engine": "both",
        "criterion": "same fell, no blow-up, fall times within 0.25 s when both fall (rapier's class)",
        "agreement": cell(&total),
        "by_rapier_class": by_class.iter().map(|(k, v)| (k.clone(), cell(v))).collect::<serde_json::Map<_, _>>(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_include_the_stop_and_lose_binary_noise() {
        let a = parse_axis("step_length_mm=10:30:10").unwrap();
        assert_eq!(a.values, vec![10.0, 20.0, 30.0]);
        let b = parse_axis("step_duration_s=0.1:0.3:0.1").unwrap();
        assert_eq!(b.values, vec![0.1, 0.2, 0.3]);
        let c = parse_axis("friction=0.05,0.2,0.8").unwrap();
        assert_eq!(c.values, vec![0.05, 0.2, 0.8]);
    }

    #[test]
    fn bad_grids_say_what_is_wrong() {
        for (spec, needle) in [
            ("step_lenght_mm=1:2:1", "unknown key `step_lenght_mm`"),
            ("step_length_mm=30:10:5", "empty range"),
            ("step_length_mm=10:30:0", "STEP must be > 0"),
            ("step_length_mm=10:abc:5", "`abc` is not a number"),
            ("step_length_mm", "expected KEY="),
            ("friction=0.1,,0.2", "is not a number"),
            ("steps=1.5,2", "whole numbers"),
        ] {
            let e = parse_axis(spec).unwrap_err().to_string();
            assert!(e.contains(needle), "`{spec}` gave `{e}`");
        }
        let e = Grid::parse(&["friction=1".into(), "friction=2".into()]).unwrap_err().to_string();
        assert!(e.contains("twice"));
    }

    #[test]
    fn variants_enumerate_the_product_first_axis_slowest() {
        let g = Grid::parse(&["step_length_mm=10,20".into(), "friction=0.1,0.2,0.3".into()]).unwrap();
        assert_eq!(g.len(), 6);
        assert_eq!(g.variant(0), vec![10.0, 0.1]);
        assert_eq!(g.variant(2), vec![10.0, 0.3]);
        assert_eq!(g.variant(3), vec![20.0, 0.1]);
        let s = g.apply(&ScenarioToml::default(), 4);
        assert_eq!(s.gait.step_length_mm, Some(20.0));
        assert_eq!(s.physics.friction, Some(0.2));
    }

    #[test]
    fn shards_partition_the_variants() {
        let shards: Vec<Shard> = (0..3).map(|k| Shard::parse(&format!("{k}/3")).unwrap()).collect();
        for i in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.owns(i)).count(), 1);
        }
        assert!(Shard::parse("3/3").is_err() && Shard::parse("1").is_err() && Shard::parse("0/0").is_err());
    }

    #[test]
    fn shard_from_slurm_and_kubernetes_environments() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| pairs.iter().find(|(n, _)| *n == k).map(|(_, v)| v.to_string())
        };
        let s = Shard::from_env(
            env(&[("SLURM_ARRAY_TASK_ID", "5"), ("SLURM_ARRAY_TASK_MIN", "1"), ("SLURM_ARRAY_TASK_COUNT", "8")]),
            None,
        )
        .unwrap()
        .unwrap();
        assert_eq!(s, Shard { index: 4, count: 8 });
        let k = Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "2")]), Some(4)).unwrap().unwrap();
        assert_eq!(k, Shard { index: 2, count: 4 });
        assert!(Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "2")]), None).is_err());
        assert_eq!(Shard::from_env(env(&[]), None).unwrap(), None);
    }

    #[test]
    fn classes_follow_prediction_and_outcome() {
        let mut r =
            VariantResult { predicted_statically_stable: true, sim: Some(SimFields::default()), ..Default::default() };
        assert_eq!(r.class(), Class::PredictedStableUpright);
        r.sim.as_mut().unwrap().fell = true;
        assert_eq!(r.class(), Class::PredictedStableFell);
        r.sim.as_mut().unwrap().numerical_failure = true;
        assert_eq!(r.class(), Class::NumericalFailure);
        r.ik_violations = 1;
        assert_eq!(r.class(), Class::InfeasiblePlan);
    }

    #[test]
    fn a_variant_whose_simulation_errors_is_not_an_infeasible_plan() {
        // A feasible plan the physics refused (SimError): no verdict, and not the
        // planner's fault; it used to be counted as infeasible_plan.
        let r = VariantResult {
            predicted_statically_stable: true,
            error: Some(VariantError::Simulation("invalid simulation setting".into())),
            ..Default::default()
        };
        assert_eq!(r.class(), Class::SimulationError);
        let g = Grid::parse(&["friction=0.5".into()]).unwrap();
        let row = row(&g, 0, &r);
        assert_eq!(row[column(&g, "class")], "simulation_error");
        assert_eq!(row[column(&g, "error")], "invalid simulation setting");
        // A planning error stays infeasible_plan.
        let p = VariantResult { error: Some(VariantError::Plan("no plan".into())), ..Default::default() };
        assert_eq!(p.class(), Class::InfeasiblePlan);
    }

    #[test]
    fn a_locked_folder_names_the_holder_and_is_free_again_when_dropped() {
        let d = std::env::temp_dir().join(format!("biped-lock-test-{}", std::process::id()));
        let first = lock_folder(&d).unwrap();
        let e = lock_folder(&d).unwrap_err();
        assert!(e.is_environment());
        assert!(e.to_string().contains(&format!("pid {}", std::process::id())), "{e}");
        assert!(check_not_locked(&d).is_err());
        drop(first);
        check_not_locked(&d).unwrap();
        drop(lock_folder(&d).unwrap());
        let _ = std::fs::remove_dir_all(&d);
    }
}
