//! `--engine drake` in the many-runs commands (feature `drake`, after
//! `.ci/install-drake.sh`): `biped robustness` and `biped sweep` run each
//! robot in Drake's discrete plant through the same loop and monitors.
//!
//! The check is a second engine, not a pinned number: on the ideal-servo
//! thesis walk the three engines agree on the verdict (`fell`) on every
//! ideal-servo scenario shipped (docs/crosscheck.md, "Drake"), so the same
//! perturbed robots must get the same `fell` in Drake as in rapier. Fall times
//! are not compared: Drake's discrete plant is not converged in dt at 0.5 ms
//! (2.74 / 2.71 / 2.16 s at 0.5 / 0.25 / 0.125 ms on the nominal robot).

#![cfg(feature = "drake")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn biped(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biped"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("run biped")
}

fn ok(o: &Output) {
    assert_eq!(
        o.status.code(),
        Some(0),
        "stdout:\n{}\nstderr:\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("drake_many_runs").join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Friction and torso mass only: the keys the ideal servo's robot takes.
fn uncertainty() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("drake_many_runs");
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("ideal-uncertainty.toml");
    std::fs::write(
        &p,
        "[uncertainty]\nfriction = { min = 0.5, max = 1.0 }\ntorso_mass_scale = { min = 0.9, max = 1.1 }\n",
    )
    .unwrap();
    p
}

/// `sample -> (class, fell)` of a robustness folder's rows.csv.
fn verdicts(out: &Path) -> Vec<(String, String, String)> {
    let mut r = csv::Reader::from_path(out.join("rows.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}"));
    let (class, fell) = (col("class"), col("fell"));
    r.records()
        .map(|row| row.unwrap())
        .map(|row| (row[0].to_string(), row[class].to_string(), row[fell].to_string()))
        .collect()
}

#[test]
fn robustness_in_drake_gives_rapiers_verdicts_on_the_same_robots() {
    let u = uncertainty();
    let mut rows = Vec::new();
    for engine in ["rapier", "drake"] {
        let out = dir(&format!("robustness-{engine}"));
        ok(&biped(&[
            "robustness",
            "scenarios/thesis-walk-ideal-servo.toml",
            "--uncertainty",
            u.to_str().unwrap(),
            "--samples",
            "2",
            "--seed",
            "3",
            "--engine",
            engine,
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ]));
        rows.push(verdicts(&out));
    }
    assert_eq!(rows[1].len(), 2);
    for (r, d) in rows[0].iter().zip(&rows[1]) {
        assert_ne!(d.1, "error", "Drake gave no verdict for sample {}", d.0);
        assert_eq!(r, d, "rapier and Drake differ on the same robot");
    }
}

#[test]
fn a_sweep_in_drake_has_drakes_verdict_in_its_row() {
    let out = dir("sweep");
    ok(&biped(&[
        "sweep",
        "--scenario",
        "scenarios/thesis-walk-ideal-servo.toml",
        "--grid",
        "friction=0.8",
        "--engine",
        "drake",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]));
    let mut r = csv::Reader::from_path(out.join("sweep.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let row = r.records().next().unwrap().unwrap();
    let get =
        |name: &str| row[h.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}"))].to_string();
    // Three engines agree that the nominal ideal-servo thesis walk falls (issue 21).
    assert_eq!(get("fell"), "1", "{row:?}");
    let json = std::fs::read_to_string(out.join("sweep.json")).unwrap();
    assert!(json.contains("\"drake\""), "sweep.json names its engine: {json}");
}
