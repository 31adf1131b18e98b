//! `biped simulate --controller CMD` and `--stabiliser` (issue 24): the owner's
//! controller in lock-step over the documented line protocol
//! (docs/controller-protocol.md).
//!
//! * The shipped Python example (`tools/controller/stabiliser.py`) gives the
//!   same report and a byte-identical `sim.csv` as the built-in stabiliser
//!   with the same gains: one law in two languages, computing the same.
//! * Every malformed reply, a late one and a controller that exits end the
//!   run with exit code 8 and an error naming the period and the field; the
//!   run's files are written and say so (`control.error`, `completed = false`).
//! * A controller with the ideal servo is bad input (exit 2) naming the key.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn biped(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biped")).current_dir(root()).args(args).output().expect("run biped")
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_controller").join(name);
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

/// The thesis walk cut to one step after a short settle, on factory DX-117s, with `extra` appended.
fn scenario(d: &Path, extra: &str) -> PathBuf {
    let p = d.join("walk.toml");
    let text = format!(
        "name = \"short\"\n[gait]\nsteps = 1\n[physics]\nsettle_s = 0.3\nhold_s = 0.1\n[servo]\nmodel = \"dx117\"\n{extra}"
    );
    std::fs::write(&p, text).unwrap();
    p
}

const GAINS: &str = "[controller]\nkind = \"stabiliser\"\ntilt_ankle = -2.0\ntilt_hip = 1.5\nrate_ankle_s = 0.02\n\
                     rate_hip_s = -0.01\ncop_damping_nm_s_per_rad = 0.5\ncop_return_s = 0.3\nmax_correction_deg = 8\n\
                     sag_gain_per_s = 2.0\n";
const PY_GAINS: &str = "--tilt-ankle -2 --tilt-hip 1.5 --rate-ankle-s 0.02 --rate-hip-s -0.01 \
                        --cop-damping-nm-s-per-rad 0.5 --cop-return-s 0.3 --max-correction-deg 8 --sag-gain-per-s 2";

#[test]
fn the_python_example_gives_the_built_in_stabilisers_report() {
    let (a, b) = (dir("builtin"), dir("python"));
    let o = biped(&["simulate", scenario(&a, GAINS).to_str().unwrap(), "--out", a.to_str().unwrap()]);
    assert!(o.status.code() == Some(0), "{}", text(&o));
    let cmd = format!("python3 tools/controller/stabiliser.py {PY_GAINS}");
    let o =
        biped(&["simulate", scenario(&b, "").to_str().unwrap(), "--controller", &cmd, "--out", b.to_str().unwrap()]);
    assert!(o.status.code() == Some(0), "{}", text(&o));
    let (ra, rb) = (report(&a), report(&b));
    assert_eq!(ra["control"]["controller"], "stabiliser");
    assert_eq!(rb["control"]["controller"], "external");
    assert!(ra["control"]["periods"].as_u64().unwrap() > 10, "{}", ra["control"]);
    assert!(ra["control"]["max_correction_deg"].as_f64().unwrap() > 0.0, "the stabiliser corrected nothing");
    for k in ["fell", "fall_time_s", "distance_mm", "max_tilt_deg", "lateral_drift_mm", "max_tracking_error_deg"] {
        assert_eq!(ra[k], rb[k], "{k}");
    }
    for k in ["periods", "max_correction_deg", "max_tilt_estimate_error_deg", "max_sensed_sole_force_n"] {
        assert_eq!(ra["control"][k], rb["control"][k], "control.{k}");
    }
    let (ca, cb) = (std::fs::read(a.join("sim.csv")).unwrap(), std::fs::read(b.join("sim.csv")).unwrap());
    assert!(ca == cb, "sim.csv differs between the built-in and the Python stabiliser");
}

/// The example's defaults are the built-in stabiliser's (`StabiliserGains::default`).
#[test]
fn the_python_examples_defaults_are_the_built_in_ones() {
    let (a, b) = (dir("builtin_defaults"), dir("python_defaults"));
    let o = biped(&["simulate", scenario(&a, "").to_str().unwrap(), "--stabiliser", "--out", a.to_str().unwrap()]);
    assert!(o.status.code() == Some(0), "{}", text(&o));
    let o = biped(&[
        "simulate",
        scenario(&b, "").to_str().unwrap(),
        "--controller",
        "python3 tools/controller/stabiliser.py",
        "--out",
        b.to_str().unwrap(),
    ]);
    assert!(o.status.code() == Some(0), "{}", text(&o));
    assert!(report(&a)["control"]["max_correction_deg"].as_f64().unwrap() > 0.0, "the stabiliser corrected nothing");
    let (ca, cb) = (std::fs::read(a.join("sim.csv")).unwrap(), std::fs::read(b.join("sim.csv")).unwrap());
    assert!(ca == cb, "sim.csv differs between --stabiliser and the Python example with its defaults");
}

/// A Python controller answering the plan's own command, with `mutate(reply, period)` applied.
fn controller(body: &str) -> String {
    format!(
        "python3 -c '\nimport sys, json, time\nfor line in sys.stdin:\n    m = json.loads(line)\n    \
         if m[\"type\"] != \"period\": continue\n    k = m[\"period\"]\n    \
         r = {{\"period\": k, \"goal_position\": m[\"plan\"][\"goal_position\"], \"moving_speed\": m[\"plan\"][\"moving_speed\"]}}\n\
         {body}\n    print(json.dumps(r), flush=True)\n'"
    )
}

#[test]
fn every_bad_reply_ends_the_run_naming_the_period_and_the_field() {
    let cases: [(&str, &str, &str); 8] = [
        ("not_json", "    if k == 2: print(\"oops\", flush=True); continue", "period 2 (t = 0.040 s), reply"),
        ("wrong_period", "    if k == 1: r[\"period\"] = 7", "period 1 (t = 0.020 s), period"),
        (
            "eleven",
            "    if k == 3: r[\"goal_position\"] = r[\"goal_position\"][:11]",
            "period 3 (t = 0.060 s), goal_position",
        ),
        ("out_of_range", "    if k == 0: r[\"moving_speed\"][4] = 1024", "period 0 (t = 0.000 s), moving_speed[4]"),
        ("negative", "    if k == 1: r[\"goal_position\"][0] = -1", "period 1 (t = 0.020 s), goal_position[0]"),
        ("missing", "    if k == 2: del r[\"moving_speed\"]", "period 2 (t = 0.040 s), moving_speed"),
        ("exits", "    if k == 2: sys.exit(3)", "period 2 (t = 0.040 s), reply"),
        ("late", "    if k == 1: time.sleep(3)", "period 1 (t = 0.020 s), reply: no reply within 300 ms"),
    ];
    for (name, body, needle) in cases {
        let d = dir(name);
        let o = biped(&[
            "simulate",
            scenario(&d, "").to_str().unwrap(),
            "--controller",
            &controller(body),
            "--controller-timeout-ms",
            "300",
            "--out",
            d.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(8), "{name}: {}", text(&o));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{name}: expected `{needle}` in\n{err}");
        let r = report(&d);
        assert!(r["control"]["error"].as_str().unwrap().contains(needle), "{name}: {}", r["control"]);
        assert_eq!(r["completed"], false, "{name}");
        assert_eq!(r["fell"], false, "{name}: a controller failure is not a fall");
        let csv = std::fs::read_to_string(d.join("sim.csv")).unwrap();
        assert!(csv.lines().count() > 10, "{name}: sim.csv holds the settle at least");
    }
}

#[test]
fn a_controller_that_cannot_start_or_an_ideal_servo_is_refused() {
    let d = dir("ideal");
    let p = d.join("ideal.toml");
    std::fs::write(&p, "[servo]\nmodel = \"ideal\"\n[controller]\nkind = \"stabiliser\"\n").unwrap();
    let o = biped(&["simulate", p.to_str().unwrap(), "--out", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("controller.kind"), "{}", text(&o));
    let p = d.join("bad.toml");
    std::fs::write(&p, "[controller]\nkind = \"stabiliser\"\nmax_correction_deg = 90\n").unwrap();
    let o = biped(&["simulate", p.to_str().unwrap(), "--out", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("controller.max_correction_deg = 90"), "{}", text(&o));
    let p = d.join("keys.toml");
    std::fs::write(&p, "[controller]\ntilt_ankle = 1.0\n").unwrap();
    let o = biped(&["simulate", p.to_str().unwrap(), "--out", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("controller.tilt_ankle"), "{}", text(&o));
    // A command that does not exist: the shell says so and exits; the run ends at period 0.
    let s = dir("missing");
    let o = biped(&[
        "simulate",
        scenario(&s, "").to_str().unwrap(),
        "--controller",
        "no-such-controller-xyz",
        "--out",
        s.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(8), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("period 0"), "{}", text(&o));
}
