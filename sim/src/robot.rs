//! The biped as a rapier multibody, built from the same [`Robot`] the planner uses.
//!
//! Why not `rapier3d-urdf`: it ignores the joints' effort limits (the servo's
//! 3.6 N m is the point of the experiment), resets every multibody joint to
//! q = 0 (the walk starts knee-bent), lets every collider take part in every
//! collision (here the links only touch the ground), and would parse the URDF
//! a second time, next to `biped-model`'s validated reading of it. Building from
//! the [`Robot`] guarantees physics and planner see the same robot.
//!
//! The multibody: the torso is the root (a free-floating dynamic body, or a
//! fixed one for [`Base::FixedInAir`]); each leg is a chain of six revolute
//! joints in thesis order, one rigid body per URDF link, whose body frame is the
//! URDF link frame. The sole link is fixed to the foot, so it is not a body of
//! its own: its collision box (and its mass, if it has one) goes onto the foot
//! body through the sole joint's offset.
//!
//! Mass properties come from the URDF's `<inertial>` ([`LinkInertial`]):
//! mass, centre of mass and the inertia tensor about it, turned into principal
//! axes ([`mass_properties_from_inertial`]). Colliders have density 0, so they
//! add no mass.
//!
//! Contact geometry: the two sole boxes. The thigh, shin and upper-body boxes
//! are colliders too, so that a falling robot lands on them; none of them touch
//! each other (collision groups: the ground only), and any of them touching the
//! ground counts as a fall.

use biped_model::{LegJoints, LinkInertial, Robot, Shape, Side};
use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d::dynamics::{MassProperties, MultibodyJointHandle, RigidBodyBuilder, RigidBodyHandle};
use rapier3d::geometry::{ColliderBuilder, ColliderHandle, InteractionGroups, SharedShape};

use crate::convert::{mass_properties_from_inertial, pose_from_isometry};
use crate::{JointDynamics, PdMotor, PhysicsWorld, RevoluteSpec, SimError};

/// How the torso is held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Base {
    /// Free-floating (6 DOF): the robot stands and walks on the ground.
    Floating,
    /// Fixed in the world, the soles `lift_m` above the ground: the legs move
    /// in the air (for checking the servo tracking alone).
    FixedInAir {
        /// Height of the lowest sole corner above the ground plane (m).
        lift_m: f64,
    },
}

/// What [`build_robot`] needs besides the robot.
#[derive(Clone, Debug, PartialEq)]
pub struct BuildOptions {
    /// Free-floating or fixed torso.
    pub base: Base,
    /// The torso frame (UKKS) in the world.
    pub world_from_torso: Isometry3<f64>,
    /// Starting joint angles, left and right leg (rad).
    pub q: [LegJoints; 2],
    /// The servo of every joint (gains and torque limit).
    pub motors: [[PdMotor; 6]; 2],
    /// Scale of the torso's mass and inertia (1 = the URDF's).
    pub torso_mass_scale: f64,
    /// Friction coefficient of each sole (left, right), `None` = the ground's.
    /// A contact's coefficient is the lower of the sole's and the ground's.
    pub sole_friction: [Option<f64>; 2],
    /// Whether the URDF joint limits act as mechanical stops.
    pub joint_limits: bool,
    /// Motor-side dynamics per joint (left, right; thesis order).
    pub dynamics: [[JointDynamics; 6]; 2],
    /// Whether the soles touch the ground through rapier's solver (`false`:
    /// the sole colliders are left out of the solver, for the stated contact
    /// law's forces, [`crate::sole_contact`]).
    pub native_sole_contact: bool,
}

/// Handles of the simulated robot in a [`PhysicsWorld`].
#[derive(Clone, Debug)]
pub struct SimRobot {
    /// The torso (root) body. Its frame is NOT UKKS but UKKS moved to the
    /// torso's centre of mass (see [`build_robot`]); use [`Self::world_from_ukks`].
    pub torso: RigidBodyHandle,
    /// The torso body's frame from UKKS: a pure translation by minus the
    /// torso's centre of mass.
    pub torso_body_from_ukks: Isometry3<f64>,
    /// Link bodies per leg (left, right), by role as the model's `Leg::links`
    /// (hip roll link first); the foot is [`Self::foot`].
    pub links: [[RigidBodyHandle; 6]; 2],
    /// Per leg, the role of the foot link ([`biped_model::Leg::foot_index`]).
    pub foot_index: [usize; 2],
    /// The revolute joints per leg, thesis order: the motor side of each
    /// servo (the hinge its motor drives).
    pub joints: [[MultibodyJointHandle; 6]; 2],
    /// The free-play hinges between the motor side and the link (stops at
    /// `+-backlash/2`), for joints with backlash. A joint's angle is the
    /// motor side's plus its play's.
    pub play: [[Option<MultibodyJointHandle>; 6]; 2],
    /// The servo of each joint.
    pub motors: [[PdMotor; 6]; 2],
    /// Sole colliders (left, right).
    pub soles: [ColliderHandle; 2],
    /// Colliders whose ground contact is a fall, with their names.
    pub fall_colliders: Vec<(String, ColliderHandle)>,
    /// Every body with its mass (kg), torso first, for the whole-robot centre of mass.
    pub bodies: Vec<(RigidBodyHandle, f64)>,
    /// Total simulated mass (kg).
    pub total_mass_kg: f64,
}

impl SimRobot {
    /// The torso's UKKS frame in the world.
    pub fn world_from_ukks(&self, world: &PhysicsWorld) -> Result<Isometry3<f64>, SimError> {
        Ok(world.body_pose(self.torso)? * self.torso_body_from_ukks)
    }

    /// A joint's angle (rad): the motor side's hinge plus its free play, if any.
    pub fn joint_angle_rad(&self, world: &PhysicsWorld, side: Side, k: usize) -> Result<f64, SimError> {
        let s = side.index();
        let play = match self.play[s][k] {
            Some(p) => world.joint_angle_rad(p)?,
            None => 0.0,
        };
        Ok(world.joint_angle_rad(self.joints[s][k])? + play)
    }

    /// A joint's angular velocity (rad/s): the motor side's plus its free play's.
    pub fn joint_velocity_rad_per_s(&self, world: &PhysicsWorld, side: Side, k: usize) -> Result<f64, SimError> {
        let s = side.index();
        let play = match self.play[s][k] {
            Some(p) => world.joint_velocity_rad_per_s(p)?,
            None => 0.0,
        };
        Ok(world.joint_velocity_rad_per_s(self.joints[s][k])? + play)
    }

    /// The foot body of a leg.
    pub fn foot(&self, side: Side) -> RigidBodyHandle {
        self.links[side.index()][self.foot_index[side.index()]]
    }
}

/// The parry shape and its pose in the link frame (parry's cylinders are along
/// y, URDF's along z).
fn collider_shape(shape: &Shape, link_from_shape: &Isometry3<f64>) -> (SharedShape, Isometry3<f64>) {
    match *shape {
        Shape::Box { size } => {
            (SharedShape::cuboid((size.x / 2.0) as f32, (size.y / 2.0) as f32, (size.z / 2.0) as f32), *link_from_shape)
        }
        Shape::Cylinder { radius, length } => (
            SharedShape::cylinder((length / 2.0) as f32, radius as f32),
            link_from_shape * Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2),
        ),
        Shape::Sphere { radius } => (SharedShape::ball(radius as f32), *link_from_shape),
    }
}

fn link_mass_properties(link: &LinkInertial, scale: f64) -> MassProperties {
    mass_properties_from_inertial(link.mass * scale, &link.com, &(link.inertia * scale))
}

/// Attaches the link's collision elements to `body` (placed by `body_from_link`),
/// massless, ground-only; returns their handles.
fn attach_collisions(
    world: &mut PhysicsWorld,
    link: &LinkInertial,
    body: RigidBodyHandle,
    body_from_link: &Isometry3<f64>,
) -> Result<Vec<ColliderHandle>, SimError> {
    link.collisions
        .iter()
        .map(|g| {
            let (shape, link_from_shape) = collider_shape(&g.shape, &g.link_from_shape);
            let pose = body_from_link * link_from_shape;
            Ok(world
                .attach_collider(ColliderBuilder::new(shape).position(pose_from_isometry(&pose)).density(0.0), body))
        })
        .collect()
}

/// Builds the robot in `world` at the given pose and joint angles, servos
/// holding those angles.
///
/// The torso body's frame sits at the torso's centre of mass (UKKS orientation),
/// not at the UKKS origin: rapier 0.36.1 integrates a free-floating multibody
/// root about its frame origin while its dynamics treat the root's linear
/// velocity as that of its centre of mass (the root link's `shift23` is never
/// set), so a root whose centre of mass is off its frame origin drifts by
/// `omega x r_com` (for this torso, 111 mm above UKKS: a stance foot slid
/// ~25 mm/s while the robot rocked at 0.2 rad/s). With the frame on the centre
/// of mass the two agree. `tests/physics_closed_form.rs` guards the rapier
/// behaviour.
pub fn build_robot(world: &mut PhysicsWorld, robot: &Robot, options: &BuildOptions) -> Result<SimRobot, SimError> {
    let torso_body_from_ukks = Isometry3::translation(-robot.torso.com.x, -robot.torso.com.y, -robot.torso.com.z);
    let pose = pose_from_isometry(&(options.world_from_torso * torso_body_from_ukks.inverse()));
    let torso_link = LinkInertial { com: Point3::origin(), ..robot.torso.clone() };
    let torso_props = link_mass_properties(&torso_link, options.torso_mass_scale);
    let torso_builder = match options.base {
        Base::Floating => RigidBodyBuilder::dynamic(),
        Base::FixedInAir { .. } => RigidBodyBuilder::fixed(),
    };
    let torso =
        world.insert_body(robot.torso.name.clone(), torso_builder.pose(pose).additional_mass_properties(torso_props));
    let mut bodies = vec![(torso, robot.torso.mass * options.torso_mass_scale)];
    let mut fall_colliders = Vec::new();
    for c in attach_collisions(world, &robot.torso, torso, &torso_body_from_ukks)? {
        fall_colliders.push((robot.torso.name.clone(), c));
    }

    let mut links = [[torso; 6]; 2];
    let mut joints = [[None; 6]; 2];
    let mut play = [[None; 6]; 2];
    let mut soles = Vec::with_capacity(2);
    for side in Side::BOTH {
        let s = side.index();
        let leg = robot.leg(side);
        let mut parent = torso;
        // Along the chain, torso to foot (the arrays are by role, thesis order).
        for (i, &k) in leg.chain.iter().enumerate() {
            let link = &leg.links[k];
            let mut props = link_mass_properties(link, 1.0);
            let mut mass = link.mass;
            if i == 5 && leg.sole.mass > 0.0 {
                props += link_mass_properties(&leg.sole, 1.0).transform_by(&pose_from_isometry(&leg.ankle_from_foot));
                mass += leg.sole.mass;
            }
            let body = world.insert_body(
                link.name.clone(),
                RigidBodyBuilder::dynamic().pose(pose).additional_mass_properties(props),
            );
            bodies.push((body, mass));
            // Every collider but the soles: touching the ground with it is a fall.
            for c in attach_collisions(world, link, body, &Isometry3::identity())? {
                fall_colliders.push((link.name.clone(), c));
            }
            if i == 5 {
                let sole = attach_collisions(world, &leg.sole, body, &leg.ankle_from_foot)?;
                let &[sole] = sole.as_slice() else {
                    // biped-model guarantees a first collision box on the sole link.
                    return Err(SimError::InvalidRobot {
                        link: leg.sole.name.clone(),
                        reason: "the sole link must have exactly one collision box",
                    });
                };
                if let Some(mu) = options.sole_friction[s] {
                    world.rapier_mut().colliders[sole].set_friction(mu as f32);
                }
                if !options.native_sole_contact {
                    world.rapier_mut().colliders[sole].set_solver_groups(InteractionGroups::none());
                }
                soles.push(sole);
            }
            let j = &leg.joints[k];
            let parent_from_joint =
                if i == 0 { torso_body_from_ukks * j.parent_from_joint } else { j.parent_from_joint };
            let spec = RevoluteSpec {
                motor: Some(options.motors[s][k]),
                limits_rad: options.joint_limits.then_some([j.lower, j.upper]),
                ..RevoluteSpec::new(parent_from_joint, j.axis)
            };
            let (motor_joint, play_joint) =
                world.insert_servo_hinge(parent, body, &spec, &options.dynamics[s][k], &link.name)?;
            play[s][k] = play_joint;
            joints[s][k] = Some(motor_joint);
            links[s][k] = body;
            parent = body;
        }
    }
    let joints: [[MultibodyJointHandle; 6]; 2] = joints.map(|j| j.map(|h| h.expect("every role is on the chain")));
    let angles: Vec<(MultibodyJointHandle, f64)> =
        (0..2).flat_map(|s| (0..6).map(move |k| (joints[s][k], options.q[s][k]))).collect();
    world.set_joint_angles(&angles)?;
    for s in 0..2 {
        for k in 0..6 {
            // After every insertion: rapier merges multibodies as links are added.
            let d = options.dynamics[s][k];
            world.set_joint_dynamics(joints[s][k], d.armature_kg_m2, d.damping_nm_s_per_rad, d.coulomb_friction_nm)?;
            world.set_motor_target(joints[s][k], options.q[s][k], 0.0, &options.motors[s][k])?;
        }
    }
    // rapier computes a body's world mass properties at the first step; do it
    // now, so that the centre of mass is right before any step.
    let rapier = world.rapier_mut();
    for &(body, _) in &bodies {
        rapier.bodies[body].recompute_mass_properties_from_colliders(&rapier.colliders);
    }
    let total_mass_kg = bodies.iter().map(|(_, m)| m).sum();
    Ok(SimRobot {
        torso,
        torso_body_from_ukks,
        links,
        foot_index: [robot.leg(Side::Left).foot_index(), robot.leg(Side::Right).foot_index()],
        joints,
        play,
        motors: options.motors,
        soles: [soles[0], soles[1]],
        fall_colliders,
        bodies,
        total_mass_kg,
    })
}

/// The lowest sole-corner height in UKKS for the given joint angles (m): the
/// torso must be this far above the ground for both soles to touch it.
pub fn lowest_sole_corner_in_ukks(robot: &Robot, q: &[LegJoints; 2]) -> f64 {
    Side::BOTH
        .iter()
        .flat_map(|&side| robot.sole_corners_in_ukks(side, &q[side.index()]))
        .map(|p: Point3<f64>| p.z)
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn sole_collider_is_the_model_rectangle() {
        // The parry cuboid built for the sole must be the rectangle the model derives
        // from the same URDF box (Table 5.4: 127 x 54 mm), bottom face on the sole plane.
        let robot = Robot::thesis();
        for side in Side::BOTH {
            let leg = robot.leg(side);
            let g = &leg.sole.collisions[0];
            let (shape, pose) = collider_shape(&g.shape, &g.link_from_shape);
            let half = shape.as_cuboid().expect("the sole is a box").half_extents;
            let c = leg.sole_corners;
            assert_relative_eq!(2.0 * half.x as f64, c[0].x - c[2].x, epsilon = 1e-6);
            assert_relative_eq!(2.0 * half.y as f64, c[1].y - c[0].y, epsilon = 1e-6);
            assert_relative_eq!(pose.translation.z - half.z as f64, leg.sole_z, epsilon = 1e-6);
        }
    }
}
