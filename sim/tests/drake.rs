//! Drake, the third engine (`sim/src/engine/drake.rs`, feature `drake`: needs
//! `.ci/install-drake.sh` and `BIPED_DRAKE_PYTHON`, or its default path).
//! Expectations written before the runs.
//!
//! * The drive law has two implementations (Rust's [`Drive::torque_nm`],
//!   Python's `drive_torque`): they give the same torque on 10^4 random
//!   inputs, to rounding.
//! * Standing, Drake's corners carry the robot by the stated law's normal part
//!   (its own point contact): the mean corner sink is `m g / (8 k)`, as in
//!   rapier and MuJoCo (`ladder_contact.rs`).
//! * The thesis walk on the ideal servo, discrete plant at the loop's dt (the
//!   continuous reference takes over 8 minutes for it: `biped crosscheck
//!   scenarios/thesis-walk-ideal-servo.toml --drake continuous`, in
//!   docs/crosscheck.md): it falls, within 0.25 s (the agreement window) of
//!   rapier's fall on the same law (1.97 s; Drake in issue 21, on its own model
//!   of the robot: 1.89 s).

#![cfg(feature = "drake")]

use biped_gait::{GaitParams, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::engine::drake::{DrakeEngine, DrakePlant, DrakeSettings};
use biped_sim::step::{step_drake, step_rapier};
use biped_sim::{Drive, GRAVITY_M_PER_S2, Protocol, SimConfig, SoleContactLaw};

#[test]
fn the_python_drive_law_is_the_rust_one_on_ten_thousand_inputs() {
    let robot = Robot::thesis();
    let cfg = PlanConfig { params: GaitParams { steps: 1, ..GaitParams::thesis() }, ..PlanConfig::thesis() };
    let p = plan(&robot, &cfg).unwrap();
    let sim = SimConfig::ideal();
    let start = biped_sim::engine::start(&robot, &p, &sim).unwrap();
    let mut engine = DrakeEngine::new(&robot, &sim, &start, &DrakeSettings::default()).expect("Drake builds");
    // A fixed LCG: the same inputs every run.
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    let mut uniform = |lo: f64, hi: f64| {
        x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((x >> 11) as f64 / (1u64 << 53) as f64)
    };
    let inputs: Vec<[f64; 7]> = (0..10_000)
        .map(|i| {
            let max = if i % 10 == 0 { 0.0 } else { uniform(0.0, 5.0) };
            [
                uniform(0.0, 500.0),
                uniform(0.0, 2.0),
                uniform(-2.0, 2.0),
                uniform(-5.0, 5.0),
                max,
                uniform(-2.0, 2.0),
                uniform(-10.0, 10.0),
            ]
        })
        .collect();
    let python = engine.python_drive_torques(&inputs).unwrap();
    assert_eq!(python.len(), inputs.len());
    for (x, t) in inputs.iter().zip(&python) {
        let d = Drive {
            kp_nm_per_rad: x[0],
            kd_nm_s_per_rad: x[1],
            target_rad: x[2],
            velocity_rad_per_s: x[3],
            max_torque_nm: x[4],
        };
        let rust = d.torque_nm(x[5], x[6]);
        assert!((rust - t).abs() <= 1e-12 * (1.0 + rust.abs()), "{x:?}: Rust {rust}, Python {t}");
    }
}

#[test]
fn standing_in_drake_the_mean_corner_sink_is_m_g_over_8_k() {
    let robot = Robot::thesis();
    // A walk of one quick step after the settle: only the settle is looked at,
    // and the continuous plant takes minutes per simulated second.
    let cfg = PlanConfig {
        params: GaitParams { steps: 1, step_duration_s: 0.4, ..GaitParams::thesis() },
        ..PlanConfig::thesis()
    };
    let p = plan(&robot, &cfg).unwrap();
    let sim =
        SimConfig { protocol: Protocol { settle_s: 1.0, hold_s: 0.0, ..Protocol::default() }, ..SimConfig::ideal() };
    for plant in [DrakePlant::Continuous, DrakePlant::Discrete] {
        let (trace, _) = step_drake(&robot, &p, &sim, &DrakeSettings { plant, ..DrakeSettings::default() }).unwrap();
        assert!(trace.meta.failure.is_none(), "{plant:?}: {:?}", trace.meta.failure);
        let n = trace.meta.settle_steps as usize;
        let last = &trace.steps[n];
        let weight = trace.meta.mass_kg * GRAVITY_M_PER_S2;
        // The last 100 ms of the settle, averaged: the robot still rings on its
        // soles after being set down (as in rapier and MuJoCo).
        let window = &trace.steps[n - (0.1 / trace.meta.dt_s) as usize..=n];
        let normal = window.iter().map(|s| s.feet[0].normal_force_n + s.feet[1].normal_force_n).sum::<f64>()
            / window.len() as f64;
        // Drake reports the contact point midway between the sphere's and the
        // floor's surfaces: half the penetration below the floor.
        let corners: Vec<f64> =
            last.feet.iter().flat_map(|f| f.contact_points_in_world.iter().map(|p| -2.0 * p.z)).collect();
        let mean = corners.iter().sum::<f64>() / corners.len().max(1) as f64;
        let expected = weight / (8.0 * SoleContactLaw::default().stiffness_n_per_m);
        println!(
            "{plant:?}: {} corners, mean sink {:.4} mm (m g / 8k {:.4}), soles carry {normal:.3} N of {weight:.3}",
            corners.len(),
            mean * 1e3,
            expected * 1e3
        );
        assert_eq!(corners.len(), 8);
        assert!((normal - weight).abs() < 0.01 * weight, "{plant:?}: {normal} N carry {weight} N");
        assert!((mean - expected).abs() < 0.02 * expected, "{plant:?}: {mean} m, expected {expected} m");
    }
}

#[test]
fn the_ideal_servo_thesis_walk_falls_in_drake_as_in_rapier() {
    let robot = Robot::thesis();
    let p = plan(&robot, &PlanConfig::thesis()).unwrap();
    let sim = SimConfig::ideal();
    let settings = DrakeSettings { plant: DrakePlant::Discrete, ..DrakeSettings::default() };
    let (drake, wall) = step_drake(&robot, &p, &sim, &settings).unwrap();
    let rapier = step_rapier(&robot, &p, &sim, None).unwrap();
    let judge = |t| biped_sim::rejudge(&robot, &p, t, &sim.criteria()).unwrap().report;
    let (d, r) = (judge(&drake), judge(&rapier));
    println!(
        "Drake: fell {} at {:?} s ({wall:.1} s in Drake); rapier: fell {} at {:?} s",
        d.fell, d.fall_time_s, r.fell, r.fall_time_s
    );
    assert!(d.fell && r.fell);
    let (td, tr) = (d.fall_time_s.unwrap(), r.fall_time_s.unwrap());
    assert!((td - tr).abs() < 0.25, "Drake falls at {td} s, rapier at {tr} s");
}
