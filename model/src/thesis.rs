//! The thesis's tables, in SI units, and the readings this project adopts.
//!
//! Everything here is data from `shared/spec/thesis-method.md` (the digest of the
//! 2007 thesis): the leg dimensions of Table 5.1, the DH parameters of Table 5.2,
//! the mass properties of Table 5.3, the foot contact rectangle of Table 5.4, the
//! joint ranges of Table 4.1 and the motor-angle mapping of section 5.1.4.
//!
//! The robot the rest of the crate uses is the one loaded from the URDF; these
//! tables are what the URDF is generated from ([`crate::urdf_gen`]) and the
//! independent reference the tests hold the URDF model against. The two readings
//! that are this project's and not the thesis's — which sign the joint-range table
//! refers to, and how motor angles map to joint angles — live only here.

use crate::Side;
use std::f64::consts::PI;

/// Millimetres to metres.
pub const MM: f64 = 1e-3;
/// Grams to kilograms.
pub const G: f64 = 1e-3;

/// Leg dimensions l1..l8 of Table 5.1 (this project's reconstruction), metres.
pub mod dims {
    use super::MM;
    /// Hip roll/yaw axis to hip pitch, along the yaw axis.
    pub const L1: f64 = 23.8 * MM;
    /// Hip pitch offset (forward) from the yaw axis.
    pub const L2: f64 = 12.9 * MM;
    /// Thigh length.
    pub const L3: f64 = 91.0 * MM;
    /// Shin length along the leg.
    pub const L4: f64 = 106.7 * MM;
    /// Shin bend: forward offset of the ankle from the knee.
    pub const L5: f64 = 14.4 * MM;
    /// Ankle pitch axis to the sole (vertical).
    pub const L6: f64 = 45.0 * MM;
    /// Ankle axis to the force-sensor point (horizontal).
    pub const L7: f64 = 35.0 * MM;
    /// Lateral offset of the ankle roll from the pitch (left: +, right: -).
    pub const L8: f64 = 9.5 * MM;
}

/// Distance from the hip roll/yaw intersection (BBKS origin) to UKKS, along y:
/// the left hip is at UKKS y = +50 mm, the right at y = -50 mm (section 2).
pub const HIP_HALF_DISTANCE: f64 = 50.0 * MM;

/// The zero-pose foot point of the left leg in its BBKS (eqs. 5.3-5.5), metres.
/// The right leg mirrors y.
pub const ZERO_POSE_FOOT_LEFT: [f64; 3] = [-7.7 * MM, -9.5 * MM, -266.5 * MM];

/// One row of Table 5.2 (thesis DH variant, eq. 5.1):
/// `T = RotX(theta) * Trans(d, 0, 0) * Trans(0, a, 0) * RotY(alpha)`,
/// with `theta = delta + theta_offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    /// Translation along y after the rotation, metres.
    pub a: f64,
    /// Translation along x (the joint axis), metres.
    pub d: f64,
    /// Twist about the new y axis, radians.
    pub alpha: f64,
    /// Constant added to the joint angle delta, radians.
    pub theta_offset: f64,
}

/// Table 5.2 for one leg: rows 1..6 are the joints, row 7 the fixed foot frame
/// (its `theta_offset` is the fixed angle pi/2 that re-aligns the foot with BBKS).
pub fn dh_table(side: Side) -> [DhRow; 7] {
    use dims::*;
    let knee_bend = (L5 / L4).atan();
    let d5 = match side {
        Side::Left => L8,
        Side::Right => -L8,
    };
    [
        DhRow { a: 0.0, d: 0.0, alpha: PI / 2.0, theta_offset: 0.0 },
        DhRow { a: L2, d: L1, alpha: -PI / 2.0, theta_offset: PI / 2.0 },
        DhRow { a: L3, d: 0.0, alpha: 0.0, theta_offset: -PI / 2.0 },
        DhRow { a: (L4 * L4 + L5 * L5).sqrt(), d: 0.0, alpha: 0.0, theta_offset: knee_bend },
        DhRow { a: 0.0, d: d5, alpha: -PI / 2.0, theta_offset: -knee_bend },
        DhRow { a: L6, d: -L7, alpha: 0.0, theta_offset: 0.0 },
        DhRow { a: 0.0, d: 0.0, alpha: 0.0, theta_offset: PI / 2.0 },
    ]
}

/// Mass (kg) and centre of mass (m, in that joint's DH frame) of one link, Table 5.3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkMass {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the link's DH frame n, metres.
    pub com: [f64; 3],
}

const fn lm(mass_g: f64, x_mm: f64, y_mm: f64, z_mm: f64) -> LinkMass {
    LinkMass { mass: mass_g * G, com: [x_mm * MM, y_mm * MM, z_mm * MM] }
}

/// Table 5.3: mass properties of links 1..6 of a leg.
pub fn link_masses(side: Side) -> [LinkMass; 6] {
    match side {
        Side::Left => [
            lm(92.7215300, -4.4234198, -14.0188990, 0.3597805),
            lm(15.3023720, 1.2132379, -6.4567850, 11.8765470),
            lm(164.5129700, 14.9749620, -45.5000000, 0.0000000),
            lm(29.8616050, 4.5686886, -43.2604700, -1.7063145),
            lm(86.5480690, -2.7180418, 13.5969630, -5.2014226),
            lm(179.8308000, 2.8558632, -17.3958130, 0.1439557),
        ],
        Side::Right => [
            lm(92.7215300, -4.4234198, 14.0188990, 0.3597805),
            lm(15.3023720, -1.2132379, -6.4567850, 11.8765470),
            lm(164.5129700, -14.9749620, -45.5000000, 0.0000000),
            lm(29.8616050, -4.5686886, -43.2604700, -1.7063145),
            lm(86.5480690, -2.7180418, 13.5969630, 5.2014226),
            lm(179.8308000, 2.8558632, -17.3958130, -0.1439557),
        ],
    }
}

/// Upper body (everything above the hips, one rigid mass): mass, kg.
pub const UPPER_BODY_MASS: f64 = 1879.0305 * G;
/// Upper body centre of mass in UKKS, metres.
pub const UPPER_BODY_COM: [f64; 3] = [-5.5616935 * MM, -0.26180284 * MM, 111.41225 * MM];

/// Table 5.4: foot contact rectangle corners in the foot frame (x, y), metres,
/// both feet. The sole is 127 x 54 mm with the force sensor (foot frame origin)
/// in its rear third.
pub const FOOT_CORNERS: [[f64; 2]; 4] =
    [[98.5 * MM, -27.0 * MM], [98.5 * MM, 27.0 * MM], [-28.5 * MM, 27.0 * MM], [-28.5 * MM, -27.0 * MM]];

/// Stall torque of a Dynamixel DX-117 (N m), as the thesis gives it: the URDF's
/// actuator effort limit and the idealised servo's torque clamp. (The servo
/// model of the sim crate uses the datasheet's 3.7 N m at 18.5 V, scaled to
/// the supply voltage.)
pub const DX117_STALL_TORQUE_NM: f64 = 3.6;

/// Table 4.1: allowed deflection of each joint's motor from the middle of its range,
/// degrees, as (`+` deflection, `-` deflection), per side, joints 1..6.
pub fn joint_range_table_deg(side: Side) -> [(f64, f64); 6] {
    match side {
        Side::Left => [(148.0, 20.0), (150.0, 150.0), (93.0, 125.0), (128.0, 86.0), (50.0, 126.0), (90.0, 90.0)],
        Side::Right => [(148.0, 20.0), (150.0, 150.0), (125.0, 93.0), (86.0, 128.0), (126.0, 50.0), (90.0, 90.0)],
    }
}

/// Motor angle at the zero pose: the middle of the DX-117's 300 deg range, radians.
pub const MOTOR_MIDDLE: f64 = 5.0 / 6.0 * PI;
/// Full range of a DX-117, radians (0..300 deg).
pub const MOTOR_RANGE: f64 = 5.0 / 3.0 * PI;

/// Sign `sigma` of section 5.1.4, with `delta = sigma * (chi - 5/6 pi)`:
/// left leg -1 for every joint; right leg -1 for joints 1, 2, 6 and +1 for 3, 4, 5.
///
/// `joint` is 0-based (0 = hip roll .. 5 = ankle roll).
pub fn motor_sign(side: Side, joint: usize) -> f64 {
    match (side, joint) {
        (Side::Right, 2..=4) => 1.0,
        _ => -1.0,
    }
}

/// Joint angle delta from motor angle chi (5.1.4), radians.
pub fn joint_from_motor(side: Side, joint: usize, chi: f64) -> f64 {
    motor_sign(side, joint) * (chi - MOTOR_MIDDLE)
}

/// Motor angle chi from joint angle delta (5.1.4), radians.
pub fn motor_from_joint(side: Side, joint: usize, delta: f64) -> f64 {
    MOTOR_MIDDLE + motor_sign(side, joint) * delta
}

/// The reading of Table 4.1 this project adopts: the table limits the
/// motor-relative angle `m = chi - 150 deg` to `[-minus, +plus]`; with
/// `delta = sigma * m` that gives the joint range in delta returned here as
/// `(lower, upper)`, radians. Under this reading both legs get the same
/// sagittal ranges (delta3 in [-93, 125], delta4 in [-128, 86], delta5 in
/// [-50, 126] degrees), as a mirror-symmetric robot must. Change the reading
/// here and only here (the URDF generator and the model's checks follow).
pub fn joint_range(side: Side, joint: usize) -> (f64, f64) {
    let (plus, minus) = joint_range_table_deg(side)[joint];
    let (m_lo, m_hi) = (-minus.to_radians(), plus.to_radians());
    let s = motor_sign(side, joint);
    let (a, b) = (s * m_lo, s * m_hi);
    (a.min(b), a.max(b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn sagittal_ranges_are_mirror_symmetric_under_the_adopted_reading() {
        let expect_deg = [(2, -93.0, 125.0), (3, -128.0, 86.0), (4, -50.0, 126.0)];
        for side in [Side::Left, Side::Right] {
            for (j, lo, hi) in expect_deg {
                let (l, h) = joint_range(side, j);
                assert_relative_eq!(l.to_degrees(), lo, epsilon = 1e-12);
                assert_relative_eq!(h.to_degrees(), hi, epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn motor_mapping_round_trips_and_centres_at_150_deg() {
        for side in [Side::Left, Side::Right] {
            for j in 0..6 {
                assert_relative_eq!(motor_from_joint(side, j, 0.0).to_degrees(), 150.0, epsilon = 1e-12);
                let d = 0.3 - 0.1 * j as f64;
                assert_relative_eq!(joint_from_motor(side, j, motor_from_joint(side, j, d)), d, epsilon = 1e-15);
            }
        }
        // 5.1.4: right knee delta = +chi - 5/6 pi, left knee delta = -chi + 5/6 pi.
        let chi = 160f64.to_radians();
        assert_relative_eq!(joint_from_motor(Side::Right, 3, chi).to_degrees(), 10.0, epsilon = 1e-12);
        assert_relative_eq!(joint_from_motor(Side::Left, 3, chi).to_degrees(), -10.0, epsilon = 1e-12);
    }

    #[test]
    fn joint_ranges_stay_inside_the_motor_range() {
        for side in [Side::Left, Side::Right] {
            for j in 0..6 {
                let (lo, hi) = joint_range(side, j);
                for d in [lo, hi] {
                    let chi = motor_from_joint(side, j, d);
                    assert!((-1e-12..=MOTOR_RANGE + 1e-12).contains(&chi), "{side:?} joint {j}: chi {chi}");
                }
            }
        }
    }
}
