//! Without the `mujoco` cargo feature the MuJoCo tests (`tests/mujoco_*.rs`,
//! `tests/cli_crosscheck.rs`'s engine runs, `sim/tests/engines.rs`, the
//! cross-check characterisation) are not built: `cargo test --workspace` on a
//! fresh machine needs no MuJoCo. This test puts that in the test list and
//! checks that the build indeed has none; `.ci/run` runs everything with
//! `--features mujoco`.

#![cfg(not(feature = "mujoco"))]

#[test]
fn skipped_the_mujoco_tests_they_need_the_mujoco_feature() {
    eprintln!(
        "SKIPPED: the MuJoCo tests need `cargo test --workspace --features mujoco` with libmujoco 3.17 \
         (docs/crosscheck.md); CI runs them"
    );
    let e = biped::crosscheck::mujoco_available().expect_err("a build without the feature has no MuJoCo");
    assert!(e.to_string().contains("--features mujoco"), "{e}");
}
