//! Revolute multibody joints with a PD position servo: building them, setting
//! and reading joint angles, and commanding targets.
//!
//! A robot is a rapier *multibody* (reduced coordinates): its root is a dynamic
//! rigid body with no parent joint (free-floating, 6 DOF) or a fixed body (a
//! pinned base), and every other link is joined to its parent by one
//! [`MultibodyJointSet::insert`](rapier3d::dynamics::MultibodyJointSet::insert).
//! The joint angles are state of the multibody, not of the bodies: they are set
//! with [`PhysicsWorld::set_joint_angles`] (rapier's URDF loader leaves them at 0).

use nalgebra::{Isometry3, Unit, Vector3};
use rapier3d::dynamics::{
    GenericJoint, GenericJointBuilder, JointAxesMask, JointAxis, MassProperties, MotorModel, Multibody,
    MultibodyJointHandle, RigidBodyBuilder, RigidBodyHandle,
};
use rapier3d::math::{Pose, Rotation, Vector};

use crate::actuation::Drive;
use crate::convert::{pose_from_isometry, vector_from_na};
use crate::{PhysicsWorld, SimError};

/// Stall torque of the thesis robot's Dynamixel DX-117 servos (N m), the
/// default actuator torque limit: the model crate's constant (declared once).
pub use biped_model::thesis::DX117_STALL_TORQUE_NM;

/// Index of the revolute angle in `MultibodyJoint::coords()` (the free
/// angular axis is the joint frame's local x, coordinate 3 of `[x y z rx ry rz]`).
const REVOLUTE_COORD: usize = 3;

/// Gains and torque limit of a PD position servo on a revolute joint (rapier's
/// [`MotorModel::ForceBased`], so the gains are real N m/rad and N m s/rad).
///
/// Per solver substep `h` rapier solves the motor implicitly:
///
/// ```text
/// tau = clamp(kp * (q_target - q_next) + kd * (qdot_target - qdot_next), -max, +max)
/// q_next = q + h * qdot_next
/// ```
///
/// which is the textbook PD law evaluated at the end of the substep
/// (unconditionally stable for any gains).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdMotor {
    /// Stiffness (N m/rad).
    pub kp_nm_per_rad: f64,
    /// Damping (N m s/rad).
    pub kd_nm_s_per_rad: f64,
    /// Torque limit (N m), applied symmetrically.
    pub max_torque_nm: f64,
}

impl PdMotor {
    /// The torque this servo commands for a given state, before and after the
    /// limit: `(unclamped, clamped)`. This is the law rapier applies (see the
    /// type's docs); rapier does not report multibody motor impulses, so this is
    /// how applied torques are estimated (from the state after a step).
    pub fn torque_nm(&self, target_rad: f64, target_vel_rad_per_s: f64, q_rad: f64, qdot_rad_per_s: f64) -> (f64, f64) {
        let tau =
            self.kp_nm_per_rad * (target_rad - q_rad) + self.kd_nm_s_per_rad * (target_vel_rad_per_s - qdot_rad_per_s);
        (tau, tau.clamp(-self.max_torque_nm, self.max_torque_nm))
    }
}

/// The motor side of one joint's servo beyond its drive (the DX-117 model):
/// zero for the idealised PD servo.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointDynamics {
    /// Reflected rotor inertia on the motor side (kg m^2).
    pub armature_kg_m2: f64,
    /// Viscous torque on the motor side's speed (N m s/rad): back-EMF plus gear friction.
    pub damping_nm_s_per_rad: f64,
    /// Coulomb gear friction (N m).
    pub coulomb_friction_nm: f64,
    /// Free play between motor and link, full width (rad); 0 = none.
    pub backlash_rad: f64,
}

/// Mass (kg) of the small body between a servo's motor side and its link when
/// the joint has backlash: rapier needs a body between the two hinges; 0.1 g
/// with a 1e-9 kg m^2 inertia is 0.04 % of the robot per joint, left out of
/// the centre of mass.
pub const BACKLASH_BODY_MASS_KG: f64 = 1e-4;

/// A revolute (hinge) joint between a parent and a child body, in the URDF
/// way: a joint frame fixed in each body, coincident at angle 0, and an axis in
/// the joint frame. A positive angle turns the child about the axis by the right-hand rule.
///
/// `parent_from_child(q) = parent_from_joint * Rot(axis, q) * inverse(child_from_joint)`.
#[derive(Clone, Debug, PartialEq)]
pub struct RevoluteSpec {
    /// The joint frame in the parent body's frame (URDF `<origin>`).
    pub parent_from_joint: Isometry3<f64>,
    /// The joint frame in the child body's frame (identity for URDF, whose
    /// child link frame is the joint frame).
    pub child_from_joint: Isometry3<f64>,
    /// Rotation axis in the joint frame (URDF `<axis>`).
    pub axis_in_joint: Unit<Vector3<f64>>,
    /// The position servo, or `None` for a free hinge.
    pub motor: Option<PdMotor>,
    /// Angle limits `[min, max]` (rad), or `None`.
    pub limits_rad: Option<[f64; 2]>,
    /// Viscous joint damping (N m s/rad). rapier gives every multibody hinge a
    /// default damping of 0.1 N m s/rad, which is large for links of a few
    /// hundred grams; [`PhysicsWorld::insert_revolute`] replaces it by this value.
    pub damping_nm_s_per_rad: f64,
}

impl RevoluteSpec {
    /// A free, undamped hinge about `axis_in_joint` at `parent_from_joint`, with
    /// the child's frame on the joint frame.
    pub fn new(parent_from_joint: Isometry3<f64>, axis_in_joint: Unit<Vector3<f64>>) -> Self {
        Self {
            parent_from_joint,
            child_from_joint: Isometry3::identity(),
            axis_in_joint,
            motor: None,
            limits_rad: None,
            damping_nm_s_per_rad: 0.0,
        }
    }

    /// The rapier joint. rapier's revolute joint turns about the local x axis of
    /// its two frames, so each frame is the joint frame rotated to take x onto
    /// the axis.
    pub fn to_rapier(&self) -> GenericJoint {
        let x_to_axis = Pose::from_rotation(Rotation::from_rotation_arc(
            Vector::X,
            vector_from_na(&self.axis_in_joint).normalize(),
        ));
        let mut builder = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
            .local_frame1(pose_from_isometry(&self.parent_from_joint) * x_to_axis)
            .local_frame2(pose_from_isometry(&self.child_from_joint) * x_to_axis)
            .contacts_enabled(false);
        if let Some(motor) = &self.motor {
            builder = builder
                .motor_model(JointAxis::AngX, MotorModel::ForceBased)
                .motor_position(JointAxis::AngX, 0.0, motor.kp_nm_per_rad as f32, motor.kd_nm_s_per_rad as f32)
                .motor_max_force(JointAxis::AngX, motor.max_torque_nm as f32);
        }
        if let Some([min, max]) = self.limits_rad {
            builder = builder.limits(JointAxis::AngX, [min as f32, max as f32]);
        }
        builder.build()
    }
}

impl PhysicsWorld {
    /// Joins `child` to `parent` with a revolute multibody joint (the child
    /// must not have a parent yet), and sets its damping to the spec's. The
    /// multibody's root joint (free-floating or fixed) is left undamped.
    pub fn insert_revolute(
        &mut self,
        parent: RigidBodyHandle,
        child: RigidBodyHandle,
        spec: &RevoluteSpec,
    ) -> Result<MultibodyJointHandle, SimError> {
        self.rigid_body(parent)?;
        self.rigid_body(child)?;
        let handle =
            self.rapier_mut().multibody_joints.insert(parent, child, spec.to_rapier(), true).ok_or_else(|| {
                SimError::InvalidMultibodyJoint {
                    parent: self.body_label(parent),
                    child: self.body_label(child),
                    reason: "the child already has a parent joint, or the joint closes a loop",
                }
            })?;
        let (_, dof) = self.revolute_dof(handle)?;
        let (multibody, _) = self.multibody_mut(handle)?;
        // rapier also damps the angular DOFs of a free-floating root's 6-DOF
        // joint by 0.1 N m s/rad: a drag torque on the torso that no real
        // robot feels.
        let root_ndofs = multibody.root().joint.ndofs();
        let damping = multibody.damping_mut();
        damping.rows_mut(0, root_ndofs).fill(0.0);
        damping[dof] = spec.damping_nm_s_per_rad as f32;
        Ok(handle)
    }

    fn multibody(&self, joint: MultibodyJointHandle) -> Result<(&Multibody, usize), SimError> {
        self.rapier().multibody_joints.get(joint).ok_or_else(|| SimError::UnknownJoint { joint: format!("{joint:?}") })
    }

    fn multibody_mut(&mut self, joint: MultibodyJointHandle) -> Result<(&mut Multibody, usize), SimError> {
        self.rapier_mut()
            .multibody_joints
            .get_mut(joint)
            .ok_or_else(|| SimError::UnknownJoint { joint: format!("{joint:?}") })
    }

    /// `(link id, index of its degree of freedom in the generalized vectors)`
    /// of a revolute joint; an error for any other kind of joint.
    fn revolute_dof(&self, joint: MultibodyJointHandle) -> Result<(usize, usize), SimError> {
        let (multibody, link_id) = self.multibody(joint)?;
        let link = multibody.link(link_id).expect("link id from rapier");
        let ndofs = link.joint.ndofs();
        if ndofs != 1 || link.joint.data.locked_axes != JointAxesMask::LOCKED_REVOLUTE_AXES {
            return Err(SimError::NotRevolute { joint: self.body_label(link.rigid_body_handle()), ndofs });
        }
        Ok((link_id, link.assembly_id()))
    }

    /// The angle of a revolute joint (rad), unwrapped (it counts whole turns).
    pub fn joint_angle_rad(&self, joint: MultibodyJointHandle) -> Result<f64, SimError> {
        let (link_id, _) = self.revolute_dof(joint)?;
        let (multibody, _) = self.multibody(joint)?;
        let link = multibody.link(link_id).expect("link id from rapier");
        Ok(f64::from(link.joint.coords()[REVOLUTE_COORD]))
    }

    /// The angular velocity of a revolute joint (rad/s).
    pub fn joint_velocity_rad_per_s(&self, joint: MultibodyJointHandle) -> Result<f64, SimError> {
        let (_, dof) = self.revolute_dof(joint)?;
        let (multibody, _) = self.multibody(joint)?;
        Ok(f64::from(multibody.generalized_velocity()[dof]))
    }

    /// Sets the angles of revolute joints (rad) and zeroes their velocities,
    /// then moves the link bodies to match (forward kinematics from the root
    /// body's current pose). This is how a starting configuration is set;
    /// servo targets are not changed (see [`Self::set_motor_target`]).
    pub fn set_joint_angles(&mut self, angles: &[(MultibodyJointHandle, f64)]) -> Result<(), SimError> {
        let mut touched = Vec::new();
        for &(joint, q_rad) in angles {
            let (link_id, dof) = self.revolute_dof(joint)?;
            let (multibody, _) = self.multibody_mut(joint)?;
            let current = multibody.link(link_id).expect("link id from rapier").joint.coords()[REVOLUTE_COORD];
            let mut displacement = vec![0.0; multibody.ndofs()];
            displacement[dof] = q_rad as f32 - current;
            multibody.apply_displacements(&displacement);
            multibody.generalized_velocity_mut()[dof] = 0.0;
            touched.push(joint);
        }
        let rapier = self.rapier_mut();
        for joint in touched {
            let (multibody, _) = rapier.multibody_joints.get_mut(joint).expect("checked above");
            multibody.forward_kinematics(&rapier.bodies, true);
            multibody.update_rigid_bodies(&mut rapier.bodies, true);
        }
        Ok(())
    }

    /// Commands a revolute joint's servo: target angle (rad) and velocity
    /// (rad/s), with these gains (a joint built without a motor gets one):
    /// [`Self::set_drive`] with [`Drive::pd`].
    pub fn set_motor_target(
        &mut self,
        joint: MultibodyJointHandle,
        target_rad: f64,
        target_vel_rad_per_s: f64,
        motor: &PdMotor,
    ) -> Result<(), SimError> {
        self.set_drive(joint, &Drive::pd(motor, target_rad, target_vel_rad_per_s))
    }

    /// Aims a revolute joint's motor for the next step: the clamped PD law of
    /// [`Drive`], solved implicitly per substep by rapier's ForceBased motor
    /// ([`Drive::OFF`] switches it off).
    pub fn set_drive(&mut self, joint: MultibodyJointHandle, drive: &Drive) -> Result<(), SimError> {
        let (link_id, _) = self.revolute_dof(joint)?;
        let (multibody, _) = self.multibody_mut(joint)?;
        let data = &mut multibody.link_mut(link_id).expect("link id from rapier").joint.data;
        data.set_motor_model(JointAxis::AngX, MotorModel::ForceBased)
            .set_motor(
                JointAxis::AngX,
                drive.target_rad as f32,
                drive.velocity_rad_per_s as f32,
                drive.kp_nm_per_rad as f32,
                drive.kd_nm_s_per_rad as f32,
            )
            .set_motor_max_force(JointAxis::AngX, drive.max_torque_nm as f32);
        Ok(())
    }

    /// Joins `child` to `parent` by a servo's hinge: the motor side (`spec`,
    /// with its motor and limits) and, when `dynamics` has backlash, a free
    /// play between motor side and link — a second hinge about the same axis,
    /// with stops at `+-backlash/2`, through a small body
    /// ([`BACKLASH_BODY_MASS_KG`], labelled `<label>_backlash`). Sets the motor
    /// side's armature, damping and Coulomb friction. Returns the motor-side
    /// hinge and the play hinge.
    pub fn insert_servo_hinge(
        &mut self,
        parent: RigidBodyHandle,
        child: RigidBodyHandle,
        spec: &RevoluteSpec,
        dynamics: &JointDynamics,
        label: &str,
    ) -> Result<(MultibodyJointHandle, Option<MultibodyJointHandle>), SimError> {
        let (motor, play) = if dynamics.backlash_rad > 0.0 {
            let pose = self.body_pose(child)?;
            let tiny = MassProperties::new(Vector::ZERO, BACKLASH_BODY_MASS_KG as f32, Vector::splat(1e-9));
            let between = self.insert_body(
                format!("{label}_backlash"),
                RigidBodyBuilder::dynamic().pose(pose_from_isometry(&pose)).additional_mass_properties(tiny),
            );
            let motor = self.insert_revolute(parent, between, spec)?;
            let half = 0.5 * dynamics.backlash_rad;
            // The small body sits where the child does, so the joint frame is
            // `child_from_joint` in both.
            let play_spec = RevoluteSpec {
                child_from_joint: spec.child_from_joint,
                limits_rad: Some([-half, half]),
                ..RevoluteSpec::new(spec.child_from_joint, spec.axis_in_joint)
            };
            (motor, Some(self.insert_revolute(between, child, &play_spec)?))
        } else {
            (self.insert_revolute(parent, child, spec)?, None)
        };
        self.set_joint_dynamics(
            motor,
            dynamics.armature_kg_m2,
            dynamics.damping_nm_s_per_rad,
            dynamics.coulomb_friction_nm,
        )?;
        Ok((motor, play))
    }

    /// Sets the motor-side dynamics of a revolute joint's degree of freedom:
    /// armature (reflected rotor inertia, kg m^2), implicit viscous damping
    /// (N m s/rad) and dry (Coulomb) friction (N m), rapier 0.36.1's per-DOF
    /// `armature`, `damping` and `frictions` (MuJoCo's armature, damping and
    /// frictionloss).
    pub fn set_joint_dynamics(
        &mut self,
        joint: MultibodyJointHandle,
        armature_kg_m2: f64,
        damping_nm_s_per_rad: f64,
        coulomb_friction_nm: f64,
    ) -> Result<(), SimError> {
        let (_, dof) = self.revolute_dof(joint)?;
        let (multibody, _) = self.multibody_mut(joint)?;
        multibody.armature_mut()[dof] = armature_kg_m2 as f32;
        multibody.damping_mut()[dof] = damping_nm_s_per_rad as f32;
        multibody.frictions_mut()[dof] = coulomb_friction_nm as f32;
        Ok(())
    }

    /// The servo torque of a revolute joint (N m, clamped to its limit) as
    /// rapier's motor law gives it for the current state and target; `None`
    /// without a motor. An estimate: rapier does not report multibody motor
    /// impulses, and applies the law per substep.
    pub fn motor_torque_estimate_nm(&self, joint: MultibodyJointHandle) -> Result<Option<f64>, SimError> {
        let (link_id, _) = self.revolute_dof(joint)?;
        let (multibody, _) = self.multibody(joint)?;
        let data = &multibody.link(link_id).expect("link id from rapier").joint.data;
        let Some(motor) = data.motor(JointAxis::AngX) else {
            return Ok(None);
        };
        let gains = PdMotor {
            kp_nm_per_rad: f64::from(motor.stiffness),
            kd_nm_s_per_rad: f64::from(motor.damping),
            max_torque_nm: f64::from(motor.max_force),
        };
        let (_, clamped) = gains.torque_nm(
            f64::from(motor.target_pos),
            f64::from(motor.target_vel),
            self.joint_angle_rad(joint)?,
            self.joint_velocity_rad_per_s(joint)?,
        );
        Ok(Some(clamped))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::WorldConfig;
    use approx::assert_relative_eq;
    use rapier3d::dynamics::RigidBodyBuilder;
    use rapier3d::geometry::ColliderBuilder;

    fn hinge_world(motor: Option<PdMotor>) -> (PhysicsWorld, MultibodyJointHandle) {
        let mut world = PhysicsWorld::new(WorldConfig { ground: None, ..WorldConfig::default() }).unwrap();
        let base = world.insert_body("base", RigidBodyBuilder::fixed());
        let link = world.insert_body("link", RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, -0.1)));
        world.attach_collider(ColliderBuilder::cuboid(0.01, 0.01, 0.1).mass(0.3), link);
        let spec = RevoluteSpec {
            child_from_joint: Isometry3::translation(0.0, 0.0, 0.1),
            motor,
            ..RevoluteSpec::new(Isometry3::identity(), Vector3::x_axis())
        };
        let joint = world.insert_revolute(base, link, &spec).unwrap();
        (world, joint)
    }

    #[test]
    fn rapier_default_damping_is_replaced() {
        let (world, joint) = hinge_world(None);
        let (multibody, _) = world.multibody(joint).unwrap();
        assert!(multibody.damping().iter().all(|&c| c == 0.0));
        assert_eq!(world.motor_torque_estimate_nm(joint).unwrap(), None);
    }

    #[test]
    fn a_second_parent_is_refused() {
        let (mut world, _) = hinge_world(None);
        let other = world.insert_body("other", RigidBodyBuilder::fixed());
        let link = world.rapier().bodies.iter().find(|(h, _)| world.body_label(*h) == "link").map(|(h, _)| h).unwrap();
        let spec = RevoluteSpec::new(Isometry3::identity(), Vector3::y_axis());
        let err = world.insert_revolute(other, link, &spec).unwrap_err();
        assert!(
            matches!(err, SimError::InvalidMultibodyJoint { ref parent, ref child, .. }
                if parent == "other" && child == "link"),
            "got {err}"
        );
    }

    #[test]
    fn non_finite_joint_velocity_is_reported() {
        let motor = PdMotor { kp_nm_per_rad: 5.0, kd_nm_s_per_rad: 0.1, max_torque_nm: DX117_STALL_TORQUE_NM };
        let (mut world, joint) = hinge_world(Some(motor));
        world.step().unwrap();
        let (_, dof) = world.revolute_dof(joint).unwrap();
        world.multibody_mut(joint).unwrap().0.generalized_velocity_mut()[dof] = f32::NAN;
        let err = world.step().unwrap_err();
        assert!(matches!(err, SimError::NonFinite { step: 2, .. }), "got {err}");
    }

    #[test]
    fn pd_law_clamps_symmetrically() {
        let motor = PdMotor { kp_nm_per_rad: 10.0, kd_nm_s_per_rad: 0.5, max_torque_nm: DX117_STALL_TORQUE_NM };
        let (raw, clamped) = motor.torque_nm(0.1, 0.0, 0.0, 0.0);
        assert_relative_eq!(raw, 1.0);
        assert_relative_eq!(clamped, 1.0);
        let (raw, clamped) = motor.torque_nm(-1.0, 0.0, 0.0, 2.0);
        assert_relative_eq!(raw, -11.0);
        assert_relative_eq!(clamped, -3.6);
    }
}
