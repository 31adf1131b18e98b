//! `biped simulate` (and `biped` without arguments) as a user runs it: the report's
//! fields, determinism, exit codes, errors.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn biped_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biped")).current_dir(cwd).args(args).output().expect("run biped")
}

fn biped(args: &[&str]) -> Output {
    biped_in(Path::new(env!("CARGO_MANIFEST_DIR")), args)
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_simulate").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(o: &Output) -> String {
    format!("stdout:\n{}\nstderr:\n{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn report(out: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
}

/// The report without the fields that measure the machine, not the walk.
fn without_timing(mut v: Value) -> Value {
    for k in ["wall_time_s", "realtime_factor", "steps_per_wall_s"] {
        v.as_object_mut().unwrap().remove(k).unwrap_or_else(|| panic!("report has no `{k}`"));
    }
    v
}

/// A short walk (2 steps of 3 s) on the idealised servo, which walks them (the
/// default DX-117 model falls on this gait: scenarios/thesis-walk.toml).
fn short() -> [&'static str; 6] {
    ["--steps", "2", "--step-duration-s", "3", "--servo", "ideal"]
}

#[test]
fn report_has_every_field_the_issue_names_and_runs_are_identical() {
    let (a, b) = (dir("det_a"), dir("det_b"));
    for d in [&a, &b] {
        let mut args = vec!["simulate", "--out", d.to_str().unwrap()];
        args.extend(short());
        let o = biped(&args);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    }
    let r = report(&a);
    for k in [
        "fell",
        "fall_time_s",
        "numerical_failure",
        "distance_mm",
        "lateral_drift_mm",
        "yaw_drift_deg",
        "max_tilt_deg",
        "max_slip_mm",
        "predicted_statically_stable",
        "predicted_min_margin_mm",
        "simulated_min_margin_mm",
        "prediction_held",
        "first_disagreement_s",
        "max_tracking_error_deg",
        "torque_saturation_ratio",
        "wall_time_s",
        "sim_time_s",
    ] {
        assert!(r.get(k).is_some(), "report.json lacks `{k}`: {r:#}");
    }
    assert!(r["max_slip_mm"]["left"].is_number() && r["max_slip_mm"]["right"].is_number());
    assert_eq!(r["fell"], false, "two slow thesis steps stay upright: {r:#}");
    assert!(r["fall_time_s"].is_null());
    assert!(r["sim_time_s"].as_f64().unwrap() > 2.0 * 3.0, "walk time of 2 steps of 3 s");
    // One half step of l = 30 mm forward: 2 steps walk (2 - 1) x l.
    let d = r["distance_mm"].as_f64().unwrap();
    assert!((20.0..45.0).contains(&d), "distance {d} mm");
    // Determinism: every field but the timing, and the time series byte for byte.
    assert_eq!(without_timing(r), without_timing(report(&b)));
    let (ca, cb) = (std::fs::read(a.join("sim.csv")).unwrap(), std::fs::read(b.join("sim.csv")).unwrap());
    assert!(ca == cb, "sim.csv differs between two identical runs");
    // At rest at the end of the settle, each sole lies flat: its contact patch is
    // the whole 127 x 54 mm rectangle of Table 5.4 (in the foot frame).
    let mut rdr = csv::Reader::from_reader(&ca[..]);
    let h = rdr.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|c| c == n).unwrap_or_else(|| panic!("sim.csv lacks `{n}`"));
    let settled = rdr.records().map(Result::unwrap).filter(|r| &r[col("phase")] == "settle").last().unwrap();
    for f in ["l", "r"] {
        let v = |n: &str| -> f64 { settled[col(&format!("patch_{f}_{n}_mm"))].parse().unwrap() };
        let (len, width) = (v("x_max") - v("x_min"), v("y_max") - v("y_min"));
        assert!((len - 127.0).abs() < 1.0 && (width - 54.0).abs() < 1.0, "{f} sole patch {len} x {width} mm at rest");
    }
    let header = String::from_utf8_lossy(&ca).lines().next().unwrap().to_string();
    for col in
        ["t_s", "contact_l", "fn_l_n", "ft_l_n", "cop_x_mm", "slip_l_mm", "tilt_deg", "margin_mm", "margin_pred_mm"]
    {
        assert!(header.split(',').any(|c| c == col), "sim.csv lacks `{col}`: {header}");
    }
}

#[test]
fn no_arguments_simulates_the_thesis_walk_and_prints_the_summary() {
    let cwd = dir("noargs");
    let o = biped_in(&cwd, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    for want in ["thesis-walk", "fell", "distance walked", "prediction held", "real time", "expectations"] {
        assert!(out.contains(want), "summary lacks `{want}`:\n{out}");
    }
    let r = report(&cwd.join("out/sim"));
    assert_eq!(r["scenario"]["name"], "thesis-walk");
    assert_eq!(r["expectations_hold"], true, "{:#}", r["expectations"]);
}

#[test]
fn a_failed_expectation_is_exit_code_4() {
    let d = dir("expect");
    let scenario = d.join("wrong.toml");
    // Two slow steps (3 s each) on the ideal servo do not fall: expecting a fall must fail.
    std::fs::write(
        &scenario,
        "name = \"wrong\"\n[gait]\nsteps = 2\nstep_duration_s = 3.0\n[servo]\nmodel = \"ideal\"\n[expect]\nfell = true\n",
    )
    .unwrap();
    let o = biped(&["simulate", scenario.to_str().unwrap(), "--out", d.join("out").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(4), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("FAIL"), "{}", text(&o));
    assert_eq!(report(&d.join("out"))["expectations_hold"], false);
}

#[test]
fn bad_input_is_exit_code_2_with_the_field_named() {
    let d = dir("bad");
    let cases: [(&[&str], &str); 4] = [
        (&["simulate", "--friction", "-1"], "friction"),
        (&["simulate", "--sim-dt-ms", "0"], "dt"),
        (&["simulate", "no/such/scenario.toml"], "no/such/scenario.toml"),
        (&["simulate", "--torso-mass-scale", "nan"], "torso_mass_scale"),
    ];
    for (args, want) in cases {
        let mut a = args.to_vec();
        a.extend(["--out", d.to_str().unwrap()]);
        let o = biped(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        assert!(err.contains(want), "{args:?}: expected `{want}` in: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

/// `--trace` stores the run; `--rejudge` judges it again without stepping: the
/// same criteria give the same report and samples, another debounce another
/// verdict, and bad uses are refused naming what is wrong.
#[test]
fn a_stored_run_is_rejudged_without_stepping() {
    let out = dir("traced");
    let o = biped(&[&["simulate"], &short()[..], &["--trace", "--json", "--out", out.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", text(&o));
    let first = report(&out);
    assert!(out.join("trace.csv").is_file());
    let again = dir("rejudged");
    let args = |extra: &[&'static str]| -> Vec<String> {
        [
            &["simulate"],
            &short()[..],
            &["--rejudge", out.to_str().unwrap(), "--out", again.to_str().unwrap(), "--json"],
            extra,
        ]
        .concat()
        .into_iter()
        .map(String::from)
        .collect()
    };
    let run = |a: Vec<String>| biped(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let o = run(args(&[]));
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(
        without_timing(first.clone()),
        without_timing(report(&again)),
        "re-judged with the same criteria, the report changed"
    );
    assert_eq!(std::fs::read(out.join("sim.csv")).unwrap(), std::fs::read(again.join("sim.csv")).unwrap());
    // A debounce of 0 ms counts every touch-down timing as a support mismatch:
    // more mismatch time than the 50 ms default (which drops episodes shorter than it).
    // (Exit 0 or 4: the re-judged [expect] may hold or not at debounce 0; what
    // is tested is the mismatch time below, and that the flag is no bad input.)
    let o = run(args(&["--support-debounce-ms", "0"]));
    assert!(o.status.code() == Some(0) || o.status.code() == Some(4), "{}", text(&o));
    let strict = report(&again);
    let t = |r: &Value| r["tip_time_s"].as_f64().unwrap() + r["scuff_time_s"].as_f64().unwrap();
    assert!(t(&strict) > t(&first), "debounce 0: {} s of mismatch vs {} s", t(&strict), t(&first));
    // A fall tilt above the stored run's 45 deg needs a new run: refused with --rejudge,
    // and a fresh run with it steps until 60 deg.
    let o = run(args(&["--fall-tilt-deg", "60"]));
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("a looser fall criterion needs a new run"), "{}", text(&o));
    let fresh = dir("fresh-60");
    let o =
        biped(&[&["simulate"], &short()[..], &["--fall-tilt-deg", "60", "--out", fresh.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", text(&o));
    // Another gait than the stored run's: refused, exit 2, naming the file.
    let o = run(args(&["--interp", "bspline"]));
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("trace.csv"), "{}", text(&o));
    // The same gait on other physics (friction): refused too, naming the file.
    let o = run(args(&["--friction", "0.5"]));
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("trace.csv") && err.contains("another robot, physics or servo setup"), "{}", text(&o));
    // No stored run: exit 2, naming the file.
    let o = biped(&[&["simulate"], &short()[..], &["--rejudge", again.join("nowhere").to_str().unwrap()]].concat());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nowhere"), "{}", text(&o));
}

#[test]
fn the_default_run_takes_out_and_ends_with_what_it_means_and_what_next() {
    // `biped` alone runs the thesis walk; `--out` belongs to it too. Expected
    // before the run: the factory-set DX-117s fall in the first step (the
    // README's *What the first run means*), every expectation holds (exit 0), and the last
    // lines say what that means and which command shows a walk that stands.
    let d = dir("default-out");
    let o = biped(&["--out", d.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(d.join("report.json").is_file());
    let out = String::from_utf8_lossy(&o.stdout);
    let tail: Vec<&str> = out.lines().rev().take(6).collect();
    let tail = tail.into_iter().rev().collect::<Vec<_>>().join("\n");
    assert!(tail.contains("meaning: the robot fell at 0."), "{tail}");
    assert!(tail.contains("the static plan predicted a stable walk"), "{tail}");
    assert!(tail.contains("simulate scenarios/thesis-walk-stiff-slow.toml"), "{tail}");
    // A command's own flags are not the default run's.
    let o = biped(&["--out", d.to_str().unwrap(), "plan"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    std::fs::remove_dir_all(&d).ok();
}
