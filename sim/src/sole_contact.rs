//! The sole-floor contact law, stated once (issue 21), and realised the same
//! way in every engine.
//!
//! Each sole touches the ground at four named points, its corners
//! ([`biped_model::Leg::sole_corners`], on the sole's bottom face, foot frame;
//! Table 5.4's 127 x 54 mm for the thesis robot). At each corner, with `x` its
//! penetration into the ground (m, along the ground's normal `n`), `v` its
//! velocity (world) and `mu` the lower of the sole's and the ground's friction
//! coefficient there:
//!
//! * **normal** (Hunt & Crossley 1975; Drake's compliant point contact):
//!   `f_n = k x (1 + d xdot)`, clamped at 0 (no adhesion), `xdot = -v . n`
//!   the approach speed. `k` is [`SoleContactLaw::stiffness_n_per_m`], `d`
//!   [`SoleContactLaw::dissipation_s_per_m`]: an impact at speed `v0`
//!   rebounds with restitution `e ~ 1 - (2/3) d v0` (small `d v0`), `1 / d`
//!   the speed at which an impact no longer bounces.
//! * **tangential** (an elasto-plastic anchor, "stick spring"): a corner that
//!   touches down gets an anchor on the ground where it touched; the corner's
//!   tangential displacement `u` from the anchor and velocity `v_t` give
//!   `f_t = -k_t (u + d x v_t)` (the same Hunt-Crossley dissipation, `k_t d x`
//!   the damping). While `|f_t| <= mu_s f_n` the corner **sticks**: no creep,
//!   so a box on a ramp below `atan(mu)` stays put. Beyond it, the corner
//!   **slides**: `f_t = mu_k f_n` against the trial force's direction, and the
//!   anchor is dragged so that the spring alone holds that force. `mu_s` is
//!   the ground's (or sole's) coefficient, `mu_k` =
//!   [`SoleContactLaw::kinetic_friction_ratio`] `* mu_s`.
//!
//! The corner's velocity is the backward difference of its world position over
//! the last step (the velocity the step integrated with, in the semi-implicit
//! Euler of both rapier and MuJoCo), so nothing in the law reads an engine's
//! velocities. The law is evaluated once per step, before it, from the state
//! after the last one; its forces act on the foot at the corners during the
//! step. The engine's native sole-floor contact is off (rapier: the sole
//! collider's solver groups; MuJoCo: no sole-ground `<pair>`); every other link
//! keeps the engine's own contact (a fall).
//!
//! **Stability.** The law is explicit in the engines (a force held over the
//! step). At a step `h` a corner of effective mass `m` under `m xdd = -k x -
//! c xd` is stable in semi-implicit Euler while `(h w)^2 + 2 h c / m < 4`, `w^2
//! = k / m`. The Hunt-Crossley damping `c = k d x` grows with the load (the
//! whole robot on one corner: `c = d m g`), and on a light corner it would
//! need steps of tens of microseconds; so the damping is realised linearly
//! implicitly for the lightest corner `m_min` (the free foot's least effective
//! mass at a corner, [`least_corner_mass_kg`]: the leg only adds inertia):
//! `c_h = c / (1 + h c / m_min)`, which keeps `2 h c_h / m < 2` at any load
//! and tends to `c` as `h -> 0` (so halving `dt` shows what it changes). The
//! springs need `(h w)^2 <= 2` on the lightest corner:
//! [`SoleContactLaw::largest_stable_dt_s`] (0.64 ms for the defaults on the
//! thesis robot's 20 g corner); a run at a larger `dt` is refused with that
//! number.
//!
//! Defaults ([`SoleContactLaw::default`]), committed before any walk was
//! compared with them (`../shared/research/contact-models.md` section 5): the
//! thesis robot's sole material is unknown; a kid-size sole of four rubber
//! studs 10 x 10 x 3 mm (`E ~ 3 MPa`: `k = E A / H = 1e5` N/m per stud, one
//! per corner; 4e5 N/m per sole, 0.07 mm of sink under 29 N); `d = 20` s/m,
//! Drake's "typical" dissipation; `k_t = k / 3`, a rubber's shear modulus `G
//! = E / 3`; `mu_k = mu_s` (the project's Coulomb friction). The scenario's
//! `[contact]` table sets them; `[uncertainty]` varies them.

use biped_model::{Robot, Side};
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

use crate::world::GroundConfig;
use crate::{ContactPoint, SimError};

/// The parameters of the law (per corner point; SI).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SoleContactLaw {
    /// Normal stiffness `k` per corner (N/m).
    pub stiffness_n_per_m: f64,
    /// Hunt-Crossley dissipation `d` (s/m), normal and tangential.
    pub dissipation_s_per_m: f64,
    /// Tangential (stick-spring) stiffness `k_t` per corner (N/m).
    pub tangential_stiffness_n_per_m: f64,
    /// Kinetic over static friction coefficient, in (0, 1].
    pub kinetic_friction_ratio: f64,
}

impl Default for SoleContactLaw {
    fn default() -> Self {
        Self {
            stiffness_n_per_m: 1e5,
            dissipation_s_per_m: 20.0,
            tangential_stiffness_n_per_m: 1e5 / 3.0,
            kinetic_friction_ratio: 1.0,
        }
    }
}

/// How the soles touch the ground.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum SoleContact {
    /// The stated law ([`SoleContactLaw`]), the same in every engine (the default).
    Law(SoleContactLaw),
    /// Each engine's own contact (rapier's soft solver contact, MuJoCo's
    /// soft constraints): mass-scaled springs no user can measure, kept for
    /// comparison with earlier runs.
    Native,
}

impl Default for SoleContact {
    fn default() -> Self {
        Self::Law(SoleContactLaw::default())
    }
}

impl SoleContact {
    /// The law, `None` for the engines' native contact.
    pub fn law(&self) -> Option<&SoleContactLaw> {
        match self {
            Self::Law(l) => Some(l),
            Self::Native => None,
        }
    }
}

impl SoleContactLaw {
    /// Checks every parameter; the error names it.
    pub fn validate(&self) -> Result<(), SimError> {
        use crate::config::check;
        check(
            self.stiffness_n_per_m.is_finite() && self.stiffness_n_per_m > 0.0,
            "contact.stiffness_n_per_m",
            self.stiffness_n_per_m,
            "a stiffness > 0 (N/m per corner)",
        )?;
        check(
            self.dissipation_s_per_m.is_finite() && self.dissipation_s_per_m >= 0.0,
            "contact.dissipation_s_per_m",
            self.dissipation_s_per_m,
            "a dissipation >= 0 (s/m)",
        )?;
        check(
            self.tangential_stiffness_n_per_m.is_finite() && self.tangential_stiffness_n_per_m > 0.0,
            "contact.tangential_stiffness_n_per_m",
            self.tangential_stiffness_n_per_m,
            "a stiffness > 0 (N/m per corner)",
        )?;
        check(
            self.kinetic_friction_ratio > 0.0 && self.kinetic_friction_ratio <= 1.0,
            "contact.kinetic_friction_ratio",
            self.kinetic_friction_ratio,
            "a ratio in (0, 1] (kinetic over static friction)",
        )?;
        Ok(())
    }

    /// The largest step (s) at which the law is stable on a corner of
    /// effective mass `m_eff_kg`: `(h w)^2 <= 2` for the stiffer spring (module docs).
    pub fn largest_stable_dt_s(&self, m_eff_kg: f64) -> f64 {
        (2.0 * m_eff_kg / self.stiffness_n_per_m.max(self.tangential_stiffness_n_per_m)).sqrt()
    }

    /// The largest stable step for `robot` (s), on its lightest sole corner.
    pub fn largest_stable_dt_for(&self, robot: &Robot) -> f64 {
        self.largest_stable_dt_s(least_corner_mass_robot_kg(robot))
    }

    /// Refuses a step the law is not stable at, naming the largest stable one.
    pub fn check_dt(&self, robot: &Robot, dt_s: f64) -> Result<(), SimError> {
        let largest = self.largest_stable_dt_for(robot);
        if dt_s > largest {
            return Err(SimError::ContactUnstable { dt_s, largest_stable_dt_s: largest, law: *self });
        }
        Ok(())
    }
}

/// The least effective mass (kg) of the free foot (its link and the sole) at
/// a sole corner, along the foot frame's x, y or z: `1 / (1/m + (r x e)^T
/// I^-1 (r x e))`, `r` from the foot's centre of mass to the corner.
pub fn least_corner_mass_kg(robot: &Robot, side: Side) -> f64 {
    let leg = robot.leg(side);
    // Both bodies in the foot (sole) frame.
    let foot_from_ankle = leg.ankle_from_foot.inverse();
    let foot = &leg.links[leg.foot_index()];
    let parts = [
        (foot.mass, foot_from_ankle * foot.com, {
            let r = foot_from_ankle.rotation.to_rotation_matrix();
            r.matrix() * foot.inertia * r.matrix().transpose()
        }),
        (leg.sole.mass, leg.sole.com, leg.sole.inertia),
    ];
    let m: f64 = parts.iter().map(|p| p.0).sum();
    let com = Point3::from(parts.iter().map(|p| p.1.coords * p.0).sum::<Vector3<f64>>() / m);
    let inertia: Matrix3<f64> = parts
        .iter()
        .map(|(mi, ci, ii)| {
            let d = ci - com;
            ii + *mi * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
        })
        .sum();
    let corners = leg.sole_corners.map(|c| Point3::new(c.x, c.y, leg.sole_z));
    least_point_mass_kg(m, &com, &inertia, &corners)
}

/// The least effective mass (kg) of a rigid body (mass `m`, centre of mass
/// `com`, inertia `inertia` about it, all in one frame) at any of `points`,
/// along that frame's x, y or z: `1 / (1/m + (r x e)^T I^-1 (r x e))`.
pub fn least_point_mass_kg(m: f64, com: &Point3<f64>, inertia: &Matrix3<f64>, points: &[Point3<f64>]) -> f64 {
    let inv = inertia.try_inverse().unwrap_or_else(Matrix3::zeros);
    let mut least = f64::INFINITY;
    for c in points {
        let r = c - com;
        for e in [Vector3::x(), Vector3::y(), Vector3::z()] {
            let a = r.cross(&e);
            least = least.min(1.0 / (1.0 / m + a.dot(&(inv * a))));
        }
    }
    least
}

/// [`least_corner_mass_kg`] of the lighter foot.
pub fn least_corner_mass_robot_kg(robot: &Robot) -> f64 {
    Side::BOTH.iter().map(|&s| least_corner_mass_kg(robot, s)).fold(f64::INFINITY, f64::min)
}

/// The law's state over a run: each corner's last position and anchor.
///
/// The law acts on any number of bodies, each touching the ground at four
/// named points of its own ([`Self::on_bodies`]); a run of the robot has two,
/// the feet ([`Self::new`]), and the ladder's rungs a block or a lone foot.
#[derive(Clone, Debug)]
pub struct SoleContactState {
    law: SoleContactLaw,
    ground: GroundConfig,
    /// Per body: its own friction coefficient (`None` = the ground's).
    friction: Vec<Option<f64>>,
    /// Per body: its four contact points (body frame).
    corners_in_body: Vec<[Point3<f64>; 4]>,
    /// The lightest corner's effective mass (kg), for the implicit damping.
    m_min_kg: f64,
    last: Vec<[Option<Point3<f64>>; 4]>,
    anchors: Vec<[Option<Point3<f64>>; 4]>,
}

impl SoleContactState {
    /// The law on `ground` for `robot`'s soles (`sole_friction`: left, right;
    /// `None` = the ground's): the four corners of each sole, in the foot
    /// frame, the implicit damping for the lighter foot's lightest corner.
    pub fn new(law: SoleContactLaw, robot: &Robot, ground: GroundConfig, sole_friction: [Option<f64>; 2]) -> Self {
        let corners = Side::BOTH.map(|s| {
            let leg = robot.leg(s);
            leg.sole_corners.map(|c| Point3::new(c.x, c.y, leg.sole_z))
        });
        Self::on_bodies(
            law,
            ground,
            corners.into_iter().zip(sole_friction).collect(),
            least_corner_mass_robot_kg(robot),
        )
    }

    /// The law on `ground` for bodies each touching it at four points (body
    /// frame) with its own friction coefficient (`None` = the ground's);
    /// `m_min_kg` is the least effective mass at any of the points (the
    /// implicit damping's, module docs).
    pub fn on_bodies(
        law: SoleContactLaw,
        ground: GroundConfig,
        bodies: Vec<([Point3<f64>; 4], Option<f64>)>,
        m_min_kg: f64,
    ) -> Self {
        let n = bodies.len();
        let (corners_in_body, friction) = bodies.into_iter().unzip();
        Self { law, ground, friction, corners_in_body, m_min_kg, last: vec![[None; 4]; n], anchors: vec![[None; 4]; n] }
    }

    /// The forces the soles get for the next step of `dt_s`, from the foot
    /// frames (world; left, right) after the last one: per foot, its loaded
    /// corners as [`ContactPoint`]s (the point is the corner, a point of the
    /// foot; the force is the one on the foot). A state made by [`Self::new`].
    pub fn forces(&mut self, world_from_foot: &[Isometry3<f64>; 2], dt_s: f64) -> [Vec<ContactPoint>; 2] {
        let mut out = self.forces_on(world_from_foot, dt_s).into_iter();
        [out.next().unwrap_or_default(), out.next().unwrap_or_default()]
    }

    /// The forces on each body ([`Self::on_bodies`]'s order) for the next step
    /// of `dt_s`, from their frames (world) after the last one: per body, its
    /// loaded points. Bodies beyond those the state was made for get none.
    pub fn forces_on(&mut self, world_from_body: &[Isometry3<f64>], dt_s: f64) -> Vec<Vec<ContactPoint>> {
        let law = self.law;
        let n = self.ground.world_from_ground.rotation * Vector3::z();
        let origin = Point3::from(self.ground.world_from_ground.translation.vector);
        let ground_from_world = self.ground.world_from_ground.inverse();
        let mut out = vec![Vec::new(); world_from_body.len()];
        for (s, pose) in world_from_body.iter().enumerate().take(self.corners_in_body.len()) {
            for i in 0..4 {
                let p = pose * self.corners_in_body[s][i];
                let v = self.last[s][i].map_or_else(Vector3::zeros, |q| (p - q) / dt_s);
                self.last[s][i] = Some(p);
                let x = -(p - origin).dot(&n);
                // Hunt-Crossley's damping c = k d x, linearly implicit for the lightest corner.
                let implicit = |c: f64| c / (1.0 + dt_s * c / self.m_min_kg);
                let f_n = if x > 0.0 {
                    let c = implicit(law.stiffness_n_per_m * law.dissipation_s_per_m * x);
                    law.stiffness_n_per_m * x - c * v.dot(&n)
                } else {
                    0.0
                };
                if f_n <= 0.0 {
                    self.anchors[s][i] = None;
                    continue;
                }
                let on_plane = p + n * x;
                let mu_ground = self.ground.friction_at((ground_from_world * p).x);
                let mu_s = self.friction[s].map_or(mu_ground, |m| m.min(mu_ground));
                let anchor = *self.anchors[s][i].get_or_insert(on_plane);
                let tangential = |w: Vector3<f64>| w - n * w.dot(&n);
                let u = tangential(on_plane - anchor);
                let v_t = tangential(v);
                let c_t = implicit(law.tangential_stiffness_n_per_m * law.dissipation_s_per_m * x);
                let mut f_t = -u * law.tangential_stiffness_n_per_m - v_t * c_t;
                let size = f_t.norm();
                if size > mu_s * f_n {
                    f_t *= law.kinetic_friction_ratio * mu_s * f_n / size;
                    self.anchors[s][i] = Some(on_plane + f_t / law.tangential_stiffness_n_per_m);
                }
                out[s].push(ContactPoint {
                    point_in_world: p,
                    normal_in_world: n,
                    normal_force_n: f_n,
                    friction_force_in_world: f_t,
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> SoleContactState {
        SoleContactState::new(SoleContactLaw::default(), &Robot::thesis(), GroundConfig::default(), [None, None])
    }

    fn at_height(z: f64) -> [Isometry3<f64>; 2] {
        [Isometry3::translation(0.0, 0.05, z), Isometry3::translation(0.0, -0.05, z)]
    }

    #[test]
    fn a_resting_corner_pushes_with_k_x() {
        // Static: no velocity, so f_n = k x exactly at each of the 4 corners.
        let mut s = state();
        let z = -1e-4;
        s.forces(&at_height(z), 1e-3);
        let f = s.forces(&at_height(z), 1e-3);
        assert_eq!(f[0].len(), 4);
        for p in f.iter().flatten() {
            assert!((p.normal_force_n - 1e5 * 1e-4).abs() < 1e-9);
            assert!(p.friction_force_in_world.norm() < 1e-12);
        }
        // Above the ground: nothing.
        assert!(s.forces(&at_height(1e-4), 1e-3).iter().all(Vec::is_empty));
    }

    #[test]
    fn approach_adds_hunt_crossley_damping_and_separation_never_pulls() {
        let mut s = state();
        // A small step, where the implicit damping is Hunt-Crossley's to 0.1 %.
        let dt = 1e-7;
        s.forces(&at_height(0.0), dt);
        // Moved 5 nm down in 0.1 us: xdot = 0.05 m/s, f = k x (1 + d xdot) = 5e-4 (1 + 1) N.
        let f = s.forces(&at_height(-5e-9), dt);
        let hc = 1e5 * 5e-9 * 2.0;
        assert!((f[0][0].normal_force_n - hc).abs() < 1e-3 * hc, "{}", f[0][0].normal_force_n);
        // Leaving at 0.1 m/s: 1 + d xdot = -1 < 0 -> no force, no pull.
        let f = s.forces(&at_height(-4e-9), 1e-8);
        assert!(f.iter().all(Vec::is_empty));
        // At 1 ms the damping is implicit for the 20 g corner: c / (1 + h c / m_min) <= m_min / h.
        let mut s = state();
        s.forces(&at_height(-1e-4), 1e-3);
        let f = s.forces(&at_height(-2e-4), 1e-3);
        let m_min = least_corner_mass_robot_kg(&Robot::thesis());
        let damping = f[0][0].normal_force_n - 1e5 * 2e-4;
        assert!(damping > 0.0 && damping < m_min / 1e-3 * 0.1, "{damping}");
    }

    #[test]
    fn a_corner_sticks_below_mu_and_slides_above() {
        // A corner pressed with 10 N: its stick spring holds it until mu f_n = 8 N.
        let mut s = state();
        let dt = 1e-3;
        let x = 1e-4;
        let shifted = |dx: f64| [Isometry3::translation(dx, 0.05, -x), Isometry3::translation(dx, -0.05, -x)];
        s.forces(&shifted(0.0), dt);
        s.forces(&shifted(0.0), dt);
        // 0.1 mm of shift (after the damping transient: stand still a step) = k_t u = 3.33 N < 8 N: sticks.
        s.forces(&shifted(1e-4), dt);
        let f = s.forces(&shifted(1e-4), dt);
        assert!((f[0][0].friction_force_in_world.x + 1e5 / 3.0 * 1e-4).abs() < 1e-9);
        // 1 mm more: the trial force 36.7 N exceeds 8 N: slides with exactly mu f_n,
        // and the anchor follows, so standing there the force stays at the limit.
        s.forces(&shifted(1.1e-3), dt);
        let f = s.forces(&shifted(1.1e-3), dt);
        let limit = 0.8 * f[0][0].normal_force_n;
        assert!((f[0][0].friction_force_in_world.norm() - limit).abs() < 1e-9);
        assert!(f[0][0].friction_force_in_world.x < 0.0);
    }

    #[test]
    fn the_stability_limit_is_the_springs_on_the_lightest_corner() {
        let law = SoleContactLaw::default();
        // (h w)^2 = 2 for the normal spring (the stiffer one).
        let h = law.largest_stable_dt_s(0.1);
        assert!(((h * (1e5_f64 / 0.1).sqrt()).powi(2) - 2.0).abs() < 1e-9);
        // The thesis robot's free foot: its lightest corner weighs 20 g (of its 0.2 kg),
        // a limit of 0.64 ms for the defaults.
        let m = least_corner_mass_robot_kg(&Robot::thesis());
        assert!(m > 0.01 && m < 0.2, "{m}");
        let h = law.largest_stable_dt_for(&Robot::thesis());
        assert!(h > 2e-4 && h < 1e-3, "{h}");
        assert!(law.check_dt(&Robot::thesis(), 1e-3).unwrap_err().to_string().contains("largest stable step"));
        assert!(law.check_dt(&Robot::thesis(), 5e-4).is_ok());
    }
}
