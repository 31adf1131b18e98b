//! The verdicts of a run: pure functions of a stored run ([`Trace`]) and the
//! [`Criteria`], so a threshold can change without stepping again.
//!
//! * **fall** ([`fall_cause`]): torso tilt beyond [`Criteria::fall_tilt_rad`]
//!   or a non-sole link on the ground;
//! * **support** ([`support`]): tipping and scuffing episodes longer than the
//!   debounce, against the plan's support schedule;
//! * **slip** ([`slip`]): each sole's slide per contact episode;
//! * **statistics**: tilt, static margin of the simulated COG over the feet in
//!   contact, COG and CoP against the prediction, servo tracking and torque;
//! * **balance** ([`crate::balance`]): capture point, CoP against the planned
//!   ZMP, when balance was lost.
//!
//! [`judge`] runs them all over a trace and gives the [`SimRun`] that
//! [`crate::simulate()`] returns.

pub mod slip;
pub mod support;

use biped_gait::{Plan, Stability, Support, planned_ukks_origins, static_stability, support_polygon};
use biped_model::{Robot, Side, rpy_from_rotation};
use nalgebra::{Isometry3, Point2, Point3, Vector3};

use crate::SimError;
use crate::balance::BalanceConfig;
use crate::report::{FootState, PerFoot, Phase, SettleReport, SimReport, SimRun, SimSample};
use crate::trace::{Trace, TraceStep, plan_fingerprint};
use slip::SlipTracker;
use support::{Mismatch, MismatchTracker};

/// The thresholds the monitors judge a run by.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Criteria {
    /// Torso tilt (angle of its z axis from the vertical) that counts as a fall (rad).
    pub fall_tilt_rad: f64,
    /// A foot is in contact when its ground contacts carry more than this (N).
    pub contact_threshold_n: f64,
    /// A support mismatch counts only when it lasts longer than this (s); a
    /// slip episode survives gaps in contact up to it.
    pub support_debounce_s: f64,
    /// The balance-lost criterion.
    pub balance: BalanceConfig,
}

impl Default for Criteria {
    fn default() -> Self {
        crate::SimConfig::default().criteria
    }
}

impl Criteria {
    /// Checks every value's range.
    pub fn validate(&self) -> Result<(), SimError> {
        let tilt = self.fall_tilt_rad;
        if !(tilt.is_finite() && tilt > 0.0 && tilt <= std::f64::consts::PI) {
            return Err(SimError::InvalidConfig { field: "fall_tilt_rad", value: tilt, expected: "0 < tilt <= pi" });
        }
        crate::config::finite_non_negative("contact_threshold_n", self.contact_threshold_n)?;
        crate::config::finite_non_negative("support_debounce_s", self.support_debounce_s)
    }
}

/// Why the robot fell after this step, if it did: its torso tilt beyond the
/// criterion (checked first) or a non-sole link on the ground.
pub fn fall_cause(torso_tilt_rad: f64, touching: Option<&str>, criteria: &Criteria) -> Option<String> {
    if torso_tilt_rad > criteria.fall_tilt_rad {
        Some(format!(
            "torso tilt {:.1} deg beyond {:.1} deg",
            torso_tilt_rad.to_degrees(),
            criteria.fall_tilt_rad.to_degrees()
        ))
    } else {
        touching.map(|name| format!("{name} touched the ground"))
    }
}

/// Angle of a pose's z axis from the world's (rad).
fn tilt_of(iso: &Isometry3<f64>) -> f64 {
    (iso.rotation * Vector3::z()).angle(&Vector3::z())
}

/// A foot of a trace step as the monitors see it: in contact by the criterion,
/// its sole corners from the robot's geometry; slip fields zero (the slip
/// monitor fills them).
fn foot_state(robot: &Robot, side: Side, step: &TraceStep, criteria: &Criteria) -> FootState {
    let f = &step.feet[side.index()];
    let leg = robot.leg(side);
    FootState {
        contact: f.normal_force_n > criteria.contact_threshold_n,
        contact_points_in_world: f.contact_points_in_world.clone(),
        normal_force_n: f.normal_force_n,
        tangential_force_n: f.tangential_force_n,
        cop_in_world: f.cop_in_world,
        slip_m: 0.0,
        slip_path_m: 0.0,
        slip_speed_peak_m_per_s: 0.0,
        tilt_rad: tilt_of(&f.world_from_foot),
        sole_corners_in_world: leg.sole_corners.map(|c| f.world_from_foot * Point3::new(c.x, c.y, leg.sole_z)),
        world_from_foot: f.world_from_foot,
    }
}

/// Running statistics over the walk and hold.
#[derive(Default)]
struct Stats {
    max_tilt_rad: f64,
    max_slip_m: [f64; 2],
    max_slip_path_m: [f64; 2],
    max_slip_speed: [f64; 2],
    max_stance_tilt_rad: [f64; 2],
    min_margin_m: Option<f64>,
    max_cog_error_m: f64,
    max_cop_offset_m: f64,
    max_err_rad: f64,
    sum_err2: f64,
    n_err: u64,
    max_torque: f64,
    saturated: u64,
    first_disagreement: Option<(f64, String)>,
    first_tip_s: Option<f64>,
    first_scuff_s: Option<f64>,
    tip_time_s: f64,
    scuff_time_s: f64,
}

impl Stats {
    fn disagree(&mut self, t_s: f64, what: String) {
        if self.first_disagreement.as_ref().is_none_or(|(t, _)| t_s < *t) {
            self.first_disagreement = Some((t_s, what));
        }
    }

    /// Counts a confirmed mismatch episode that lasted `duration_s`.
    fn count(&mut self, m: Mismatch, duration_s: f64) {
        if m.tipping {
            self.tip_time_s += duration_s;
        } else {
            self.scuff_time_s += duration_s;
        }
    }

    /// A mismatch episode just confirmed (longer than the debounce).
    fn confirm(&mut self, side: Side, m: Mismatch) {
        let (first, what) = if m.tipping {
            (&mut self.first_tip_s, format!("planned stance foot {side} off the ground (tipping)"))
        } else {
            (&mut self.first_scuff_s, format!("planned swing foot {side} on the ground (scuffing)"))
        };
        if first.is_none() {
            *first = Some(m.start_s);
        }
        self.disagree(m.start_s, what);
    }
}

fn to_deg(rad: f64) -> f64 {
    rad.to_degrees()
}

fn to_mm(m: f64) -> f64 {
    m * 1e3
}

/// Judges a stored run of `plan` by `criteria`: every verdict and statistic of
/// the [`SimReport`], and the samples at the plan's times.
///
/// `robot` is the planned (nominal) robot: the prediction carries its plan into
/// the world. Errors: a trace of another plan, or criteria the trace cannot
/// answer (a fall tilt beyond the one the stepping stopped at).
pub fn judge(robot: &Robot, plan: &Plan, trace: &Trace, criteria: &Criteria) -> Result<SimRun, SimError> {
    criteria.validate()?;
    let meta = &trace.meta;
    let bad = |reason: String| SimError::InvalidTrace { file: "run".into(), line: 0, reason };
    if meta.plan_fingerprint != plan_fingerprint(plan) {
        return Err(bad(format!(
            "the run executed plan {} but this plan is {}: judge a run with the scenario and flags it was made with",
            meta.plan_fingerprint,
            plan_fingerprint(plan)
        )));
    }
    if criteria.fall_tilt_rad > meta.stop_tilt_rad + 1e-12 {
        return Err(bad(format!(
            "fall_tilt_rad = {:.4} rad ({:.1} deg): the run was stepped only until a tilt of {:.1} deg; a looser fall criterion needs a new run",
            criteria.fall_tilt_rad,
            criteria.fall_tilt_rad.to_degrees(),
            meta.stop_tilt_rad.to_degrees()
        )));
    }
    if plan.samples.len() < 2 || trace.steps.is_empty() {
        return Err(bad("a run needs a plan of 2 samples or more and at least its start state".into()));
    }
    let protocol_steps = (meta.settle_steps + meta.walk_steps + meta.hold_steps) as usize;
    if trace.steps.len() > protocol_steps + 1 {
        return Err(bad(format!(
            "{} states for a protocol of {protocol_steps} steps (settle + walk + hold): expected at most {}",
            trace.steps.len(),
            protocol_steps + 1
        )));
    }
    let dt = meta.dt_s;
    let t0 = plan.samples[0].t_s;
    let t_end = plan.samples[plan.samples.len() - 1].t_s;
    let fixed = meta.fixed_torso;
    let settle_steps = meta.settle_steps as usize;
    let walk_steps = meta.walk_steps as usize;
    let hold_steps = meta.hold_steps as usize;
    let t_begin = meta.t_begin_s;
    let time_of = |n: usize| trace.time_of(n);
    let settle_s = settle_steps as f64 * dt;
    let hold_s = hold_steps as f64 * dt;

    // Where samples are recorded: the plan's sample times during the walk, the
    // plan's spacing before and after.
    let spacing = plan.config.dt_s.max(dt);
    let mut record: Vec<(usize, f64, Phase, Option<usize>)> = Vec::new();
    let grid = |from_s: f64, until_s: f64| -> Vec<f64> {
        let count = ((until_s - from_s) / spacing + 1e-9).floor() as u64;
        (0..=count).map(|k| from_s + k as f64 * spacing).collect()
    };
    let step_of = |t: f64| ((t - t_begin) / dt).round() as usize;
    for t in grid(0.0, settle_s) {
        let t = t_begin + t;
        if t < t0 - 0.5 * dt {
            record.push((step_of(t), t, Phase::Settle, None));
        }
    }
    for (i, s) in plan.samples.iter().enumerate() {
        record.push((step_of(s.t_s), s.t_s, Phase::Walk, Some(i)));
    }
    for t in grid(spacing, hold_s) {
        record.push((step_of(t_end + t), t_end + t, Phase::Hold, None));
    }
    record.sort_by_key(|r| r.0);
    let mut next_record = 0;

    let mut planned_origins: Option<Vec<Point3<f64>>> = None;
    let predicted_distance_mm = {
        let o = planned_ukks_origins(robot, plan, Point3::origin());
        to_mm(o[o.len() - 1].x - o[0].x)
    };
    // The plan's COG in the world and its static test, at a plan sample or at
    // the sample at or before `t_s` (the last one after the end).
    let predicted = |origins: &Option<Vec<Point3<f64>>>, t_s: f64, index: Option<usize>| -> (Point2<f64>, Stability) {
        let i = index.unwrap_or_else(|| plan.samples.partition_point(|s| s.t_s <= t_s).max(1) - 1);
        let s = &plan.samples[i];
        let origin = origins.as_ref().map_or(Point3::origin(), |o| o[i]);
        (Point2::new(origin.x + s.com_in_ukks.x, origin.y + s.com_in_ukks.y), s.stability)
    };
    let feet_of = |step: &TraceStep| Side::BOTH.map(|side| foot_state(robot, side, step, criteria));

    let mut samples = Vec::with_capacity(record.len() + 1);
    let mut stats = Stats::default();
    let mut slips = [SlipTracker::default(), SlipTracker::default()];
    let mut mismatches = [MismatchTracker::default(), MismatchTracker::default()];
    let mut settle = SettleReport {
        settle_s,
        sink_mm: 0.0,
        tilt_deg: 0.0,
        penetration_mm: 0.0,
        both_feet_down: false,
        max_tracking_error_deg: 0.0,
        drift_mm: 0.0,
    };
    let start_pose = trace.steps[0].torso;
    let mut walk_start: Option<Isometry3<f64>> = None;
    let mut walk_end: Option<Isometry3<f64>> = None;
    let mut fall: Option<(f64, String)> = None;
    let mut last_feet = feet_of(&trace.steps[0]);
    let mut last_com_vel = Vector3::zeros();
    let last = trace.steps.len() - 1;

    let mut n = 0usize;
    loop {
        let snap = &trace.steps[n];
        if n == settle_steps {
            // The settle is over (or there was none): its report, and the plan anchored here.
            let p = snap.torso.translation.vector;
            settle.sink_mm = to_mm(start_pose.translation.vector.z - p.z);
            settle.tilt_deg = to_deg(tilt_of(&snap.torso));
            let lowest = last_feet
                .iter()
                .flat_map(|f| f.sole_corners_in_world.iter())
                .map(|c| c.z)
                .fold(f64::INFINITY, f64::min);
            settle.penetration_mm = to_mm(-lowest);
            settle.both_feet_down = last_feet.iter().all(|f| f.contact);
            settle.drift_mm = to_mm((p - start_pose.translation.vector).xy().norm());
            walk_start = Some(snap.torso);
            planned_origins = Some(planned_ukks_origins(robot, plan, Point3::from(p)));
            // Slip is counted from the start of the walk.
            slips.iter_mut().for_each(SlipTracker::restart);
        }
        if n == settle_steps + walk_steps {
            walk_end.get_or_insert(snap.torso);
        }
        // Samples due now: the state after n steps.
        while next_record < record.len() && record[next_record].0 == n {
            let (_, t_s, phase, plan_index) = record[next_record];
            next_record += 1;
            let pred = predicted(&planned_origins, t_s, plan_index);
            samples.push(make_sample(snap, &last_feet, last_com_vel, plan, t_s, phase, pred, &mut slips));
        }
        if n == last {
            break;
        }

        let t_next = time_of(n + 1);
        let now = &trace.steps[n + 1];
        let mut feet = feet_of(now);
        let com_vel = (now.com_in_world - snap.com_in_world) / dt;
        let in_walk = t_next > t0 + 0.5 * dt;
        let torso_tilt_rad = tilt_of(&now.torso);

        // Servo tracking (against the plan) and torque.
        let mut max_err: f64 = 0.0;
        for i in 0..12 {
            let err = now.q_target_rad[i] - now.q_rad[i];
            max_err = max_err.max(err.abs());
            if in_walk {
                stats.max_torque = stats.max_torque.max(now.torque_nm[i].abs());
                stats.saturated += u64::from(now.saturated[i]);
                stats.sum_err2 += err * err;
                stats.n_err += 1;
            }
        }
        if in_walk {
            stats.max_err_rad = stats.max_err_rad.max(max_err);
        } else {
            settle.max_tracking_error_deg = settle.max_tracking_error_deg.max(to_deg(max_err));
        }

        for (s, slip) in slips.iter_mut().enumerate() {
            let speed = slip.update(t_next, dt, criteria.support_debounce_s, &last_feet[s], &mut feet[s]);
            if let (true, Some(speed)) = (in_walk, speed) {
                stats.max_slip_speed[s] = stats.max_slip_speed[s].max(speed);
                stats.max_slip_m[s] = stats.max_slip_m[s].max(slip.net.norm());
                stats.max_slip_path_m[s] = stats.max_slip_path_m[s].max(slip.path_m);
            }
        }

        if in_walk && !fixed {
            let support = plan.support_points.support_at(t_next);
            let planned = [support.left_down(), support.right_down()];
            stats.max_tilt_rad = stats.max_tilt_rad.max(torso_tilt_rad);
            for side in Side::BOTH {
                let s = side.index();
                if planned[s] {
                    stats.max_stance_tilt_rad[s] = stats.max_stance_tilt_rad[s].max(feet[s].tilt_rad);
                }
                let (confirmed, ended) =
                    mismatches[s].update(t_next, planned[s], feet[s].contact, criteria.support_debounce_s);
                if let Some(m) = confirmed {
                    stats.confirm(side, m);
                }
                if let Some((m, duration_s)) = ended {
                    stats.count(m, duration_s);
                }
            }
            if t_next <= t_end + 0.5 * dt {
                // The static test of the simulated COG over the feet in contact (world ground plane).
                let polygon = polygon_of(&feet);
                if !polygon.is_empty() {
                    let m = static_stability(&polygon, now.com_in_world.xy()).margin_m;
                    stats.min_margin_m = Some(stats.min_margin_m.map_or(m, |old: f64| old.min(m)));
                }
                let (cog_pred, _) = predicted(&planned_origins, t_next, None);
                stats.max_cog_error_m = stats.max_cog_error_m.max((now.com_in_world.xy() - cog_pred).norm());
                if let Some(cop) = now.cop_in_world {
                    stats.max_cop_offset_m = stats.max_cop_offset_m.max((cop.xy() - cog_pred).norm());
                }
            }
        }
        n += 1;
        last_feet = feet;
        last_com_vel = com_vel;
        if !fixed {
            // Falls, in the settle too.
            if let Some(cause) = fall_cause(torso_tilt_rad, now.touching.as_deref(), criteria) {
                stats.disagree(t_next, format!("fall: {cause}"));
                fall = Some((t_next, cause));
                // The fall's own sample, then stop.
                walk_end.get_or_insert(now.torso);
                let phase = if !in_walk {
                    Phase::Settle
                } else if t_next <= t_end + 0.5 * dt {
                    Phase::Walk
                } else {
                    Phase::Hold
                };
                let pred = predicted(&planned_origins, t_next, None);
                samples.push(make_sample(now, &last_feet, last_com_vel, plan, t_next, phase, pred, &mut slips));
                break;
            }
        }
    }
    // A blow-up after the fall these criteria find is not part of the judged run.
    let failure = meta.failure.clone().filter(|_| fall.is_none());
    let total_steps = settle_steps + walk_steps + hold_steps;
    if fall.is_none() && failure.is_none() && meta.controller_error.is_none() && n < total_steps {
        return Err(bad(format!(
            "the run stops after {n} of {total_steps} steps without a fall by these criteria (it was stepped with a fall tilt of {:.1} deg)",
            meta.stop_tilt_rad.to_degrees()
        )));
    }
    let steps_taken = if failure.is_some() { n + 1 } else { n };
    let t_stop = time_of(steps_taken);
    for m in &mismatches {
        if let Some((m, duration_s)) = m.finish(t_stop) {
            stats.count(m, duration_s);
        }
    }

    let (distance_mm, lateral_drift_mm, yaw_drift_deg) = match (walk_start, walk_end, &failure) {
        (Some(a), Some(b), None) => {
            let d = b.translation.vector - a.translation.vector;
            let yaw = |iso: &Isometry3<f64>| rpy_from_rotation(&iso.rotation.to_rotation_matrix()).2;
            let mut dyaw = yaw(&b) - yaw(&a);
            dyaw = (dyaw + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
            (to_mm(d.x), to_mm(d.y), to_deg(dyaw))
        }
        _ => (0.0, 0.0, 0.0),
    };
    let numerical_failure = failure.is_some();
    let fell = fall.is_some() && !numerical_failure;
    let completed = !fell && !numerical_failure && meta.controller_error.is_none();
    let predicted_statically_stable = plan.statically_stable();
    let first_disagreement = if fixed || numerical_failure { None } else { stats.first_disagreement.clone() };
    let prediction_held = !fixed && predicted_statically_stable && completed && first_disagreement.is_none();
    let sim_time_s = steps_taken as f64 * dt;
    let wall_time_s = meta.wall_time_s;
    let fall_time_s = fall.as_ref().filter(|_| fell).map(|f| f.0);
    let report = SimReport {
        mode: if fixed { "fixed_torso" } else { "walk" },
        mass_kg: meta.mass_kg,
        plan_mass_kg: robot.total_mass(),
        completed,
        fell,
        fall_time_s,
        fall_cause: fall.as_ref().filter(|_| fell).map(|f| f.1.clone()),
        numerical_failure,
        numerical_failure_message: failure.as_ref().map(|f| f.1.clone()),
        numerical_failure_time_s: failure.as_ref().map(|f| f.0),
        distance_mm,
        predicted_distance_mm,
        lateral_drift_mm,
        yaw_drift_deg,
        max_tilt_deg: to_deg(stats.max_tilt_rad),
        max_slip_mm: PerFoot::from_array(stats.max_slip_m.map(to_mm)),
        max_slip_path_mm: PerFoot::from_array(stats.max_slip_path_m.map(to_mm)),
        max_slip_speed_mm_per_s: PerFoot::from_array(stats.max_slip_speed.map(to_mm)),
        max_stance_foot_tilt_deg: PerFoot::from_array(stats.max_stance_tilt_rad.map(to_deg)),
        predicted_statically_stable,
        predicted_min_margin_mm: to_mm(plan.min_margin_m()),
        simulated_min_margin_mm: stats.min_margin_m.map(to_mm),
        prediction_held,
        first_disagreement_s: first_disagreement.as_ref().map(|d| d.0),
        first_disagreement: first_disagreement.map(|d| d.1),
        first_tip_s: stats.first_tip_s,
        first_scuff_s: stats.first_scuff_s,
        tip_time_s: stats.tip_time_s,
        scuff_time_s: stats.scuff_time_s,
        max_cog_error_mm: to_mm(stats.max_cog_error_m),
        max_cop_offset_mm: to_mm(stats.max_cop_offset_m),
        max_tracking_error_deg: to_deg(stats.max_err_rad),
        rms_tracking_error_deg: if stats.n_err > 0 {
            to_deg((stats.sum_err2 / stats.n_err as f64).sqrt())
        } else {
            0.0
        },
        max_torque_nm: stats.max_torque,
        torque_saturation_ratio: if stats.n_err > 0 { stats.saturated as f64 / stats.n_err as f64 } else { 0.0 },
        servo: meta.servo.clone(),
        servo_joints: meta.servo_joints.clone(),
        settle,
        balance: crate::balance::analyse_run(robot, plan, &samples, fall_time_s, &criteria.balance).0,
        control: crate::control::summarise(trace),
        dt_s: dt,
        solver_iterations: meta.solver_iterations,
        steps: steps_taken as u64,
        sim_time_s,
        wall_time_s,
        steps_per_wall_s: steps_taken as f64 / wall_time_s.max(1e-12),
        realtime_factor: sim_time_s / wall_time_s.max(1e-12),
    };
    Ok(SimRun { report, samples, joint_names: meta.joint_names.clone() })
}

/// The support polygon of the feet in contact: their sole corners projected on the ground.
fn polygon_of(feet: &[FootState; 2]) -> Vec<Point2<f64>> {
    let corners = |f: &FootState| f.sole_corners_in_world.map(|c| Point2::new(c.x, c.y));
    let left = feet[0].contact.then(|| corners(&feet[0]));
    let right = feet[1].contact.then(|| corners(&feet[1]));
    support_polygon(left.as_ref(), right.as_ref())
}

#[allow(clippy::too_many_arguments)] // reason: the loop's state, passed once per recording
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::{FootMeasure, TraceMeta};
    use approx::assert_relative_eq;
    use biped_gait::PlanConfig;
    use nalgebra::{Translation3, UnitQuaternion};

    const DT: f64 = 0.001;

    fn thesis() -> (Robot, Plan) {
        let robot = Robot::thesis();
        let plan = biped_gait::plan(&robot, &PlanConfig::thesis()).unwrap();
        (robot, plan)
    }

    /// A hand-made run of `plan`: the robot standing still on both feet (15 N
    /// each), tracking perfectly, 0.2 s of settle and of hold; `edit(n, t, step)`
    /// changes step `n` (walk time `t`).
    fn standing(plan: &Plan, edit: impl Fn(usize, f64, &mut TraceStep)) -> Trace {
        let (settle_steps, hold_steps) = (200u64, 200u64);
        let t0 = plan.samples[0].t_s;
        let walk_steps = ((plan.samples[plan.samples.len() - 1].t_s - t0) / DT).round() as u64;
        let t_begin = t0 - settle_steps as f64 * DT;
        let foot = |y: f64| FootMeasure {
            world_from_foot: Isometry3::translation(0.0, y, 0.0),
            normal_force_n: 15.0,
            tangential_force_n: 0.0,
            cop_in_world: Some(Point3::new(0.0, y, 0.0)),
            contact_points_in_world: Vec::new(),
        };
        let steps = (0..=(settle_steps + walk_steps + hold_steps) as usize)
            .map(|n| {
                let mut s = TraceStep {
                    torso: Isometry3::translation(0.0, 0.0, 0.25),
                    com_in_world: Point3::new(0.0, 0.0, 0.2),
                    cop_in_world: Some(Point3::origin()),
                    feet: [foot(0.05), foot(-0.05)],
                    q_rad: [0.0; 12],
                    qd_rad_per_s: [0.0; 12],
                    q_target_rad: [0.0; 12],
                    q_goal_rad: [0.0; 12],
                    q_set_point_rad: [0.0; 12],
                    torque_nm: [0.0; 12],
                    saturated: [false; 12],
                    touching: None,
                    control: None,
                };
                edit(n, t_begin + n as f64 * DT, &mut s);
                s
            })
            .collect();
        Trace {
            meta: TraceMeta {
                engine: "hand-made".into(),
                dt_s: DT,
                t_begin_s: t_begin,
                settle_steps,
                walk_steps,
                hold_steps,
                fixed_torso: false,
                mass_kg: 3.0,
                stop_tilt_rad: 45f64.to_radians(),
                failure: None,
                joint_names: (0..12).map(|j| format!("j{j}")).collect(),
                servo: crate::ServoModel::ideal(),
                servo_joints: Vec::new(),
                solver_iterations: 1,
                wall_time_s: 1.0,
                plan_fingerprint: plan_fingerprint(plan),
                setup_fingerprint: String::new(),
                controller: "open-loop".into(),
                controller_error: None,
            },
            steps,
        }
    }

    /// The first double-support interval of the walk is long enough for the lifts below.
    fn first_double_support_end(plan: &Plan) -> f64 {
        let mut t = plan.samples[0].t_s;
        while plan.support_points.support_at(t) == Support::Both {
            t += DT;
        }
        t
    }

    #[test]
    fn a_planned_stance_foot_lifted_40_ms_is_timing_60_ms_is_tipping() {
        let (robot, plan) = thesis();
        assert!(first_double_support_end(&plan) > 0.2, "the thesis walk starts with a weight shift");
        for (lift_s, tips) in [(0.040, false), (0.060, true)] {
            // Lifted at 50 ms: the left sole's force drops to 0.
            let trace = standing(&plan, |_, t, s| {
                if (0.05 - 1e-9..0.05 + lift_s - 1e-9).contains(&t) {
                    s.feet[0].normal_force_n = 0.0;
                    s.feet[0].cop_in_world = None;
                }
            });
            let r = judge(&robot, &plan, &trace, &Criteria::default()).unwrap().report;
            assert!(!r.fell && r.completed);
            if tips {
                assert_relative_eq!(r.first_tip_s.expect("a 60 ms lift is tipping"), 0.05, epsilon = 1e-9);
                assert_relative_eq!(r.tip_time_s, lift_s, epsilon = 1.5 * DT);
                assert!(r.first_disagreement.as_deref().unwrap().contains("tipping"));
            } else {
                assert_eq!(r.first_tip_s, None, "a 40 ms lift is touch-down timing");
                assert_eq!(r.tip_time_s, 0.0);
            }
            // The standing robot never lifts its swing foot: scuffing from the first swing on.
            assert!(r.first_scuff_s.unwrap() >= first_double_support_end(&plan) - 1e-9);
            // A stricter debounce (30 ms) confirms the 40 ms lift too: re-judged, not re-stepped.
            let strict = Criteria { support_debounce_s: 0.030, ..Criteria::default() };
            assert!(judge(&robot, &plan, &trace, &strict).unwrap().report.first_tip_s.is_some());
        }
    }

    #[test]
    fn a_leg_link_on_the_ground_is_a_fall_and_a_tilt_beyond_the_criterion_too() {
        let (robot, plan) = thesis();
        let trace = standing(&plan, |_, t, s| {
            if t >= 0.5 - 1e-9 {
                s.touching = Some("left_shank".into());
            }
        });
        let r = judge(&robot, &plan, &trace, &Criteria::default()).unwrap().report;
        assert!(r.fell && !r.completed && !r.prediction_held);
        assert_relative_eq!(r.fall_time_s.unwrap(), 0.5, epsilon = 1e-9);
        assert_eq!(r.fall_cause.as_deref(), Some("left_shank touched the ground"));

        // The torso leaning 30 deg from 1 s on: no fall at 45 deg, a fall at 20 deg.
        let lean = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 30f64.to_radians());
        let trace = standing(&plan, |_, t, s| {
            if t >= 1.0 - 1e-9 {
                s.torso = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.25), lean);
            }
        });
        let r = judge(&robot, &plan, &trace, &Criteria::default()).unwrap().report;
        assert!(!r.fell);
        assert_relative_eq!(r.max_tilt_deg, 30.0, epsilon = 1e-9);
        let strict = Criteria { fall_tilt_rad: 20f64.to_radians(), ..Criteria::default() };
        let r = judge(&robot, &plan, &trace, &strict).unwrap().report;
        assert!(r.fell);
        assert_relative_eq!(r.fall_time_s.unwrap(), 1.0, epsilon = 1e-9);
        assert!(r.fall_cause.unwrap().starts_with("torso tilt 30.0 deg"));
        assert!(fall_cause(0.1, None, &Criteria::default()).is_none());
    }

    #[test]
    fn a_fall_that_stricter_criteria_find_before_a_blow_up_is_a_fall() {
        let (robot, plan) = thesis();
        let lean = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 30f64.to_radians());
        let mut trace = standing(&plan, |_, t, s| {
            if t >= 1.0 - 1e-9 {
                s.torso = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.25), lean);
            }
        });
        // The physics blew up in the step after t = 2 s: the stored run ends there.
        let last = ((2.0 - trace.meta.t_begin_s) / DT).round() as usize;
        trace.steps.truncate(last + 1);
        trace.meta.failure = Some((trace.time_of(last + 1), "torso: velocity went non-finite".into()));
        let r = judge(&robot, &plan, &trace, &Criteria::default()).unwrap().report;
        assert!(r.numerical_failure && !r.fell);
        assert_eq!(r.steps as usize, last + 1);
        let strict = Criteria { fall_tilt_rad: 20f64.to_radians(), ..Criteria::default() };
        let r = judge(&robot, &plan, &trace, &strict).unwrap().report;
        assert!(r.fell && !r.numerical_failure, "{:?}", r.numerical_failure_message);
        assert_relative_eq!(r.fall_time_s.unwrap(), 1.0, epsilon = 1e-9);
        assert_eq!(r.steps as usize, ((1.0 - trace.meta.t_begin_s) / DT).round() as usize);
    }

    #[test]
    fn a_run_longer_than_its_protocol_is_refused() {
        let (robot, plan) = thesis();
        let mut trace = standing(&plan, |_, _, _| {});
        let extra = trace.steps[0].clone();
        trace.steps.push(extra);
        let err = judge(&robot, &plan, &trace, &Criteria::default()).unwrap_err().to_string();
        assert!(err.contains("expected at most"), "{err}");
    }

    #[test]
    fn a_run_cut_short_without_a_fall_cannot_be_judged() {
        let (robot, plan) = thesis();
        let mut trace = standing(&plan, |_, _, _| {});
        trace.steps.truncate(1000);
        let err = judge(&robot, &plan, &trace, &Criteria::default()).unwrap_err().to_string();
        assert!(err.contains("without a fall"), "{err}");
    }
}
