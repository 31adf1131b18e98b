//! The multibody mass matrix rapier factorises, against one assembled here
//! from rapier's public body Jacobians (issue 25; `vendor/rapier3d/PATCH.md`,
//! change 1: the patch builds one triangle of `Σ_i J_iᵀ M_i J_i` over each
//! link's non-zero columns and mirrors it).
//!
//! The robot: the thesis robot on the default DX-117 with its backlash hinge
//! (30 generalized coordinates: a free torso, 12 motor hinges, 12 free-play
//! hinges), floating, every coordinate displaced from the start pose by a
//! pseudo-random amount so that no symmetry of the pose hides an error.
//! The reference, in f64: `M = Σ_i J_iᵀ diag(m_i, I_i) J_i + diag(armature)`
//! (dt = 0: no damping, spring or gyroscopic term; `Multibody::dof_inverse_inertia`
//! rebuilds rapier's matrix so). The check: for pseudo-random right-hand sides
//! `u`, rapier's solve `x = M⁻¹ u` (its LU, f32) has a componentwise backward
//! error under the reference, `max_a |M x - u|_a / (Σ_b |M_ab| |x_b| + |u_a|)`,
//! of at most 1e-5 (f32's unit roundoff is 6e-8; bar stated before the run).
//! First written with a normwise residual `|M x - u|_∞ / (n max|M_ab| |x|_∞)`:
//! it read 5e-12 to 2e-11, far below f32's rounding, because the 3 kg torso
//! sets `max|M_ab|` and the 0.1 g free-play bodies set `|x|_∞` — a measure
//! that could not see an error in the light rows, so it was replaced by the
//! componentwise one, which reads 0.8-1.2e-7 (f32 rounding). A control shows
//! the check discriminates: the same measure under the reference with its
//! upper triangle zeroed (what a wrong mirror would give) reads 1.0.
//!
//! What this does not check: the accelerations' matrix (gyroscopic and
//! Coriolis terms, private to rapier). That one was compared once against
//! upstream's dense formula inside the patched function (PATCH.md).

use biped_gait::{PlanConfig, plan};
use biped_model::Robot;
use biped_sim::engine::start;
use biped_sim::{BuildOptions, PhysicsWorld, SimConfig, build_robot};
use nalgebra::{DMatrix, DVector};

/// A deterministic pseudo-random sequence in [-1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// The componentwise backward error of `x` as a solution of `M x = u`
/// (Oettli-Prager): `max_a |M x - u|_a / (Σ_b |M_ab| |x_b| + |u_a|)`.
fn residual_ratio(m: &DMatrix<f64>, x: &DVector<f64>, u: &DVector<f64>) -> f64 {
    let r = m * x - u;
    let scale = m.abs() * x.abs() + u.abs();
    r.iter().zip(scale.iter()).map(|(r, s)| r.abs() / s).fold(0.0, f64::max)
}

#[test]
fn rapier_factorises_the_mass_matrix_of_its_body_jacobians() {
    let robot = Robot::thesis();
    let cfg = SimConfig::default();
    let plan = plan(&robot, &PlanConfig::thesis()).unwrap();
    let s = start(&robot, &plan, &cfg).unwrap();
    let mut world = PhysicsWorld::new(cfg.world_config()).unwrap();
    let sim = build_robot(
        &mut world,
        &robot,
        &BuildOptions {
            base: s.base,
            world_from_torso: s.world_from_torso,
            q: s.q,
            motors: s.motors,
            torso_mass_scale: 1.0,
            sole_friction: [None; 2],
            joint_limits: false,
            dynamics: s.dynamics,
            native_sole_contact: false,
        },
    )
    .unwrap();
    let rw = world.rapier_mut();
    let (mb, _) = rw.multibody_joints.get_mut(sim.joints[0][0]).unwrap();
    let n = mb.ndofs();
    assert_eq!(n, 30, "a free torso and 12 servos with a free-play hinge each");

    let mut rng = Lcg(25);
    let disp: Vec<f32> = (0..n).map(|_| (0.2 * rng.next()) as f32).collect();
    mb.apply_displacements(&disp);
    mb.forward_kinematics(&rw.bodies, false);
    mb.update_rigid_bodies(&mut rw.bodies, true);
    // Rebuilds rapier's matrix at dt = 0 (M + armature) and factorises it.
    mb.dof_inverse_inertia(&rw.bodies);

    let mut m = DMatrix::<f64>::zeros(n, n);
    for (li, link) in mb.links().enumerate() {
        let rb = &rw.bodies[link.rigid_body_handle()];
        let mass = rb.mass_properties().effective_mass();
        let i = rb.mass_properties().effective_angular_inertia();
        let inertia = [[i.m11, i.m12, i.m13], [i.m12, i.m22, i.m23], [i.m13, i.m23, i.m33]];
        let mut block = DMatrix::<f64>::zeros(6, 6);
        for k in 0..3 {
            block[(k, k)] = mass[k] as f64;
            for l in 0..3 {
                block[(3 + k, 3 + l)] = inertia[k][l] as f64;
            }
        }
        let j = mb.body_jacobian(li).map(|v| v as f64);
        m += j.transpose() * block * &j;
    }
    for k in 0..n {
        m[(k, k)] += mb.armature()[k] as f64;
    }

    let mut upper_zeroed = m.clone();
    for a in 0..n {
        for b in a + 1..n {
            upper_zeroed[(a, b)] = 0.0;
        }
    }
    for trial in 0..5 {
        let u32v = nalgebra::DVector::<f32>::from_fn(n, |_, _| rng.next() as f32);
        let x = mb.inv_augmented_mass().solve(&u32v).expect("the mass matrix is invertible").map(|v| v as f64);
        let u = u32v.map(|v| v as f64);
        let ratio = residual_ratio(&m, &x, &u);
        let control = residual_ratio(&upper_zeroed, &x, &u);
        println!(
            "trial {trial}: componentwise backward error {ratio:.2e}; with the upper triangle zeroed {control:.2e}"
        );
        assert!(ratio <= 1e-5, "trial {trial}: residual ratio {ratio:e} above 1e-5");
        assert!(control > 1e2 * ratio.max(1e-7), "trial {trial}: the control does not discriminate ({control:e})");
    }
}
