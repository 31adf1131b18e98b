//! A controller at the command period: the sensors in ([`SensorReading`]),
//! the twelve servos' goal positions and moving speeds out, in each servo's
//! own units ([`crate::ServoUnits`], [`RobotInfo`]) — the same stream
//! the servos get open loop ([`crate::ServoStream`]), so the plan replayed
//! unchanged ([`ControllerSpec::OpenLoop`], the default) is one controller
//! among others.
//!
//! At every send time of the plan's stream the loop ([`crate::engine::run`])
//! reads the sensors ([`crate::sensors`]) and asks the controller for that
//! period's command, given the plan's own ([`PlannedCommand`]); the command
//! then travels to the servos with the bus latency, as the plan's did.
//!
//! * [`ControllerSpec::Stabiliser`]: the built-in stabiliser ([`stabiliser`]).
//! * [`ControllerSpec::External`]: the owner's program, a child process in
//!   lock-step over one JSON line per period each way ([`external`], the
//!   protocol in `docs/controller-protocol.md`).
//!
//! Controllers exist for the DX-117 model only: the ideal servo has no
//! command stream.

pub mod bus;
pub mod external;
pub mod stabiliser;

use crate::sensors::SensorReading;

/// Which controller a run has (`[controller]` in a scenario, `--controller`).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ControllerSpec {
    /// The plan's stream, unchanged.
    #[default]
    OpenLoop,
    /// The built-in stabiliser with these gains.
    Stabiliser(stabiliser::StabiliserGains),
    /// A program run with `sh -c`, in lock-step.
    External {
        /// The command line.
        command: String,
        /// How long a reply may take (s, wall clock) before the run ends.
        timeout_s: f64,
    },
    /// The owner's host program on a virtual Dynamixel bus ([`bus`]), in
    /// lock-step or paced to the wall clock.
    Bus {
        /// Where the port's symlink goes (what the host opens).
        port: std::path::PathBuf,
        /// Each joint's servo ID (left leg then right, thesis order).
        ids: [u8; 12],
        /// How long the host may take to send a period's SYNC_WRITE (s, wall clock).
        timeout_s: f64,
        /// Where every frame in and out is logged (`None`: not logged).
        log: Option<std::path::PathBuf>,
        /// Who sets the pace: one period per SYNC_WRITE, or the wall clock.
        #[serde(default)]
        clock: BusClock,
        /// Where the real clock's account goes (`bus_clock.json`: how far the
        /// simulation fell behind); `None`: not written.
        #[serde(default)]
        clock_report: Option<std::path::PathBuf>,
    },
}

/// How the simulation and the host's program keep time on the bus.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BusClock {
    /// The k-th SYNC_WRITE is the k-th period's command; the simulation waits
    /// for it. Deterministic: the same host script gives the same run.
    #[default]
    Lockstep,
    /// The walk starts at the host's first SYNC_WRITE; from then on each
    /// period is simulated when the wall clock reaches it, with the registers
    /// as the host has written them by then. Not deterministic: the host's
    /// timing is what it is.
    Real,
}

impl ControllerSpec {
    /// `open-loop`, `stabiliser` or `external`.
    pub fn name(&self) -> &'static str {
        match self {
            ControllerSpec::OpenLoop => "open-loop",
            ControllerSpec::Stabiliser(_) => "stabiliser",
            ControllerSpec::External { .. } => "external",
            ControllerSpec::Bus { .. } => "bus",
        }
    }

    /// Checks every value; the error names the field.
    pub fn validate(&self) -> Result<(), crate::SimError> {
        match self {
            ControllerSpec::OpenLoop => Ok(()),
            ControllerSpec::Stabiliser(g) => g.validate(),
            ControllerSpec::External { command, timeout_s } => {
                if command.trim().is_empty() {
                    return Err(crate::SimError::InvalidConfig {
                        field: "controller.command",
                        value: 0.0,
                        expected: "a command line",
                    });
                }
                if !(timeout_s.is_finite() && *timeout_s > 0.0 && *timeout_s <= 600.0) {
                    return Err(crate::SimError::InvalidConfig {
                        field: "controller.timeout_ms",
                        value: timeout_s * 1e3,
                        expected: "0 < timeout <= 600000 ms",
                    });
                }
                Ok(())
            }
            ControllerSpec::Bus { ids, timeout_s, .. } => {
                if let Some(bad) = ids.iter().find(|&&id| id > 253) {
                    return Err(crate::SimError::InvalidConfig {
                        field: "controller.servo_ids",
                        value: f64::from(*bad),
                        expected: "Dynamixel IDs 0..=253 (254 is broadcast)",
                    });
                }
                if (1..12).any(|k| ids[..k].contains(&ids[k])) {
                    return Err(crate::SimError::InvalidConfig {
                        field: "controller.servo_ids",
                        value: f64::NAN,
                        expected: "twelve different IDs",
                    });
                }
                if !(timeout_s.is_finite() && *timeout_s > 0.0 && *timeout_s <= 3600.0) {
                    return Err(crate::SimError::InvalidConfig {
                        field: "controller.timeout_ms",
                        value: timeout_s * 1e3,
                        expected: "0 < timeout <= 3600000 ms",
                    });
                }
                Ok(())
            }
        }
    }
}

/// What the plan commands at one send time, and what it expects.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlannedCommand {
    /// The plan's goal positions (each servo's units).
    pub goal_position: [u16; 12],
    /// The plan's moving speeds (each servo's speed units, 0..=1023, 0 = no limit).
    pub moving_speed: [u16; 12],
    /// The planned support at the send time: `both`, `left` or `right`.
    pub support: String,
    /// The planned centre of mass's vertical projection in each foot frame
    /// (m; x, y; left, right): where the static plan expects the pressure.
    pub cog_in_foot_m: [[f64; 2]; 2],
}

/// What the robot is, for a controller (sent once, before the first period).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RobotInfo {
    /// The joints' URDF names (left leg then right, thesis order).
    pub joint_names: Vec<String>,
    /// Each joint's axis in UKKS at the zero pose (unit vectors).
    pub joint_axes_in_ukks: [[f64; 3]; 12],
    /// The sign from joint angle to servo position: `units = position_middle + sign q / position_unit_rad`.
    pub motor_sign: [f64; 12],
    /// Each joint's range as goal positions (lower, upper; units, lower <= upper).
    pub goal_limits: [[u16; 2]; 12],
    /// Each joint's servo type (`dx117`, `mx28`, ..., `xh540-w270`).
    pub servo_models: Vec<String>,
    /// Each sole's extent in its foot frame (m; left, right; `[[x_min, x_max], [y_min, y_max]]`).
    pub sole_in_foot_m: [[[f64; 2]; 2]; 2],
    /// The command period (s): the time between two send times.
    pub period_s: f64,
    /// Each servo's position unit (rad): a DX-117's 300 deg / 1023, an MX's
    /// or X's 360 deg / 4096.
    pub position_unit_rad: [f64; 12],
    /// Each servo's position at the joint's zero (units): 512, 2048.
    pub position_middle: [u16; 12],
    /// Each servo's largest position (units): 1023, 4095.
    pub position_max: [u16; 12],
    /// Each servo's moving-speed unit (rad/s): 0.111 rpm (DX), 0.114 (MX), 0.229 (X).
    pub speed_unit_rad_per_s: [f64; 12],
    /// What the sole force sensors resolve: `force-moment` or `force`.
    pub foot_sensor: crate::sensors::FootSensorKind,
    /// The complementary filter's time constant the sensors were specified with (s).
    pub tilt_filter_s: f64,
}

/// One period's question to a controller.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ControlInput {
    /// The period's index (0 = the first send time).
    pub period: u64,
    /// The send time (walk time, s).
    pub t_s: f64,
    /// What the sensors read.
    pub sensors: SensorReading,
    /// What the plan commands.
    pub plan: PlannedCommand,
}

/// What a controller estimated, for the record (all optional).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Estimate {
    /// Torso roll (rad, about the torso's x: left side up is positive).
    pub tilt_roll_rad: Option<f64>,
    /// Torso pitch (rad, about y: leaning forward is positive).
    pub tilt_pitch_rad: Option<f64>,
}

/// One period's answer.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ControlOutput {
    /// The period it answers.
    pub period: u64,
    /// Goal positions (each servo's units, 0..=`RobotInfo::position_max`).
    pub goal_position: [u16; 12],
    /// Moving speeds (each servo's speed units, 0..=1023, 0 = no limit).
    pub moving_speed: [u16; 12],
    /// What the controller estimated.
    #[serde(default)]
    pub estimate: Estimate,
    /// New control tables for the servos (compliance, punch, torque limit),
    /// acting at once; `None` keeps them (the virtual bus sets them: what its
    /// host wrote).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control_table: Option<[crate::servo::ControlTable; 12]>,
    /// New P gains (the MX and X series' position loop; `None` entries and
    /// DX-117s keep theirs), acting at once; `None` keeps them all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p_gain: Option<[Option<u16>; 12]>,
}

/// A controller the loop asks once per command period.
pub trait Controller {
    /// Told what the robot is, before the first period.
    fn start(&mut self, robot: &RobotInfo) -> Result<(), crate::SimError>;
    /// The command for one period.
    fn command(&mut self, input: &ControlInput) -> Result<ControlOutput, crate::SimError>;
    /// Told the run has ended (stepping finished or stopped).
    fn finish(&mut self) {}
}

/// The plan's stream, unchanged.
pub struct OpenLoop;

impl Controller for OpenLoop {
    fn start(&mut self, _robot: &RobotInfo) -> Result<(), crate::SimError> {
        Ok(())
    }

    fn command(&mut self, input: &ControlInput) -> Result<ControlOutput, crate::SimError> {
        Ok(ControlOutput {
            period: input.period,
            goal_position: input.plan.goal_position,
            moving_speed: input.plan.moving_speed,
            estimate: Estimate::default(),
            control_table: None,
            p_gain: None,
        })
    }
}

/// The controller a spec describes, for servos of `servo` (the bus starts
/// from their control tables).
pub fn build(spec: &ControllerSpec, servo: &crate::servo::ServoModel) -> Result<Box<dyn Controller>, crate::SimError> {
    spec.validate()?;
    Ok(match spec {
        ControllerSpec::Bus { port, ids, timeout_s, log, clock, clock_report } => {
            let servos = match servo {
                crate::servo::ServoModel::Dx117 { servos, .. } => **servos,
                crate::servo::ServoModel::Ideal(_) => [crate::servo::Dx117::default(); 12],
            };
            Box::new(bus::BusController::open(
                port,
                *ids,
                &servos,
                std::time::Duration::from_secs_f64(*timeout_s),
                log.clone(),
                *clock,
                clock_report.clone(),
            )?)
        }
        ControllerSpec::OpenLoop => Box::new(OpenLoop),
        ControllerSpec::Stabiliser(g) => Box::new(stabiliser::Stabiliser::new(*g)),
        ControllerSpec::External { command, timeout_s } => {
            Box::new(external::External::spawn(command, std::time::Duration::from_secs_f64(*timeout_s))?)
        }
    })
}

/// One period as recorded (trace, report, Rerun): the reading, the estimate
/// and the correction the controller made to the plan.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ControlSample {
    /// The period's send time (walk time, s).
    pub t_s: f64,
    /// What the sensors read.
    pub sensors: SensorReading,
    /// What the controller estimated.
    pub estimate: Estimate,
    /// Goal minus the plan's goal, per joint (rad as a joint angle).
    pub correction_rad: [f64; 12],
}

/// What the controller did over a run (report).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct ControlReport {
    /// `open-loop`, `stabiliser`, `external`.
    pub controller: String,
    /// Command periods answered.
    pub periods: u64,
    /// The controller failed and the run stopped there, in words.
    pub error: Option<String>,
    /// When (walk time, s).
    pub error_time_s: Option<f64>,
    /// Largest correction of any joint against the plan (deg).
    pub max_correction_deg: f64,
    /// Largest error of the controller's tilt estimate against the torso's
    /// true roll and pitch at the same period (deg); `None` without an estimate.
    pub max_tilt_estimate_error_deg: Option<f64>,
    /// Largest sensed normal force on a sole (N): with the robot's weight, a check of the sensors.
    pub max_sensed_sole_force_n: f64,
}

/// Roll and pitch of a torso orientation as a gravity sensor sees them:
/// `roll = atan2(z_y, z_z)`, `pitch = atan2(-z_x, hypot(z_y, z_z))`, `z` the
/// world's up in the torso frame (the stabiliser's definitions).
pub fn roll_pitch_rad(world_from_torso: &nalgebra::UnitQuaternion<f64>) -> [f64; 2] {
    let z = world_from_torso.inverse() * nalgebra::Vector3::z();
    [z.y.atan2(z.z), (-z.x).atan2(z.y.hypot(z.z))]
}

/// The run's [`ControlReport`] from its trace.
pub fn summarise(trace: &crate::Trace) -> ControlReport {
    let mut r = ControlReport {
        controller: trace.meta.controller.clone(),
        error: trace.meta.controller_error.as_ref().map(|e| e.1.clone()),
        error_time_s: trace.meta.controller_error.as_ref().map(|e| e.0),
        ..ControlReport::default()
    };
    let mut last_t = f64::NEG_INFINITY;
    let mut est_err: Option<f64> = None;
    for step in &trace.steps {
        let Some(c) = step.control.as_deref() else { continue };
        if c.t_s == last_t {
            continue;
        }
        last_t = c.t_s;
        r.periods += 1;
        for &d in &c.correction_rad {
            r.max_correction_deg = r.max_correction_deg.max(d.abs().to_degrees());
        }
        for f in &c.sensors.feet {
            r.max_sensed_sole_force_n = r.max_sensed_sole_force_n.max(f.force_n);
        }
        let truth = roll_pitch_rad(&step.torso.rotation);
        for (est, t) in [c.estimate.tilt_roll_rad, c.estimate.tilt_pitch_rad].into_iter().zip(truth) {
            if let Some(e) = est {
                let err = (e - t).abs().to_degrees();
                est_err = Some(est_err.map_or(err, |m: f64| m.max(err)));
            }
        }
    }
    r.max_tilt_estimate_error_deg = est_err;
    r
}
