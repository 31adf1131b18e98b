//! The `biped model`, `fk`, `ik` and `urdf` commands, run as a user runs them.

use serde_json::Value;
use std::process::{Command, Output};

fn biped(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biped")).args(args).output().expect("run biped")
}

fn json(out: &Output) -> Value {
    assert!(out.status.success(), "biped failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("valid JSON on stdout")
}

#[test]
fn fk_json_has_the_documented_shape_and_the_zero_pose_foot_point() {
    for (leg, y) in [("left", -9.5), ("right", 9.5)] {
        let v = json(&biped(&["fk", "--leg", leg, "--deg", "0,0,0,0,0,0", "--json"]));
        assert_eq!(v["leg"], leg);
        let foot = &v["foot"];
        for (key, want) in
            [("x_mm", -7.7), ("y_mm", y), ("z_mm", -266.5), ("roll_deg", 0.0), ("pitch_deg", 0.0), ("yaw_deg", 0.0)]
        {
            let got = foot[key].as_f64().unwrap_or_else(|| panic!("foot.{key} missing"));
            assert!((got - want).abs() < 1e-6, "{leg} foot.{key} = {got}, expected {want}");
        }
        let frames = v["frames"].as_array().unwrap();
        assert_eq!(frames.len(), 6);
        assert_eq!(frames[3]["joint"], format!("{}_knee", &leg[..1]));
        assert!(frames.iter().all(|f| f["x_mm"].is_f64() && f["y_mm"].is_f64() && f["z_mm"].is_f64()));
    }
}

#[test]
fn ik_inverts_fk_through_the_command_line() {
    let q = [2.0, -3.0, -25.0, 50.0, -24.0, -2.0];
    let deg = q.map(|x| x.to_string()).join(",");
    let fk = json(&biped(&["fk", "--leg", "right", "--deg", &deg, "--json"]));
    let f = &fk["foot"];
    let target = ["x_mm", "y_mm", "z_mm", "roll_deg", "pitch_deg", "yaw_deg"]
        .map(|k| format!("{:.9}", f[k].as_f64().unwrap()))
        .join(",");
    // Seeded near the answer, the solver must return the same joint angles.
    let seed = [0.0, 0.0, -20.0, 40.0, -20.0, 0.0].map(|x: f64| x.to_string()).join(",");
    let ik = json(&biped(&["ik", "--leg", "right", "--target", &target, "--seed-deg", &seed, "--json"]));
    assert_eq!(ik["solved"], true);
    let got: Vec<f64> = ik["deg"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    for (g, w) in got.iter().zip(q) {
        assert!((g - w).abs() < 1e-5, "IK gave {got:?}, FK input was {q:?}");
    }
}

#[test]
fn ik_without_solution_exits_3_with_the_reason() {
    let out = biped(&["ik", "--leg", "left", "--target", "0,0,-400,0,0,0"]);
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("outside the workspace"), "{err}");
}

#[test]
fn knee_forward_gives_the_human_like_branch() {
    let v = json(&biped(&["ik", "--leg", "left", "--target", "-7.7,-9.5,-226.5,0,0,0", "--knee", "forward", "--json"]));
    assert_eq!(v["knee"], "forward");
    let back = json(&biped(&["ik", "--leg", "left", "--target", "-7.7,-9.5,-226.5,0,0,0", "--json"]));
    assert_eq!(back["knee"], "backward");
}

#[test]
fn bad_input_exits_2_and_says_what_was_expected() {
    for (args, needle) in [
        (vec!["fk", "--leg", "left", "--deg", "1,2"], "expected 6"),
        (vec!["fk", "--leg", "middle", "--deg", "0,0,0,0,0,0"], "invalid value 'middle' for '--leg <LEG>'"),
        (vec!["fk", "--leg", "left", "--deg", "0,0,x,0,0,0"], "`x` is not a finite number"),
        (
            vec!["ik", "--leg", "left", "--target", "0,0,-200,0,0,0", "--knee", "sideways"],
            "[possible values: backward, forward]",
        ),
        (vec!["model", "--urdf", "/nonexistent/robot.urdf"], "/nonexistent/robot.urdf"),
    ] {
        let out = biped(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: stderr `{err}` lacks `{needle}`");
    }
}

#[test]
fn model_json_reports_masses_and_ranges() {
    let v = json(&biped(&["model", "--json"]));
    let total = v["total_mass_g"].as_f64().unwrap();
    assert!((total - (1879.0305 + 2.0 * 568.777346)).abs() < 1e-6, "{total}");
    assert_eq!(v["links"].as_array().unwrap().len(), 13);
    let ranges = v["joint_ranges"].as_array().unwrap();
    assert_eq!(ranges.len(), 12);
    let knee = ranges.iter().find(|r| r["joint"] == "r_knee").unwrap();
    assert!((knee["delta_min_deg"].as_f64().unwrap() + 128.0).abs() < 1e-9);
    assert!((knee["delta_max_deg"].as_f64().unwrap() - 86.0).abs() < 1e-9);
    // Right knee: delta = chi - 150 deg, so chi spans 22..236 deg.
    assert!((knee["motor_min_deg"].as_f64().unwrap() - 22.0).abs() < 1e-9);
}

#[test]
fn urdf_command_prints_the_committed_file() {
    let out = biped(&["urdf"]);
    assert!(out.status.success());
    let file = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/fellmann_biped.urdf")).unwrap();
    assert!(out.stdout == file, "`biped urdf` differs from assets/fellmann_biped.urdf");
}

#[test]
fn model_reads_a_built_in_robot_other_than_the_thesis_one_by_name() {
    // Darwin-OP's URDF sums to 3.219 kg (assets/robots/darwin-op/robot.urdf);
    // its leg joints in thesis order whatever the chain's (hip yaw first).
    let out = biped(&["model", "--robot", "darwin-op"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("robot `darwin-op`: total mass 3219.0577 g"), "{text}");
    let roll = text.find("LHipRoll").expect("LHipRoll listed");
    let yaw = text.find("LHipYaw").expect("LHipYaw listed");
    assert!(roll < yaw, "thesis order: hip roll before hip yaw\n{text}");
    // Its servos, as its robot.toml names them; Wolfgang's per group.
    assert!(text.contains("servos (its robot.toml): hips mx28, knees mx28, ankles mx28"), "{text}");
    let w = biped(&["model", "--robot", "wolfgang-op"]);
    let wt = String::from_utf8_lossy(&w.stdout);
    assert!(wt.contains("hips mx106, knees xh540-w270, ankles mx106"), "{wt}");
    // An unknown name: exit 2, the built-in robots listed.
    let out = biped(&["model", "--robot", "darwin"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("unknown robot `darwin`") && err.contains("thesis, darwin-op"), "{err}");
}
