//! The cost of a Rerun recording of the thesis walk:
//! `cargo bench -p biped --bench record` (bench profile = release).
//!
//! Two criterion benchmarks on the thesis walk on the idealised servo
//! (`scenarios/thesis-walk-ideal-servo.toml`: 1 s settle, 8 s walk, 0.5 s hold
//! at 1 ms; on the default DX-117 model the thesis walk falls at 0.89 s, and a
//! recording of a whole walk is what this measures): `walk` plans and simulates it;
//! `record_sim` writes the recording of one such run into a file under the target
//! folder. Recording costs `(walk + record_sim) / walk` of a run without it (goal:
//! under 2x); the file size per simulated second is printed after the benchmarks.
#![allow(missing_docs)] // reason: a bench binary, documented by the comment above

use biped::record::record_sim;
use biped::runner::{robot_for, run_scenario};
use biped::scenario::{GaitToml, Scenario};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn record(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = Scenario::load(&root.join("scenarios/thesis-walk-ideal-servo.toml"), &GaitToml::default())
        .unwrap_or_else(|e| panic!("the ideal-servo thesis walk scenario: {e}"));
    let robot = robot_for(&scenario).expect("the built-in robot");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bench_record.rrd");
    let (plan, run) = run_scenario(&scenario).expect("the thesis walk runs");

    let mut group = c.benchmark_group("thesis_walk_recording");
    group.sample_size(10).measurement_time(Duration::from_secs(12)).warm_up_time(Duration::from_secs(2));
    group.bench_function("walk", |b| b.iter(|| black_box(run_scenario(black_box(&scenario)).expect("runs"))));
    group.bench_function("record_sim", |b| {
        b.iter(|| black_box(record_sim(&robot, &plan, &run, &scenario, &out).expect("the recording is written")))
    });
    group.finish();

    let summary = record_sim(&robot, &plan, &run, &scenario, &out).expect("the recording is written");
    let sim_time_s = run.report.sim_time_s;
    println!(
        "recording of {sim_time_s:.1} s simulated: {} bytes = {:.0} KiB per simulated second, {} samples ({})",
        summary.bytes,
        summary.bytes as f64 / 1024.0 / sim_time_s,
        summary.samples,
        out.display()
    );
}

criterion_group!(benches, record);
criterion_main!(benches);
