//! The DX-117 servo as a user meets it: `biped servo` against the datasheet's
//! closed form, and the robot commanded as the real one is — a replayed
//! `--export-servo` file gives the same run as simulating the plan.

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

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_servo").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(o: &Output) -> String {
    format!("stdout:\n{}\nstderr:\n{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

#[test]
fn servo_point_matches_the_datasheet_law() {
    // Independent of the code's constants: the datasheet's 3.7 N m and 85 rpm at
    // 18.5 V, one unit = 300/1023 deg, drive = (|e| - M) / S (punch 0, limit 1023).
    let out = biped(&[
        "servo",
        "--slope",
        "8",
        "--margin",
        "1",
        "--punch",
        "0",
        "--supply-v",
        "18.5",
        "--error-deg",
        "2",
        "--speed-rad-s",
        "2",
        "--json",
        "--no-plot",
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let units = 2.0 / (300.0 / 1023.0);
    let drive = (units - 1.0) / 8.0;
    let no_load = 85.0 * std::f64::consts::TAU / 60.0;
    let torque = 3.7 * drive - 3.7 / no_load * 2.0;
    assert!((v["drive"].as_f64().unwrap() - drive).abs() < 1e-9, "{v}");
    assert!((v["torque_nm"].as_f64().unwrap() - torque).abs() < 1e-9, "{v}");
    // Inside the margin: nothing.
    let out = biped(&["servo", "--margin", "4", "--error-deg", "1", "--json", "--no-plot"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["drive"].as_f64().unwrap(), 0.0);
    // Bad settings name the flag's key.
    let out = biped(&["servo", "--slope", "0", "--no-plot"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(String::from_utf8_lossy(&out.stderr).contains("compliance_slope"), "{}", text(&out));
}

#[test]
fn servo_writes_its_curves() {
    let d = dir("png");
    let png = d.join("servo.png");
    let out = biped(&["servo", "--slope", "4", "--png", png.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
}

/// A short walk: one 1 s step, short settle and hold.
const SHORT: [&str; 8] =
    ["--steps", "2", "--step-duration-s", "1", "--step-length-mm", "20", "--compliance-slope", "2"];

fn sim_fields(out: &Path) -> Value {
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let o = v.as_object_mut().unwrap();
    for k in ["wall_time_s", "realtime_factor", "steps_per_wall_s"] {
        o.remove(k).unwrap_or_else(|| panic!("report has no `{k}`"));
    }
    v
}

#[test]
fn replaying_the_export_is_simulating_the_plan() {
    let d = dir("replay");
    let stream = d.join("servo.csv");
    let mut plan_args = vec!["plan", "--no-plots", "--out"];
    let plan_out = d.join("plan");
    plan_args.push(plan_out.to_str().unwrap());
    plan_args.extend(&SHORT[..6]);
    plan_args.extend(["--export-servo", stream.to_str().unwrap()]);
    let out = biped(&plan_args);
    assert!(out.status.success(), "{}", text(&out));

    let (a, b) = (d.join("plan_stream"), d.join("replayed"));
    let mut sim = vec!["simulate", "--out", a.to_str().unwrap()];
    sim.extend(SHORT);
    let out = biped(&sim);
    assert!(out.status.success(), "{}", text(&out));
    let mut replay = vec!["simulate", "--out", b.to_str().unwrap(), "--servo-stream", stream.to_str().unwrap()];
    replay.extend(SHORT);
    let out = biped(&replay);
    assert!(out.status.success(), "{}", text(&out));
    let (ra, rb) = (sim_fields(&a), sim_fields(&b));
    assert_eq!(ra["servo"]["model"], "dx117");
    assert_eq!(ra, rb, "replay differs from the plan's own stream");
    assert_eq!(std::fs::read(a.join("sim.csv")).unwrap(), std::fs::read(b.join("sim.csv")).unwrap());

    // A hand edit gone wrong is bad input naming the file and the line.
    let text_csv = std::fs::read_to_string(&stream).unwrap();
    let broken = text_csv.replacen(",512,", ",5120,", 1);
    assert_ne!(broken, text_csv, "the export has a goal of 512 (a hip yaw at 0)");
    std::fs::write(&stream, broken).unwrap();
    let out = biped(&replay);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("servo.csv") && err.contains("line") && err.contains("5120"), "{err}");
}

#[test]
fn the_report_carries_the_servo_configuration_and_per_joint_figures() {
    let d = dir("report");
    let mut sim = vec!["simulate", "--out", d.to_str().unwrap(), "--backlash-deg", "0"];
    sim.extend(SHORT);
    let out = biped(&sim);
    assert!(out.status.success(), "{}", text(&out));
    let v = sim_fields(&d);
    assert_eq!(v["servo"]["model"], "dx117");
    assert_eq!(v["servo"]["servos"].as_array().unwrap().len(), 12);
    assert_eq!(v["servo"]["servos"][0]["control"]["cw_slope"], 2);
    let joints = v["servo_joints"].as_array().unwrap();
    assert_eq!(joints.len(), 12);
    for j in joints {
        let peak = j["peak_torque_nm"].as_f64().unwrap();
        let limit = j["torque_limit_nm"].as_f64().unwrap();
        // Limit L tau_s at 14.8 V = 2.96 N m; a motor torque tau_s d - b w can exceed it only braking.
        assert!((limit - 2.96).abs() < 1e-9, "{j}");
        assert!(peak > 0.0 && peak.is_finite(), "{j}");
        let sat = j["saturated_fraction"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&sat));
    }
    // sim.csv has goal, set point and actual angle per joint.
    let csv = std::fs::read_to_string(d.join("sim.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for c in ["goal_l_knee_deg", "setpoint_l_knee_deg", "q_l_knee_deg", "sat_l_knee"] {
        assert!(header.split(',').any(|h| h == c), "no column {c}");
    }
}
