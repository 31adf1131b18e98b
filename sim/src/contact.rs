//! Contact points and forces after a step, and the centre of pressure.
//!
//! rapier stores, per collider pair, contact manifolds (one normal each) whose
//! points carry the impulses the solver applied during the last step. With
//! contact clustering (on by default in 0.36) the solver works on merged
//! "cluster" manifolds, so the impulses are read from
//! `ContactPair::solver_manifolds()`, and only from the points that were handed
//! to the solver (`ContactManifoldData::solver_contacts`).
//!
//! Conventions of rapier 0.36.1 used here (checked by the tests in
//! `tests/physics_closed_form.rs`): the manifold normal `n` (world frame) points
//! from the pair's first collider to its second; the first collider's body
//! receives the normal impulse `lambda_n * (-n)` and the friction impulse
//! `lambda_t.x * t1 + lambda_t.y * t2`, where `t1` is rapier's orthonormal
//! vector of `-n` and `t2 = (-n) x t1`; the second body receives the opposite.
//! Impulses are summed over the solver substeps of one step, so force =
//! impulse / dt.

use nalgebra::{Point3, Vector3};
use rapier3d::dynamics::RigidBodyHandle;
use rapier3d::geometry::ColliderHandle;
use rapier3d::utils::OrthonormalBasis;

use crate::convert::{na_from_vector, point_from_vector};
use crate::{PhysicsWorld, SimError};

/// One contact point of the last step, with the force it applied to the body
/// it was requested for.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactPoint {
    /// The contact point (midpoint of the two surface points) in the world frame (m).
    pub point_in_world: Point3<f64>,
    /// Unit contact normal, pointing from the other collider into this body
    /// (the direction of the normal force on this body).
    pub normal_in_world: Vector3<f64>,
    /// Normal force on this body (N), `>= 0`.
    pub normal_force_n: f64,
    /// Friction force on this body (N), orthogonal to the normal.
    pub friction_force_in_world: Vector3<f64>,
}

impl ContactPoint {
    /// Total contact force on this body (N).
    pub fn force_in_world(&self) -> Vector3<f64> {
        self.normal_in_world * self.normal_force_n + self.friction_force_in_world
    }
}

/// Sum of the forces of a set of contact points (N).
pub fn total_force_in_world(points: &[ContactPoint]) -> Vector3<f64> {
    points.iter().map(ContactPoint::force_in_world).sum()
}

/// Centre of pressure of a set of contact points: the normal-force-weighted
/// mean of their positions, or `None` when they carry (almost) no load
/// (total normal force below 1e-9 N).
///
/// For points on one plane (a sole on flat ground) this is the exact centre of
/// pressure: the point of the plane about which the normal forces have no
/// moment. It always lies inside the convex hull of the loaded points.
pub fn center_of_pressure(points: &[ContactPoint]) -> Option<Point3<f64>> {
    let total: f64 = points.iter().map(|p| p.normal_force_n).sum();
    if total <= 1e-9 {
        return None;
    }
    let weighted: Vector3<f64> = points.iter().map(|p| p.point_in_world.coords * p.normal_force_n).sum();
    Some(Point3::from(weighted / total))
}

impl PhysicsWorld {
    /// The contact points between two colliders after the last step, with the
    /// forces they applied to `collider`'s body (empty if they do not touch).
    pub fn contacts_between(&self, collider: ColliderHandle, other: ColliderHandle) -> Vec<ContactPoint> {
        let rapier = self.rapier();
        let Some(pair) = rapier.narrow_phase.contact_pair(collider, other) else {
            return Vec::new();
        };
        let sign = if pair.collider1 == collider { 1.0 } else { -1.0 };
        let inv_dt = 1.0 / f64::from(rapier.integration_parameters.dt);
        let mut points = Vec::new();
        for manifold in pair.solver_manifolds() {
            let force_dir1 = -manifold.data.normal;
            let t1 = force_dir1.orthonormal_vector();
            let t2 = force_dir1.cross(t1);
            let normal_in_world = na_from_vector(force_dir1) * sign;
            for solver_contact in &manifold.data.solver_contacts {
                let id = solver_contact.contact_indices()[0] as usize;
                let Some(tracked) = manifold.points.get(id) else {
                    continue;
                };
                let (p1, p2) = manifold.data.solver_contact_world_points(solver_contact, &rapier.bodies);
                let tangent = tracked.data.tangent_impulse;
                let friction_impulse_on_1 = t1 * tangent.x + t2 * tangent.y;
                points.push(ContactPoint {
                    point_in_world: point_from_vector((p1 + p2) * 0.5),
                    normal_in_world,
                    normal_force_n: f64::from(tracked.data.impulse) * inv_dt,
                    friction_force_in_world: na_from_vector(friction_impulse_on_1) * (sign * inv_dt),
                });
            }
        }
        points
    }

    /// The contact points between any collider of `body` and the ground after
    /// the last step, with the forces on `body` (empty without a ground).
    pub fn ground_contacts(&self, body: RigidBodyHandle) -> Result<Vec<ContactPoint>, SimError> {
        let rb = self.rigid_body(body)?;
        let Some(ground) = self.ground() else {
            return Ok(Vec::new());
        };
        Ok(rb
            .colliders()
            .iter()
            .flat_map(|&collider| ground.colliders.iter().flat_map(move |&g| self.contacts_between(collider, g)))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn point(x: f64, y: f64, normal_force_n: f64) -> ContactPoint {
        ContactPoint {
            point_in_world: Point3::new(x, y, 0.0),
            normal_in_world: Vector3::z(),
            normal_force_n,
            friction_force_in_world: Vector3::new(0.1, 0.0, 0.0),
        }
    }

    #[test]
    fn cop_is_the_load_weighted_mean() {
        let points = [point(0.0, 0.0, 1.0), point(0.1, 0.0, 3.0)];
        let cop = center_of_pressure(&points).unwrap();
        assert_relative_eq!(cop, Point3::new(0.075, 0.0, 0.0), epsilon = 1e-12);
        assert_relative_eq!(total_force_in_world(&points), Vector3::new(0.2, 0.0, 4.0), epsilon = 1e-12);
    }

    #[test]
    fn unloaded_contacts_have_no_cop() {
        assert_eq!(center_of_pressure(&[]), None);
        assert_eq!(center_of_pressure(&[point(0.0, 0.0, 0.0)]), None);
    }
}
