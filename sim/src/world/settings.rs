//! What a [`PhysicsWorld`](super::PhysicsWorld) is made of, before it exists: its settings
//! ([`WorldConfig`]: time step, solver, rapier's tolerances, blow-up limits),
//! gravity (world frame, Z-up, m/s^2; a tilted floor as tilted gravity), the
//! ground ([`GroundConfig`]: friction, strips of other friction, its pose in
//! the world) and the collision groups; their range checks and the rapier
//! integration parameters they stand for.

use nalgebra::{Isometry3, Vector3};
use rapier3d::dynamics::{FrictionModel, IntegrationParameters, SpringCoefficients};
use rapier3d::geometry::{Group, InteractionGroups, InteractionTestMode};

use crate::{SimError, SolverOptions};

/// Magnitude of gravity (m/s^2), the model crate's (one value for the plan's
/// ZMP and the world). The world is Z-up: gravity is `(0, 0, -9.81)`.
pub use biped_model::GRAVITY_M_PER_S2;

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
    /// with [`CoefficientCombineRule::Min`](rapier3d::dynamics::CoefficientCombineRule::Min); colliders attached with
    /// [`PhysicsWorld::attach_collider`](super::PhysicsWorld::attach_collider) carry [`BODY_FRICTION_UNSET`], so every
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

/// Friction coefficient of body colliders attached by [`PhysicsWorld::attach_collider`](super::PhysicsWorld::attach_collider):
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

/// Settings of a [`PhysicsWorld`](super::PhysicsWorld).
#[derive(Clone, Debug, PartialEq)]
pub struct WorldConfig {
    /// Time step, solver iterations, rapier's tolerances and the blow-up
    /// limits: the walk's own ([`SolverOptions`], one default for both).
    pub solver: SolverOptions,
    /// Whether rapier may skip contact generation for pairs that moved little
    /// since the last update ("contact recycling", on by default in rapier,
    /// with a drift bound of `0.05 * length_unit_m`). Off by default here:
    /// contact points and forces are measured, so they should be fresh.
    pub contact_recycling: bool,
    /// Natural frequency (Hz) of rapier's soft contact against fixed bodies
    /// (the ground), `static_contact_softness` with its damping ratio 10.
    /// Default 60 Hz, rapier 0.36's own (`contact_static_defaults`); its
    /// equivalent spring per contact is `m_eff (2 pi f)^2`, so the sole's sink
    /// depends on the contact's effective mass (docs/crosscheck.md, issue 21).
    pub static_contact_hz: f64,
    /// The ground, or `None` for none.
    pub ground: Option<GroundConfig>,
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
            solver: SolverOptions::default(),
            contact_recycling: false,
            static_contact_hz: 60.0,
            ground: Some(GroundConfig::default()),
            gravity_m_per_s2: gravity_in_world(),
        }
    }
}

impl WorldConfig {
    /// Checks every value's range.
    pub fn validate(&self) -> Result<(), SimError> {
        use crate::config::check;
        self.solver.validate()?;
        check(
            self.static_contact_hz.is_finite() && self.static_contact_hz > 0.0,
            "static_contact_hz",
            self.static_contact_hz,
            "a positive frequency in Hz",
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
            dt: self.solver.dt_s as f32,
            num_solver_iterations: self.solver.solver_iterations,
            num_internal_pgs_iterations: self.solver.pgs_iterations,
            friction_in_bias_pass: self.solver.friction_in_bias_pass,
            num_internal_stabilization_iterations: self.solver.stabilization_iterations,
            max_ccd_substeps: usize::from(self.solver.ccd),
            length_unit: self.solver.length_unit_m as f32,
            contact_recycling: self.contact_recycling,
            friction_model: FrictionModel::Coulomb,
            static_contact_softness: SpringCoefficients::new(self.static_contact_hz as f32, 10.0),
            ..IntegrationParameters::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::convert::na_from_vector;
    use crate::world::PhysicsWorld;

    #[test]
    fn default_config_is_valid_and_z_up() {
        let config = WorldConfig::default();
        config.validate().unwrap();
        let world = PhysicsWorld::new(config).unwrap();
        let g = na_from_vector(world.rapier().gravity);
        assert_eq!(g, Vector3::new(0.0, 0.0, -9.81_f32 as f64));
        assert_eq!(world.rapier().integration_parameters.dt, 5e-4);
        assert_eq!(world.rapier().integration_parameters.friction_model, FrictionModel::Coulomb);
    }

    #[test]
    fn bad_settings_name_the_field() {
        let config =
            WorldConfig { solver: SolverOptions { dt_s: 0.0, ..SolverOptions::default() }, ..WorldConfig::default() };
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
}
