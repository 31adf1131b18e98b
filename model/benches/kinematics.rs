//! Kinematics benchmarks, with openrr's `k` crate on the same URDF legs as the peer.
//!
//! `cargo bench -p biped-model --bench kinematics`
//!
//! Both libraries solve IK by Newton on the 6x6 Jacobian with an LU solve; `k` is
//! configured with a full Newton step (multiplier 1.0) and 1e-9 m / 1e-9 rad
//! tolerances, ours with its defaults (1e-10 m / 1e-10 rad).
#![allow(missing_docs, reason = "criterion's macros generate undocumented items")]

use biped_model::{FootPose, IkConfig, LegJoints, Robot, Side};
use criterion::{Criterion, criterion_group, criterion_main};
use k::InverseKinematicsSolver;
use nalgebra::{Isometry3, Point3};
use std::hint::black_box;

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/fellmann_biped.urdf");

/// A walking-like path per leg: lowered by 40 mm, swaying 50 mm sideways and
/// stepping 30 mm, sampled densely (20 ms at the thesis's 2 s steps).
fn path(robot: &Robot, side: Side, n: usize) -> Vec<Isometry3<f64>> {
    let p0 = robot.leg(side).bbks_from_foot(&LegJoints::zeros()).translation.vector;
    (0..n)
        .map(|i| {
            let s = i as f64 / n as f64 * std::f64::consts::TAU;
            FootPose::flat(Point3::new(p0.x + 0.015 * s.sin(), p0.y + 0.05 * s.cos(), p0.z + 0.04 + 0.01 * s.sin()))
                .to_isometry()
        })
        .collect()
}

fn to_k(iso: &Isometry3<f64>) -> k::Isometry3<f64> {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    k::Isometry3::from_parts(
        k::Translation3::new(t.x, t.y, t.z),
        k::UnitQuaternion::from_quaternion(k::nalgebra::Quaternion::new(q.w, q.i, q.j, q.k)),
    )
}

fn bench(c: &mut Criterion) {
    let robot = Robot::thesis();
    let cfg = IkConfig::default();
    let q = LegJoints::new(0.05, -0.02, -0.4, 0.8, -0.4, -0.05);

    // The peer: k's serial chains from the same URDF, checked against our FK first.
    let chain = k::Chain::<f64>::from_urdf_file(URDF).expect("k loads the URDF");
    let k_legs: Vec<k::SerialChain<f64>> = ["l_sole_joint", "r_sole_joint"]
        .iter()
        .map(|end| k::SerialChain::from_end(chain.find(end).expect("sole joint in k's chain")))
        .collect();
    for (side, arm) in Side::BOTH.iter().zip(&k_legs) {
        assert_eq!(arm.dof(), 6);
        arm.set_joint_positions(q.as_slice()).unwrap();
        arm.update_transforms();
        let ours = robot.leg(*side).ukks_from_bbks * robot.leg(*side).bbks_from_foot(&q);
        let theirs = arm.end_transform();
        let d = (ours.translation.vector.x - theirs.translation.vector.x).abs()
            + (ours.translation.vector.z - theirs.translation.vector.z).abs();
        assert!(d < 1e-9, "k and biped-model disagree on FK of the {side} leg by {d} m");
    }

    let mut g = c.benchmark_group("fk_both_legs");
    g.bench_function("biped-model", |b| {
        b.iter(|| {
            let l = robot.leg(Side::Left).frames(black_box(&q));
            let r = robot.leg(Side::Right).frames(black_box(&q));
            black_box((l, r))
        })
    });
    g.bench_function("k", |b| {
        b.iter(|| {
            for arm in &k_legs {
                arm.set_joint_positions_unchecked(black_box(q.as_slice()));
                arm.update_transforms();
                black_box(arm.end_transform());
            }
        })
    });
    g.finish();

    let mut g = c.benchmark_group("jacobian_one_leg");
    g.bench_function("biped-model", |b| b.iter(|| black_box(robot.leg(Side::Left).jacobian(black_box(&q)))));
    g.bench_function("k", |b| {
        b.iter(|| {
            k_legs[0].set_joint_positions_unchecked(black_box(q.as_slice()));
            k_legs[0].update_transforms();
            black_box(k::jacobian(&k_legs[0]))
        })
    });
    g.finish();

    // Warm start: each sample solved from the previous sample's solution.
    let n = 400;
    let paths: Vec<Vec<Isometry3<f64>>> = Side::BOTH.iter().map(|s| path(&robot, *s, n)).collect();
    let solutions: Vec<Vec<LegJoints>> = Side::BOTH
        .iter()
        .zip(&paths)
        .map(|(s, p)| {
            let leg = robot.leg(*s);
            let mut seed = LegJoints::zeros();
            p.iter()
                .map(|t| {
                    seed = leg.ik(t, &seed, &cfg).expect("path is reachable").q;
                    seed
                })
                .collect()
        })
        .collect();
    let k_solver = k::JacobianIkSolver::new(1e-9, 1e-9, 1.0, 50);
    let k_targets: Vec<Vec<k::Isometry3<f64>>> = Side::BOTH
        .iter()
        .zip(&paths)
        .map(|(s, p)| p.iter().map(|t| to_k(&(robot.leg(*s).ukks_from_bbks * t))).collect())
        .collect();

    let mut g = c.benchmark_group("ik_both_legs_warm");
    let mut i = 0;
    g.bench_function("biped-model", |b| {
        b.iter(|| {
            i = (i + 1) % n;
            let prev = (i + n - 1) % n;
            for (s, side) in Side::BOTH.iter().enumerate() {
                let sol = robot.leg(*side).ik(&paths[s][i], &solutions[s][prev], &cfg).unwrap();
                black_box(sol);
            }
        })
    });
    let mut i = 0;
    g.bench_function("k", |b| {
        b.iter(|| {
            i = (i + 1) % n;
            let prev = (i + n - 1) % n;
            for (s, arm) in k_legs.iter().enumerate() {
                arm.set_joint_positions_unchecked(solutions[s][prev].as_slice());
                k_solver.solve(arm, &k_targets[s][i]).unwrap();
            }
        })
    });
    g.finish();

    // Cold start: from the zero pose to the lowered start of the gait.
    let mut g = c.benchmark_group("ik_both_legs_from_zero");
    let targets: Vec<Isometry3<f64>> = paths.iter().map(|p| p[0]).collect();
    g.bench_function("biped-model", |b| {
        b.iter(|| {
            for (s, side) in Side::BOTH.iter().enumerate() {
                black_box(robot.leg(*side).ik(&targets[s], &LegJoints::zeros(), &cfg).unwrap());
            }
        })
    });
    let zeros = [0.0; 6];
    g.bench_function("k", |b| {
        b.iter(|| {
            for (s, arm) in k_legs.iter().enumerate() {
                arm.set_joint_positions_unchecked(&zeros);
                k_solver.solve(arm, &k_targets[s][0]).unwrap();
            }
        })
    });
    g.finish();

    c.bench_function("com_whole_robot", |b| b.iter(|| black_box(robot.com_in_ukks(black_box(&q), black_box(&q)))));
}

criterion_group!(benches, bench);
criterion_main!(benches);
