//! The URDF model against the thesis itself: an independent implementation of the
//! DH chain of Table 5.2 (eq. 5.1, written out here from the spec, not taken from
//! the crate), the zero-pose foot points (5.3-5.5), masses and the centre of mass
//! (Table 5.3, eq. 5.2), the foot rectangle (Table 5.4) and joint ranges (Table 4.1).

use approx::assert_relative_eq;
use biped_model::{LegJoints, Robot, Side, urdf_gen};
use nalgebra::{Matrix4, Point3, Vector3, Vector4};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

// Table 5.1, mm (this test's own copy).
const L: [f64; 9] = [0.0, 23.8, 12.9, 91.0, 106.7, 14.4, 45.0, 35.0, 9.5];

fn rot_x(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(1., 0., 0., 0., 0., c, -s, 0., 0., s, c, 0., 0., 0., 0., 1.)
}
fn rot_y(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(c, 0., s, 0., 0., 1., 0., 0., -s, 0., c, 0., 0., 0., 0., 1.)
}
fn trans(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    Matrix4::new(1., 0., 0., x, 0., 1., 0., y, 0., 0., 1., z, 0., 0., 0., 1.)
}

/// Eq. 5.1: T(n-1 -> n) = RotX(theta) Trans(d,0,0) Trans(0,a,0) RotY(alpha).
fn dh(theta: f64, d: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    rot_x(theta) * trans(d, 0., 0.) * trans(0., a, 0.) * rot_y(alpha)
}

/// DH frames 0..=7 of Table 5.2 (in metres), for joint angles delta.
fn dh_frames(side: Side, delta: &[f64; 6]) -> [Matrix4<f64>; 8] {
    use std::f64::consts::FRAC_PI_2 as H;
    let mm = 1e-3;
    let kb = (L[5] / L[4]).atan();
    let d5 = if side == Side::Left { L[8] } else { -L[8] };
    // (a, d, alpha, theta)
    let rows = [
        (0.0, 0.0, H, delta[0]),
        (L[2], L[1], -H, delta[1] + H),
        (L[3], 0.0, 0.0, delta[2] - H),
        ((L[4] * L[4] + L[5] * L[5]).sqrt(), 0.0, 0.0, delta[3] + kb),
        (0.0, d5, -H, delta[4] - kb),
        (L[6], -L[7], 0.0, delta[5]),
        (0.0, 0.0, 0.0, H),
    ];
    let mut out = [Matrix4::identity(); 8];
    for (n, (a, d, alpha, theta)) in rows.iter().enumerate() {
        out[n + 1] = out[n] * dh(*theta, d * mm, a * mm, *alpha);
    }
    out
}

fn random_q(rng: &mut StdRng) -> [f64; 6] {
    std::array::from_fn(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
}

#[test]
fn zero_pose_foot_points_match_eqs_5_3_to_5_5() {
    let robot = Robot::thesis();
    for (side, y) in [(Side::Left, -9.5e-3), (Side::Right, 9.5e-3)] {
        let p = robot.leg(side).bbks_from_foot(&LegJoints::zeros()).translation.vector;
        assert!((p - Vector3::new(-7.7e-3, y, -266.5e-3)).amax() < 1e-9, "{side} foot at {p:?}");
    }
}

#[test]
fn urdf_frames_equal_the_dh_chain_over_random_configurations() {
    let robot = Robot::thesis();
    let mut rng = StdRng::seed_from_u64(20070101);
    for side in Side::BOTH {
        let leg = robot.leg(side);
        for case in 0..1000 {
            let delta = random_q(&mut rng);
            let frames = leg.frames(&LegJoints::from_row_slice(&delta));
            let dhf = dh_frames(side, &delta);
            // URDF joint frame k (0-based) = DH frame k turned by its joint: DH frame k+1 lies
            // at the same origin up to DH's constant part; compare the joint frame with
            // DH frame k * RotX(theta_k+1).
            let thetas = [
                delta[0],
                delta[1] + std::f64::consts::FRAC_PI_2,
                delta[2] - std::f64::consts::FRAC_PI_2,
                delta[3] + (L[5] / L[4]).atan(),
                delta[4] - (L[5] / L[4]).atan(),
                delta[5],
            ];
            for k in 0..6 {
                let want = dhf[k] * rot_x(thetas[k]);
                let got = frames.bbks_from_joint[k].to_homogeneous();
                let dp = (want.fixed_view::<3, 1>(0, 3) - got.fixed_view::<3, 1>(0, 3)).amax();
                assert!(dp < 1e-9, "{side} case {case} joint {k}: origin off by {dp} m");
                let dr = (want.fixed_view::<3, 3>(0, 0) - got.fixed_view::<3, 3>(0, 0)).amax();
                assert!(dr < 1e-9, "{side} case {case} joint {k}: rotation off by {dr}");
            }
            let foot = frames.bbks_from_foot.to_homogeneous();
            let dp = (dhf[7] * Vector4::new(0., 0., 0., 1.) - foot * Vector4::new(0., 0., 0., 1.)).amax();
            let dr = (dhf[7].fixed_view::<3, 3>(0, 0) - foot.fixed_view::<3, 3>(0, 0)).amax();
            assert!(dp < 1e-9 && dr < 1e-9, "{side} case {case}: foot frame off by {dp} m / {dr}");
        }
    }
}

#[test]
fn total_mass_is_table_5_3() {
    let robot = Robot::thesis();
    let leg_g = 92.72153 + 15.302372 + 164.51297 + 29.861605 + 86.548069 + 179.8308;
    // The issue quotes the leg as 568.777 g: the table's sum rounded to the milligram.
    assert_relative_eq!(leg_g, 568.777, epsilon = 5e-4);
    assert_relative_eq!(robot.total_mass(), (1879.0305 + 2.0 * 568.777) * 1e-3, epsilon = 1e-6);
    // And exactly the table's sum.
    assert_relative_eq!(robot.total_mass(), (1879.0305 + 2.0 * leg_g) * 1e-3, epsilon = 1e-12);
}

#[test]
fn zero_pose_com_matches_eq_5_2_worked_from_the_tables() {
    // Eq. 5.2 by hand: link masses and centres of mass from Table 5.3 placed by the
    // independent DH chain, plus the upper body; hips at UKKS y = +/-50 mm.
    let table_left = [
        (92.7215300, [-4.4234198, -14.0188990, 0.3597805]),
        (15.3023720, [1.2132379, -6.4567850, 11.8765470]),
        (164.5129700, [14.9749620, -45.5000000, 0.0000000]),
        (29.8616050, [4.5686886, -43.2604700, -1.7063145]),
        (86.5480690, [-2.7180418, 13.5969630, -5.2014226]),
        (179.8308000, [2.8558632, -17.3958130, 0.1439557]),
    ];
    let table_right = [
        (92.7215300, [-4.4234198, 14.0188990, 0.3597805]),
        (15.3023720, [-1.2132379, -6.4567850, 11.8765470]),
        (164.5129700, [-14.9749620, -45.5000000, 0.0000000]),
        (29.8616050, [-4.5686886, -43.2604700, -1.7063145]),
        (86.5480690, [-2.7180418, 13.5969630, 5.2014226]),
        (179.8308000, [2.8558632, -17.3958130, -0.1439557]),
    ];
    let mut sum = Vector3::new(-5.5616935, -0.26180284, 111.41225) * 1879.0305;
    let mut mass = 1879.0305;
    for (side, table, hip_y) in [(Side::Left, table_left, 50.0), (Side::Right, table_right, -50.0)] {
        let frames = dh_frames(side, &[0.0; 6]);
        for (n, (m, s)) in table.iter().enumerate() {
            let p = frames[n + 1] * Vector4::new(s[0] * 1e-3, s[1] * 1e-3, s[2] * 1e-3, 1.0);
            sum += (Vector3::new(p.x, p.y, p.z) * 1e3 + Vector3::new(0.0, hip_y, 0.0)) * *m;
            mass += m;
        }
    }
    let want_mm = sum / mass;
    let got = Robot::thesis().com_in_ukks(&LegJoints::zeros(), &LegJoints::zeros());
    assert!((got.coords * 1e3 - want_mm).amax() < 1e-9, "COM {got:?} m vs {want_mm:?} mm");
    // Sanity of the hand computation itself: roughly over the hip midpoint, above it.
    assert!(want_mm.x.abs() < 10.0 && want_mm.y.abs() < 1.0 && want_mm.z > 0.0);
}

#[test]
fn com_follows_the_configuration() {
    // Bending both knees forward moves leg mass forward/up: the COM must move.
    let r = Robot::thesis();
    let z = r.com_in_ukks(&LegJoints::zeros(), &LegJoints::zeros());
    let q = r.leg(Side::Left).knee_seed(biped_model::Knee::Forward);
    let bent = r.com_in_ukks(&q, &q);
    assert!((bent - z).norm() > 1e-3, "COM moved only {} m", (bent - z).norm());
}

#[test]
fn sole_rectangle_is_table_5_4() {
    let robot = Robot::thesis();
    let want = [[98.5, -27.0], [98.5, 27.0], [-28.5, 27.0], [-28.5, -27.0]];
    for side in Side::BOTH {
        let leg = robot.leg(side);
        for (c, w) in leg.sole_corners.iter().zip(want) {
            assert!((c.x * 1e3 - w[0]).abs() < 1e-9 && (c.y * 1e3 - w[1]).abs() < 1e-9, "{side}: {c:?} vs {w:?}");
        }
        assert!(leg.sole_z.abs() < 1e-12);
        // In UKKS at the zero pose the sole is flat at z = -266.5 mm.
        for c in robot.sole_corners_in_ukks(side, &LegJoints::zeros()) {
            assert_relative_eq!(c.z, -0.2665, epsilon = 1e-12);
        }
    }
}

#[test]
fn urdf_limits_and_effort_follow_table_4_1_reading() {
    let robot = Robot::thesis();
    // The adopted reading, written out in degrees: both legs alike.
    let want = [(-148.0, 20.0), (-150.0, 150.0), (-93.0, 125.0), (-128.0, 86.0), (-50.0, 126.0), (-90.0, 90.0)];
    for side in Side::BOTH {
        for (j, (lo, hi)) in robot.leg(side).joints.iter().zip(want) {
            assert_relative_eq!(j.lower.to_degrees(), lo, epsilon = 1e-9);
            assert_relative_eq!(j.upper.to_degrees(), hi, epsilon = 1e-9);
            assert_relative_eq!(j.effort, 3.6);
        }
    }
}

#[test]
fn committed_urdf_is_the_generators_output() {
    let file = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/fellmann_biped.urdf")).unwrap();
    assert!(
        file == urdf_gen::thesis_urdf(),
        "assets/fellmann_biped.urdf is stale: regenerate with `cargo run urdf > assets/fellmann_biped.urdf`"
    );
}

#[test]
fn inertia_tensors_are_physical() {
    // Positive definite and obeying the triangle inequality of principal moments.
    let robot = Robot::thesis();
    let mut links = vec![&robot.torso];
    for leg in robot.legs() {
        links.extend(leg.links.iter());
    }
    for l in links {
        let eig = l.inertia.symmetric_eigen().eigenvalues;
        let (a, b, c) = (eig[0], eig[1], eig[2]);
        assert!(a > 0.0 && b > 0.0 && c > 0.0, "{}: {eig:?}", l.name);
        assert!(a + b >= c - 1e-15 && a + c >= b - 1e-15 && b + c >= a - 1e-15, "{}: {eig:?}", l.name);
    }
    // Table 5.3 gives the thigh COM at y = -45.5 mm in DH frame 3 (at the knee); in the
    // URDF thigh frame (at the hip pitch axis, y along the thigh) that is l3 - 45.5 = 45.5 mm.
    let thigh = &robot.leg(Side::Left).links[2];
    let want = Point3::new(14.974962e-3, 45.5e-3, 0.0);
    assert!((thigh.com - want).amax() < 1e-12, "thigh COM {:?}", thigh.com);
}
