//! One stepping loop for every physics engine.
//!
//! A run is the same in every engine: the same start pose, the same protocol
//! (settle, walk, hold on one step grid), the same command stream and servo
//! law (`sim/src/actuation.rs`: the engine is only told each joint's [`Drive`]
//! for the next step), the same pushes, the same fall stop and the same
//! measurements into the same [`Trace`], which the same monitors judge. What
//! differs is only what an engine must do itself ([`Engine`]): build the
//! robot, realise a [`Drive`] on a hinge, step, check its state for a blow-up,
//! and answer the geometry queries of a measurement (poses, contacts, joint
//! angles).
//!
//! | engine | module | feature |
//! |---|---|---|
//! | rapier3d 0.36 (the default) | [`rapier`] | always |
//! | MuJoCo 3.17 (through `mujoco-rs`) | `mujoco` | `mujoco` |
//! | Drake 1.51 (pydrake, a child process) | [`drake`] | always (needs `.ci/install-drake.sh`) |
//!
//! [`run`] is the loop; [`crate::step::step_rapier`] and `step_mujoco` run it
//! with one engine each.

pub mod drake;
pub mod mjcf;
#[cfg(feature = "mujoco")]
pub mod mujoco;
pub mod rapier;

use std::time::Instant;

use biped_gait::Plan;
use biped_model::{LegJoints, Robot, Side};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use std::sync::Arc;

use crate::actuation::{Actuators, joint_dynamics};
pub use crate::actuation::{Drive, JointState};
use crate::config::SimConfig;
use crate::contact::ContactPoint;
use crate::control::{self, ControlInput, ControlSample, PlannedCommand, RobotInfo};
use crate::robot::{Base, lowest_sole_corner_in_ukks};
use crate::sensors::Sensors;
use crate::servo::ServoModel;
use crate::servo::stream::ServoStream;
use crate::servo::stream::{ServoCommand, motor_sign};
use crate::sole_contact::SoleContactState;
use crate::trace::{Trace, TraceMeta, TraceStep, plan_fingerprint, setup_fingerprint};
use crate::trajectory::JointTrajectory;
use crate::{JointDynamics, PdMotor, SimError};

/// What an engine does for the loop; everything else is [`run`]'s.
pub trait Engine {
    /// The engine's name in the trace (`rapier`, `mujoco`).
    fn name(&self) -> &'static str;

    /// The twelve joints' state now.
    fn joints(&self) -> Result<JointState, SimError>;

    /// Sets every joint's drive for the next step (left leg then right,
    /// thesis order), each realising [`Drive`]'s law on the motor side's hinge.
    fn set_drives(&mut self, drives: &[Drive; 12]) -> Result<(), SimError>;

    /// The external force on the torso's centre of mass for the next step (N,
    /// world frame), replacing the last one.
    fn set_torso_force(&mut self, force_in_world: &Vector3<f64>) -> Result<(), SimError>;

    /// Whether the engine realises the stated sole contact law itself (Drake's
    /// point contact is the law's Hunt-Crossley): then the loop neither
    /// computes nor applies the law's forces, and the engine measures its own.
    fn native_sole_law(&self) -> bool {
        false
    }

    /// The foot frames (world; left, right) now: the geometry query of the
    /// stated sole contact law ([`crate::sole_contact`]).
    fn foot_poses(&self) -> Result<[Isometry3<f64>; 2], SimError>;

    /// The stated law's forces on the feet for the next step, each at its
    /// point (world), replacing the last ones. Only called when the law is
    /// on; the engine then built the soles without its native ground contact.
    fn set_foot_forces(&mut self, contacts: &[Vec<ContactPoint>; 2]) -> Result<(), SimError>;

    /// One physics step of the run's `dt`, then the blow-up check: `Err` is a
    /// numerical failure (non-finite or absurd state), which ends the run.
    fn step(&mut self) -> Result<(), SimError>;

    /// The measurement after a step: poses, the whole-robot centre of mass,
    /// contacts and their forces (the soles': `soles` when the stated law
    /// applied them, else the engine's own), a non-sole link touching the
    /// ground; joint angles from `joints`; the servo columns are left for the loop.
    fn measure(&mut self, joints: &JointState, soles: Option<[Vec<ContactPoint>; 2]>) -> Result<TraceStep, SimError>;

    /// The simulated robot's total mass (kg).
    fn total_mass_kg(&self) -> f64;

    /// What the trace records as the solver iterations per step.
    fn solver_iterations(&self) -> usize;

    /// Whether its stored runs carry the setup's fingerprint
    /// ([`setup_fingerprint`]), so `biped simulate --rejudge` accepts them;
    /// `false` = judged once, never re-judged from a file.
    fn rejudgeable(&self) -> bool;
}

/// Where a run starts, as [`run`] computes it for the engine to build.
#[derive(Clone, Debug, PartialEq)]
pub struct Start {
    /// Free-floating or fixed torso.
    pub base: Base,
    /// The torso frame (UKKS) in the world: lowest sole corner just above the
    /// ground ([`crate::Protocol::start_clearance_m`]) or lifted for a fixed base.
    pub world_from_torso: Isometry3<f64>,
    /// Joint angles at the start (left, right; rad): the plan's first pose
    /// plus [`crate::PhysicalSetup::start_pose_error_rad`].
    pub q: [LegJoints; 2],
    /// Every joint's ideal PD servo (gains, torque limit; [`SimConfig::motor`]).
    pub motors: [[PdMotor; 6]; 2],
    /// Motor-side dynamics per joint (armature, damping, Coulomb friction, backlash).
    pub dynamics: [[JointDynamics; 6]; 2],
}

/// The start of a run of `plan` by `robot` with `cfg`.
pub fn start(robot: &Robot, plan: &Plan, cfg: &SimConfig) -> Result<Start, SimError> {
    let trajectory = JointTrajectory::from_plan(plan)?;
    let (q0, _) = trajectory.at(trajectory.start_s());
    let e = &cfg.physical.start_pose_error_rad;
    let q = [LegJoints::from_fn(|k, _| q0[k] + e[k]), LegJoints::from_fn(|k, _| q0[6 + k] + e[6 + k])];
    let height = -lowest_sole_corner_in_ukks(robot, &q)
        + match cfg.physical.base {
            Base::Floating => cfg.protocol.start_clearance_m,
            Base::FixedInAir { lift_m } => lift_m,
        };
    let motors = Side::BOTH.map(|side| {
        let leg = robot.leg(side);
        std::array::from_fn(|k| cfg.motor(leg.joints[k].effort))
    });
    Ok(Start {
        base: cfg.physical.base,
        world_from_torso: Isometry3::from_parts(Translation3::new(0.0, 0.0, height), UnitQuaternion::identity()),
        q,
        motors,
        dynamics: joint_dynamics(&cfg.physical.servo),
    })
}

/// The command stream the DX-117s get: `stream`, else the plan's own; `None`
/// for the ideal servo.
pub fn command_stream(
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
) -> Result<Option<ServoStream>, SimError> {
    Ok(match (&cfg.physical.servo, stream) {
        (ServoModel::Ideal(_), _) => None,
        (ServoModel::Dx117 { .. }, Some(s)) => Some(s.clone()),
        (ServoModel::Dx117 { command_period_s, .. }, None) => {
            Some(ServoStream::from_plan(plan, *command_period_s, &cfg.physical.servo.units())?)
        }
    })
}

/// Steps `plan` with the engine `build` makes from the run's [`Start`]; the
/// servos commanded by `stream` (DX-117; `None` = the plan's own).
///
/// Stops after the hold, at a blow-up (in [`TraceMeta::failure`]), or when the
/// torso tilts beyond [`Protocol::stop_tilt_rad`](crate::Protocol::stop_tilt_rad)
/// or a non-sole link's ground force exceeds
/// [`Protocol::stop_link_touch_n`](crate::Protocol::stop_link_touch_n) (the
/// fall stop; the monitors decide what it was). Returns the engine too, for what it measured of itself.
pub fn run<E: Engine>(
    robot: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
    build: impl FnOnce(&Start) -> Result<E, SimError>,
) -> Result<(Trace, E), SimError> {
    cfg.validate()?;
    let trajectory = JointTrajectory::from_plan(plan)?;
    let dt = cfg.solver.dt_s;
    let t0 = trajectory.start_s();
    let t_end = trajectory.end_s();
    let fixed = matches!(cfg.physical.base, Base::FixedInAir { .. });
    let start = start(robot, plan, cfg)?;
    let world = cfg.world_config();
    let mut engine = build(&start)?;
    let mut law = match (cfg.physical.contact.law(), world.ground) {
        (Some(law), Some(ground)) if !engine.native_sole_law() => {
            law.check_dt(robot, dt)?;
            Some(SoleContactState::new(*law, robot, ground, cfg.physical.sole_friction))
        }
        _ => None,
    };
    let stream = command_stream(plan, cfg, stream)?;
    let setup = if engine.rejudgeable() { setup_fingerprint(robot, cfg, stream.as_ref()) } else { String::new() };
    let mut actuators = Actuators::new(&cfg.physical.servo, start.motors, trajectory.clone(), stream)?;
    let joint_names: Vec<String> =
        Side::BOTH.iter().flat_map(|&s| robot.leg(s).joints.iter().map(|j| j.name.clone())).collect();

    // The step grid: n = 0 is the start of the settle; walk time t(n) = t_begin + n dt.
    let settle_steps = (cfg.protocol.settle_s / dt).round() as u64;
    let walk_steps = ((t_end - t0) / dt).round() as u64;
    let hold_steps = (cfg.protocol.hold_s / dt).round() as u64;
    let total_steps = settle_steps + walk_steps + hold_steps;
    let t_begin = t0 - settle_steps as f64 * dt;
    let time_of = |n: u64| t_begin + n as f64 * dt;

    let fill = |step: &mut TraceStep, actuators: &Actuators| {
        let r = actuators.readout();
        step.q_target_rad = actuators.targets().0;
        step.q_goal_rad = r.goal_rad;
        step.q_set_point_rad = r.set_point_rad;
        step.torque_nm = r.torque_nm;
        step.saturated = r.saturated;
        step.headroom_nm = r.headroom_nm;
        step.speed_limited = r.speed_limited;
    };
    let mut steps = Vec::with_capacity(total_steps as usize + 1);
    let mut joints = engine.joints()?;
    let mut first = engine.measure(&joints, law.as_ref().map(|_| [Vec::new(), Vec::new()]))?;
    fill(&mut first, &actuators);
    // Sensors and the controller, at the DX-117's command periods.
    let mut sensors = match cfg.physical.servo {
        ServoModel::Dx117 { .. } => {
            let mut s = Sensors::new(
                cfg.physical.sensors.clone(),
                world.gravity_m_per_s2,
                dt,
                actuators.stall_torques_nm(),
                cfg.physical.servo.units(),
            )?;
            s.record(time_of(0), &first, &first.torque_nm);
            Some(s)
        }
        ServoModel::Ideal(_) => None,
    };
    let mut controller = control::build(&cfg.controller, &cfg.physical.servo)?;
    let units = cfg.physical.servo.units();
    let mut controller_error = None;
    if sensors.is_some()
        && let Err(e) = controller.start(&robot_info(robot, plan, cfg))
    {
        controller_error = Some((t0, e.to_string()));
    }
    let mut last_control: Option<Arc<ControlSample>> = None;
    steps.push(first);
    let mut failure = None;
    let clock = Instant::now();
    let mut n = 0u64;
    while n < total_steps && controller_error.is_none() {
        let t = time_of(n);
        let t_next = time_of(n + 1);
        // The controller's answers for the commands sent by now.
        if let Some(sensors) = sensors.as_ref() {
            while let Some((index, planned)) = actuators.next_to_ask(t, dt) {
                let input = ControlInput {
                    period: index as u64,
                    t_s: planned.t_s,
                    sensors: sensors.read(planned.t_s),
                    plan: planned_command(robot, plan, planned),
                };
                match controller.command(&input) {
                    Ok(out) => {
                        let correction_rad = std::array::from_fn(|i| {
                            let (u, sign) = (&units[i], motor_sign(i));
                            u.joint_rad(sign, f64::from(out.goal_position[i]))
                                - u.joint_rad(sign, f64::from(input.plan.goal_position[i]))
                        });
                        last_control = Some(Arc::new(ControlSample {
                            t_s: input.t_s,
                            sensors: input.sensors,
                            estimate: out.estimate,
                            correction_rad,
                        }));
                        actuators.answer(index, out.goal_position, out.moving_speed);
                        if let Some(tables) = out.control_table {
                            actuators.set_control_tables(&tables);
                        }
                        if let Some(gains) = out.p_gain {
                            actuators.set_p_gains(&gains);
                        }
                    }
                    Err(e) => {
                        controller_error = Some((input.t_s, e.to_string()));
                        break;
                    }
                }
            }
            if controller_error.is_some() {
                break;
            }
        }
        // Servo drives for this step, disturbances during it.
        let drives = actuators.before_step(&joints, t, dt);
        engine.set_drives(&drives)?;
        if !fixed {
            let force: Vector3<f64> = cfg.protocol.disturbances.iter().map(|d| d.force_during(t, dt)).sum();
            engine.set_torso_force(&force)?;
        }
        let soles = match law.as_mut() {
            Some(law) => {
                let soles = law.forces(&engine.foot_poses()?, dt);
                engine.set_foot_forces(&soles)?;
                Some(soles)
            }
            None => None,
        };
        let stepped = engine.step();
        n += 1;
        if let Err(err) = stepped {
            failure = Some((t_next, err.to_string()));
            break;
        }
        joints = engine.joints()?;
        let mut step = engine.measure(&joints, soles)?;
        actuators.after_step(&joints);
        fill(&mut step, &actuators);
        if let Some(sensors) = sensors.as_mut() {
            sensors.record(t_next, &step, &step.torque_nm);
            step.control = last_control.clone();
        }
        let tilt = (step.torso.rotation * Vector3::z()).angle(&Vector3::z());
        let p = &cfg.protocol;
        let touched = step.touching.as_ref().is_some_and(|t| t.normal_force_n > p.stop_link_touch_n);
        let stop = !fixed && (tilt > p.stop_tilt_rad || touched);
        steps.push(step);
        if stop {
            break;
        }
    }
    let wall_time_s = clock.elapsed().as_secs_f64();
    controller.finish();
    let trace = Trace {
        meta: TraceMeta {
            engine: engine.name().into(),
            dt_s: dt,
            t_begin_s: t_begin,
            settle_steps,
            walk_steps,
            hold_steps,
            fixed_torso: fixed,
            mass_kg: engine.total_mass_kg(),
            trace_format: crate::trace::TRACE_FORMAT,
            stop_tilt_rad: cfg.protocol.stop_tilt_rad,
            stop_link_touch_n: cfg.protocol.stop_link_touch_n,
            failure,
            servo_torque_limit_nm: actuators.torque_limits_nm().to_vec(),
            joint_names,
            servo: cfg.physical.servo.clone(),
            solver_iterations: engine.solver_iterations(),
            wall_time_s,
            plan_fingerprint: plan_fingerprint(plan),
            setup_fingerprint: setup,
            controller: cfg.controller.name().into(),
            controller_error,
        },
        steps,
    };
    Ok((trace, engine))
}

/// What a controller is told of the robot before the first period.
pub fn robot_info(robot: &Robot, plan: &Plan, cfg: &SimConfig) -> RobotInfo {
    let mut axes = [[0.0; 3]; 12];
    let mut goal_limits = [[0u16; 2]; 12];
    let units = cfg.physical.servo.units();
    let mut joint_names = Vec::with_capacity(12);
    for (s, side) in Side::BOTH.into_iter().enumerate() {
        let leg = robot.leg(side);
        let frames = leg.frames(&LegJoints::zeros());
        for k in 0..6 {
            let i = 6 * s + k;
            let a = leg.ukks_from_bbks.rotation * frames.axis_in_bbks(leg, k);
            axes[i] = [a.x, a.y, a.z];
            let (lo, hi) = leg.limits()[k];
            let (u0, u1) = (units[i].position(motor_sign(i), lo), units[i].position(motor_sign(i), hi));
            let max = f64::from(units[i].position_max);
            goal_limits[i] = [u0.min(u1).ceil().clamp(0.0, max) as u16, u0.max(u1).floor().clamp(0.0, max) as u16];
            joint_names.push(leg.joints[k].name.clone());
        }
    }
    let sole_in_foot_m = Side::BOTH.map(|side| {
        let c = &robot.leg(side).sole_corners;
        let range = |f: fn(&nalgebra::Point2<f64>) -> f64| {
            [c.iter().map(f).fold(f64::INFINITY, f64::min), c.iter().map(f).fold(f64::NEG_INFINITY, f64::max)]
        };
        [range(|p| p.x), range(|p| p.y)]
    });
    let period_s = match &cfg.physical.servo {
        ServoModel::Dx117 { command_period_s: Some(p), .. } => *p,
        _ => plan.config.dt_s,
    };
    RobotInfo {
        joint_names,
        joint_axes_in_ukks: axes,
        motor_sign: std::array::from_fn(motor_sign),
        goal_limits,
        sole_in_foot_m,
        period_s,
        position_unit_rad: units.map(|u| u.position_unit_rad),
        position_middle: units.map(|u| u.position_middle),
        position_max: units.map(|u| u.position_max),
        speed_unit_rad_per_s: units.map(|u| u.speed_unit_rad_s),
        servo_models: match &cfg.physical.servo {
            ServoModel::Dx117 { servos, .. } => servos.iter().map(|s| s.kind.key().to_string()).collect(),
            ServoModel::Ideal(_) => vec!["ideal".to_string(); 12],
        },
        foot_sensor: cfg.physical.sensors.foot_kind,
        tilt_filter_s: cfg.physical.sensors.tilt_filter_s,
    }
}

/// The plan's command at a send time, with what the plan expects then: the
/// support and the planned centre of mass over each foot (the plan's sample at
/// or before the send time).
pub fn planned_command(robot: &Robot, plan: &Plan, c: &ServoCommand) -> PlannedCommand {
    let k = plan.samples.partition_point(|s| s.t_s <= c.t_s + 1e-9).saturating_sub(1);
    let sample = &plan.samples[k];
    let cog_in_foot_m = Side::BOTH.map(|side| {
        let leg = robot.leg(side);
        let ukks_from_foot = leg.ukks_from_bbks * leg.bbks_from_foot(&sample.legs[side.index()].q);
        let p = ukks_from_foot.inverse_transform_point(&sample.com_in_ukks);
        [p.x, p.y]
    });
    PlannedCommand {
        goal_position: c.goal_units,
        moving_speed: c.moving_speed,
        support: match sample.support {
            biped_gait::Support::Both => "both",
            biped_gait::Support::Left => "left",
            biped_gait::Support::Right => "right",
        }
        .into(),
        cog_in_foot_m,
    }
}
