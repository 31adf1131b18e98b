//! Servo verdicts: how closely the joints followed the plan, and each servo's
//! torque against its envelope, over the walk and hold of a [`Span`].

use super::span::Span;
use crate::actuation::JointServoReport;

/// Tracking and torque over the walk and hold (the settle's tracking apart).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tracking {
    /// Largest |target - angle| of any joint in the walk and hold (rad).
    pub max_error_rad: f64,
    /// Root mean square of every joint's error over the walk and hold (rad).
    pub rms_error_rad: f64,
    /// Largest |torque| of any servo (N m).
    pub max_torque_nm: f64,
    /// Fraction of joint-steps with the drive at its limit.
    pub saturation_ratio: f64,
    /// Largest tracking error of any joint during the settle (rad).
    pub settle_max_error_rad: f64,
}

/// Tracking against the plan's targets and the servos' torque, per step.
pub fn tracking(span: &Span) -> Tracking {
    let mut t = Tracking::default();
    let (mut sum_err2, mut n_err, mut saturated) = (0.0, 0u64, 0u64);
    for s in span.steps() {
        let now = s.now;
        let mut max_err: f64 = 0.0;
        for i in 0..12 {
            let err = now.q_target_rad[i] - now.q_rad[i];
            max_err = max_err.max(err.abs());
            if s.in_walk {
                t.max_torque_nm = t.max_torque_nm.max(now.torque_nm[i].abs());
                saturated += u64::from(now.saturated[i]);
                sum_err2 += err * err;
                n_err += 1;
            }
        }
        if s.in_walk {
            t.max_error_rad = t.max_error_rad.max(max_err);
        } else {
            t.settle_max_error_rad = t.settle_max_error_rad.max(max_err);
        }
    }
    if n_err > 0 {
        t.rms_error_rad = (sum_err2 / n_err as f64).sqrt();
        t.saturation_ratio = saturated as f64 / n_err as f64;
    }
    t
}

/// Largest tracking error of any joint during the settle (rad): the
/// settle's steps only, the same as [`Tracking::settle_max_error_rad`].
pub fn settle_max_error_rad(span: &Span) -> f64 {
    span.steps()
        .take_while(|s| !s.in_walk)
        .flat_map(|s| (0..12).map(move |i| (s.now.q_target_rad[i] - s.now.q_rad[i]).abs()))
        .fold(0.0, f64::max)
}

/// Per joint: peak torque, the smallest headroom to the torque-speed
/// envelope, and how often the drive and the motor's speed were at their
/// limits, over the walk and hold.
pub fn servo_joints(span: &Span) -> Vec<JointServoReport> {
    let meta = &span.trace.meta;
    let mut peak = [0.0f64; 12];
    let mut headroom = [f64::INFINITY; 12];
    let (mut saturated, mut speed_limited, mut counted) = ([0u64; 12], [0u64; 12], 0u64);
    for s in span.steps().filter(|s| s.in_walk) {
        counted += 1;
        for i in 0..12 {
            peak[i] = peak[i].max(s.now.torque_nm[i].abs());
            headroom[i] = headroom[i].min(s.now.headroom_nm[i]);
            saturated[i] += u64::from(s.now.saturated[i]);
            speed_limited[i] += u64::from(s.now.speed_limited[i]);
        }
    }
    let n = counted.max(1) as f64;
    (0..12)
        .map(|i| JointServoReport {
            joint: meta.joint_names.get(i).cloned().unwrap_or_default(),
            peak_torque_nm: peak[i],
            torque_limit_nm: meta.servo_torque_limit_nm.get(i).copied().unwrap_or(0.0),
            min_envelope_headroom_nm: if headroom[i].is_finite() { headroom[i] } else { 0.0 },
            saturated_fraction: saturated[i] as f64 / n,
            speed_limited_fraction: speed_limited[i] as f64 / n,
        })
        .collect()
}
