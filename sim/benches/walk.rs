//! The thesis walk in physics on one core: `cargo bench -p biped-sim --bench walk`.
//!
//! One iteration = one full run of `simulate` at the default settings (the
//! stated sole contact law, dt 0.5 ms), measurements included; the plan is
//! made once, outside the timing. Criterion's throughput is physics steps per
//! second; simulated seconds per wall second is that times the step.
//!
//! `thesis_walk/ideal_*`: the thesis set (t = 2 s per step) with the idealised
//! PD servo, the figure of earlier versions (under the law this walk falls,
//! so a run is short). `servo_cost/*`: what the DX-117 model costs, on a gait
//! every variant walks to the end (t = 3 s per step, compliance slope 2: 1 +
//! 12 + 0.5 s = 27 000 steps): the ideal servo, the DX-117 without backlash,
//! and with its default 0.33 deg (a second hinge per joint: 24 instead of 12
//! joint DOFs). The figures are in docs/benchmarks.md.
#![allow(missing_docs)] // reason: a bench binary, documented by the comment above

use std::hint::black_box;
use std::time::Duration;

use biped_gait::{GaitParams, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::{ControlTable, Dx117, ServoModel, SimConfig, simulate};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn walk(c: &mut Criterion) {
    let robot = Robot::thesis();
    let p = plan(&robot, &PlanConfig::thesis()).expect("the thesis plan is valid");
    let mut group = c.benchmark_group("thesis_walk");
    group.sample_size(10).measurement_time(Duration::from_secs(12)).warm_up_time(Duration::from_secs(2));
    let configs = [
        ("ideal_1substep_4pgs", SimConfig::ideal()),
        (
            "ideal_4substeps_1pgs",
            SimConfig {
                solver: biped_sim::SolverOptions { solver_iterations: 4, pgs_iterations: 1, ..Default::default() },
                ..SimConfig::ideal()
            },
        ),
    ];
    run_group(&mut group, &robot, &p, &configs);
    group.finish();

    let slow =
        PlanConfig { params: GaitParams { step_duration_s: 3.0, ..GaitParams::thesis() }, ..PlanConfig::thesis() };
    let p = plan(&robot, &slow).expect("the slow plan is valid");
    let dx117 = |backlash_deg: f64| {
        let d = Dx117 {
            control: ControlTable { cw_slope: 2, ccw_slope: 2, ..ControlTable::FACTORY },
            backlash_rad: backlash_deg.to_radians(),
            ..Dx117::default()
        };
        SimConfig {
            physical: biped_sim::PhysicalSetup {
                servo: ServoModel::Dx117 { servos: Box::new([d; 12]), command_period_s: None, latency_s: 0.0 },
                ..SimConfig::default().physical
            },
            ..SimConfig::default()
        }
    };
    let configs = [("ideal", SimConfig::ideal()), ("dx117_no_backlash", dx117(0.0)), ("dx117", dx117(0.33))];
    let mut group = c.benchmark_group("servo_cost");
    group.sample_size(10).measurement_time(Duration::from_secs(20)).warm_up_time(Duration::from_secs(2));
    run_group(&mut group, &robot, &p, &configs);
    group.finish();
}

fn run_group(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    robot: &Robot,
    p: &biped_gait::Plan,
    configs: &[(&str, SimConfig)],
) {
    for (name, cfg) in configs {
        let steps = simulate(robot, p, cfg).expect("valid").report.steps;
        group.throughput(Throughput::Elements(steps));
        group.bench_function(*name, |b| b.iter(|| black_box(simulate(robot, p, black_box(cfg)).expect("valid"))));
        let run = simulate(robot, p, cfg).expect("valid");
        println!(
            "{name}: fell {}; {} steps in {:.3} s of stepping: {:.0} steps/s, {:.1} simulated s per wall s, {:.1} us per step",
            run.report.fell,
            run.report.steps,
            run.report.wall_time_s,
            run.report.steps_per_wall_s,
            run.report.realtime_factor,
            1e6 / run.report.steps_per_wall_s
        );
    }
}

criterion_group!(benches, walk);
criterion_main!(benches);
