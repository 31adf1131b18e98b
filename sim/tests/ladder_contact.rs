//! The ladder's contact rungs (issue 21), on the stated sole contact law
//! (`sim/src/sole_contact.rs`): the robot standing, then standing on a ramp,
//! against closed forms; in rapier always, in MuJoCo too with the feature
//! `mujoco`. Expectations were written before the runs.
//!
//! * **Standing** (statics): the soles' normal forces add up to `m g`; with all
//!   eight corners loaded, `sum k x_i = m g`, so their mean penetration is
//!   exactly `m g / (8 k)` (0.037 mm for the thesis robot at the default
//!   1e5 N/m per corner), whatever the load distribution.
//! * **Friction ramp** (the floor tilted by `theta`, gravity tilted against
//!   the flat ground, friction `mu = 0.1`, `atan(mu) = 5.71 deg`): at 4 deg
//!   the stick springs hold the robot — after the elastic shift
//!   (`m g sin(theta) / (8 k_t)`, 8 um) its feet creep less than 1 um in 0.4 s
//!   (once the rocking of being set down has decayed); at
//!   8 deg it slides, its centre of mass accelerating downhill at `g (sin
//!   theta - mu cos theta)` = 0.394 m/s^2 (within 5 %: the robot is not quite a
//!   rigid block, its servos give a little). Tipping needs far more (the
//!   soles' half-length over the COM height: > 13 deg).
//! * **A sole under a tilting torque** (a rigid box the size of the sole,
//!   Table 5.4's 127 x 54 mm, 10 mm thick, carrying 3 kg, about the robot's
//!   weight; `support/law_box.rs`: the law's forces at its four corners, the
//!   box stepped by rapier, MuJoCo and a reference integrator of the test's
//!   own). With four corners of stiffness `k` each, `w` the sole's width:
//!   the roll stiffness about the long axis is `k w^2`, so a torque `tau`
//!   tilts it by `tau / (k w^2)`; the inner corners unload exactly when `tau`
//!   reaches `m g w / 2`, which is also the torque that tips it over its edge
//!   (linear springs: lift-off and tipping coincide). So at 0.9 of it the
//!   sole stands, four corners loaded, at the closed-form tilt (within 1 %),
//!   and at 1.1 of it the sole tips (past 30 deg within 0.7 s of reaching
//!   the tipping torque).

#[path = "support/law_box.rs"]
mod law_box;

use biped_gait::{GaitParams, Plan, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::step::step_rapier;
use biped_sim::trace::Trace;
use biped_sim::{GRAVITY_M_PER_S2, Protocol, SimConfig, SoleContactLaw};
use law_box::{LawBox, Stepper};
use nalgebra::{Isometry3, Point3, Vector3};

fn short() -> (Robot, Plan) {
    let robot = Robot::thesis();
    let cfg = PlanConfig { params: GaitParams { steps: 1, ..GaitParams::thesis() }, ..PlanConfig::thesis() };
    let plan = plan(&robot, &cfg).expect("a valid one-step plan");
    (robot, plan)
}

/// Standing for `settle_s` (the plan's first pose held, no walk).
fn standing(settle_s: f64) -> SimConfig {
    SimConfig { protocol: Protocol { settle_s, hold_s: 0.0, ..Protocol::default() }, ..SimConfig::ideal() }
}

/// The settle of `cfg` in every engine built in (the walk's first step is cut off).
fn engines(cfg: &SimConfig) -> Vec<(&'static str, Trace)> {
    let (robot, plan) = short();
    #[allow(unused_mut)] // MuJoCo's run is pushed with the feature only
    let mut out = vec![("rapier", step_rapier(&robot, &plan, cfg, None).expect("rapier runs"))];
    #[cfg(feature = "mujoco")]
    {
        use biped_sim::engine::mujoco::MujocoSettings;
        let (m, _) =
            biped_sim::step::step_mujoco(&robot, &plan, cfg, None, &MujocoSettings::default()).expect("MuJoCo runs");
        out.push(("mujoco", m));
    }
    for (engine, t) in &out {
        assert!(t.meta.failure.is_none(), "{engine}: {:?}", t.meta.failure);
        assert!(t.steps.len() > t.meta.settle_steps as usize, "{engine} stopped early");
    }
    out
}

#[test]
fn standing_the_mean_corner_sink_is_m_g_over_8_k() {
    let cfg = standing(1.0);
    let k = SoleContactLaw::default().stiffness_n_per_m;
    for (engine, trace) in engines(&cfg) {
        let last = &trace.steps[trace.meta.settle_steps as usize];
        let weight = trace.meta.mass_kg * GRAVITY_M_PER_S2;
        let corners: Vec<f64> = last.feet.iter().flat_map(|f| f.contact_points_in_world.iter().map(|p| -p.z)).collect();
        assert_eq!(corners.len(), 8, "{engine}: every corner loaded");
        let mean = corners.iter().sum::<f64>() / 8.0;
        let expected = weight / (8.0 * k);
        println!("{engine}: mean sink {:.4} mm (m g / 8k = {:.4} mm)", mean * 1e3, expected * 1e3);
        // 1 %: at rest the corner forces are k x (no velocity) and add up to m g.
        assert!((mean - expected).abs() < 0.01 * expected, "{engine}: {mean} m, expected {expected} m");
        let normal = last.feet[0].normal_force_n + last.feet[1].normal_force_n;
        assert!((normal - weight).abs() < 0.01 * weight, "{engine}: {normal} N carry {weight} N");
    }
}

/// The feet's mean position along the ramp's downhill direction (world x) at
/// walk time `t` (the soles are what sticks or slides; the body above rocks).
fn x_at(trace: &Trace, t: f64) -> f64 {
    let n = ((t - trace.meta.t_begin_s) / trace.meta.dt_s).round() as usize;
    let f = &trace.steps[n].feet;
    0.5 * (f[0].world_from_foot.translation.x + f[1].world_from_foot.translation.x)
}

fn on_ramp(tilt_deg: f64) -> Vec<(&'static str, Trace)> {
    let cfg = SimConfig {
        physical: biped_sim::PhysicalSetup {
            friction: 0.1,
            floor_tilt_rad: tilt_deg.to_radians(),
            ..standing(3.0).physical
        },
        ..standing(3.0)
    };
    engines(&cfg)
}

#[test]
fn on_a_ramp_below_atan_mu_the_robot_sticks() {
    for (engine, trace) in on_ramp(4.0) {
        let t0 = trace.meta.t_begin_s;
        // After the rocking of being set down has decayed (~2 s; between 0.8 and
        // 1.2 s the feet still moved 1.4 um, elastically, with it: first run).
        let creep = x_at(&trace, t0 + 3.0) - x_at(&trace, t0 + 2.6);
        println!("{engine}: creep {:.3} um in 0.4 s", creep * 1e6);
        assert!(creep.abs() < 1e-6, "{engine}: crept {creep} m in 0.4 s at 4 deg (atan(mu) = 5.71 deg)");
    }
}

#[test]
fn on_a_ramp_above_atan_mu_the_robot_slides_at_g_sin_minus_mu_cos() {
    let theta = 8f64.to_radians();
    let expected = GRAVITY_M_PER_S2 * (theta.sin() - 0.1 * theta.cos());
    for (engine, trace) in on_ramp(8.0) {
        let t0 = trace.meta.t_begin_s;
        let (a, b, c) = (x_at(&trace, t0 + 0.4), x_at(&trace, t0 + 0.8), x_at(&trace, t0 + 1.2));
        let accel = (c - 2.0 * b + a) / (0.4 * 0.4);
        println!("{engine}: slides at {accel:.4} m/s^2 (closed form {expected:.4})");
        assert!((accel - expected).abs() < 0.05 * expected, "{engine}: {accel} m/s^2, expected {expected}");
    }
}

/// A box the size of the thesis robot's sole (from its sole corners), 10 mm
/// thick, carrying 3 kg.
fn sole_box() -> LawBox {
    let c = Robot::thesis().leg(biped_model::Side::Left).sole_corners;
    let span = |f: fn(&nalgebra::Point2<f64>) -> f64| {
        c.iter().map(f).fold(f64::NEG_INFINITY, f64::max) - c.iter().map(f).fold(f64::INFINITY, f64::min)
    };
    LawBox {
        half_m: Vector3::new(0.5 * span(|p| p.x), 0.5 * span(|p| p.y), 0.005),
        mass_kg: 3.0,
        law: SoleContactLaw::default(),
        mu: 0.8,
    }
}

/// The box set down (its corners 1 um above the ground), left to settle for
/// 0.3 s, then a torque about the world x axis (the sole's long axis) ramped
/// from 0 to `torque_nm` over 0.5 s and held: the roll angle (rad) after every
/// step, and the loaded corners at the end.
fn tilted_by(stepper: Stepper, torque_nm: f64, seconds: f64) -> (Vec<f64>, usize) {
    let b = sole_box();
    let start = Isometry3::translation(0.0, 0.0, b.half_m.z + 1e-6);
    let dt = if stepper == Stepper::Reference { 1e-5 } else { 5e-4 };
    let arm = b.half_m.y;
    let couple = |t: f64, pose: &Isometry3<f64>| {
        let tau = torque_nm * ((t - 0.3) / 0.5).clamp(0.0, 1.0);
        let com = Point3::from(pose.translation.vector);
        let f = Vector3::z() * (tau / (2.0 * arm));
        // (+a y) x (+f z) + (-a y) x (-f z) = 2 a f x: a pure torque tau about x.
        vec![(com + Vector3::y() * arm, f), (com - Vector3::y() * arm, -f)]
    };
    let poses = law_box::run(stepper, b, start, dt, seconds, couple);
    let roll = |p: &Isometry3<f64>| {
        let up = p.rotation * Vector3::z();
        (-up.y).atan2(up.z)
    };
    let last = poses.last().expect("a run has poses");
    let loaded = b.corners().iter().filter(|c| (last * **c).z < 0.0).count();
    (poses.iter().map(roll).collect(), loaded)
}

#[test]
fn a_sole_under_a_tilting_torque_rolls_by_tau_over_k_w2_and_tips_at_m_g_w_over_2() {
    let b = sole_box();
    let k = SoleContactLaw::default().stiffness_n_per_m;
    let width = 2.0 * b.half_m.y;
    let tipping = b.mass_kg * GRAVITY_M_PER_S2 * b.half_m.y;
    // Stated before the run: every engine passes 30 deg within 5 ms of the
    // reference (the same law, the same torque: only the integration differs).
    let mut reference_s = None;
    for stepper in Stepper::all() {
        let (held, loaded) = tilted_by(stepper, 0.9 * tipping, 1.4);
        let expected = 0.9 * tipping / (k * width * width);
        let roll = *held.last().expect("a run has steps");
        println!(
            "{}: at 0.9 x the tipping torque ({:.3} N m) the sole rolls {:.4} deg (closed form {:.4} deg), {loaded} \
             corners loaded",
            stepper.name(),
            0.9 * tipping,
            roll.to_degrees(),
            expected.to_degrees()
        );
        assert_eq!(loaded, 4, "{}: every corner still loaded below the tipping torque", stepper.name());
        assert!((roll - expected).abs() < 0.01 * expected, "{}: rolls {roll} rad, expected {expected}", stepper.name());

        // The ramp reaches the tipping torque at 0.3 + 0.5 / 1.1 s.
        let (tipped, _) = tilted_by(stepper, 1.1 * tipping, 0.3 + 0.5 / 1.1 + 0.7);
        let dt = 1.4 / (held.len() - 1) as f64;
        let past = tipped.iter().position(|r| r.abs() > 30f64.to_radians());
        let Some(n) = past else {
            panic!("{}: at 1.1 x the tipping torque the sole does not tip past 30 deg in 0.7 s", stepper.name());
        };
        let t = n as f64 * dt - (0.3 + 0.5 / 1.1);
        println!(
            "{}: at 1.1 x it tips, past 30 deg {:.1} ms after reaching the tipping torque",
            stepper.name(),
            t * 1e3
        );
        let reference = *reference_s.get_or_insert(t);
        assert!(
            (t - reference).abs() < 5e-3,
            "{}: past 30 deg at {t} s, the reference at {reference} s",
            stepper.name()
        );
    }
}
