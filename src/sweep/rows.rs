//! A variant's result and its row: the classes (prediction against outcome),
//! the columns of `rows.csv` / `sweep.csv` and their formatting, and reading a
//! sweep's rows back (checked against its grid).

use super::grid::tidy;
use super::{Grid, SweepError, files};
use crate::store::fixed6 as num;
use crate::store::{self, RowWriter};
use serde::{Deserialize, Serialize};
use std::path::Path;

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
    /// With `--engine both`: the same samples in MuJoCo, `(verdicts, falls)`.
    pub mujoco: Option<(usize, usize)>,
}

/// The columns `--samples` adds after [`RESULT_COLUMNS`]: P(fall) over the
/// samples with a verdict, with its 95 % Wilson interval.
pub const SAMPLE_COLUMNS: [&str; 6] =
    ["samples", "sample_verdicts", "sample_falls", "p_fall", "p_fall_lo", "p_fall_hi"];

/// The columns `--engine both --samples` adds after [`ENGINE_COLUMNS`]: the same
/// perturbed robots in MuJoCo, P(fall) with its 95 % Wilson interval.
pub const MUJOCO_SAMPLE_COLUMNS: [&str; 5] =
    ["mujoco_sample_verdicts", "mujoco_sample_falls", "mujoco_p_fall", "mujoco_p_fall_lo", "mujoco_p_fall_hi"];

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
        if let Some(c) = &r.samples {
            let (verdicts, falls) = c.mujoco.unwrap_or_default();
            let p = crate::robustness::stats::Proportion::new(falls, verdicts);
            out.extend([verdicts.to_string(), falls.to_string()]);
            out.extend([p.estimate, p.lo, p.hi].map(o));
        }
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
        if spec.samples.is_some() {
            h.extend(MUJOCO_SAMPLE_COLUMNS.iter().map(|s| s.to_string()));
        }
    }
    h
}

/// Column index of `name` in a row of this grid.
pub fn column(grid: &Grid, name: &str) -> usize {
    header(grid).iter().position(|h| h == name).expect("known column")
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
    for (line, v, rec) in store::read_numbered_rows(path, &want, grid.len(), ("variant", "grid", "sweep"))? {
        let bad =
            |what: String| store::StoreError::data(path, format!("line {line}: {what} (not a row of this sweep)"));
        for (k, (axis, want_v)) in grid.axes.iter().zip(grid.variant(v)).enumerate() {
            if rec[1 + k] != *tidy(want_v).to_string() {
                return Err(
                    bad(format!("{} = `{}`, but variant {v} has {}", axis.key, &rec[1 + k], tidy(want_v))).into()
                );
            }
        }
        if Class::from_name(&rec[class_col]).is_none() {
            return Err(bad(format!("unknown class `{}`", &rec[class_col])).into());
        }
        out.push((v, rec));
    }
    Ok(out)
}

/// Opens `rows.csv` for appending. A new file (or one killed before its header was
/// complete) is created whole with its header; a torn last line is dropped by writing
/// the complete lines to a new file and renaming it over the old one,
/// so a kill during the repair loses nothing ([`store::open_rows`]). `fsync`: fsync every row (the default;
/// `BIPED_SWEEP_FSYNC=0` turns it off, see docs/reliability.md).
pub fn open_rows(out: &Path, grid: &Grid, fsync: bool) -> Result<RowWriter, SweepError> {
    Ok(store::open_rows(&out.join(files::ROWS), &header(grid), fsync)?)
}

/// The rows with the class MuJoCo's outcome gives (`--engine both`), for its map.
pub fn mujoco_class_rows(spec: &SweepSpec, rows: &[Vec<String>]) -> Vec<Vec<String>> {
    let h = header_for(spec);
    let col = |name: &str| h.iter().position(|c| c == name).expect("known column");
    let (ci, si, fi, ni) =
        (col("class"), col("predicted_statically_stable"), col("mujoco_fell"), col("mujoco_numerical_failure"));
    rows.iter()
        .map(|r| {
            let mut r = r.clone();
            let class = match (r[si].as_str(), r[fi].as_str(), r[ni].as_str()) {
                _ if r[ci] == Class::InfeasiblePlan.name() => Class::InfeasiblePlan,
                (_, "", _) => Class::SimulationError,
                (_, _, "1") => Class::NumericalFailure,
                ("1", "0", _) => Class::PredictedStableUpright,
                ("1", _, _) => Class::PredictedStableFell,
                (_, "0", _) => Class::PredictedUnstableUpright,
                _ => Class::PredictedUnstableFell,
            };
            r[ci] = class.name().to_string();
            r
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
