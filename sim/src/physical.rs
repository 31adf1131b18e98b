//! [`simulate_physical`]: a plan made for the nominal robot, executed by a
//! physical robot with other mass properties ([`biped_model::perturb`]).
//!
//! [`crate::simulate::simulate_with_stream`] takes one robot for both the
//! physics and the predictions. Here the physics ([`step_rapier`]) runs the
//! physical robot and the judge ([`judge`]) gets the planned one, as its docs
//! ask: the kinematic predictions (the planned COG in the world, the sole
//! corners) use geometry, which a perturbation leaves alone, but the plan's
//! mass (`plan_mass_kg`) and the planned ZMP (the balance report's
//! `planned_zmp_stable`, `planned_min_zmp_margin_mm`, ZMP errors) use masses,
//! and they are the plan's. The simulated mass (`mass_kg`) is the physical
//! robot's, from the run.

use crate::monitors::judge;
use crate::simulate::SimRun;
use crate::step::step_rapier;
use crate::{SimConfig, SimError, servo::stream::ServoStream};
use biped_gait::Plan;
use biped_model::Robot;

/// Executes `plan` (made for `planned`) with the physics robot built from
/// `physical`, judged with `cfg`'s criteria against `planned`'s predictions.
/// With `physical == planned` it is [`crate::simulate::simulate_with_stream`].
pub fn simulate_physical(
    planned: &Robot,
    physical: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
) -> Result<SimRun, SimError> {
    let trace = step_rapier(physical, plan, cfg, stream)?;
    judge(planned, plan, &trace, &cfg.criteria())
}
