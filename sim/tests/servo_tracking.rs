//! The PD servos alone: torso fixed in the air, the legs follow the thesis
//! trajectory (biped_gait::plan of the thesis robot and set) without ground
//! contact. Run with `--nocapture` to see the measured numbers.

use biped_gait::{PlanConfig, plan};
use biped_model::Robot;
use biped_sim::{Base, SimConfig, simulate};

#[test]
fn servos_track_the_thesis_trajectory_within_one_degree_rms() {
    let robot = Robot::thesis();
    let p = plan(&robot, &PlanConfig::thesis()).unwrap();
    // The idealised PD servo. (The DX-117 default at its factory slope 32 tracks
    // this in the air with 0.79 deg RMS, up to 1.05 deg per joint: its dead band
    // of +-1 unit plus a ramp of 32 units to full drive. Characterisation, from
    // this test with `SimConfig::fixed_torso()`.)
    let cfg = SimConfig {
        physical: biped_sim::PhysicalSetup {
            servo: biped_sim::ServoModel::ideal(),
            ..SimConfig::fixed_torso().physical
        },
        ..SimConfig::fixed_torso()
    };
    assert!(matches!(cfg.physical.base, Base::FixedInAir { .. }));
    let run = simulate(&robot, &p, &cfg).unwrap();
    let r = &run.report;
    // Per joint: RMS over the walk of the samples' errors.
    let walk: Vec<_> = run.samples.iter().filter(|s| s.phase == biped_sim::Phase::Walk).collect();
    let per_joint: Vec<f64> = (0..12)
        .map(|k| {
            let sum: f64 = walk.iter().map(|s| (s.q_target_rad[k] - s.q_rad[k]).powi(2)).sum();
            (sum / walk.len() as f64).sqrt().to_degrees()
        })
        .collect();
    println!(
        "fixed torso: RMS tracking error {:.4} deg (every joint and step of walk and hold), max {:.4} deg, \
         max torque {:.3} N m, saturated {:.4}",
        r.rms_tracking_error_deg, r.max_tracking_error_deg, r.max_torque_nm, r.torque_saturation_ratio
    );
    for (name, e) in run.joint_names.iter().zip(&per_joint) {
        println!("  {name:>14}: RMS {e:.4} deg");
    }
    assert_eq!(r.mode, "fixed_torso");
    assert!(!r.numerical_failure, "{:?}", r.numerical_failure_message);
    assert!(!r.fell && r.completed);
    // The goal: below 1 deg RMS. And the bound a PD law gives: with the plan's
    // velocity fed forward the damping term is small, so the error is about
    // torque / kp; the largest error cannot much exceed the largest torque / kp
    // (25 % for the damping and inertia terms). Measured: 0.194 deg against 0.199.
    let kp = biped_sim::DEFAULT_KP_NM_PER_RAD;
    let bound_deg = 1.25 * (r.max_torque_nm / kp).to_degrees();
    assert!(r.rms_tracking_error_deg < 1.0, "RMS tracking error {} deg", r.rms_tracking_error_deg);
    assert!(per_joint.iter().all(|&e| e < 1.0), "per joint RMS {per_joint:?}");
    assert!(
        r.max_tracking_error_deg <= bound_deg,
        "max tracking error {} deg beyond 1.25 max torque / kp = {bound_deg} deg",
        r.max_tracking_error_deg
    );
    assert!(r.rms_tracking_error_deg <= bound_deg);
    // In the air nothing touches anything: no contact, no fall, no verdict.
    assert!(run.samples.iter().all(|s| !s.feet[0].contact && !s.feet[1].contact));
    assert!(!r.prediction_held && r.first_disagreement_s.is_none());
}
