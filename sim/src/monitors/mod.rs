//! The verdicts of a run: pure functions of a stored run ([`Trace`]) and the
//! [`Criteria`], so a threshold can change without stepping again.
//!
//! Each verdict is one function of a run's [`Span`] (the trace, its criteria
//! and where the judged stretch ends), callable alone:
//!
//! * **fall** ([`fall()`], [`fall_cause`]): torso tilt beyond
//!   [`Criteria::fall_tilt_rad`] or a non-sole link on the ground with more
//!   than [`Criteria::link_touch_n`]; the span ends there;
//! * **support** ([`support()`]): tipping and scuffing episodes longer than the
//!   debounce, against the plan's support schedule;
//! * **slip** ([`slip()`]): each sole's slide per contact episode;
//! * **servo** ([`tracking()`], [`servo_joints`]): tracking against the plan,
//!   torque, saturation, each servo's torque-speed envelope;
//! * **prediction** ([`prediction()`], [`settle`], [`travel`]): tilt, static
//!   margin of the simulated COG over the feet in contact, COG and CoP against
//!   the prediction, the settle, the distance walked;
//! * **samples** ([`samples()`]) at the plan's times, and from them the
//!   **balance** analysis ([`crate::balance`]): capture point, CoP against the
//!   planned ZMP, when balance was lost.
//!
//! [`judge`] puts them together into the [`SimRun`] that [`crate::simulate()`]
//! returns. The stepping's stop ([`crate::Protocol::stop_tilt_rad`],
//! [`crate::Protocol::stop_link_touch_n`]) is the experiment's, not a
//! verdict: any criteria at least as strict judge the same trace
//! ([`Criteria::judgeable`]).

pub mod prediction;
pub mod samples;
pub mod slip;
pub mod span;
pub mod support;
pub mod tracking;

use biped_gait::{Plan, planned_ukks_origins};
use biped_model::Robot;
use nalgebra::Point3;

use crate::SimError;
use crate::balance::BalanceConfig;
use crate::report::{PerFoot, SimReport, SimRun};
use crate::trace::{LinkTouch, Trace};

pub use prediction::{Anchored, Prediction, Travel, polygon_of, prediction, settle, travel};
pub use samples::samples;
pub use slip::{Slip, slip};
pub use span::{Fall, Span, SpanStep, fall, feet_of, foot_state, tilt_of};
pub use support::{SupportVerdict, support};
pub use tracking::{Tracking, servo_joints, tracking};

/// The thresholds the monitors judge a run by.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Criteria {
    /// Torso tilt (angle of its z axis from the vertical) that counts as a fall (rad).
    pub fall_tilt_rad: f64,
    /// A non-sole link on the ground is a fall when its ground contacts carry
    /// more than this (N).
    pub link_touch_n: f64,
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

/// What a fall tilt must be, as a scenario's `fall_tilt_deg`, `--fall-tilt-deg`
/// and [`Criteria::validate`] check it (one bound): more than 0, at most 90 deg
/// (a torso tilted beyond 90 deg lies on the ground: no larger tilt is a later fall).
pub const FALL_TILT_EXPECTED: &str = "an angle in (0, 90] deg";

impl Criteria {
    /// Whether `rad` is a fall tilt ([`FALL_TILT_EXPECTED`]).
    pub fn fall_tilt_valid(rad: f64) -> bool {
        rad > 0.0 && rad <= 90f64.to_radians()
    }

    /// Checks every value's range.
    pub fn validate(&self) -> Result<(), SimError> {
        let tilt = self.fall_tilt_rad;
        if !Self::fall_tilt_valid(tilt) {
            return Err(SimError::InvalidConfig { field: "fall_tilt_rad", value: tilt, expected: FALL_TILT_EXPECTED });
        }
        crate::config::finite_non_negative("link_touch_n", self.link_touch_n)?;
        crate::config::finite_non_negative("contact_threshold_n", self.contact_threshold_n)?;
        crate::config::finite_non_negative("support_debounce_s", self.support_debounce_s)
    }

    /// Whether a run stepped until `stop_tilt_rad` and `stop_link_touch_n`
    /// (its protocol's stop) can be judged by these criteria: every fall they
    /// find must lie before the stepping stopped, so neither the fall tilt nor
    /// the link-touch force may be more lenient than the stop's. Else the
    /// field, its value and what it needed.
    pub fn judgeable(
        &self,
        stop_tilt_rad: f64,
        stop_link_touch_n: f64,
    ) -> Result<(), (&'static str, f64, &'static str)> {
        if self.fall_tilt_rad > stop_tilt_rad + 1e-12 {
            return Err((
                "fall_tilt_rad",
                self.fall_tilt_rad,
                "at most the tilt the stepping stops at (protocol.stop_tilt_rad): a looser fall criterion needs a new run",
            ));
        }
        if self.link_touch_n > stop_link_touch_n + 1e-12 {
            return Err((
                "link_touch_n",
                self.link_touch_n,
                "at most the link force the stepping stops at (protocol.stop_link_touch_n): a more lenient touch criterion needs a new run",
            ));
        }
        Ok(())
    }
}

/// Why the robot fell after this step, if it did: its torso tilt beyond the
/// criterion (checked first) or a non-sole link on the ground with more than
/// [`Criteria::link_touch_n`].
pub fn fall_cause(torso_tilt_rad: f64, touching: Option<&LinkTouch>, criteria: &Criteria) -> Option<String> {
    if torso_tilt_rad > criteria.fall_tilt_rad {
        Some(format!(
            "torso tilt {:.1} deg beyond {:.1} deg",
            torso_tilt_rad.to_degrees(),
            criteria.fall_tilt_rad.to_degrees()
        ))
    } else {
        touching.filter(|t| t.normal_force_n > criteria.link_touch_n).map(|t| format!("{} touched the ground", t.link))
    }
}

fn to_deg(rad: f64) -> f64 {
    rad.to_degrees()
}

fn to_mm(m: f64) -> f64 {
    m * 1e3
}

/// Judges a stored run of `plan` by `criteria`: every verdict and statistic of
/// the [`SimReport`], and the samples at the plan's times. Each verdict is a
/// function of its own over the run's [`Span`] ([`fall`], [`support()`],
/// [`slip()`], [`tracking()`], [`servo_joints`], [`settle`], [`travel`],
/// [`prediction()`], [`samples()`], the balance analysis); this only puts
/// them together.
///
/// `robot` is the planned (nominal) robot: the prediction carries its plan into
/// the world. Errors: a trace of another plan, or criteria the trace cannot
/// answer (a fall tilt beyond the one the stepping stopped at).
pub fn judge(robot: &Robot, plan: &Plan, trace: &Trace, criteria: &Criteria) -> Result<SimRun, SimError> {
    let span = Span::new(plan, trace, criteria)?;
    let meta = &trace.meta;
    let fixed = meta.fixed_torso;
    let dt = meta.dt_s;

    let samples = self::samples(robot, plan, &span);
    let support = self::support(plan, &span);
    let slip = self::slip(robot, &span);
    let tracking = self::tracking(&span);
    let prediction = self::prediction(robot, plan, &span);
    let travel = self::travel(&span);

    let failure = span.failure();
    let numerical_failure = failure.is_some();
    let fell = span.fall.is_some() && !numerical_failure;
    let fall = span.fall.as_ref().filter(|_| fell);
    let completed = !fell && !numerical_failure && meta.controller_error.is_none();
    let predicted_statically_stable = plan.statically_stable();
    // The first disagreement with the plan: the earliest confirmed support
    // episode, or the fall (the first of equals as they were found).
    let first_disagreement = if fixed || numerical_failure {
        None
    } else {
        let falls = span.fall.iter().map(|f| (f.t_s, format!("fall: {}", f.cause)));
        support.episodes.iter().cloned().chain(falls).fold(None, |best: Option<(f64, String)>, d| match best {
            Some(b) if b.0 <= d.0 => Some(b),
            _ => Some(d),
        })
    };
    let prediction_held = !fixed && predicted_statically_stable && completed && first_disagreement.is_none();
    let steps_taken = span.steps_taken();
    let sim_time_s = steps_taken as f64 * dt;
    let wall_time_s = meta.wall_time_s;
    let fall_time_s = fall.map(|f| f.t_s);
    let predicted_distance_mm = {
        let o = planned_ukks_origins(robot, plan, Point3::origin());
        to_mm(o[o.len() - 1].x - o[0].x)
    };
    let report = SimReport {
        mode: if fixed { "fixed_torso" } else { "walk" },
        mass_kg: meta.mass_kg,
        plan_mass_kg: robot.total_mass(),
        completed,
        fell,
        fall_time_s,
        fall_cause: fall.map(|f| f.cause.clone()),
        numerical_failure,
        numerical_failure_message: failure.map(|f| f.1.clone()),
        numerical_failure_time_s: failure.map(|f| f.0),
        distance_mm: to_mm(travel.forward_m),
        predicted_distance_mm,
        lateral_drift_mm: to_mm(travel.lateral_m),
        yaw_drift_deg: to_deg(travel.yaw_rad),
        max_tilt_deg: to_deg(prediction.max_tilt_rad),
        max_slip_mm: PerFoot::from_array(slip.max_slip_m.map(to_mm)),
        max_slip_path_mm: PerFoot::from_array(slip.max_path_m.map(to_mm)),
        max_slip_speed_mm_per_s: PerFoot::from_array(slip.max_speed_m_per_s.map(to_mm)),
        max_stance_foot_tilt_deg: PerFoot::from_array(prediction.max_stance_tilt_rad.map(to_deg)),
        predicted_statically_stable,
        predicted_min_margin_mm: to_mm(plan.min_margin_m()),
        simulated_min_margin_mm: prediction.min_margin_m.map(to_mm),
        prediction_held,
        first_disagreement_s: first_disagreement.as_ref().map(|d| d.0),
        first_disagreement: first_disagreement.map(|d| d.1),
        first_tip_s: support.first_tip_s,
        first_scuff_s: support.first_scuff_s,
        tip_time_s: support.tip_time_s,
        scuff_time_s: support.scuff_time_s,
        prediction_held_share: (!fixed).then(|| {
            let phase = |i: usize| crate::report::PhaseHeld {
                planned_s: support.phase_planned_s[i],
                held_s: support.phase_held_s[i],
            };
            let planned: f64 = support.phase_planned_s.iter().sum();
            crate::report::HeldShare {
                fraction: support.phase_held_s.iter().sum::<f64>() / planned.max(f64::MIN_POSITIVE),
                double_support: phase(0),
                left_support: phase(1),
                right_support: phase(2),
            }
        }),
        max_cog_error_mm: to_mm(prediction.max_cog_error_m),
        max_cop_offset_mm: to_mm(prediction.max_cop_offset_m),
        max_tracking_error_deg: to_deg(tracking.max_error_rad),
        rms_tracking_error_deg: to_deg(tracking.rms_error_rad),
        max_torque_nm: tracking.max_torque_nm,
        torque_saturation_ratio: tracking.saturation_ratio,
        servo: meta.servo.clone(),
        servo_joints: servo_joints(&span),
        settle: settle(robot, &span),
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

#[cfg(test)]
mod tests {
    use super::*;

    use crate::trace::{FootMeasure, TraceMeta, TraceStep, plan_fingerprint};
    use approx::assert_relative_eq;
    use biped_gait::{PlanConfig, Support};
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

    const DT: f64 = 0.001;

    #[test]
    fn a_fall_tilt_is_more_than_0_and_at_most_90_deg() {
        let with = |deg: f64| Criteria { fall_tilt_rad: deg.to_radians(), ..Criteria::default() }.validate();
        assert!(with(90.0).is_ok() && with(0.5).is_ok());
        for bad in [0.0, -10.0, 90.5, 180.0, f64::NAN] {
            assert!(with(bad).is_err(), "{bad} deg accepted");
        }
    }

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
                    headroom_nm: [1.0; 12],
                    speed_limited: [false; 12],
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
                trace_format: crate::trace::TRACE_FORMAT,
                stop_tilt_rad: 45f64.to_radians(),
                stop_link_touch_n: 0.0,
                failure: None,
                joint_names: (0..12).map(|j| format!("j{j}")).collect(),
                servo: crate::ServoModel::ideal(),
                servo_torque_limit_nm: vec![3.6; 12],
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
    fn the_held_share_is_the_walk_time_with_the_planned_support() {
        // A robot that stands through the thesis plan: in double support its
        // support is the plan's, but for a 60 ms lift of the left sole (tipping);
        // in every single support the swing foot stays down (scuffing from the
        // phase's first step, confirmed after the debounce, so the whole phase
        // is not held). Expected: double support held = planned - 60 ms, single
        // support 0, the fraction their ratio to the walk.
        let (robot, plan) = thesis();
        let trace = standing(&plan, |_, t, s| {
            if (0.05 - 1e-9..0.11 - 1e-9).contains(&t) {
                s.feet[0].normal_force_n = 0.0;
                s.feet[0].cop_in_world = None;
            }
        });
        let r = judge(&robot, &plan, &trace, &Criteria::default()).unwrap().report;
        let h = r.prediction_held_share.expect("a walk on the ground");
        let walk = plan.samples[plan.samples.len() - 1].t_s - plan.samples[0].t_s;
        let planned = h.double_support.planned_s + h.left_support.planned_s + h.right_support.planned_s;
        assert_relative_eq!(planned, walk, epsilon = 1e-9);
        assert!(h.left_support.planned_s > 1.0 && h.right_support.planned_s > 1.0, "{h:?}");
        assert_relative_eq!(h.double_support.held_s, h.double_support.planned_s - 0.06, epsilon = 1.5 * DT);
        assert_eq!((h.left_support.held_s, h.right_support.held_s), (0.0, 0.0), "{h:?}");
        assert_relative_eq!(h.fraction, h.double_support.held_s / walk, epsilon = 1e-12);
        assert!(!r.prediction_held);
    }

    #[test]
    fn a_leg_link_on_the_ground_is_a_fall_and_a_tilt_beyond_the_criterion_too() {
        let (robot, plan) = thesis();
        let trace = standing(&plan, |_, t, s| {
            if t >= 0.5 - 1e-9 {
                s.touching = Some(LinkTouch { link: "left_shank".into(), normal_force_n: 2.0 });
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

    #[test]
    fn a_link_touch_is_a_fall_above_the_threshold_and_only_then() {
        let (robot, plan) = thesis();
        // A shank rests on the ground with 2 N from 0.5 s on.
        let trace = standing(&plan, |_, t, s| {
            if t >= 0.5 - 1e-9 {
                s.touching = Some(LinkTouch { link: "left_shank".into(), normal_force_n: 2.0 });
            }
        });
        let r = judge(&robot, &plan, &trace, &Criteria::default()).unwrap().report;
        assert!(r.fell, "0 N: any touch is a fall");
        // A 5 N threshold ignores the 2 N touch, in a run stepped through touches up to 5 N.
        let lenient = Criteria { link_touch_n: 5.0, ..Criteria::default() };
        let mut stepped_lenient = trace.clone();
        stepped_lenient.meta.stop_link_touch_n = 5.0;
        let r = judge(&robot, &plan, &stepped_lenient, &lenient).unwrap().report;
        assert!(!r.fell && r.completed, "{:?}", r.fall_cause);
        // A run stepped with a 5 N stop judged at 0 N (stricter): the touch is a fall again.
        let r = judge(&robot, &plan, &stepped_lenient, &Criteria::default()).unwrap().report;
        assert!(r.fell);
        // A 5 N threshold on a run stopped at the first touch needs steps it does not have.
        let err = judge(&robot, &plan, &trace, &lenient).unwrap_err().to_string();
        assert!(err.contains("link_touch_n") && err.contains("stepped"), "{err}");
    }

    #[test]
    fn the_servo_statistics_end_at_the_fall_these_criteria_find() {
        let (robot, plan) = thesis();
        let lean = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 30f64.to_radians());
        // Leaning 30 deg from 1 s; joint 3 gives 2.5 N m and is at its envelope from 1.5 s.
        let trace = standing(&plan, |_, t, s| {
            if t >= 1.0 - 1e-9 {
                s.torso = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.25), lean);
            }
            s.torque_nm[3] = if t >= 1.5 - 1e-9 { 2.5 } else { 0.5 };
            s.headroom_nm[3] = if t >= 1.5 - 1e-9 { 0.0 } else { 1.0 };
        });
        let loose = judge(&robot, &plan, &trace, &Criteria::default()).unwrap().report;
        assert!(!loose.fell);
        assert_eq!(loose.servo_joints[3].peak_torque_nm, 2.5);
        assert_eq!(loose.servo_joints[3].min_envelope_headroom_nm, 0.0);
        assert_eq!(loose.servo_joints[3].torque_limit_nm, 3.6);
        // At 20 deg the robot fell at 1 s: what came after is not part of the judged run.
        let strict = Criteria { fall_tilt_rad: 20f64.to_radians(), ..Criteria::default() };
        let r = judge(&robot, &plan, &trace, &strict).unwrap().report;
        assert!(r.fell);
        assert_eq!(r.servo_joints[3].peak_torque_nm, 0.5);
        assert_eq!(r.servo_joints[3].min_envelope_headroom_nm, 1.0);
        assert_eq!(r.max_torque_nm, 0.5);
    }

    #[test]
    fn each_verdict_alone_gives_what_judge_reports() {
        let (robot, plan) = thesis();
        // A tipping episode (the left sole off for 60 ms at 50 ms) and a fall at 1.2 s.
        let lean = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 50f64.to_radians());
        let trace = standing(&plan, |_, t, s| {
            if (0.05 - 1e-9..0.11 - 1e-9).contains(&t) {
                s.feet[0].normal_force_n = 0.0;
                s.feet[0].cop_in_world = None;
            }
            if t >= 1.2 - 1e-9 {
                s.torso = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.25), lean);
            }
        });
        let criteria = Criteria::default();
        let r = judge(&robot, &plan, &trace, &criteria).unwrap().report;
        let f = fall(&trace, &criteria).expect("a fall");
        assert_relative_eq!(f.t_s, 1.2, epsilon = 1e-9);
        assert_eq!(r.fall_time_s, Some(f.t_s));
        let span = Span::new(&plan, &trace, &criteria).unwrap();
        assert_eq!(span.last, f.step);
        let s = support(&plan, &span);
        assert_eq!((s.first_tip_s, s.first_scuff_s, s.tip_time_s), (r.first_tip_s, r.first_scuff_s, r.tip_time_s));
        assert_relative_eq!(s.first_tip_s.unwrap(), 0.05, epsilon = 1e-9);
        // The earliest disagreement is the tipping, before the fall.
        assert_eq!(r.first_disagreement_s, s.first_tip_s);
        let t = tracking(&span);
        assert_eq!(to_deg(t.max_error_rad), r.max_tracking_error_deg);
        assert_eq!(settle(&robot, &span), r.settle);
        assert_eq!(to_deg(prediction(&robot, &plan, &span).max_tilt_rad), r.max_tilt_deg);
        assert_eq!(samples(&robot, &plan, &span).len(), judge(&robot, &plan, &trace, &criteria).unwrap().samples.len());
        // The fall's own sample is the last one.
        assert_relative_eq!(samples(&robot, &plan, &span).last().unwrap().t_s, 1.2, epsilon = 1e-9);
    }
}
