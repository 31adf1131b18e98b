//! `biped sweep --engine both|mujoco`: MuJoCo's verdict per variant beside
//! rapier's, the engines' agreement in sweep.csv and sweep.json, and MuJoCo's
//! class map and the map of where they disagree; `--engine mujoco --samples`
//! runs the samples in MuJoCo (feature `mujoco`).
//!
//! Under the stated sole contact law the engines agree on every shipped
//! scenario, so these tests of the plumbing need a walk where they do not:
//! the heavy-torso B-spline walk on the engines' *native* contacts at 1 ms
//! (`[contact] law = "native"`, `sim_dt_ms = 1`, the setup before the law).
//! The verdicts are characterisations of that setup (docs/crosscheck.md,
//! "Native contacts"; measured with
//!   biped sweep --scenario NATIVE.toml --grid torso_mass_scale=1.0,1.2 --engine both --out DIR
//! on the file `native_scenario` writes).

#![cfg(feature = "mujoco")]

use serde_json::Value;
use std::process::Command;

/// The heavy-torso B-spline walk on the native contacts at 1 ms, in a file of its own.
fn native_scenario(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("biped-native-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/heavy-torso-bspline.toml")).unwrap();
    let text = base.replacen("[physics]\n", "[physics]\nsim_dt_ms = 1.0\n", 1) + "\n[contact]\nlaw = \"native\"\n";
    let path = dir.join("heavy-torso-bspline-native.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn sweep(engine: &str, name: &str) -> (std::path::PathBuf, Vec<Vec<String>>, Vec<String>) {
    let out = std::env::temp_dir().join(format!("biped-mujoco-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_biped"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["sweep", "--scenario", native_scenario(name).to_str().unwrap(), "--grid", "torso_mass_scale=1.0,1.2"])
        .args(["--grid", "friction=0.8", "--map", "torso_mass_scale,friction"])
        .args(["--engine", engine, "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut r = csv::Reader::from_path(out.join("sweep.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r.records().map(|x| x.unwrap().iter().map(String::from).collect()).collect();
    (out, rows, header)
}

#[test]
fn engine_both_counts_where_the_engines_agree() {
    let (out, rows, header) = sweep("both", "both");
    let col = |n: &str| header.iter().position(|h| h == n).unwrap_or_else(|| panic!("no column {n}"));
    // Nominal torso: both walk; 20 % heavier: rapier walks, MuJoCo falls at 5.69 s.
    assert_eq!(rows[0][col("fell")], "0");
    assert_eq!(rows[0][col("mujoco_fell")], "0");
    assert_eq!(rows[0][col("engines_agree")], "1");
    assert_eq!(rows[1][col("fell")], "0");
    assert_eq!(rows[1][col("mujoco_fell")], "1");
    assert_eq!(rows[1][col("engines_agree")], "0");
    let json: Value = serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    let a = &json["engines"]["agreement"];
    assert_eq!((a["agree"].as_u64(), a["disagree"].as_u64(), a["no_verdict"].as_u64()), (Some(1), Some(1), Some(0)));
    // The maps: rapier's classes, MuJoCo's, and where they disagree.
    for map in ["map_", "map_mujoco_", "map_engines_"] {
        let png = out.join(format!("{map}torso_mass_scale_friction.png"));
        assert!(std::fs::metadata(&png).is_ok_and(|m| m.len() > 1000), "{} missing", png.display());
    }
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn engine_mujoco_classifies_by_mujoco() {
    let (out, rows, header) = sweep("mujoco", "mujoco");
    let class = header.iter().position(|h| h == "class").unwrap();
    assert!(!header.iter().any(|h| h == "engines_agree"));
    assert_eq!(rows[0][class], "predicted_stable_upright");
    assert_eq!(rows[1][class], "predicted_stable_fell");
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn samples_with_engine_both_give_p_fall_per_engine_side_by_side() {
    // The heavy-torso B-spline walk (torso x1.2): rapier walks, MuJoCo falls
    // (tests above). Two robots whose only perturbation is a COM shift of at
    // most 0.01 mm: expected before the run, 0 of 2 fall in rapier and 2 of 2
    // in MuJoCo, in one row, with a P(fall) map per engine.
    let dir = std::env::temp_dir().join(format!("biped-both-samples-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let u = dir.join("tiny.toml");
    std::fs::write(&u, "[uncertainty]\ncom_offset_mm = { min = -0.01, max = 0.01 }\n").unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_biped"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "sweep",
            "--scenario",
            native_scenario("samples-both").to_str().unwrap(),
            "--grid",
            "torso_mass_scale=1.2",
        ])
        .args(["--grid", "friction=0.8", "--map", "torso_mass_scale,friction"])
        .args(["--engine", "both", "--samples", "2", "--uncertainty", u.to_str().unwrap()])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut r = csv::Reader::from_path(out.join("sweep.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<Vec<String>> = r.records().map(|x| x.unwrap().iter().map(String::from).collect()).collect();
    let col = |n: &str| header.iter().position(|h| h == n).unwrap_or_else(|| panic!("no column {n}"));
    assert_eq!((rows[0][col("sample_verdicts")].as_str(), rows[0][col("sample_falls")].as_str()), ("2", "0"));
    assert_eq!(
        (rows[0][col("mujoco_sample_verdicts")].as_str(), rows[0][col("mujoco_sample_falls")].as_str()),
        ("2", "2")
    );
    for map in ["pfall_map_", "pfall_map_mujoco_"] {
        let png = out.join(format!("{map}torso_mass_scale_friction.png"));
        assert!(std::fs::metadata(&png).is_ok_and(|m| m.len() > 1000), "{} missing", png.display());
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn engine_mujoco_runs_its_samples_in_mujoco() {
    // The torso 20 % heavier: rapier walks, MuJoCo falls (the test above). Two
    // samples whose only perturbation is a COM shift of at most 0.01 mm, far
    // below anything that changes a verdict: expected before the run, both
    // fall in MuJoCo (rapier's samples would both walk).
    let dir = std::env::temp_dir().join(format!("biped-mujoco-samples-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let u = dir.join("tiny.toml");
    std::fs::write(&u, "[uncertainty]\ncom_offset_mm = { min = -0.01, max = 0.01 }\n").unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_biped"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "sweep",
            "--scenario",
            native_scenario("samples-mujoco").to_str().unwrap(),
            "--grid",
            "torso_mass_scale=1.2",
        ])
        .args(["--engine", "mujoco", "--samples", "2", "--uncertainty", u.to_str().unwrap()])
        .args(["--no-plots", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut r = csv::Reader::from_path(out.join("sweep.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<Vec<String>> = r.records().map(|x| x.unwrap().iter().map(String::from).collect()).collect();
    let col = |n: &str| header.iter().position(|h| h == n).unwrap_or_else(|| panic!("no column {n}"));
    assert_eq!(rows[0][col("fell")], "1", "the nominal robot falls in MuJoCo");
    assert_eq!((rows[0][col("sample_verdicts")].as_str(), rows[0][col("sample_falls")].as_str()), ("2", "2"));
    std::fs::remove_dir_all(&dir).ok();
}

/// `biped robustness --engine ENGINE` of two robots (a COM shift of at most
/// 0.01 mm) on the native-contact walk, into a fresh folder `name`: (that
/// folder, its `out`).
fn robustness_tiny(engine: &str, name: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = std::env::temp_dir().join(format!("biped-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // The scenario's own torso is the heavier one (torso_mass_scale = 1.2).
    let s = native_scenario(name);
    let u = dir.join("tiny.toml");
    std::fs::write(&u, "[uncertainty]\ncom_offset_mm = { min = -0.01, max = 0.01 }\n").unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_biped"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["robustness", s.to_str().unwrap(), "--samples", "2", "--uncertainty", u.to_str().unwrap()])
        .args(["--engine", engine, "--no-plots", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (dir, out)
}

#[test]
fn robustness_engine_mujoco_runs_its_samples_in_mujoco() {
    // The same robots as the sweep test above, through `biped robustness
    // --engine mujoco`: the heavy-torso B-spline walk (torso 20 % heavier)
    // falls in MuJoCo (walks in rapier); a COM shift of at most 0.01 mm
    // changes no verdict. Expected before the run: 2 of 2 fall, and the spec says
    // which engine ran them.
    let (dir, out) = robustness_tiny("mujoco", "mujoco-robustness");
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(out.join("robustness.json")).unwrap()).unwrap();
    assert_eq!(summary["engine"], "mujoco");
    let mut r = csv::Reader::from_path(out.join("rows.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let fell = header.iter().position(|h| h == "fell").unwrap();
    let rows: Vec<Vec<String>> = r.records().map(|x| x.unwrap().iter().map(String::from).collect()).collect();
    assert_eq!(rows.len(), 2);
    assert!(rows.iter().all(|row| row[fell] == "1"), "{rows:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn robustness_engine_both_gives_p_fall_per_engine_and_the_samples_that_differ() {
    // The same two robots as above (a COM shift of at most 0.01 mm) on the
    // native contacts, where rapier walks and MuJoCo falls: expected before the
    // run, P(fall) 0 of 2 in rapier, 2 of 2 in MuJoCo, both samples differing.
    let (dir, out) = robustness_tiny("both", "both-robustness");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(out.join("engines.json")).unwrap()).unwrap();
    assert_eq!(v["p_fall"]["rapier"]["count"], 0, "{v}");
    assert_eq!(v["p_fall"]["mujoco"]["count"], 2, "{v}");
    assert_eq!(v["samples_compared"], 2);
    assert_eq!(v["verdicts_differ"], 2);
    for sub in ["rapier", "mujoco"] {
        let summary: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join(sub).join("robustness.json")).unwrap()).unwrap();
        assert_eq!(summary["engine"], sub);
    }
    std::fs::remove_dir_all(&dir).ok();
}
