//! The Rerun recordings of a plan and of a simulated walk, checked with the real Rerun tools.
//!
//! The recordings are written by the library ([`biped::record::record_plan`],
//! [`biped::record::record_sim`]) or by the `biped` binary (`--rrd`, `--spawn`) and
//! read back by `rerun rrd verify|print|compare` of the `rerun-sdk` Python
//! package at the crate's version (0.36.3), so the test checks what a viewer of
//! that version will load, not what this crate believes it wrote.
//!
//! The `rerun` CLI is installed by `bash .ci/install-rerun.sh` (CI runs it; the
//! tests run it themselves, once, when they find no CLI on PATH or in pip's
//! script folders). A test that still has no CLI **fails** with instructions; to
//! run the rest of the suite on a machine without Python, set
//! `BIPED_SKIP_RERUN_CLI=1`, which turns those checks into a loud skip. Under CI
//! (`CI` set) the skip is refused: there the CLI must be present.

use biped::record::{self, RecordingSummary};
use biped::scenario::{GaitToml, Scenario, ScenarioToml};
use biped_gait::Plan;
use biped_model::Robot;
use biped_sim::{Phase, SimRun};
use nalgebra::Point3;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const RERUN_VERSION: &str = "0.36.3";

/// `rerun` at `exe` if it answers with the crate's version, else what is wrong.
fn probe(exe: &str) -> Result<String, String> {
    match Command::new(exe).arg("--version").output() {
        Ok(out) if out.status.success() => {
            let v = String::from_utf8_lossy(&out.stdout).to_string();
            if v.contains(RERUN_VERSION) {
                Ok(exe.to_string())
            } else {
                Err(format!("`{exe} --version` says `{}`, expected {RERUN_VERSION}", v.trim()))
            }
        }
        Ok(out) => Err(format!("`{exe} --version` failed: {}", String::from_utf8_lossy(&out.stderr).trim())),
        Err(e) => Err(format!("no `{exe}` executable ({e})")),
    }
}

/// pip's script folders (site-wide and user), where `rerun` lands when pip's
/// folder is not on PATH.
fn pip_script_dirs() -> Vec<PathBuf> {
    let py = |code: &str| {
        Command::new("python3")
            .args(["-c", code])
            .output()
            .ok()
            .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()))
    };
    [
        py("import sysconfig; print(sysconfig.get_path('scripts'))"),
        py("import site; print(site.getuserbase())").map(|b| b.join("bin")),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// Finds the CLI on PATH or in pip's script folders; if it is missing, installs it
/// once with `.ci/install-rerun.sh` (pip install rerun-sdk at the crate's version),
/// so that `cargo test --workspace` alone works on a fresh machine with Python.
fn find_or_install() -> Result<String, String> {
    let look = || {
        probe("rerun")
            .or_else(|first| pip_script_dirs().iter().find_map(|d| probe(d.join("rerun").to_str()?).ok()).ok_or(first))
    };
    look().or_else(|problem| {
        if std::env::var("BIPED_SKIP_RERUN_CLI").is_ok_and(|v| v == "1") {
            return Err(problem);
        }
        eprintln!("\n*** {problem}: installing the Rerun CLI with `bash .ci/install-rerun.sh` ...");
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join(".ci/install-rerun.sh");
        let out = Command::new("bash")
            .arg(&script)
            .output()
            .map_err(|e| format!("{problem}; cannot run {}: {e}", script.display()))?;
        if !out.status.success() {
            return Err(format!("{problem}; `bash .ci/install-rerun.sh` failed:\n{}", text(&out)));
        }
        look()
    })
}

/// The `rerun` CLI, or `None` when it is missing and skipping was asked for.
fn rerun_cli() -> Option<&'static str> {
    static CLI: std::sync::OnceLock<Result<String, String>> = std::sync::OnceLock::new();
    let problem = match CLI.get_or_init(find_or_install) {
        Ok(exe) => return Some(exe.as_str()),
        Err(problem) => problem,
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
            "/world/plan/cog/ring",
            "/plots/stable_x/plan",
            "/plots/stable_y/plan",
            "/plots/stable_x/edge",
            "/plots/stable_y/edge",
            "/plots/margin_mm/plan",
            "/plots/joints_deg/left/l_knee/plan",
            "/plots/joints_deg/right/r_ankle_roll/plan",
            "/lanes/planned_support",
            "/lanes/planned_stability",
            "/events/plan",
            "/info/scenario",
        ]
        .map(String::from),
    );
    assert_entities(&dump, &want);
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

/// Every path of `want` is an entity of the `rerun rrd print -vv` dump.
fn assert_entities(dump: &str, want: &[String]) {
    let missing: Vec<&String> =
        want.iter().filter(|p| !dump.contains(&format!("{p}\n")) && !dump.contains(&format!("{p} "))).collect();
    assert!(
        missing.is_empty(),
        "entities missing from `rerun rrd print`: {missing:?}\n--- dump head ---\n{}",
        dump.chars().take(4000).collect::<String>()
    );
}

/// The chunks of a `rerun rrd print` dump that hold this project's data (entity
/// paths under `/world`, `/plots`, `/lanes`, `/events`, `/info`), not the blueprint's
/// (`/container/…`, `/view/…`, `/viewport`), which the same file carries and
/// which always has a `log_time` index.
fn recording_store(dump: &str) -> String {
    const DATA: [&str; 5] = ["/world", "/plots", "/lanes", "/events", "/info"];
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
/// (`P0D`, `PT0.02S`, `PT1M2.5S`, `PT1H…`, negative `-PT0.98S`); `None` for anything else.
fn iso_duration_s(cell: &str) -> Option<f64> {
    if let Some(positive) = cell.strip_prefix('-') {
        return iso_duration_s(positive).map(|s| -s);
    }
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
    let times = sim_times(&recording_store(&text(&out)));
    assert!(!times.is_empty(), "no sim_time values found in `rerun rrd print -vvv`");
    (times.iter().copied().fold(f64::INFINITY, f64::min), times.iter().copied().fold(f64::NEG_INFINITY, f64::max))
}

/// Every `sim_time` cell of the rows of a `rerun rrd print -vvv` dump (or of a part of it), s.
fn sim_times(dump: &str) -> Vec<f64> {
    dump.lines()
        .filter(|l| l.contains("row_"))
        .flat_map(|l| {
            l.split('┆').filter_map(|c| iso_duration_s(c.trim_matches(|ch: char| ch.is_whitespace() || ch == '│')))
        })
        .collect()
}

/// The chunks of a `rerun rrd print` dump as (entity path, chunk text).
fn chunks(dump: &str) -> Vec<(String, &str)> {
    dump.split("\nChunk(")
        .skip(1)
        .filter_map(|chunk| {
            let header = chunk.lines().next()?;
            Some((header.split(" - ").nth(1)?.trim().to_string(), chunk))
        })
        .collect()
}

#[test]
fn iso_durations_parse() {
    assert_eq!(iso_duration_s("P0D"), Some(0.0));
    assert_eq!(iso_duration_s("PT0.02S"), Some(0.02));
    assert_eq!(iso_duration_s("PT1M2.5S"), Some(62.5));
    assert_eq!(iso_duration_s("PT1H"), Some(3600.0));
    assert_eq!(iso_duration_s("-PT0.98S"), Some(-0.98));
    assert_eq!(iso_duration_s("-PT1S"), Some(-1.0));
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

// --- The simulation recording -------------------------------------------------

/// The thesis set shortened to `steps` steps on the idealised servo
/// (`scenarios/thesis-walk-ideal-servo.toml`), which walks: on the default
/// DX-117 model the thesis walk falls in its first weight shift (see
/// `scenarios/thesis-walk.toml`), and these tests want a whole walk with its hold.
fn sim_scenario(steps: i64) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/thesis-walk-ideal-servo.toml");
    // 3 s per step: at the scenario's 2 s the walk falls under the stated sole
    // contact law (docs/crosscheck.md), and these tests need one that completes.
    Scenario::load(&path, &GaitToml { steps: Some(steps), step_duration_s: Some(3.0), ..Default::default() })
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The scenario of `steps` steps planned and simulated, recorded to `name`.
fn write_sim(name: &str, steps: i64) -> (Robot, Plan, SimRun, RecordingSummary) {
    let sc = sim_scenario(steps);
    let (plan, run) = biped::runner::run_scenario(&sc).expect("the thesis set simulates");
    let robot = Robot::thesis();
    let path = out_path(name);
    let summary = record::record_sim(&robot, &plan, &run, &sc, &path).expect("recording written");
    (robot, plan, run, summary)
}

#[test]
fn one_step_simulation_verifies_and_holds_robot_contacts_cogs_polygons_and_series() {
    let Some(cli) = rerun_cli() else { return };
    let (robot, plan, run, s) = write_sim("sim_one_step.rrd", 1);
    assert_eq!(s.samples, run.samples.len());
    assert_eq!(std::fs::metadata(&s.path).unwrap().len(), s.bytes);
    verify(cli, &s.path);
    let dump = print_verbose(cli, &s.path);
    let mut want: Vec<String> = record::robot_links(&robot)
        .iter()
        .flat_map(|l| [format!("/world/sim/robot/{}", l.name), format!("/world/plan/robot/{}", l.name)])
        .collect();
    want.extend(
        [
            "/world/ground",
            "/world/sim/robot/torso/boxes",
            "/world/sim/robot/r_shin/cylinders",
            "/world/sim/contacts/left/points",
            "/world/sim/contacts/left/cop",
            "/world/sim/contacts/left/force",
            "/world/sim/contacts/right/points",
            "/world/sim/contacts/right/cop",
            "/world/sim/contacts/right/force",
            "/world/sim/cop",
            "/world/sim/cog",
            "/world/sim/cog/ring",
            "/world/sim/capture_point",
            "/world/plan/zmp",
            "/world/plan/zmp_path",
            "/world/plan/cog",
            "/world/plan/com",
            "/world/sim/polygon",
            "/world/plan/polygon",
            "/world/sim/foot_paths/left",
            "/world/plan/foot_paths/right",
            "/plots/stable_x/sim",
            "/plots/stable_y/plan",
            "/plots/stable_y/edge",
            "/plots/margin_mm/sim",
            "/plots/margin_mm/plan",
            "/plots/torso_deg/roll/sim",
            "/plots/torso_deg/pitch/sim",
            "/plots/torso_deg/upright/plan",
            "/plots/slip_mm/left/sim",
            "/plots/slip_mm/right/sim",
            "/plots/normal_force_n/left/sim",
            "/plots/joints_deg/left/l_knee/sim",
            "/plots/joints_deg/left/l_knee/plan",
            "/plots/tracking_error_deg/right/r_hip_pitch/sim",
            "/plots/torque_nm/left/l_ankle_roll/sim",
            "/plots/servo_deg/left/l_ankle_roll/goal",
            "/plots/servo_deg/left/l_ankle_roll/set_point",
            "/plots/servo_deg/right/r_knee/angle",
            "/plots/zmp/gap_mm/plan",
            "/plots/zmp/error_mm/sim",
            "/plots/zmp/capture_margin_mm/sim",
            "/lanes/planned_support",
            "/lanes/feet_on_ground",
            "/lanes/phase",
            "/lanes/sim_vs_plan",
            "/events/sim",
            "/info/scenario",
        ]
        .map(String::from),
    );
    assert_entities(&dump, &want);
    assert!(!recording_store(&dump).contains("log_time"), "the wall-clock log_time timeline should be off");

    // sim_time covers the run: the settle (negative walk time) to the end of the hold.
    let (t0, t1) = record_time_range(cli, &s.path);
    let dt = plan.config.dt_s;
    let r = &run.report;
    assert!(r.completed, "the one-step walk should complete: {r:?}");
    assert!((t0 + r.settle.settle_s).abs() <= dt, "sim_time starts at {t0} s, the settle at -{} s", r.settle.settle_s);
    let end = plan.samples.last().unwrap().t_s;
    assert!(t1 > end, "sim_time ends at {t1} s, before the walk's end {end} s: the hold is missing");
    assert!(
        ((t1 - t0) - r.sim_time_s).abs() <= dt + 1e-9,
        "sim_time spans {} s, the run simulated {} s (sample spacing {dt} s)",
        t1 - t0,
        r.sim_time_s
    );
    assert_eq!(s.time_range_s, (run.samples[0].t_s, run.samples.last().unwrap().t_s));
}

#[test]
fn sim_robot_is_posed_where_the_physics_has_its_feet_and_the_ghost_where_the_sim_predicts() {
    let sc = sim_scenario(1);
    let (plan, run) = biped::runner::run_scenario(&sc).expect("simulates");
    let robot = Robot::thesis();
    // The drawn robot: FK from the recorded torso pose and joint angles must put
    // each sole where the physics measured its foot frame.
    for s in &run.samples {
        let w = record::sim_world_from_ukks(s);
        let q = record::sim_leg_joints(s);
        let poses = record::link_poses_in_world(&robot, &w, [&q[0], &q[1]]);
        for (f, leg) in robot.legs().iter().enumerate() {
            let (_, drawn) = poses.iter().find(|(name, _)| *name == leg.sole.name).expect("sole link drawn");
            let measured = s.feet[f].world_from_foot;
            let d = (drawn.translation.vector - measured.translation.vector).norm();
            let a = drawn.rotation.angle_to(&measured.rotation);
            assert!(d < 1e-4 && a < 1e-3, "t = {} s, {}: drawn sole {d} m / {a} rad off the physics", s.t_s, leg.side);
        }
    }
    // The ghost: origins plus the plan's COM give the sim's own predicted COG.
    let origins = record::predicted_ukks_origins(&robot, &plan, &run).expect("the run has a walk");
    let mut compared = 0;
    for s in run.samples.iter().filter(|s| s.phase == Phase::Walk) {
        let Some(i) = plan.samples.iter().position(|p| (p.t_s - s.t_s).abs() < 1e-9) else { continue };
        let cog = origins[i] + plan.samples[i].com_in_ukks.coords;
        let d = (Point3::new(cog.x, cog.y, 0.0)
            - Point3::new(s.predicted_cog_in_world.x, s.predicted_cog_in_world.y, 0.0))
        .norm();
        assert!(d < 1e-9, "t = {} s: ghost COG {d} m from the simulation's predicted COG", s.t_s);
        compared += 1;
    }
    assert_eq!(compared, plan.samples.len(), "every plan sample has its walk sample");
}

#[test]
fn the_same_walk_recorded_twice_compares_equal() {
    let Some(cli) = rerun_cli() else { return };
    let (_, _, _, a) = write_sim("sim_twice_a.rrd", 1);
    let (_, _, _, b) = write_sim("sim_twice_b.rrd", 1);
    verify(cli, &b.path);
    let out = rerun(cli, &["rrd", "compare", "--unordered", a.path.to_str().unwrap(), b.path.to_str().unwrap()]);
    assert!(out.status.success(), "the same walk recorded twice differs:\n{}", text(&out));
}

/// The `[lo, hi]` of a `ScalarAxis:range` cell (`[[-1.6, 1.6]]`) in a chunk's text.
fn scalar_axis_range(chunk: &str) -> Option<(f64, f64)> {
    let row = chunk.lines().find(|l| l.contains("row_"))?;
    let inner = &row[row.find("[[")? + 2..];
    let inner = &inner[..inner.find("]]")?];
    let (lo, hi) = inner.split_once(',')?;
    Some((lo.trim().parse().ok()?, hi.trim().parse().ok()?))
}

#[test]
fn the_layout_in_the_file_sets_the_camera_the_stability_range_and_the_legends() {
    let Some(cli) = rerun_cli() else { return };
    for (name, path) in [("plan", write("layout_plan.rrd", 1).1.path), ("sim", write_sim("layout_sim.rrd", 1).3.path)] {
        let out = rerun(cli, &["rrd", "print", "-vvv", path.to_str().unwrap()]);
        assert!(out.status.success(), "`rerun rrd print -vvv` failed:\n{}", text(&out));
        let dump = text(&out);
        let all = chunks(&dump);
        let props = |what: &str| -> Vec<&str> {
            all.iter().filter(|(p, _)| p.starts_with("/view/") && p.ends_with(what)).map(|(_, c)| *c).collect()
        };
        // One 3D view, opened by its eye (position and look target), without the viewer's own grid.
        let eyes = props("/EyeControls3D");
        assert_eq!(eyes.len(), 1, "{name}: one 3D camera expected, found {}", eyes.len());
        assert!(eyes[0].contains("EyeControls3D:position") && eyes[0].contains("EyeControls3D:look_target"));
        assert_eq!(props("/LineGrid3D").len(), 1, "{name}: the viewer's grid setting is missing");
        // stable_x and stable_y: a fixed range that shows the ±1 band (the polygon's edge) with room,
        // whatever an outlier does (the thesis walk's simulated stable_y reaches -5).
        let axes = props("/ScalarAxis");
        assert_eq!(axes.len(), 2, "{name}: stable_x and stable_y views with a range expected");
        for chunk in axes {
            let (lo, hi) = scalar_axis_range(chunk).unwrap_or_else(|| panic!("{name}: no range in\n{chunk}"));
            assert!(lo < -1.0 && hi > 1.0 && hi - lo <= 4.0, "{name}: stability range {lo}..{hi} hides the ±1 band");
        }
        assert!(props("/PlotLegend").len() >= 3, "{name}: the series views place their legends");
    }
}

#[test]
fn the_ghost_is_drawn_from_t0_only_and_the_robot_from_the_start() {
    let Some(cli) = rerun_cli() else { return };
    let (_, _, run, s) = write_sim("ghost.rrd", 1);
    let out = rerun(cli, &["rrd", "print", "-vvv", s.path.to_str().unwrap()]);
    assert!(out.status.success(), "`rerun rrd print -vvv` failed:\n{}", text(&out));
    let dump = text(&out);
    let all = chunks(&dump);
    let ghost: Vec<&(String, &str)> = all.iter().filter(|(p, _)| p.starts_with("/world/plan/robot/")).collect();
    assert!(ghost.iter().any(|(p, _)| p.ends_with("/boxes")), "no ghost geometry in the recording");
    for (path, chunk) in &ghost {
        // A static chunk has no time column: it would be drawn (unposed) in the settle too.
        assert!(chunk.contains("index_name: sim_time"), "{path} is static: drawn before t = 0");
        let t0 = sim_times(chunk).into_iter().fold(f64::INFINITY, f64::min);
        assert!(t0 >= -1e-9, "{path} is drawn from t = {t0} s, before the plan starts at 0");
    }
    // The simulated robot is there from the settle's first sample.
    let settle_start = run.samples[0].t_s;
    assert!(settle_start < 0.0, "the run has a settle");
    let torso = all.iter().find(|(p, _)| p == "/world/sim/robot/torso").expect("the simulated torso's pose");
    let t0 = sim_times(torso.1).into_iter().fold(f64::INFINITY, f64::min);
    assert!((t0 - settle_start).abs() < 1e-6, "the simulated robot starts at {t0} s, the run at {settle_start} s");
}

// --- The `biped` binary's --rrd and --spawn -----------------------------------

fn biped(args: &[&str], envs: &[(&str, &str)]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biped"))
        .args(args)
        .envs(envs.iter().copied())
        .output()
        .unwrap_or_else(|e| panic!("cannot run biped {}: {e}", args.join(" ")))
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rerun_recording_cli").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// report.json without the fields that measure the machine, not the walk.
fn deterministic_report(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let obj = v.as_object_mut().expect("report.json is an object");
    for key in ["wall_time_s", "realtime_factor", "steps_per_wall_s"] {
        assert!(obj.remove(key).is_some(), "report.json has no `{key}`");
    }
    v
}

#[test]
fn simulate_reports_the_same_walk_with_and_without_rrd() {
    let a = fresh_dir("without");
    let b = fresh_dir("with");
    let rrd = b.join("x.rrd");
    let plain = biped(&["simulate", "--steps", "1", "--out", a.to_str().unwrap()], &[]);
    let recorded =
        biped(&["simulate", "--steps", "1", "--out", b.to_str().unwrap(), "--rrd", rrd.to_str().unwrap()], &[]);
    for (name, out) in [("without --rrd", &plain), ("with --rrd", &recorded)] {
        assert_eq!(out.status.code(), Some(0), "biped simulate {name} failed:\n{}", text(out));
    }
    assert_eq!(deterministic_report(&a.join("report.json")), deterministic_report(&b.join("report.json")));
    let (csv_a, csv_b) = (std::fs::read(a.join("sim.csv")).unwrap(), std::fs::read(b.join("sim.csv")).unwrap());
    assert!(csv_a == csv_b, "sim.csv differs with --rrd ({} vs {} bytes)", csv_a.len(), csv_b.len());
    assert!(!a.join("sim.rrd").exists(), "no recording was asked for, but sim.rrd was written");
    // The summary names the recording and its size.
    let stdout = String::from_utf8_lossy(&recorded.stdout);
    let bytes = std::fs::metadata(&rrd).expect("x.rrd written").len();
    assert!(stdout.contains(&format!("recorded {}", rrd.display())) && stdout.contains("KiB"), "{stdout}");
    assert!(bytes > 10_000, "x.rrd is only {bytes} bytes");
    if let Some(cli) = rerun_cli() {
        verify(cli, &rrd);
    }
}

#[test]
fn rrd_into_a_missing_folder_creates_it_and_one_that_cannot_be_made_is_an_error_naming_it() {
    let out_dir = fresh_dir("missing_folder");
    for cmd in ["simulate", "plan"] {
        let made = out_dir.join(cmd).join("new/folder/walk.rrd");
        let out =
            biped(&[cmd, "--steps", "1", "--out", out_dir.to_str().unwrap(), "--rrd", made.to_str().unwrap()], &[]);
        assert_eq!(out.status.code(), Some(0), "biped {cmd} --rrd into a missing folder:\n{}", text(&out));
        assert!(made.is_file(), "{cmd}: {} not written", made.display());
    }
    // A folder under a file cannot be made (I/O failure, exit 6), checked before the work.
    let blocked_out = fresh_dir("blocked_folder");
    let file = blocked_out.join("a_file");
    std::fs::write(&file, b"").unwrap();
    let bad = file.join("walk.rrd");
    for cmd in ["simulate", "plan"] {
        let out =
            biped(&[cmd, "--steps", "1", "--out", blocked_out.to_str().unwrap(), "--rrd", bad.to_str().unwrap()], &[]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(6), "biped {cmd} --rrd under a file:\n{}", text(&out));
        assert!(err.contains(bad.to_str().unwrap()) && err.contains("cannot create the folder"), "{cmd}: {err}");
        assert!(
            !blocked_out.join("report.json").exists() && !blocked_out.join("plan.csv").exists(),
            "{cmd} ran anyway"
        );
    }
}

#[test]
fn spawn_without_a_viewer_records_into_the_out_folder_and_says_how_to_get_one() {
    let out_dir = fresh_dir("spawn_no_viewer");
    let empty_path = fresh_dir("empty_path");
    let out = biped(
        &["plan", "--steps", "1", "--no-plots", "--out", out_dir.to_str().unwrap(), "--spawn"],
        &[("PATH", empty_path.to_str().unwrap())],
    );
    // A missing viewer is an environment failure (exit 6), reported after the file is written.
    assert_eq!(out.status.code(), Some(6), "biped plan --spawn without a viewer:\n{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--spawn") && err.contains("pip install rerun-sdk==0.36.3"), "{err}");
    let rrd = out_dir.join("plan.rrd");
    let bytes = std::fs::read(&rrd).unwrap_or_else(|e| panic!("{}: {e}", rrd.display()));
    assert_eq!(&bytes[..4], b"RRF2", "plan.rrd is not an .rrd stream");
}
