//! `biped robustness` as a user runs it: the same rows for any thread count,
//! shard split or resume; zero-width bounds are the nominal run; the ranking
//! finds the parameter that decides the outcome; the worst sample replays;
//! bad input names its key.

use biped::robustness::{self, RobustnessSpec};
use biped::runner::simulate_physics;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn biped(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biped")).args(args).output().expect("run biped")
}

fn text(o: &Output) -> String {
    format!("stdout:\n{}\nstderr:\n{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn ok(o: &Output) {
    assert_eq!(o.status.code(), Some(0), "{}", text(o));
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_robustness").join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn write(name: &str, body: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_robustness");
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// One short step (2 s), short settle and hold: a sample costs well under a second.
const SHORT: &str = "[gait]\nsteps = 1\nstep_duration_s = 2.0\n[physics]\nsettle_s = 0.3\nhold_s = 0.2\n";

/// The DX-117 servo (the default) and every kind of key: masses, centres of
/// mass, inertia, servo parameters, floor tilt, start pose, a push.
fn dx117_uncertain() -> PathBuf {
    write(
        "dx117.toml",
        &format!(
            "name = \"robustness-test\"\n{SHORT}\n[uncertainty]\n\
             torso_mass_scale = {{ dist = \"normal\", mean = 1.0, sd = 0.05, min = 0.9, max = 1.1 }}\n\
             link_mass_scale = {{ min = 0.95, max = 1.05 }}\n\
             inertia_scale = {{ min = 0.7, max = 1.3 }}\n\
             com_offset_mm = {{ min = -3, max = 3 }}\n\
             friction = {{ min = 0.5, max = 1.0 }}\n\
             compliance_slope = {{ dist = \"choice\", values = [2, 32] }}\n\
             backlash_deg = {{ min = 0.1, max = 0.6 }}\n\
             armature_kg_m2 = {{ min = 0.006, max = 0.018 }}\n\
             gear_friction_nm = {{ min = 0.045, max = 0.135 }}\n\
             latency_ms = {{ min = 0, max = 4 }}\n\
             floor_tilt_deg = {{ min = 0, max = 0.5 }}\n\
             start_pose_error_deg = {{ min = -0.6, max = 0.6 }}\n\
             push_impulse_n_s = {{ min = 0, max = 0.3 }}\n\
             push_t_s = {{ min = 0, max = 2 }}\n"
        ),
    )
}

fn run(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args =
        vec!["robustness", scenario.to_str().unwrap(), "--samples", "6", "--out", out.to_str().unwrap(), "--no-plots"];
    args.extend(extra);
    biped(&args)
}

const FILES: [&str; 3] = ["rows.csv", "robustness.json", "worst.toml"];

#[test]
fn the_same_rows_for_any_jobs_shards_and_resume_and_other_rows_for_another_seed() {
    let s = dx117_uncertain();
    let (a, b) = (dir("jobs1"), dir("jobs2"));
    ok(&run(&s, &a, &["--seed", "3", "--jobs", "1"]));
    ok(&run(&s, &b, &["--seed", "3", "--jobs", "2"]));
    // Two shards, merged.
    let (s0, s1, m) = (dir("shard0"), dir("shard1"), dir("merged"));
    ok(&run(&s, &s0, &["--seed", "3", "--shard", "0/2"]));
    ok(&run(&s, &s1, &["--seed", "3", "--shard", "1/2"]));
    assert!(!s0.join("robustness.json").exists(), "a shard writes only its rows");
    let merge = biped(&[
        "robustness",
        "merge",
        s0.to_str().unwrap(),
        s1.to_str().unwrap(),
        "--out",
        m.to_str().unwrap(),
        "--no-plots",
    ]);
    ok(&merge);
    // `biped sweep merge` of the same shards gives the same files.
    let m2 = dir("merged-by-sweep");
    ok(&biped(&[
        "sweep",
        "merge",
        s0.to_str().unwrap(),
        s1.to_str().unwrap(),
        "--out",
        m2.to_str().unwrap(),
        "--no-plots",
    ]));
    // A resumed run: three rows kept and a torn fourth, as a kill leaves them.
    let c = dir("resumed");
    ok(&run(&s, &c, &["--seed", "3", "--jobs", "2"]));
    let rows = read(&c.join("rows.csv"));
    let lines: Vec<&str> = rows.lines().collect();
    let torn = format!("{}\n{}\n{}\n{}\n{}", lines[0], lines[4], lines[2], lines[6], &lines[1][..lines[1].len() / 2]);
    std::fs::write(c.join("rows.csv"), torn).unwrap();
    std::fs::remove_file(c.join("robustness.json")).unwrap();
    let resumed = run(&s, &c, &["--seed", "3", "--jobs", "2"]);
    ok(&resumed);
    assert!(
        String::from_utf8_lossy(&resumed.stderr).contains("resuming, 3 samples already done"),
        "{}",
        text(&resumed)
    );
    for f in FILES {
        let want = read(&a.join(f));
        for other in [&b, &m, &m2, &c] {
            assert_eq!(read(&other.join(f)), want, "{f} of {} differs from --jobs 1's", other.display());
        }
    }
    // The rows hold six samples with their parameters, and a verdict each.
    let summary: Value = serde_json::from_str(&read(&a.join("robustness.json"))).unwrap();
    assert_eq!(summary["samples"], 6);
    assert_eq!(summary["classes"]["error"], 0, "{summary}");
    assert_eq!(summary["classes"]["numerical_failure"], 0, "{summary}");
    assert_eq!(summary["p_fall"]["n"], 6);
    let header = read(&a.join("rows.csv")).lines().next().unwrap().to_string();
    for col in [
        "sample",
        "backlash_deg.l_knee",
        "com_offset_mm.torso.x",
        "floor_tilt_direction_deg",
        "push_direction_deg",
        "fell",
    ] {
        assert!(header.split(',').any(|h| h == col), "no column {col} in {header}");
    }
    // Another seed: other parameters.
    let d = dir("seed4");
    ok(&run(&s, &d, &["--seed", "4", "--jobs", "2"]));
    let (r3, r4) = (read(&a.join("rows.csv")), read(&d.join("rows.csv")));
    for (x, y) in r3.lines().zip(r4.lines()).skip(1) {
        assert_ne!(x, y, "seed 3 and seed 4 gave the same row");
    }
    // The worst sample replays as a plain scenario to the same outcome (its [expect]).
    let replay = biped(&["simulate", a.join("worst.toml").to_str().unwrap(), "--out", dir("replay").to_str().unwrap()]);
    ok(&replay);
    // A rows file from another seed is not this run's: bad input, naming the line.
    let e = dir("foreign");
    ok(&run(&s, &e, &["--seed", "3", "--jobs", "2"]));
    std::fs::copy(d.join("rows.csv"), e.join("rows.csv")).unwrap();
    let o = run(&s, &e, &["--seed", "3"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("line 2: the parameters are not sample"), "{}", text(&o));
}

/// Every key's bounds at the nominal value: the perturbed run must be the
/// nominal one, bit for bit (the report and every recorded sample).
#[test]
fn zero_width_bounds_reproduce_the_nominal_run_exactly() {
    let nominal_keys = "[uncertainty]\n\
        torso_mass_scale = { min = 1, max = 1 }\n\
        link_mass_scale = { min = 1, max = 1 }\n\
        inertia_scale = { dist = \"normal\", mean = 1, sd = 0.2, min = 1, max = 1 }\n\
        com_offset_mm = { min = 0, max = 0 }\n\
        friction = { min = 0.8, max = 0.8 }\n\
        compliance_slope = { dist = \"choice\", values = [32] }\n\
        backlash_deg = { min = 0.33, max = 0.33 }\n\
        armature_kg_m2 = { min = 0.012, max = 0.012 }\n\
        gear_friction_nm = { min = 0.09, max = 0.09 }\n\
        latency_ms = { min = 0, max = 0 }\n\
        floor_tilt_deg = { min = 0, max = 0 }\n\
        start_pose_error_deg = { min = 0, max = 0 }\n";
    let text = format!("{SHORT}{nominal_keys}");
    let spec = RobustnessSpec {
        scenario_source: "zero-width.toml".into(),
        scenario_toml: text,
        scenario_dir: None,
        uncertainty_source: None,
        uncertainty_toml: None,
        seed: 11,
        samples: 2,
        engine: None,
    };
    let setup = robustness::setup(spec).unwrap().unwrap();
    let nominal = simulate_physics(&setup.robot, &setup.plan, &setup.scenario.physics, None).unwrap();
    assert!(setup.scenario.physics.perturbation.is_none());
    let clean = |r: &biped_sim::SimReport| {
        let mut v = serde_json::to_value(r).unwrap();
        for k in ["wall_time_s", "steps_per_wall_s", "realtime_factor"] {
            v.as_object_mut().unwrap().remove(k);
        }
        v
    };
    let dir = dir("zero-width");
    std::fs::create_dir_all(&dir).unwrap();
    nominal.write_csv(dir.join("nominal.csv")).unwrap();
    for i in 0..2 {
        let table = robustness::perturbation_of(&setup, i);
        // The floor's direction is drawn (uniform 0-360 deg) even at zero tilt.
        assert_ne!(table["floor_tilt_direction_deg"].as_float(), Some(0.0));
        let p = biped::scenario::uncertainty::resolve_perturbation("t", &table, &setup.scenario.physics.servo.model)
            .unwrap();
        let mut physics = setup.scenario.physics.clone();
        physics.perturbation = Some(p);
        let run = simulate_physics(&setup.robot, &setup.plan, &physics, None).unwrap();
        assert_eq!(clean(&run.report), clean(&nominal.report), "sample {i}");
        run.write_csv(dir.join("perturbed.csv")).unwrap();
        assert_eq!(read(&dir.join("perturbed.csv")), read(&dir.join("nominal.csv")), "sample {i}: sim.csv differs");
    }
}

/// The ideal servo on one 3 s step. Under the stated sole contact law friction
/// no longer decides the margin (0.01 vs 0.8: slip 28 vs 1 mm, simulated
/// margin -21.3 vs -19.6 mm: `biped simulate --steps 1 --step-duration-s 3
/// --servo ideal --friction MU`), so the deciding parameter is a sideways
/// floor tilt of 0-2 deg: it moves the COG over the sole by about h tan(tilt),
/// ~9 mm at 2 deg for a COM 0.25 m up (expected before the run: it ranks
/// first). The tilt's direction is fixed (90 deg): a parameter that does not
/// vary ranks last. Surprise, on the first run of this version: with friction
/// also drawn from 0.6-0.8 it ranked first and the tilt second (severity
/// counts slip, which friction drives); so friction is left out here, and what
/// the test checks is the ranking, not which physics dominates.
#[test]
fn the_deciding_parameter_ranks_first_and_a_fixed_one_last() {
    let s = write(
        "slide.toml",
        &format!(
            "{}[servo]\nmodel = \"ideal\"\n[uncertainty]\n\
             floor_tilt_deg = {{ min = 0.0, max = 2.0 }}\n\
             torso_mass_scale = {{ min = 0.99, max = 1.01 }}\n\
             floor_tilt_direction_deg = {{ min = 90.0, max = 90.0 }}\n",
            SHORT.replace("step_duration_s = 2.0", "step_duration_s = 3.0")
        ),
    );
    let out = dir("slide");
    let o = biped(&["robustness", s.to_str().unwrap(), "--samples", "30", "--out", out.to_str().unwrap()]);
    ok(&o);
    let summary: Value = serde_json::from_str(&read(&out.join("robustness.json"))).unwrap();
    let ranking = summary["sensitivity"]["ranking"].as_array().unwrap();
    let names: Vec<&str> = ranking.iter().map(|r| r["parameter"].as_str().unwrap()).collect();
    assert_eq!(names[0], "floor_tilt_deg", "{names:?}");
    assert_eq!(*names.last().unwrap(), "floor_tilt_direction_deg", "{names:?}");
    assert!(ranking.last().unwrap()["spearman_rho"].is_null());
    // The pictures are written.
    for png in ["outcome_histogram.png", "sensitivity.png", "margin_vs_top_parameter.png"] {
        assert!(std::fs::metadata(out.join(png)).unwrap().len() > 1000, "{png}");
    }
}

#[test]
fn bad_uncertainty_is_bad_input_naming_file_and_key() {
    let out = dir("bad");
    for (body, needle) in [
        ("[uncertainty]\nfrixion = { min = 0.1, max = 0.2 }\n", "uncertainty.frixion"),
        ("[uncertainty]\nfriction = { min = 0.9, max = 0.2 }\n", "uncertainty.friction.max = 0.2"),
        ("[uncertainty]\ntorso_mass_scale = { min = 0, max = 1.2 }\n", "uncertainty.torso_mass_scale.min = 0"),
        (
            "[servo]\nmodel = \"ideal\"\n[uncertainty]\nbacklash_deg = { min = 0, max = 1 }\n",
            "uncertainty.backlash_deg",
        ),
        ("[uncertainty]\n", "nothing to vary"),
        (
            "[perturbation]\nfriction = [0.1]\n[uncertainty]\nfriction = { min = 0.1, max = 0.2 }\n",
            "perturbation.friction",
        ),
    ] {
        let p = write("bad.toml", &format!("{SHORT}{body}"));
        let o = biped(&["robustness", p.to_str().unwrap(), "--samples", "2", "--out", out.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "`{body}`: {}", text(&o));
        assert!(err.contains(needle) && err.contains("bad.toml"), "`{body}`: expected `{needle}` in {err}");
    }
    // --uncertainty names its own file.
    let plain = write("plain.toml", SHORT);
    let u =
        write("u.toml", "[uncertainty]\nfriction = { dist = \"normal\", mean = 2, sd = 0.1, min = 0.1, max = 1 }\n");
    let o = biped(&[
        "robustness",
        plain.to_str().unwrap(),
        "--uncertainty",
        u.to_str().unwrap(),
        "--samples",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("u.toml") && err.contains("uncertainty.friction.mean = 2"), "{err}");
    let o = biped(&["robustness", plain.to_str().unwrap(), "--samples", "0", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
}

/// The shipped uncertainty file parses, and applies to another scenario with --uncertainty.
#[test]
fn the_shipped_uncertainty_is_valid() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/uncertainty/thesis-robot.toml");
    let spec = RobustnessSpec {
        scenario_source: "scenarios/thesis-walk-stiff-slow.toml".into(),
        scenario_toml: read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/thesis-walk-stiff-slow.toml")),
        scenario_dir: None,
        uncertainty_source: Some(path.display().to_string()),
        uncertainty_toml: Some(read(&path)),
        seed: 0,
        samples: 1,
        engine: None,
    };
    let setup = robustness::setup(spec).unwrap().unwrap();
    let keys: Vec<&str> = setup.scenario.uncertainty.params.iter().map(|(k, _)| k.name).collect();
    for k in [
        "torso_mass_scale",
        "com_offset_mm",
        "backlash_deg",
        "floor_tilt_deg",
        "floor_tilt_direction_deg",
        "contact_stiffness_scale",
        "contact_dissipation_s_per_m",
    ] {
        assert!(keys.contains(&k), "{k} not in {keys:?}");
    }
}

/// `biped sweep --samples`: sample j is the same robot in every variant, drawn as
/// `biped robustness` draws sample j, so a cell's fall count equals a robustness
/// run of that variant's scenario with the same seed.
#[test]
fn sweep_samples_give_p_fall_per_cell_equal_to_a_robustness_run_of_the_cell() {
    let unc = "[uncertainty]\ntorso_mass_scale = { min = 1.0, max = 1.5 }\nstart_pose_error_deg = { min = -0.3, max = 0.3 }\n";
    let base = write("sweep-base.toml", &format!("{SHORT}[servo]\nmodel = \"ideal\"\n{unc}"));
    let out = dir("sweep-samples");
    let o = biped(&[
        "sweep",
        "--scenario",
        base.to_str().unwrap(),
        "--grid",
        "friction=0.3,0.8",
        "--grid",
        "step_length_mm=30",
        "--samples",
        "4",
        "--seed",
        "5",
        "--out",
        out.to_str().unwrap(),
    ]);
    ok(&o);
    let csv = read(&out.join("sweep.csv"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no {name} in {header:?}"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(std::fs::metadata(out.join("pfall_map_friction_step_length_mm.png")).unwrap().len() > 1000);
    // The cell friction = 0.8, against a robustness run of the same scenario.
    let cell = rows.iter().find(|r| r[col("friction")] == "0.8").expect("a friction 0.8 row");
    let one = write("sweep-cell.toml", &format!("{SHORT}friction = 0.8\n[servo]\nmodel = \"ideal\"\n{unc}"));
    let r = dir("sweep-cell");
    let o = biped(&[
        "robustness",
        one.to_str().unwrap(),
        "--samples",
        "4",
        "--seed",
        "5",
        "--out",
        r.to_str().unwrap(),
        "--no-plots",
    ]);
    ok(&o);
    let summary: Value = serde_json::from_str(&read(&r.join("robustness.json"))).unwrap();
    assert_eq!(cell[col("samples")], "4");
    assert_eq!(cell[col("sample_falls")], summary["p_fall"]["count"].to_string(), "sweep row {cell:?} vs {summary}");
    assert_eq!(cell[col("sample_verdicts")], summary["p_fall"]["n"].to_string());
    let p: f64 = cell[col("p_fall")].parse().unwrap();
    assert!((p - summary["p_fall"]["estimate"].as_f64().unwrap()).abs() < 1e-6);
}

/// A second run on a folder in use exits 6 naming the first one's pid; Ctrl-C
/// (SIGINT) stops the first between rows with exit 130; the same command then
/// resumes and gives the files of an uninterrupted run.
#[test]
fn a_locked_folder_is_exit_6_and_ctrl_c_stops_between_rows_then_resumes() {
    let s = write(
        "lock.toml",
        &format!("{SHORT}[servo]\nmodel = \"ideal\"\n[uncertainty]\nfriction = {{ min = 0.3, max = 1.0 }}\n"),
    );
    let out = dir("locked");
    let args = |o: &Path| -> Vec<String> {
        [
            "robustness",
            s.to_str().unwrap(),
            "--samples",
            "60",
            "--jobs",
            "1",
            "--no-plots",
            "--out",
            o.to_str().unwrap(),
        ]
        .map(String::from)
        .to_vec()
    };
    let first = Command::new(env!("CARGO_BIN_EXE_biped"))
        .args(args(&out))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let pid = first.id();
    let rows =
        || std::fs::read_to_string(out.join("rows.csv")).map_or(0, |t| t.matches('\n').count().saturating_sub(1));
    let start = std::time::Instant::now();
    while rows() < 3 {
        assert!(start.elapsed().as_secs() < 120, "the first run wrote no rows");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let second = biped(&args(&out).iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(second.status.code(), Some(6), "{}", text(&second));
    assert!(String::from_utf8_lossy(&second.stderr).contains(&format!("pid {pid}")), "{}", text(&second));
    // Ctrl-C: the run finishes the sample running, writes it, and stops.
    let kill = Command::new("kill").args(["-INT", &pid.to_string()]).status().unwrap();
    assert!(kill.success());
    let o = first.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted") && err.contains("resume"), "{err}");
    let done = rows();
    assert!(done < 60, "the run was not interrupted ({done} rows)");
    let resumed = biped(&args(&out).iter().map(String::as_str).collect::<Vec<_>>());
    ok(&resumed);
    assert!(
        String::from_utf8_lossy(&resumed.stderr).contains(&format!("resuming, {done} samples already done")),
        "{}",
        text(&resumed)
    );
    // The same files as a run never interrupted.
    let whole = dir("never-interrupted");
    ok(&biped(&args(&whole).iter().map(String::as_str).collect::<Vec<_>>()));
    for f in FILES {
        assert_eq!(read(&out.join(f)), read(&whole.join(f)), "{f}");
    }
}

/// `--engine drake` on a DX-117 scenario is bad input naming the servo key,
/// refused before anything runs (and before Drake is looked for, so this
/// holds on a machine without it); the same in `biped sweep`.
#[test]
fn drake_refuses_the_dx117_before_any_work() {
    let out = dir("drake-dx117");
    let p = write("dx117-plain.toml", &format!("{SHORT}[uncertainty]\nfriction = {{ min = 0.5, max = 1.0 }}\n"));
    let (p, o) = (p.to_str().unwrap(), out.to_str().unwrap());
    for args in [
        vec!["robustness", p, "--samples", "2", "--engine", "drake", "--out", o],
        vec!["sweep", "--scenario", p, "--grid", "friction=0.8", "--engine", "drake", "--out", o],
    ] {
        let run = biped(&args);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {}", text(&run));
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(err.contains("--engine drake") && err.contains("model = \"ideal\""), "{args:?}: {err}");
        assert!(!out.join("rows.csv").exists() && !out.join("sweep.csv").exists(), "{args:?}: nothing ran");
    }
}

#[test]
fn robot_draws_the_perturbed_robots_around_that_robot() {
    // `--robot darwin-op`: the spec records the robot (a resume knows it);
    // an unknown robot is bad input naming it, before any work.
    // Darwin's knees bend forward (scenarios/darwin-op-walk.toml).
    let p = write(
        "robot.toml",
        "[gait]\nsteps = 1\nstep_duration_s = 2.0\nknee = \"forward\"\n[physics]\nsettle_s = 0.3\nhold_s = 0.2\n\
         [uncertainty]\nfriction = { min = 0.6, max = 1.0 }\n",
    );
    let out = dir("robot");
    ok(&biped(&[
        "robustness",
        p.to_str().unwrap(),
        "--samples",
        "2",
        "--robot",
        "darwin-op",
        "--out",
        out.to_str().unwrap(),
    ]));
    let spec = read(&out.join("robustness-spec.json"));
    assert!(spec.contains("robot = \\\"darwin-op\\\""), "{spec}");
    let bad = dir("robot_bad");
    let o = biped(&[
        "robustness",
        p.to_str().unwrap(),
        "--samples",
        "2",
        "--robot",
        "nosuch",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nosuch"), "{}", text(&o));
}
