//! A physics blow-up is a numerical failure, never a fall and never a success.

use biped_gait::{PlanConfig, plan};
use biped_model::Robot;
use biped_sim::{Disturbance, SimConfig, SimReport, simulate};
use nalgebra::Vector3;

fn thesis_run(cfg: &SimConfig) -> SimReport {
    let robot = Robot::thesis();
    let p = plan(&robot, &PlanConfig::thesis()).unwrap();
    simulate(&robot, &p, cfg).expect("a valid configuration").report
}

fn assert_numerical_failure(r: &SimReport) {
    assert!(r.numerical_failure, "no numerical failure reported: {r:?}");
    assert!(!r.fell, "a blow-up reported as a fall");
    assert!(!r.completed && !r.prediction_held, "a blow-up reported as success");
    assert!(r.fall_time_s.is_none() && r.first_disagreement_s.is_none());
    assert!(r.numerical_failure_message.is_some() && r.numerical_failure_time_s.is_some());
}

#[test]
fn a_near_massless_torso_goes_non_finite_and_is_a_numerical_failure() {
    // A torso 1e-30 of its mass (2e-30 kg, inertia ~1e-32 kg m^2): in f32 the
    // multibody's mass matrix becomes singular at the first step and rapier
    // quarantines the body. The configuration is valid (any scale > 0 is);
    // the physics cannot take it.
    let r = thesis_run(&SimConfig {
        physical: biped_sim::PhysicalSetup { torso_mass_scale: 1e-30, ..SimConfig::ideal().physical },
        ..SimConfig::ideal()
    });
    println!("{:?} at t = {:?} s", r.numerical_failure_message, r.numerical_failure_time_s);
    assert_numerical_failure(&r);
    assert!(r.numerical_failure_message.as_deref().unwrap().contains("non-finite"));
}

#[test]
fn an_absurd_kick_is_an_absurd_velocity_not_a_fall() {
    // 1000 N s on a 3 kg robot: hundreds of m/s, beyond the blow-up limit of
    // 20 m/s. The robot would also tilt past 45 deg in that step; the
    // blow-up check comes first.
    let cfg = SimConfig {
        protocol: biped_sim::Protocol {
            disturbances: vec![Disturbance::Impulse { t_s: 1.0, impulse_n_s: Vector3::new(0.0, 1000.0, 0.0) }],
            ..Default::default()
        },
        ..SimConfig::ideal()
    };
    let r = thesis_run(&cfg);
    println!("{:?} at t = {:?} s", r.numerical_failure_message, r.numerical_failure_time_s);
    assert_numerical_failure(&r);
    assert!(r.numerical_failure_message.as_deref().unwrap().contains("exceeds the limit"));
    let t = r.numerical_failure_time_s.unwrap();
    // Detected after the step the kick acts in: 1 s + dt.
    let dt = cfg.solver.dt_s;
    assert!((t - (1.0 + dt)).abs() < 1e-9, "failure at {t} s, the kick came at 1 s (dt {dt} s)");
}
