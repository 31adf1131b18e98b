//! `biped tune` as a user runs it: a short study hands out a scenario that
//! replays; the same seed gives the same study for any `--jobs`, and a study
//! extended by a second run is the study run at once; bad input names the
//! file and key; a folder of another study is refused. The search itself is
//! checked on a synthetic objective with a known optimum (src/tune/mod.rs).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn biped(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biped"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("run biped")
}

fn text(o: &Output) -> String {
    format!("stdout:\n{}\nstderr:\n{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn root() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_tune");
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn dir(name: &str) -> PathBuf {
    let d = root().join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn write(name: &str, body: &str) -> PathBuf {
    let p = root().join(name);
    std::fs::write(&p, body).unwrap();
    p
}

/// One short step (2 s), short settle and hold, two frictions to draw from.
const SHORT: &str = "name = \"tune-test\"\n[gait]\nsteps = 1\nstep_duration_s = 2.0\n[physics]\nsettle_s = 0.3\nhold_s = 0.2\n\
    [uncertainty]\nfriction = { min = 0.6, max = 1.0 }\n";

const SPACE: &str = "[params.step_duration_s]\nkind = \"continuous\"\nmin = 1.5\nmax = 2.5\n\
    [params.interp]\nkind = \"categorical\"\nvalues = [\"cubic\", \"bspline\"]\n";

fn study(out: &Path, trials: &str, jobs: &str) -> Output {
    let s = write("short.toml", SHORT);
    let space = write("space.toml", SPACE);
    biped(&[
        "tune",
        s.to_str().unwrap(),
        "--space",
        space.to_str().unwrap(),
        "--trials",
        trials,
        "--samples",
        "2",
        "--recheck-samples",
        "1",
        "--seed",
        "5",
        "--jobs",
        jobs,
        "--out",
        out.to_str().unwrap(),
    ])
}

#[test]
fn a_study_hands_out_a_replayable_winner_and_is_the_same_for_any_jobs_and_resumed() {
    let a = dir("a");
    let o = study(&a, "3", "2");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    for f in [
        "trials.jsonl",
        "trials.csv",
        "study.json",
        "best.toml",
        "best-servo.csv",
        "best-control-table.csv",
        "history.png",
        "importance.png",
    ] {
        assert!(a.join(f).is_file(), "{f} missing: {}", text(&o));
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("study.json")).unwrap()).unwrap();
    assert_eq!(json["trials"], 3);
    let winner = &json["winner"];
    assert!(winner["point"]["step_duration_s"].as_f64().is_some_and(|d| (1.5..=2.5).contains(&d)), "{json}");
    // The winner is one of the re-checked trials, and they are the study's best by its objective.
    let rechecked: Vec<u64> =
        json["recheck"]["trials"].as_array().unwrap().iter().map(|t| t["trial"].as_u64().unwrap()).collect();
    assert!(rechecked.contains(&winner["trial"].as_u64().unwrap()));
    // The control table has the twelve servos, IDs 1-12.
    let table = std::fs::read_to_string(a.join("best-control-table.csv")).unwrap();
    assert_eq!(table.lines().count(), 13, "{table}");
    // best.toml is a plain scenario: it replays. Exit 0 or 4 both mean it
    // parsed and ran (4: one of its [expect] failed); which one is the two-trial
    // study's walk, not what this test is about; 2 (refused) or 5 would fail.
    let o = biped(&["simulate", a.join("best.toml").to_str().unwrap(), "--out", dir("replay").to_str().unwrap()]);
    assert!(o.status.code() == Some(0) || o.status.code() == Some(4), "{}", text(&o));

    // Two trials with one thread, then the same command with --trials 3: the study run at once with two.
    let b = dir("b");
    let o = study(&b, "2", "1");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let o = study(&b, "3", "1");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let read = |d: &Path| std::fs::read_to_string(d.join("trials.jsonl")).unwrap();
    assert_eq!(read(&a), read(&b), "the same study for any --jobs, resumed or not");
    assert_eq!(read(&a).lines().count(), 3);

    // Another seed into the same folder: refused, exit 2, nothing appended.
    let s = write("short.toml", SHORT);
    let space = write("space.toml", SPACE);
    let o = biped(&[
        "tune",
        s.to_str().unwrap(),
        "--space",
        space.to_str().unwrap(),
        "--trials",
        "3",
        "--samples",
        "2",
        "--seed",
        "6",
        "--out",
        b.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("another study"), "{}", text(&o));
    assert_eq!(read(&b).lines().count(), 3);
}

#[test]
fn bad_input_names_the_file_and_the_key() {
    let s = write("short-bad.toml", SHORT);
    for (space, needle) in [
        ("[params.step_lenght_mm]\nkind = \"continuous\"\nmin = 20\nmax = 30\n", "params.step_lenght_mm: unknown key"),
        // A bound the scenario refuses (friction above 2 is not a coefficient this testbed takes).
        ("[params.friction]\nkind = \"continuous\"\nmin = 0.5\nmax = 50\n", "friction"),
    ] {
        let p = write("bad-space.toml", space);
        let o = biped(&[
            "tune",
            s.to_str().unwrap(),
            "--space",
            p.to_str().unwrap(),
            "--trials",
            "2",
            "--out",
            dir("bad").to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{space}: {}", text(&o));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("bad-space.toml") && err.contains(needle), "{space}: {err}");
    }
    // No [uncertainty] to draw the robots from.
    let plain = write("plain.toml", "[gait]\nsteps = 1\n");
    let p = write("ok-space.toml", SPACE);
    let o = biped(&[
        "tune",
        plain.to_str().unwrap(),
        "--space",
        p.to_str().unwrap(),
        "--trials",
        "2",
        "--out",
        dir("bad2").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no [uncertainty]"), "{}", text(&o));
}

#[test]
fn a_killed_study_resumes_with_nothing_lost() {
    // Uninterrupted: the reference.
    let whole = dir("whole");
    let o = study(&whole, "3", "1");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    // Killed as soon as its first trial is on disk (SIGKILL: no handler runs), then the same command.
    let killed = dir("killed");
    let s = write("short.toml", SHORT);
    let space = write("space.toml", SPACE);
    let mut child = Command::new(env!("CARGO_BIN_EXE_biped"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["tune", s.to_str().unwrap(), "--space", space.to_str().unwrap(), "--trials", "3", "--samples", "2"])
        .args(["--recheck-samples", "1", "--seed", "5", "--jobs", "1", "--out", killed.to_str().unwrap()])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let jsonl = killed.join("trials.jsonl");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(300);
    while std::fs::read_to_string(&jsonl).map_or(0, |t| t.lines().count()) < 1 {
        assert!(std::time::Instant::now() < deadline, "no trial within 300 s");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let o = study(&killed, "3", "1");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let read = |d: &Path| std::fs::read_to_string(d.join("trials.jsonl")).unwrap();
    assert_eq!(read(&whole), read(&killed), "the killed and resumed study is the uninterrupted one");
}

#[test]
fn an_unknown_robot_is_bad_input_before_any_trial() {
    let s = write("short-robot.toml", SHORT);
    let p = write("robot-space.toml", SPACE);
    let out = dir("robot_bad");
    let o = biped(&[
        "tune",
        s.to_str().unwrap(),
        "--space",
        p.to_str().unwrap(),
        "--trials",
        "2",
        "--robot",
        "nosuch",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nosuch"), "{}", text(&o));
    assert!(!out.join("trials.jsonl").exists(), "a trial ran");
}
