//! Drake, the third engine (`sim/src/engine/drake.rs`, feature `drake`: needs
//! `.ci/install-drake.sh` and `BIPED_DRAKE_PYTHON`, or its default path).
//! Expectations written before the runs.
//!
//! * The drive law has two implementations (Rust's [`Drive::torque_nm`],
//!   Drake's PidController + Saturation as `tools/drake/engine.py` builds
//!   them for the continuous plant): they give the same torque at 10^4 random
//!   joint states, to rounding. (The discrete plant's is SAP's implicit PD,
//!   solved inside the step; the walk below is its check.)
//! * Standing, Drake's corners carry the robot by the stated law's normal part
//!   (its own point contact): the mean corner sink is `m g / (8 k)`, as in
//!   rapier and MuJoCo (`ladder_contact.rs`).
//! * The thesis walk on the ideal servo, Drake's discrete plant at 62.5 us
//!   against rapier at its default 0.5 ms (converged there: 1.97 / 1.94 / 1.96
//!   s at 0.5 / 0.25 / 0.125 ms): it falls, within 0.25 s (the agreement window).
//!   Measured before this test was written down: Drake's discrete plant is not
//!   converged at the loop's 0.5 ms; its continuous plant is the reference
//!   (2.04 s, docs/crosscheck.md). With the drive an explicit PidController the
//!   discrete plant fell at 2.74 / 2.71 / 2.16 s at 0.5 / 0.25 / 0.125 ms and
//!   this test ran at 0.125 ms; since 24 Dec the drive is SAP's implicit PD (the
//!   `Drive` law's own discretisation, as in rapier and MuJoCo), and it falls at
//!   3.13 / 2.79 / 2.69 / 2.17 s at 0.5 / 0.25 / 0.125 / 0.0625 ms: the step
//!   moved to 62.5 us, where it converges (the cause: its contact takes 0.008
//!   more of the rocking per impact at 0.5 ms, `ladder_rocking.rs`).

#![cfg(feature = "drake")]

use biped_gait::{GaitParams, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::engine::drake::{DrakeEngine, DrakePlant, DrakeSettings};
use biped_sim::step::{step_drake, step_rapier};
use biped_sim::{Drive, GRAVITY_M_PER_S2, Protocol, SimConfig, SoleContactLaw};

#[test]
fn drakes_drive_is_the_rust_law_on_ten_thousand_inputs() {
    let robot = Robot::thesis();
    let cfg = PlanConfig { params: GaitParams { steps: 1, ..GaitParams::thesis() }, ..PlanConfig::thesis() };
    let p = plan(&robot, &cfg).unwrap();
    let sim = SimConfig::ideal();
    let start = biped_sim::engine::start(&robot, &p, &sim).unwrap();
    let mut engine = DrakeEngine::new(&robot, &sim, &start, &DrakeSettings::default()).expect("Drake builds");
    // A fixed LCG: the same inputs every run. 834 states x 12 joints = 10^4 inputs.
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    let mut uniform = |lo: f64, hi: f64| {
        x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((x >> 11) as f64 / (1u64 << 53) as f64)
    };
    let states: Vec<Vec<f64>> = (0..834)
        .map(|_| {
            // Errors of up to 20 mrad and 3 rad/s: about half the torques saturate (kp 352, 3.6 N m).
            let target: Vec<f64> = (0..12).map(|_| uniform(-1.5, 1.5)).collect();
            let vel: Vec<f64> = (0..12).map(|_| uniform(-5.0, 5.0)).collect();
            let q: Vec<f64> = target.iter().map(|t| t + uniform(-0.02, 0.02)).collect();
            let qd: Vec<f64> = vel.iter().map(|w| w + uniform(-3.0, 3.0)).collect();
            [target, vel, q, qd].concat()
        })
        .collect();
    let drake = engine.drake_drive_torques(&states).unwrap();
    assert_eq!(drake.len(), states.len());
    let mut saturated = 0;
    for (s, t) in states.iter().zip(&drake) {
        assert_eq!(t.len(), 12);
        for i in 0..12 {
            let m = &start.motors[i / 6][i % 6];
            let d = Drive::pd(m, s[i], s[12 + i]);
            let rust = d.torque_nm(s[24 + i], s[36 + i]);
            saturated += usize::from(rust.abs() >= m.max_torque_nm);
            assert!(
                (rust - t[i]).abs() <= 1e-9 * (1.0 + rust.abs()),
                "joint {i} at {s:?}: Rust {rust}, Drake {}",
                t[i]
            );
        }
    }
    // Both branches of the law were exercised.
    assert!(saturated > 100 && saturated < 9900, "{saturated} of 10008 saturated");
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
        // The sink of each corner from the foot's pose (Drake places its
        // contact points between the two surfaces, differently per plant).
        let corner_sinks = |s: &biped_sim::trace::TraceStep| -> Vec<f64> {
            biped_model::Side::BOTH
                .iter()
                .flat_map(|&side| {
                    let leg = robot.leg(side);
                    let pose = s.feet[side.index()].world_from_foot;
                    leg.sole_corners.map(|c| -(pose * nalgebra::Point3::new(c.x, c.y, leg.sole_z)).z)
                })
                .collect()
        };
        let corners = corner_sinks(last);
        let sinks: Vec<f64> = window.iter().map(|s| corner_sinks(s).iter().sum::<f64>() / 8.0).collect();
        let mean = sinks.iter().sum::<f64>() / sinks.len() as f64;
        let expected = weight / (8.0 * SoleContactLaw::default().stiffness_n_per_m);
        println!(
            "{plant:?}: {} corners, mean sink {:.4} mm (m g / 8k {:.4}), soles carry {normal:.3} N of {weight:.3}",
            corners.len(),
            mean * 1e3,
            expected * 1e3
        );
        // Every corner loaded on average over the window (at one instant of the
        // ringing two corners may lift by a micrometre: first run, discrete plant).
        let per_corner: Vec<f64> =
            (0..8).map(|i| window.iter().map(|s| corner_sinks(s)[i]).sum::<f64>() / window.len() as f64).collect();
        assert_eq!(corners.len(), 8);
        assert!(per_corner.iter().all(|&x| x > 0.0), "{plant:?}: every corner loaded: {per_corner:?}");
        assert!((normal - weight).abs() < 0.01 * weight, "{plant:?}: {normal} N carry {weight} N");
        assert!((mean - expected).abs() < 0.02 * expected, "{plant:?}: {mean} m, expected {expected} m");
    }
}

#[test]
fn the_ideal_servo_thesis_walk_falls_in_drake_as_in_rapier() {
    let robot = Robot::thesis();
    let p = plan(&robot, &PlanConfig::thesis()).unwrap();
    let sim = SimConfig::ideal();
    let fine = SimConfig { solver: biped_sim::SolverOptions { dt_s: 6.25e-5, ..sim.solver.clone() }, ..sim.clone() };
    let settings = DrakeSettings { plant: DrakePlant::Discrete, ..DrakeSettings::default() };
    let (drake, wall) = step_drake(&robot, &p, &fine, &settings).unwrap();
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
