//! `biped plan` as a user runs it: outputs, columns, exit codes, errors.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn biped(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biped")).args(args).output().expect("run biped")
}

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn scenario(name: &str) -> String {
    format!("{}/scenarios/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn thesis_plan_writes_csv_json_and_plots() {
    let dir = out_dir("plan_thesis");
    let out = biped(&["plan", &scenario("thesis-walk.toml"), "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let mut rdr = csv::Reader::from_path(dir.join("plan.csv")).unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    let mut want: Vec<String> =
        ["t_s", "support", "l_x_mm", "l_y_mm", "l_z_mm", "r_x_mm", "r_y_mm", "r_z_mm"].map(String::from).to_vec();
    for p in ["l", "r"] {
        want.extend((1..=6).map(|k| format!("{p}_q{k}_rad")));
    }
    for p in ["l", "r"] {
        want.extend((1..=6).map(|k| format!("{p}_qd{k}_rad_s")));
    }
    want.extend(
        [
            "cog_x_mm",
            "cog_y_mm",
            "stable",
            "stable_x",
            "stable_y",
            "margin_mm",
            "ik_ok_l",
            "ik_ok_r",
            "limits_ok_l",
            "limits_ok_r",
        ]
        .map(String::from),
    );
    assert_eq!(&header[..want.len()], &want[..], "plan.csv must start with the documented columns");
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 401);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(&rows[0][col("support")], "both");
    assert!(rows.iter().any(|r| &r[col("support")] == "left") && rows.iter().any(|r| &r[col("support")] == "right"));
    // Start: the lowered zero-pose foot point (eqs. 5.3-5.5, d = 40 mm).
    assert!((rows[0][col("l_z_mm")].parse::<f64>().unwrap() + 226.5).abs() < 1e-9);
    assert!(rows.iter().all(|r| &r[col("stable")] == "1" && &r[col("ik_ok_l")] == "1"));

    let json: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("plan.json")).unwrap()).unwrap();
    assert_eq!(json["statically_stable"], true);
    assert_eq!(json["counts"]["samples"], 401);
    assert_eq!(json["parameters"]["step_length_mm"], 30.0);
    let phases = json["phases"].as_array().unwrap();
    assert_eq!(phases.len(), 3);
    let min_margin = json["min_margin_mm"].as_f64().unwrap();
    let phase_min = phases.iter().filter_map(|p| p["margin_mm"]["min"].as_f64()).fold(f64::INFINITY, f64::min);
    assert!((min_margin - phase_min).abs() < 1e-9, "min margin {min_margin} vs phases {phase_min}");
    for png in ["stability.png", "feet.png", "joints.png"] {
        let bytes = std::fs::read(dir.join(png)).unwrap();
        assert!(bytes.starts_with(b"\x89PNG") && bytes.len() > 10_000, "{png} is not a real plot");
    }
}

#[test]
fn infeasible_plan_is_written_and_exits_3() {
    let dir = out_dir("plan_long_stride");
    let out =
        biped(&["plan", "--step-length-mm", "120", "--lowering-mm", "5", "--no-plots", "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(3), "{}", String::from_utf8_lossy(&out.stderr));
    let json: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("plan.json")).unwrap()).unwrap();
    let violations = json["violations"].as_array().unwrap();
    assert!(!violations.is_empty());
    assert!(violations.iter().all(|v| v["t_start_s"].is_f64() && v["kind"].is_string()));
}

#[test]
fn bad_parameters_exit_2_naming_the_parameter() {
    let dir = out_dir("plan_bad");
    for (args, needle) in [
        (vec!["--steps", "0"], "gait.steps = 0"),
        (vec!["--step-length-mm", "-3"], "gait.step_length_mm = -3"),
        (vec!["--step-duration-s", "nan"], "gait.step_duration_s = NaN"),
        (vec!["--lowering-mm", "270"], "gait.lowering_mm = 270"),
        (vec!["--interp", "linear"], "linear"),
        (vec!["/nonexistent/scenario.toml"], "/nonexistent/scenario.toml"),
    ] {
        let mut all = vec!["plan", "--no-plots", "--out", dir.to_str().unwrap()];
        all.extend(args.iter().copied());
        let out = biped(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: stderr `{err}` lacks `{needle}`");
    }
}

#[test]
fn unknown_scenario_key_is_an_error() {
    let dir = out_dir("plan_unknown_key");
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("typo.toml");
    std::fs::write(&f, "[gait]\nstep_lenght_mm = 30\n").unwrap();
    let out = biped(&["plan", f.to_str().unwrap(), "--no-plots", "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("step_lenght_mm") && err.contains("typo.toml"), "{err}");
}

#[test]
fn servo_export_has_dx117_units() {
    let dir = out_dir("plan_servo");
    let servo = dir.join("servo.csv");
    std::fs::create_dir_all(&dir).unwrap();
    let out = biped(&[
        "plan",
        "--no-plots",
        "--out",
        dir.to_str().unwrap(),
        "--export-servo",
        servo.to_str().unwrap(),
        "--servo-ids",
        "11,12,13,14,15,16,21,22,23,24,25,26",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let mut rdr = csv::Reader::from_path(&servo).unwrap();
    assert_eq!(
        rdr.headers().unwrap().iter().collect::<Vec<_>>(),
        ["t_ms", "servo_id", "joint", "chi_deg", "goal_position", "moving_speed"]
    );
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 401 * 12);
    for r in &rows {
        let chi: f64 = r[3].parse().unwrap();
        let goal: f64 = r[4].parse().unwrap();
        // 0..1023 over 0..300 deg, 512 at the 150 deg centre.
        assert!((goal - (512.0 + (chi - 150.0) / 300.0 * 1023.0)).abs() <= 0.5 + 1e-6, "{r:?}");
        let speed: u32 = r[5].parse().unwrap();
        assert!((1..=1023).contains(&speed));
    }
    // Hip yaw stays at delta = 0: chi = 150 deg, goal 512 (the centre of 5.1.4).
    let yaw = rows.iter().find(|r| &r[2] == "l_hip_yaw").unwrap();
    assert_eq!(&yaw[1], "12");
    assert_eq!(&yaw[4], "512");
    let bad = biped(&[
        "plan",
        "--no-plots",
        "--out",
        dir.to_str().unwrap(),
        "--export-servo",
        servo.to_str().unwrap(),
        "--servo-ids",
        "1,2,3",
    ]);
    assert_eq!(bad.status.code(), Some(2));
}
