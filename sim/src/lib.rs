//! Physics for the biped testbed: the statically planned gait is executed in a
//! [rapier3d](https://rapier.rs) simulation to see whether the robot really walks.
//!
//! This crate is the only one in the workspace that knows rapier. Everything
//! it exposes to the rest of the workspace is nalgebra `f64` in SI units; the
//! conversion to rapier's glam `f32` happens in [`convert`] and nowhere else.
//!
//! # Frames and units
//!
//! * **World**: right-handed, **Z up**, gravity `(0, 0, -9.81)` m/s^2
//!   ([`gravity_in_world`]), declared once. x is the walking direction.
//! * **Ground**: a half-space whose surface is the `z = 0` plane of the
//!   ground frame ([`GroundConfig::world_from_ground`], identity by default,
//!   so the floor is world `z = 0`).
//! * **Body frames**: a rapier body's pose is `world_from_body`
//!   ([`PhysicsWorld::body_pose`]); its centre of mass may sit anywhere in it.
//! * Metres, kilograms, seconds, radians, newtons, N m. Names carry the unit
//!   where it is not obvious (`dt_s`, `kp_nm_per_rad`).
//!
//! # The motor law
//!
//! Each actuated joint is a rapier multibody revolute joint with a
//! [`MotorModel::ForceBased`](rapier3d::dynamics::MotorModel) position motor
//! (rapier's default, `AccelerationBased`, scales the gains by the link's
//! inertia). Per solver substep of length `h = dt_s / solver_iterations`,
//! rapier solves implicitly
//!
//! ```text
//! tau = clamp(kp * (q_target - q_next) + kd * (qdot_target - qdot_next), -tau_max, tau_max)
//! q_next = q + h * qdot_next
//! ```
//!
//! with `kp` in N m/rad, `kd` in N m s/rad and `tau_max` the servo's torque
//! limit ([`DX117_STALL_TORQUE_NM`] = 3.6 N m by default); see [`PdMotor`].
//!
//! # Contacts
//!
//! Friction is Coulomb's law per contact point, static = kinetic coefficient
//! ([`rapier3d::dynamics::FrictionModel::Coulomb`]). Colliders attached with
//! [`PhysicsWorld::attach_collider`] touch the ground only, never each other
//! (so the links of one robot do not self-collide). Contact points and forces
//! of the last step are read with [`PhysicsWorld::contacts_between`] and
//! [`PhysicsWorld::ground_contacts`]; [`center_of_pressure`] reduces them.
//!
//! # Limitations
//!
//! * Single precision: rapier3d is built for `f32`; positions are good to
//!   about 0.1 micrometre near the origin, angles to about 1e-7 rad.
//! * Contacts are soft (rapier's contact springs, 30 Hz / 60 Hz against fixed
//!   bodies, strongly damped): a resting body sinks by a fraction of a
//!   millimetre and bodies never bounce (restitution 0).
//! * rapier gives every multibody hinge, and the angular DOFs of a
//!   free-floating root, a default viscous damping of 0.1 N m s/rad;
//!   [`PhysicsWorld::insert_revolute`] replaces it by
//!   [`RevoluteSpec::damping_nm_s_per_rad`] (0 by default) and 0 for the root. Servo backlash, compliance, rotor inertia (armature), speed
//!   limits and the servo's internal controller are not modelled.
//! * rapier does not report the torques its multibody motors applied;
//!   [`PhysicsWorld::motor_torque_estimate_nm`] recomputes them from the law.
//! * Non-finite states are caught (rapier quarantines the body and
//!   [`PhysicsWorld::step`] returns [`SimError::NonFinite`]), absurd ones too
//!   ([`BlowUpLimits`]); neither is recovered from.

pub mod contact;
pub mod convert;
mod error;
pub mod joint;
pub mod world;

pub use contact::{ContactPoint, center_of_pressure, total_force_in_world};
pub use error::SimError;
pub use joint::{DX117_STALL_TORQUE_NM, PdMotor, RevoluteSpec};
pub use world::{BlowUpLimits, GRAVITY_M_PER_S2, Ground, GroundConfig, PhysicsWorld, WorldConfig, gravity_in_world};
