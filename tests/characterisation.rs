//! Characterisation suite: what the code produced, pinned, so that a change of
//! behaviour shows as a reviewed diff of a file, not as a mystery failure.
//!
//! These are **not** checks against an independent reference (those live in the
//! other tests: the thesis's DH table, closed-form physics, FK(IK(x)) = x, a
//! second engine). They say "this is what the tree computed when the file was
//! last regenerated", nothing more.
//!
//! * `tests/characterisation/scenarios.json`: the full `report.json` fields of
//!   every shipped scenario (`scenarios/*.toml`, simulated as `biped simulate`
//!   does), the machine-timing fields removed;
//! * `tests/characterisation/plans.json`: the plan-level figures quoted in the
//!   docs and tests (the thesis walk's static margin, 17.6 mm; its planned-ZMP
//!   margin, 15.3 mm; ...).
//!
//! Floats compare to 1e-6 relative (1e-9 absolute): a reordering of floating
//! point sums passes, a change of behaviour does not. After an intended change,
//! regenerate and review the diff:
//!
//! ```text
//! BIPED_BLESS=1 cargo test --test characterisation
//! git diff tests/characterisation/
//! ```

use biped::runner::run_scenario;
use biped::scenario::{GaitToml, Scenario};
use serde_json::{Map, Value, json};
use std::path::{Path, PathBuf};

const TIMING: [&str; 3] = ["wall_time_s", "steps_per_wall_s", "realtime_factor"];

fn golden_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/characterisation").join(name)
}

/// The differences between `got` and `want` (at most a few dozen), with their JSON paths.
fn differences(got: &Value, want: &Value, path: &str, out: &mut Vec<String>) {
    if out.len() > 40 {
        return;
    }
    match (got, want) {
        (Value::Object(a), Value::Object(b)) => {
            for k in a.keys().chain(b.keys().filter(|k| !a.contains_key(*k))) {
                match (a.get(k), b.get(k)) {
                    (Some(x), Some(y)) => differences(x, y, &format!("{path}.{k}"), out),
                    (Some(_), None) => out.push(format!("{path}.{k}: new field")),
                    (None, _) => out.push(format!("{path}.{k}: field gone")),
                }
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                differences(x, y, &format!("{path}[{i}]"), out);
            }
        }
        (Value::Number(a), Value::Number(b)) => {
            let (x, y) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            if (x - y).abs() > 1e-9 + 1e-6 * y.abs() {
                out.push(format!("{path}: {x} (pinned {y})"));
            }
        }
        (a, b) if a == b => {}
        (a, b) => out.push(format!("{path}: {a} (pinned {b})")),
    }
}

/// Compares `got` with the pinned file, or rewrites it under `BIPED_BLESS=1`.
fn check_against(name: &str, got: Value) {
    let path = golden_path(name);
    if std::env::var_os("BIPED_BLESS").is_some() {
        std::fs::write(&path, serde_json::to_string_pretty(&got).unwrap() + "\n").unwrap();
        eprintln!("wrote {}", path.display());
        return;
    }
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!("{}: {e}; regenerate with BIPED_BLESS=1 cargo test --test characterisation", path.display())
    });
    let want: Value = serde_json::from_str(&text).unwrap();
    let mut diffs = Vec::new();
    differences(&got, &want, "", &mut diffs);
    assert!(
        diffs.is_empty(),
        "behaviour changed against {} ({} differences):\n  {}\n\
         If the change is intended, regenerate with `BIPED_BLESS=1 cargo test --test characterisation` \
         and review `git diff tests/characterisation/`.",
        path.display(),
        diffs.len(),
        diffs.join("\n  ")
    );
}

fn scenario_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_shipped_scenario_reports_as_pinned() {
    let mut all = Map::new();
    all.insert(
        "_about".into(),
        json!("report.json of every scenarios/*.toml without the timing fields; a characterisation (tests/characterisation.rs)"),
    );
    for path in scenario_files() {
        let scenario = Scenario::load(&path, &GaitToml::default()).unwrap();
        let (_, run) = run_scenario(&scenario).unwrap();
        let mut v = serde_json::to_value(&run.report).unwrap();
        for k in TIMING {
            v.as_object_mut().unwrap().remove(k);
        }
        all.insert(path.file_stem().unwrap().to_string_lossy().into_owned(), v);
    }
    check_against("scenarios.json", Value::Object(all));
}

#[test]
fn the_plan_figures_the_docs_quote_are_as_pinned() {
    let robot = biped_model::Robot::thesis();
    let mut all = Map::new();
    all.insert("_about".into(), json!("plan-level figures quoted in the docs and tests; a characterisation"));
    let hurried = {
        let mut c = biped_gait::PlanConfig::thesis();
        c.params.step_duration_s = 0.5;
        c
    };
    for (name, cfg) in [
        ("thesis_cubic", biped_gait::PlanConfig::thesis()),
        ("hurried_cubic_0_5_s", hurried),
        (
            "thesis_bspline",
            biped_gait::PlanConfig { interp: biped_gait::Interpolation::BSpline, ..biped_gait::PlanConfig::thesis() },
        ),
    ] {
        let plan = biped_gait::plan(&robot, &cfg).unwrap();
        let zmp = biped_gait::planned_zmp(&robot, &plan).unwrap();
        let zmp_margin_mm = zmp.as_deref().map(|z| biped_gait::zmp::min_zmp_margin_m(z) * 1e3);
        let max_zmp_cog_gap_mm = zmp.as_deref().map(|z| z.iter().map(|s| s.gap_m).fold(0.0, f64::max) * 1e3);
        let origins = biped_gait::planned_ukks_origins(&robot, &plan, nalgebra::Point3::origin());
        let max_sideways_mm = origins.iter().map(|o| o.y.abs()).fold(0.0, f64::max) * 1e3;
        all.insert(
            name.into(),
            json!({
                "samples": plan.samples.len(),
                "statically_stable": plan.statically_stable(),
                "min_static_margin_mm": plan.min_margin_m() * 1e3,
                "min_zmp_margin_mm": zmp_margin_mm,
                "max_zmp_cog_gap_mm": max_zmp_cog_gap_mm,
                "torso_max_sideways_mm": max_sideways_mm,
                "torso_forward_mm": (origins[origins.len() - 1].x - origins[0].x) * 1e3,
            }),
        );
    }
    check_against("plans.json", Value::Object(all));
}

/// The cross-check of every shipped scenario (`biped crosscheck`'s comparison
/// block, MuJoCo's default settings), pinned: which scenarios the engines agree
/// on, both engines' fall times, distances and the rest. Feature `mujoco`.
#[cfg(feature = "mujoco")]
#[test]
fn every_shipped_scenario_cross_checks_as_pinned() {
    use biped::crosscheck::{compare, simulate_mujoco};
    let mut all = Map::new();
    all.insert(
        "_about".into(),
        json!(
            "crosscheck.json's comparison of every scenarios/*.toml (MuJoCo 3.17.0, default settings) without \
               the steps-per-second fields; a characterisation (tests/characterisation.rs)"
        ),
    );
    for path in scenario_files() {
        let scenario = Scenario::load(&path, &GaitToml::default()).unwrap();
        let robot = biped::runner::robot_for(&scenario).unwrap();
        let plan = biped_gait::plan(&robot, &scenario.plan).unwrap();
        let (trace, cfg) = biped::runner::step_physics(&robot, &plan, &scenario.physics, None).unwrap();
        let rapier = biped_sim::rejudge(&robot, &plan, &trace, &cfg.criteria()).unwrap();
        let (mujoco, _, _) = simulate_mujoco(&robot, &plan, &scenario.physics, &Default::default(), None).unwrap();
        let mut v = serde_json::to_value(compare::compare(&rapier, &mujoco)).unwrap();
        v.as_object_mut().unwrap().remove("steps_per_wall_s");
        all.insert(path.file_stem().unwrap().to_string_lossy().into_owned(), v);
    }
    check_against("crosscheck.json", Value::Object(all));
}
