//! The whole trajectory check (6.3.3) of the thesis's parameter set, held against
//! invariants: every IK converges, FK reproduces every target, angles are continuous,
//! the COG and polygon agree with the model computed independently here.

use biped_gait::{Interpolation, PlanConfig, Support, plan};
use biped_model::{Knee, Robot, Side};
use nalgebra::Point2;

fn thesis_plan(interp: Interpolation, knee: Knee) -> biped_gait::Plan {
    let robot = Robot::thesis();
    plan(&robot, &PlanConfig { interp, knee, ..PlanConfig::thesis() }).expect("valid thesis configuration")
}

#[test]
fn thesis_plan_solves_every_sample_and_fk_reproduces_the_targets() {
    let robot = Robot::thesis();
    for interp in [Interpolation::None, Interpolation::Cubic, Interpolation::BSpline] {
        for knee in [Knee::Backward, Knee::Forward] {
            let p = thesis_plan(interp, knee);
            if interp != Interpolation::None {
                assert_eq!(p.samples.len(), 401, "{interp}: 8 s every 20 ms");
            }
            assert!(p.ik_ok(), "{interp} {knee}: IK failed: {:?}", p.violations.first());
            for s in &p.samples {
                for side in Side::BOTH {
                    let l = s.leg(side);
                    let foot = robot.leg(side).bbks_from_foot(&l.q);
                    let err = (foot.translation.vector - l.target_in_bbks.coords).norm();
                    assert!(err < 1e-6, "{interp} {knee} t = {}: {side} foot {err} m from its target", s.t_s);
                    // Feet stay parallel to the ground (section 6).
                    assert!(foot.rotation.angle() < 1e-9, "{side} foot tilted at t = {}", s.t_s);
                    assert_eq!(robot.leg(side).knee_branch(&l.q), knee, "{side} knee switched branch at t = {}", s.t_s);
                }
            }
            // Continuity: no 2 pi jumps; on the 20 ms grid no joint moves more than 0.2 rad
            // between samples (without interpolation the samples are 0.5 s apart).
            let bound = if interp == Interpolation::None { 1.0 } else { 0.2 };
            for w in p.samples.windows(2) {
                for li in 0..2 {
                    let dq = (w[1].legs[li].q - w[0].legs[li].q).amax();
                    assert!(
                        dq < bound,
                        "{interp} {knee}: joint jump of {dq} rad between t = {} and {}",
                        w[0].t_s,
                        w[1].t_s
                    );
                }
            }
        }
    }
}

#[test]
fn thesis_plan_is_statically_stable_as_the_thesis_found() {
    // The thesis's analysis of this set found it statically stable; the margin stays
    // positive over the whole walk with the original (knee-backward) pattern.
    let p = thesis_plan(Interpolation::Cubic, Knee::Backward);
    assert!(p.statically_stable(), "first violation: {:?}", p.violations.first());
    assert!(p.limits_ok());
    assert!(p.min_margin_m() > 0.005, "min margin {} m", p.min_margin_m());
}

#[test]
fn cog_and_polygon_agree_with_the_model() {
    let robot = Robot::thesis();
    let p = thesis_plan(Interpolation::Cubic, Knee::Backward);
    for s in p.samples.iter().step_by(7) {
        let com = robot.com_in_ukks(&s.legs[0].q, &s.legs[1].q);
        assert!((com - s.com_in_ukks).norm() < 1e-12);
        // The polygon holds the corners of exactly the feet the schedule puts down.
        let mut corners: Vec<Point2<f64>> = Vec::new();
        for (side, down) in [(Side::Left, s.support.left_down()), (Side::Right, s.support.right_down())] {
            if down {
                let li = if side == Side::Left { 0 } else { 1 };
                corners.extend(robot.sole_corners_in_ukks(side, &s.legs[li].q).iter().map(|c| Point2::new(c.x, c.y)));
            }
        }
        for v in &s.polygon_in_ukks {
            assert!(corners.iter().any(|c| (c - v).norm() < 1e-12), "hull vertex {v:?} is not a sole corner");
        }
        let expected_vertices = if s.support == Support::Both { 4..=8 } else { 4..=4 };
        assert!(
            expected_vertices.contains(&s.polygon_in_ukks.len()),
            "{:?}: {} vertices",
            s.support,
            s.polygon_in_ukks.len()
        );
    }
}

#[test]
fn velocities_reproduce_the_foot_velocity() {
    let robot = Robot::thesis();
    let p = thesis_plan(Interpolation::Cubic, Knee::Backward);
    for s in p.samples.iter().step_by(13) {
        for side in Side::BOTH {
            let l = s.leg(side);
            let (qd, v) = (l.qd.expect("cubic has velocities"), l.target_vel_in_bbks.unwrap());
            let jac = robot.leg(side).jacobian(&l.q);
            let twist = jac * qd;
            assert!((twist.fixed_rows::<3>(0) - v).amax() < 1e-9 && twist.fixed_rows::<3>(3).amax() < 1e-9);
        }
    }
    assert!(!thesis_plan(Interpolation::None, Knee::Backward).has_velocities(), "none: no velocities invented");
}

#[test]
fn a_long_stride_is_rejected_with_time_leg_and_joint() {
    // Small d with large l leaves the workspace (section 6's pitfalls).
    let robot = Robot::thesis();
    let mut cfg = PlanConfig::thesis();
    cfg.params.lowering_m = 0.005;
    cfg.params.step_length_m = 0.120;
    let p = plan(&robot, &cfg).unwrap();
    assert!(!p.feasible() || !p.statically_stable());
    let v = p.violations.first().expect("violations recorded");
    assert!(v.t_s > 0.0 && v.t_s <= 8.0);
    // Large d and h exceed the knee range.
    let mut cfg = PlanConfig::thesis();
    cfg.params.lowering_m = 0.150;
    cfg.params.step_height_m = 0.060;
    let p = plan(&robot, &cfg).unwrap();
    let knee_violation = p.violations.iter().any(|v| {
        matches!(&v.kind, biped_gait::ViolationKind::JointRange { joint, .. } if joint.ends_with("_knee"))
            && v.leg.is_some()
    });
    assert!(knee_violation || !p.ik_ok(), "expected the knee range to be exceeded: {:?}", p.violations.first());
}

#[test]
fn too_small_a_lateral_shift_leaves_the_cog_off_the_stance_foot() {
    let robot = Robot::thesis();
    let mut cfg = PlanConfig::thesis();
    cfg.params.lateral_shift_m = 0.0;
    let p = plan(&robot, &cfg).unwrap();
    assert!(!p.statically_stable());
    let first =
        p.violations.iter().find(|v| matches!(v.kind, biped_gait::ViolationKind::StaticallyUnstable { .. })).unwrap();
    // Unstable only in single support.
    let s = p.samples.iter().find(|s| s.t_s == first.t_s).unwrap();
    assert_ne!(s.support, Support::Both);
}
