//! The trajectory check (6.3.3): from the gait parameters to a checked joint
//! trajectory with its static stability prediction.
//!
//! For every sample: IK of both feet warm-started from the previous sample (the
//! first from the zero pose, or from the knee-forward pose of the modified
//! pattern), the joint range check, joint velocities from the Cartesian
//! velocities (3.30-3.32), the whole-robot centre of mass (5.2), the support
//! polygon of the feet the contact schedule puts down, and the extended
//! point-in-polygon test (5.2.3) plus the signed margin. Every violation is
//! recorded with its time, leg and joint; a plan with violations is still a plan.
//!
//! The static test assumes what the thesis assumes: the upper body upright (UKKS
//! z vertical) and the soles flat on level ground, so the COG is the COM with its
//! UKKS z dropped and the polygon is the sole corners' UKKS (x, y).

use crate::{FootSamples, GaitError, GaitParams, Interpolation, Stability, Support, SupportPoints};
use biped_model::{IkConfig, IkFailure, Knee, LegFrames, LegJoints, Robot, Side};
use nalgebra::{Isometry3, Point2, Point3, UnitQuaternion, Vector3};

/// Everything that defines a plan, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanConfig {
    /// The five gait parameters and the number of steps.
    pub params: GaitParams,
    /// Custom phase times (4 * steps + 1 strictly increasing, s); `None` = t/4 each.
    pub phase_times_s: Option<Vec<f64>>,
    /// Interpolation of the support points.
    pub interp: Interpolation,
    /// Sample spacing, s (the thesis: 20 ms).
    pub dt_s: f64,
    /// Knee branch of the first IK solve (later samples stay on it by warm start).
    pub knee: Knee,
    /// IK solver settings.
    pub ik: IkConfig,
}

impl PlanConfig {
    /// The thesis's analysis set (spec section 9): h 20, l 30, s 50, d 40 mm,
    /// t 2 s, 4 steps, cubic spline every 20 ms, the original (knee-backward) pattern.
    pub fn thesis() -> PlanConfig {
        PlanConfig {
            params: GaitParams::thesis(),
            phase_times_s: None,
            interp: Interpolation::Cubic,
            dt_s: 0.020,
            knee: Knee::Backward,
            ik: IkConfig::default(),
        }
    }

    /// Checks the parameters, the time vector and the sample spacing.
    pub fn validate(&self) -> Result<(), GaitError> {
        self.params.validate()?;
        if !(self.dt_s.is_finite() && self.dt_s > 0.0) {
            return Err(GaitError::InvalidParameter { name: "dt_s", value: self.dt_s, expected: "a finite value > 0" });
        }
        crate::support_points(&self.params, self.phase_times_s.as_deref()).map(|_| ())
    }
}

/// One leg at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegSample {
    /// The foot target (force-sensor point) in this leg's BBKS, m; feet flat.
    pub target_in_bbks: Point3<f64>,
    /// Foot target velocity in BBKS, m/s, when the interpolation gives one.
    pub target_vel_in_bbks: Option<Vector3<f64>>,
    /// Joint angles delta, rad (held from the previous sample if IK failed).
    pub q: LegJoints,
    /// Joint velocities, rad/s (3.30-3.32), when the target has a velocity.
    pub qd: Option<LegJoints>,
    /// IK converged for this sample.
    pub ik_ok: bool,
    /// Every joint inside its range.
    pub limits_ok: bool,
    /// Newton iterations the IK used.
    pub ik_iterations: usize,
}

/// One sample of the plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t_s: f64,
    /// Which feet the contact schedule puts down.
    pub support: Support,
    /// Left and right leg.
    pub legs: [LegSample; 2],
    /// Whole-robot centre of mass in UKKS, m (5.2).
    pub com_in_ukks: Point3<f64>,
    /// The support polygon in the UKKS ground plane, counter-clockwise, m.
    pub polygon_in_ukks: Vec<Point2<f64>>,
    /// The static stability test of the COG (the COM's UKKS x, y) over the polygon.
    pub stability: Stability,
    /// The planned ZMP and the cart-table estimate ([`crate::zmp`]); `None`
    /// without interpolation (no accelerations).
    pub zmp: Option<crate::ZmpSample>,
}

impl Sample {
    /// The COG: the COM projected onto the ground, UKKS (x, y), m.
    pub fn cog_in_ukks(&self) -> Point2<f64> {
        Point2::new(self.com_in_ukks.x, self.com_in_ukks.y)
    }

    /// The leg sample of one side.
    pub fn leg(&self, side: Side) -> &LegSample {
        &self.legs[side.index()]
    }
}

/// What went wrong at a sample.
#[derive(Debug, Clone, PartialEq)]
pub enum ViolationKind {
    /// No IK solution (the thesis's code 1); the joints were held.
    Ik {
        /// Why, in words.
        reason: String,
    },
    /// A joint outside its range (the thesis's code 2).
    JointRange {
        /// URDF joint name.
        joint: String,
        /// Its angle, rad.
        value_rad: f64,
        /// Its range, rad.
        lower_rad: f64,
        /// Its range, rad.
        upper_rad: f64,
    },
    /// The COG outside the support polygon.
    StaticallyUnstable {
        /// Signed distance to the polygon, m (negative).
        margin_m: f64,
    },
}

/// A violation at one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Time, s.
    pub t_s: f64,
    /// The leg, for IK and range violations.
    pub leg: Option<Side>,
    /// What.
    pub kind: ViolationKind,
}

/// Statistics of one support phase kind over the plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseStats {
    /// The support.
    pub support: Support,
    /// Number of samples.
    pub samples: usize,
    /// Range of stable_x over the samples where it exists.
    pub stable_x: Option<(f64, f64)>,
    /// Range of stable_y over the samples where it exists.
    pub stable_y: Option<(f64, f64)>,
    /// Range of the margin, m.
    pub margin_m: Option<(f64, f64)>,
}

/// A checked plan.
#[derive(Debug, Clone)]
pub struct Plan {
    /// What it was made from.
    pub config: PlanConfig,
    /// The support points (eqs. 5.3-5.25).
    pub support_points: SupportPoints,
    /// Every sample.
    pub samples: Vec<Sample>,
    /// Every violation, in time order.
    pub violations: Vec<Violation>,
    /// How the samples were made (interpolation note, velocities or not).
    pub sampling_note: &'static str,
    /// Whether samples are on the uniform grid 0, dt, 2 dt, ... (last at the end time).
    pub time_uniform: bool,
}

/// Joint velocities qd = J^-1 v (3.30-3.32), solved by LU, with the IK's singularity
/// criterion (3.24-3.29, [`IkConfig::singular_pivot_ratio`]): `Err(smallest pivot /
/// largest)` when that ratio is below `ratio` (or not a number), or the solution is
/// not finite. Without the check a nearly singular J gives huge, meaningless speeds.
fn joint_velocities(
    jac: &biped_model::Jacobian,
    twist: &nalgebra::Vector6<f64>,
    ratio: f64,
) -> Result<(LegJoints, crate::zmp::JacobianLu), f64> {
    let lu = jac.lu();
    let pivots = lu.u().diagonal().abs();
    let (lo, hi) = (pivots.min(), pivots.max());
    let pivot_ratio = if hi > 0.0 { lo / hi } else { 0.0 };
    if pivot_ratio.is_nan() || pivot_ratio <= ratio {
        return Err(pivot_ratio);
    }
    // The factors are kept for the joint accelerations of the planned ZMP.
    lu.solve(twist).filter(|qd| qd.iter().all(|v| v.is_finite())).map(|qd| (qd, lu)).ok_or(pivot_ratio)
}

impl Plan {
    /// Statically stable at every sample.
    pub fn statically_stable(&self) -> bool {
        self.samples.iter().all(|s| s.stability.stable)
    }

    /// Every IK solve converged.
    pub fn ik_ok(&self) -> bool {
        self.samples.iter().all(|s| s.legs.iter().all(|l| l.ik_ok))
    }

    /// Every joint stayed inside its range.
    pub fn limits_ok(&self) -> bool {
        self.samples.iter().all(|s| s.legs.iter().all(|l| l.limits_ok))
    }

    /// Executable: every IK solved, every joint in range.
    pub fn feasible(&self) -> bool {
        self.ik_ok() && self.limits_ok()
    }

    /// Smallest static margin over the plan, m.
    pub fn min_margin_m(&self) -> f64 {
        self.samples.iter().map(|s| s.stability.margin_m).fold(f64::INFINITY, f64::min)
    }

    /// Whether joint velocities exist (not for `Interpolation::None`).
    pub fn has_velocities(&self) -> bool {
        self.samples.iter().any(|s| s.legs[0].qd.is_some())
    }

    /// Min/max of stable_x, stable_y and margin per support kind (both, left, right).
    pub fn phase_stats(&self) -> Vec<PhaseStats> {
        fn widen(r: &mut Option<(f64, f64)>, v: f64) {
            *r = Some(match *r {
                None => (v, v),
                Some((a, b)) => (a.min(v), b.max(v)),
            });
        }
        [Support::Both, Support::Left, Support::Right]
            .into_iter()
            .map(|support| {
                let mut st = PhaseStats { support, samples: 0, stable_x: None, stable_y: None, margin_m: None };
                for s in self.samples.iter().filter(|s| s.support == support) {
                    st.samples += 1;
                    if let Some(x) = s.stability.stable_x {
                        widen(&mut st.stable_x, x);
                    }
                    if let Some(y) = s.stability.stable_y {
                        widen(&mut st.stable_y, y);
                    }
                    if s.stability.margin_m.is_finite() {
                        widen(&mut st.margin_m, s.stability.margin_m);
                    }
                }
                st
            })
            .collect()
    }
}

/// The sole corners of a leg in the UKKS ground plane, from frames already computed.
fn sole_corners_in_plane(robot: &Robot, side: Side, frames: &LegFrames) -> [Point2<f64>; 4] {
    let leg = robot.leg(side);
    let ukks_from_foot = leg.ukks_from_bbks * frames.bbks_from_foot;
    leg.sole_corners.map(|c| {
        let p = ukks_from_foot * Point3::new(c.x, c.y, leg.sole_z);
        Point2::new(p.x, p.y)
    })
}

/// Plans and checks a gait for `robot` (6.3.3).
///
/// Errors only for invalid input; every kinematic or static problem of a valid
/// input is a [`Violation`] in the returned plan.
pub fn plan(robot: &Robot, cfg: &PlanConfig) -> Result<Plan, GaitError> {
    cfg.validate()?;
    let stance = crate::Stance::of(robot);
    let support_points = crate::support_points_from(&cfg.params, cfg.phase_times_s.as_deref(), &stance)?;
    let feet: FootSamples = crate::sample(&support_points, cfg.interp, cfg.dt_s)?;
    let ik = IkConfig { check_limits: false, ..cfg.ik };
    let mut samples = Vec::with_capacity(feet.len());
    let mut violations = Vec::new();
    let mut q_prev: [Option<LegJoints>; 2] = [None, None];

    for i in 0..feet.len() {
        let t_s = feet.t_s[i];
        let support = support_points.support_at(t_s);
        let mut legs = [None, None];
        let mut frames = [None, None];
        let mut lus = [None, None];
        for side in Side::BOTH {
            let s = side.index();
            let leg = robot.leg(side);
            let target_in_bbks = if side == Side::Left { feet.left[i] } else { feet.right[i] };
            let target_vel = match side {
                Side::Left => feet.left_vel.as_ref().map(|v| v[i]),
                Side::Right => feet.right_vel.as_ref().map(|v| v[i]),
            };
            let target = Isometry3::from_parts(target_in_bbks.coords.into(), UnitQuaternion::identity());
            let result = match q_prev[s] {
                // Warm start from the previous sample (3.24-3.29).
                Some(seed) => leg.ik(&target, &seed, &ik).or_else(|_| leg.ik_knee(&target, &seed, cfg.knee, &ik)),
                // The first sample: the zero pose (original pattern) or the knee-forward pose.
                None => {
                    let seed = match cfg.knee {
                        Knee::Backward => LegJoints::zeros(),
                        Knee::Forward => leg.knee_seed(Knee::Forward),
                    };
                    leg.ik_knee(&target, &seed, cfg.knee, &ik)
                }
            };
            let (q, ik_ok, ik_iterations) = match result {
                Ok(sol) => (sol.q, true, sol.iterations),
                Err(fail) => {
                    violations.push(Violation {
                        t_s,
                        leg: Some(side),
                        kind: ViolationKind::Ik { reason: fail.to_string() },
                    });
                    let held = match fail {
                        IkFailure::KneeBranch { q, .. } => q,
                        _ => q_prev[s].unwrap_or_else(LegJoints::zeros),
                    };
                    (held, false, 0)
                }
            };
            let mut limits_ok = true;
            for (k, j) in leg.joints.iter().enumerate() {
                if !(j.lower..=j.upper).contains(&q[k]) {
                    limits_ok = false;
                    violations.push(Violation {
                        t_s,
                        leg: Some(side),
                        kind: ViolationKind::JointRange {
                            joint: j.name.clone(),
                            value_rad: q[k],
                            lower_rad: j.lower,
                            upper_rad: j.upper,
                        },
                    });
                }
            }
            let f = leg.frames(&q);
            let mut ik_ok = ik_ok;
            let qd = target_vel.and_then(|v| {
                // Feet stay parallel to the ground: no angular velocity (section 6).
                let jac = leg.jacobian_from_frames(&f);
                let twist = nalgebra::Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0);
                match joint_velocities(&jac, &twist, ik.singular_pivot_ratio) {
                    Ok((qd, lu)) => {
                        lus[s] = Some(lu);
                        Some(qd)
                    }
                    Err(pivot_ratio) => {
                        // As for the IK (3.24-3.29): a singular Jacobian has no solution here.
                        if ik_ok {
                            violations.push(Violation {
                                t_s,
                                leg: Some(side),
                                kind: ViolationKind::Ik {
                                    reason: format!(
                                        "joint velocities (3.30-3.32): the Jacobian is singular at this pose \
                                         (smallest LU pivot {pivot_ratio:.1e} of the largest, limit {:.1e})",
                                        ik.singular_pivot_ratio
                                    ),
                                },
                            });
                        }
                        ik_ok = false;
                        None
                    }
                }
            });
            q_prev[s] = Some(q);
            frames[s] = Some(f);
            legs[s] = Some(LegSample {
                target_in_bbks,
                target_vel_in_bbks: target_vel,
                q,
                qd,
                ik_ok,
                limits_ok,
                ik_iterations,
            });
        }
        let [Some(fl), Some(fr)] = frames else { unreachable!("both legs were computed") };
        let [Some(ll), Some(lr)] = legs else { unreachable!("both legs were computed") };
        let com_in_ukks = robot.com_in_ukks_from_frames(&fl, &fr);
        let left = support.left_down().then(|| sole_corners_in_plane(robot, Side::Left, &fl));
        let right = support.right_down().then(|| sole_corners_in_plane(robot, Side::Right, &fr));
        let polygon_in_ukks = crate::support_polygon(left.as_ref(), right.as_ref());
        let stability = crate::static_stability(&polygon_in_ukks, Point2::new(com_in_ukks.x, com_in_ukks.y));
        if !stability.stable {
            violations.push(Violation {
                t_s,
                leg: None,
                kind: ViolationKind::StaticallyUnstable { margin_m: stability.margin_m },
            });
        }
        let zmp = feet.acc.as_ref().map(|a| {
            let planted = crate::zmp::planted_of(support, samples.last().map(|p: &Sample| p.support));
            let cog = Point2::new(com_in_ukks.x, com_in_ukks.y);
            let lus = [lus[0].as_ref(), lus[1].as_ref()];
            crate::zmp::zmp_at(robot, &[fl, fr], lus, [&ll, &lr], [a[0][i], a[1][i]], planted, &polygon_in_ukks, cog)
        });
        samples.push(Sample { t_s, support, legs: [ll, lr], com_in_ukks, polygon_in_ukks, stability, zmp });
    }
    Ok(Plan {
        config: cfg.clone(),
        support_points,
        samples,
        violations,
        sampling_note: feet.note,
        time_uniform: feet.time_uniform,
    })
}

#[cfg(test)]
mod joint_velocity_tests {
    use super::*;

    /// Near a singular pose plain LU still "solves" J qd = v and returns enormous
    /// speeds; the check refuses with the IK's criterion (3.24-3.29) instead.
    #[test]
    fn a_nearly_singular_jacobian_gives_no_joint_velocities() {
        let robot = Robot::thesis();
        let leg = robot.leg(Side::Left);
        let q = leg.knee_seed(Knee::Forward);
        let mut jac = leg.jacobian(&q);
        let twist = nalgebra::Vector6::new(0.01, 0.0, 0.01, 0.0, 0.0, 0.0);
        // The regular pose: solved, and J qd reproduces the twist.
        let qd = joint_velocities(&jac, &twist, IkConfig::default().singular_pivot_ratio).unwrap().0;
        assert!((jac * qd - twist).norm() < 1e-12);
        // Column 4 (ankle pitch) made a hair away from column 3 (knee): rank 5 up to 1e-13.
        let knee = jac.column(3).into_owned();
        jac.set_column(4, &(knee + nalgebra::Vector6::repeat(1e-13)));
        let plain = jac.lu().solve(&twist);
        assert!(plain.is_some_and(|v| v.amax() > 1e6), "plain LU gave {plain:?}");
        let ratio = joint_velocities(&jac, &twist, IkConfig::default().singular_pivot_ratio).unwrap_err();
        assert!(ratio < 1e-10, "pivot ratio {ratio:e}");
    }
}
