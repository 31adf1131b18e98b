//! Jacobian, inverse kinematics and joint velocities: against finite differences
//! and the invariant FK(IK(x)) = x.

use biped_model::{FootPose, IkConfig, IkFailure, Knee, LegJoints, Robot, Side};
use nalgebra::{Point3, Vector3, Vector6};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

#[test]
fn analytic_jacobian_equals_finite_differences() {
    // Central differences with h = 1e-6 rad have truncation error ~h^2 * |f'''| and
    // rounding ~1e-16 / h, both far below the 1e-7 tolerance used here.
    let robot = Robot::thesis();
    let mut rng = StdRng::seed_from_u64(7);
    let h = 1e-6;
    for side in Side::BOTH {
        let leg = robot.leg(side);
        for case in 0..200 {
            let q = LegJoints::from_fn(|_, _| rng.random_range(-1.5..1.5));
            let jac = leg.jacobian(&q);
            let base = leg.bbks_from_foot(&q);
            for k in 0..6 {
                let mut qp = q;
                let mut qm = q;
                qp[k] += h;
                qm[k] -= h;
                let (fp, fm) = (leg.bbks_from_foot(&qp), leg.bbks_from_foot(&qm));
                let v = (fp.translation.vector - fm.translation.vector) / (2.0 * h);
                // Angular part: rotation vector of R(q+h) R(q-h)^T over 2h.
                let w = (fp.rotation * fm.rotation.inverse()).scaled_axis() / (2.0 * h);
                let fd = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
                let err = (jac.column(k) - fd).amax();
                assert!(err < 1e-7, "{side} case {case} column {k}: |J - FD| = {err}");
            }
            let _ = base;
        }
    }
}

/// Foot poses on a grid around the gait's working volume (BBKS, metres).
fn reachable_grid(side: Side) -> Vec<FootPose> {
    let y0 = if side == Side::Left { -0.0095 } else { 0.0095 };
    let mut out = Vec::new();
    for dx in [-0.04, -0.02, 0.0, 0.02, 0.04] {
        for dy in [-0.05, -0.025, 0.0, 0.025, 0.05] {
            for z in [-0.25, -0.235, -0.2265, -0.21, -0.19] {
                for (roll, pitch, yaw) in [(0.0, 0.0, 0.0), (0.1, -0.1, 0.2)] {
                    out.push(FootPose { position: Point3::new(-0.0077 + dx, y0 + dy, z), roll, pitch, yaw });
                }
            }
        }
    }
    out
}

#[test]
fn fk_of_ik_is_the_target_on_a_grid_of_reachable_poses() {
    let robot = Robot::thesis();
    let cfg = IkConfig::default();
    for side in Side::BOTH {
        let leg = robot.leg(side);
        for knee in [Knee::Backward, Knee::Forward] {
            for target in reachable_grid(side) {
                let iso = target.to_isometry();
                let seed = if knee == Knee::Forward { leg.knee_seed(knee) } else { LegJoints::zeros() };
                let sol = leg
                    .ik_knee(&iso, &seed, knee, &IkConfig { check_limits: false, ..cfg })
                    .unwrap_or_else(|e| panic!("{side} {knee} knee, target {target:?}: {e}"));
                assert_eq!(leg.knee_branch(&sol.q), knee, "{side}: target {target:?}");
                let got = leg.bbks_from_foot(&sol.q);
                let dp = (got.translation.vector - iso.translation.vector).norm();
                let dr = (got.rotation * iso.rotation.inverse()).angle();
                assert!(dp < 1e-9 && dr < 1e-9, "{side} {knee}: FK(IK) off by {dp} m / {dr} rad for {target:?}");
                for a in sol.q.iter() {
                    assert!(*a > -std::f64::consts::PI && *a <= std::f64::consts::PI, "angle {a} outside (-pi, pi]");
                }
            }
        }
    }
}

#[test]
fn warm_started_ik_needs_few_iterations_along_a_dense_path() {
    let robot = Robot::thesis();
    let leg = robot.leg(Side::Left);
    let mut q = leg
        .ik(
            &FootPose::flat(Point3::new(-0.0077, -0.0095, -0.2265)).to_isometry(),
            &LegJoints::zeros(),
            &IkConfig::default(),
        )
        .unwrap()
        .q;
    for i in 0..=100 {
        let s = i as f64 / 100.0;
        let target = FootPose::flat(Point3::new(-0.0077 + 0.015 * s, -0.0095 - 0.05 * s, -0.2265 + 0.02 * s));
        let sol = leg.ik(&target.to_isometry(), &q, &IkConfig::default()).unwrap();
        assert!(sol.iterations <= 3, "sample {i}: {} iterations", sol.iterations);
        q = sol.q;
    }
}

#[test]
fn zero_pose_newton_shortening_bends_the_knee_backward() {
    // Section 3 / 5.3.1: a Newton solve from the zero pose bends the knee bird-like.
    let robot = Robot::thesis();
    for side in Side::BOTH {
        let leg = robot.leg(side);
        let p0 = leg.bbks_from_foot(&LegJoints::zeros()).translation.vector;
        let target = FootPose::flat(Point3::from(p0 + Vector3::new(0.0, 0.0, 0.04)));
        let sol = leg.ik(&target.to_isometry(), &LegJoints::zeros(), &IkConfig::default()).unwrap();
        assert_eq!(leg.knee_branch(&sol.q), Knee::Backward, "{side}: {:?}", sol.q);
        let fwd = leg.ik_knee(&target.to_isometry(), &LegJoints::zeros(), Knee::Forward, &IkConfig::default()).unwrap();
        assert_eq!(leg.knee_branch(&fwd.q), Knee::Forward);
        assert!(fwd.q[3] * sol.q[3] < 0.0, "the two branches bend the knee in opposite directions");
    }
}

#[test]
fn unreachable_pose_is_outside_the_workspace() {
    let robot = Robot::thesis();
    for side in Side::BOTH {
        let leg = robot.leg(side);
        for target in [Point3::new(0.0, 0.0, -0.40), Point3::new(0.25, 0.0, -0.15), Point3::new(0.0, 0.0, -0.268)] {
            let r = leg.ik(&FootPose::flat(target).to_isometry(), &LegJoints::zeros(), &IkConfig::default());
            assert!(matches!(r, Err(IkFailure::OutsideWorkspace { .. })), "{side} {target:?}: {r:?}");
            assert_eq!(r.unwrap_err().thesis_code(), 1);
        }
    }
}

#[test]
fn pose_past_a_joint_limit_names_the_joint() {
    let robot = Robot::thesis();
    for side in Side::BOTH {
        let leg = robot.leg(side);
        // Knee bent backwards to 100 deg (range ends at 86 deg): reachable, but past the limit.
        let q = LegJoints::new(0.0, 0.0, -0.8, 100f64.to_radians(), -0.9, 0.0);
        let target = leg.bbks_from_foot(&q);
        let seed = LegJoints::new(0.0, 0.0, -0.7, 90f64.to_radians(), -0.8, 0.0);
        match leg.ik(&target, &seed, &IkConfig::default()) {
            Err(IkFailure::JointLimit { joint, index, value_rad, upper_rad, .. }) => {
                assert_eq!(joint, format!("{}_knee", side.prefix()));
                assert_eq!(index, 3);
                assert!((value_rad.to_degrees() - 100.0).abs() < 1e-6 && value_rad > upper_rad);
            }
            other => panic!("{side}: expected a knee joint-limit failure, got {other:?}"),
        }
        // Foot yawed by 160 deg (knees bent, so the leg can reach): only the hip yaw
        // (range +/-150 deg) can turn it that far.
        let p = leg.bbks_from_foot(&LegJoints::zeros()).translation.vector + Vector3::new(0.0, 0.0, 0.04);
        let yawed = FootPose { position: Point3::from(p), roll: 0.0, pitch: 0.0, yaw: 160f64.to_radians() };
        let seed = LegJoints::new(0.0, 150f64.to_radians(), 0.0, 0.0, 0.0, 0.0);
        match leg.ik(&yawed.to_isometry(), &seed, &IkConfig::default()) {
            Err(e @ IkFailure::JointLimit { .. }) => {
                assert_eq!(e.thesis_code(), 2);
                let IkFailure::JointLimit { joint, .. } = e else { unreachable!() };
                assert_eq!(joint, format!("{}_hip_yaw", side.prefix()));
            }
            other => panic!("{side}: expected a hip-yaw joint-limit failure, got {other:?}"),
        }
    }
}

#[test]
fn joint_velocities_reproduce_the_foot_twist() {
    // 3.30-3.32: qdot = J^-1 sdot, so J qdot = sdot, and FK moves as predicted.
    let robot = Robot::thesis();
    let leg = robot.leg(Side::Right);
    let q = LegJoints::new(0.05, 0.02, -0.5, 1.0, -0.5, -0.05);
    let v = Vector3::new(0.02, -0.01, 0.05);
    let w = Vector3::new(0.0, 0.0, 0.0);
    let qd = leg.joint_velocities(&q, &v, &w).unwrap();
    let dt = 1e-6;
    let a = leg.bbks_from_foot(&(q - qd * dt));
    let b = leg.bbks_from_foot(&(q + qd * dt));
    let vel = (b.translation.vector - a.translation.vector) / (2.0 * dt);
    assert!((vel - v).amax() < 1e-8, "FK velocity {vel:?} vs twist {v:?}");
    let rot = (b.rotation * a.rotation.inverse()).scaled_axis() / (2.0 * dt);
    assert!(rot.amax() < 1e-8, "foot turned at {rot:?} rad/s");
}

#[test]
fn rpy_convention_round_trips() {
    let mut rng = StdRng::seed_from_u64(3);
    for _ in 0..1000 {
        let p = FootPose {
            position: Point3::new(0.1, 0.2, 0.3),
            roll: rng.random_range(-3.0..3.0),
            pitch: rng.random_range(-1.5..1.5),
            yaw: rng.random_range(-3.0..3.0),
        };
        let back = FootPose::from_isometry(&p.to_isometry());
        assert!(
            (back.roll - p.roll).abs() < 1e-9 && (back.pitch - p.pitch).abs() < 1e-9 && (back.yaw - p.yaw).abs() < 1e-9
        );
    }
}
