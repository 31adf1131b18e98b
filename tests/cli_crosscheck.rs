//! `biped crosscheck`, run as a user runs it: the thesis walk (DX-117, falls in
//! rapier at 0.89 s) and the ideal-servo thesis walk (walks in rapier) in both
//! engines, the reports' shape, determinism of the MuJoCo side (feature
//! `mujoco`); and, without the feature, the message and exit code.
//!
//! The verdicts asserted here (which scenario the engines agree on) are
//! **characterisations**: measured with `biped crosscheck SCENARIO` and
//! pinned, with docs/crosscheck.md's table as their record; the
//! agreement criteria themselves were stated before the first run
//! (`src/crosscheck/compare.rs`). Fall times and distances are pinned in
//! `tests/characterisation.rs`.

#[cfg(feature = "mujoco")]
use serde_json::Value;
#[cfg(feature = "mujoco")]
use std::path::Path;
use std::path::PathBuf;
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

#[cfg(feature = "mujoco")]
fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

/// Runs the cross-check of a scenario; returns (exit code, crosscheck.json, out dir).
#[cfg(feature = "mujoco")]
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
#[cfg(feature = "mujoco")]
fn same_report_shape(out: &Path) {
    let r = read_json(&out.join("rapier/report.json"));
    let m = read_json(&out.join("mujoco/report.json"));
    let keys = |v: &Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&r), keys(&m), "rapier and MuJoCo reports differ in their fields");
    let trace = std::fs::read_to_string(out.join("mujoco/trace.csv")).unwrap();
    let meta: Value = serde_json::from_str(trace.lines().next().unwrap().strip_prefix("# ").unwrap()).unwrap();
    assert_eq!(meta["engine"], "mujoco");
    for f in ["model.xml", "timing.json", "trace.csv", "sim.csv"] {
        assert!(out.join("mujoco").join(f).is_file(), "mujoco/{f} missing");
    }
}

#[cfg(feature = "mujoco")]
fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The MuJoCo trace's rows (the metadata line holds wall times).
#[cfg(feature = "mujoco")]
fn trace_rows(out: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(out.join("mujoco/trace.csv")).unwrap();
    text.lines().skip(1).map(String::from).collect()
}

#[cfg(feature = "mujoco")]
#[test]
fn thesis_walk_falls_in_both_engines_at_about_the_same_time() {
    let (code, v, out) = crosscheck("scenarios/thesis-walk.toml", "thesis");
    same_report_shape(&out);
    let c = &v["comparison"];
    // Expected before the run (docs/crosscheck.md's table's verdicts, stated by the
    // agreement criteria of src/crosscheck/compare.rs): both fall sideways
    // early, within the fall-time window of each other, and agree. The fall
    // times themselves are characterisations, in tests/characterisation.rs.
    assert_eq!(c["fell"]["rapier"], true);
    assert_eq!(c["fell"]["mujoco"], true);
    for engine in ["rapier", "mujoco"] {
        let t = num(&c["fall_time_s"][engine]);
        assert!(t > 0.3 && t < 1.5, "{engine} falls at {t} s: the factory-set DX-117 walk falls in its first step");
    }
    // The backlash is the servo's +-b/2 of free play in MuJoCo too: with MuJoCo's
    // default soft limits the play hinges travelled up to 6.9 deg against
    // b/2 = 0.165 deg (sim/src/engine/mjcf.rs, `limit_attrs`). The bar, 1.5 b/2,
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

    // Determinism: the same cross-check again gives the same MuJoCo rows.
    let (_, _, again) = crosscheck("scenarios/thesis-walk.toml", "thesis-again");
    assert!(trace_rows(&out) == trace_rows(&again), "the MuJoCo run is not deterministic");
    std::fs::remove_dir_all(&out).ok();
    std::fs::remove_dir_all(&again).ok();
}

#[cfg(feature = "mujoco")]
#[test]
fn ideal_servo_walk_falls_in_both_engines_under_the_stated_contact_law() {
    let (code, v, out) = crosscheck("scenarios/thesis-walk-ideal-servo.toml", "ideal");
    same_report_shape(&out);
    let c = &v["comparison"];
    // Independent reference (issue 21, not run in CI): Drake's continuous plant
    // with an error-controlled integrator (RK3, accuracy 1e-4) and compliant
    // point contact at the sole corners lets this walk fall at 1.89 s (the
    // project's own Drake plant, tools/drake, at 2.04 s), sideways
    // over the stance sole's outer edge. Expected before the run: with one stated
    // contact law both engines fall too, within the 0.25 s fall-time window of
    // each other. (On their native contacts rapier walked and MuJoCo fell.)
    assert_eq!(c["fell"]["rapier"], true);
    assert_eq!(c["fell"]["mujoco"], true);
    for engine in ["rapier", "mujoco"] {
        let t = num(&c["fall_time_s"][engine]);
        assert!((t - 1.89).abs() < 0.25, "{engine} falls at {t} s, Drake's reference at 1.89 s");
    }
    assert_eq!(c["agree"], true, "{}", c["criteria"]);
    assert_eq!(code, 0, "agreement is exit 0");
    std::fs::remove_dir_all(&out).ok();
}

#[cfg(feature = "mujoco")]
#[test]
fn a_second_robot_walks_in_both_engines_and_falls_in_both_on_factory_servos() {
    // Darwin-OP from its own URDF (issue 26), the MJCF built from the same
    // model. Characterisations (docs/robots.md, each converged in dt in both
    // engines when recorded): the B-spline at slope 2 walks 85.2 / 83.5 mm,
    // factory servos fall at 2.94 / 2.92 s.
    let (code, v, out) = crosscheck("scenarios/darwin-op-walk.toml", "darwin-walk");
    same_report_shape(&out);
    let c = &v["comparison"];
    assert_eq!((c["fell"]["rapier"].as_bool(), c["fell"]["mujoco"].as_bool()), (Some(false), Some(false)));
    assert_eq!(c["agree"], true, "{}", c["criteria"]);
    assert_eq!(code, 0);
    std::fs::remove_dir_all(&out).ok();
    // --robot replaces the scenario's robot (and its [expect], written for the
    // file's, is not checked): Darwin's walk file on Wolfgang, in both engines.
    let out = temp("robot-flag");
    let o = biped(&[
        "crosscheck",
        "scenarios/darwin-op-walk.toml",
        "--robot",
        "wolfgang-op",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    // 0 or 4 is the engines' agreement on this robot, not what this test is
    // about (the robot reaching both engines); a refusal (2) or a blow-up (5) fails.
    assert!(matches!(o.status.code(), Some(0 | 4)), "{}", String::from_utf8_lossy(&o.stderr));
    for engine in ["rapier", "mujoco"] {
        let m = read_json(&out.join(format!("{engine}/report.json")))["mass_kg"].as_f64().unwrap();
        assert!((m - 6.117).abs() < 1e-3, "{engine}: mass {m} kg, Wolfgang's is 6.117");
    }
    std::fs::remove_dir_all(&out).ok();
    let (_, v, out) = crosscheck("scenarios/darwin-op-factory-servos.toml", "darwin-factory");
    let c = &v["comparison"];
    assert_eq!((c["fell"]["rapier"].as_bool(), c["fell"]["mujoco"].as_bool()), (Some(true), Some(true)));
    assert_eq!(c["agree"], true, "{}", c["criteria"]);
    std::fs::remove_dir_all(&out).ok();
}

/// Cross-checks a shipped scenario: both engines fall (or both walk) as `fell`
/// says, and they agree by every criterion.
#[cfg(feature = "mujoco")]
fn both_engines_agree(file: &str, fell: bool) {
    let (_, v, out) = crosscheck(&format!("scenarios/{file}"), file);
    let c = &v["comparison"];
    assert_eq!((c["fell"]["rapier"].as_bool(), c["fell"]["mujoco"].as_bool()), (Some(fell), Some(fell)), "{file}");
    assert_eq!(c["agree"], true, "{file}: {}", c["criteria"]);
    std::fs::remove_dir_all(&out).ok();
}

#[cfg(feature = "mujoco")]
#[test]
fn darwin_on_its_own_mx28s_falls_at_the_factory_p_gain_and_walks_at_128_in_both_engines() {
    // The MX series' P loop (BAM's measured law) drives both engines through the
    // one Rust loop. Characterisations (docs/robots.md, converged in dt): P 32
    // falls at 2.81 / 2.78 s, P 128 walks 90.7 / 90.2 mm.
    for (file, fell) in [("darwin-op-mx28-factory.toml", true), ("darwin-op-mx28-p128.toml", false)] {
        both_engines_agree(file, fell);
    }
}

#[cfg(feature = "mujoco")]
#[test]
fn a_6_kg_robot_walks_in_both_engines_on_the_ideal_servo_and_falls_in_both_on_dx117s() {
    // Wolfgang-OP (issue 26). Characterisations (docs/robots.md): walks 144.2 /
    // 144.3 mm, converged in dt; on DX-117s falls at 1.694 / 1.695 s.
    for (file, fell) in [("wolfgang-op-walk.toml", false), ("wolfgang-op-dx117.toml", true)] {
        both_engines_agree(file, fell);
    }
}

#[cfg(feature = "mujoco")]
#[test]
fn wolfgang_walks_on_its_own_mx106_and_xh540_servos_in_both_engines() {
    // The X series' protocol 2.0 position P gain (the e-manual's conversion)
    // in the knees beside the MX-106's, per joint group from its robot.toml.
    // Characterisation (docs/robots.md, converged in dt): walks 107.4 / 115.3 mm.
    both_engines_agree("wolfgang-op-own-servos.toml", false);
}

#[cfg(not(feature = "mujoco"))]
#[test]
fn without_mujoco_it_says_how_to_build_with_it_and_exits_7() {
    let out = temp("no-mujoco");
    let o = biped(&["crosscheck", "scenarios/thesis-walk.toml", "--out", out.join("out").to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(7), "{err}");
    assert!(err.contains("--features mujoco"), "{err}");
    assert!(err.contains("install-mujoco.sh"), "{err}");
    // Nothing was computed: MuJoCo is checked first.
    assert!(!out.join("out").exists());
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn a_bad_experiment_key_is_bad_input() {
    let o = biped(&["crosscheck", "scenarios/thesis-walk.toml", "--mujoco-set", "stiffness=3"]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown key `stiffness`"));
}

#[cfg(feature = "mujoco")]
#[test]
fn convergence_runs_each_engine_at_smaller_steps_and_says_whether_the_verdict_holds() {
    // Expected before the run: the factory-set DX-117 walk falls in its first
    // step whatever the step (the fall comes from the servos' compliance), so
    // both engines' verdicts converge and the engines still agree (exit 0).
    let out = temp("convergence");
    let o =
        biped(&["crosscheck", "scenarios/thesis-walk.toml", "--convergence", "--json", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let c = &v["convergence"];
    assert_eq!(c["converged"], true, "{c}");
    let dts = |engine: &str| -> Vec<(f64, u64)> {
        c[engine]["runs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| (num(&r["dt_s"]), r["solver_iterations"].as_u64().unwrap()))
            .collect()
    };
    let dt = biped_sim::SimConfig::default().solver.dt_s;
    assert_eq!(dts("rapier"), vec![(dt, 1), (dt / 2.0, 1), (dt / 4.0, 1), (dt, 2)]);
    assert_eq!(dts("mujoco"), vec![(dt, 1), (dt / 2.0, 1), (dt / 4.0, 1)]);
    for engine in ["rapier", "mujoco"] {
        assert!(c[engine]["runs"].as_array().unwrap().iter().all(|r| r["fell"] == true), "{engine}: {c}");
    }
    std::fs::remove_dir_all(&out).ok();
}

#[cfg(feature = "mujoco")]
#[test]
fn the_probe_tells_a_firm_verdict_from_a_marginal_one() {
    // Expected before the runs. The factory-set walk falls in its first weight
    // shift: a start pose off by 0.01 deg cannot save it, so 3 of 3 fall in
    // each engine, both firm, and the engines agree (exit 0).
    let out = temp("probe-firm");
    let o =
        biped(&["crosscheck", "scenarios/thesis-walk.toml", "--probe", "3", "--json", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let p = serde_json::from_slice::<Value>(&o.stdout).unwrap()["probe"].clone();
    assert_eq!(p["firm"], true, "{p}");
    for engine in ["rapier", "mujoco"] {
        assert_eq!((p[engine]["fell"].as_u64(), p[engine]["runs"].as_u64()), (Some(3), Some(3)), "{engine}: {p}");
    }
    std::fs::remove_dir_all(&out).ok();
    // The sweep's converged disagreement: MuJoCo fell in 25 of 40 robustness
    // samples with this error and rapier in none (docs/crosscheck.md), so with
    // 8 robots MuJoCo's verdict is expected marginal (a firm one would take
    // 8 equal coin flips at p = 0.62: 2 %), rapier's firm, and the agreement
    // not decided (exit 4). The 8 seeds give MuJoCo 5 falls (a recorded
    // count, not asserted).
    let out = temp("probe-marginal");
    let o = biped(&[
        "crosscheck",
        "tests/crosscheck/marginal-slope8-4s.toml",
        "--probe",
        "8",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(4), "{}", String::from_utf8_lossy(&o.stderr));
    let p = serde_json::from_slice::<Value>(&o.stdout).unwrap()["probe"].clone();
    assert_eq!(p["firm"], false, "{p}");
    assert_eq!((p["rapier"]["firm"].as_bool(), p["rapier"]["fell"].as_u64()), (Some(true), Some(0)), "{p}");
    assert_eq!(p["mujoco"]["firm"], false, "{p}");
    std::fs::remove_dir_all(&out).ok();
}

#[cfg(feature = "mujoco")]
#[test]
fn drake_missing_is_exit_7_with_its_install_line() {
    let out = temp("no-drake");
    let o = Command::new(env!("CARGO_BIN_EXE_biped"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("BIPED_DRAKE_PYTHON", "/nonexistent/python")
        .args(["crosscheck", "scenarios/thesis-walk-ideal-servo.toml", "--drake", "discrete"])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(7), "{err}");
    assert!(err.contains("install-drake.sh") && err.contains("/nonexistent/python"), "{err}");
    std::fs::remove_dir_all(&out).ok();
}

#[cfg(feature = "mujoco")]
#[test]
fn gait_physics_and_servo_flags_reach_both_engines_without_a_scenario_file() {
    // Issue 23: a variant is cross-checked from flags, as `biped simulate` takes
    // them; without a scenario the thesis walk. Expected: both engines' reports
    // show the ideal servo, the 0.4 ms step, the plan of 2 steps of 20 mm
    // ((steps - 1) l = 20 mm planned), and the flags turn the [expect] off.
    let out = temp("flags");
    let o = biped(&[
        "crosscheck",
        "--servo",
        "ideal",
        "--steps",
        "2",
        "--step-length-mm",
        "20",
        "--sim-dt-ms",
        "0.4",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    // 0 or 4 is the engines' agreement on this variant, not what is tested here.
    assert!(matches!(o.status.code(), Some(0 | 4)), "{err}");
    assert!(err.contains("[expect] block is not checked"), "{err}");
    for engine in ["rapier", "mujoco"] {
        let r = read_json(&out.join(engine).join("report.json"));
        assert_eq!(r["servo"]["model"], "ideal", "{engine}");
        assert!((num(&r["dt_s"]) - 4e-4).abs() < 1e-12, "{engine}: dt {}", r["dt_s"]);
        let planned = num(&r["predicted_distance_mm"]);
        assert!((planned - 20.0).abs() < 1.5, "{engine}: planned {planned} mm");
        assert_eq!(r["expectations"].as_array().map(Vec::len), Some(0), "{engine}: {}", r["expectations"]);
    }
    std::fs::remove_dir_all(&out).ok();
}
