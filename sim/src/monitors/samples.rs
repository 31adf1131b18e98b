//! The run's samples at the plan's times (and the plan's spacing in the settle
//! and hold): what the recording, sim.csv and the balance analysis read.

use biped_gait::{Plan, Stability, Support, static_stability};
use biped_model::{Robot, rpy_from_rotation};
use nalgebra::{Point2, Point3, Vector3};

use super::prediction::{Anchored, polygon_of};
use super::slip::{SlipTracker, track};
use super::span::{Span, tilt_of};
use crate::report::{FootState, Phase, SimSample};
use crate::trace::TraceStep;

/// Where samples are taken: `(state index, walk time, phase, plan sample)`,
/// in state order: the plan's sample times during the walk, the plan's
/// spacing before and after.
fn sample_grid(plan: &Plan, span: &Span) -> Vec<(usize, f64, Phase, Option<usize>)> {
    let meta = &span.trace.meta;
    let dt = meta.dt_s;
    let spacing = plan.config.dt_s.max(dt);
    let grid = |from_s: f64, until_s: f64| -> Vec<f64> {
        let count = ((until_s - from_s) / spacing + 1e-9).floor() as u64;
        (0..=count).map(|k| from_s + k as f64 * spacing).collect()
    };
    let step_of = |t: f64| ((t - meta.t_begin_s) / dt).round() as usize;
    let mut record = Vec::new();
    for t in grid(0.0, meta.settle_steps as f64 * dt) {
        let t = meta.t_begin_s + t;
        if t < span.t0_s - 0.5 * dt {
            record.push((step_of(t), t, Phase::Settle, None));
        }
    }
    for (i, s) in plan.samples.iter().enumerate() {
        record.push((step_of(s.t_s), s.t_s, Phase::Walk, Some(i)));
    }
    for t in grid(spacing, meta.hold_steps as f64 * dt) {
        record.push((step_of(span.t_end_s + t), span.t_end_s + t, Phase::Hold, None));
    }
    record.sort_by_key(|r| r.0);
    record
}

/// The samples of a span: at every grid time the run reaches, and the fall's
/// own sample last.
pub fn samples(robot: &Robot, plan: &Plan, span: &Span) -> Vec<SimSample> {
    let record = sample_grid(plan, span);
    let anchored = Anchored::new(robot, plan, span);
    let unanchored = Anchored::unanchored(plan);
    let settle_steps = span.trace.meta.settle_steps as usize;
    let dt = span.trace.meta.dt_s;
    let steps = &span.trace.steps;
    let mut out = Vec::with_capacity(record.len() + 1);
    let mut next = 0;
    let mut com_vel = Vector3::zeros();
    track(robot, span, |k, feet, _, _, trackers| {
        if k > 0 {
            com_vel = (steps[k].com_in_world - steps[k - 1].com_in_world) / dt;
        }
        let plan_at = if k >= settle_steps { &anchored } else { &unanchored };
        if span.reaches(k) {
            while next < record.len() && record[next].0 == k {
                let (_, t_s, phase, index) = record[next];
                next += 1;
                let pred = plan_at.predicted(t_s, index);
                out.push(make_sample(&steps[k], feet, com_vel, plan, t_s, phase, pred, trackers));
            }
        } else if let Some(fall) = span.fall.as_ref().filter(|f| f.step == k) {
            let phase = if fall.t_s <= span.t0_s + 0.5 * dt {
                Phase::Settle
            } else if fall.t_s <= span.t_end_s + 0.5 * dt {
                Phase::Walk
            } else {
                Phase::Hold
            };
            let pred = plan_at.predicted(fall.t_s, None);
            out.push(make_sample(&steps[k], feet, com_vel, plan, fall.t_s, phase, pred, trackers));
        }
    });
    out
}

#[allow(clippy::too_many_arguments)] // reason: one sample's inputs, passed once per sample
fn make_sample(
    snap: &TraceStep,
    feet: &[FootState; 2],
    com_vel_in_world: Vector3<f64>,
    plan: &Plan,
    t_s: f64,
    phase: Phase,
    (predicted_cog_in_world, predicted_stability): (Point2<f64>, Stability),
    slips: &mut [SlipTracker; 2],
) -> SimSample {
    let mut feet = feet.clone();
    for (foot, slip) in feet.iter_mut().zip(slips.iter_mut()) {
        foot.slip_speed_peak_m_per_s = slip.peak_since_sample;
        slip.peak_since_sample = 0.0;
    }
    let polygon_in_world = polygon_of(&feet);
    let cog_in_world = snap.com_in_world.xy();
    let (roll, pitch, yaw) = rpy_from_rotation(&snap.torso.rotation.to_rotation_matrix());
    let support_planned = if phase == Phase::Walk { plan.support_points.support_at(t_s) } else { Support::Both };
    SimSample {
        t_s,
        phase,
        support_planned,
        stability: static_stability(&polygon_in_world, cog_in_world),
        feet,
        cop_in_world: snap.cop_in_world,
        torso_in_world: Point3::from(snap.torso.translation.vector),
        torso_rpy_rad: [roll, pitch, yaw],
        torso_tilt_rad: tilt_of(&snap.torso),
        cog_in_world,
        com_in_world: snap.com_in_world,
        com_vel_in_world,
        polygon_in_world,
        predicted_cog_in_world,
        predicted_stability,
        q_target_rad: snap.q_target_rad,
        q_goal_rad: snap.q_goal_rad,
        q_set_point_rad: snap.q_set_point_rad,
        servo_saturated: snap.saturated,
        q_rad: snap.q_rad,
        torque_nm: snap.torque_nm,
        control: snap.control.clone(),
    }
}
