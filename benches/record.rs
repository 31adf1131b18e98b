//! The cost of a Rerun recording of the thesis walk:
//! `cargo bench -p biped --bench record` (bench profile = release).
//!
//! One iteration = the thesis walk (`scenarios/thesis-walk.toml`: 1 s settle,
//! 8 s walk, 0.5 s hold at 1 ms) planned and simulated, then recorded with
//! `record_sim` into a file under the target folder. The run and the recording
//! are timed separately; the medians of `BIPED_BENCH_RUNS` iterations (default
//! 5) are printed with the ratio (goal: recording adds less than the walk, a
//! ratio under 2) and the file size per simulated second. A plain timer, not
//! criterion: the root package does not take criterion as a dev-dependency, and
//! one iteration is a second of wall time, so a median of a few is the figure.
#![allow(missing_docs)] // reason: a bench binary, documented by the comment above

use biped::record::record_sim;
use biped::runner::{robot_for, run_scenario};
use biped::scenario::{GaitToml, Scenario};
use std::path::Path;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    // `cargo bench` passes `--bench`; anything else (a filter) is ignored.
    let runs: usize = std::env::var("BIPED_BENCH_RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(5).max(1);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = Scenario::load(&root.join("scenarios/thesis-walk.toml"), &GaitToml::default())
        .unwrap_or_else(|e| panic!("the thesis walk scenario: {e}"));
    let robot = robot_for(&scenario).expect("the built-in robot");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bench_record.rrd");

    let (mut walk_s, mut record_s, mut sizes) = (Vec::new(), Vec::new(), Vec::new());
    let mut sim_time_s = 0.0;
    for i in 0..runs {
        let t = Instant::now();
        let (plan, run) = run_scenario(&scenario).expect("the thesis walk runs");
        walk_s.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let summary = record_sim(&robot, &plan, &run, &scenario, &out).expect("the recording is written");
        record_s.push(t.elapsed().as_secs_f64());
        sizes.push(summary.bytes);
        sim_time_s = run.report.sim_time_s;
        eprintln!(
            "run {}: walk {:.3} s, recording {:.3} s, {} bytes, {} samples",
            i + 1,
            walk_s[i],
            record_s[i],
            summary.bytes,
            summary.samples
        );
    }
    let (walk, record) = (median(walk_s), median(record_s));
    let bytes = sizes[sizes.len() / 2];
    println!("thesis walk, {sim_time_s:.1} s simulated, median of {runs}:");
    println!("  plan + simulate:             {walk:.3} s wall");
    println!("  plan + simulate + record:    {:.3} s wall (recording {record:.3} s)", walk + record);
    println!("  ratio with / without:        {:.2}x (goal < 2x)", (walk + record) / walk);
    println!(
        "  file: {bytes} bytes = {:.0} KiB per simulated second ({})",
        bytes as f64 / 1024.0 / sim_time_s,
        out.display()
    );
}
