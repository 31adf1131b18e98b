//! A rigid box on the stated sole contact law (`sim/src/sole_contact.rs`) in
//! each engine, for the ladder's contact rungs (issue 21): the same law's
//! forces, computed by the one implementation ([`SoleContactState`]) at the
//! box's four bottom corners, applied as external forces at those points, and
//! the box stepped by
//!
//! * [`Stepper::Reference`]: no engine, a rigid-body integrator of this file's
//!   own (semi-implicit Euler, as both engines integrate: forces to
//!   velocities, then the pose with the new velocities; Euler's equations with
//!   the gyroscopic term), at a step small enough to be the converged
//!   reference (its dt halving says how converged);
//! * [`Stepper::Rapier`]: a [`PhysicsWorld`] with the box and no ground (the
//!   law is the only contact), at the walks' world settings;
//! * `Stepper::Mujoco` (feature `mujoco`): a free body in MuJoCo with the
//!   walks' integrator (`implicitfast`), the forces through `xfrc_applied`.
//!
//! So what differs between the steppers is only the rigid-body integration
//! and how an engine applies a force at a point: exactly what a walk on the
//! law leaves to the engine below the soles.

#![allow(dead_code)] // each test binary uses part of it

use biped_sim::{GRAVITY_M_PER_S2, GroundConfig, PhysicsWorld, SimConfig, SoleContactLaw, SoleContactState};
use nalgebra::{Isometry3, Matrix3, Point3, UnitQuaternion, Vector3};

/// A box (half-extents along its x, y, z; mass) whose bottom face's corners
/// touch a flat ground of friction `mu` by the law.
#[derive(Clone, Copy, Debug)]
pub struct LawBox {
    pub half_m: Vector3<f64>,
    pub mass_kg: f64,
    pub law: SoleContactLaw,
    pub mu: f64,
}

impl LawBox {
    /// Principal inertia about the centre of mass (kg m^2): `m (b^2 + c^2) / 3`, ...
    pub fn inertia(&self) -> Matrix3<f64> {
        let h = self.half_m.component_mul(&self.half_m);
        Matrix3::from_diagonal(&(Vector3::new(h.y + h.z, h.x + h.z, h.x + h.y) * self.mass_kg / 3.0))
    }

    /// The bottom face's corners (box frame).
    pub fn corners(&self) -> [Point3<f64>; 4] {
        let (a, b, c) = (self.half_m.x, self.half_m.y, self.half_m.z);
        [Point3::new(a, b, -c), Point3::new(a, -b, -c), Point3::new(-a, b, -c), Point3::new(-a, -b, -c)]
    }

    /// The law's state for this box.
    pub fn law_state(&self) -> SoleContactState {
        let m_min = biped_sim::sole_contact::least_point_mass_kg(
            self.mass_kg,
            &Point3::origin(),
            &self.inertia(),
            &self.corners(),
        );
        let ground = GroundConfig { friction: self.mu, ..GroundConfig::default() };
        SoleContactState::on_bodies(self.law, ground, vec![(self.corners(), None)], m_min)
    }
}

/// Who steps the box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stepper {
    Reference,
    Rapier,
    #[cfg(feature = "mujoco")]
    Mujoco,
}

impl Stepper {
    /// Every stepper built in: the reference, rapier, MuJoCo with the feature.
    pub fn all() -> Vec<Stepper> {
        #[allow(unused_mut)]
        let mut v = vec![Stepper::Reference, Stepper::Rapier];
        #[cfg(feature = "mujoco")]
        v.push(Stepper::Mujoco);
        v
    }

    pub fn name(&self) -> &'static str {
        match self {
            Stepper::Reference => "reference",
            Stepper::Rapier => "rapier",
            #[cfg(feature = "mujoco")]
            Stepper::Mujoco => "mujoco",
        }
    }
}

/// What a stepper does: the pose now, forces at points for the next step, a step.
trait Steps {
    fn pose(&self) -> Isometry3<f64>;
    fn apply(&mut self, forces: &[(Point3<f64>, Vector3<f64>)]);
    fn step(&mut self);
}

struct Reference {
    pose: Isometry3<f64>,
    v: Vector3<f64>,
    w: Vector3<f64>,
    force: Vector3<f64>,
    torque: Vector3<f64>,
    b: LawBox,
    dt: f64,
}

impl Steps for Reference {
    fn pose(&self) -> Isometry3<f64> {
        self.pose
    }
    fn apply(&mut self, forces: &[(Point3<f64>, Vector3<f64>)]) {
        let com = Point3::from(self.pose.translation.vector);
        self.force = forces.iter().map(|(_, f)| f).sum();
        self.torque = forces.iter().map(|(p, f)| (p - com).cross(f)).sum();
    }
    fn step(&mut self) {
        let r = self.pose.rotation.to_rotation_matrix();
        let i_world = r.matrix() * self.b.inertia() * r.matrix().transpose();
        let inv = i_world.try_inverse().expect("a box has an invertible inertia");
        let gravity = Vector3::new(0.0, 0.0, -GRAVITY_M_PER_S2 * self.b.mass_kg);
        self.v += (self.force + gravity) / self.b.mass_kg * self.dt;
        self.w += inv * (self.torque - self.w.cross(&(i_world * self.w))) * self.dt;
        self.pose.translation.vector += self.v * self.dt;
        self.pose.rotation = UnitQuaternion::from_scaled_axis(self.w * self.dt) * self.pose.rotation;
        self.pose.rotation.renormalize();
    }
}

struct Rapier {
    world: PhysicsWorld,
    body: rapier3d::dynamics::RigidBodyHandle,
}

impl Steps for Rapier {
    fn pose(&self) -> Isometry3<f64> {
        self.world.body_pose(self.body).expect("the box is in the world")
    }
    fn apply(&mut self, forces: &[(Point3<f64>, Vector3<f64>)]) {
        self.world.set_body_forces_at_points(self.body, forces).expect("the box is in the world");
    }
    fn step(&mut self) {
        self.world.step().expect("the box's world steps");
    }
}

fn rapier(b: LawBox, start: Isometry3<f64>, dt: f64) -> Rapier {
    use rapier3d::dynamics::RigidBodyBuilder;
    use rapier3d::geometry::ColliderBuilder;
    let cfg = biped_sim::WorldConfig {
        solver: biped_sim::SolverOptions { dt_s: dt, ..SimConfig::default().solver },
        ground: None,
        ..SimConfig::default().world_config()
    };
    let mut world = PhysicsWorld::new(cfg).expect("a valid world");
    let body =
        world.insert_body("box", RigidBodyBuilder::dynamic().pose(biped_sim::convert::pose_from_isometry(&start)));
    world.attach_collider(
        ColliderBuilder::cuboid(b.half_m.x as f32, b.half_m.y as f32, b.half_m.z as f32).mass(b.mass_kg as f32),
        body,
    );
    Rapier { world, body }
}

#[cfg(feature = "mujoco")]
struct Mujoco {
    model: &'static biped_sim::engine::mujoco::mujoco_rs::prelude::MjModel,
    data: biped_sim::engine::mujoco::mujoco_rs::prelude::MjData<
        &'static biped_sim::engine::mujoco::mujoco_rs::prelude::MjModel,
    >,
}

#[cfg(feature = "mujoco")]
impl Steps for Mujoco {
    fn pose(&self) -> Isometry3<f64> {
        let q = &self.data.qpos()[..7];
        Isometry3::from_parts(
            nalgebra::Translation3::new(q[0], q[1], q[2]),
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[3], q[4], q[5], q[6])),
        )
    }
    fn apply(&mut self, forces: &[(Point3<f64>, Vector3<f64>)]) {
        let x = self.data.xipos()[1];
        let com = Point3::new(x[0], x[1], x[2]);
        let force: Vector3<f64> = forces.iter().map(|(_, f)| f).sum();
        let torque: Vector3<f64> = forces.iter().map(|(p, f)| (p - com).cross(f)).sum();
        let w = &mut self.data.xfrc_applied_mut()[1];
        w[..3].copy_from_slice(force.as_slice());
        w[3..].copy_from_slice(torque.as_slice());
    }
    fn step(&mut self) {
        self.data.step();
    }
}

#[cfg(feature = "mujoco")]
fn mujoco(b: LawBox, start: Isometry3<f64>, dt: f64) -> Mujoco {
    use biped_sim::engine::mujoco::mujoco_rs::prelude::{MjData, MjModel};
    let xml = format!(
        r#"<mujoco><option timestep="{dt}" integrator="implicitfast" gravity="0 0 {g}"/><worldbody>
      <body name="box"><freejoint/>
        <geom type="box" size="{} {} {}" mass="{}" contype="0" conaffinity="0"/></body>
    </worldbody></mujoco>"#,
        b.half_m.x,
        b.half_m.y,
        b.half_m.z,
        b.mass_kg,
        g = -GRAVITY_M_PER_S2
    );
    // The model outlives the run (a test process): leaked, as MjData borrows it.
    let model: &'static MjModel = Box::leak(Box::new(MjModel::from_xml_string(&xml).expect("the box model loads")));
    let mut data = MjData::new(model);
    let q = start.rotation.quaternion();
    let t = start.translation.vector;
    data.qpos_mut()[..7].copy_from_slice(&[t.x, t.y, t.z, q.w, q.i, q.j, q.k]);
    data.forward();
    Mujoco { model, data }
}

/// Runs the box from rest at `start` (world) for `seconds` at step `dt`
/// under the law and the extra forces `extra(t)` at
/// points (world; e.g. a couple), returning the pose after every step (the
/// start first).
pub fn run(
    stepper: Stepper,
    b: LawBox,
    start: Isometry3<f64>,
    dt: f64,
    seconds: f64,
    extra: impl Fn(f64, &Isometry3<f64>) -> Vec<(Point3<f64>, Vector3<f64>)>,
) -> Vec<Isometry3<f64>> {
    let mut s: Box<dyn Steps> = match stepper {
        Stepper::Reference => Box::new(Reference {
            pose: start,
            v: Vector3::zeros(),
            w: Vector3::zeros(),
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            b,
            dt,
        }),
        Stepper::Rapier => Box::new(rapier(b, start, dt)),
        #[cfg(feature = "mujoco")]
        Stepper::Mujoco => Box::new(mujoco(b, start, dt)),
    };
    let mut state = b.law_state();
    let steps = (seconds / dt).round() as usize;
    let mut poses = Vec::with_capacity(steps + 1);
    poses.push(s.pose());
    for n in 0..steps {
        let pose = s.pose();
        let contacts = state.forces_on(&[pose], dt).remove(0);
        let mut forces: Vec<_> = contacts.iter().map(|c| (c.point_in_world, c.force_in_world())).collect();
        forces.extend(extra(n as f64 * dt, &pose));
        s.apply(&forces);
        s.step();
        poses.push(s.pose());
    }
    poses
}
