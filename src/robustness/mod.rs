//! Robustness runs: how sure a verdict is when the physical robot is not the
//! model. N perturbed robots (drawn from the scenario's `[uncertainty]`,
//! [`crate::scenario::uncertainty`]) execute the plan made for the nominal robot
//! (the planner does not know the error); the rows, the fall probability with
//! its interval, the parameters that matter.
//!
//! Sample `i`'s parameters depend only on `(seed, i)`
//! ([`Uncertainty::sample`](crate::scenario::uncertainty::Uncertainty::sample)), so the
//! rows are the same for any number of threads, any shard split and a resumed
//! run. The machinery is the sweep's: the folder lock, rows appended, flushed
//! and fsynced one by one ([`crate::store::RowWriter`]), resume from `rows.csv`,
//! whole-or-nothing writes of the final files ([`crate::store::write_atomic`]),
//! shards joined by [`finalize`] (`biped robustness merge`) into the bytes a
//! single run writes.
//!
//! Files in the output folder: `robustness-spec.json` (what the run is: the
//! scenario's text, the uncertainty's, seed and sample count), `rows.csv` (one
//! row per sample: its parameters and its outcome; sorted by sample at the
//! end), `robustness.json` ([`summary`]), `worst.toml` (the worst sample as a
//! plain scenario, [`worst_scenario`]) and the PNGs of [`plots`].

pub mod plots;
pub mod stats;

use crate::runner::simulate_physics;
use crate::scenario::uncertainty::{Dist, Uncertainty, perturbation_table, resolve_perturbation, resolve_uncertainty};
use crate::scenario::{ExpectToml, Scenario, ScenarioToml};
use crate::store::{self, StoreError};
use crate::sweep::SweepError;
use biped_gait::Plan;
use biped_model::Robot;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use stats::{Proportion, Quantiles, spearman};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Output file names.
pub mod files {
    /// What the run is.
    pub const SPEC: &str = "robustness-spec.json";
    /// One row per sample.
    pub const ROWS: &str = "rows.csv";
    /// The summary.
    pub const JSON: &str = "robustness.json";
    /// The worst sample as a scenario.
    pub const WORST: &str = "worst.toml";
}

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

/// The outcome columns of a row, after `sample` and the parameters.
pub const OUTCOME_COLUMNS: [&str; 13] = [
    "class",
    "fell",
    "fall_time_s",
    "numerical_failure",
    "distance_mm",
    "lateral_drift_mm",
    "max_tilt_deg",
    "max_slip_mm",
    "simulated_min_margin_mm",
    "prediction_held",
    "balance_lost",
    "balance_lost_s",
    "error",
];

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

/// The `[uncertainty]` table of an `--uncertainty` file (any scenario file; only
/// this table is used).
pub fn uncertainty_file(
    src: &str,
    text: &str,
) -> anyhow::Result<BTreeMap<String, crate::scenario::uncertainty::DistToml>> {
    match ScenarioToml::parse(text, src)?.uncertainty {
        Some(t) => Ok(t),
        None => anyhow::bail!("{src}: no [uncertainty] table (expected one, for --uncertainty)"),
    }
}

/// Gives `scenario` the uncertainty of an `--uncertainty` file's `table`,
/// validated against the scenario's servo with that file's name in the messages.
pub fn use_uncertainty_file(
    scenario: &mut Scenario,
    src: &str,
    table: &BTreeMap<String, crate::scenario::uncertainty::DistToml>,
) -> Result<(), crate::scenario::ScenarioError> {
    scenario.uncertainty = resolve_uncertainty(src, table, &scenario.physics.servo.model)?;
    Ok(())
}

/// The CSV header: `sample`, the parameter columns, [`OUTCOME_COLUMNS`].
pub fn header(u: &Uncertainty) -> Vec<String> {
    std::iter::once("sample".to_string())
        .chain(u.columns())
        .chain(OUTCOME_COLUMNS.iter().map(|s| s.to_string()))
        .collect()
}

/// Sample `i`'s parameter fields as written in a row (shortest exact decimal).
pub fn parameter_fields(u: &Uncertainty, seed: u64, i: usize) -> Vec<String> {
    u.sample(seed, i as u64).into_iter().flat_map(|(_, v)| v.into_iter().map(|x| x.to_string())).collect()
}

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

fn num(v: f64) -> String {
    if v.is_finite() { format!("{v:.6}") } else { v.to_string() }
}

/// Plans nothing (the plan is shared), simulates sample `i`: its row and its class.
pub fn run_sample(setup: &Setup, i: usize) -> (Vec<String>, String) {
    let u = &setup.scenario.uncertainty;
    let mut row = vec![i.to_string()];
    row.extend(parameter_fields(u, setup.spec.seed, i));
    let origin = format!("{} sample {i}", setup.spec.scenario_source);
    let result = sample_physics(&setup.scenario, setup.toml.perturbation.as_ref(), setup.spec.seed, i, &origin)
        .and_then(|physics| {
            simulate_physics(&setup.robot, &setup.plan, &physics, None).map_err(|e| format!("{origin}: {e}"))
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

fn io_err(path: &Path, e: impl std::fmt::Display) -> SweepError {
    StoreError::io(path, e).into()
}

/// Prepares an output folder: writes the spec, or checks that the one there is
/// the same run; returns the samples already in `rows.csv` (checked: each row's
/// parameters must be its sample's).
pub fn prepare(out: &Path, setup: &Setup) -> Result<std::collections::BTreeSet<usize>, SweepError> {
    std::fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    let spec_path = out.join(files::SPEC);
    if spec_path.exists() {
        let old = read_spec(out)?;
        if old != setup.spec {
            return Err(SweepError::Mismatch(format!(
                "{} holds a different robustness run (other scenario, uncertainty, seed or sample count); \
                 use another --out or delete it",
                out.display()
            )));
        }
    } else {
        let text = serde_json::to_string_pretty(&setup.spec).expect("a spec serialises") + "\n";
        store::write_atomic(&spec_path, text.as_bytes())?;
    }
    let rows = out.join(files::ROWS);
    if !rows.exists() {
        return Ok(Default::default());
    }
    Ok(read_rows(&rows, setup)?.into_keys().collect())
}

fn read_spec(dir: &Path) -> Result<RobustnessSpec, SweepError> {
    let p = dir.join(files::SPEC);
    let bytes = std::fs::read(&p).map_err(|e| io_err(&p, e))?;
    serde_json::from_slice(&bytes)
        .map_err(|e| StoreError::data(&p, format!("{e} (not a robustness spec this program wrote)")).into())
}

/// The rows of a rows file, by sample, each checked against its sample's parameters.
pub fn read_rows(path: &Path, setup: &Setup) -> Result<BTreeMap<usize, Vec<String>>, SweepError> {
    let u = &setup.scenario.uncertainty;
    let want = header(u);
    let class_col = want.iter().position(|h| h == "class").expect("a class column");
    let mut out = BTreeMap::new();
    for (line, i, rec) in
        store::read_numbered_rows(path, &want, setup.spec.samples, ("sample", "run", "robustness run"))?
    {
        let bad = |what: String| -> SweepError {
            StoreError::data(path, format!("line {line}: {what} (not a row of this run)")).into()
        };
        let params = parameter_fields(u, setup.spec.seed, i);
        if rec[1..1 + params.len()] != params[..] {
            return Err(bad(format!("the parameters are not sample {i}'s of seed {}", setup.spec.seed)));
        }
        if !["upright", "fell", "numerical_failure", "error"].contains(&rec[class_col].as_str()) {
            return Err(bad(format!("unknown class `{}`", rec[class_col])));
        }
        if let Some(old) = out.insert(i, rec.clone())
            && old != rec
        {
            return Err(bad(format!("sample {i} twice, with different rows")));
        }
    }
    Ok(out)
}

/// Opens the rows file of a locked folder for appending (the header written if new).
pub fn open_rows(out: &Path, setup: &Setup, fsync: bool) -> Result<store::RowWriter, SweepError> {
    Ok(store::open_rows(&out.join(files::ROWS), &header(&setup.scenario.uncertainty), fsync)?)
}

/// The finished run's rows, by sample, and the setup they belong to.
pub struct Finished {
    /// The run.
    pub setup: Setup,
    /// Every sample's row, in order.
    pub rows: Vec<Vec<String>>,
    /// The summary written to `robustness.json`.
    pub summary: Value,
}

/// Joins the rows of one or more folders of the same run and writes `rows.csv`
/// (sorted by sample), `robustness.json` and `worst.toml` into `out`, each
/// whole or not at all. Every sample must be there.
pub fn finalize(dirs: &[PathBuf], out: &Path) -> anyhow::Result<Finished> {
    let mut spec: Option<RobustnessSpec> = None;
    for d in dirs {
        let s = read_spec(d)?;
        match &spec {
            None => spec = Some(s),
            Some(first) if *first != s => {
                return Err(SweepError::Mismatch(format!(
                    "{} belongs to a different robustness run than {}",
                    d.display(),
                    dirs[0].display()
                ))
                .into());
            }
            _ => {}
        }
    }
    let spec = spec.ok_or_else(|| SweepError::Mismatch("no robustness folders given".into()))?;
    let setup = match setup(spec)? {
        Ok(s) => s,
        Err(e) => anyhow::bail!(e),
    };
    let mut rows: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    for d in dirs {
        let p = d.join(files::ROWS);
        if !p.exists() {
            continue;
        }
        for (i, r) in read_rows(&p, &setup)? {
            if let Some(old) = rows.insert(i, r.clone())
                && old != r
            {
                return Err(
                    SweepError::Mismatch(format!("sample {i} has two different rows (in {})", d.display())).into()
                );
            }
        }
    }
    let n = setup.spec.samples;
    let missing: Vec<usize> = (0..n).filter(|i| !rows.contains_key(i)).collect();
    if !missing.is_empty() {
        return Err(SweepError::Mismatch(format!(
            "{} of {n} samples are missing (first: {:?}); run the missing shards or resume the run",
            missing.len(),
            &missing[..missing.len().min(5)]
        ))
        .into());
    }
    std::fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    let spec_text = serde_json::to_string_pretty(&setup.spec)? + "\n";
    store::write_atomic(&out.join(files::SPEC), spec_text.as_bytes())?;
    let rows: Vec<Vec<String>> = rows.into_values().collect();
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header(&setup.scenario.uncertainty))?;
    for r in &rows {
        w.write_record(r)?;
    }
    store::write_atomic(&out.join(files::ROWS), &w.into_inner().map_err(|e| e.into_error())?)?;
    let summary = summary(&setup, &rows);
    store::write_atomic(&out.join(files::JSON), (serde_json::to_string_pretty(&summary)? + "\n").as_bytes())?;
    if let Some(i) = worst(&setup, &rows) {
        store::write_atomic(&out.join(files::WORST), worst_scenario(&setup, i, &rows[i])?.as_bytes())?;
    } else {
        let _ = std::fs::remove_file(out.join(files::WORST));
    }
    Ok(Finished { setup, rows, summary })
}

/// A parsed outcome of one row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowOutcome {
    /// A verdict (upright or fell), not a numerical failure or an error.
    pub verdict: bool,
    /// Fell.
    pub fell: bool,
    /// When, s.
    pub fall_time_s: Option<f64>,
    /// The static prediction held.
    pub prediction_held: bool,
    /// The balance analysis says balance was lost.
    pub balance_lost: bool,
    /// Torso forward travel, mm.
    pub distance_mm: Option<f64>,
    /// Largest tilt, deg.
    pub max_tilt_deg: Option<f64>,
    /// Largest slip, mm.
    pub max_slip_mm: Option<f64>,
    /// Smallest simulated margin, mm.
    pub margin_mm: Option<f64>,
}

/// Column index of `name` in the rows of `u`.
pub fn column(u: &Uncertainty, name: &str) -> usize {
    header(u).iter().position(|h| h == name).expect("a known column")
}

/// The outcome of a row.
pub fn outcome(u: &Uncertainty, r: &[String]) -> RowOutcome {
    let f = |name: &str| r[column(u, name)].parse::<f64>().ok();
    let flag = |name: &str| r[column(u, name)] == "1";
    let class = &r[column(u, "class")];
    RowOutcome {
        verdict: class == "upright" || class == "fell",
        fell: class == "fell",
        fall_time_s: f("fall_time_s"),
        prediction_held: flag("prediction_held"),
        balance_lost: flag("balance_lost"),
        distance_mm: f("distance_mm"),
        max_tilt_deg: f("max_tilt_deg"),
        max_slip_mm: f("max_slip_mm"),
        margin_mm: f("simulated_min_margin_mm"),
    }
}

/// The worst sample: among those with a verdict, a fall before no fall, the
/// earliest fall first; among upright ones the smallest simulated margin. `None`
/// when no sample has a verdict.
pub fn worst(setup: &Setup, rows: &[Vec<String>]) -> Option<usize> {
    let u = &setup.scenario.uncertainty;
    let key = |r: &Vec<String>| {
        let o = outcome(u, r);
        (!o.fell, if o.fell { o.fall_time_s.unwrap_or(0.0) } else { o.margin_mm.unwrap_or(f64::NEG_INFINITY) })
    };
    (0..rows.len()).filter(|&i| outcome(u, &rows[i]).verdict).min_by(|&a, &b| {
        let (ka, kb) = (key(&rows[a]), key(&rows[b]));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1)).then(a.cmp(&b))
    })
}

/// The worst sample as a plain scenario: the run's scenario with that sample's
/// `[perturbation]` and an `[expect]` of its outcome, so `biped simulate
/// worst.toml` replays it and checks that it came out the same (exit 0).
pub fn worst_scenario(setup: &Setup, i: usize, row: &[String]) -> anyhow::Result<String> {
    let u = &setup.scenario.uncertainty;
    let o = outcome(u, row);
    let mut t = setup.toml.clone();
    t.uncertainty = None;
    t.perturbation = Some(perturbation_of(setup, i));
    t.name = Some(format!("{}-sample-{i}", setup.scenario.name));
    t.description = Some(format!(
        "Sample {i} of the robustness run of {} (seed {}, {} samples): its worst sample",
        setup.spec.scenario_source, setup.spec.seed, setup.spec.samples
    ));
    // A relative URDF path was relative to the scenario's folder, not to this file's.
    if let Some(urdf) = &t.urdf {
        let p = setup.spec.scenario_dir.as_deref().map_or(urdf.clone(), |d| d.join(urdf));
        t.urdf = Some(std::path::absolute(&p).unwrap_or(p));
    }
    let d = o.distance_mm.unwrap_or(0.0);
    t.expect = ExpectToml {
        fell: Some(o.fell),
        numerical_failure: Some(false),
        prediction_held: Some(o.prediction_held),
        // The row's distance is rounded to 1 um; the replay is the same run.
        distance_mm_at_least: Some(d - 0.001),
        distance_mm_at_most: Some(d + 0.001),
        ..Default::default()
    };
    let body = toml::to_string(&t)?;
    Ok(format!(
        "# The worst sample ({}) of `biped robustness {} --samples {} --seed {}`.\n\
         # Replay: biped simulate THIS_FILE (add --rrd FILE to watch it); [expect] is the sample's outcome.\n\
         # [perturbation] holds the sampled values (units in the key names; per joint/link arrays\n\
         # are left leg then right in thesis order, com_offset_mm and inertia_scale start with the torso).\n\n{body}",
        if o.fell { format!("fell at {:.3} s", o.fall_time_s.unwrap_or(0.0)) } else { "upright".into() },
        setup.spec.scenario_source,
        setup.spec.samples,
        setup.spec.seed
    ))
}

fn dist_json(d: &Dist) -> Value {
    match d {
        Dist::Uniform { min, max } => json!({"dist": "uniform", "min": min, "max": max}),
        Dist::Normal { mean, sd, min, max } => {
            json!({"dist": "normal", "mean": mean, "sd": sd, "min": min, "max": max})
        }
        Dist::Choice(v) => json!({"dist": "choice", "values": v}),
    }
}

/// One parameter's line of the sensitivity ranking.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// The column (`friction`, `backlash_deg.l_knee`).
    pub parameter: String,
    /// Spearman's rank correlation with the outcome in the worst-sample order
    /// ([`severity`]; `None`: the parameter does not vary). Negative: larger
    /// values make it worse.
    pub spearman_rho: Option<f64>,
    /// Spearman's rank correlation with the simulated margin alone.
    pub spearman_rho_margin: Option<f64>,
    /// Spearman's rank correlation with the fall (0/1) (`None`: either does not vary).
    pub spearman_rho_fall: Option<f64>,
    /// P(fall) among the samples in the parameter's lowest quarter.
    pub p_fall_lowest_quarter: Proportion,
    /// P(fall) among the samples in the parameter's highest quarter.
    pub p_fall_highest_quarter: Proportion,
    /// What the ranking sorts by: |spearman_rho| (0 when undefined).
    pub score: f64,
}

/// How good a sample's outcome is, as a number whose order is the
/// worst-sample order ([`worst`]): every fall below every upright sample, an
/// earlier fall below a later one, an upright sample by its simulated margin
/// (mm; none counts as the lowest). Only its order is used.
pub fn severity(o: &RowOutcome) -> f64 {
    if o.fell { -1e9 + o.fall_time_s.unwrap_or(0.0) } else { o.margin_mm.unwrap_or(-1e8) }
}

/// The method, in words, for the summary.
pub const SENSITIVITY_METHOD: &str = "Parameters ranked by |Spearman rank correlation| between the parameter's \
     value and the outcome in the worst-sample order: every fall below every upright sample, an earlier fall below \
     a later one, upright samples by their simulated minimum static margin (the simulated COG's distance inside the \
     polygon of the feet in contact, negative outside). Why: it is defined in every sample, so the ranking works \
     at P(fall) = 0 or 1, where a split by outcome is empty, and a fall counts as worse than any margin; a rank \
     correlation needs no model of the relation and no scale for mixing fall times with margins. Beside it: the rank \
     correlation with the margin alone and with the fall (0/1), and P(fall) in the lowest and highest quarter of \
     each parameter (Wilson 95 %). A parameter that does not vary has no correlation, scores 0 and ranks last; with \
     n samples, |rho| below about 2/sqrt(n) is noise.";

/// The ranking over every parameter column, strongest first.
pub fn sensitivity(u: &Uncertainty, rows: &[Vec<String>]) -> Vec<Sensitivity> {
    let kept: Vec<&Vec<String>> = rows.iter().filter(|r| outcome(u, r).verdict).collect();
    let margin: Vec<f64> = kept.iter().map(|r| outcome(u, r).margin_mm.unwrap_or(f64::NEG_INFINITY)).collect();
    let fell: Vec<f64> = kept.iter().map(|r| f64::from(u8::from(outcome(u, r).fell))).collect();
    let severity: Vec<f64> = kept.iter().map(|r| severity(&outcome(u, r))).collect();
    let mut out: Vec<Sensitivity> = u
        .columns()
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let x: Vec<f64> = kept.iter().map(|r| r[1 + k].parse().unwrap_or(f64::NAN)).collect();
            let q = Quantiles::of(x.iter().copied());
            let split = |keep: &dyn Fn(f64) -> bool| {
                let sel: Vec<usize> = (0..x.len()).filter(|&j| keep(x[j])).collect();
                Proportion::new(sel.iter().filter(|&&j| fell[j] > 0.5).count(), sel.len())
            };
            let (p25, p75) = (q.p25.unwrap_or(f64::NAN), q.p75.unwrap_or(f64::NAN));
            let rho = spearman(&x, &severity);
            Sensitivity {
                parameter: name.clone(),
                spearman_rho: rho,
                spearman_rho_margin: spearman(&x, &margin),
                spearman_rho_fall: spearman(&x, &fell),
                p_fall_lowest_quarter: split(&|v| v <= p25),
                p_fall_highest_quarter: split(&|v| v >= p75),
                score: rho.map_or(0.0, f64::abs),
            }
        })
        .collect();
    // Stable: equal scores keep the columns' order.
    out.sort_by(|a, b| b.score.total_cmp(&a.score));
    out
}

/// `robustness.json`: the run, the probabilities with their intervals, the
/// quantiles, the sensitivity ranking, the worst sample. No clock, no path of
/// the output folder: the same rows give the same bytes.
pub fn summary(setup: &Setup, rows: &[Vec<String>]) -> Value {
    let u = &setup.scenario.uncertainty;
    let outs: Vec<RowOutcome> = rows.iter().map(|r| outcome(u, r)).collect();
    let verdicts: Vec<&RowOutcome> = outs.iter().filter(|o| o.verdict).collect();
    let n = verdicts.len();
    let count = |f: &dyn Fn(&RowOutcome) -> bool| verdicts.iter().filter(|o| f(o)).count();
    let class_count = |c: &str| rows.iter().filter(|r| r[column(u, "class")] == c).count();
    let q = |f: &dyn Fn(&RowOutcome) -> Option<f64>| Quantiles::of(verdicts.iter().filter_map(|o| f(o)));
    let ranking = sensitivity(u, rows);
    let worst = worst(setup, rows).map(|i| {
        let o = outs[i];
        json!({
            "sample": i,
            "fell": o.fell,
            "fall_time_s": o.fall_time_s,
            "simulated_min_margin_mm": o.margin_mm,
            "distance_mm": o.distance_mm,
            "file": files::WORST,
            "rule": "a fall before no fall; the earliest fall; else the smallest simulated margin",
        })
    });
    json!({
        "scenario": setup.spec.scenario_source,
        "uncertainty_source": setup.spec.uncertainty_source.as_deref().unwrap_or(&setup.spec.scenario_source),
        "seed": setup.spec.seed,
        "samples": setup.spec.samples,
        "uncertainty": u.params.iter().map(|(k, d)| {
            let mut v = dist_json(d);
            v["key"] = json!(k.name);
            v["components"] = json!(k.shape.len());
            v
        }).collect::<Vec<_>>(),
        "plan": {
            "statically_stable": setup.plan.statically_stable(),
            "min_margin_mm": setup.plan.min_margin_m() * 1e3,
        },
        "classes": {
            "upright": class_count("upright"),
            "fell": class_count("fell"),
            "numerical_failure": class_count("numerical_failure"),
            "error": class_count("error"),
        },
        "interval": "95 % Wilson score interval over the samples with a verdict (upright or fell)",
        "p_fall": Proportion::new(count(&|o| o.fell), n),
        "p_prediction_held": Proportion::new(count(&|o| o.prediction_held), n),
        "p_balance_lost": Proportion::new(count(&|o| o.balance_lost), n),
        "quantiles": {
            "distance_mm": q(&|o| o.distance_mm),
            "max_tilt_deg": q(&|o| o.max_tilt_deg),
            "max_slip_mm": q(&|o| o.max_slip_mm),
            "simulated_min_margin_mm": q(&|o| o.margin_mm),
            "fall_time_s": q(&|o| o.fall_time_s),
        },
        "sensitivity": {
            "method": SENSITIVITY_METHOD,
            "ranking": ranking,
        },
        "worst": worst,
    })
}
