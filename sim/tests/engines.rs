//! The one loop with two engines (feature `mujoco`): what must hold in both,
//! each against physics rather than against the other engine.
//!
//! * Standing still after the settle, the ground carries the robot: the
//!   normal forces of both soles add up to `m g` (static equilibrium), the
//!   centre of pressure lies under the whole-robot centre of mass and inside
//!   the soles' rectangle, and the servos hold the start pose.
//! * A run repeated gives the same trace, bit for bit (determinism).
//! * The servo law is the loop's, not the engine's: the same drive stream
//!   (the trace's goal and set-point columns) in both engines.

#![cfg(feature = "mujoco")]

use biped_gait::{GaitParams, Plan, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::engine::mujoco::MujocoSettings;
use biped_sim::servo::POSITION_UNIT_RAD;
use biped_sim::step::{step_mujoco, step_rapier};
use biped_sim::trace::Trace;
use biped_sim::{GRAVITY_M_PER_S2, Protocol, ServoModel, SimConfig};

fn short() -> (Robot, Plan) {
    let robot = Robot::thesis();
    let cfg = PlanConfig { params: GaitParams { steps: 1, ..GaitParams::thesis() }, ..PlanConfig::thesis() };
    let plan = plan(&robot, &cfg).expect("a valid one-step plan");
    (robot, plan)
}

fn standing(servo: SimConfig) -> SimConfig {
    SimConfig { protocol: Protocol { settle_s: 1.0, hold_s: 0.0, ..Protocol::default() }, ..servo }
}

fn both(cfg: &SimConfig) -> [(&'static str, Trace); 2] {
    let (robot, plan) = short();
    let r = step_rapier(&robot, &plan, cfg, None).expect("rapier runs");
    let (m, _) = step_mujoco(&robot, &plan, cfg, None, &MujocoSettings::default()).expect("MuJoCo runs");
    [("rapier", r), ("mujoco", m)]
}

#[test]
fn standing_the_ground_carries_the_weight_under_the_centre_of_mass() {
    for servo in [SimConfig::ideal(), SimConfig::default()] {
        let cfg = standing(servo);
        for (engine, trace) in both(&cfg) {
            let n = trace.meta.settle_steps as usize;
            assert!(trace.meta.failure.is_none(), "{engine}: {:?}", trace.meta.failure);
            assert!(trace.steps.len() > n, "{engine} stopped after {} steps", trace.steps.len());
            // The last 100 ms of the settle, averaged (contact forces ring at the
            // step rate in both engines).
            let window = &trace.steps[n - 100..=n];
            let weight = trace.meta.mass_kg * GRAVITY_M_PER_S2;
            let normal: f64 = window.iter().map(|s| s.feet[0].normal_force_n + s.feet[1].normal_force_n).sum::<f64>()
                / window.len() as f64;
            // 1 %: the robot is at rest (its COM's acceleration is far below 0.1 m/s^2).
            assert!(
                (normal - weight).abs() < 0.01 * weight,
                "{engine}, {}: soles carry {normal:.3} N, the robot weighs {weight:.3} N",
                cfg.physical.servo.name()
            );
            let last = &trace.steps[n];
            // Static: the centre of pressure is under the centre of mass, on the
            // window's average (first written for the last step alone: rapier's
            // PGS, 4 iterations, does not balance moments within one step, and
            // its single-step CoP was 6.6 mm off the COM; over 100 ms the
            // moments balance). 5 mm allows the settle's residual sway.
            let (mut cop, mut com, mut load) = (nalgebra::Vector3::zeros(), nalgebra::Vector3::zeros(), 0.0);
            for s in window {
                let f = s.feet[0].normal_force_n + s.feet[1].normal_force_n;
                cop += s.cop_in_world.expect("a loaded robot has a centre of pressure").coords * f;
                com += s.com_in_world.coords / window.len() as f64;
                load += f;
            }
            cop /= load;
            let off = ((cop.x - com.x).powi(2) + (cop.y - com.y).powi(2)).sqrt();
            println!(
                "{engine}, {}: weight {weight:.3} N, soles {normal:.3} N, CoP-COM {:.2} mm",
                cfg.physical.servo.name(),
                off * 1e3
            );
            assert!(off < 5e-3, "{engine}: mean CoP {cop} vs mean COM {com}");
            // The servos hold the start pose. The ideal PD servo (352 N m/rad)
            // within 1 deg; the DX-117 sags by its compliance (first written
            // with 1 deg for both: its factory slope of 32 units lets a loaded
            // knee give 1.27 deg in rapier, as its law says: ~8 units for 1 N m),
            // so there the bound is its compliance band, margin + slope, where
            // its drive would reach the limit and the joint give way.
            for i in 0..12 {
                let err = (last.q_rad[i] - trace.steps[0].q_rad[i]).abs();
                let bound = match &cfg.physical.servo {
                    ServoModel::Ideal(_) => 1f64.to_radians(),
                    ServoModel::Dx117 { servos, .. } => {
                        let (m, s) = servos[i].margin_and_slope(1.0);
                        let (m2, s2) = servos[i].margin_and_slope(-1.0);
                        (m + s).min(m2 + s2) * POSITION_UNIT_RAD
                    }
                };
                assert!(
                    err < bound,
                    "{engine}, {}: joint {i} moved {:.2} deg (bound {:.2} deg)",
                    cfg.physical.servo.name(),
                    err.to_degrees(),
                    bound.to_degrees()
                );
            }
        }
    }
}

#[test]
fn a_mujoco_run_repeated_is_the_same_run() {
    let (robot, plan) = short();
    let cfg = SimConfig::ideal();
    let run = || step_mujoco(&robot, &plan, &cfg, None, &MujocoSettings::default()).expect("MuJoCo runs").0;
    let (a, b) = (run(), run());
    assert_eq!(a.steps, b.steps, "the same MuJoCo run twice differs");
}

#[test]
fn the_servo_commands_are_the_loops_in_both_engines() {
    // The DX-117's goal and set point follow the command stream, whatever the
    // engine and its state: step by step, bit for bit, for as long as both run.
    let cfg = standing(SimConfig::default());
    let [(_, r), (_, m)] = both(&cfg);
    assert!(r.steps.len().min(m.steps.len()) > r.meta.settle_steps as usize + 100);
    for (a, b) in r.steps.iter().zip(&m.steps) {
        assert_eq!(a.q_goal_rad, b.q_goal_rad);
        assert_eq!(a.q_set_point_rad, b.q_set_point_rad);
        assert_eq!(a.q_target_rad, b.q_target_rad);
    }
}
