//! A rung of the engines' ladder (issue 21): articulated dynamics alone. The
//! robot hung by its torso (fixed in the air, no contact), every servo off,
//! released from the walk's start pose (knees bent): the legs swing under
//! gravity as a pair of six-link pendulums. rapier and MuJoCo from the same
//! state, with the same model (`engine::start`, the same `Robot`).
//!
//! The bar, stated before the run: the engines' joint trajectories agree to
//! within the integrators' own error at this step, taken from dt halving in
//! each engine (`|q(dt) - q(dt/2)|`, the first-order integrators' error is
//! about that), times 3, plus 0.1 mrad for rapier's f32 state. Over 0.1 s
//! (first tried over 0.4 s: it passed, but the unlimited light links flail
//! through 180 deg there and each engine's own error grows to degrees, which
//! makes the bar say little; over 0.1 s the legs swing ~70 deg and the errors
//! are tenths of a degree).
//!
//! Before it, **the robot falling freely** (floating, 1 m above the ground,
//! no contact): the whole robot's centre of mass on the free-fall parabola
//! `z0 - g t^2 / 2` whatever the legs do (internal torques do not move it).
//! First written with the servos off throughout, expecting the legs to swing
//! as when hung: they did not move at all, and rightly — in uniform gravity
//! every body falls alike (nothing in the articulated dynamics but the
//! joints' own torques moves the legs against the torso). So every joint is
//! driven for the first 20 ms (a PD pull of 0.05 N m at most towards 0.5 rad
//! away), then left free. The bars, stated before the run: the centre of mass
//! within `g dt t` of the parabola (semi-implicit Euler's own offset is `g dt
//! t / 2`) plus 0.05 mm, and the joints as above.
//!
//! The next rung: **hung by its torso and tracking the plan** (actuator and
//! dynamics, no contact), through the one stepping loop (`engine::run`: the
//! same command stream, the same servo law), first with the ideal PD servo,
//! then with the DX-117 and its 0.33 deg backlash, each joint driven through
//! its play at every reversal of the plan. The bar, stated before the run: as
//! above, the engines' link angles apart by less than 3 x the sum of their own
//! dt-halving errors plus 0.1 mrad, over the settle and one step of the walk.

#![cfg(feature = "mujoco")]

use biped_gait::{GaitParams, Plan, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::engine::mujoco::{MujocoEngine, MujocoSettings};
use biped_sim::engine::rapier::RapierEngine;
use biped_sim::engine::{Drive, Engine, start};
use biped_sim::{Base, SimConfig, SolverOptions};

const SECONDS: f64 = 0.1;

fn setup(dt_s: f64) -> (Robot, Plan, SimConfig) {
    let robot = Robot::thesis();
    let plan = plan(&robot, &PlanConfig::thesis()).unwrap();
    let cfg = SimConfig {
        solver: SolverOptions { dt_s, ..SimConfig::ideal().solver },
        physical: biped_sim::PhysicalSetup {
            base: Base::FixedInAir { lift_m: 0.3 },
            joint_limits: false,
            ..SimConfig::ideal().physical
        },
        ..SimConfig::ideal()
    };
    (robot, plan, cfg)
}

/// Joint angles every 1 ms (rad) over `SECONDS`, servos off.
fn swing(engine: &mut dyn Engine, dt_s: f64) -> Vec<[f64; 12]> {
    let per_ms = (1e-3 / dt_s).round() as usize;
    let mut out = vec![engine.joints().unwrap().q_link_rad];
    for n in 1..=(SECONDS / dt_s).round() as usize {
        engine.set_drives(&[Drive::OFF; 12]).unwrap();
        engine.step().unwrap();
        if n % per_ms == 0 {
            out.push(engine.joints().unwrap().q_link_rad);
        }
    }
    out
}

fn rapier(dt_s: f64) -> Vec<[f64; 12]> {
    let (robot, plan, cfg) = setup(dt_s);
    let s = start(&robot, &plan, &cfg).unwrap();
    swing(&mut RapierEngine::new(&robot, &cfg, &s).unwrap(), dt_s)
}

fn mujoco(dt_s: f64) -> Vec<[f64; 12]> {
    let (robot, plan, cfg) = setup(dt_s);
    let s = start(&robot, &plan, &cfg).unwrap();
    swing(&mut MujocoEngine::new(&robot, &cfg, &s, &MujocoSettings::default()).unwrap(), dt_s)
}

fn max_gap(a: &[[f64; 12]], b: &[[f64; 12]]) -> f64 {
    a.iter().zip(b).flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs())).fold(0.0, f64::max)
}

#[test]
fn hung_by_the_torso_the_legs_swing_the_same_in_both_engines() {
    let (r1, r2) = (rapier(1e-3), rapier(5e-4));
    let (m1, m2) = (mujoco(1e-3), mujoco(5e-4));
    let (err_r, err_m) = (max_gap(&r1, &r2), max_gap(&m1, &m2));
    let gap = max_gap(&r1, &m1);
    let travel = max_gap(&r1, &vec![r1[0]; r1.len()]);
    println!(
        "legs swinging {SECONDS} s (largest joint travel {:.1} deg): rapier vs MuJoCo {:.4} deg; \
         each engine's dt-halving error: rapier {:.4} deg, MuJoCo {:.4} deg",
        travel.to_degrees(),
        gap.to_degrees(),
        err_r.to_degrees(),
        err_m.to_degrees()
    );
    // The legs really swing (the test is not of a robot at rest).
    assert!(travel > 10f64.to_radians(), "the legs moved only {:.2} deg", travel.to_degrees());
    let bar = 3.0 * (err_r + err_m) + 1e-4;
    assert!(
        gap < bar,
        "rapier and MuJoCo part by {:.4} deg, more than their integration errors allow ({:.4} deg)",
        gap.to_degrees(),
        bar.to_degrees()
    );
}

/// The robot released 1 m above the ground, servos off, floating: the link
/// angles and the centre of mass every 1 ms over `SECONDS`.
fn falling(name: &str, dt_s: f64) -> (Vec<[f64; 12]>, Vec<f64>) {
    let robot = Robot::thesis();
    let plan = plan(&robot, &PlanConfig::thesis()).unwrap();
    let cfg = SimConfig {
        solver: SolverOptions { dt_s, ..SimConfig::ideal().solver },
        physical: biped_sim::PhysicalSetup { joint_limits: false, ..SimConfig::ideal().physical },
        ..SimConfig::ideal()
    };
    let mut s = start(&robot, &plan, &cfg).unwrap();
    s.world_from_torso.translation.vector.z += 1.0;
    let mut engine: Box<dyn Engine> = match name {
        "rapier" => Box::new(RapierEngine::new(&robot, &cfg, &s).unwrap()),
        _ => Box::new(MujocoEngine::new(&robot, &cfg, &s, &MujocoSettings::default()).unwrap()),
    };
    let per_ms = (1e-3 / dt_s).round() as usize;
    let com = |e: &mut Box<dyn Engine>| {
        let j = e.joints().unwrap();
        e.measure(&j, Some([Vec::new(), Vec::new()])).unwrap().com_in_world.z
    };
    let (mut q, mut z) = (vec![engine.joints().unwrap().q_link_rad], vec![com(&mut engine)]);
    let q0 = engine.joints().unwrap().q_link_rad;
    let pull = std::array::from_fn(|j| Drive {
        target_rad: q0[j] + if j % 2 == 0 { 0.5 } else { -0.5 },
        kp_nm_per_rad: 5.0,
        max_torque_nm: 0.05,
        ..Drive::OFF
    });
    for n in 1..=(SECONDS / dt_s).round() as usize {
        let drives = if (n as f64) * dt_s <= 0.02 { pull } else { [Drive::OFF; 12] };
        engine.set_drives(&drives).unwrap();
        engine.set_foot_forces(&[Vec::new(), Vec::new()]).unwrap();
        engine.step().unwrap();
        if n % per_ms == 0 {
            q.push(engine.joints().unwrap().q_link_rad);
            z.push(com(&mut engine));
        }
    }
    (q, z)
}

#[test]
fn falling_freely_the_centre_of_mass_follows_the_parabola_and_the_legs_swing_the_same() {
    let dt = 5e-4;
    let g = biped_sim::GRAVITY_M_PER_S2;
    let mut runs = Vec::new();
    for name in ["rapier", "mujoco"] {
        let (q, z) = falling(name, dt);
        let off: Vec<(f64, f64)> = z
            .iter()
            .enumerate()
            .map(|(k, zk)| {
                let t = k as f64 * 1e-3;
                ((zk - (z[0] - 0.5 * g * t * t)).abs(), g * dt * t + 5e-5)
            })
            .collect();
        let largest = off.iter().map(|o| o.0).fold(0.0, f64::max);
        println!(
            "{name}: falling freely {SECONDS} s, the centre of mass at most {:.4} mm off the parabola (bar at the end \
             {:.4} mm)",
            largest * 1e3,
            off.last().expect("samples").1 * 1e3
        );
        for (k, (e, bar)) in off.iter().enumerate() {
            assert!(e < bar, "{name}: at {k} ms the centre of mass is {e} m off the free-fall parabola (bar {bar} m)");
        }
        runs.push((q, falling(name, dt / 2.0).0));
    }
    let (err_r, err_m) = (max_gap(&runs[0].0, &runs[0].1), max_gap(&runs[1].0, &runs[1].1));
    let gap = max_gap(&runs[0].0, &runs[1].0);
    let travel = max_gap(&runs[0].0, &vec![runs[0].0[0]; runs[0].0.len()]);
    assert!(travel > 10f64.to_radians(), "the legs moved only {:.2} deg", travel.to_degrees());
    println!(
        "falling freely (largest joint travel {:.1} deg): the legs in rapier vs MuJoCo {:.4} deg; dt-halving errors \
         rapier {:.4} deg, MuJoCo {:.4} deg",
        travel.to_degrees(),
        gap.to_degrees(),
        err_r.to_degrees(),
        err_m.to_degrees()
    );
    assert!(gap < 3.0 * (err_r + err_m) + 1e-4, "the engines' legs part by {} deg falling freely", gap.to_degrees());
}

/// The robot hung by its torso (0.3 m up, joint limits on) tracking one step
/// of the thesis walk through the one loop, settled 0.3 s first, with the
/// servo of `servo`: the link angles (rad) after each step of `dt_s`, every
/// `every`-th step.
fn tracking(engine: &str, servo: &SimConfig, dt_s: f64, every: usize) -> Vec<[f64; 12]> {
    let robot = Robot::thesis();
    let cfg = PlanConfig { params: GaitParams { steps: 1, ..GaitParams::thesis() }, ..PlanConfig::thesis() };
    let plan = plan(&robot, &cfg).unwrap();
    let cfg = SimConfig {
        solver: SolverOptions { dt_s, ..servo.solver.clone() },
        physical: biped_sim::PhysicalSetup { base: Base::FixedInAir { lift_m: 0.3 }, ..servo.physical.clone() },
        protocol: biped_sim::Protocol { settle_s: 0.3, hold_s: 0.0, ..servo.protocol.clone() },
        ..servo.clone()
    };
    let trace = match engine {
        "rapier" => biped_sim::step::step_rapier(&robot, &plan, &cfg, None).unwrap(),
        _ => biped_sim::step::step_mujoco(&robot, &plan, &cfg, None, &MujocoSettings::default()).unwrap().0,
    };
    assert!(trace.meta.failure.is_none(), "{engine}: {:?}", trace.meta.failure);
    trace.steps.iter().step_by(every).map(|s| s.q_rad).collect()
}

fn hung_and_tracking(servo: &SimConfig, what: &str) {
    let (r1, r2) = (tracking("rapier", servo, 5e-4, 2), tracking("rapier", servo, 2.5e-4, 4));
    let (m1, m2) = (tracking("mujoco", servo, 5e-4, 2), tracking("mujoco", servo, 2.5e-4, 4));
    assert_eq!(r1.len(), m1.len(), "the engines ran the same steps");
    let (err_r, err_m) = (max_gap(&r1, &r2), max_gap(&m1, &m2));
    let gap = max_gap(&r1, &m1);
    let travel = max_gap(&r1, &vec![r1[0]; r1.len()]);
    println!(
        "hung by the torso, tracking one step ({what}; largest joint travel {:.1} deg): rapier vs MuJoCo \
         {:.4} deg; each engine's dt-halving error: rapier {:.4} deg, MuJoCo {:.4} deg",
        travel.to_degrees(),
        gap.to_degrees(),
        err_r.to_degrees(),
        err_m.to_degrees()
    );
    assert!(travel > 5f64.to_radians(), "the legs moved only {:.2} deg", travel.to_degrees());
    let bar = 3.0 * (err_r + err_m) + 1e-4;
    assert!(
        gap < bar,
        "{what}: rapier and MuJoCo part by {:.4} deg, more than their integration errors allow ({:.4} deg)",
        gap.to_degrees(),
        bar.to_degrees()
    );
}

#[test]
fn hung_by_the_torso_the_ideal_servos_track_the_plan_the_same_in_both_engines() {
    hung_and_tracking(&SimConfig::ideal(), "ideal PD servo");
}

#[test]
fn hung_by_the_torso_the_dx117s_with_backlash_track_the_plan_the_same_in_both_engines() {
    let dx117 = SimConfig::default();
    let biped_sim::servo::ServoModel::Dx117 { servos, .. } = &dx117.physical.servo else {
        panic!("the default servo is the DX-117")
    };
    assert!(
        servos.iter().all(|s| s.backlash_rad > 0.0),
        "the default DX-117 has backlash: the joints go through their play"
    );
    hung_and_tracking(&dx117, "DX-117, 0.33 deg backlash");
}
