//! The rapier stepping: a plan executed by the physics robot, measured after
//! every step into a [`Trace`], with no verdict but the stop at a fall (the
//! protocol's stop criterion) and the blow-up check.

use std::time::Instant;

use biped_gait::Plan;
use biped_model::{Robot, Side};
use nalgebra::{Isometry3, Point3, Translation3, Vector3};

use crate::actuation::Actuators;
use crate::config::SimConfig;
use crate::robot::{Base, BuildOptions, SimRobot, build_robot, lowest_sole_corner_in_ukks};
use crate::servo::ServoModel;
use crate::servo::stream::ServoStream;
use crate::trace::{FootMeasure, Trace, TraceMeta, TraceStep, plan_fingerprint, setup_fingerprint};
use crate::trajectory::JointTrajectory;
use crate::{PhysicsWorld, SimError, center_of_pressure, total_force_in_world};

/// Measures the robot in a world after a step.
struct Meter<'a> {
    robot: &'a Robot,
    sim: &'a SimRobot,
}

impl Meter<'_> {
    /// The state after the step; the servo columns are filled by the caller.
    fn measure(&self, world: &PhysicsWorld) -> Result<TraceStep, SimError> {
        let up = Vector3::z();
        let mut feet = Vec::with_capacity(2);
        let mut all_points = Vec::new();
        for side in Side::BOTH {
            let leg = self.robot.leg(side);
            let body = self.sim.foot(side);
            let world_from_foot = world.body_pose(body)? * leg.ankle_from_foot;
            let contacts = world.ground_contacts(body)?;
            let total = total_force_in_world(&contacts);
            feet.push(FootMeasure {
                world_from_foot,
                normal_force_n: contacts.iter().map(|c| c.normal_force_n).sum(),
                tangential_force_n: (total - up * total.dot(&up)).norm(),
                cop_in_world: center_of_pressure(&contacts),
                contact_points_in_world: contacts.iter().map(|c| c.point_in_world).collect(),
            });
            all_points.extend(contacts);
        }
        let mut weighted = Vector3::zeros();
        for &(body, mass) in &self.sim.bodies {
            weighted += world.body_com_in_world(body)?.coords * mass;
        }
        let mut q = [0.0; 12];
        let mut qd = [0.0; 12];
        for s in 0..2 {
            for k in 0..6 {
                q[6 * s + k] = self.sim.joint_angle_rad(world, Side::BOTH[s], k)?;
                qd[6 * s + k] = self.sim.joint_velocity_rad_per_s(world, Side::BOTH[s], k)?;
            }
        }
        let touching = world.ground().and_then(|ground| {
            self.sim.fall_colliders.iter().find_map(|(name, c)| {
                ground
                    .colliders
                    .iter()
                    .any(|&g| world.contacts_between(*c, g).iter().any(|p| p.normal_force_n > 0.0))
                    .then(|| name.clone())
            })
        });
        Ok(TraceStep {
            torso: self.sim.world_from_ukks(world)?,
            com_in_world: Point3::from(weighted / self.sim.total_mass_kg),
            cop_in_world: center_of_pressure(&all_points),
            feet: feet.try_into().expect("two feet were measured"),
            q_rad: q,
            qd_rad_per_s: qd,
            q_target_rad: [0.0; 12],
            q_goal_rad: [0.0; 12],
            q_set_point_rad: [0.0; 12],
            torque_nm: [0.0; 12],
            saturated: [false; 12],
            touching,
        })
    }
}

/// Steps `plan` in rapier with the physics robot built from `robot` (the
/// physical robot: masses may differ from the planned one) and the servos
/// commanded by `stream` (DX-117; `None` = the plan's own stream).
///
/// Stops after the hold, at a blow-up (in [`TraceMeta::failure`]), or when the
/// torso tilts beyond [`Criteria::fall_tilt_rad`](crate::Criteria::fall_tilt_rad) or a non-sole link touches
/// the ground (the fall stop; the monitors decide what it was).
pub fn step_rapier(
    robot: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
) -> Result<Trace, SimError> {
    cfg.validate()?;
    let trajectory = JointTrajectory::from_plan(plan)?;
    let dt = cfg.solver.dt_s;
    let t0 = trajectory.start_s();
    let t_end = trajectory.end_s();
    let fixed = matches!(cfg.base, Base::FixedInAir { .. });

    // Start: the first configuration (plus the start-pose error), soles flat,
    // lowest corner just above the ground.
    let (q0, _) = trajectory.at(t0);
    let e = &cfg.start_pose_error_rad;
    let q_start = [
        biped_model::LegJoints::from_fn(|k, _| q0[k] + e[k]),
        biped_model::LegJoints::from_fn(|k, _| q0[6 + k] + e[6 + k]),
    ];
    let height = -lowest_sole_corner_in_ukks(robot, &q_start)
        + match cfg.base {
            Base::Floating => cfg.protocol.start_clearance_m,
            Base::FixedInAir { lift_m } => lift_m,
        };
    let world_from_torso =
        Isometry3::from_parts(Translation3::new(0.0, 0.0, height), nalgebra::UnitQuaternion::identity());
    let mut world = PhysicsWorld::new(cfg.world_config())?;
    let motors = [Side::Left, Side::Right].map(|side| {
        let leg = robot.leg(side);
        std::array::from_fn(|k| cfg.motor(leg.joints[k].effort))
    });
    let sim = build_robot(
        &mut world,
        robot,
        &BuildOptions {
            base: cfg.base,
            world_from_torso,
            q: q_start,
            motors,
            torso_mass_scale: cfg.torso_mass_scale,
            sole_friction: cfg.sole_friction,
            joint_limits: cfg.joint_limits,
            dynamics: crate::actuation::joint_dynamics(&cfg.servo),
        },
    )?;
    let stream = match (&cfg.servo, stream) {
        (ServoModel::Ideal(_), _) => None,
        (ServoModel::Dx117 { .. }, Some(s)) => Some(s.clone()),
        (ServoModel::Dx117 { command_period_s, .. }, None) => Some(ServoStream::from_plan(plan, *command_period_s)?),
    };
    let setup = setup_fingerprint(robot, cfg, stream.as_ref());
    let mut actuators = Actuators::new(&cfg.servo, motors, trajectory.clone(), stream)?;
    let meter = Meter { robot, sim: &sim };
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
    };
    let mut steps = Vec::with_capacity(total_steps as usize + 1);
    let mut first = meter.measure(&world)?;
    fill(&mut first, &actuators);
    steps.push(first);
    let mut failure = None;
    let clock = Instant::now();
    let mut n = 0u64;
    while n < total_steps {
        let t = time_of(n);
        let t_next = time_of(n + 1);
        // Servo targets for the end of this step, disturbances during it.
        actuators.before_step(&mut world, &sim, t, dt)?;
        if !fixed {
            let force: Vector3<f64> = cfg.protocol.disturbances.iter().map(|d| d.force_during(t, dt)).sum();
            world.set_body_force(sim.torso, &force)?;
        }
        let stepped = world.step();
        n += 1;
        if let Err(err) = stepped {
            failure = Some((t_next, err.to_string()));
            break;
        }
        let mut step = meter.measure(&world)?;
        let in_walk = t_next > t0 + 0.5 * dt;
        actuators.after_step(&world, &sim, &step.q_rad, &step.qd_rad_per_s, in_walk)?;
        fill(&mut step, &actuators);
        let tilt = (step.torso.rotation * Vector3::z()).angle(&Vector3::z());
        let stop = !fixed && (tilt > cfg.criteria.fall_tilt_rad || step.touching.is_some());
        steps.push(step);
        if stop {
            break;
        }
    }
    let wall_time_s = clock.elapsed().as_secs_f64();
    Ok(Trace {
        meta: TraceMeta {
            engine: "rapier".into(),
            dt_s: dt,
            t_begin_s: t_begin,
            settle_steps,
            walk_steps,
            hold_steps,
            fixed_torso: fixed,
            mass_kg: sim.total_mass_kg,
            stop_tilt_rad: cfg.criteria.fall_tilt_rad,
            failure,
            servo_joints: actuators.report(&joint_names),
            joint_names,
            servo: cfg.servo.clone(),
            solver_iterations: cfg.solver.solver_iterations,
            wall_time_s,
            plan_fingerprint: plan_fingerprint(plan),
            setup_fingerprint: setup,
        },
        steps,
    })
}
