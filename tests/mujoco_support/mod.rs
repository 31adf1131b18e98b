//! What the MuJoCo tests share: whether MuJoCo is there, and the controlled
//! experiments of `tools/mujoco/checks.py`.
//!
//! Without the Python package `mujoco` (4.1.0) a MuJoCo test fails with the
//! install line, unless `BIPED_SKIP_MUJOCO=1` is set (locally only: CI installs
//! MuJoCo in `.ci/run` and never sets it, so there it cannot pass silently).

#![allow(dead_code)] // reason: each test target uses part of this module

use std::process::Command;

/// `true` when MuJoCo is there; `false` (the test returns early, saying so)
/// only with `BIPED_SKIP_MUJOCO=1`; otherwise the test fails with the install hint.
pub fn mujoco_available() -> bool {
    match biped::crosscheck::check_mujoco(&biped::crosscheck::python()) {
        Ok(_) => true,
        Err(e) if std::env::var("BIPED_SKIP_MUJOCO").as_deref() == Ok("1") => {
            eprintln!("SKIPPED (BIPED_SKIP_MUJOCO=1): {e}");
            false
        }
        Err(e) => panic!(
            "{e}\nThe MuJoCo tests need it (CI installs it: bash .ci/install-mujoco.sh); \
             set BIPED_SKIP_MUJOCO=1 to skip them locally."
        ),
    }
}

/// Runs `tools/mujoco/checks.py ARGS` and parses its JSON line.
pub fn checks(args: &[&str]) -> serde_json::Value {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tools/mujoco/checks.py");
    let out = Command::new(biped::crosscheck::python()).arg(script).args(args).output().expect("run python");
    assert!(out.status.success(), "checks.py {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("checks.py prints JSON")
}
