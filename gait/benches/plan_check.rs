//! The full trajectory check (6.3.3: IK of both feet, joint ranges, velocities,
//! COM, support polygon, stability per sample), against the thesis's PDA figure
//! (2471 ms for two steps / 100 samples).
//!
//! `cargo bench -p biped-gait --bench plan_check`
//!
//! Since the planned ZMP ([`biped_gait::zmp`]) is part of every sample, these
//! figures include it: joint accelerations and the multi-body ZMP per sample.
//! There is no switch to leave it out; its cost (README, "Speed") is measured
//! against the same commit built with the ZMP stubbed out (`plan` stores
//! `zmp: None`, the cubic sampling skips the second derivatives:
//! `no-zmp-baseline.patch` beside this file, for `git apply` in a worktree of
//! the same commit), the two bench binaries run alternately on the same machine:
//!
//! `cargo bench -p biped-gait --bench plan_check -- --warm-up-time 2 --measurement-time 5`
#![allow(missing_docs, reason = "criterion's macros generate undocumented items")]

use biped_gait::{PlanConfig, plan};
use biped_model::Robot;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let robot = Robot::thesis();
    let thesis = PlanConfig::thesis();
    assert_eq!(plan(&robot, &thesis).unwrap().samples.len(), 401);
    // The thesis's timing case: two steps, 100 samples (4 s at 40 ms gives 101 samples,
    // the closest uniform grid that includes both ends).
    let mut two_steps = PlanConfig::thesis();
    two_steps.params.steps = 2;
    two_steps.dt_s = 0.040;
    let n = plan(&robot, &two_steps).unwrap().samples.len();
    assert_eq!(n, 101);

    c.bench_function("plan_check/thesis_4_steps_401_samples", |b| {
        b.iter(|| black_box(plan(&robot, black_box(&thesis)).unwrap()))
    });
    c.bench_function("plan_check/2_steps_101_samples", |b| {
        b.iter(|| black_box(plan(&robot, black_box(&two_steps)).unwrap()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
