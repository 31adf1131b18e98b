//! Faults a user meets and a crash causes (issue 11): closed pipes, folders that
//! cannot be written, a full disk, two sweeps on one folder, a sweep killed with
//! SIGKILL or stopped with Ctrl-C at any moment and resumed, a `rows.csv` torn while
//! it was created or appended. Each test says what it guards; none of them times the
//! program (the one wait with a limit only catches a walk run before its `--out` is
//! checked).

use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

fn exe() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_biped"));
    for k in ["SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN", "JOB_COMPLETION_INDEX"] {
        c.env_remove(k);
    }
    c.env_remove("BIPED_SWEEP_FSYNC");
    c
}

fn biped(args: &[&str]) -> Output {
    exe().args(args).output().expect("run biped")
}

fn text(o: &Output) -> String {
    format!(
        "exit {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("faults").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.parent().unwrap()).unwrap();
    d
}

// ---------------------------------------------------------------- pipes

/// `biped urdf | head -1`: the reader goes away; std's `print!` then panics (exit 101)
/// unless the program treats the broken pipe as the end of its output. The pipe's
/// read end is closed before the program starts, so every write is EPIPE (closing it
/// after the spawn would race: a fast program fills the pipe's buffer first).
#[test]
fn a_closed_stdout_is_a_quiet_exit_141_not_a_panic() {
    for args in [&["urdf"][..], &["model"][..], &["fk", "--leg", "left", "--deg", "0,0,-20,40,-20,0"][..]] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = exe().args(args).stdout(writer).stderr(Stdio::piped()).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(141), "biped {args:?}: {:?}, stderr: {err}", o.status);
        assert!(!err.contains("panicked"), "biped {args:?} panicked: {err}");
    }
}

/// A full disk is the environment's failure (exit 6), not bad input (2). The output
/// files are symlinks to `/dev/full`, which answers every write with ENOSPC. (Never
/// `--rrd /dev/full` itself: a writer that renames a temporary file over its target
/// would replace the device node; through a symlink it replaces only the link.)
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_is_exit_6() {
    let out = tmp("full-disk");
    std::fs::create_dir_all(&out).unwrap();
    for f in ["plan.csv", "plan.json"] {
        std::os::unix::fs::symlink("/dev/full", out.join(f)).unwrap();
    }
    let o = biped(&["plan", "--no-plots", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(6), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("No space left"), "{err}");
    let dev = std::fs::metadata("/dev/full").unwrap();
    assert!(!dev.is_file(), "/dev/full was replaced by a file");
}

/// An output folder that cannot be created (a file is in the way) is exit 6.
#[test]
fn an_output_folder_that_cannot_be_made_is_exit_6() {
    let d = tmp("file-in-the-way");
    std::fs::create_dir_all(&d).unwrap();
    let file = d.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    let out = file.join("plan");
    let o = biped(&["plan", "--no-plots", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(6), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("a-file"), "{}", text(&o));
    // Bad input stays 2: a scenario file that does not exist.
    let o =
        biped(&["plan", "--no-plots", "--out", d.join("p").to_str().unwrap(), d.join("nope.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
}

/// `simulate --out` into a folder that cannot be made must fail before the walk,
/// not after it. The walk asked for here (60 steps of 5 s: 300 s simulated) takes
/// minutes; the folder check takes milliseconds. The wait limit only catches the
/// old order (run first, create the folder after).
#[test]
fn simulate_checks_its_out_folder_before_the_run() {
    let d = tmp("simulate-out");
    std::fs::create_dir_all(&d).unwrap();
    let file = d.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let out = file.join("sim");
    let mut child = exe()
        .args(["simulate", "--steps", "60", "--step-duration-s", "5", "--out", out.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("simulate ran the walk before finding that --out {} cannot be created", out.display());
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert_eq!(status.code(), Some(6), "{err}");
    assert!(err.contains("cannot create") && err.contains("a-file"), "{err}");
}

/// `--rrd` in a folder that does not exist yet: created, as `--out` is (docs/simulate.md's
/// first Rerun example on a fresh clone).
#[test]
fn rrd_folder_is_created_before_the_run() {
    let d = tmp("rrd-folder");
    let rrd = d.join("fresh").join("deeper").join("plan.rrd");
    let o = biped(&["plan", "--no-plots", "--out", d.join("plan").to_str().unwrap(), "--rrd", rrd.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(std::fs::metadata(&rrd).unwrap().len() > 0, "no recording at {}", rrd.display());
}

/// URDF inertias no body can have and mesh collisions are refused with the link named.
#[test]
fn impossible_urdfs_are_refused_by_the_cli_with_exit_2() {
    let urdf = biped_model::THESIS_URDF;
    let from = r#"<inertia ixx="0.00003189530472385417" ixy="0" ixz="0" iyy="0.0000060967443541666675" iyz="-0.000000000000000000005728431144921831" izz="0.00003189530472385417"/>"#;
    let d = tmp("urdf");
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("triangle.urdf");
    std::fs::write(
        &p,
        urdf.replacen(from, r#"<inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="3e-5"/>"#, 1),
    )
    .unwrap();
    let o = biped(&["model", "--urdf", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("triangle.urdf") && err.contains("l_shin") && err.contains("triangle inequality"), "{err}");
}

// ---------------------------------------------------------------- sweeps

/// A short base walk: 2 steps of 1 s, short settle and hold, so a variant costs a
/// fraction of a second.
fn base() -> PathBuf {
    static BASE: OnceLock<PathBuf> = OnceLock::new();
    BASE.get_or_init(|| {
        let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("faults");
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("base.toml");
        std::fs::write(
            &p,
            "name = \"faults-base\"\n[gait]\nsteps = 2\nstep_duration_s = 1.0\n[physics]\nsettle_s = 0.3\nhold_s = 0.2\n",
        )
        .unwrap();
        p
    })
    .clone()
}

/// 12 variants: lateral shifts 40 and 45 mm (simulated, seconds each) and 60 mm
/// (an infeasible plan: not simulated, instant), over four friction values.
const GRID: [&str; 4] = ["--grid", "lateral_shift_mm=40,45,60", "--grid", "friction=0.2:0.8:0.2"];
const VARIANTS: usize = 12;

fn sweep_cmd(out: &Path, jobs: &str) -> Command {
    let mut c = exe();
    let b = base();
    c.args(["sweep", "--scenario", b.to_str().unwrap(), "--out", out.to_str().unwrap(), "--no-plots", "--jobs", jobs]);
    c.args(GRID);
    c
}

fn run_to_end(out: &Path) -> Output {
    let o = sweep_cmd(out, "2").output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    o
}

/// The uninterrupted sweep, once per test binary, and how long it took (only to
/// spread the kill moments over a run; nothing asserts on it).
fn reference_run() -> &'static (PathBuf, Duration) {
    static REF: OnceLock<(PathBuf, Duration)> = OnceLock::new();
    REF.get_or_init(|| {
        let d = tmp("reference");
        let start = Instant::now();
        run_to_end(&d);
        (d, start.elapsed())
    })
}

fn reference() -> &'static Path {
    &reference_run().0
}

fn bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// rows.csv as a sorted list of lines (its order depends on which thread finished first).
fn sorted_rows(dir: &Path) -> Vec<String> {
    let t = String::from_utf8(bytes(&dir.join("rows.csv"))).unwrap();
    let mut lines: Vec<String> = t.lines().map(String::from).collect();
    lines[1..].sort();
    lines
}

fn same_as_reference(dir: &Path) {
    let r = reference();
    for f in ["sweep.csv", "sweep.json", "sweep-spec.json"] {
        assert!(
            bytes(&r.join(f)) == bytes(&dir.join(f)),
            "{f} of {} differs from the uninterrupted run",
            dir.display()
        );
    }
    assert_eq!(sorted_rows(dir), sorted_rows(r), "rows.csv of {}", dir.display());
    assert!(!dir.join("rows.csv.tmp").exists() && !dir.join("sweep.csv.tmp").exists());
}

fn header_line() -> String {
    String::from_utf8(bytes(&reference().join("rows.csv"))).unwrap().lines().next().unwrap().to_string() + "\n"
}

/// Killed while it created rows.csv: the file is empty, or holds part of the header.
/// The next run resumes (it used to refuse until the user deleted the file).
#[test]
fn a_rows_file_killed_while_created_is_treated_as_fresh() {
    let head = header_line();
    for (name, content) in
        [("empty", String::new()), ("torn-header", head[..head.len() / 2].to_string()), ("header", head.clone())]
    {
        let d = tmp(&format!("fresh-{name}"));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::copy(reference().join("sweep-spec.json"), d.join("sweep-spec.json")).unwrap();
        std::fs::write(d.join("rows.csv"), &content).unwrap();
        run_to_end(&d);
        same_as_reference(&d);
    }
}

/// A torn last row is dropped by writing the complete rows to a new file and renaming
/// it over rows.csv, never by rewriting rows.csv in place (a kill then could lose
/// every row): the repaired file is a new inode.
#[cfg(unix)]
#[test]
fn a_torn_last_row_is_repaired_by_a_new_file_and_a_rename() {
    use std::os::unix::fs::MetadataExt as _;
    let d = tmp("torn-row");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::copy(reference().join("sweep-spec.json"), d.join("sweep-spec.json")).unwrap();
    let rows = String::from_utf8(bytes(&reference().join("rows.csv"))).unwrap();
    let lines: Vec<&str> = rows.lines().collect();
    // The header, three rows, and half of the fourth.
    let torn = format!("{}\n{}", lines[..4].join("\n"), &lines[4][..lines[4].len() / 2]);
    std::fs::write(d.join("rows.csv"), &torn).unwrap();
    let inode = std::fs::metadata(d.join("rows.csv")).unwrap().ino();
    let o = run_to_end(&d);
    assert!(String::from_utf8_lossy(&o.stderr).contains("3 variants already done"), "{}", text(&o));
    assert_ne!(std::fs::metadata(d.join("rows.csv")).unwrap().ino(), inode, "rows.csv was rewritten in place");
    same_as_reference(&d);
}

fn wait_for(what: &str, limit: Duration, mut ok: impl FnMut() -> bool) {
    let start = Instant::now();
    while !ok() {
        assert!(start.elapsed() < limit, "waited {limit:?} for {what}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn rows_written(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("rows.csv")).map_or(0, |t| t.matches('\n').count().saturating_sub(1))
}

struct KillOnDrop(Child);
impl Drop for KillOnDrop {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Two sweeps on one --out used to interleave their rows; the second now exits with
/// code 6 and names the first one's pid.
#[test]
fn a_second_sweep_on_the_same_folder_exits_naming_the_holder() {
    let d = tmp("locked");
    let mut first = KillOnDrop(sweep_cmd(&d, "1").stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap());
    let pid = first.0.id();
    wait_for("the first sweep's lock", Duration::from_secs(60), || {
        std::fs::read_to_string(d.join("sweep.lock")).is_ok_and(|t| t.trim() == format!("pid {pid}"))
    });
    let o = sweep_cmd(&d, "1").output().unwrap();
    assert_eq!(o.status.code(), Some(6), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains(&format!("pid {pid}")) && err.contains("in use by another run"), "{err}");
    // The first one is not disturbed: it finishes with every row once.
    let status = first.0.wait().unwrap();
    assert_eq!(status.code(), Some(0));
    same_as_reference(&d);
    // Merging into a folder while a shard still writes there is refused as well.
    let shard = tmp("locked-shard");
    let mut running = KillOnDrop(
        sweep_cmd(&shard, "1").args(["--shard", "0/2"]).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap(),
    );
    let pid = running.0.id();
    wait_for("the shard's lock", Duration::from_secs(60), || {
        std::fs::read_to_string(shard.join("sweep.lock")).is_ok_and(|t| t.trim() == format!("pid {pid}"))
    });
    let o = biped(&["sweep", "merge", shard.to_str().unwrap(), "--out", tmp("locked-merged").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(6), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains(&format!("pid {pid}")), "{}", text(&o));
    let _ = running.0.kill();
}

/// A tiny deterministic generator (xorshift64*) for the kill moments: the test is
/// the same every run, and its seed can be changed to try others.
fn xorshift(state: &mut u64) -> u64 {
    *state ^= *state >> 12;
    *state ^= *state << 25;
    *state ^= *state >> 27;
    state.wrapping_mul(0x2545_F491_4F6C_DD1D)
}

/// SIGKILL at random moments (while it starts, creates its files, writes rows), then
/// resumed: the files are those of an uninterrupted run, byte for byte. Bounded: four
/// kills, each at a random moment within the wall time of one whole run (at most
/// 20 s), then one run to the end.
#[cfg(unix)]
#[test]
fn sigkill_at_random_moments_then_resume_gives_the_same_files() {
    let d = tmp("sigkill");
    let seed: u64 = std::env::var("BIPED_KILL_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0x5EED_2007);
    let mut state = seed;
    let mut progress = Vec::new();
    for _ in 0..4 {
        let span_ms = reference_run().1.as_millis().clamp(500, 20_000) as u64;
        let delay = Duration::from_millis(xorshift(&mut state) % span_ms);
        let mut child = sweep_cmd(&d, "2").stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
        std::thread::sleep(delay);
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        progress.push((delay.as_millis(), rows_written(&d)));
    }
    run_to_end(&d);
    same_as_reference(&d);
    // Which moments were hit is part of the evidence (printed with --nocapture).
    println!("seed {seed:#x}: (kill after ms, rows on disk) = {progress:?}");
}

/// Ctrl-C (SIGINT) stops the sweep between rows: exit 130, a message that says how to
/// resume, only whole rows on disk; the resumed run completes the same files.
#[cfg(unix)]
#[test]
fn ctrl_c_stops_between_rows_and_says_how_to_resume() {
    let d = tmp("sigint");
    let mut child = KillOnDrop(sweep_cmd(&d, "1").stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap());
    wait_for("the first row", Duration::from_secs(120), || rows_written(&d) >= 1);
    let kill = Command::new("kill").args(["-INT", &child.0.id().to_string()]).status().unwrap();
    assert!(kill.success());
    let status = child.0.wait().unwrap();
    let mut err = String::new();
    child.0.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted") && err.contains("run the same command again"), "{err}");
    let rows = std::fs::read_to_string(d.join("rows.csv")).unwrap();
    assert!(rows.ends_with('\n'), "a torn row after Ctrl-C: {rows:?}");
    let n = rows_written(&d);
    assert!((1..VARIANTS).contains(&n), "{n} rows after Ctrl-C");
    let o = run_to_end(&d);
    assert!(String::from_utf8_lossy(&o.stderr).contains(&format!("{n} variants already done")), "{}", text(&o));
    same_as_reference(&d);
}

// ---------------------------------------------------------------- numerical abuse

/// Every number of a report, wherever it sits, with its path.
fn numbers(v: &serde_json::Value, path: &str, out: &mut Vec<(String, serde_json::Value)>) {
    match v {
        serde_json::Value::Object(m) => m.iter().for_each(|(k, x)| numbers(x, &format!("{path}.{k}"), out)),
        serde_json::Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| numbers(x, &format!("{path}[{i}]"), out)),
        other => out.push((path.to_string(), other.clone())),
    }
}

/// Absurd but well-formed parameters either run and report honestly (a finite
/// report: serde_json writes NaN as null, so the measured quantities must be
/// numbers) or are refused with a reason naming the field (exit 2). Never a panic
/// (101) and never a NaN. Each case says what it must give: `sim-dt-200` is out of
/// the step's range (0, 10] ms, refused; every other case runs on the default
/// DX-117 servo, where the thesis walk falls in its first step, before any of
/// them can matter (docs/reliability.md's record: "every case that runs
/// falls"), so each must run to a fall, exit 0 (gait and physics flags carry no
/// `[expect]`), with no numerical failure. (It accepted any of 0, 2, 4, 5: issue 23.)
#[test]
fn absurd_parameters_run_and_report_honestly_or_are_refused() {
    let d = tmp("abuse");
    std::fs::create_dir_all(&d).unwrap();
    let push = d.join("push-100.toml");
    std::fs::write(
        &push,
        "name = \"push-100\"\n[[disturbance]]\nkind = \"impulse\"\nt_s = 1.0\nimpulse_n_s = [0.0, 100.0, 0.0]\n",
    )
    .unwrap();
    // (name, arguments, the exit code it must give)
    let cases: &[(&str, &[&str], i32)] = &[
        ("step-height-0", &["--step-height-mm", "0"], 0),
        ("step-length-1e308", &["--step-length-mm", "1e308"], 0),
        ("plan-dt-0.1", &["--dt-ms", "0.1"], 0),
        ("plan-dt-200", &["--dt-ms", "200"], 0),
        ("sim-dt-0.1", &["--sim-dt-ms", "0.1"], 0),
        ("sim-dt-200", &["--sim-dt-ms", "200"], 2),
        ("friction-0", &["--friction", "0"], 0),
        ("friction-10", &["--friction", "10"], 0),
        ("torso-10x", &["--torso-mass-scale", "10"], 0),
        ("push-100", &[push.to_str().unwrap()], 0),
        // One bound for the flag, the scenario key and the criteria: (0, 90] deg.
        ("fall-tilt-90", &["--fall-tilt-deg", "90"], 0),
        ("fall-tilt-95", &["--fall-tilt-deg", "95"], 2),
    ];
    std::thread::scope(|s| {
        for (name, extra, want) in cases {
            let d = &d;
            s.spawn(move || {
                let out = d.join(name);
                let mut args = vec!["simulate", "--json", "--out", out.to_str().unwrap()];
                args.extend(extra.iter());
                let o = biped(&args);
                assert_eq!(
                    o.status.code(),
                    Some(*want),
                    "{name}: exit {:?}, must be {want}\n{}",
                    o.status.code(),
                    text(&o)
                );
                match o.status.code() {
                    Some(2) => {
                        let err = String::from_utf8_lossy(&o.stderr);
                        assert!(err.contains("expected"), "{name}: refused without a reason: {err}");
                    }
                    Some(0 | 4 | 5) => {
                        let r: serde_json::Value =
                            serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{name}: {e}\n{}", text(&o)));
                        for key in
                            ["distance_mm", "max_tilt_deg", "lateral_drift_mm", "predicted_min_margin_mm", "sim_time_s"]
                        {
                            assert!(r[key].as_f64().is_some_and(f64::is_finite), "{name}: {key} = {}", r[key]);
                        }
                        let mut all = Vec::new();
                        numbers(&r, "", &mut all);
                        for (p, v) in all {
                            if let Some(x) = v.as_f64() {
                                assert!(x.is_finite(), "{name}: {p} = {x}");
                            }
                        }
                        assert_eq!(r["numerical_failure"].as_bool(), Some(o.status.code() == Some(5)), "{name}");
                        assert_eq!(r["fell"].as_bool(), Some(true), "{name}: the DX-117 thesis walk must fall");
                    }
                    other => panic!("{name}: exit {other:?}\n{}", text(&o)),
                }
            });
        }
    });
}

/// A walk of 4 x 10^6 s (well-formed: `dt_ms` may be as long as a step) would be
/// simulated for ever; it is refused before the run, naming the values.
#[test]
fn an_endless_walk_is_refused_not_run() {
    let out = tmp("endless");
    let mut child = exe()
        .args(["simulate", "--step-duration-s", "1000000", "--dt-ms", "1000000000", "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("simulate started a walk of 4e6 s instead of refusing it");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert_eq!(status.code(), Some(2), "{err}");
    assert!(err.contains("4000000 s") && err.contains("at most 3600 s"), "{err}");
    // A sweep variant too, before any work (nothing is written).
    let sweep_out = tmp("endless-sweep");
    let o =
        biped(&["sweep", "--grid", "step_duration_s=1,1000000", "--no-plots", "--out", sweep_out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("variant 1 (step_duration_s=1000000)"), "{}", text(&o));
    assert!(!sweep_out.join("rows.csv").exists());
}
