//! Forward kinematics, the geometric Jacobian and joint velocities of a leg.

use crate::{IkFailure, Jacobian, Leg, LegJoints};
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, UnitQuaternion, Vector3, Vector6};

/// Every joint frame and the foot frame of one leg, in its BBKS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegFrames {
    /// BBKS from joint frame k (the child link frame of joint k; origin on its axis).
    pub bbks_from_joint: [Isometry3<f64>; 6],
    /// BBKS from the foot (sole) frame.
    pub bbks_from_foot: Isometry3<f64>,
}

impl LegFrames {
    /// Joint k's axis as a unit direction in BBKS.
    pub fn axis_in_bbks(&self, leg: &Leg, k: usize) -> Vector3<f64> {
        self.bbks_from_joint[k].rotation * leg.joints[k].axis.into_inner()
    }
}

/// A foot pose in the leg's BBKS: position (m) and orientation as roll, pitch,
/// yaw (rad) with `R = RotZ(yaw) RotY(pitch) RotX(roll)` (3.21-3.23).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootPose {
    /// Foot frame origin (force-sensor point) in BBKS, m.
    pub position: Point3<f64>,
    /// Rotation about x, rad.
    pub roll: f64,
    /// Rotation about y, rad.
    pub pitch: f64,
    /// Rotation about z, rad.
    pub yaw: f64,
}

impl FootPose {
    /// A foot pose parallel to the ground (roll = pitch = yaw = 0), as the gait uses.
    pub fn flat(position: Point3<f64>) -> FootPose {
        FootPose { position, roll: 0.0, pitch: 0.0, yaw: 0.0 }
    }

    /// As a transform: BBKS from the foot frame.
    pub fn to_isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            self.position.coords.into(),
            UnitQuaternion::from_euler_angles(self.roll, self.pitch, self.yaw),
        )
    }

    /// From a transform (BBKS from the foot frame), angles by 3.21-3.23.
    pub fn from_isometry(iso: &Isometry3<f64>) -> FootPose {
        let (roll, pitch, yaw) = rpy_from_rotation(&iso.rotation.to_rotation_matrix());
        FootPose { position: Point3::from(iso.translation.vector), roll, pitch, yaw }
    }
}

/// Roll, pitch, yaw of `R = RotZ(gamma) RotY(beta) RotX(alpha)` by the thesis's
/// eqs. 3.21-3.23: gamma = atan2(a21, a11), beta = atan2(-a31, a11 cos gamma +
/// a21 sin gamma), alpha = atan2(a32, a33). Returns (alpha, beta, gamma).
pub fn rpy_from_rotation(r: &Rotation3<f64>) -> (f64, f64, f64) {
    let a = r.matrix();
    let gamma = a[(1, 0)].atan2(a[(0, 0)]);
    let beta = (-a[(2, 0)]).atan2(a[(0, 0)] * gamma.cos() + a[(1, 0)] * gamma.sin());
    let alpha = a[(2, 1)].atan2(a[(2, 2)]);
    (alpha, beta, gamma)
}

/// Angular velocity (in the fixed frame) of `RotZ(yaw) RotY(pitch) RotX(roll)`
/// for given roll/pitch/yaw rates, rad/s.
pub fn angular_velocity_from_rpy_rates(roll: f64, pitch: f64, yaw: f64, rates: Vector3<f64>) -> Vector3<f64> {
    let _ = roll;
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    let e = Matrix3::new(cy * cp, -sy, 0.0, sy * cp, cy, 0.0, -sp, 0.0, 1.0);
    e * rates
}

impl Leg {
    /// Forward kinematics: every joint frame and the foot frame in BBKS.
    pub fn frames(&self, q: &LegJoints) -> LegFrames {
        let mut bbks_from_joint = [Isometry3::identity(); 6];
        let mut acc = self.bbks_from_joint1_origin;
        for (i, &k) in self.chain.iter().enumerate() {
            let j = &self.joints[k];
            if i > 0 {
                acc *= j.parent_from_joint;
            }
            acc *= UnitQuaternion::from_axis_angle(&j.axis, q[k]);
            bbks_from_joint[k] = acc;
        }
        LegFrames { bbks_from_joint, bbks_from_foot: acc * self.ankle_from_foot }
    }

    /// The foot frame in BBKS: the transform BBKS <- foot.
    pub fn bbks_from_foot(&self, q: &LegJoints) -> Isometry3<f64> {
        self.frames(q).bbks_from_foot
    }

    /// The foot pose in BBKS as position + roll/pitch/yaw (3.21-3.23).
    pub fn foot_pose(&self, q: &LegJoints) -> FootPose {
        FootPose::from_isometry(&self.bbks_from_foot(q))
    }

    /// The geometric Jacobian of the foot frame origin in BBKS from frames already
    /// computed: column k is `(z_k x (p_foot - p_k), z_k)` with `z_k` joint k's axis.
    pub fn jacobian_from_frames(&self, f: &LegFrames) -> Jacobian {
        let p_foot = f.bbks_from_foot.translation.vector;
        let mut jac = Jacobian::zeros();
        for k in 0..6 {
            let z = f.axis_in_bbks(self, k);
            let v = z.cross(&(p_foot - f.bbks_from_joint[k].translation.vector));
            jac.fixed_view_mut::<3, 1>(0, k).copy_from(&v);
            jac.fixed_view_mut::<3, 1>(3, k).copy_from(&z);
        }
        jac
    }

    /// The 6x6 geometric Jacobian at `q` (analytic, not finite differences).
    pub fn jacobian(&self, q: &LegJoints) -> Jacobian {
        self.jacobian_from_frames(&self.frames(q))
    }

    /// Joint velocities for a foot twist (3.30-3.32): `qdot = J^-1(q) sdot`, with the
    /// foot origin's linear velocity and the foot's angular velocity in BBKS.
    pub fn joint_velocities(
        &self,
        q: &LegJoints,
        linear_in_bbks: &Vector3<f64>,
        angular_in_bbks: &Vector3<f64>,
    ) -> Result<LegJoints, IkFailure> {
        let jac = self.jacobian(q);
        let twist = Vector6::new(
            linear_in_bbks.x,
            linear_in_bbks.y,
            linear_in_bbks.z,
            angular_in_bbks.x,
            angular_in_bbks.y,
            angular_in_bbks.z,
        );
        crate::ik::solve6(&jac, &twist, crate::IkConfig::default().singular_pivot_ratio)
            .ok_or(IkFailure::Singular { iteration: 0, q: *q })
    }
}
