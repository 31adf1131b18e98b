//! The plan's joint trajectory as servo targets at any time: joint angles
//! linear between plan samples; the feed-forward velocity from the plan's joint
//! velocities (linear between samples too) when it has them, else the slope
//! between the two samples.

use biped_gait::Plan;

use crate::SimError;

/// Twelve joint values, left leg then right leg, thesis order.
pub type Joints12 = [f64; 12];

/// Servo targets along a plan.
#[derive(Clone, Debug)]
pub struct JointTrajectory {
    t_s: Vec<f64>,
    q: Vec<Joints12>,
    qd: Option<Vec<Joints12>>,
}

fn joints12(left: &biped_model::LegJoints, right: &biped_model::LegJoints) -> Joints12 {
    std::array::from_fn(|i| if i < 6 { left[i] } else { right[i - 6] })
}

impl JointTrajectory {
    /// From a plan; an error if it has fewer than two samples, times that do not
    /// increase strictly, or non-finite joint angles or velocities.
    pub fn from_plan(plan: &Plan) -> Result<Self, SimError> {
        let n = plan.samples.len();
        if n < 2 {
            return Err(SimError::InvalidPlan { sample: 0, reason: format!("{n} samples: at least 2 are needed") });
        }
        let mut t_s = Vec::with_capacity(n);
        let mut q = Vec::with_capacity(n);
        let has_qd = plan.samples.iter().all(|s| s.legs.iter().all(|l| l.qd.is_some()));
        let mut qd = has_qd.then(|| Vec::with_capacity(n));
        for (i, s) in plan.samples.iter().enumerate() {
            if !s.t_s.is_finite() || t_s.last().is_some_and(|&last| s.t_s <= last) {
                return Err(SimError::InvalidPlan {
                    sample: i,
                    reason: format!("time {} s does not increase strictly", s.t_s),
                });
            }
            let qi = joints12(&s.legs[0].q, &s.legs[1].q);
            if let Some(k) = qi.iter().position(|v| !v.is_finite()) {
                return Err(SimError::InvalidPlan { sample: i, reason: format!("joint {k} angle is {}", qi[k]) });
            }
            if let Some(qd) = qd.as_mut() {
                let (Some(l), Some(r)) = (s.legs[0].qd, s.legs[1].qd) else { unreachable!("checked above") };
                let v = joints12(&l, &r);
                if let Some(k) = v.iter().position(|v| !v.is_finite()) {
                    return Err(SimError::InvalidPlan { sample: i, reason: format!("joint {k} velocity is {}", v[k]) });
                }
                qd.push(v);
            }
            t_s.push(s.t_s);
            q.push(qi);
        }
        Ok(Self { t_s, q, qd })
    }

    /// Time of the first sample (s).
    pub fn start_s(&self) -> f64 {
        self.t_s[0]
    }

    /// Time of the last sample (s).
    pub fn end_s(&self) -> f64 {
        self.t_s[self.t_s.len() - 1]
    }

    /// Whether the velocities come from the plan (else from the slopes).
    pub fn has_plan_velocities(&self) -> bool {
        self.qd.is_some()
    }

    /// Target angles (rad) and velocities (rad/s) at `t_s`. Before the first
    /// sample: its angles at rest; after the last: the last angles at rest.
    pub fn at(&self, t_s: f64) -> (Joints12, Joints12) {
        let n = self.t_s.len();
        if t_s < self.t_s[0] {
            return (self.q[0], [0.0; 12]);
        }
        if t_s > self.t_s[n - 1] {
            return (self.q[n - 1], [0.0; 12]);
        }
        // The segment [t_i, t_i+1] holding t (the last one for t = end).
        let i = (self.t_s.partition_point(|&ti| ti <= t_s).max(1) - 1).min(n - 2);
        let (t0, t1) = (self.t_s[i], self.t_s[i + 1]);
        let u = (t_s - t0) / (t1 - t0);
        let (q0, q1) = (&self.q[i], &self.q[i + 1]);
        let q = std::array::from_fn(|k| q0[k] + u * (q1[k] - q0[k]));
        let qd = match &self.qd {
            Some(qd) => std::array::from_fn(|k| qd[i][k] + u * (qd[i + 1][k] - qd[i][k])),
            None => std::array::from_fn(|k| (q1[k] - q0[k]) / (t1 - t0)),
        };
        (q, qd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use biped_gait::{Interpolation, PlanConfig, plan};
    use biped_model::Robot;

    fn thesis_plan(interp: Interpolation) -> Plan {
        plan(&Robot::thesis(), &PlanConfig { interp, ..PlanConfig::thesis() }).unwrap()
    }

    #[test]
    fn passes_through_the_samples_and_interpolates_linearly() {
        let p = thesis_plan(Interpolation::Cubic);
        let traj = JointTrajectory::from_plan(&p).unwrap();
        assert!(traj.has_plan_velocities());
        let (a, b) = (&p.samples[10], &p.samples[11]);
        let (q, qd) = traj.at(a.t_s);
        assert_relative_eq!(q[3], a.legs[0].q[3], epsilon = 1e-12);
        assert_relative_eq!(qd[9], a.legs[1].qd.unwrap()[3], epsilon = 1e-12);
        let (q, _) = traj.at(0.25 * a.t_s + 0.75 * b.t_s);
        assert_relative_eq!(q[2], 0.25 * a.legs[0].q[2] + 0.75 * b.legs[0].q[2], epsilon = 1e-12);
        let (q_end, qd_end) = traj.at(traj.end_s() + 1.0);
        assert_relative_eq!(q_end[0], p.samples.last().unwrap().legs[0].q[0]);
        assert_eq!(qd_end, [0.0; 12]);
    }

    #[test]
    fn without_plan_velocities_the_slope_is_used() {
        let p = thesis_plan(Interpolation::None);
        let traj = JointTrajectory::from_plan(&p).unwrap();
        assert!(!traj.has_plan_velocities());
        let (a, b) = (&p.samples[5], &p.samples[6]); // the support points themselves, 0.5 s apart
        let (_, qd) = traj.at(0.5 * (a.t_s + b.t_s));
        assert_relative_eq!(qd[4], (b.legs[0].q[4] - a.legs[0].q[4]) / (b.t_s - a.t_s), epsilon = 1e-12);
    }

    #[test]
    fn a_nan_angle_is_refused() {
        let mut p = thesis_plan(Interpolation::Cubic);
        p.samples[5].legs[1].q[2] = f64::NAN;
        let err = JointTrajectory::from_plan(&p).unwrap_err();
        assert!(matches!(err, SimError::InvalidPlan { sample: 5, .. }), "{err}");
    }
}
