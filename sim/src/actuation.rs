//! The twelve servos of a run, step by step: what each is commanded, the
//! [`Drive`] of its motor side for the next physics step, and what it gave
//! (the torque estimate, saturation, speed limit), from the [`JointState`] an
//! engine reports. The laws themselves are in [`crate::servo`]; this module
//! applies them to twelve joints, the same for every engine
//! ([`crate::engine`]): no engine has a servo law of its own.
//!
//! * [`ServoModel::Ideal`]: targets from the plan re-interpolated every
//!   physics step ([`JointTrajectory`]), PD on the tracking error with the
//!   plan's velocity fed forward ([`PdMotor`]).
//! * [`ServoModel::Dx117`]: a [`ServoStream`] of goal positions and moving
//!   speeds, each command acting `latency_s` after its send time; per step
//!   the set point advances ([`Dx117State::advance`]) and the drive is aimed
//!   from the sensed (quantised) link position ([`Dx117::drive_motor`]) on the
//!   motor side's hinge. Armature, back-EMF and gear friction were set on the
//!   hinge when the robot was built ([`crate::JointDynamics`]).

use rapier3d::dynamics::MultibodyJointHandle;

use crate::servo::stream::{ServoCommand, ServoStream, joint_from_units, motor_sign};
use crate::servo::{Dx117, Dx117State, POSITION_MIDDLE_UNITS, POSITION_UNIT_RAD, ServoModel};
use crate::trajectory::{JointTrajectory, Joints12};
use crate::{JointDynamics, PdMotor, PhysicsWorld, SimError};

/// The twelve joints' state as an engine reports it (left leg then right,
/// thesis order): the link's angle (motor side plus free play) and the motor
/// side's hinge alone, which is where a drive acts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointState {
    /// Link angle (rad): motor side plus play.
    pub q_link_rad: Joints12,
    /// Link angular velocity (rad/s).
    pub qd_link_rad_per_s: Joints12,
    /// The motor side's hinge angle (rad); the link's without backlash.
    pub q_motor_rad: Joints12,
    /// The motor side's hinge velocity (rad/s).
    pub qd_motor_rad_per_s: Joints12,
}

/// A servo's drive for the next physics step, on the motor side's hinge: the
/// clamped PD law solved implicitly over the step (rapier's ForceBased motor,
/// [`PdMotor`]'s docs),
///
/// ```text
/// tau = clamp(kp (target - q_next) + kd (velocity - qd_next), -max, max)
/// ```
///
/// Every engine realises this one law ([`crate::engine::Engine::set_drives`]).
/// `kp = kd = max = 0` is no drive ([`Drive::OFF`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Drive {
    /// Target angle of the motor side's hinge (rad).
    pub target_rad: f64,
    /// Target velocity (rad/s), fed forward.
    pub velocity_rad_per_s: f64,
    /// Stiffness (N m/rad).
    pub kp_nm_per_rad: f64,
    /// Damping (N m s/rad).
    pub kd_nm_s_per_rad: f64,
    /// Torque limit (N m), symmetric.
    pub max_torque_nm: f64,
}

impl Drive {
    /// No torque.
    pub const OFF: Drive = Drive {
        target_rad: 0.0,
        velocity_rad_per_s: 0.0,
        kp_nm_per_rad: 0.0,
        kd_nm_s_per_rad: 0.0,
        max_torque_nm: 0.0,
    };

    /// The ideal servo's PD law towards a target angle and velocity.
    pub fn pd(motor: &PdMotor, target_rad: f64, velocity_rad_per_s: f64) -> Self {
        Drive {
            target_rad,
            velocity_rad_per_s,
            kp_nm_per_rad: motor.kp_nm_per_rad,
            kd_nm_s_per_rad: motor.kd_nm_s_per_rad,
            max_torque_nm: motor.max_torque_nm,
        }
    }

    /// The drive's torque at a state before the implicit solve (N m), unclamped:
    /// `kp (target - q) + kd (velocity - qd)`.
    pub fn raw_torque_nm(&self, q_rad: f64, qd_rad_per_s: f64) -> f64 {
        self.kp_nm_per_rad * (self.target_rad - q_rad) + self.kd_nm_s_per_rad * (self.velocity_rad_per_s - qd_rad_per_s)
    }

    /// The law evaluated at a state (N m): [`Self::raw_torque_nm`] clamped to
    /// `+-max_torque_nm`, 0 when `max_torque_nm <= 0`. What Drake applies
    /// throughout a step (`tools/drake/engine.py`'s `drive_torque`, the same
    /// formula, checked against this one by `tests/drake.rs`).
    pub fn torque_nm(&self, q_rad: f64, qd_rad_per_s: f64) -> f64 {
        if self.max_torque_nm <= 0.0 {
            return 0.0;
        }
        self.raw_torque_nm(q_rad, qd_rad_per_s).clamp(-self.max_torque_nm, self.max_torque_nm)
    }
}

/// A DX-117 as the simulation drives it, whatever the engine: the sign
/// between joint angle and servo position (`units = 512 + sign q / 0.293
/// deg`; 5.1.4's sigma for the robot). The law is [`Dx117::drive_motor`],
/// aimed from the sensed (quantised) link position onto the motor side's hinge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoAxis {
    /// +1 or -1.
    pub sign: f64,
}

impl ServoAxis {
    /// Joint `i`'s axis (left leg then right, thesis order).
    pub fn of_joint(i: usize) -> Self {
        Self { sign: motor_sign(i) }
    }

    /// Servo position (units, unquantised) of a joint angle.
    pub fn units(&self, q_rad: f64) -> f64 {
        POSITION_MIDDLE_UNITS + self.sign * q_rad / POSITION_UNIT_RAD
    }

    /// Joint angle (rad) of a servo position.
    pub fn joint_rad(&self, units: f64) -> f64 {
        self.sign * (units - POSITION_MIDDLE_UNITS) * POSITION_UNIT_RAD
    }

    /// The drive for the next step from the link's and the motor side's angle
    /// and the set point ([`Dx117::drive_motor`]), on the motor side's hinge.
    pub fn drive(&self, servo: &Dx117, set_point_units: f64, q_link_rad: f64, q_motor_rad: f64) -> Drive {
        match servo.drive_motor(set_point_units, self.units(q_link_rad)) {
            None => Drive::OFF,
            Some(d) => {
                // The drive's target as a link angle, moved onto the motor side's hinge.
                let target_link = self.joint_rad(d.target_units);
                Drive {
                    target_rad: q_motor_rad + (target_link - q_link_rad),
                    velocity_rad_per_s: 0.0,
                    kp_nm_per_rad: d.kp_nm_per_rad,
                    kd_nm_s_per_rad: 0.0,
                    max_torque_nm: d.max_torque_nm,
                }
            }
        }
    }

    /// The servo's state: `(torque on the joint (N m), drive, motor-side
    /// speed in servo coordinates (rad/s))`, the torque being the motor's
    /// `tau_s drive - b omega` before gear friction.
    pub fn output(
        &self,
        servo: &Dx117,
        set_point_units: f64,
        q_link_rad: f64,
        qd_motor_rad_per_s: f64,
    ) -> (f64, f64, f64) {
        let sensed = servo.sensed_units(self.units(q_link_rad));
        let drive = servo.drive(set_point_units - sensed);
        let omega_m = self.sign * qd_motor_rad_per_s;
        (self.sign * servo.motor_torque_nm(drive, omega_m), drive, omega_m)
    }
}

/// A DX-117 on a rapier hinge (the servo bench's): the motor side's hinge
/// (which carries the drive, armature, back-EMF and gear friction), the free
/// play to the link if any, and its [`ServoAxis`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoHinge {
    /// The motor side's hinge.
    pub motor: MultibodyJointHandle,
    /// The free-play hinge between motor side and link, if the servo has backlash.
    pub play: Option<MultibodyJointHandle>,
    /// +1 or -1.
    pub sign: f64,
}

impl ServoHinge {
    /// The link's angle (rad): motor side plus play.
    pub fn link_angle_rad(&self, world: &PhysicsWorld) -> Result<f64, SimError> {
        let play = match self.play {
            Some(p) => world.joint_angle_rad(p)?,
            None => 0.0,
        };
        Ok(world.joint_angle_rad(self.motor)? + play)
    }

    /// Servo position (units, unquantised) of a joint angle.
    pub fn units(&self, q_rad: f64) -> f64 {
        ServoAxis { sign: self.sign }.units(q_rad)
    }

    /// Joint angle (rad) of a servo position.
    pub fn joint_rad(&self, units: f64) -> f64 {
        ServoAxis { sign: self.sign }.joint_rad(units)
    }

    /// Aims the drive for the next step ([`ServoAxis::drive`]).
    pub fn aim(&self, world: &mut PhysicsWorld, servo: &Dx117, set_point_units: f64) -> Result<(), SimError> {
        let q_link = self.link_angle_rad(world)?;
        let q_motor = world.joint_angle_rad(self.motor)?;
        let d = ServoAxis { sign: self.sign }.drive(servo, set_point_units, q_link, q_motor);
        world.set_drive(self.motor, &d)
    }

    /// The servo's state now ([`ServoAxis::output`]).
    pub fn output(
        &self,
        world: &PhysicsWorld,
        servo: &Dx117,
        set_point_units: f64,
    ) -> Result<(f64, f64, f64), SimError> {
        let q_link = self.link_angle_rad(world)?;
        let qd_motor = world.joint_velocity_rad_per_s(self.motor)?;
        Ok(ServoAxis { sign: self.sign }.output(servo, set_point_units, q_link, qd_motor))
    }
}

/// Per-joint servo statistics over the walk and hold (report), computed by
/// the monitors from the trace ([`crate::monitors::servo_joints`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointServoReport {
    /// The joint's URDF name.
    pub joint: String,
    /// Largest |torque| the servo gave (N m).
    pub peak_torque_nm: f64,
    /// The servo's largest torque at standstill (N m): the DX-117's
    /// `L tau_stall(V)`, or the ideal servo's clamp.
    pub torque_limit_nm: f64,
    /// Smallest headroom to the torque-speed envelope (N m): at every step,
    /// the envelope at the motor's speed minus |torque| in the direction the
    /// motor drives (0 = on the envelope).
    pub min_envelope_headroom_nm: f64,
    /// Fraction of steps with the drive at its limit (on the torque-speed line).
    pub saturated_fraction: f64,
    /// Fraction of steps with the motor side at 90 % or more of the no-load
    /// speed at the torque limit (DX-117 only; 0 for the ideal servo).
    pub speed_limited_fraction: f64,
}

/// What every joint's servo did in the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ServoReadout {
    /// The goal position the servo holds (joint angle, rad): the DX-117's last
    /// goal received, or the ideal servo's interpolated target.
    pub goal_rad: Joints12,
    /// The internal set point (joint angle, rad); the ideal servo's target.
    pub set_point_rad: Joints12,
    /// Torque on the joint (N m): the DX-117's motor torque `tau_s drive - b omega`
    /// (before gear friction), or the ideal servo's clamped PD law.
    pub torque_nm: Joints12,
    /// Drive at its limit.
    pub saturated: [bool; 12],
    /// Motor side at >= 90 % of its speed limit.
    pub speed_limited: [bool; 12],
    /// Headroom to the torque-speed envelope (N m): the envelope at the
    /// motor's speed minus |torque| in the direction the motor drives (0 = on it).
    pub headroom_nm: Joints12,
}

struct Dx117Run {
    servos: [Dx117; 12],
    stream: ServoStream,
    latency_s: f64,
    next: usize,
    /// The next command the controller has not been asked about.
    asked: usize,
    state: [Dx117State; 12],
}

enum Kind {
    Ideal { motors: Box<[[PdMotor; 6]; 2]> },
    Dx117(Box<Dx117Run>),
}

/// The servos of one run.
pub(crate) struct Actuators {
    kind: Kind,
    trajectory: JointTrajectory,
    /// The plan's targets at the end of the current step (angles, velocities).
    targets: (Joints12, Joints12),
    last: ServoReadout,
}

/// The motor-side dynamics the robot must be built with for this servo model.
pub(crate) fn joint_dynamics(model: &ServoModel) -> [[JointDynamics; 6]; 2] {
    match model {
        ServoModel::Ideal(_) => [[JointDynamics::default(); 6]; 2],
        ServoModel::Dx117 { servos, .. } => std::array::from_fn(|s| {
            std::array::from_fn(|k| {
                let d = &servos[6 * s + k];
                JointDynamics {
                    armature_kg_m2: d.armature_kg_m2,
                    damping_nm_s_per_rad: d.damping_nm_s_per_rad(),
                    coulomb_friction_nm: d.coulomb_friction_nm,
                    backlash_rad: d.backlash_rad,
                }
            })
        }),
    }
}

impl Actuators {
    /// The servos for a run of `trajectory`, commanded by `stream` (DX-117; `None`
    /// = the plan's own stream, made by the caller) and starting at rest at the
    /// trajectory's first pose.
    pub(crate) fn new(
        model: &ServoModel,
        motors: [[PdMotor; 6]; 2],
        trajectory: JointTrajectory,
        stream: Option<ServoStream>,
    ) -> Result<Self, SimError> {
        let (q0, _) = trajectory.at(trajectory.start_s());
        let kind = match model {
            ServoModel::Ideal(_) => Kind::Ideal { motors: Box::new(motors) },
            ServoModel::Dx117 { servos, latency_s, .. } => {
                let stream = stream.ok_or(SimError::InvalidServoStream {
                    file: "plan".into(),
                    line: 0,
                    reason: "the DX-117 model needs a command stream".into(),
                })?;
                // At rest where it stands, read in its own units.
                let state = std::array::from_fn(|i| {
                    let u = servos[i].units();
                    Dx117State::at(u.internal(u.position(motor_sign(i), q0[i]).round()))
                });
                Kind::Dx117(Box::new(Dx117Run {
                    servos: **servos,
                    stream,
                    latency_s: *latency_s,
                    next: 0,
                    asked: 0,
                    state,
                }))
            }
        };
        let mut last = ServoReadout { goal_rad: q0, set_point_rad: q0, ..ServoReadout::default() };
        if let Kind::Dx117(run) = &kind {
            last.goal_rad = std::array::from_fn(|i| joint_from_units(i, run.state[i].goal_units));
            last.set_point_rad = last.goal_rad;
        }
        Ok(Self { kind, targets: (q0, [0.0; 12]), trajectory, last })
    }

    /// The plan's joint angles and velocities at the end of the current step.
    pub(crate) fn targets(&self) -> &(Joints12, Joints12) {
        &self.targets
    }

    /// What the servos did in the last step.
    pub(crate) fn readout(&self) -> &ServoReadout {
        &self.last
    }

    /// The next command sent by the start of the step at `t_s` that no
    /// controller has answered yet: its index in the stream and the plan's command.
    pub(crate) fn next_to_ask(&self, t_s: f64, dt_s: f64) -> Option<(usize, &ServoCommand)> {
        match &self.kind {
            Kind::Dx117(run) => {
                run.stream.commands.get(run.asked).filter(|c| c.t_s <= t_s + 0.5 * dt_s).map(|c| (run.asked, c))
            }
            Kind::Ideal { .. } => None,
        }
    }

    /// The controller's answer for command `index` ([`Self::next_to_ask`]):
    /// it replaces the plan's goals and speeds, and travels with the bus latency.
    pub(crate) fn answer(&mut self, index: usize, goal_units: [u16; 12], moving_speed: [u16; 12]) {
        if let Kind::Dx117(run) = &mut self.kind {
            let c = &mut run.stream.commands[index];
            c.goal_units = goal_units;
            c.moving_speed = moving_speed;
            run.asked = index + 1;
        }
    }

    /// New control tables for the DX-117s (compliance, punch, torque limit),
    /// acting from the next step; nothing for the ideal servo.
    pub(crate) fn set_control_tables(&mut self, tables: &[crate::servo::ControlTable; 12]) {
        if let Kind::Dx117(run) = &mut self.kind {
            for (servo, t) in run.servos.iter_mut().zip(tables) {
                servo.control = *t;
            }
        }
    }

    /// New P gains for the MX and X series' servos (`None` entries, and a
    /// DX-117's, keep theirs), acting from the next step.
    pub(crate) fn set_p_gains(&mut self, gains: &[Option<u16>; 12]) {
        if let Kind::Dx117(run) = &mut self.kind {
            for (servo, g) in run.servos.iter_mut().zip(gains) {
                if let Some(p) = g
                    && servo.p_gain.is_some()
                {
                    servo.p_gain = Some(*p);
                }
            }
        }
    }

    /// The servos' stall torques (N m; the load's full scale): the DX-117's
    /// `tau_stall(V)`, the ideal servo's clamp.
    pub(crate) fn stall_torques_nm(&self) -> [f64; 12] {
        std::array::from_fn(|i| match &self.kind {
            Kind::Ideal { motors } => motors[i / 6][i % 6].max_torque_nm,
            Kind::Dx117(run) => run.servos[i].stall_torque_nm(),
        })
    }

    /// Commands the servos for the step `[t_s, t_s + dt_s)` from the joints'
    /// state before it: the drive of every joint's motor side for that step.
    pub(crate) fn before_step(&mut self, state: &JointState, t_s: f64, dt_s: f64) -> [Drive; 12] {
        self.targets = self.trajectory.at(t_s + dt_s);
        match &mut self.kind {
            Kind::Ideal { motors } => {
                std::array::from_fn(|i| Drive::pd(&motors[i / 6][i % 6], self.targets.0[i], self.targets.1[i]))
            }
            Kind::Dx117(run) => {
                // Commands that have arrived by the start of this step.
                while run.next < run.stream.commands.len()
                    && run.stream.commands[run.next].t_s + run.latency_s <= t_s + 0.5 * dt_s
                {
                    let c = &run.stream.commands[run.next];
                    for i in 0..12 {
                        run.state[i].command(&run.servos[i].units(), c.goal_units[i], c.moving_speed[i]);
                    }
                    run.next += 1;
                }
                std::array::from_fn(|i| {
                    run.state[i].advance(dt_s);
                    ServoAxis::of_joint(i).drive(
                        &run.servos[i],
                        run.state[i].set_point_units,
                        state.q_link_rad[i],
                        state.q_motor_rad[i],
                    )
                })
            }
        }
    }

    /// Reads what the servos give after the step from the joints' state.
    pub(crate) fn after_step(&mut self, state: &JointState) {
        let (q, qd) = (&state.q_link_rad, &state.qd_link_rad_per_s);
        let mut out = ServoReadout::default();
        match &self.kind {
            Kind::Ideal { motors } => {
                for s in 0..2 {
                    for k in 0..6 {
                        let i = 6 * s + k;
                        let m = &motors[s][k];
                        let (raw, clamped) = m.torque_nm(self.targets.0[i], self.targets.1[i], q[i], qd[i]);
                        out.torque_nm[i] = clamped;
                        out.saturated[i] = raw.abs() >= m.max_torque_nm;
                        out.goal_rad[i] = self.targets.0[i];
                        out.set_point_rad[i] = self.targets.0[i];
                        out.headroom_nm[i] = m.max_torque_nm - clamped.abs();
                    }
                }
            }
            Kind::Dx117(run) => {
                for i in 0..12 {
                    let servo = &run.servos[i];
                    let st = &run.state[i];
                    let (tau, drive, omega_m) =
                        ServoAxis::of_joint(i).output(servo, st.set_point_units, q[i], state.qd_motor_rad_per_s[i]);
                    let tau_m = motor_sign(i) * tau;
                    out.torque_nm[i] = tau;
                    let limit = servo.limit_fraction();
                    out.saturated[i] = limit > 0.0 && drive.abs() >= limit * (1.0 - 1e-9);
                    out.speed_limited[i] = omega_m.abs() >= 0.9 * limit * servo.no_load_speed_rad_s();
                    out.goal_rad[i] = joint_from_units(i, st.goal_units);
                    out.set_point_rad[i] = joint_from_units(i, st.set_point_units);
                    // Envelope in the direction the motor drives.
                    let dir = if drive != 0.0 { drive.signum() } else { tau_m.signum() };
                    let envelope = servo.stall_torque_nm() * limit - servo.back_emf_nm_s_per_rad() * dir * omega_m;
                    out.headroom_nm[i] = envelope - tau_m.abs();
                }
            }
        }
        self.last = out;
    }

    /// Each servo's largest torque at standstill (N m): the DX-117's
    /// `L tau_stall(V)` (its torque limit applied), the ideal servo's clamp.
    pub(crate) fn torque_limits_nm(&self) -> [f64; 12] {
        std::array::from_fn(|i| match &self.kind {
            Kind::Ideal { motors } => motors[i / 6][i % 6].max_torque_nm,
            Kind::Dx117(run) => run.servos[i].stall_torque_nm() * run.servos[i].limit_fraction(),
        })
    }
}
