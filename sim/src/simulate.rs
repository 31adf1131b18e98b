//! [`simulate`]: a plan executed by the physics robot ([`crate::step`]: a
//! stored run, [`crate::trace::Trace`]) and judged against the plan's static
//! prediction ([`crate::monitors`]).

use biped_gait::Plan;
use biped_model::Robot;

use crate::SimError;
use crate::config::SimConfig;
use crate::monitors::{Criteria, judge};
use crate::servo::stream::ServoStream;
use crate::step::step_rapier;
use crate::trace::Trace;

pub use crate::report::{FootState, HeldShare, PerFoot, Phase, PhaseHeld, SettleReport, SimReport, SimRun, SimSample};

/// The world pose of UKKS the plan implies, if planted feet never slip (moved
/// to the gait crate, where the planned ZMP needs it too).
pub use biped_gait::planned_ukks_origins;

/// Executes `plan` with the physics robot built from `robot` and compares it
/// with the plan's prediction.
///
/// `Err` only for invalid input (configuration, plan, robot); a fall or a
/// numerical blow-up is a result, in the report.
pub fn simulate(robot: &Robot, plan: &Plan, cfg: &SimConfig) -> Result<SimRun, SimError> {
    simulate_with_stream(robot, plan, cfg, None)
}

/// [`simulate`] with the DX-117 servos commanded by `stream` (a replayed
/// `--export-servo` file, hand-edited or logged from the robot) instead of the
/// plan's own stream ([`ServoStream::from_plan`]); the plan still gives the
/// start pose and the prediction. `stream` is ignored by the ideal servo.
pub fn simulate_with_stream(
    robot: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
) -> Result<SimRun, SimError> {
    Ok(simulate_traced(robot, plan, cfg, stream)?.0)
}

/// [`simulate_with_stream`], also returning the stored run it judged (to
/// write as `trace.csv` and re-judge later with other [`Criteria`]).
pub fn simulate_traced(
    robot: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
) -> Result<(SimRun, Trace), SimError> {
    let trace = step_rapier(robot, plan, cfg, stream)?;
    let run = judge(robot, plan, &trace, &cfg.criteria())?;
    Ok((run, trace))
}

/// Re-judges a stored run with other criteria, without stepping again.
pub fn rejudge(robot: &Robot, plan: &Plan, trace: &Trace, criteria: &Criteria) -> Result<SimRun, SimError> {
    judge(robot, plan, trace, criteria)
}
