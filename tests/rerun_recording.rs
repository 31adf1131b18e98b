//! The Rerun recording of a plan, checked with the real Rerun tools.
//!
//! The recordings are written by the library ([`biped::record::record_plan`]) and
//! read back by `rerun rrd verify|print|compare` of the `rerun-sdk` Python
//! package at the crate's version (0.36.3), so the test checks what a viewer of
//! that version will load, not what this crate believes it wrote.
//!
//! The `rerun` CLI is installed by `bash .ci/install-rerun.sh` (CI runs it). A
//! test that needs the CLI and cannot find it **fails** with instructions; to
//! run the rest of the suite on a machine without Python, set
//! `BIPED_SKIP_RERUN_CLI=1`, which turns those checks into a loud skip. Under CI
//! (`CI` set) the skip is refused: there the CLI must be present.

use biped::record::{self, RecordingSummary};
use biped::scenario::{GaitToml, Scenario, ScenarioToml};
use biped_gait::Plan;
use biped_model::Robot;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const RERUN_VERSION: &str = "0.36.3";

/// The `rerun` CLI, or `None` when it is missing and skipping was asked for.
fn rerun_cli() -> Option<&'static str> {
    let found = Command::new("rerun").arg("--version").output();
    let problem = match &found {
        Ok(out) if out.status.success() => {
            let v = String::from_utf8_lossy(&out.stdout).to_string();
            if v.contains(RERUN_VERSION) {
                return Some("rerun");
            }
            format!("`rerun --version` says `{}`, expected {RERUN_VERSION}", v.trim())
        }
        Ok(out) => format!("`rerun --version` failed: {}", String::from_utf8_lossy(&out.stderr).trim()),
        Err(e) => format!("no `rerun` executable on PATH ({e})"),
    };
    let skip = std::env::var("BIPED_SKIP_RERUN_CLI").is_ok_and(|v| v == "1");
    let ci = std::env::var_os("CI").is_some();
    let install = "install it with `bash .ci/install-rerun.sh` (pip install rerun-sdk==0.36.3)";
    if skip && !ci {
        eprintln!(
            "\n*** SKIPPED: the Rerun CLI checks of this test did not run: {problem}.\n\
             *** {install}, or unset BIPED_SKIP_RERUN_CLI to make this a failure.\n"
        );
        None
    } else {
        panic!(
            "{problem}: the recording cannot be checked with the Rerun tools; {install}. \
             (Set BIPED_SKIP_RERUN_CLI=1 to skip these checks outside CI.)"
        );
    }
}

fn rerun(cli: &str, args: &[&str]) -> Output {
    Command::new(cli).args(args).output().unwrap_or_else(|e| panic!("cannot run `rerun {}`: {e}", args.join(" ")))
}

fn text(out: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr))
}

fn scenario(steps: i64) -> Scenario {
    Scenario::resolve(
        ScenarioToml {
            name: Some(format!("test-{steps}-step")),
            description: Some("The thesis set, shortened for the recording test".into()),
            gait: GaitToml { steps: Some(steps), ..Default::default() },
            ..Default::default()
        },
        "tests/rerun_recording.rs",
        None,
    )
    .expect("valid scenario")
}

fn plan_of(scenario: &Scenario) -> (Robot, Plan) {
    let robot = Robot::thesis();
    let plan = biped_gait::plan(&robot, &scenario.plan).expect("the thesis set plans");
    (robot, plan)
}

fn out_path(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rerun_recording");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    let _ = std::fs::remove_file(&p);
    p
}

fn write(name: &str, steps: i64) -> (Plan, RecordingSummary) {
    let sc = scenario(steps);
    let (robot, plan) = plan_of(&sc);
    let path = out_path(name);
    let summary = record::record_plan(&robot, &plan, &sc, &path).expect("recording written");
    (plan, summary)
}

fn verify(cli: &str, path: &Path) {
    let out = rerun(cli, &["rrd", "verify", path.to_str().unwrap()]);
    assert!(out.status.success(), "`rerun rrd verify {}` failed:\n{}", path.display(), text(&out));
}

/// Every entity path that `rerun rrd print -v` names, with the timelines of its chunks.
fn print_verbose(cli: &str, path: &Path) -> String {
    let out = rerun(cli, &["rrd", "print", "-vv", path.to_str().unwrap()]);
    assert!(out.status.success(), "`rerun rrd print` failed:\n{}", text(&out));
    text(&out)
}

#[test]
fn written_file_is_an_rrd_with_a_summary_that_matches_the_plan() {
    let (plan, s) = write("one_step_plain.rrd", 1);
    let bytes = std::fs::read(&s.path).unwrap();
    assert_eq!(bytes.len() as u64, s.bytes, "summary size vs file size");
    // Rerun's stream header starts with the magic `RRF2`.
    assert_eq!(&bytes[..4], b"RRF2", "not an .rrd stream header: {:?}", &bytes[..8.min(bytes.len())]);
    assert_eq!(s.samples, plan.samples.len());
    assert_eq!(s.time_range_s, (plan.samples[0].t_s, plan.samples.last().unwrap().t_s));
}

#[test]
fn a_bad_path_is_an_error_that_names_it() {
    let sc = scenario(1);
    let (robot, plan) = plan_of(&sc);
    let bad = Path::new(env!("CARGO_TARGET_TMPDIR")).join("no/such/folder/x.rrd");
    let e = record::record_plan(&robot, &plan, &sc, &bad).unwrap_err().to_string();
    assert!(e.contains("no/such/folder/x.rrd"), "{e}");
}

#[test]
fn one_step_plan_verifies_and_holds_robot_cog_polygon_and_series() {
    let Some(cli) = rerun_cli() else { return };
    let (plan, s) = write("one_step.rrd", 1);
    verify(cli, &s.path);
    let dump = print_verbose(cli, &s.path);
    let robot = Robot::thesis();
    let mut want: Vec<String> =
        record::robot_links(&robot).iter().map(|l| format!("/world/plan/robot/{}", l.name)).collect();
    want.extend(
        [
            "/world/ground",
            "/world/plan/robot/torso/boxes",
            "/world/plan/robot/l_hip_roll_link/cylinders",
            "/world/plan/cog",
            "/world/plan/com",
            "/world/plan/polygon",
            "/world/plan/foot_paths/left",
            "/world/plan/foot_paths/right",
            "/plots/stability/stable_x/plan",
            "/plots/stability/stable_y/plan",
            "/plots/margin_mm/plan",
            "/plots/joints_deg/left/l_knee/plan",
            "/plots/joints_deg/right/r_ankle_roll/plan",
            "/plots/states/plan/support",
            "/plots/states/plan/static",
            "/events/plan",
            "/info/scenario",
        ]
        .map(String::from),
    );
    let missing: Vec<&String> =
        want.iter().filter(|p| !dump.contains(&format!("{p}\n")) && !dump.contains(&format!("{p} "))).collect();
    assert!(
        missing.is_empty(),
        "entities missing from `rerun rrd print`: {missing:?}\n--- dump head ---\n{}",
        &dump[..dump.len().min(4000)]
    );
    let data = recording_store(&dump);
    assert!(data.contains("sim_time"), "no sim_time timeline in the recording");
    // The blueprint store always carries log_time; the data must not.
    assert!(!data.contains("log_time"), "the wall-clock log_time timeline should be off in the data");

    let (t0, t1) = record_time_range(cli, &s.path);
    let dt = plan.config.dt_s;
    let end = plan.samples.last().unwrap().t_s;
    assert!(t0.abs() <= dt, "sim_time starts at {t0} s, the plan at 0 s");
    assert!((t1 - end).abs() <= dt, "sim_time ends at {t1} s, the plan at {end} s (dt {dt} s)");
}

/// The chunks of a `rerun rrd print` dump that hold this project's data (entity
/// paths under `/world`, `/plots`, `/events`, `/info`), not the blueprint's
/// (`/container/…`, `/view/…`, `/viewport`), which the same file carries and
/// which always has a `log_time` index.
fn recording_store(dump: &str) -> String {
    const DATA: [&str; 4] = ["/world", "/plots", "/events", "/info"];
    dump.split("\nChunk(")
        .skip(1)
        .filter(|chunk| {
            let header = chunk.lines().next().unwrap_or_default();
            header.split(" - ").nth(1).is_some_and(|path| DATA.iter().any(|d| path.trim().starts_with(d)))
        })
        .collect::<Vec<_>>()
        .join("\nChunk(")
}

/// Seconds of an ISO 8601 duration as `rerun rrd print` shows `sim_time`
/// (`P0D`, `PT0.02S`, `PT1M2.5S`, `PT1H…`); `None` for anything else.
fn iso_duration_s(cell: &str) -> Option<f64> {
    let rest = cell.strip_prefix('P')?;
    if rest == "0D" {
        return Some(0.0);
    }
    let mut rest = rest.strip_prefix('T')?;
    let mut total = 0.0;
    for (unit, scale) in [('H', 3600.0), ('M', 60.0), ('S', 1.0)] {
        if let Some(i) = rest.find(unit) {
            total += rest[..i].parse::<f64>().ok()? * scale;
            rest = &rest[i + 1..];
        }
    }
    rest.is_empty().then_some(total)
}

/// The `sim_time` range over the whole recording, s, as the Rerun tools read it:
/// every row of every data chunk (`rerun rrd print -vvv`).
fn record_time_range(cli: &str, path: &Path) -> (f64, f64) {
    let out = rerun(cli, &["rrd", "print", "-vvv", path.to_str().unwrap()]);
    assert!(out.status.success(), "`rerun rrd print -vvv` failed:\n{}", text(&out));
    let dump = recording_store(&text(&out));
    let times: Vec<f64> = dump
        .lines()
        .filter(|l| l.contains("row_"))
        .flat_map(|l| {
            l.split('┆').filter_map(|c| iso_duration_s(c.trim_matches(|ch: char| ch.is_whitespace() || ch == '│')))
        })
        .collect();
    assert!(!times.is_empty(), "no sim_time values found in `rerun rrd print -vvv`");
    (times.iter().copied().fold(f64::INFINITY, f64::min), times.iter().copied().fold(f64::NEG_INFINITY, f64::max))
}

#[test]
fn iso_durations_parse() {
    assert_eq!(iso_duration_s("P0D"), Some(0.0));
    assert_eq!(iso_duration_s("PT0.02S"), Some(0.02));
    assert_eq!(iso_duration_s("PT1M2.5S"), Some(62.5));
    assert_eq!(iso_duration_s("PT1H"), Some(3600.0));
    assert_eq!(iso_duration_s("row_18F1"), None);
    assert_eq!(iso_duration_s("PTxS"), None);
}

#[test]
fn writing_twice_gives_two_files_that_verify_and_compare_equal() {
    let Some(cli) = rerun_cli() else { return };
    let (_, a) = write("twice_a.rrd", 1);
    let (_, b) = write("twice_b.rrd", 1);
    verify(cli, &a.path);
    verify(cli, &b.path);
    let out = rerun(cli, &["rrd", "compare", "--unordered", a.path.to_str().unwrap(), b.path.to_str().unwrap()]);
    assert!(out.status.success(), "the same plan recorded twice differs:\n{}", text(&out));
}

#[test]
fn thesis_plan_recording_stays_small() {
    let Some(cli) = rerun_cli() else { return };
    let (plan, s) = write("thesis.rrd", 4);
    verify(cli, &s.path);
    let secs = plan.samples.last().unwrap().t_s;
    let per_s = s.bytes as f64 / secs;
    eprintln!(
        "thesis plan: {} samples over {secs} s -> {} bytes, {:.0} bytes per simulated second",
        s.samples, s.bytes, per_s
    );
    assert!(per_s < 1.0e6, "{per_s:.0} bytes per simulated second: the recording grew");
}
