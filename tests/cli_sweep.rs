//! `biped sweep` as a user runs it: determinism over threads and shards, merge,
//! resume, the confusion matrix, and bad grids rejected before any work.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn biped(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_biped"));
    c.args(args);
    // A shard must come from the arguments or from these variables only when a test says so.
    for k in ["SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN", "JOB_COMPLETION_INDEX"] {
        c.env_remove(k);
    }
    c.envs(env.iter().copied());
    c.output().expect("run biped")
}

fn ok(out: &Output) {
    assert_eq!(
        out.status.code(),
        Some(0),
        "stdout:\n{}\nstderr:\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_sweep").join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A short base walk (two steps of 1 s) so that a grid of six costs seconds.
fn base() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_sweep");
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("base.toml");
    std::fs::write(
        &p,
        "name = \"sweep-test-base\"\n[gait]\nsteps = 2\nstep_duration_s = 1.0\n[physics]\nsettle_s = 0.3\nhold_s = 0.2\n",
    )
    .unwrap();
    p
}

/// 2 x 3 = 6 variants: a step length the static check accepts and one it rejects
/// (l = 100 mm, see scenarios/long-stride.toml), three friction values.
const GRID: [&str; 4] = ["--grid", "step_length_mm=30,100", "--grid", "friction=0.05:0.85:0.4"];

fn sweep(out: &Path, extra: &[&str], env: &[(&str, &str)]) -> Output {
    let b = base();
    let mut args = vec!["sweep", "--scenario", b.to_str().unwrap(), "--out", out.to_str().unwrap(), "--no-plots"];
    args.extend(GRID);
    args.extend(extra);
    biped(&args, env)
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn rows_do_not_depend_on_threads_shards_or_resuming() {
    let (one, two) = (dir("jobs1"), dir("jobs2"));
    ok(&sweep(&one, &["--jobs", "1"], &[]));
    ok(&sweep(&two, &["--jobs", "2"], &[]));
    let csv1 = read(&one.join("sweep.csv"));
    assert_eq!(csv1.lines().count(), 1 + 6, "header + 6 variants:\n{csv1}");
    assert_eq!(csv1, read(&two.join("sweep.csv")), "--jobs 1 and --jobs 2 differ");
    assert_eq!(read(&one.join("sweep.json")), read(&two.join("sweep.json")));

    // Two shards, one from --shard, one from a Slurm array's environment, merged.
    let (s0, s1, merged) = (dir("shard0"), dir("shard1"), dir("merged"));
    let out0 = sweep(&s0, &["--shard", "0/2"], &[]);
    ok(&out0);
    assert!(!s0.join("sweep.csv").exists(), "a shard writes rows.csv only");
    assert!(String::from_utf8_lossy(&out0.stdout).contains("biped sweep merge"), "a shard says how to merge");
    ok(&sweep(&s1, &[], &[("SLURM_ARRAY_TASK_ID", "1"), ("SLURM_ARRAY_TASK_COUNT", "2")]));
    assert_eq!(read(&s1.join("rows.csv")).lines().count(), 1 + 3, "shard 1/2 of 6 owns 3 variants");
    ok(&biped(
        &[
            "sweep",
            "merge",
            s0.to_str().unwrap(),
            s1.to_str().unwrap(),
            "--out",
            merged.to_str().unwrap(),
            "--no-plots",
        ],
        &[],
    ));
    assert_eq!(csv1, read(&merged.join("sweep.csv")), "merged shards differ from a single run");
    assert_eq!(read(&one.join("sweep.json")), read(&merged.join("sweep.json")));

    // Interrupted: only the header and two rows survive (the second cut mid-line).
    let rows = read(&one.join("rows.csv"));
    let lines: Vec<&str> = rows.lines().collect();
    std::fs::write(one.join("rows.csv"), format!("{}\n{}\n{}", lines[0], lines[1], &lines[2][..10])).unwrap();
    std::fs::remove_file(one.join("sweep.csv")).unwrap();
    let again = sweep(&one, &["--jobs", "2"], &[]);
    ok(&again);
    assert!(
        String::from_utf8_lossy(&again.stderr).contains("1 already done"),
        "resume should skip the one complete row:\n{}",
        String::from_utf8_lossy(&again.stderr)
    );
    assert_eq!(csv1, read(&one.join("sweep.csv")), "a resumed sweep differs");
}

#[test]
fn confusion_matrix_counts_the_rows_and_the_long_stride_is_predicted_unstable() {
    let out = dir("matrix");
    ok(&sweep(&out, &[], &[]));
    let mut rdr = csv::Reader::from_path(out.join("sweep.csv")).unwrap();
    let header = rdr.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    let rows: Vec<csv::StringRecord> = rdr.records().map(Result::unwrap).collect();
    let count = |class: &str| rows.iter().filter(|r| &r[col("class")] == class).count() as u64;
    let j: Value = serde_json::from_str(&read(&out.join("sweep.json"))).unwrap();
    let m = &j["confusion_matrix"];
    assert_eq!(m["predicted_stable"]["upright"], count("predicted_stable_upright"));
    assert_eq!(m["predicted_stable"]["fell"], count("predicted_stable_fell"));
    assert_eq!(m["predicted_unstable"]["upright"], count("predicted_unstable_upright"));
    assert_eq!(m["predicted_unstable"]["fell"], count("predicted_unstable_fell"));
    assert_eq!(m["infeasible_plan"], count("infeasible_plan"));
    assert_eq!(m["numerical_failure"], count("numerical_failure"));
    let total: u64 = ["predicted_stable", "predicted_unstable"]
        .iter()
        .flat_map(|p| ["upright", "fell"].map(|o| m[p][o].as_u64().unwrap()))
        .sum::<u64>()
        + m["infeasible_plan"].as_u64().unwrap()
        + m["numerical_failure"].as_u64().unwrap();
    assert_eq!(total, rows.len() as u64);
    // The plan's verdict does not depend on friction: l = 30 mm is stable, l = 100 mm not.
    for r in &rows {
        let l: f64 = r[col("step_length_mm")].parse().unwrap();
        let stable = &r[col("predicted_statically_stable")] == "1";
        assert_eq!(stable, l < 50.0, "step length {l} mm: predicted stable {stable}");
    }
    // Every variant was simulated (no IK trouble in this grid): the physics columns are filled.
    assert!(rows.iter().all(|r| !r[col("fell")].is_empty() && !r[col("distance_mm")].is_empty()));
}

#[test]
fn maps_are_drawn_for_the_chosen_axes() {
    let out = dir("maps");
    let b = base();
    let mut args = vec!["sweep", "--scenario", b.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend(GRID);
    args.extend(["--map", "friction,step_length_mm"]);
    ok(&biped(&args, &[]));
    for f in ["map_friction_step_length_mm.png", "margin_vs_outcome.png"] {
        let bytes = std::fs::read(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_eq!(&bytes[1..4], b"PNG", "{f} is not a PNG");
    }
}

#[test]
fn bad_grids_are_clear_errors_before_any_work() {
    let cases: [(&str, &str); 9] = [
        ("step_length_mm=0:1e20:1", "at most 1000000"),
        ("step_length_mm=0:1e300:1e-300", "at most 1000000"),
        ("colour_mm=1,2", "unknown key `colour_mm`"),
        ("step_length_mm=50:20:10", "empty range"),
        ("step_length_mm=20:50:0", "STEP must be > 0"),
        ("step_length_mm=20:abc:10", "abc"),
        ("step_length_mm=ten,20", "ten"),
        ("step_length_mm", "expected KEY=START:STOP:STEP"),
        ("friction=0.5,-1", "physics.friction"),
    ];
    for (i, (grid, want)) in cases.iter().enumerate() {
        let out = dir(&format!("bad{i}"));
        let o = biped(&["sweep", "--grid", grid, "--out", out.to_str().unwrap()], &[]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "--grid {grid}: exit {:?}, stderr {err}", o.status.code());
        assert!(err.contains(want), "--grid {grid}: expected `{want}` in: {err}");
        assert!(!out.exists(), "--grid {grid}: the output folder was created before the error");
    }
    // The same for a bad shard, a bad map axis and a sweep folder of another grid.
    let out = dir("badshard");
    let o = biped(&["sweep", "--grid", "friction=0.5", "--shard", "2/2", "--out", out.to_str().unwrap()], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("0 <= K < N"));
    let o = biped(&["sweep", "--grid", "friction=0.5", "--map", "friction,steps", "--out", out.to_str().unwrap()], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("`steps` is not an axis"));
    assert!(!out.exists());
}

#[test]
fn merging_incomplete_or_foreign_shards_is_an_error() {
    let (a, b) = (dir("foreign_a"), dir("foreign_b"));
    ok(&sweep(&a, &["--shard", "0/2"], &[]));
    let o = biped(&["sweep", "merge", a.to_str().unwrap(), "--out", dir("foreign_m").to_str().unwrap()], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("3 of 6 variants are missing"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let base = base();
    let args = ["sweep", "--scenario", base.to_str().unwrap(), "--grid", "friction=0.8", "--out", b.to_str().unwrap()];
    ok(&biped(&args, &[]));
    let o = biped(
        &["sweep", "merge", a.to_str().unwrap(), b.to_str().unwrap(), "--out", dir("foreign_m2").to_str().unwrap()],
        &[],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("different sweep"), "{}", String::from_utf8_lossy(&o.stderr));
    // A row that is not of this sweep (edited by hand, or from another grid) is named.
    let rows = read(&a.join("rows.csv"));
    let tampered = dir("tampered");
    std::fs::create_dir_all(&tampered).unwrap();
    std::fs::copy(a.join("sweep-spec.json"), tampered.join("sweep-spec.json")).unwrap();
    // The first data row's fields: variant, step_length_mm, friction, ..., class, error.
    let edit = |field_from_end: Option<usize>, field: usize, value: &str| -> String {
        let mut lines: Vec<String> = rows.lines().map(String::from).collect();
        let mut f: Vec<String> = lines[1].split(',').map(String::from).collect();
        let k = field_from_end.map_or(field, |e| f.len() - 1 - e);
        f[k] = value.to_string();
        lines[1] = f.join(",");
        lines.join("\n") + "\n"
    };
    for (text, want) in [
        (edit(Some(1), 0, "no_such_class"), "unknown class `no_such_class`"),
        (edit(None, 0, "99"), "variant 99, but the grid has 6"),
        (edit(None, 1, "31"), "step_length_mm = `31`"),
    ] {
        std::fs::write(tampered.join("rows.csv"), text).unwrap();
        let o =
            biped(&["sweep", "merge", tampered.to_str().unwrap(), "--out", dir("tampered_m").to_str().unwrap()], &[]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(want) && err.contains("rows.csv"), "expected `{want}` naming rows.csv in: {err}");
    }
    // Running another grid into a folder that holds a sweep is refused too.
    let o = sweep(&b, &[], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("holds a different sweep"));
}

#[test]
fn robot_sweeps_the_base_on_that_robot_and_is_another_sweep() {
    // `--robot darwin-op` on the thesis-robot base: the spec records the robot
    // (so a resume or merge knows it), the rows are Darwin's (its own stance and
    // soles give another static margin), and the thesis folder is not resumed with it.
    let (thesis, darwin) = (dir("robot_thesis"), dir("robot_darwin"));
    // Darwin's knees bend forward (scenarios/darwin-op-walk.toml); one short step.
    let b = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_sweep").join("robot-base.toml");
    std::fs::create_dir_all(b.parent().unwrap()).unwrap();
    std::fs::write(
        &b,
        "name = \"sweep-robot-base\"\n[gait]\nsteps = 1\nstep_duration_s = 1.0\nknee = \"forward\"\n\
         [physics]\nsettle_s = 0.3\nhold_s = 0.2\n",
    )
    .unwrap();
    let run = |out: &Path, extra: &[&str]| {
        let mut args =
            vec!["sweep", "--scenario", b.to_str().unwrap(), "--grid", "friction=0.8", "--out", out.to_str().unwrap()];
        args.push("--no-plots");
        args.extend(extra);
        biped(&args, &[])
    };
    ok(&run(&thesis, &[]));
    ok(&run(&darwin, &["--robot", "darwin-op"]));
    let spec: Value = serde_json::from_str(&read(&darwin.join("sweep-spec.json"))).unwrap();
    let base_toml = spec["base_toml"].as_str().unwrap();
    assert!(base_toml.contains("robot = \"darwin-op\""), "{base_toml}");
    let margin = |d: &Path| -> String {
        let rows = read(&d.join("rows.csv"));
        let mut lines = rows.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = header.iter().position(|h| *h == "predicted_min_margin_mm").expect("a margin column");
        lines.next().unwrap().split(',').nth(col).unwrap().to_string()
    };
    assert_ne!(margin(&thesis), margin(&darwin), "the same static margin on both robots");
    // Both plans are ones their robot can follow (class column: not `infeasible`).
    for d in [&thesis, &darwin] {
        assert!(!read(&d.join("rows.csv")).contains("infeasible"), "{}", read(&d.join("rows.csv")));
    }
    let o = run(&thesis, &["--robot", "darwin-op"]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("different sweep"), "{}", String::from_utf8_lossy(&o.stderr));
}
