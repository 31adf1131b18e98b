//! Running a scenario: the plan, the physics, and the outcome its `[expect]` is checked against.

use crate::scenario::expect::{Outcome, SimOutcome};
use crate::scenario::{PhysicsSpec, Scenario};
use anyhow::Result;
use biped_gait::Plan;
use biped_model::Robot;
use biped_sim::{GroundRegion, ServoStream, SimConfig, SimReport, SimRun};

/// Loads the scenario's robot: a built-in one by name, a robot.toml or URDF
/// file, or the thesis robot.
pub fn robot_for(scenario: &Scenario) -> Result<Robot> {
    match &scenario.robot {
        Some(r) => Ok(Robot::from_name_or_path(r)?),
        None => Ok(Robot::thesis()),
    }
}

/// The sim crate's configuration for a scenario's physics (defaults where unset).
pub fn sim_config(p: &PhysicsSpec) -> SimConfig {
    let mut c = SimConfig::default();
    if let Some(mu) = p.friction {
        c.physical.friction = mu;
    }
    c.physical.sole_friction = p.foot_friction;
    c.physical.contact = p.contact;
    c.physical.sensors = p.sensors.clone();
    c.controller = p.controller.clone();
    if let Some(dt) = p.dt_s {
        c.solver.dt_s = dt;
    }
    if let Some(n) = p.solver_iterations {
        c.solver.solver_iterations = n;
    }
    if let Some(s) = p.settle_s {
        c.protocol.settle_s = s;
    }
    if let Some(s) = p.hold_s {
        c.protocol.hold_s = s;
    }
    c.physical.servo = p.servo.model.clone();
    if let biped_sim::ServoModel::Ideal(gains) = &mut c.physical.servo {
        if let Some(kp) = p.kp_nm_per_rad {
            gains.kp_nm_per_rad = kp;
        }
        if let Some(kd) = p.kd_nm_s_per_rad {
            gains.kd_nm_s_per_rad = kd;
        }
    }
    if let Some(t) = p.fall_tilt_rad {
        c = c.with_fall_tilt(t);
    }
    if let Some(n) = p.link_touch_n {
        c = c.with_link_touch(n);
    }
    c.physical.torso_mass_scale = p.torso_mass_scale;
    c.physical.ground_regions = p
        .friction_regions
        .iter()
        .map(|&(x_min_m, x_max_m, friction)| GroundRegion { x_min_m, x_max_m, friction })
        .collect();
    c.protocol.disturbances = p.disturbances.clone();
    c
}

/// The `[expect]` outcome of a plan and its run.
pub fn outcome(plan: &Plan, report: Option<&SimReport>) -> Outcome {
    Outcome {
        statically_stable: plan.statically_stable(),
        ik_ok: plan.ik_ok(),
        limits_ok: plan.limits_ok(),
        min_margin_mm: plan.min_margin_m() * 1e3,
        sim: report.map(|r| SimOutcome {
            fell: r.fell,
            numerical_failure: r.numerical_failure,
            distance_mm: r.distance_mm,
            lateral_drift_mm: r.lateral_drift_mm,
            max_tilt_deg: r.max_tilt_deg,
            max_slip_mm: r.max_slip_mm.left.max(r.max_slip_mm.right),
            prediction_held: r.prediction_held,
        }),
    }
}

/// Plans and simulates a scenario.
pub fn run_scenario(scenario: &Scenario) -> Result<(Plan, SimRun)> {
    run_scenario_with(&robot_for(scenario)?, scenario)
}

/// Plans and simulates a scenario on an already loaded robot (its [`robot_for`]).
pub fn run_scenario_with(robot: &Robot, scenario: &Scenario) -> Result<(Plan, SimRun)> {
    run_scenario_replay(robot, scenario, None)
}

/// [`run_scenario_with`], the servos commanded by `replay` (a `--servo-stream`
/// file) instead of the plan's own stream.
pub fn run_scenario_replay(robot: &Robot, scenario: &Scenario, replay: Option<&ServoStream>) -> Result<(Plan, SimRun)> {
    let plan = biped_gait::plan(robot, &scenario.plan).map_err(|e| anyhow::anyhow!("{}: {e}", scenario.source))?;
    let run = simulate_physics(robot, &plan, &scenario.physics, replay)
        .map_err(|e| anyhow::anyhow!("{}: {e}", scenario.source))?;
    Ok((plan, run))
}

/// The DX-117 command stream of a run: `replay` (a `--servo-stream` file) or
/// the plan's own ([`ServoStream::from_plan`]), with the `[servo]`
/// `moving_speed` replacing the stream's speeds when set. `None` for the ideal servo.
pub fn servo_stream(
    plan: &Plan,
    physics: &PhysicsSpec,
    replay: Option<&ServoStream>,
) -> Result<Option<ServoStream>, biped_sim::SimError> {
    let biped_sim::ServoModel::Dx117 { command_period_s, .. } = &physics.servo.model else {
        return Ok(None);
    };
    let mut stream = match replay {
        Some(s) => s.clone(),
        None => ServoStream::from_plan(plan, *command_period_s, &physics.servo.model.units())?,
    };
    if let Some(v) = physics.servo.moving_speed {
        for c in &mut stream.commands {
            c.moving_speed = [v; 12];
        }
    }
    Ok(Some(stream))
}

/// Steps `plan` with a scenario's physics and servos (the perturbed robot
/// when the scenario has a `[perturbation]`): the stored run, not yet judged,
/// and the configuration it was stepped with (whose [`SimConfig::criteria`]
/// judge it as [`simulate_physics`] does).
pub fn step_physics(
    robot: &Robot,
    plan: &Plan,
    physics: &PhysicsSpec,
    replay: Option<&ServoStream>,
) -> Result<(biped_sim::Trace, SimConfig)> {
    let (physical, cfg, stream) = physics_setup(robot, plan, physics, replay)?;
    let trace = biped_sim::step::step_rapier(physical.as_ref().unwrap_or(robot), plan, &cfg, stream.as_ref())?;
    Ok((trace, cfg))
}

/// What [`step_physics`] steps: the physical robot (`None` = the planned one),
/// the configuration and the servo command stream. The one place a scenario's
/// physics becomes a setup: rapier, MuJoCo and Drake runs, the fingerprint and
/// the re-judge all take it from here.
pub fn physics_setup(
    robot: &Robot,
    plan: &Plan,
    physics: &PhysicsSpec,
    replay: Option<&ServoStream>,
) -> Result<(Option<Robot>, SimConfig, Option<ServoStream>), biped_sim::SimError> {
    let stream = servo_stream(plan, physics, replay)?;
    let cfg = sim_config(physics);
    Ok(match &physics.perturbation {
        None => (None, cfg, stream),
        // The plan is the nominal robot's; the physics runs the perturbed one.
        Some(p) => {
            let (physical, cfg) = p.apply(robot, cfg).map_err(|e| biped_sim::SimError::InvalidRobot {
                link: e.to_string(),
                reason: "the [perturbation] cannot be applied to this robot",
            })?;
            (Some(physical), cfg, stream)
        }
    })
}

/// The fingerprint [`step_physics`] would record for this setup
/// ([`biped_sim::trace::setup_fingerprint`]): a stored run is re-judged only
/// against the scenario and flags it was stepped with.
pub fn setup_fingerprint(
    robot: &Robot,
    plan: &Plan,
    physics: &PhysicsSpec,
    replay: Option<&ServoStream>,
) -> Result<String> {
    let (physical, cfg, stream) = physics_setup(robot, plan, physics, replay)?;
    Ok(biped_sim::trace::setup_fingerprint(physical.as_ref().unwrap_or(robot), &cfg, stream.as_ref()))
}

/// Simulates `plan` with a scenario's physics and servos (commanded by
/// `replay`, or by the plan's own stream), in rapier.
pub fn simulate_physics(
    robot: &Robot,
    plan: &Plan,
    physics: &PhysicsSpec,
    replay: Option<&ServoStream>,
) -> Result<SimRun, biped_sim::SimError> {
    let (physical, cfg, stream) = physics_setup(robot, plan, physics, replay)?;
    biped_sim::simulate_physical(robot, physical.as_ref().unwrap_or(robot), plan, &cfg, stream.as_ref())
}
