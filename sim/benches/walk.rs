//! The thesis walk in physics on one core: `cargo bench -p biped-sim --bench walk`.
//!
//! One iteration = one full run of `simulate` (1 s settle + 8 s walk + 0.5 s
//! hold = 9500 physics steps at 1 ms, measurements included); the plan is made
//! once, outside the timing. Criterion's throughput is physics steps per second;
//! simulated seconds per wall second is that divided by 1000.
#![allow(missing_docs)] // reason: a bench binary, documented by the comment above

use std::hint::black_box;
use std::time::Duration;

use biped_gait::{PlanConfig, plan};
use biped_model::Robot;
use biped_sim::{SimConfig, simulate};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn walk(c: &mut Criterion) {
    let robot = Robot::thesis();
    let p = plan(&robot, &PlanConfig::thesis()).expect("the thesis plan is valid");
    let mut group = c.benchmark_group("thesis_walk");
    group.sample_size(10).measurement_time(Duration::from_secs(12)).warm_up_time(Duration::from_secs(2));
    let configs = [
        ("default_1substep_4pgs", SimConfig::default()),
        ("4substeps_1pgs", SimConfig { solver_iterations: 4, pgs_iterations: 1, ..SimConfig::default() }),
    ];
    for (name, cfg) in configs {
        let steps = simulate(&robot, &p, &cfg).expect("valid").report.steps;
        group.throughput(Throughput::Elements(steps));
        group.bench_function(name, |b| b.iter(|| black_box(simulate(&robot, &p, black_box(&cfg)).expect("valid"))));
        let run = simulate(&robot, &p, &cfg).expect("valid");
        println!(
            "{name}: {} steps in {:.3} s of stepping: {:.0} steps/s, {:.1} simulated s per wall s, {:.1} us per 1 ms step",
            run.report.steps,
            run.report.wall_time_s,
            run.report.steps_per_wall_s,
            run.report.realtime_factor,
            1e6 / run.report.steps_per_wall_s
        );
    }
    group.finish();
}

criterion_group!(benches, walk);
criterion_main!(benches);
