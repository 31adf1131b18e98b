//! The cost of the owner's controller in the loop (issue 24):
//! `cargo bench -p biped --bench controller` (bench profile = release).
//!
//! One step (3 s) of the thesis walk that stands (`scenarios/thesis-walk-stiff-slow.toml`:
//! compliance slope 2; 1 s settle, 0.5 s hold, 0.5 ms step) with the same
//! stabiliser law twice: built in (`[controller] kind = "stabiliser"`) and as
//! the external Python example in lock-step (`tools/controller/stabiliser.py`,
//! one JSON line per 20 ms command period each way: 151 exchanges). The
//! lock-step costs `external / built_in - 1` of the walk's run time (goal: at most 10 %).
#![allow(missing_docs)] // reason: a bench binary, documented by the comment above

use biped::runner::{robot_for, step_physics};
use biped::scenario::{GaitToml, Scenario};
use biped_sim::control::ControllerSpec;
use biped_sim::control::stabiliser::StabiliserGains;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn controller(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let gait = GaitToml { steps: Some(1), ..GaitToml::default() };
    let mut scenario = Scenario::load(&root.join("scenarios/thesis-walk-stiff-slow.toml"), &gait)
        .unwrap_or_else(|e| panic!("the stiff-slow thesis walk scenario: {e}"));
    let robot = robot_for(&scenario).expect("the built-in robot");
    let plan = biped_gait::plan(&robot, &scenario.plan).expect("the plan");
    let built_in = ControllerSpec::Stabiliser(StabiliserGains::default());
    let script = root.join("tools/controller/stabiliser.py");
    let external = ControllerSpec::External { command: format!("python3 {}", script.display()), timeout_s: 10.0 };

    let mut group = c.benchmark_group("controller_in_the_loop");
    group.sample_size(10).measurement_time(Duration::from_secs(30)).warm_up_time(Duration::from_secs(3));
    for (name, spec) in [("built_in", built_in), ("external_python", external)] {
        scenario.physics.controller = spec;
        let physics = scenario.physics.clone();
        group.bench_function(name, |b| {
            b.iter(|| black_box(step_physics(&robot, &plan, black_box(&physics), None).expect("runs")))
        });
    }
    group.finish();
}

criterion_group!(benches, controller);
criterion_main!(benches);
