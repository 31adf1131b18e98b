//! [`simulate_physical`]: a plan made for the nominal robot, executed by a
//! physical robot with other mass properties ([`biped_model::perturb`]).
//!
//! [`crate::simulate::simulate_with_stream`] takes one robot for both the
//! physics and the predictions. The physics needs the physical robot; of the
//! predictions, the kinematic ones (the planned COG in the world, the start
//! height) only use geometry, which a perturbation leaves alone, but the plan's
//! mass (`plan_mass_kg`) and the planned ZMP (the balance report's
//! `planned_zmp_stable`, `planned_min_zmp_margin_mm`, ZMP errors) use masses:
//! they are recomputed here with the nominal robot, which the planner used.

use crate::balance::{BalanceConfig, analyse_run};
use crate::simulate::{SimRun, simulate_with_stream};
use crate::{SimConfig, SimError, servo::stream::ServoStream};
use biped_gait::Plan;
use biped_model::Robot;

/// Executes `plan` (made for `planned`) with the physics robot built from
/// `physical`; the report's predictions are `planned`'s. With `physical ==
/// planned` the result is [`simulate_with_stream`]'s.
pub fn simulate_physical(
    planned: &Robot,
    physical: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
) -> Result<SimRun, SimError> {
    let mut run = simulate_with_stream(physical, plan, cfg, stream)?;
    run.report.plan_mass_kg = planned.total_mass();
    let fall = run.report.fall_time_s.filter(|_| run.report.fell);
    run.report.balance = analyse_run(planned, plan, &run.samples, fall, &BalanceConfig::default()).0;
    Ok(run)
}
