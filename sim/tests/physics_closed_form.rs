//! The physics checked against closed forms: pendulum period, Coulomb friction
//! on an incline, the static tipping criterion on a sole-sized base, the PD
//! servo's steady-state error and torque limit, contact-force bookkeeping, and
//! same-machine determinism.
//!
//! Every test states its tolerance and why. Run with `--nocapture` to see the
//! measured numbers.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use biped_sim::convert::{isometry_from_pose, pose_from_isometry};
use biped_sim::world::ground_collision_groups;
use biped_sim::{
    DX117_STALL_TORQUE_NM, GRAVITY_M_PER_S2, GroundConfig, PdMotor, PhysicsWorld, RevoluteSpec, WorldConfig,
    center_of_pressure, total_force_in_world,
};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d::dynamics::{FixedJointBuilder, MultibodyJointHandle, RigidBodyBuilder, RigidBodyHandle};
use rapier3d::geometry::ColliderBuilder;
use rapier3d::math::{Pose, Vector};

const G: f64 = GRAVITY_M_PER_S2;

fn world_without_ground() -> PhysicsWorld {
    PhysicsWorld::new(WorldConfig { ground: None, ..WorldConfig::default() }).expect("valid config")
}

fn world_with_ground(ground: GroundConfig) -> PhysicsWorld {
    PhysicsWorld::new(WorldConfig { ground: Some(ground), ..WorldConfig::default() }).expect("valid config")
}

/// Steps `seconds` of simulated time, panicking with the error if the state blows up.
fn run_for(world: &mut PhysicsWorld, seconds: f64, mut each_step: impl FnMut(&PhysicsWorld)) {
    let steps = (seconds / world.dt_s()).round() as u64;
    for _ in 0..steps {
        if let Err(err) = world.step() {
            panic!("simulation failed: {err}");
        }
        each_step(world);
    }
}

/// Inertia of a solid box about an axis through its centre parallel to its
/// edge `a` (the other two edges `b`, `c`): `m (b^2 + c^2) / 12`.
fn box_inertia(mass_kg: f64, b: f64, c: f64) -> f64 {
    mass_kg * (b * b + c * c) / 12.0
}

/// A fixed base at world `(0, 0, 1)` and a box link hanging from a y-axis hinge
/// at the base origin, its centre `d` below the hinge. Returns the joint.
struct Pendulum {
    joint: MultibodyJointHandle,
    link: RigidBodyHandle,
}

fn pendulum(
    world: &mut PhysicsWorld,
    mass_kg: f64,
    size_m: [f64; 3],
    pivot_to_com_m: f64,
    motor: Option<PdMotor>,
    damping_nm_s_per_rad: f64,
) -> Pendulum {
    let base = world.insert_body("base", RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, 1.0)));
    let link = world.insert_body(
        "pendulum",
        RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, (1.0 - pivot_to_com_m) as f32)),
    );
    world.attach_collider(
        ColliderBuilder::cuboid((size_m[0] / 2.0) as f32, (size_m[1] / 2.0) as f32, (size_m[2] / 2.0) as f32)
            .mass(mass_kg as f32),
        link,
    );
    let spec = RevoluteSpec {
        child_from_joint: Isometry3::translation(0.0, 0.0, pivot_to_com_m),
        motor,
        damping_nm_s_per_rad,
        ..RevoluteSpec::new(Isometry3::identity(), Vector3::y_axis())
    };
    let joint = world.insert_revolute(base, link, &spec).expect("a new joint");
    Pendulum { joint, link }
}

/// Times at which `q` crosses zero, linearly interpolated between steps.
fn zero_crossings(samples: &[(f64, f64)]) -> Vec<f64> {
    samples
        .windows(2)
        .filter(|w| w[0].1 != 0.0 && w[0].1.signum() != w[1].1.signum())
        .map(|w| {
            let ((t0, q0), (t1, q1)) = (w[0], w[1]);
            t0 + (t1 - t0) * q0 / (q0 - q1)
        })
        .collect()
}

#[test]
fn pendulum_period_matches_closed_form() {
    // A 0.5 kg rod-like box, 20 x 20 x 200 mm, hanging from a hinge 100 mm
    // above its centre (so from one end), swinging 5 degrees.
    let (mass, size, d) = (0.5, [0.02, 0.02, 0.2], 0.1);
    let amplitude = 5f64.to_radians();
    let mut world = world_without_ground();
    let p = pendulum(&mut world, mass, size, d, None, 0.0);
    world.set_joint_angles(&[(p.joint, amplitude)]).unwrap();

    // The link must have been moved to the new configuration at once.
    let com = world.body_com_in_world(p.link).unwrap();
    let expected_com = Point3::new(-d * amplitude.sin(), 0.0, 1.0 - d * amplitude.cos());
    assert!((com - expected_com).norm() < 1e-6, "set_joint_angles put the COM at {com}, expected {expected_com}");

    // Closed form: T0 = 2 pi sqrt(I_pivot / (m g d)), with the finite-amplitude
    // series T = T0 (1 + theta0^2 / 16 + 11 theta0^4 / 3072).
    let i_pivot = box_inertia(mass, size[0], size[2]) + mass * d * d;
    let t0 = 2.0 * PI * (i_pivot / (mass * G * d)).sqrt();
    let expected_period = t0 * (1.0 + amplitude.powi(2) / 16.0 + 11.0 * amplitude.powi(4) / 3072.0);

    let mut samples = vec![(0.0, amplitude)];
    let mut max_late_amplitude: f64 = 0.0;
    let duration = 6.0 * expected_period;
    run_for(&mut world, duration, |w| {
        let q = w.joint_angle_rad(p.joint).unwrap();
        samples.push((w.time_s(), q));
        if w.time_s() > duration - expected_period {
            max_late_amplitude = max_late_amplitude.max(q.abs());
        }
    });

    let crossings = zero_crossings(&samples);
    assert!(crossings.len() >= 10, "only {} zero crossings in {duration:.2} s", crossings.len());
    let half_periods = (crossings.len() - 1) as f64;
    let measured_period = 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / half_periods;
    let relative_error = (measured_period - expected_period) / expected_period;
    println!(
        "pendulum: measured T = {measured_period:.6} s, closed form {expected_period:.6} s \
         (error {:+.1} ppm), amplitude after 6 periods {:.4} deg (start 5 deg)",
        relative_error * 1e6,
        max_late_amplitude.to_degrees()
    );
    // 1 %: the brief's tolerance; the integrator error at dt = 1 ms is far smaller.
    assert!(relative_error.abs() < 0.01, "period {measured_period} s vs {expected_period} s");
    // With the joint damping set to 0, the swing must not decay noticeably
    // (rapier's default damping of 0.1 N m s/rad would take it to ~1 deg here).
    assert!(max_late_amplitude > 0.95 * amplitude, "amplitude decayed to {} deg", max_late_amplitude.to_degrees());
}

/// The slope frame: the ground turned about world y by `angle`, so that its
/// +x points downhill.
fn incline(angle_rad: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angle_rad))
}

/// How the sliding box is built.
#[derive(Clone, Copy, PartialEq, Debug)]
enum BoxKind {
    /// Two 0.5 kg halves welded by a fixed multibody joint: its contacts go
    /// through rapier's multibody ("generic") contact constraints, as the
    /// robot's feet do.
    Multibody,
    /// One plain rigid body: rapier's two-body contact constraints.
    RigidBody,
}

/// What a box did on a slope.
struct SlopeRun {
    /// Displacement along the slope (m, positive downhill).
    downhill_m: f64,
    /// Sum of the contact forces' components along the slope normal at the end (N).
    normal_force_n: f64,
    /// Sum of the contact forces' tangential parts at the end (N).
    friction_force: Vector3<f64>,
    /// Mean over the run of (friction force along the slope) / (normal force).
    mean_friction_ratio: f64,
    /// Velocity at the end (m/s).
    velocity: Vector3<f64>,
    /// Unit downhill direction.
    downhill: Vector3<f64>,
}

/// A 1 kg, 100 x 100 x 50 mm box released at rest on a slope of `angle_rad`
/// with Coulomb friction `friction`, simulated for `seconds`.
fn box_on_slope(kind: BoxKind, angle_rad: f64, friction: f64, seconds: f64) -> SlopeRun {
    box_on_slope_by(Incline::Ground, kind, angle_rad, friction, seconds)
}

/// How a slope is made.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Incline {
    /// The ground turned about world y.
    Ground,
    /// The ground flat, gravity tilted towards +x: the simulation's floor tilt
    /// (`PhysicalSetup::floor_tilt_rad`, `gravity_for_floor_tilt`).
    Gravity,
}

fn box_on_slope_by(incline_by: Incline, kind: BoxKind, angle_rad: f64, friction: f64, seconds: f64) -> SlopeRun {
    let (world_from_ground, gravity_m_per_s2) = match incline_by {
        Incline::Ground => (incline(angle_rad), biped_sim::gravity_in_world()),
        Incline::Gravity => (Isometry3::identity(), biped_sim::gravity_for_floor_tilt(angle_rad, 0.0)),
    };
    let mut world = PhysicsWorld::new(WorldConfig {
        ground: Some(GroundConfig { friction, world_from_ground, ..GroundConfig::default() }),
        gravity_m_per_s2,
        ..WorldConfig::default()
    })
    .expect("valid config");
    let half = [0.05, 0.05, 0.025];
    let world_from_box = world_from_ground * Isometry3::translation(0.0, 0.0, half[2]);
    let mut contact_bodies = Vec::new();
    match kind {
        BoxKind::RigidBody => {
            let body = world.insert_body("box", RigidBodyBuilder::dynamic().pose(pose_from_isometry(&world_from_box)));
            world.attach_collider(
                ColliderBuilder::cuboid(half[0] as f32, half[1] as f32, half[2] as f32).mass(1.0),
                body,
            );
            contact_bodies.push(body);
        }
        BoxKind::Multibody => {
            // Halves split across the slope, their centres +-25 mm along y.
            for side in [-1.0, 1.0] {
                let world_from_half = world_from_box * Isometry3::translation(0.0, side * half[1] / 2.0, 0.0);
                let body = world.insert_body(
                    if side < 0.0 { "right half" } else { "left half" },
                    RigidBodyBuilder::dynamic().pose(pose_from_isometry(&world_from_half)),
                );
                world.attach_collider(
                    ColliderBuilder::cuboid(half[0] as f32, (half[1] / 2.0) as f32, half[2] as f32).mass(0.5),
                    body,
                );
                contact_bodies.push(body);
            }
            let weld = FixedJointBuilder::new().local_anchor1(Vector::new(0.0, half[1] as f32, 0.0)).build();
            world
                .rapier_mut()
                .multibody_joints
                .insert(contact_bodies[0], contact_bodies[1], weld, true)
                .expect("a new joint");
        }
    }
    let downhill = world_from_ground * Vector3::x();
    let normal = world_from_ground * Vector3::z();
    let total_contact_force = |w: &PhysicsWorld| -> Vector3<f64> {
        contact_bodies.iter().map(|&b| total_force_in_world(&w.ground_contacts(b).unwrap())).sum()
    };
    let body = contact_bodies[0];
    let start = world.body_pose(body).unwrap().translation.vector;
    let (mut friction_sum, mut normal_sum) = (0.0, 0.0);
    run_for(&mut world, seconds, |w| {
        let total = total_contact_force(w);
        normal_sum += total.dot(&normal);
        friction_sum -= total.dot(&downhill);
    });
    let end = world.body_pose(body).unwrap().translation.vector;
    let total = total_contact_force(&world);
    SlopeRun {
        downhill_m: (end - start).dot(&downhill),
        normal_force_n: total.dot(&normal),
        friction_force: total - normal * total.dot(&normal),
        mean_friction_ratio: friction_sum / normal_sum,
        velocity: world.body_linvel_in_world(body).unwrap(),
        downhill,
    }
}

#[test]
fn box_sticks_below_the_friction_angle() {
    let mu: f64 = 0.5;
    let angle = mu.atan() - 3f64.to_radians();
    let run = box_on_slope(BoxKind::Multibody, angle, mu, 1.0);
    let (mass, friction_needed) = (1.0, G * angle.sin());
    println!(
        "incline {:.2} deg (3 deg below atan(mu)): slid {:.3} mm in 1 s; \
         normal force {:.4} N (m g cos = {:.4}), friction {:.4} N (m g sin = {:.4}, mu N = {:.4})",
        angle.to_degrees(),
        run.downhill_m * 1e3,
        run.normal_force_n,
        mass * G * angle.cos(),
        run.friction_force.norm(),
        friction_needed,
        mu * run.normal_force_n,
    );
    // Stuck: less than 1 mm of creep in 1 s (a sliding box would have moved ~0.1 m).
    assert!(run.downhill_m.abs() < 1e-3, "the box slid {} mm", run.downhill_m * 1e3);
    // The contact forces balance gravity (1 %: contact force bookkeeping, not the solver, is tested).
    assert_relative_eq!(run.normal_force_n, mass * G * angle.cos(), max_relative = 0.01);
    assert_relative_eq!(run.friction_force.dot(&-run.downhill), friction_needed, max_relative = 0.01);
}

#[test]
fn box_slides_above_the_friction_angle() {
    let mu: f64 = 0.5;
    let angle = mu.atan() + 3f64.to_radians();
    let seconds = 1.0;
    let run = box_on_slope(BoxKind::Multibody, angle, mu, seconds);
    let acceleration = G * (angle.sin() - mu * angle.cos());
    let expected = 0.5 * acceleration * seconds * seconds;
    println!(
        "incline {:.2} deg (3 deg above atan(mu)): slid {:.2} mm in 1 s, closed form \
         0.5 g (sin - mu cos) t^2 = {:.2} mm; friction {:.4} N vs mu N = {:.4} N",
        angle.to_degrees(),
        run.downhill_m * 1e3,
        expected * 1e3,
        run.friction_force.norm(),
        mu * run.normal_force_n,
    );
    // 3 %: the slide is a difference of two nearly equal forces (sin - mu cos = 0.06),
    // so 0.2 % of error in the friction force is 3 % of the acceleration.
    assert_relative_eq!(run.downhill_m, expected, max_relative = 0.03);
    // Kinetic friction: magnitude mu N over the whole slide, pointing against the motion.
    assert_relative_eq!(run.mean_friction_ratio, mu, max_relative = 0.01);
    assert_relative_eq!(run.friction_force.norm(), mu * run.normal_force_n, max_relative = 0.01);
    let against_motion = -run.velocity.normalize();
    assert!(
        run.friction_force.normalize().dot(&against_motion) > 0.999,
        "friction {:?} does not oppose the velocity {:?}",
        run.friction_force,
        run.velocity
    );
    assert!(run.velocity.dot(&run.downhill) > 0.0);
}

/// Regression guard for a rapier 0.36.1 deviation from Coulomb's law: on
/// plain rigid bodies (two-body contact constraints, `FrictionModel::Coulomb`)
/// each contact point's friction impulse comes from a coupled 2x2 solve and is
/// then capped radially, so it does not oppose the point's slip; on a sliding
/// box the four corner impulses fan out sideways and their sum along the
/// slope is only ~0.9 mu N. The robot is a multibody, whose contacts are exact
/// (see `box_slides_above_the_friction_angle`); should this test start
/// failing, rapier changed and plain bodies may be trusted for sliding too.
#[test]
fn plain_rigid_body_sliding_friction_is_weaker_than_coulomb() {
    let mu: f64 = 0.5;
    let angle = mu.atan() + 3f64.to_radians();
    let run = box_on_slope(BoxKind::RigidBody, angle, mu, 1.0);
    let ratio = run.mean_friction_ratio / mu;
    println!(
        "plain rigid box on the {:.2} deg slope: mean friction = {ratio:.4} mu N, slid {:.1} mm \
         (Coulomb: {:.1} mm)",
        angle.to_degrees(),
        run.downhill_m * 1e3,
        0.5 * G * (angle.sin() - mu * angle.cos()) * 1e3
    );
    assert!((0.85..0.95).contains(&ratio), "friction along the slope is {ratio} mu N");
}

/// An L-shaped block on a sole-sized base plate (127 x 54 x 10 mm, 0.2 kg)
/// with a 30 x 30 x 300 mm, 1 kg column standing on it at `column_x_m`, resting
/// on flat ground. Returns the world and the body.
fn l_block(column_x_m: f64) -> (PhysicsWorld, RigidBodyHandle) {
    let mut world = world_with_ground(GroundConfig::default());
    let body = world.insert_body("l-block", RigidBodyBuilder::dynamic());
    let plate_half: [f32; 3] = [0.127 / 2.0, 0.054 / 2.0, 0.005];
    world.attach_collider(
        ColliderBuilder::cuboid(plate_half[0], plate_half[1], plate_half[2])
            .translation(Vector::new(0.0, 0.0, plate_half[2]))
            .mass(0.2),
        body,
    );
    world.attach_collider(
        ColliderBuilder::cuboid(0.015, 0.015, 0.15)
            .translation(Vector::new(column_x_m as f32, 0.0, 0.01 + 0.15))
            .mass(1.0),
        body,
    );
    (world, body)
}

/// Tilt of the body's z axis from the world's (rad).
fn tilt_rad(world: &PhysicsWorld, body: RigidBodyHandle) -> f64 {
    let z = world.body_pose(body).unwrap().rotation * Vector3::z();
    z.angle(&Vector3::z())
}

#[test]
fn block_tips_exactly_when_its_com_leaves_the_sole() {
    let edge_x = 0.127 / 2.0;
    let (plate_mass, column_mass) = (0.2, 1.0);
    // Put the whole block's COM 5 mm inside, then 5 mm outside, the sole's front edge.
    for (com_x, should_stand) in [(edge_x - 0.005, true), (edge_x + 0.005, false)] {
        let column_x = com_x * (plate_mass + column_mass) / column_mass;
        let (mut world, body) = l_block(column_x);
        let com = world.body_com_in_world(body).unwrap();
        assert!((com.x - com_x).abs() < 1e-6, "rapier put the COM at x = {}", com.x);
        // The static criterion: the COM's ground projection inside the sole's rectangle.
        let statically_stable = com.x.abs() < edge_x && com.y.abs() < 0.027;
        assert_eq!(statically_stable, should_stand);

        let mut max_tilt: f64 = 0.0;
        run_for(&mut world, 1.5, |w| max_tilt = max_tilt.max(tilt_rad(w, body)));
        let final_tilt = tilt_rad(&world, body);
        println!(
            "L-block, COM {:+.1} mm from the sole edge: max tilt {:.3} deg, final {:.2} deg",
            (com_x - edge_x) * 1e3,
            max_tilt.to_degrees(),
            final_tilt.to_degrees()
        );
        if should_stand {
            // Upright: the soft contact lets it lean by a small fraction of a degree.
            assert!(max_tilt < 0.5f64.to_radians(), "stable block leaned {} deg", max_tilt.to_degrees());
        } else {
            // Tipped: far past any contact compliance (it ends lying on the column's side).
            assert!(final_tilt > 30f64.to_radians(), "unstable block only leaned {} deg", final_tilt.to_degrees());
        }
    }
}

#[test]
fn resting_block_cop_is_its_com_projection() {
    // The same L-block, COM 20 mm behind the front edge: the ground's normal
    // forces must carry its weight and their centre of pressure must sit
    // under its COM (static equilibrium of a rigid body on a plane).
    let (mut world, body) = l_block(0.0635 - 0.020);
    run_for(&mut world, 0.5, |_| {});
    let contacts = world.ground_contacts(body).unwrap();
    let total = total_force_in_world(&contacts);
    let weight = 1.2 * G;
    let cop = center_of_pressure(&contacts).expect("a loaded contact");
    let com = world.body_com_in_world(body).unwrap();
    println!(
        "resting block: {} contact points, vertical force {:.4} N (weight {:.4} N), \
         CoP ({:.2}, {:.2}) mm, COM ({:.2}, {:.2}) mm",
        contacts.len(),
        total.z,
        weight,
        cop.x * 1e3,
        cop.y * 1e3,
        com.x * 1e3,
        com.y * 1e3
    );
    assert!(contacts.iter().all(|c| c.normal_in_world.z > 0.999));
    // 0.5 %: force bookkeeping (impulse / dt summed over substeps) must be exact
    // up to the solver's convergence on a resting contact (and the block's last
    // few micrometres of settling); the horizontal residual is held to the same.
    assert_relative_eq!(total.z, weight, max_relative = 0.005);
    assert!(total.xy().norm() < 5e-3 * weight, "horizontal force {total}");
    // 0.5 mm: the centre of pressure is under the COM.
    assert!((cop.xy() - com.xy()).norm() < 5e-4, "CoP {cop} vs COM {com}");
}

#[test]
fn contact_force_sign_does_not_depend_on_collider_order() {
    // The pair's first collider is whichever rapier picks; build the ground
    // after the box this time.
    let mut world = world_without_ground();
    let body = world.insert_body("box", RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, 0.025)));
    let box_collider = world.attach_collider(ColliderBuilder::cuboid(0.05, 0.05, 0.025).mass(1.0), body);
    let floor = world.insert_body("floor", RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, -0.5)));
    let floor_collider = world.attach_collider(ColliderBuilder::cuboid(1.0, 1.0, 0.5), floor);
    // attach_collider made it a body collider; make it a ground so the box touches it.
    world.rapier_mut().colliders[floor_collider].set_collision_groups(ground_collision_groups());
    run_for(&mut world, 0.3, |_| {});
    let on_box = total_force_in_world(&world.contacts_between(box_collider, floor_collider));
    let on_floor = total_force_in_world(&world.contacts_between(floor_collider, box_collider));
    println!("force on the box {on_box:?} N, on the floor {on_floor:?} N");
    assert_relative_eq!(on_box.z, G, max_relative = 0.005);
    assert_relative_eq!(on_floor, -on_box, epsilon = 1e-9);
}

#[test]
fn pd_servo_steady_state_error_is_load_over_kp() {
    // A 0.5 kg link, COM 100 mm from the hinge, commanded from hanging (0) to
    // horizontal (90 deg): gravity loads the servo with m g d cos(error).
    let (mass, size, d) = (0.5, [0.02, 0.02, 0.2], 0.1);
    let motor = PdMotor { kp_nm_per_rad: 20.0, kd_nm_s_per_rad: 0.5, max_torque_nm: DX117_STALL_TORQUE_NM };
    let target = 90f64.to_radians();
    let mut world = world_without_ground();
    let p = pendulum(&mut world, mass, size, d, Some(motor), 0.0);
    world.set_motor_target(p.joint, target, 0.0, &motor).unwrap();
    let mut max_torque: f64 = 0.0;
    run_for(&mut world, 1.5, |w| {
        let tau = w.motor_torque_estimate_nm(p.joint).unwrap().unwrap();
        max_torque = max_torque.max(tau.abs());
    });

    // Hinge about +y, link hanging along -z: at angle q the COM is at
    // (-d sin q, 0, -d cos q) from the hinge, so gravity's torque about +y is
    // -m g d sin q. Equilibrium: kp (target - q) = m g d sin q, solved by Newton.
    let load = mass * G * d;
    let mut q = target;
    for _ in 0..50 {
        let f = motor.kp_nm_per_rad * (target - q) - load * q.sin();
        let df = -motor.kp_nm_per_rad - load * q.cos();
        q -= f / df;
    }
    let expected_error = target - q;
    let measured_error = target - world.joint_angle_rad(p.joint).unwrap();
    let velocity = world.joint_velocity_rad_per_s(p.joint).unwrap();
    println!(
        "PD servo: steady-state error {:.4} deg, closed form load/kp = {:.4} deg \
         (load {:.4} N m, kp {} N m/rad); residual velocity {:.2e} rad/s; peak torque {:.3} N m",
        measured_error.to_degrees(),
        expected_error.to_degrees(),
        load * q.sin(),
        motor.kp_nm_per_rad,
        velocity,
        max_torque
    );
    // 1 %: the implicit PD law is exact at steady state; f32 and the solver add far less.
    assert_relative_eq!(measured_error, expected_error, max_relative = 0.01);
    assert!(velocity.abs() < 1e-3, "still moving at {velocity} rad/s");
    // The step from 0 to 90 deg saturates the servo at first (kp * pi/2 = 31 N m).
    assert_relative_eq!(max_torque, DX117_STALL_TORQUE_NM, max_relative = 1e-6);
    let final_torque = world.motor_torque_estimate_nm(p.joint).unwrap().unwrap();
    assert_relative_eq!(final_torque, load * q.sin(), max_relative = 0.01);
}

#[test]
fn pd_servo_cannot_hold_a_load_above_its_torque_limit() {
    // A 4 kg link with its COM 100 mm out: 3.92 N m when horizontal, more than
    // the 3.6 N m the servo has. Started horizontal and commanded to stay there,
    // it sags until gravity's torque m g d sin q has dropped to the limit.
    let (mass, size, d) = (4.0, [0.02, 0.02, 0.2], 0.1);
    let motor = PdMotor { kp_nm_per_rad: 20.0, kd_nm_s_per_rad: 0.5, max_torque_nm: DX117_STALL_TORQUE_NM };
    let target = 90f64.to_radians();
    // A saturated servo gives a constant torque, which damps nothing: the link
    // would swing about its equilibrium for ever. Viscous joint damping (which
    // does not move the equilibrium) lets it settle there.
    let mut world = world_without_ground();
    let p = pendulum(&mut world, mass, size, d, Some(motor), 0.5);
    world.set_joint_angles(&[(p.joint, target)]).unwrap();
    world.set_motor_target(p.joint, target, 0.0, &motor).unwrap();
    run_for(&mut world, 2.0, |_| {});

    let load_when_horizontal = mass * G * d;
    assert!(load_when_horizontal > DX117_STALL_TORQUE_NM);
    let sag_limited = (DX117_STALL_TORQUE_NM / load_when_horizontal).asin();
    let q = world.joint_angle_rad(p.joint).unwrap();
    let velocity = world.joint_velocity_rad_per_s(p.joint).unwrap();
    assert!(velocity.abs() < 1e-3, "still moving at {velocity} rad/s");
    let torque = world.motor_torque_estimate_nm(p.joint).unwrap().unwrap();
    println!(
        "overloaded servo: load {:.3} N m > {} N m; settled at {:.3} deg, closed form \
         asin(tau_max / m g d) = {:.3} deg; torque {:.4} N m",
        load_when_horizontal,
        DX117_STALL_TORQUE_NM,
        q.to_degrees(),
        sag_limited.to_degrees(),
        torque
    );
    // The servo is saturated: it pushes with exactly its limit, no more.
    assert_relative_eq!(torque, DX117_STALL_TORQUE_NM, max_relative = 1e-6);
    // And the link hangs where that limit balances gravity (0.2 deg).
    assert!(
        (q - sag_limited).abs() < 0.2f64.to_radians(),
        "settled at {} deg, expected {} deg",
        q.to_degrees(),
        sag_limited.to_degrees()
    );
    // Held well below the target: more than 20 deg of sag, not load/kp = 11 deg.
    assert!(target - q > 20f64.to_radians());
}

/// A scene that exercises contacts, friction and a multibody servo at once.
fn busy_scene() -> (PhysicsWorld, Vec<RigidBodyHandle>) {
    let mut world = world_with_ground(GroundConfig::default());
    let motor = PdMotor { kp_nm_per_rad: 5.0, kd_nm_s_per_rad: 0.1, max_torque_nm: DX117_STALL_TORQUE_NM };
    let p = pendulum(&mut world, 0.5, [0.02, 0.02, 0.2], 0.1, Some(motor), 0.0);
    world.set_motor_target(p.joint, 1.0, 0.0, &motor).unwrap();
    let mut bodies = vec![p.link];
    for i in 0..3 {
        let pose =
            Pose::new(Vector::new(0.3 * i as f32, 0.1, 0.2 + 0.05 * i as f32), Vector::new(0.3, 0.2 * i as f32, 0.1));
        let body = world
            .insert_body(format!("box {i}"), RigidBodyBuilder::dynamic().pose(pose).linvel(Vector::new(0.5, 0.0, 0.0)));
        world.attach_collider(ColliderBuilder::cuboid(0.05, 0.03, 0.02).mass(0.3), body);
        bodies.push(body);
    }
    // A multibody touching the ground too: two welded boxes, thrown sideways.
    let halves: Vec<_> = [0.0f32, 0.06]
        .iter()
        .map(|&y| {
            let body = world.insert_body(
                "welded half",
                RigidBodyBuilder::dynamic().translation(Vector::new(-0.3, y, 0.05)).linvel(Vector::new(0.0, 0.8, 0.0)),
            );
            world.attach_collider(ColliderBuilder::cuboid(0.03, 0.03, 0.02).mass(0.2), body);
            body
        })
        .collect();
    let weld = FixedJointBuilder::new().local_anchor1(Vector::new(0.0, 0.06, 0.0)).build();
    world.rapier_mut().multibody_joints.insert(halves[0], halves[1], weld, true).expect("a new joint");
    bodies.extend(halves);
    (world, bodies)
}

#[test]
fn same_scene_twice_gives_bitwise_identical_poses() {
    let poses = |steps: usize| {
        let (mut world, bodies) = busy_scene();
        for _ in 0..steps {
            world.step().unwrap();
        }
        bodies
            .iter()
            .flat_map(|&b| {
                let pose = *world.rapier().bodies[b].position();
                let q = pose.rotation;
                [pose.translation.x, pose.translation.y, pose.translation.z, q.x, q.y, q.z, q.w]
            })
            .map(f32::to_bits)
            .collect::<Vec<_>>()
    };
    let first = poses(800);
    let second = poses(800);
    assert_eq!(first, second, "two runs of the same scene differ");
    // And the scene did something: the boxes fell and the pendulum swung.
    let (world, bodies) = busy_scene();
    let start = isometry_from_pose(world.rapier().bodies[bodies[1]].position());
    let end_z = f32::from_bits(first[7 + 2]) as f64;
    assert!(start.translation.z - end_z > 0.1, "box 0 did not fall: {} -> {end_z}", start.translation.z);
}

#[test]
fn joint_frames_follow_the_urdf_convention() {
    // A free-floating root (a dynamic body with no parent joint) at some pose,
    // and a two-hinge chain with offsets and tilted axes. After
    // set_joint_angles, every link must sit where URDF forward kinematics
    // puts it: parent_from_child = parent_from_joint * Rot(axis, q) * inverse(child_from_joint).
    let mut world = world_without_ground();
    let world_from_root = Isometry3::new(Vector3::new(0.1, -0.2, 0.5), Vector3::new(0.1, 0.2, 0.3));
    let root = world.insert_body("root", RigidBodyBuilder::dynamic().pose(pose_from_isometry(&world_from_root)));
    world.attach_collider(ColliderBuilder::cuboid(0.05, 0.05, 0.05).mass(1.0), root);
    let specs = [
        RevoluteSpec::new(
            Isometry3::new(Vector3::new(0.0, 0.05, -0.02), Vector3::new(0.0, 0.0, 0.4)),
            Vector3::x_axis(),
        ),
        RevoluteSpec {
            child_from_joint: Isometry3::translation(0.0, 0.0, 0.045),
            ..RevoluteSpec::new(
                Isometry3::new(Vector3::new(0.0, 0.0, -0.091), Vector3::zeros()),
                nalgebra::Unit::new_normalize(Vector3::new(0.0, 1.0, 1.0)),
            )
        },
    ];
    let mut parent = root;
    let mut joints = Vec::new();
    let mut links = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        let link = world.insert_body(format!("link {i}"), RigidBodyBuilder::dynamic());
        world.attach_collider(ColliderBuilder::cuboid(0.02, 0.02, 0.04).mass(0.2), link);
        joints.push(world.insert_revolute(parent, link, spec).unwrap());
        links.push(link);
        parent = link;
    }
    let angles = [0.7, -1.1];
    world.set_joint_angles(&[(joints[0], angles[0]), (joints[1], angles[1])]).unwrap();

    let mut world_from_parent = world_from_root;
    for (i, spec) in specs.iter().enumerate() {
        let joint_rotation = UnitQuaternion::from_axis_angle(&spec.axis_in_joint, angles[i]);
        let world_from_link = world_from_parent
            * spec.parent_from_joint
            * Isometry3::from_parts(Translation3::identity(), joint_rotation)
            * spec.child_from_joint.inverse();
        let simulated = world.body_pose(links[i]).unwrap();
        let position_error = (simulated.translation.vector - world_from_link.translation.vector).norm();
        let angle_error = simulated.rotation.angle_to(&world_from_link.rotation);
        // f32 poses: 1 micrometre and 1 microradian-ish.
        assert!(
            position_error < 2e-6 && angle_error < 5e-6,
            "link {i}: position off by {position_error} m, rotation by {angle_error} rad"
        );
        assert_relative_eq!(world.joint_angle_rad(joints[i]).unwrap(), angles[i], epsilon = 1e-6);
        world_from_parent = world_from_link;
    }
    // The root did not move.
    let root_error = (world.body_pose(root).unwrap().translation.vector - world_from_root.translation.vector).norm();
    assert!(root_error < 1e-6);

    // Free-floating: with no ground, the whole chain's centre of mass falls
    // freely, whatever the links do relative to each other. rapier integrates
    // with symplectic Euler on substeps of h = dt / solver_iterations, which
    // falls 0.5 g t (t + h) in time t, not 0.5 g t^2 (+0.13 % here).
    let total_com = |w: &PhysicsWorld| -> Vector3<f64> {
        let masses = [1.0, 0.2, 0.2];
        let bodies = [root, links[0], links[1]];
        bodies.iter().zip(masses).map(|(&b, m)| w.body_com_in_world(b).unwrap().coords * m).sum::<Vector3<f64>>() / 1.4
    };
    let start = total_com(&world);
    let t = 0.2;
    run_for(&mut world, t, |_| {});
    let fall = start - total_com(&world);
    let h = world.dt_s() / world.config().solver.solver_iterations as f64;
    let expected = 0.5 * G * t * (t + h);
    println!(
        "free-floating chain: COM fell {:.4} mm in {t} s (0.5 g t (t + h) = {:.4} mm, 0.5 g t^2 = {:.4} mm)",
        fall.z * 1e3,
        expected * 1e3,
        0.5 * G * t * t * 1e3
    );
    // 10 micrometres of 196 mm: f32 rounding over 800 substeps.
    assert!((fall.z - expected).abs() < 1e-5, "COM fell {} m", fall.z);
    assert!(fall.xy().norm() < 1e-5, "COM drifted sideways by {}", fall.xy().norm());
}

#[test]
fn free_floating_root_keeps_its_spin() {
    // A free-floating root (1 kg, 100 mm cube) with a small cube hinged below
    // it about the common vertical axis, both spinning at 2 rad/s about z, in
    // free fall. Symmetric about the axis, nothing may slow the spin: no torque
    // acts about the COM, and the root's joint must carry no damping (rapier
    // gives it 0.1 N m s/rad, which would stop this root in ~0.1 s).
    let mut world = world_without_ground();
    let root = world.insert_body("root", RigidBodyBuilder::dynamic());
    world.attach_collider(ColliderBuilder::cuboid(0.05, 0.05, 0.05).mass(1.0), root);
    let child = world.insert_body("child", RigidBodyBuilder::dynamic());
    world.attach_collider(ColliderBuilder::cuboid(0.025, 0.025, 0.025).mass(0.2), child);
    let spec = RevoluteSpec {
        child_from_joint: Isometry3::translation(0.0, 0.0, 0.025),
        ..RevoluteSpec::new(Isometry3::translation(0.0, 0.0, -0.05), Vector3::z_axis())
    };
    let joint = world.insert_revolute(root, child, &spec).unwrap();
    let spin: f32 = 2.0;
    {
        let (multibody, _) = world.rapier_mut().multibody_joints.get_mut(joint).unwrap();
        // The root's free joint: linear then angular velocity, world frame.
        multibody.generalized_velocity_mut()[5] = spin;
    }
    run_for(&mut world, 1.0, |_| {});
    let root_spin = world.body_angvel_in_world(root).unwrap();
    let child_spin = world.body_angvel_in_world(child).unwrap();
    println!("free-floating spin after 1 s: root {root_spin:?}, child {child_spin:?} (start 2 rad/s)");
    // 1e-4 relative: f32 integration of a steady spin.
    assert_relative_eq!(root_spin.z, f64::from(spin), max_relative = 1e-4);
    assert_relative_eq!(child_spin.z, f64::from(spin), max_relative = 1e-4);
    assert!(root_spin.xy().norm() < 1e-4);
}

/// A free-floating root (1 kg) whose centre of mass sits `com_offset_m` along
/// x from its body frame's origin, with a light child hinged on the vertical
/// line through that centre of mass, both spinning about z at 2 rad/s in free
/// fall. Returns the horizontal drift (m) of the whole system's centre of mass
/// after 0.5 s: free fall has no horizontal force, so it must stay put.
fn spinning_root_com_drift(com_offset_m: f64) -> f64 {
    let mut world = world_without_ground();
    let props = rapier3d::dynamics::MassProperties::new(
        Vector::new(com_offset_m as f32, 0.0, 0.0),
        1.0,
        Vector::new(2e-3, 2e-3, 2e-3),
    );
    let root = world.insert_body("root", RigidBodyBuilder::dynamic().additional_mass_properties(props));
    world.attach_collider(ColliderBuilder::cuboid(0.05, 0.05, 0.05).density(0.0), root);
    let child = world.insert_body("child", RigidBodyBuilder::dynamic());
    world.attach_collider(ColliderBuilder::cuboid(0.01, 0.01, 0.01).mass(0.01), child);
    let spec = RevoluteSpec::new(Isometry3::translation(com_offset_m, 0.0, -0.06), Vector3::z_axis());
    let joint = world.insert_revolute(root, child, &spec).unwrap();
    {
        let (multibody, _) = world.rapier_mut().multibody_joints.get_mut(joint).unwrap();
        // The root's free joint: linear then angular velocity.
        multibody.generalized_velocity_mut()[5] = 2.0;
    }
    let com = |w: &PhysicsWorld| -> Vector3<f64> {
        (w.body_com_in_world(root).unwrap().coords * 1.0 + w.body_com_in_world(child).unwrap().coords * 0.01) / 1.01
    };
    run_for(&mut world, 0.01, |_| {});
    let start = com(&world);
    run_for(&mut world, 0.5, |_| {});
    (com(&world) - start).xy().norm()
}

/// Regression guard for a rapier 0.36.1 multibody bug: the free joint of a
/// multibody root integrates the root's pose about its body frame origin,
/// while the multibody's velocities and Jacobians treat the root's linear
/// velocity as that of its centre of mass (the root link's `shift23` is never
/// set). A root whose centre of mass is off its frame origin therefore moves
/// its centre of mass by `omega x r_com` that no force explains. The robot
/// builder puts the torso's body frame on its centre of mass for this reason;
/// should this test start failing, rapier fixed it and the workaround can go.
#[test]
fn multibody_root_with_offset_com_drifts_but_centred_does_not() {
    let offset = spinning_root_com_drift(0.1);
    let centred = spinning_root_com_drift(0.0);
    println!(
        "spinning free-floating root, 2 rad/s, 0.5 s of free fall: horizontal COM drift {:.3} mm with the \
         COM 100 mm off the frame origin, {:.5} mm with the frame on the COM",
        offset * 1e3,
        centred * 1e3
    );
    // Physics: 0. rapier moves the COM round a circle of radius 0.1 m about the
    // frame origin: after 1 rad, a chord of 2 r sin(0.5) = 96 mm.
    assert!(offset > 0.05, "the offset root's COM drifted only {offset} m: has rapier fixed the root integration?");
    // 10 micrometres: f32 rounding.
    assert!(centred < 1e-5, "the centred root's COM drifted {centred} m");
}

/// The floor tilt as the simulation models it: gravity tilted against the flat
/// ground. The multibody box must slide as on the turned ground (and as the
/// closed form, `box_slides_above_the_friction_angle`), and stick below atan(mu).
#[test]
fn tilted_gravity_is_an_incline() {
    let mu: f64 = 0.5;
    let g = biped_sim::gravity_for_floor_tilt(0.3, 1.0);
    assert_relative_eq!(g.norm(), G, max_relative = 1e-12);
    assert_relative_eq!(g.xy().norm(), G * 0.3f64.sin(), max_relative = 1e-12);
    let above = mu.atan() + 3f64.to_radians();
    let by_gravity = box_on_slope_by(Incline::Gravity, BoxKind::Multibody, above, mu, 1.0);
    let by_ground = box_on_slope(BoxKind::Multibody, above, mu, 1.0);
    let expected = 0.5 * G * (above.sin() - mu * above.cos());
    println!(
        "{:.2} deg: slid {:.2} mm (tilted gravity), {:.2} mm (turned ground), closed form {:.2} mm",
        above.to_degrees(),
        by_gravity.downhill_m * 1e3,
        by_ground.downhill_m * 1e3,
        expected * 1e3
    );
    // 3 %, as box_slides_above_the_friction_angle.
    assert_relative_eq!(by_gravity.downhill_m, expected, max_relative = 0.03);
    let stuck = box_on_slope_by(Incline::Gravity, BoxKind::Multibody, mu.atan() - 3f64.to_radians(), mu, 1.0);
    assert!(stuck.downhill_m.abs() < 1e-3, "slid {} mm below the friction angle", stuck.downhill_m * 1e3);
}
