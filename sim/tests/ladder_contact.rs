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

use biped_gait::{GaitParams, Plan, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::step::step_rapier;
use biped_sim::trace::Trace;
use biped_sim::{GRAVITY_M_PER_S2, Protocol, SimConfig, SoleContactLaw};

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
