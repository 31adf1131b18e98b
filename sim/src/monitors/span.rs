//! What every verdict judges over: the stretch of a stored run from its start
//! to the fall the criteria find (or to its end), and the steps in it with
//! their phase. A verdict function takes a [`Span`] and walks [`Span::steps`].

use biped_gait::Plan;
use biped_model::{Robot, Side};
use nalgebra::{Isometry3, Point3, Vector3};

use super::{Criteria, fall_cause};
use crate::SimError;
use crate::report::FootState;
use crate::trace::{Trace, TraceStep, plan_fingerprint};

/// The fall the criteria find in a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Fall {
    /// The state it was found in (`trace.steps[step]`).
    pub step: usize,
    /// Walk time of that state (s).
    pub t_s: f64,
    /// Why ([`fall_cause`]).
    pub cause: String,
}

/// A stored run as the verdicts see it: the trace, its criteria, and where the
/// judged stretch ends.
pub struct Span<'a> {
    /// The stored run.
    pub trace: &'a Trace,
    /// The thresholds.
    pub criteria: &'a Criteria,
    /// The first fall by these criteria, if any (never with a fixed torso).
    pub fall: Option<Fall>,
    /// The last state judged: the fall's, else the trace's last.
    pub last: usize,
    /// The plan's first and last sample time (walk time, s).
    pub t0_s: f64,
    /// The plan's last sample time (s).
    pub t_end_s: f64,
}

/// One step of a span: from `prev` (state `k - 1`) to `now` (state `k`).
pub struct SpanStep<'a> {
    /// Index of `now` in the trace.
    pub k: usize,
    /// Walk time of `now` (s).
    pub t_s: f64,
    /// The state before.
    pub prev: &'a TraceStep,
    /// The state after.
    pub now: &'a TraceStep,
    /// After the walk began (the settle is over): walk and hold.
    pub in_walk: bool,
    /// In the walk and not after the plan's last sample (no hold).
    pub in_plan: bool,
}

/// Angle of a pose's z axis from the world's (rad).
pub fn tilt_of(iso: &Isometry3<f64>) -> f64 {
    (iso.rotation * Vector3::z()).angle(&Vector3::z())
}

/// A foot of a trace step as the monitors see it: in contact by the criterion,
/// its sole corners from the robot's geometry; slip fields zero (the slip
/// monitor fills them).
pub fn foot_state(robot: &Robot, side: Side, step: &TraceStep, criteria: &Criteria) -> FootState {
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

/// Both feet of a trace step ([`foot_state`]).
pub fn feet_of(robot: &Robot, step: &TraceStep, criteria: &Criteria) -> [FootState; 2] {
    Side::BOTH.map(|side| foot_state(robot, side, step, criteria))
}

/// The first fall by `criteria` in a run: the torso tilted beyond the fall
/// tilt or a non-sole link on the ground ([`fall_cause`]), in the settle too;
/// none with the torso fixed in the air.
pub fn fall(trace: &Trace, criteria: &Criteria) -> Option<Fall> {
    if trace.meta.fixed_torso {
        return None;
    }
    trace.steps.iter().enumerate().skip(1).find_map(|(k, s)| {
        fall_cause(tilt_of(&s.torso), s.touching.as_ref(), criteria).map(|cause| Fall {
            step: k,
            t_s: trace.time_of(k),
            cause,
        })
    })
}

impl<'a> Span<'a> {
    /// The span of a stored run of `plan` judged by `criteria`. Errors: a trace
    /// of another plan, criteria the trace cannot answer (a fall tilt beyond
    /// the one the stepping stopped at, a link threshold below its), a trace
    /// longer than its protocol.
    pub fn new(plan: &Plan, trace: &'a Trace, criteria: &'a Criteria) -> Result<Self, SimError> {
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
        if let Err((field, value, expected)) = criteria.judgeable(meta.stop_tilt_rad, meta.stop_link_touch_n) {
            return Err(bad(format!(
                "{field} = {value}: expected {expected}; the run was stepped until a tilt of {:.1} deg or a link touch above {} N",
                meta.stop_tilt_rad.to_degrees(),
                meta.stop_link_touch_n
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
        let fall = fall(trace, criteria);
        let last = fall.as_ref().map_or(trace.steps.len() - 1, |f| f.step);
        let failure = meta.failure.is_some() && fall.is_none();
        if fall.is_none() && !failure && meta.controller_error.is_none() && last < protocol_steps {
            return Err(bad(format!(
                "the run stops after {last} of {protocol_steps} steps without a fall by these criteria (it was stepped with a fall tilt of {:.1} deg)",
                meta.stop_tilt_rad.to_degrees()
            )));
        }
        Ok(Span {
            trace,
            criteria,
            fall,
            last,
            t0_s: plan.samples[0].t_s,
            t_end_s: plan.samples[plan.samples.len() - 1].t_s,
        })
    }

    /// The physics blew up (and no fall by these criteria came first): walk
    /// time and message.
    pub fn failure(&self) -> Option<&(f64, String)> {
        self.trace.meta.failure.as_ref().filter(|_| self.fall.is_none())
    }

    /// Steps taken in the judged run: to the fall, or to the end (the failed
    /// step counted).
    pub fn steps_taken(&self) -> usize {
        self.last + usize::from(self.failure().is_some())
    }

    /// Whether state `n` is judged as a state of the run (the start of a step
    /// the robot went on from): every state before the fall's, or all of them.
    pub fn reaches(&self, n: usize) -> bool {
        if self.fall.is_some() { n < self.last } else { n <= self.last }
    }

    /// The settle's last state (the walk's start), if the run reaches it.
    pub fn settle_end(&self) -> Option<usize> {
        let n = self.trace.meta.settle_steps as usize;
        self.reaches(n).then_some(n)
    }

    /// The steps of the span, in order.
    pub fn steps(&self) -> impl Iterator<Item = SpanStep<'a>> + '_ {
        let dt = self.trace.meta.dt_s;
        let steps = &self.trace.steps;
        (1..=self.last).map(move |k| {
            let t_s = self.trace.time_of(k);
            let in_walk = t_s > self.t0_s + 0.5 * dt;
            SpanStep {
                k,
                t_s,
                prev: &steps[k - 1],
                now: &steps[k],
                in_walk,
                in_plan: in_walk && t_s <= self.t_end_s + 0.5 * dt,
            }
        })
    }
}
