//! The one place where nalgebra `f64` meets rapier's glam `f32`.
//!
//! The rest of the workspace (`model`, `gait`, the CLI) works in nalgebra `f64`
//! ([`Isometry3`], [`Point3`], [`Vector3`], [`UnitQuaternion`]); rapier3d 0.36
//! speaks glam `f32` through `glamx` ([`Pose`], [`Vector`], [`Rotation`]).
//! Every conversion between the two goes through this module, so the precision
//! loss (`f64` -> `f32`, about 7 significant digits) happens in one known place.
//!
//! glam has no point type: a position and a direction are both a [`Vector`] on
//! the rapier side, and the nalgebra side says which one it is.
//!
//! ```
//! use biped_sim::convert::{isometry_from_pose, pose_from_isometry};
//! use nalgebra::{Isometry3, Vector3};
//!
//! let world_from_foot = Isometry3::new(Vector3::new(0.1, -0.05, 0.0), Vector3::z() * 0.3);
//! let back = isometry_from_pose(&pose_from_isometry(&world_from_foot));
//! assert!((back.translation.vector - world_from_foot.translation.vector).norm() < 1e-7);
//! ```

use nalgebra::{Isometry3, Matrix3, Point3, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};
use rapier3d::dynamics::MassProperties;
use rapier3d::math::{Pose, Rotation, Vector};

/// nalgebra `f64` vector (a direction) to a rapier vector.
pub fn vector_from_na(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

/// nalgebra `f64` point (a position) to a rapier vector.
pub fn vector_from_point(p: &Point3<f64>) -> Vector {
    Vector::new(p.x as f32, p.y as f32, p.z as f32)
}

/// rapier vector to a nalgebra `f64` vector (a direction).
pub fn na_from_vector(v: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

/// rapier vector to a nalgebra `f64` point (a position).
pub fn point_from_vector(v: Vector) -> Point3<f64> {
    Point3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

/// nalgebra unit quaternion to a rapier rotation (a glam `Quat`), renormalised
/// after rounding to `f32`.
pub fn rotation_from_na(q: &UnitQuaternion<f64>) -> Rotation {
    let c = q.coords; // (i, j, k, w)
    Rotation::from_xyzw(c.x as f32, c.y as f32, c.z as f32, c.w as f32).normalize()
}

/// rapier rotation to a nalgebra unit quaternion (renormalised in `f64`).
pub fn na_from_rotation(r: Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(f64::from(r.w), f64::from(r.x), f64::from(r.y), f64::from(r.z)))
}

/// nalgebra isometry (`a_from_b`) to a rapier pose (the same `a_from_b`).
pub fn pose_from_isometry(iso: &Isometry3<f64>) -> Pose {
    Pose::from_parts(vector_from_na(&iso.translation.vector), rotation_from_na(&iso.rotation))
}

/// rapier pose (`a_from_b`) to a nalgebra isometry (the same `a_from_b`).
pub fn isometry_from_pose(pose: &Pose) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(na_from_vector(pose.translation)), na_from_rotation(pose.rotation))
}

/// A link's mass properties (mass in kg, centre of mass in the body frame in m,
/// inertia tensor about the centre of mass in the body frame's axes in kg m^2)
/// as rapier's [`MassProperties`]: principal moments and the rotation from the
/// body frame to the principal axes, found in `f64` by a symmetric eigen
/// decomposition (a right-handed frame; tiny negative eigenvalues from rounding
/// are clamped to 0).
pub fn mass_properties_from_inertial(
    mass_kg: f64,
    com_in_body: &Point3<f64>,
    inertia: &Matrix3<f64>,
) -> MassProperties {
    let symmetric = (inertia + inertia.transpose()) * 0.5;
    let eigen = symmetric.symmetric_eigen();
    let mut axes = eigen.eigenvectors;
    let mut moments = eigen.eigenvalues;
    if axes.determinant() < 0.0 {
        axes.swap_columns(1, 2);
        moments.swap_rows(1, 2);
    }
    let body_from_principal = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(axes));
    MassProperties::with_principal_inertia_frame(
        vector_from_point(com_in_body),
        mass_kg as f32,
        vector_from_na(&moments.map(|m| m.max(0.0))),
        rotation_from_na(&body_from_principal),
    )
}

/// rapier's [`MassProperties`] back to `(mass kg, centre of mass, inertia tensor
/// about it in the body axes)`, for checks.
pub fn inertial_from_mass_properties(props: &MassProperties) -> (f64, Point3<f64>, Matrix3<f64>) {
    let r = na_from_rotation(props.principal_inertia_local_frame).to_rotation_matrix();
    let moments = na_from_vector(props.principal_inertia());
    let inertia = r.matrix() * Matrix3::from_diagonal(&moments) * r.matrix().transpose();
    (f64::from(props.mass()), point_from_vector(props.local_com), inertia)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Unit;

    /// `f32` keeps about 7 significant digits; the test values are O(1).
    const F32_TOL: f64 = 1e-6;

    #[test]
    fn vector_and_point_round_trip() {
        let v = Vector3::new(0.1234567, -9.81, 266.5e-3);
        assert_relative_eq!(na_from_vector(vector_from_na(&v)), v, epsilon = F32_TOL);
        let p = Point3::new(-7.7e-3, 9.5e-3, -0.2665);
        assert_relative_eq!(point_from_vector(vector_from_point(&p)), p, epsilon = F32_TOL);
    }

    #[test]
    fn rotation_round_trip_and_action_agree() {
        let axis = Unit::new_normalize(Vector3::new(0.3, -0.7, 0.2));
        let q = UnitQuaternion::from_axis_angle(&axis, 1.234);
        let back = na_from_rotation(rotation_from_na(&q));
        assert!(q.angle_to(&back) < F32_TOL, "angle between {q:?} and {back:?}");

        // Both libraries rotate a vector the same way (same quaternion convention).
        let v = Vector3::new(1.0, 2.0, -0.5);
        let rotated_by_glam = na_from_vector(rotation_from_na(&q) * vector_from_na(&v));
        assert_relative_eq!(rotated_by_glam, q * v, epsilon = 1e-5);
    }

    #[test]
    fn isometry_round_trip_and_composition_agree() {
        let world_from_torso = Isometry3::new(Vector3::new(0.0, 0.05, 0.3), Vector3::x() * 0.2);
        let torso_from_foot = Isometry3::new(Vector3::new(-0.0077, 0.0095, -0.2665), Vector3::y() * -0.4);
        let back = isometry_from_pose(&pose_from_isometry(&world_from_torso));
        assert_relative_eq!(back.translation.vector, world_from_torso.translation.vector, epsilon = F32_TOL);
        assert!(back.rotation.angle_to(&world_from_torso.rotation) < F32_TOL);

        // Composition and point transformation mean the same thing on both sides.
        let composed_in_glam = pose_from_isometry(&world_from_torso) * pose_from_isometry(&torso_from_foot);
        let composed_in_na = world_from_torso * torso_from_foot;
        let via_glam = isometry_from_pose(&composed_in_glam);
        assert_relative_eq!(via_glam.translation.vector, composed_in_na.translation.vector, epsilon = 1e-6);
        let p = Point3::new(0.0985, 0.027, 0.0);
        let p_glam = point_from_vector(composed_in_glam * vector_from_point(&p));
        assert_relative_eq!(p_glam, composed_in_na * p, epsilon = 1e-6);
    }

    #[test]
    fn mass_properties_round_trip_with_products_of_inertia() {
        // A box inertia turned by some rotation: non-zero products of inertia.
        let principal = Matrix3::from_diagonal(&Vector3::new(2e-4, 5e-5, 1.5e-4));
        let r = UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1).to_rotation_matrix();
        let inertia = r.matrix() * principal * r.matrix().transpose();
        let com = Point3::new(0.01, -0.02, 0.045);
        let props = mass_properties_from_inertial(0.18, &com, &inertia);
        let (mass, com_back, inertia_back) = inertial_from_mass_properties(&props);
        assert_relative_eq!(mass, 0.18, max_relative = 1e-6);
        assert_relative_eq!(com_back, com, epsilon = 1e-8);
        assert_relative_eq!(inertia_back, inertia, epsilon = 1e-10);
    }

    #[test]
    fn negative_w_quaternion_is_the_same_rotation() {
        // q and -q are the same rotation; the conversion must not care.
        let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 3.0);
        let minus_q = UnitQuaternion::new_unchecked(-q.into_inner());
        let v = Vector3::new(0.2, -0.1, 0.4);
        let a = na_from_vector(rotation_from_na(&q) * vector_from_na(&v));
        let b = na_from_vector(rotation_from_na(&minus_q) * vector_from_na(&v));
        assert_relative_eq!(a, b, epsilon = 1e-6);
    }
}
