//! `biped sweep --engine both|mujoco`: MuJoCo's verdict per variant beside
//! rapier's, the engines' agreement in sweep.csv and sweep.json, and MuJoCo's
//! class map. The verdicts are characterisations (measured with the command
//! below; the README's cross-check table has the heavy-torso B-spline walk):
//!   biped sweep --scenario scenarios/heavy-torso-bspline.toml \
//!     --grid torso_mass_scale=1.0,1.2 --engine both --out DIR

mod mujoco_support;

use serde_json::Value;
use std::process::Command;

fn sweep(engine: &str, name: &str) -> (std::path::PathBuf, Vec<Vec<String>>, Vec<String>) {
    let out = std::env::temp_dir().join(format!("biped-mujoco-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_biped"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["sweep", "--scenario", "scenarios/heavy-torso-bspline.toml", "--grid", "torso_mass_scale=1.0,1.2"])
        .args(["--engine", engine, "--no-plots", "--out", out.to_str().unwrap()])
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
    if !mujoco_support::mujoco_available() {
        return;
    }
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
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn engine_mujoco_classifies_by_mujoco() {
    if !mujoco_support::mujoco_available() {
        return;
    }
    let (out, rows, header) = sweep("mujoco", "mujoco");
    let class = header.iter().position(|h| h == "class").unwrap();
    assert!(!header.iter().any(|h| h == "engines_agree"));
    assert_eq!(rows[0][class], "predicted_stable_upright");
    assert_eq!(rows[1][class], "predicted_stable_fell");
    std::fs::remove_dir_all(&out).ok();
}
