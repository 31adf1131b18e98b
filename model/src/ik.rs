//! Inverse kinematics of a foot pose (3.24-3.29): Newton iteration on the 6x6
//! geometric Jacobian, warm-started from a seed.

use crate::{Jacobian, Leg, LegJoints};
use nalgebra::{Isometry3, Vector6};
use std::f64::consts::{PI, TAU};
use thiserror::Error;

/// Solver settings. The defaults converge to well below a micrometre in one or
/// two iterations along a dense trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkConfig {
    /// Iteration cap; not converging within it means "outside the workspace"
    /// (the thesis's criterion).
    pub max_iterations: usize,
    /// Converged when the foot origin is this close to the target, m.
    pub position_tolerance_m: f64,
    /// ... and the orientation error (rotation angle) is below this, rad.
    pub orientation_tolerance_rad: f64,
    /// Largest change of any joint in one Newton step, rad (longer steps are scaled down).
    pub max_step_rad: f64,
    /// The Jacobian counts as singular when its LU factor's smallest pivot is
    /// below this fraction of the largest.
    pub singular_pivot_ratio: f64,
    /// Check the joint ranges of the solution.
    pub check_limits: bool,
}

impl Default for IkConfig {
    fn default() -> Self {
        IkConfig {
            max_iterations: 50,
            position_tolerance_m: 1e-10,
            orientation_tolerance_rad: 1e-10,
            max_step_rad: 0.5,
            singular_pivot_ratio: 1e-10,
            check_limits: true,
        }
    }
}

/// A solved foot pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// Joint angles delta, each in (-pi, pi], rad.
    pub q: LegJoints,
    /// Newton iterations used (0 if the seed already solved it).
    pub iterations: usize,
    /// Remaining position error, m.
    pub position_error_m: f64,
    /// Remaining orientation error, rad.
    pub orientation_error_rad: f64,
}

/// Which way the knee bends (5.3.1). In files and flags: `backward`, `forward`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Knee {
    /// Knee behind the hip-ankle line, bird-like: what a Newton solve from the
    /// zero pose gives when the leg is shortened (the thesis's original pattern).
    Backward,
    /// Knee ahead of the hip-ankle line, human-like (the thesis's modified pattern).
    Forward,
}

impl std::fmt::Display for Knee {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Knee::Backward => "backward",
            Knee::Forward => "forward",
        })
    }
}

impl std::str::FromStr for Knee {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "backward" => Ok(Knee::Backward),
            "forward" => Ok(Knee::Forward),
            other => Err(format!("unknown knee branch `{other}`: expected `backward` or `forward`")),
        }
    }
}

/// Why a foot pose has no (acceptable) solution: the thesis's codes 1 and 2, typed,
/// plus the cases its API folded into them.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum IkFailure {
    /// Not reached within the iteration cap, or farther than the leg can reach (code 1).
    #[error(
        "outside the workspace: after {iterations} iterations the foot is {:.3} mm / {:.4} deg from the target",
        position_error_m * 1e3,
        orientation_error_rad.to_degrees()
    )]
    OutsideWorkspace {
        /// Iterations spent.
        iterations: usize,
        /// Remaining position error, m.
        position_error_m: f64,
        /// Remaining orientation error, rad.
        orientation_error_rad: f64,
        /// The last iterate.
        q: LegJoints,
    },
    /// The Jacobian is singular at an iterate: no Newton step exists there.
    #[error("singular Jacobian at iteration {iteration}: no solution from this configuration")]
    Singular {
        /// The iteration at which it happened.
        iteration: usize,
        /// The configuration.
        q: LegJoints,
    },
    /// Solved, but a joint is outside its range (code 2). `q` is the solution.
    #[error(
        "joint `{joint}` = {:.2} deg is outside its range [{:.2}, {:.2}] deg",
        value_rad.to_degrees(),
        lower_rad.to_degrees(),
        upper_rad.to_degrees()
    )]
    JointLimit {
        /// The joint's URDF name.
        joint: String,
        /// Its index in the leg (0 = hip roll).
        index: usize,
        /// The angle, rad.
        value_rad: f64,
        /// Its lower limit, rad.
        lower_rad: f64,
        /// Its upper limit, rad.
        upper_rad: f64,
        /// The full solution.
        q: LegJoints,
    },
    /// Solved, but only with the knee bent the other way than asked.
    #[error("the pose is only reached with the knee bent {found}, {wanted} was asked")]
    KneeBranch {
        /// The branch asked for.
        wanted: Knee,
        /// The branch found.
        found: Knee,
        /// The solution on the other branch.
        q: LegJoints,
    },
}

impl IkFailure {
    /// The thesis's return code: 1 = outside the workspace (or no step possible), 2 = joint limits.
    pub fn thesis_code(&self) -> u8 {
        match self {
            IkFailure::JointLimit { .. } => 2,
            _ => 1,
        }
    }
}

/// Solves `J x = b` by LU; `None` when the smallest pivot is below `ratio` times the largest.
pub(crate) fn solve6(jac: &Jacobian, b: &Vector6<f64>, ratio: f64) -> Option<Vector6<f64>> {
    let lu = jac.lu();
    let u = lu.u();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for i in 0..6 {
        let p = u[(i, i)].abs();
        lo = lo.min(p);
        hi = hi.max(p);
    }
    // NaN pivots compare false and count as singular too.
    if lo.is_nan() || lo <= ratio * hi {
        return None;
    }
    lu.solve(b)
}

/// Wraps an angle into (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let mut x = a % TAU;
    if x <= -PI {
        x += TAU;
    } else if x > PI {
        x -= TAU;
    }
    x
}

impl Leg {
    fn pose_error(&self, target: &Isometry3<f64>, q: &LegJoints) -> (Vector6<f64>, crate::LegFrames) {
        let f = self.frames(q);
        let dp = target.translation.vector - f.bbks_from_foot.translation.vector;
        let dr = (target.rotation * f.bbks_from_foot.rotation.inverse()).scaled_axis();
        (Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z), f)
    }

    /// Solves for the joint angles that put the foot frame at `bbks_from_foot_target`
    /// (a pose in BBKS), Newton-iterating from `seed` (3.24-3.29).
    pub fn ik(
        &self,
        bbks_from_foot_target: &Isometry3<f64>,
        seed: &LegJoints,
        cfg: &IkConfig,
    ) -> Result<IkSolution, IkFailure> {
        let target = bbks_from_foot_target;
        let mut q = *seed;
        // Quick reject: farther from the hip than the chain is long.
        if target.translation.vector.norm() > self.reach_bound {
            let (e, _) = self.pose_error(target, &q);
            return Err(IkFailure::OutsideWorkspace {
                iterations: 0,
                position_error_m: e.fixed_rows::<3>(0).norm(),
                orientation_error_rad: e.fixed_rows::<3>(3).norm(),
                q,
            });
        }
        let mut iterations = 0;
        loop {
            let (e, frames) = self.pose_error(target, &q);
            let (ep, er) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
            if ep <= cfg.position_tolerance_m && er <= cfg.orientation_tolerance_rad {
                return self.accept(q.map(wrap_angle), iterations, ep, er, cfg);
            }
            if iterations >= cfg.max_iterations || !ep.is_finite() || !er.is_finite() {
                return Err(IkFailure::OutsideWorkspace {
                    iterations,
                    position_error_m: ep,
                    orientation_error_rad: er,
                    q,
                });
            }
            let jac = self.jacobian_from_frames(&frames);
            let Some(mut dq) = solve6(&jac, &e, cfg.singular_pivot_ratio) else {
                return Err(IkFailure::Singular { iteration: iterations, q });
            };
            let biggest = dq.amax();
            if biggest > cfg.max_step_rad {
                dq *= cfg.max_step_rad / biggest;
            }
            q += dq;
            iterations += 1;
        }
    }

    fn accept(
        &self,
        q: LegJoints,
        iterations: usize,
        ep: f64,
        er: f64,
        cfg: &IkConfig,
    ) -> Result<IkSolution, IkFailure> {
        if cfg.check_limits
            && let Some((k, v, lo, hi)) = self.limit_violation(&q)
        {
            return Err(IkFailure::JointLimit {
                joint: self.joints[k].name.clone(),
                index: k,
                value_rad: v,
                lower_rad: lo,
                upper_rad: hi,
                q,
            });
        }
        Ok(IkSolution { q, iterations, position_error_m: ep, orientation_error_rad: er })
    }

    /// Which way the knee is bent at `q`: the side of the hip-pitch -> ankle-pitch
    /// line the knee axis lies on, measured along the sole's forward direction.
    pub fn knee_branch(&self, q: &LegJoints) -> Knee {
        let f = self.frames(q);
        let hip = f.bbks_from_joint[2].translation.vector;
        let knee = f.bbks_from_joint[3].translation.vector;
        let ankle = f.bbks_from_joint[4].translation.vector;
        let u = (ankle - hip).normalize();
        let w = (knee - hip) - u * (knee - hip).dot(&u);
        let forward = f.bbks_from_foot.rotation * nalgebra::Vector3::x();
        if w.dot(&forward) > 0.0 { Knee::Forward } else { Knee::Backward }
    }

    /// A seed configuration with the knee clearly on the given branch (hip, knee
    /// and ankle pitch bent 20/40/20 deg so the foot stays flat): the starting
    /// pose of the thesis's modified pattern for [`Knee::Forward`].
    pub fn knee_seed(&self, knee: Knee) -> LegJoints {
        let a = 20f64.to_radians();
        let bend = LegJoints::new(0.0, 0.0, -a, 2.0 * a, -a, 0.0);
        if self.knee_branch(&bend) == knee { bend } else { -bend }
    }

    /// IK on a chosen knee branch: solves from `seed`; if that lands on the other
    /// branch, solves again from [`Leg::knee_seed`]; reports
    /// [`IkFailure::KneeBranch`] if the pose is reachable only the other way.
    pub fn ik_knee(
        &self,
        bbks_from_foot_target: &Isometry3<f64>,
        seed: &LegJoints,
        knee: Knee,
        cfg: &IkConfig,
    ) -> Result<IkSolution, IkFailure> {
        let first = self.ik(bbks_from_foot_target, seed, cfg);
        if self.branch_of(&first) == Some(knee) {
            return first;
        }
        let second = self.ik(bbks_from_foot_target, &self.knee_seed(knee), cfg);
        match self.branch_of(&second) {
            Some(found) if found != knee => {
                let q = match &second {
                    Ok(s) => s.q,
                    Err(IkFailure::JointLimit { q, .. }) => *q,
                    Err(_) => unreachable!("branch_of is Some only for solutions"),
                };
                Err(IkFailure::KneeBranch { wanted: knee, found, q })
            }
            _ => second,
        }
    }

    fn branch_of(&self, r: &Result<IkSolution, IkFailure>) -> Option<Knee> {
        match r {
            Ok(s) => Some(self.knee_branch(&s.q)),
            Err(IkFailure::JointLimit { q, .. }) => Some(self.knee_branch(q)),
            Err(_) => None,
        }
    }
}
