//! [`PhysicsWorld`]: the rapier sets and pipeline behind one value, with a
//! ground, the testbed's settings, and a blow-up check after every step.

use std::collections::HashMap;

use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d::dynamics::{
    CoefficientCombineRule, FrictionModel, IntegrationParameters, RigidBody, RigidBodyActivation, RigidBodyBuilder,
    RigidBodyHandle,
};
use rapier3d::geometry::{
    Collider, ColliderBuilder, ColliderHandle, Group, InteractionGroups, InteractionTestMode, SharedShape,
};
use rapier3d::math::Vector;

use crate::SimError;
use crate::convert::{isometry_from_pose, na_from_vector, point_from_vector, pose_from_isometry, vector_from_na};

/// Magnitude of gravity (m/s^2). The world is Z-up: gravity is `(0, 0, -9.81)`.
pub const GRAVITY_M_PER_S2: f64 = 9.81;

/// Gravity in the world frame: `(0, 0, -9.81)` m/s^2 (Z-up, declared once).
pub fn gravity_in_world() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -GRAVITY_M_PER_S2)
}

/// Collision group of the ground.
pub const GROUND_GROUP: Group = Group::GROUP_1;
/// Collision group of every other collider: they touch the ground, never each other.
pub const BODY_GROUP: Group = Group::GROUP_2;

/// Collision filter of the ground: member of [`GROUND_GROUP`], touches everything.
pub fn ground_collision_groups() -> InteractionGroups {
    InteractionGroups::new(GROUND_GROUP, Group::ALL, InteractionTestMode::And)
}

/// Collision filter of a body collider: member of [`BODY_GROUP`], touches the ground only,
/// so the links of one robot (and separate bodies) never collide with each other.
pub fn body_collision_groups() -> InteractionGroups {
    InteractionGroups::new(BODY_GROUP, GROUND_GROUP, InteractionTestMode::And)
}

/// The ground: a half-space whose boundary plane is the `z = 0` plane of its own
/// frame, solid below it (outward normal `+z` of that frame).
#[derive(Clone, Debug, PartialEq)]
pub struct GroundConfig {
    /// Coulomb friction coefficient of a contact with the ground (static = kinetic
    /// in rapier), outside any [`GroundRegion`]. Ground and body colliders combine
    /// with [`CoefficientCombineRule::Min`]; colliders attached with
    /// [`PhysicsWorld::attach_collider`] carry [`BODY_FRICTION_UNSET`], so every
    /// ground contact sees exactly the ground's coefficient unless a body collider
    /// is given a lower one (a slippery sole).
    pub friction: f64,
    /// Strips of the ground (intervals of its x axis) with their own friction.
    /// Empty (the default): the ground is one half-space. Otherwise the ground is
    /// built as boxes tiling the ground plane for `|x|, |y| <= GROUND_EXTENT_M`,
    /// one per region and one per gap between regions (with [`Self::friction`]).
    pub regions: Vec<GroundRegion>,
    /// The ground's pose in the world. The identity puts the ground plane at
    /// world `z = 0`; a rotation about `y` makes an incline.
    pub world_from_ground: Isometry3<f64>,
}

/// A strip `x_min_m <= x < x_max_m` of the ground (its own frame) with its own
/// friction coefficient.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundRegion {
    /// Start of the strip along the ground's x axis (m).
    pub x_min_m: f64,
    /// End of the strip (m), `> x_min_m`.
    pub x_max_m: f64,
    /// Coulomb friction coefficient on the strip.
    pub friction: f64,
}

/// Half-size of a ground made of [`GroundRegion`] boxes (m): it covers
/// `|x|, |y| <= 50 m` of the ground plane and is 1 m thick. (A half-space has no
/// edges; boxes do, so a ground with regions is finite. f32 keeps 4 micrometres
/// at 50 m, and the robot walks a few decimetres.)
pub const GROUND_EXTENT_M: f64 = 50.0;

/// Friction coefficient of body colliders attached by [`PhysicsWorld::attach_collider`]:
/// so large that the `Min` combine rule always picks the ground's coefficient.
pub const BODY_FRICTION_UNSET: f64 = 1.0e6;

impl Default for GroundConfig {
    /// Friction 0.8 (rubber-like sole on a hard floor), flat at `z = 0`, no regions.
    fn default() -> Self {
        Self { friction: 0.8, regions: Vec::new(), world_from_ground: Isometry3::identity() }
    }
}

impl GroundConfig {
    /// The pieces of the ground: `(x_min, x_max, friction)` in the ground frame,
    /// in order of x, tiling `[-GROUND_EXTENT_M, GROUND_EXTENT_M]`; one infinite
    /// piece without regions. Assumes a validated config.
    pub fn pieces(&self) -> Vec<(f64, f64, f64)> {
        if self.regions.is_empty() {
            return vec![(f64::NEG_INFINITY, f64::INFINITY, self.friction)];
        }
        let mut regions = self.regions.clone();
        regions.sort_by(|a, b| a.x_min_m.total_cmp(&b.x_min_m));
        let mut pieces = Vec::new();
        let mut x = -GROUND_EXTENT_M;
        for r in &regions {
            if r.x_min_m > x {
                pieces.push((x, r.x_min_m, self.friction));
            }
            pieces.push((r.x_min_m, r.x_max_m, r.friction));
            x = r.x_max_m;
        }
        if x < GROUND_EXTENT_M {
            pieces.push((x, GROUND_EXTENT_M, self.friction));
        }
        pieces
    }

    /// The friction coefficient of the ground at `x_in_ground` (m, ground frame).
    pub fn friction_at(&self, x_in_ground: f64) -> f64 {
        self.regions
            .iter()
            .find(|r| (r.x_min_m..r.x_max_m).contains(&x_in_ground))
            .map_or(self.friction, |r| r.friction)
    }
}

/// Thresholds beyond which a finite state counts as a blow-up.
///
/// The testbed's robot is 0.4 m tall and falls at most a metre or so: anything
/// beyond these is the solver diverging, not walking.
#[derive(Clone, Debug, PartialEq)]
pub struct BlowUpLimits {
    /// Largest plausible speed of any body (m/s).
    pub max_speed_m_per_s: f64,
    /// Largest plausible angular speed of any body (rad/s).
    pub max_angular_speed_rad_per_s: f64,
    /// Largest plausible distance of any body from the world origin (m).
    pub max_distance_m: f64,
}

impl Default for BlowUpLimits {
    fn default() -> Self {
        Self { max_speed_m_per_s: 20.0, max_angular_speed_rad_per_s: 200.0, max_distance_m: 100.0 }
    }
}

/// Settings of a [`PhysicsWorld`].
#[derive(Clone, Debug, PartialEq)]
pub struct WorldConfig {
    /// Time step (s). Default 1 ms.
    pub dt_s: f64,
    /// Solver iterations per step (rapier's `num_solver_iterations`; in 0.36
    /// each one is a substep of `dt_s / solver_iterations`). Default 4.
    pub solver_iterations: usize,
    /// PGS iterations inside each solver iteration (rapier's
    /// `num_internal_pgs_iterations`, default 1): more constraint convergence
    /// without more substeps (the multibody's mass matrix is rebuilt per
    /// substep, not per PGS iteration).
    pub pgs_iterations: usize,
    /// Whether friction also acts in the solver's biased (penetration-recovery)
    /// pass (rapier's `friction_in_bias_pass`, default off).
    pub friction_in_bias_pass: bool,
    /// Unbiased "relax" passes per substep (rapier's
    /// `num_internal_stabilization_iterations`, default 1; 0 = none).
    pub stabilization_iterations: usize,
    /// Continuous collision detection (rapier's `max_ccd_substeps` 1, its
    /// default, or 0 = off for the whole world).
    pub ccd: bool,
    /// rapier's `length_unit` (m): the size of a typical object. It scales the
    /// contact prediction distance, the largest penetration-recovery speed and
    /// other tolerances. Default 0.1 m, the size of a foot (rapier's default,
    /// 1 m, is made for human-sized objects).
    pub length_unit_m: f64,
    /// Whether rapier may skip contact generation for pairs that moved little
    /// since the last update ("contact recycling", on by default in rapier,
    /// with a drift bound of `0.05 * length_unit_m`). Off by default here:
    /// contact points and forces are measured, so they should be fresh.
    pub contact_recycling: bool,
    /// The ground, or `None` for none.
    pub ground: Option<GroundConfig>,
    /// What [`PhysicsWorld::step`] reports as a blow-up.
    pub limits: BlowUpLimits,
    /// Gravity in the world frame (m/s^2). Default [`gravity_in_world`]; a
    /// tilted floor is modelled as gravity tilted against the flat z = 0 ground
    /// ([`gravity_for_floor_tilt`]).
    pub gravity_m_per_s2: Vector3<f64>,
}

/// Gravity for a floor tilted by `tilt_rad` about the horizontal axis
/// perpendicular to `direction_rad` (the floor's downhill direction, world
/// yaw from +x), expressed in a frame attached to the floor (z = its normal):
/// the floor stays the z = 0 plane, and gravity gets a component
/// `g sin(tilt)` pointing downhill. Measurements "from the vertical" (torso
/// and sole tilt) are then from the floor's normal.
pub fn gravity_for_floor_tilt(tilt_rad: f64, direction_rad: f64) -> Vector3<f64> {
    let (s, c) = tilt_rad.sin_cos();
    GRAVITY_M_PER_S2 * Vector3::new(s * direction_rad.cos(), s * direction_rad.sin(), -c)
}

impl Default for WorldConfig {
    fn default() -> Self {
        Self {
            dt_s: 1e-3,
            solver_iterations: 4,
            pgs_iterations: 1,
            friction_in_bias_pass: false,
            stabilization_iterations: 1,
            ccd: true,
            length_unit_m: 0.1,
            contact_recycling: false,
            ground: Some(GroundConfig::default()),
            limits: BlowUpLimits::default(),
            gravity_m_per_s2: gravity_in_world(),
        }
    }
}

impl WorldConfig {
    /// Checks every value's range.
    pub fn validate(&self) -> Result<(), SimError> {
        let check = |ok: bool, field, value: f64, expected| {
            if ok { Ok(()) } else { Err(SimError::InvalidConfig { field, value, expected }) }
        };
        check(self.dt_s.is_finite() && self.dt_s > 0.0 && self.dt_s <= 0.1, "dt_s", self.dt_s, "0 < dt_s <= 0.1 s")?;
        check(
            (1..=1000).contains(&self.solver_iterations),
            "solver_iterations",
            self.solver_iterations as f64,
            "1..=1000",
        )?;
        check((1..=100).contains(&self.pgs_iterations), "pgs_iterations", self.pgs_iterations as f64, "1..=100")?;
        check(
            self.length_unit_m.is_finite() && self.length_unit_m > 0.0,
            "length_unit_m",
            self.length_unit_m,
            "a positive length in metres",
        )?;
        if let Some(ground) = &self.ground {
            check(
                ground.friction.is_finite() && ground.friction >= 0.0,
                "ground.friction",
                ground.friction,
                "a finite coefficient >= 0",
            )?;
            let mut regions: Vec<&GroundRegion> = ground.regions.iter().collect();
            regions.sort_by(|a, b| a.x_min_m.total_cmp(&b.x_min_m));
            for (i, r) in regions.iter().enumerate() {
                check(
                    r.friction.is_finite() && r.friction >= 0.0,
                    "ground.regions.friction",
                    r.friction,
                    "a finite coefficient >= 0",
                )?;
                check(
                    r.x_min_m.is_finite() && r.x_min_m > -GROUND_EXTENT_M,
                    "ground.regions.x_min_m",
                    r.x_min_m,
                    "a finite x inside the ground (|x| < 50 m)",
                )?;
                check(
                    r.x_max_m.is_finite() && r.x_max_m > r.x_min_m && r.x_max_m < GROUND_EXTENT_M,
                    "ground.regions.x_max_m",
                    r.x_max_m,
                    "a finite x above x_min_m, inside the ground (|x| < 50 m)",
                )?;
                if i > 0 {
                    check(
                        r.x_min_m >= regions[i - 1].x_max_m,
                        "ground.regions.x_min_m",
                        r.x_min_m,
                        "regions that do not overlap (x_min_m >= the previous region's x_max_m)",
                    )?;
                }
            }
            let t = ground.world_from_ground.translation.vector;
            let q = ground.world_from_ground.rotation.coords;
            check(
                t.iter().chain(q.iter()).all(|x| x.is_finite()),
                "ground.world_from_ground",
                f64::NAN,
                "a finite pose",
            )?;
        }
        let limits = &self.limits;
        for (field, value) in [
            ("limits.max_speed_m_per_s", limits.max_speed_m_per_s),
            ("limits.max_angular_speed_rad_per_s", limits.max_angular_speed_rad_per_s),
            ("limits.max_distance_m", limits.max_distance_m),
        ] {
            check(value > 0.0, field, value, "a positive limit")?;
        }
        Ok(())
    }

    /// The rapier integration parameters these settings stand for.
    ///
    /// Friction is always [`FrictionModel::Coulomb`] (one friction cone per
    /// contact point; rapier's 3D default, `Simplified`, is one per manifold
    /// plus a twist term). Contacts involving multibody links always use
    /// Coulomb friction in rapier, whatever this says.
    pub fn integration_parameters(&self) -> IntegrationParameters {
        IntegrationParameters {
            dt: self.dt_s as f32,
            num_solver_iterations: self.solver_iterations,
            num_internal_pgs_iterations: self.pgs_iterations,
            friction_in_bias_pass: self.friction_in_bias_pass,
            num_internal_stabilization_iterations: self.stabilization_iterations,
            max_ccd_substeps: usize::from(self.ccd),
            length_unit: self.length_unit_m as f32,
            contact_recycling: self.contact_recycling,
            friction_model: FrictionModel::Coulomb,
            ..IntegrationParameters::default()
        }
    }
}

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
        self.config.dt_s
    }

    /// Number of steps taken so far.
    pub fn step_count(&self) -> u64 {
        self.step_count
    }

    /// Simulated time so far (s): steps times `dt_s`, without accumulated rounding.
    pub fn time_s(&self) -> f64 {
        self.step_count as f64 * self.config.dt_s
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
        let limits = &self.config.limits;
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
    fn default_config_is_valid_and_z_up() {
        let config = WorldConfig::default();
        config.validate().unwrap();
        let world = PhysicsWorld::new(config).unwrap();
        let g = na_from_vector(world.rapier().gravity);
        assert_eq!(g, Vector3::new(0.0, 0.0, -9.81_f32 as f64));
        assert_eq!(world.rapier().integration_parameters.dt, 1e-3);
        assert_eq!(world.rapier().integration_parameters.friction_model, FrictionModel::Coulomb);
    }

    #[test]
    fn bad_settings_name_the_field() {
        let config = WorldConfig { dt_s: 0.0, ..WorldConfig::default() };
        let err = PhysicsWorld::new(config).err().unwrap();
        assert!(matches!(err, SimError::InvalidConfig { field: "dt_s", .. }));

        let config = WorldConfig {
            ground: Some(GroundConfig { friction: -0.1, ..GroundConfig::default() }),
            ..WorldConfig::default()
        };
        let err = PhysicsWorld::new(config).err().unwrap();
        assert!(err.to_string().contains("ground.friction = -0.1"), "message: {err}");
    }

    #[test]
    fn body_and_ground_filters() {
        let ground = ground_collision_groups();
        let body = body_collision_groups();
        assert!(ground.test(body));
        assert!(body.test(ground));
        assert!(!body.test(body), "bodies must not collide with each other");
    }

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
