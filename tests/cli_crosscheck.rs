//! `biped crosscheck`, run as a user runs it: the thesis walk (DX-117, falls in
//! rapier at 0.89 s) and the ideal-servo thesis walk (walks in rapier) in both
//! engines, the reports' shape, determinism of the MuJoCo side, and the
//! message and exit code without MuJoCo.
//!
//! The verdicts asserted here (which scenario the engines agree on, fall times)
//! are **characterisations**: measured with `biped crosscheck SCENARIO` and
//! pinned, with the README's *Cross-check (MuJoCo)* table as their record; the
//! agreement criteria themselves were stated before the first run
//! (`src/crosscheck/compare.rs`). If a change moves them, re-measure with that
//! command and update both the README table and these values.

mod mujoco_support;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn biped(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biped"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("run biped")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("biped-cli-crosscheck-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

/// Runs the cross-check of a scenario; returns (exit code, crosscheck.json, out dir).
fn crosscheck(scenario: &str, name: &str) -> (i32, Value, PathBuf) {
    let out = temp(name);
    let o = biped(&["crosscheck", scenario, "--out", out.to_str().unwrap(), "--json"]);
    let code = o.status.code().expect("an exit code");
    assert!(code == 0 || code == 4, "crosscheck {scenario}: exit {code}: {}", String::from_utf8_lossy(&o.stderr));
    let printed: Value = serde_json::from_slice(&o.stdout).expect("--json prints crosscheck.json");
    assert_eq!(printed, read_json(&out.join("crosscheck.json")));
    (code, printed, out)
}

/// Both reports have the same fields (computed the same way: MuJoCo's trace
/// judged by the same monitors), and MuJoCo's trace says it is MuJoCo's.
fn same_report_shape(out: &Path) {
    let r = read_json(&out.join("rapier/report.json"));
    let m = read_json(&out.join("mujoco/report.json"));
    let keys = |v: &Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&r), keys(&m), "rapier and MuJoCo reports differ in their fields");
    let trace = std::fs::read_to_string(out.join("mujoco/trace.csv")).unwrap();
    let meta: Value = serde_json::from_str(trace.lines().next().unwrap().strip_prefix("# ").unwrap()).unwrap();
    assert_eq!(meta["engine"], "mujoco");
    for f in ["model.xml", "input.json", "walk.py", "sim.csv"] {
        assert!(out.join("mujoco").join(f).is_file(), "mujoco/{f} missing");
    }
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn thesis_walk_falls_in_both_engines_at_about_the_same_time() {
    if !mujoco_support::mujoco_available() {
        return;
    }
    let (code, v, out) = crosscheck("scenarios/thesis-walk.toml", "thesis");
    same_report_shape(&out);
    let c = &v["comparison"];
    // Characterisation (README table): both fall sideways, rapier at 0.886 s,
    // MuJoCo at 0.805 s (0.754 s before the backlash stops were made stiff);
    // the engines agree by the stated criteria.
    assert_eq!(c["fell"]["rapier"], true);
    assert_eq!(c["fell"]["mujoco"], true);
    assert!((num(&c["fall_time_s"]["rapier"]) - 0.886).abs() < 0.02, "{}", c["fall_time_s"]);
    assert!((num(&c["fall_time_s"]["mujoco"]) - 0.805).abs() < 0.02, "{}", c["fall_time_s"]);
    // The backlash is the servo's +-b/2 of free play in MuJoCo too: with MuJoCo's
    // default soft limits the play hinges travelled up to 6.9 deg against
    // b/2 = 0.165 deg (src/crosscheck/mjcf.rs, `limit_attrs`). The bar, 1.5 b/2,
    // was set after measuring 0.17-0.21 deg with the stiff stops: it is there to
    // catch the soft-stop error (20-40 times the play), not to pin the overshoot.
    let timing = read_json(&out.join("mujoco/timing.json"));
    let half_b = 0.33f64.to_radians() / 2.0;
    let play: Vec<f64> = timing["max_play_rad"].as_array().expect("max_play_rad").iter().map(num).collect();
    assert_eq!(play.len(), 12);
    for (k, p) in play.iter().enumerate() {
        assert!(*p >= 0.9 * half_b && *p <= 1.5 * half_b, "joint {k}: play {:.3} deg, b/2 = 0.165 deg", p.to_degrees());
    }
    assert_eq!(c["agree"], true, "{}", c["criteria"]);
    assert_eq!(code, 0);

    // Determinism: the MuJoCo run repeated from its own files gives the same rows.
    let mj = out.join("mujoco");
    let before = std::fs::read_to_string(mj.join("trace.csv")).unwrap();
    let o =
        Command::new(biped::crosscheck::python()).arg(mj.join("walk.py")).arg(mj.join("input.json")).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let after = std::fs::read_to_string(mj.join("trace.csv")).unwrap();
    let rows = |s: &str| s.lines().skip(1).map(String::from).collect::<Vec<_>>();
    assert!(rows(&before) == rows(&after), "the MuJoCo run is not deterministic");
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn ideal_servo_walk_walks_in_rapier_and_falls_in_mujoco() {
    if !mujoco_support::mujoco_available() {
        return;
    }
    let (code, v, out) = crosscheck("scenarios/thesis-walk-ideal-servo.toml", "ideal");
    same_report_shape(&out);
    let c = &v["comparison"];
    // Characterisation (README table and its analysis): with MuJoCo's default
    // contact softness the robot falls sideways at 0.875 s; rapier walks 90.6 mm.
    assert_eq!(c["fell"]["rapier"], false);
    assert_eq!(c["fell"]["mujoco"], true);
    assert!((num(&c["fall_time_s"]["mujoco"]) - 0.875).abs() < 0.02, "{}", c["fall_time_s"]);
    assert!((num(&c["distance_mm"]["rapier"]) - 90.6).abs() < 1.0, "{}", c["distance_mm"]);
    assert_eq!(c["agree"], false);
    assert_eq!(code, 4, "disagreement is exit 4");
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn without_mujoco_it_says_how_to_install_it_and_exits_7() {
    // A `mujoco` module that fails to import stands for the missing package.
    let fake = temp("no-mujoco");
    std::fs::write(fake.join("mujoco.py"), "raise ImportError('No module named mujoco (test stand-in)')\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_biped"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("PYTHONPATH", &fake)
        .args(["crosscheck", "scenarios/thesis-walk.toml", "--out", fake.join("out").to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(7), "{err}");
    assert!(err.contains("python3 -m pip install mujoco==4.1.0"), "{err}");
    assert!(err.contains("No module named mujoco"), "{err}");
    // Nothing was computed: MuJoCo is checked first.
    assert!(!fake.join("out").exists());
    std::fs::remove_dir_all(&fake).ok();
}

#[test]
fn a_bad_experiment_key_is_bad_input() {
    let o = biped(&["crosscheck", "scenarios/thesis-walk.toml", "--mujoco-set", "stiffness=3"]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown key `stiffness`"));
}
