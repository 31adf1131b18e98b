//! The two engines on controlled experiments with closed forms: a dropped box
//! comes to rest at the same height (within 1 mm, and each within 1 mm of its
//! half height, the rigid answer), a pendulum swings with the same period
//! (within 1 %, and each within 1 % of the closed form). The MuJoCo side is
//! `mujoco_support` (through the engine's bindings), with the walk's settings (1 ms, implicitfast,
//! elliptic cones, default solref/solimp); the rapier side the sim crate's
//! `PhysicsWorld` with the walk's world settings (`WorldConfig::default`, the
//! law's 0.5 ms step; 1 ms with 4 substeps before 24 Dec). Run with `--nocapture` to see
//! the numbers. Needs the `mujoco` feature.

#![cfg(feature = "mujoco")]

mod mujoco_support;

use std::f64::consts::PI;

use biped_sim::{GRAVITY_M_PER_S2, GroundConfig, PhysicsWorld, RevoluteSpec, WorldConfig};
use nalgebra::{Isometry3, Vector3};
use rapier3d::dynamics::RigidBodyBuilder;
use rapier3d::geometry::ColliderBuilder;
use rapier3d::math::Vector;

#[test]
fn a_dropped_box_rests_at_the_same_height_in_both_engines() {
    // 1 kg, 100 x 100 x 50 mm, dropped from 20 mm (centre at 45 mm), friction 0.8, 1 s.
    let mut world = PhysicsWorld::new(WorldConfig {
        ground: Some(GroundConfig { friction: 0.8, ..GroundConfig::default() }),
        ..WorldConfig::default()
    })
    .unwrap();
    let body = world.insert_body("box", RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, 0.045)));
    world.attach_collider(ColliderBuilder::cuboid(0.05, 0.05, 0.025).mass(1.0), body);
    for _ in 0..(1.0 / world.dt_s()).round() as usize {
        world.step().unwrap();
    }
    let rapier_z = world.body_pose(body).unwrap().translation.z;
    let (mujoco_z, _) = mujoco_support::box_rest();
    println!("box rest height: rapier {:.4} mm, MuJoCo {:.4} mm (rigid: 25 mm)", rapier_z * 1e3, mujoco_z * 1e3);
    // 1 mm: the bar; both engines' contacts are soft (rapier's springs,
    // MuJoCo's solref 20 ms), a 1 kg box sinks a fraction of a millimetre.
    assert!((rapier_z - mujoco_z).abs() < 1e-3, "rapier {rapier_z} m vs MuJoCo {mujoco_z} m");
    for (engine, z) in [("rapier", rapier_z), ("MuJoCo", mujoco_z)] {
        assert!((z - 0.025).abs() < 1e-3, "{engine}: the box rests at {z} m, its half height is 0.025 m");
    }
}

#[test]
fn a_pendulum_swings_with_the_same_period_in_both_engines() {
    // 0.5 kg, 20 x 20 x 200 mm, hinge 100 mm above its centre, 5 deg, 6 s.
    let (mass, size, d) = (0.5, [0.02, 0.02, 0.2], 0.1);
    let amplitude = 5f64.to_radians();
    let mut world = PhysicsWorld::new(WorldConfig { ground: None, ..WorldConfig::default() }).unwrap();
    let base = world.insert_body("base", RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, 1.0)));
    let link = world.insert_body("link", RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, 0.9)));
    world.attach_collider(ColliderBuilder::cuboid(0.01, 0.01, 0.1).mass(mass as f32), link);
    let spec = RevoluteSpec {
        child_from_joint: Isometry3::translation(0.0, 0.0, d),
        ..RevoluteSpec::new(Isometry3::identity(), Vector3::y_axis())
    };
    let joint = world.insert_revolute(base, link, &spec).unwrap();
    world.set_joint_angles(&[(joint, amplitude)]).unwrap();
    let mut samples = vec![(0.0, amplitude)];
    for _ in 0..(6.0 / world.dt_s()).round() as usize {
        world.step().unwrap();
        samples.push((world.time_s(), world.joint_angle_rad(joint).unwrap()));
    }
    let crossings: Vec<f64> = samples
        .windows(2)
        .filter(|w| w[0].1 != 0.0 && w[0].1.signum() != w[1].1.signum())
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
        .collect();
    let rapier_t = 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let (mujoco_t, _) = mujoco_support::pendulum_period();
    // Closed form, with the finite-amplitude series.
    let i_pivot = mass * (size[0] * size[0] + size[2] * size[2]) / 12.0 + mass * d * d;
    let t0 = 2.0 * PI * (i_pivot / (mass * GRAVITY_M_PER_S2 * d)).sqrt();
    let closed = t0 * (1.0 + amplitude.powi(2) / 16.0 + 11.0 * amplitude.powi(4) / 3072.0);
    println!("pendulum period: rapier {rapier_t:.6} s, MuJoCo {mujoco_t:.6} s, closed form {closed:.6} s");
    // 1 %: the bar; at these steps both integrators are far closer.
    assert!(((rapier_t - mujoco_t) / closed).abs() < 0.01, "rapier {rapier_t} s vs MuJoCo {mujoco_t} s");
    for (engine, t) in [("rapier", rapier_t), ("MuJoCo", mujoco_t)] {
        assert!(((t - closed) / closed).abs() < 0.01, "{engine}: period {t} s, closed form {closed} s");
    }
}
