//! Every scenario file is a test case: `scenarios/*.toml` is listed, parsed,
//! validated, planned, simulated headless, and its `[expect]` block checked.

use biped::runner::{outcome, run_scenario};
use biped::scenario::expect;
use biped::scenario::{GaitToml, Scenario};
use std::path::PathBuf;

fn scenario_files() -> Vec<PathBuf> {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios"));
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("scenarios/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn the_required_scenarios_exist() {
    let names: Vec<String> =
        scenario_files().iter().map(|p| p.file_stem().unwrap().to_string_lossy().into_owned()).collect();
    for required in ["thesis-walk", "hurried-walk", "long-stride", "ice", "push-single-support", "heavy-torso"] {
        assert!(names.iter().any(|n| n == required), "scenarios/{required}.toml is missing");
    }
}

#[test]
fn every_scenario_meets_its_expectations() {
    let mut failures = Vec::new();
    for path in scenario_files() {
        let scenario = Scenario::load(&path, &GaitToml::default())
            .unwrap_or_else(|e| panic!("{} does not load: {e}", path.display()));
        assert!(
            scenario.expect != Default::default(),
            "{}: a scenario must say what it expects ([expect])",
            path.display()
        );
        let (plan, run) = run_scenario(&scenario).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
        let checks = expect::check(&scenario.expect, &outcome(&plan, Some(&run.report)));
        let r = &run.report;
        eprintln!(
            "{}: fell {} ({:?} s), distance {:.1} mm, tilt {:.1} deg, slip {:.1}/{:.1} mm, held {}, first disagreement {:?} s, {:.1}x real time",
            scenario.name,
            r.fell,
            r.fall_time_s,
            r.distance_mm,
            r.max_tilt_deg,
            r.max_slip_mm.left,
            r.max_slip_mm.right,
            r.prediction_held,
            r.first_disagreement_s,
            r.realtime_factor
        );
        for c in checks.iter().filter(|c| c.ok != Some(true)) {
            failures.push(format!("{}: {} expected {}, got {}", scenario.name, c.key, c.expected, c.actual));
        }
    }
    assert!(failures.is_empty(), "scenario expectations failed:\n  {}", failures.join("\n  "));
}
