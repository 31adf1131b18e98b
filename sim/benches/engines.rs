//! The same walk through the one loop in rapier and in MuJoCo, on one core:
//! `cargo bench -p biped-sim --features mujoco --bench engines`.
//!
//! One iteration = one run of the stepping loop (`step_rapier` /
//! `step_mujoco`: servo law, pushes, measurements into the trace), the plan
//! made once outside the timing. Criterion's throughput is physics steps per
//! second; the walks may end at a fall at different times in the two engines,
//! so compare steps per second, not the time per run. Besides criterion's
//! figures, each MuJoCo run prints the share of its loop spent inside
//! `mj_step` (the loop's overhead over bare `mj_step`, measured in the run).
#![allow(missing_docs)] // reason: a bench binary, documented by the comment above

use std::hint::black_box;
use std::time::Duration;

use biped_gait::{GaitParams, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::engine::mujoco::MujocoSettings;
use biped_sim::step::{step_mujoco, step_rapier};
use biped_sim::{ControlTable, Dx117, ServoModel, SimConfig};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn engines(c: &mut Criterion) {
    let robot = Robot::thesis();
    let thesis = plan(&robot, &PlanConfig::thesis()).expect("the thesis plan is valid");
    let slow =
        PlanConfig { params: GaitParams { step_duration_s: 3.0, ..GaitParams::thesis() }, ..PlanConfig::thesis() };
    let slow = plan(&robot, &slow).expect("the slow plan is valid");
    let stiff =
        Dx117 { control: ControlTable { cw_slope: 2, ccw_slope: 2, ..ControlTable::FACTORY }, ..Dx117::default() };
    let dx117 = SimConfig {
        physical: biped_sim::PhysicalSetup {
            servo: ServoModel::Dx117 { servos: Box::new([stiff; 12]), command_period_s: None, latency_s: 0.0 },
            ..SimConfig::default().physical
        },
        ..SimConfig::default()
    };
    let mj = MujocoSettings::default();
    for (group_name, p, cfg) in
        [("engines_ideal_thesis_walk", &thesis, SimConfig::ideal()), ("engines_dx117_stiff_slow", &slow, dx117)]
    {
        let mut group = c.benchmark_group(group_name);
        group.sample_size(10).measurement_time(Duration::from_secs(15)).warm_up_time(Duration::from_secs(2));
        let r = step_rapier(&robot, p, &cfg, None).expect("valid");
        group.throughput(Throughput::Elements(r.steps.len() as u64 - 1));
        group.bench_function("rapier", |b| b.iter(|| black_box(step_rapier(&robot, p, black_box(&cfg), None))));
        let (m, stats) = step_mujoco(&robot, p, &cfg, None, &mj).expect("valid");
        group.throughput(Throughput::Elements(m.steps.len() as u64 - 1));
        group.bench_function("mujoco", |b| b.iter(|| black_box(step_mujoco(&robot, p, black_box(&cfg), None, &mj))));
        group.finish();
        println!(
            "{group_name}: rapier {} steps in {:.3} s ({:.0} steps/s); MuJoCo {} steps in {:.3} s ({:.0} steps/s), \
             {:.3} s of it in mj_step ({:.0} steps/s bare): the loop costs {:.0} % over bare mj_step",
            r.steps.len() - 1,
            r.meta.wall_time_s,
            (r.steps.len() - 1) as f64 / r.meta.wall_time_s,
            m.steps.len() - 1,
            m.meta.wall_time_s,
            (m.steps.len() - 1) as f64 / m.meta.wall_time_s,
            stats.mj_step_wall_s,
            stats.steps as f64 / stats.mj_step_wall_s,
            100.0 * (m.meta.wall_time_s / stats.mj_step_wall_s - 1.0),
        );
    }
}

criterion_group!(benches, engines);
criterion_main!(benches);
