//! The DX-117 model on a bench: one servo driving one link in rapier, checked
//! against closed forms (the spec's motor law, `../shared/spec/servo-dx117.md`).
//! Each test drives the link exactly as the walk does: the set point advances,
//! [`ServoHinge::aim`] sets the drive for the step, rapier steps.
//!
//! Run with `--nocapture` to see the measured numbers.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use biped_sim::servo::{ControlTable, Dx117, Dx117State, POSITION_UNIT_RAD};
use biped_sim::{Drive, GRAVITY_M_PER_S2, JointDynamics, PhysicsWorld, RevoluteSpec, ServoHinge, WorldConfig};
use nalgebra::{Isometry3, Vector3};
use rapier3d::dynamics::RigidBodyBuilder;
use rapier3d::geometry::ColliderBuilder;
use rapier3d::math::Vector;

const G: f64 = GRAVITY_M_PER_S2;

/// A bench: a fixed base at world (0, 0, 1), a box link on a hinge at the base
/// origin with its centre `d` from the hinge along -z (hanging) or along +x
/// (horizontal, so gravity loads the hinge fully at q = 0), driven by `servo`.
struct Bench {
    world: PhysicsWorld,
    hinge: ServoHinge,
    servo: Dx117,
    state: Dx117State,
    /// The link's inertia about the hinge (kg m^2) and its mass (kg).
    inertia_kg_m2: f64,
}

#[derive(Clone, Copy)]
enum Mount {
    /// Hinge axis y, link hanging: a pendulum.
    Hanging,
    /// Hinge axis y, link horizontal along +x: gravity torque -m g d about +y at q = 0.
    Horizontal,
    /// Hinge axis z (vertical): gravity does no work.
    VerticalAxis,
}

fn bench(servo: Dx117, mount: Mount, mass_kg: f64, d_m: f64) -> Bench {
    let mut world = PhysicsWorld::new(WorldConfig { ground: None, ..WorldConfig::default() }).unwrap();
    let base = world.insert_body("base", RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, 1.0)));
    let (offset, axis) = match mount {
        Mount::Hanging => (Vector3::new(0.0, 0.0, -d_m), Vector3::y_axis()),
        Mount::Horizontal | Mount::VerticalAxis => (Vector3::new(d_m, 0.0, 0.0), Vector3::y_axis()),
    };
    let axis = if matches!(mount, Mount::VerticalAxis) { Vector3::z_axis() } else { axis };
    let link = world.insert_body(
        "link",
        RigidBodyBuilder::dynamic().translation(Vector::new(offset.x as f32, offset.y as f32, (1.0 + offset.z) as f32)),
    );
    let size = 0.02;
    world.attach_collider(
        ColliderBuilder::cuboid((size / 2.0) as f32, (size / 2.0) as f32, (size / 2.0) as f32).mass(mass_kg as f32),
        link,
    );
    let spec = RevoluteSpec {
        child_from_joint: Isometry3::translation(-offset.x, -offset.y, -offset.z),
        ..RevoluteSpec::new(Isometry3::identity(), axis)
    };
    let dynamics = JointDynamics {
        armature_kg_m2: servo.armature_kg_m2,
        damping_nm_s_per_rad: servo.damping_nm_s_per_rad(),
        coulomb_friction_nm: servo.coulomb_friction_nm,
        backlash_rad: servo.backlash_rad,
    };
    let (motor, play) = world.insert_servo_hinge(base, link, &spec, &dynamics, "link").unwrap();
    let hinge = ServoHinge { motor, play, sign: 1.0 };
    let inertia_kg_m2 = mass_kg * (d_m * d_m + size * size / 6.0);
    let state = Dx117State::at(hinge.units(0.0));
    Bench { world, hinge, servo, state, inertia_kg_m2 }
}

impl Bench {
    /// One physics step as the walk takes it.
    fn step(&mut self) {
        let dt = self.world.dt_s();
        self.state.advance(dt);
        self.hinge.aim(&mut self.world, &self.servo, self.state.set_point_units).unwrap();
        self.world.step().unwrap();
    }

    fn run(&mut self, seconds: f64, mut each: impl FnMut(&Bench)) {
        let n = (seconds / self.world.dt_s()).round() as u64;
        for _ in 0..n {
            self.step();
            each(self);
        }
    }

    fn q(&self) -> f64 {
        self.hinge.link_angle_rad(&self.world).unwrap()
    }

    fn qd(&self) -> f64 {
        let motor = self.world.joint_velocity_rad_per_s(self.hinge.motor).unwrap();
        let play = self.hinge.play.map_or(0.0, |p| self.world.joint_velocity_rad_per_s(p).unwrap());
        motor + play
    }

    fn command(&mut self, goal_units: u16, moving_speed: u16) {
        self.state.command(&self.servo.units(), goal_units, moving_speed);
    }
}

/// A frictionless, continuous-position servo without backlash: the motor law alone.
fn ideal_dx117(control: ControlTable, supply_v: f64) -> Dx117 {
    Dx117 {
        supply_v,
        control,
        coulomb_friction_nm: 0.0,
        viscous_friction_nm_s_per_rad: 0.0,
        backlash_rad: 0.0,
        resolution_rad: 0.0,
        ..Dx117::default()
    }
}

const RAMP: ControlTable =
    ControlTable { cw_margin: 1, ccw_margin: 1, cw_slope: 32, ccw_slope: 32, punch: 32, torque_limit: 1023 };

#[test]
fn locked_rotor_torque_is_stall_torque_times_drive_at_the_supply() {
    // A horizontal link loads the hinge with m g d; at rest (no back-EMF) the
    // servo holds it where tau_stall(V) drive(e) = m g d. The expected error
    // from the ramp: e = M + (m g d / tau_s - P) S / (L - P) units. With the
    // set point at 0 the link sags to q = -e (gravity's torque about +y is
    // -m g d at q = 0, up to cos q: the link sags to positive q).
    let (mass, d) = (0.5, 0.1);
    for supply in [14.8, 18.5] {
        let servo = ideal_dx117(RAMP, supply);
        let mut b = bench(servo, Mount::Horizontal, mass, d);
        b.run(2.0, |_| {});
        let q = b.q();
        let load = mass * G * d * q.cos();
        let (p, l) = (servo.punch_fraction(), servo.limit_fraction());
        let expected_units = 1.0 + (load / servo.stall_torque_nm() - p) * 32.0 / (l - p);
        let sag_units = q / POSITION_UNIT_RAD;
        println!(
            "{supply} V: tau_s {:.3} N m, load {load:.4} N m, sag {sag_units:.3} units (closed form {expected_units:.3}), speed {:.1e}",
            servo.stall_torque_nm(),
            b.qd()
        );
        // 1 % of the sag: the step's implicit solve against the static closed form.
        assert_relative_eq!(sag_units, expected_units, max_relative = 0.01);
    }
}

#[test]
fn a_load_above_the_torque_limit_is_not_held() {
    // Torque limit 512 of 1023: L tau_s at 14.8 V = 1.48 N m. A load of 0.95 of
    // that is held on the ramp; 1.05 of it drags the link down until the load,
    // m g d cos q, has fallen to the limit: cos q = 1 / 1.05, q = 17.8 deg.
    let control = ControlTable { torque_limit: 512, ..RAMP };
    let servo = ideal_dx117(control, 14.8);
    let limit_nm = servo.stall_torque_nm() * servo.limit_fraction();
    for (factor, held) in [(0.95, true), (1.05, false)] {
        let d = 0.1;
        let mass = factor * limit_nm / (G * d);
        let mut b = bench(servo, Mount::Horizontal, mass, d);
        b.run(1.0, |_| {});
        let q = b.q();
        let load_nm = mass * G * d * q.cos();
        println!(
            "load {factor:.3} x limit: q {:.2} deg, load there {load_nm:.4} N m, limit {limit_nm:.4} N m",
            q.to_degrees()
        );
        if held {
            // On the ramp: less than its end (31 units past the margin at slope 32).
            assert!(q / POSITION_UNIT_RAD < 1.0 + 32.0, "held load sagged to {:.1} deg", q.to_degrees());
        } else {
            // Past the ramp, where the saturated drive holds exactly the limit.
            assert!(q / POSITION_UNIT_RAD > 1.0 + 32.0, "only {:.1} deg", q.to_degrees());
            assert_relative_eq!(load_nm, limit_nm, max_relative = 0.01);
        }
    }
}

#[test]
fn a_free_link_at_full_drive_reaches_the_no_load_speed() {
    // Hinge axis vertical (no gravity torque), goal 500 units away, no moving
    // speed limit: full drive, tau = tau_s - b omega, steady at omega_no_load.
    let servo = ideal_dx117(RAMP, 14.8);
    let mut b = bench(servo, Mount::VerticalAxis, 0.1, 0.05);
    b.command(1012, 0);
    let mut peak: f64 = 0.0;
    b.run(0.4, |b| peak = peak.max(b.qd()));
    let expected = servo.no_load_speed_rad_s();
    println!(
        "peak speed {peak:.4} rad/s, no-load speed {expected:.4} rad/s (time constant {:.1} ms)",
        1e3 * (servo.armature_kg_m2 + b.inertia_kg_m2) / servo.back_emf_nm_s_per_rad()
    );
    assert_relative_eq!(peak, expected, max_relative = 0.01);
}

#[test]
fn at_half_the_no_load_speed_the_torque_is_half_the_stall_torque() {
    // A viscous load equal to the back-EMF slope: full drive balances at
    // tau_s - b w = b w, w = omega_nl / 2, where the load (= the motor's torque) is b w = tau_s / 2.
    let base = ideal_dx117(RAMP, 14.8);
    let servo = Dx117 { viscous_friction_nm_s_per_rad: base.back_emf_nm_s_per_rad(), ..base };
    let mut b = bench(servo, Mount::VerticalAxis, 0.1, 0.05);
    b.command(1012, 0);
    let mut peak: f64 = 0.0;
    b.run(0.4, |b| peak = peak.max(b.qd()));
    let torque = servo.motor_torque_nm(1.0, peak);
    println!(
        "speed {peak:.4} rad/s (half no-load {:.4}), motor torque {torque:.4} N m (half stall {:.4})",
        0.5 * servo.no_load_speed_rad_s(),
        0.5 * servo.stall_torque_nm()
    );
    assert_relative_eq!(peak, 0.5 * servo.no_load_speed_rad_s(), max_relative = 0.01);
    assert_relative_eq!(torque, 0.5 * servo.stall_torque_nm(), max_relative = 0.01);
}

#[test]
fn no_torque_inside_the_compliance_margin() {
    // Set point 6 units from the link: with a margin of 8 the link stays put,
    // with a margin of 4 it moves to the margin's edge.
    for (margin, moves) in [(8u8, false), (4u8, true)] {
        let control = ControlTable { cw_margin: margin, ccw_margin: margin, ..RAMP };
        let servo = ideal_dx117(control, 14.8);
        let mut b = bench(servo, Mount::VerticalAxis, 0.1, 0.05);
        b.command(512 + 6, 0);
        b.run(0.5, |_| {});
        let moved_units = b.q() / POSITION_UNIT_RAD;
        println!("margin {margin}: moved {moved_units:.3} units");
        if moves {
            // Driven until the error re-enters the margin (2 units moved), then it
            // coasts on undriven, braked by back-EMF alone, and stops with the error
            // inside the margin (nothing drives it back).
            assert!(moved_units >= 6.0 - f64::from(margin) - 1e-6, "margin {margin}: moved only {moved_units} units");
            assert!((6.0 - moved_units).abs() <= f64::from(margin), "stopped outside the margin: {moved_units}");
            assert!(b.qd().abs() < 1e-3, "still moving at {} rad/s", b.qd());
        } else {
            assert!(moved_units.abs() < 1e-6, "margin {margin}: moved {moved_units} units");
        }
    }
}

#[test]
fn a_slope_register_of_40_holds_like_32_and_unlike_64() {
    let sag = |slope: u8| {
        let servo = ideal_dx117(ControlTable { cw_slope: slope, ccw_slope: slope, ..RAMP }, 14.8);
        let mut b = bench(servo, Mount::Horizontal, 0.5, 0.1);
        b.run(2.0, |_| {});
        b.q() / POSITION_UNIT_RAD
    };
    let (s32, s40, s64) = (sag(32), sag(40), sag(64));
    println!("sag: slope 32 {s32:.4}, 40 {s40:.4}, 64 {s64:.4} units");
    assert_relative_eq!(s40, s32, max_relative = 1e-6);
    // The ramp's closed form: e = M + (load / tau_s - P) S / (L - P), so (e64 - 1) = 2 (e32 - 1).
    assert_relative_eq!(s64 - 1.0, 2.0 * (s32 - 1.0), max_relative = 0.01);
}

#[test]
fn backlash_lets_the_link_swing_through_b_and_no_further() {
    // The motor side held at 0 by a stiff spring (not the servo's controller,
    // which senses the link and would drive the motor side across the play);
    // the link, with 2 deg of play, pushed one way and then the other by a
    // torque, travels through the whole play and stops at the stops.
    let b_rad = 2f64.to_radians();
    let servo = Dx117 { backlash_rad: b_rad, ..ideal_dx117(RAMP, 14.8) };
    let mut b = bench(servo, Mount::VerticalAxis, 0.1, 0.05);
    let link = b.world.rapier().bodies.iter().find(|(h, _)| b.world.body_label(*h) == "link").map(|(h, _)| h).unwrap();
    let mut play_range = (f64::INFINITY, f64::NEG_INFINITY);
    let mut motor_range = (f64::INFINITY, f64::NEG_INFINITY);
    let mut rest = Vec::new();
    for torque in [0.05, -0.05, 0.05] {
        // 0.3 s each way.
        for _ in 0..(0.3 / b.world.dt_s()).round() as usize {
            b.world
                .set_drive(b.hinge.motor, &Drive { kp_nm_per_rad: 1e4, max_torque_nm: 100.0, ..Drive::OFF })
                .unwrap();
            b.world.rapier_mut().bodies[link].reset_torques(true);
            b.world.rapier_mut().bodies[link].add_torque(Vector::new(0.0, 0.0, torque as f32), true);
            b.world.step().unwrap();
            let play = b.world.joint_angle_rad(b.hinge.play.unwrap()).unwrap();
            let motor = b.world.joint_angle_rad(b.hinge.motor).unwrap();
            play_range = (play_range.0.min(play), play_range.1.max(play));
            motor_range = (motor_range.0.min(motor), motor_range.1.max(motor));
        }
        rest.push(b.world.joint_angle_rad(b.hinge.play.unwrap()).unwrap());
    }
    let travel = play_range.1 - play_range.0;
    println!(
        "play at rest on the stops {:.4} / {:.4} / {:.4} deg (b/2 = {:.4}); peak travel with the impacts {:.4} deg; motor side moved {:.5} deg",
        rest[0].to_degrees(),
        rest[1].to_degrees(),
        rest[2].to_degrees(),
        (b_rad / 2.0).to_degrees(),
        travel.to_degrees(),
        (motor_range.1 - motor_range.0).to_degrees()
    );
    // Resting on a stop: +-b/2 (rapier's limit constraint holds it to 1 %).
    for (r, sign) in rest.iter().zip([1.0, -1.0, 1.0]) {
        assert_relative_eq!(*r, sign * b_rad / 2.0, max_relative = 0.01);
    }
    // Through the stops only transiently at the impacts: rapier's limits are
    // position-corrected, not rigid (measured 4 % of b at 0.05 N m, 10 % allowed).
    assert!(travel >= b_rad && travel < 1.1 * b_rad, "travel {travel}");
    assert!(motor_range.1 - motor_range.0 < 0.01f64.to_radians());
}

#[test]
fn armature_adds_to_a_pendulums_inertia() {
    // Drive off (margin 254), no friction: a free pendulum whose period is
    // 2 pi sqrt((I + I_a) / (m g d)) for small swings.
    let control = ControlTable { cw_margin: 254, ccw_margin: 254, ..RAMP };
    for armature in [0.0, 0.005, 0.012] {
        let servo = Dx117 { armature_kg_m2: armature, ..ideal_dx117(control, 14.8) };
        let servo = Dx117 { supply_v: 14.8, ..servo };
        // No back-EMF either: the drive is off and this checks inertia alone.
        let servo = Dx117 { stall_torque_at_reference_nm: 1e-9, ..servo };
        let (mass, d) = (0.3, 0.1);
        let mut b = bench(servo, Mount::Hanging, mass, d);
        // Start at 3 deg.
        b.world.set_joint_angles(&[(b.hinge.motor, 3f64.to_radians())]).unwrap();
        let mut samples = Vec::new();
        let mut t = 0.0;
        b.run(3.0, |b| {
            t += b.world.dt_s();
            samples.push((t, b.q()));
        });
        let crossings: Vec<f64> = samples
            .windows(2)
            .filter(|w| w[0].1.signum() != w[1].1.signum())
            .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
            .collect();
        let period = 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        let expected = 2.0 * PI * ((b.inertia_kg_m2 + armature) / (mass * G * d)).sqrt();
        println!("armature {armature}: period {period:.5} s, closed form {expected:.5} s");
        assert_relative_eq!(period, expected, max_relative = 0.01);
    }
}

#[test]
fn goals_change_only_when_a_command_arrives_and_the_set_point_keeps_to_the_moving_speed() {
    use biped_gait::{GaitParams, PlanConfig, plan};
    use biped_model::Robot;
    use biped_sim::{ServoModel, ServoStream, SimConfig, simulate};
    // Goals every 100 ms, 30 ms on the bus; the servos in the air (torso fixed), one step.
    let robot = Robot::thesis();
    let one = PlanConfig { params: GaitParams { steps: 1, ..GaitParams::thesis() }, ..PlanConfig::thesis() };
    let p = plan(&robot, &one).unwrap();
    let (period, latency) = (0.1, 0.03);
    let servo = ServoModel::Dx117 {
        servos: Box::new([Dx117::default(); 12]),
        command_period_s: Some(period),
        latency_s: latency,
    };
    let protocol = biped_sim::Protocol { settle_s: 0.2, hold_s: 0.2, ..Default::default() };
    let cfg = SimConfig {
        protocol,
        physical: biped_sim::PhysicalSetup { servo, ..SimConfig::fixed_torso().physical },
        ..SimConfig::fixed_torso()
    };
    let run = simulate(&robot, &p, &cfg).unwrap();
    let stream = ServoStream::from_plan(&p, Some(period), &[biped_sim::ServoUnits::DX; 12]).unwrap();
    let fastest = stream
        .commands
        .iter()
        .flat_map(|c| c.moving_speed.iter())
        .map(|&v| f64::from(v) * biped_sim::servo::SPEED_UNIT_RAD_S)
        .fold(0.0, f64::max);
    let arrivals: Vec<f64> = stream.commands.iter().map(|c| c.t_s + latency).collect();
    let mut changes = 0;
    for w in run.samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let arrived = arrivals.iter().any(|&t| t > a.t_s + 1e-9 && t <= b.t_s + 1e-9);
        for i in 0..12 {
            if a.q_goal_rad[i] != b.q_goal_rad[i] {
                changes += 1;
                assert!(arrived, "joint {i}: goal changed between {} and {} s with no command arriving", a.t_s, b.t_s);
            }
            let moved = (b.q_set_point_rad[i] - a.q_set_point_rad[i]).abs();
            assert!(
                moved <= fastest * (b.t_s - a.t_s) + 1e-9,
                "joint {i}: set point moved {moved} rad in {} s, faster than {fastest} rad/s",
                b.t_s - a.t_s
            );
        }
    }
    println!("{changes} goal changes over {} commands", stream.commands.len());
    assert!(changes > 20, "the goals hardly changed: {changes}");
}
