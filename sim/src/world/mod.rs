//! [`PhysicsWorld`]: the rapier sets and pipeline behind one value, with a
//! ground, the testbed's settings, and a blow-up check after every step.
//!
//! Where what is:
//!
//! | module | holds |
//! |---|---|
//! | here | the world: building it (ground included), bodies and colliders, state in the world frame, stepping, the blow-up check |
//! | `settings` | its settings ([`WorldConfig`], [`GroundConfig`], [`BlowUpLimits`]), gravity, the collision groups, their checks |

mod settings;

pub use settings::{
    BODY_FRICTION_UNSET, BODY_GROUP, BlowUpLimits, GRAVITY_M_PER_S2, GROUND_EXTENT_M, GROUND_GROUP, GroundConfig,
    GroundRegion, WorldConfig, body_collision_groups, gravity_for_floor_tilt, gravity_in_world,
    ground_collision_groups,
};

use std::collections::HashMap;

use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d::dynamics::{CoefficientCombineRule, RigidBody, RigidBodyActivation, RigidBodyBuilder, RigidBodyHandle};
use rapier3d::geometry::{Collider, ColliderBuilder, ColliderHandle, SharedShape};
use rapier3d::math::Vector;

use crate::SimError;
use crate::convert::{isometry_from_pose, na_from_vector, point_from_vector, pose_from_isometry, vector_from_na};

/// Handles of the ground's fixed body and its colliders.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Ground {
    /// The fixed rigid body.
    pub body: RigidBodyHandle,
    /// The half-space collider, or with [`GroundConfig::regions`] the boxes, in
    /// the order of [`GroundConfig::pieces`].
    pub colliders: Vec<ColliderHandle>,
}

/// The rapier world of the testbed: all of rapier's sets and its pipeline
/// (rapier 0.36's own `PhysicsWorld` bundle: bodies, colliders, impulse and
/// multibody joints, islands, broad and narrow phase, CCD solver), Z-up
/// gravity, the ground, body labels for error messages, and the simulated time.
///
/// ```
/// use biped_sim::{PhysicsWorld, WorldConfig};
/// use rapier3d::prelude::{ColliderBuilder, RigidBodyBuilder, Vector};
///
/// let mut world = PhysicsWorld::new(WorldConfig::default())?;
/// let cube = world.insert_body("cube", RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, 0.05)));
/// world.attach_collider(ColliderBuilder::cuboid(0.05, 0.05, 0.05), cube);
/// for _ in 0..100 {
///     world.step()?;
/// }
/// assert!((world.body_pose(cube)?.translation.z - 0.05).abs() < 1e-3);
/// # Ok::<(), biped_sim::SimError>(())
/// ```
pub struct PhysicsWorld {
    rapier: rapier3d::pipeline::PhysicsWorld,
    config: WorldConfig,
    ground: Option<Ground>,
    labels: HashMap<RigidBodyHandle, String>,
    step_count: u64,
}

impl PhysicsWorld {
    /// A world with the given settings and, if configured, a ground.
    pub fn new(config: WorldConfig) -> Result<Self, SimError> {
        config.validate()?;
        let mut rapier = rapier3d::pipeline::PhysicsWorld::new();
        rapier.gravity = vector_from_na(&config.gravity_m_per_s2);
        rapier.integration_parameters = config.integration_parameters();

        let mut labels = HashMap::new();
        let ground = config.ground.as_ref().map(|ground| {
            let body =
                rapier.insert_body(RigidBodyBuilder::fixed().pose(pose_from_isometry(&ground.world_from_ground)));
            let colliders = ground
                .pieces()
                .into_iter()
                .map(|(x_min, x_max, friction)| {
                    let builder = if x_min.is_finite() {
                        let half = [(x_max - x_min) / 2.0, GROUND_EXTENT_M, 0.5];
                        ColliderBuilder::cuboid(half[0] as f32, half[1] as f32, half[2] as f32)
                            .translation(Vector::new(((x_min + x_max) / 2.0) as f32, 0.0, -0.5))
                    } else {
                        ColliderBuilder::new(SharedShape::halfspace(Vector::Z))
                    };
                    rapier.insert_collider(
                        builder
                            .friction(friction as f32)
                            .friction_combine_rule(CoefficientCombineRule::Min)
                            .restitution(0.0)
                            .collision_groups(ground_collision_groups()),
                        Some(body),
                    )
                })
                .collect();
            labels.insert(body, "ground".to_owned());
            Ground { body, colliders }
        });

        Ok(Self { rapier, config, ground, labels, step_count: 0 })
    }

    /// The settings this world was made with.
    pub fn config(&self) -> &WorldConfig {
        &self.config
    }

    /// The time step (s).
    pub fn dt_s(&self) -> f64 {
        self.config.solver.dt_s
    }

    /// Number of steps taken so far.
    pub fn step_count(&self) -> u64 {
        self.step_count
    }

    /// Simulated time so far (s): steps times `dt_s`, without accumulated rounding.
    pub fn time_s(&self) -> f64 {
        self.step_count as f64 * self.config.solver.dt_s
    }

    /// The ground's handles, if there is a ground.
    pub fn ground(&self) -> Option<&Ground> {
        self.ground.as_ref()
    }

    /// The rapier state, read-only.
    pub fn rapier(&self) -> &rapier3d::pipeline::PhysicsWorld {
        &self.rapier
    }

    /// The rapier state, mutable. Changing `gravity` or `integration_parameters`
    /// here bypasses [`WorldConfig`]; bodies inserted here have no label.
    pub fn rapier_mut(&mut self) -> &mut rapier3d::pipeline::PhysicsWorld {
        &mut self.rapier
    }

    /// Inserts a rigid body under a label used in error messages.
    ///
    /// The body never sleeps: a robot standing still must keep answering to
    /// its motor targets.
    pub fn insert_body(&mut self, label: impl Into<String>, body: impl Into<RigidBody>) -> RigidBodyHandle {
        let mut body = body.into();
        *body.activation_mut() = RigidBodyActivation::cannot_sleep();
        let handle = self.rapier.insert_body(body);
        self.labels.insert(handle, label.into());
        handle
    }

    /// Attaches a collider to a body, set up to touch the ground only
    /// ([`body_collision_groups`]), with no restitution and friction
    /// [`BODY_FRICTION_UNSET`], so that its ground contacts get the ground's
    /// coefficient (lower it afterwards for a slippery body).
    pub fn attach_collider(&mut self, collider: impl Into<Collider>, body: RigidBodyHandle) -> ColliderHandle {
        let mut collider = collider.into();
        collider.set_collision_groups(body_collision_groups());
        collider.set_friction(BODY_FRICTION_UNSET as f32);
        collider.set_friction_combine_rule(CoefficientCombineRule::Min);
        collider.set_restitution(0.0);
        self.rapier.insert_collider(collider, Some(body))
    }

    /// The label of a body (its rapier handle if it has none).
    pub fn body_label(&self, body: RigidBodyHandle) -> String {
        self.labels.get(&body).cloned().unwrap_or_else(|| format!("{body:?}"))
    }

    pub(crate) fn rigid_body(&self, body: RigidBodyHandle) -> Result<&RigidBody, SimError> {
        self.rapier.bodies.get(body).ok_or_else(|| SimError::UnknownBody { body: format!("{body:?}") })
    }

    /// `world_from_body`: the pose of a body's frame in the world.
    pub fn body_pose(&self, body: RigidBodyHandle) -> Result<Isometry3<f64>, SimError> {
        Ok(isometry_from_pose(self.rigid_body(body)?.position()))
    }

    /// A body's centre of mass in the world frame (m).
    pub fn body_com_in_world(&self, body: RigidBodyHandle) -> Result<Point3<f64>, SimError> {
        Ok(point_from_vector(self.rigid_body(body)?.center_of_mass()))
    }

    /// A body's linear velocity (of its centre of mass) in the world frame (m/s).
    ///
    /// For a multibody link this is the velocity at the start of the last
    /// step's last substep (rapier does not refresh it after the last one);
    /// use the joint velocities or finite differences of poses for current values.
    pub fn body_linvel_in_world(&self, body: RigidBodyHandle) -> Result<Vector3<f64>, SimError> {
        Ok(na_from_vector(self.rigid_body(body)?.linvel()))
    }

    /// A body's angular velocity in the world frame (rad/s); for a multibody
    /// link, as stale as [`Self::body_linvel_in_world`].
    pub fn body_angvel_in_world(&self, body: RigidBodyHandle) -> Result<Vector3<f64>, SimError> {
        Ok(na_from_vector(self.rigid_body(body)?.angvel()))
    }

    /// Sets the external force (N, world frame) on a body's centre of mass for
    /// the coming steps, replacing any force set before (gravity is separate).
    pub fn set_body_force(&mut self, body: RigidBodyHandle, force_in_world: &Vector3<f64>) -> Result<(), SimError> {
        self.rigid_body(body)?;
        let rb = &mut self.rapier.bodies[body];
        rb.reset_forces(false);
        rb.add_force(vector_from_na(force_in_world), false);
        Ok(())
    }

    /// Sets the external forces on a body for the coming steps, each `(point,
    /// force)` acting at its point (world frame; m, N), replacing any force and
    /// torque set before (gravity is separate).
    pub fn set_body_forces_at_points(
        &mut self,
        body: RigidBodyHandle,
        forces: &[(Point3<f64>, Vector3<f64>)],
    ) -> Result<(), SimError> {
        self.rigid_body(body)?;
        let rb = &mut self.rapier.bodies[body];
        rb.reset_forces(false);
        rb.reset_torques(false);
        for (p, f) in forces {
            rb.add_force_at_point(vector_from_na(f), vector_from_na(&p.coords), true);
        }
        Ok(())
    }

    /// Advances the simulation by one step of `dt_s`, then checks the state
    /// ([`Self::check_state`]).
    ///
    /// After an error the world can still be stepped, but it no longer
    /// describes the experiment: stop and report.
    pub fn step(&mut self) -> Result<(), SimError> {
        self.rapier.step();
        self.step_count += 1;
        self.check_state()
    }

    /// Reports the first body that rapier quarantined during the last step, or
    /// whose pose or velocity is non-finite, or whose state exceeds
    /// [`BlowUpLimits`].
    pub fn check_state(&self) -> Result<(), SimError> {
        let step = self.step_count;
        let time_s = self.time_s();
        if let Some(&body) = self.rapier.quarantine().bodies().first() {
            return Err(SimError::NonFinite {
                body: self.body_label(body),
                quantity: "pose or velocity (quarantined by rapier)",
                step,
                time_s,
            });
        }
        let limits = &self.config.solver.limits;
        for (handle, rb) in self.rapier.bodies.iter() {
            if !rb.is_dynamic() || !rb.is_enabled() {
                continue;
            }
            let pose = rb.position();
            let non_finite = if !pose.translation.is_finite() {
                Some("position")
            } else if !pose.rotation.is_finite() {
                Some("orientation")
            } else if !rb.linvel().is_finite() {
                Some("linear velocity")
            } else if !rb.angvel().is_finite() {
                Some("angular velocity")
            } else {
                None
            };
            if let Some(quantity) = non_finite {
                return Err(SimError::NonFinite { body: self.body_label(handle), quantity, step, time_s });
            }
            for (quantity, value, limit) in [
                ("distance from the origin (m)", pose.translation.length(), limits.max_distance_m),
                ("speed (m/s)", rb.linvel().length(), limits.max_speed_m_per_s),
                ("angular speed (rad/s)", rb.angvel().length(), limits.max_angular_speed_rad_per_s),
            ] {
                let value = f64::from(value);
                if value > limit {
                    return Err(SimError::Runaway {
                        body: self.body_label(handle),
                        quantity,
                        value,
                        limit,
                        step,
                        time_s,
                    });
                }
            }
        }
        // The bodies' velocities of multibody links are those of the start of the
        // step's last substep (rapier updates them before each substep but the
        // first, not after the last), so the multibody's own generalized
        // velocities are checked too: linear DOFs against the speed limit,
        // angular ones against the angular-speed limit.
        for multibody in self.rapier.multibody_joints.multibodies() {
            let velocities = multibody.generalized_velocity();
            if velocities.iter().any(|v| !v.is_finite()) {
                return Err(SimError::NonFinite {
                    body: self.body_label(multibody.root().rigid_body_handle()),
                    quantity: "multibody joint velocities",
                    step,
                    time_s,
                });
            }
            for link in multibody.links() {
                let locked = link.joint.data.locked_axes.bits();
                let mut dof = link.assembly_id();
                let mut linear = Vec::new();
                let mut angular = Vec::new();
                for axis in 0..6 {
                    if locked & (1 << axis) == 0 {
                        let v = f64::from(velocities[dof]);
                        if axis < 3 {
                            linear.push(v)
                        } else {
                            angular.push(v)
                        }
                        dof += 1;
                    }
                }
                let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
                for (quantity, value, limit) in [
                    ("joint speed (m/s)", norm(&linear), limits.max_speed_m_per_s),
                    ("joint angular speed (rad/s)", norm(&angular), limits.max_angular_speed_rad_per_s),
                ] {
                    if value > limit {
                        return Err(SimError::Runaway {
                            body: self.body_label(link.rigid_body_handle()),
                            quantity,
                            value,
                            limit,
                            step,
                            time_s,
                        });
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blow_up_is_reported_with_the_body_label() {
        let mut world = PhysicsWorld::new(WorldConfig { ground: None, ..WorldConfig::default() }).unwrap();
        let rocket = world
            .insert_body("rocket", RigidBodyBuilder::dynamic().linvel(Vector::new(0.0, 0.0, 25.0)).gravity_scale(0.0));
        world.attach_collider(ColliderBuilder::ball(0.01), rocket);
        let err = world.step().unwrap_err();
        match err {
            SimError::Runaway { ref body, quantity, step, .. } => {
                assert_eq!(body, "rocket");
                assert_eq!(quantity, "speed (m/s)");
                assert_eq!(step, 1);
            }
            other => panic!("expected a runaway, got {other}"),
        }
    }

    #[test]
    fn nan_is_reported_not_simulated() {
        let mut world = PhysicsWorld::new(WorldConfig::default()).unwrap();
        let body = world.insert_body("poisoned", RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, 1.0)));
        world.attach_collider(ColliderBuilder::ball(0.05), body);
        world.step().unwrap();
        world.rapier_mut().bodies[body].add_force(Vector::NAN, true);
        let err = world.step().unwrap_err();
        assert!(matches!(err, SimError::NonFinite { ref body, step: 2, .. } if body == "poisoned"), "got {err}");
    }
}
