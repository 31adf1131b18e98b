//! A plan stepped in one engine: the one loop of [`crate::engine::run`] with
//! rapier ([`step_rapier`]) or MuJoCo (`step_mujoco`, feature `mujoco`),
//! measured after every step into a [`Trace`], with no verdict but the stop at
//! a fall (the protocol's stop criterion) and the blow-up check.

use biped_gait::Plan;
use biped_model::Robot;

use crate::SimError;
use crate::config::SimConfig;
use crate::engine::rapier::RapierEngine;
use crate::servo::stream::ServoStream;
use crate::trace::Trace;

/// Steps `plan` in rapier with the physics robot built from `robot` (the
/// physical robot: masses may differ from the planned one) and the servos
/// commanded by `stream` (DX-117; `None` = the plan's own stream).
///
/// Stops after the hold, at a blow-up (in [`crate::trace::TraceMeta::failure`]),
/// or at the protocol's fall stop ([`crate::Protocol::stop_tilt_rad`],
/// [`crate::Protocol::stop_link_touch_n`]; the monitors decide what it was).
pub fn step_rapier(
    robot: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
) -> Result<Trace, SimError> {
    let (trace, _) = crate::engine::run(robot, plan, cfg, stream, |start| RapierEngine::new(robot, cfg, start))?;
    Ok(trace)
}

/// [`step_rapier`] in MuJoCo ([`crate::engine::mujoco`]) with its settings
/// `mj` (the documented defaults: `MujocoSettings::default()`); also returns
/// what MuJoCo measured of itself (timing, backlash play).
#[cfg(feature = "mujoco")]
pub fn step_mujoco(
    robot: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
    mj: &crate::engine::mujoco::MujocoSettings,
) -> Result<(Trace, crate::engine::mujoco::MujocoStats), SimError> {
    let (trace, engine) = crate::engine::run(robot, plan, cfg, stream, |start| {
        crate::engine::mujoco::MujocoEngine::new(robot, cfg, start, mj)
    })?;
    Ok((trace, engine.stats()))
}

/// [`step_rapier`] in Drake ([`crate::engine::drake`]): the ideal servo and
/// the stated sole contact law only (else the engine's refusal says why);
/// also returns the wall time of Drake's own steps (s).
pub fn step_drake(
    robot: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    settings: &crate::engine::drake::DrakeSettings,
) -> Result<(Trace, f64), SimError> {
    let (trace, engine) = crate::engine::run(robot, plan, cfg, None, |start| {
        crate::engine::drake::DrakeEngine::new(robot, cfg, start, settings)
    })?;
    Ok((trace, engine.drake_wall_s))
}
