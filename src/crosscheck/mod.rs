//! `biped crosscheck`: the same walk in a second engine, MuJoCo, beside rapier.
//!
//! One source for every parameter: Rust writes the robot as MJCF ([`mjcf`],
//! from the loaded [`Robot`]) and a JSON ([`MujocoInput`]) with the servo law's
//! parameters, the command stream, the plan's per-step targets, the pushes,
//! the protocol (settle, walk, hold, dt, start pose, fall stop) and the trace
//! columns. The runner, `tools/mujoco/walk.py` (embedded in the binary, so
//! `biped crosscheck` works from any folder), steps MuJoCo with the same servo
//! law and writes a `trace.csv` in exactly [`biped_sim::trace`]'s format
//! (engine `mujoco`). That trace is read back and judged by the same monitors
//! with the same criteria as rapier's: both reports have the same fields,
//! computed the same way ([`compare`] puts them side by side).
//!
//! The MuJoCo side is optional at run time: without the Python package
//! `mujoco` ([`MUJOCO_VERSION`]) the command says how to install it and exits
//! with its own code (7, see `biped --help`).
//!
//! # Limitations
//!
//! * The servo spring is clamped at the start of the step (the torque limit
//!   for the whole step when the spring on the present angle reaches it);
//!   rapier clamps its implicit solution. Both are the same law away from the
//!   limit.
//! * MuJoCo's contacts are its own: soft by a time constant (`solref`), so
//!   their stiffness scales with the contact's effective mass; friction is
//!   MuJoCo's regularised elliptic cone, not rapier's Coulomb with creep.
//!   That difference is the point of the cross-check, not a bug to tune away.
//! * The whole-robot COM and the foot frames are MuJoCo's; the backlash bodies
//!   (0.1 g each) are left out of the COM, as rapier leaves them out.
//! * `TraceMeta::solver_iterations` is 1 for MuJoCo (one step per dt; its
//!   Newton solver iterates to convergence inside the step).
//! * A fixed torso (servo tracking in the air) is not cross-checked.

pub mod compare;
pub mod mjcf;

use std::path::{Path, PathBuf};
use std::process::Command;

use biped_gait::Plan;
use biped_model::{LegJoints, Robot, Side};
use biped_sim::servo::stream::{motor_sign, units_from_joint};
use biped_sim::servo::{POSITION_MIDDLE_UNITS, POSITION_UNIT_RAD, SPEED_UNIT_RAD_S};
use biped_sim::trace::{Trace, TraceMeta, columns, plan_fingerprint, read_trace};
use biped_sim::{Base, JointTrajectory, ServoModel, ServoStream, SimConfig, SimError};
use nalgebra::Vector3;

/// The runner, embedded.
pub const WALK_PY: &str = include_str!("../../tools/mujoco/walk.py");
/// The MuJoCo release the runner is written and checked against.
pub const MUJOCO_VERSION: &str = "4.1.0";
/// How to install it: one pip line, pinned.
pub const INSTALL_HINT: &str = "python3 -m pip install mujoco==4.1.0";
/// The environment variable naming the Python interpreter (default `python3`).
pub const PYTHON_ENV: &str = "PYTHON";

/// What can go wrong in a cross-check.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CrosscheckError {
    /// The Python package `mujoco` (at [`MUJOCO_VERSION`]) is not importable.
    #[error(
        "MuJoCo is not available to `{python}`: {reason}. Install it with `{INSTALL_HINT}` \
         (or set {PYTHON_ENV} to an interpreter that has mujoco {MUJOCO_VERSION})"
    )]
    MujocoMissing {
        /// The interpreter tried.
        python: String,
        /// What it said.
        reason: String,
    },
    /// The runner failed (a bug or the environment, not the robot).
    #[error("the MuJoCo runner `{python} {script}` failed ({status}): {stderr}")]
    RunnerFailed {
        /// The interpreter.
        python: String,
        /// The script it ran.
        script: String,
        /// Its exit status.
        status: String,
        /// The end of its standard error.
        stderr: String,
    },
    /// A run the cross-check cannot do.
    #[error("cannot cross-check this run: {reason}")]
    Unsupported {
        /// Why.
        reason: String,
    },
    /// A file could not be written or read.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What failed.
        message: String,
    },
    /// The sim crate refused the input or the trace.
    #[error(transparent)]
    Sim(#[from] SimError),
}

impl CrosscheckError {
    /// The environment is at fault (MuJoCo missing, a runner crash, a file refused).
    pub fn is_environment(&self) -> bool {
        matches!(self, Self::MujocoMissing { .. } | Self::RunnerFailed { .. } | Self::Io { .. })
    }
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> CrosscheckError {
    CrosscheckError::Io { path: path.display().to_string(), message: e.to_string() }
}

/// The DX-117 law of one servo, as the runner evaluates it (every value from [`biped_sim::Dx117`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Dx117Law {
    /// `tau_stall(V)` (N m).
    pub stall_torque_nm: f64,
    /// `tau_stall / omega_no_load` (N m s/rad): the torque reported is `tau_s drive - this * omega`.
    pub back_emf_nm_s_per_rad: f64,
    /// `omega_no_load(V)` (rad/s).
    pub no_load_speed_rad_s: f64,
    /// Torque limit fraction `L`.
    pub limit: f64,
    /// Punch fraction `P`.
    pub punch: f64,
    /// `(margin, slope bin)` for `e >= 0` (CCW), units.
    pub ccw: (f64, f64),
    /// `(margin, slope bin)` for `e < 0` (CW), units.
    pub cw: (f64, f64),
    /// Sensing step (units), 0 = continuous.
    pub resolution_units: f64,
}

/// One command of the stream as the servos take it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Command12 {
    /// Send time (walk time, s).
    pub t_s: f64,
    /// Goal positions (units).
    pub goal_units: [u16; 12],
    /// Moving speeds (rad/s of set-point motion), `None` = no limit (register 0).
    pub moving_speed_rad_s: [Option<f64>; 12],
}

/// The actuators as the runner needs them.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum ServoLaw {
    /// The ideal PD servo: per joint `(kp, kd, max torque)`.
    Ideal {
        /// `[kp_nm_per_rad, kd_nm_s_per_rad, max_torque_nm]` per joint.
        motors: Vec<[f64; 3]>,
    },
    /// Twelve DX-117s and their command stream.
    Dx117 {
        /// Bus latency (s).
        latency_s: f64,
        /// Per joint.
        joints: Vec<Dx117Law>,
        /// The goal each servo holds before the first command (units, rounded).
        goal0_units: [f64; 12],
        /// The stream.
        commands: Vec<Command12>,
    },
}

/// Everything the MuJoCo runner reads, besides the MJCF.
#[derive(Clone, Debug, serde::Serialize)]
pub struct MujocoInput {
    /// Format version of this file.
    pub format: u32,
    /// The MJCF file (in the same folder).
    pub mjcf_file: String,
    /// The trace to write (in the same folder).
    pub trace_file: String,
    /// Timing side file (in the same folder): wall time of `mj_step` alone.
    pub timing_file: String,
    /// The trace's CSV header ([`columns`]).
    pub columns: Vec<String>,
    /// The trace's metadata; the runner fills `failure`, `servo_joints`, `wall_time_s`.
    pub meta: TraceMeta,
    /// Physics step (s).
    pub dt_s: f64,
    /// The step over which the servo springs are solved implicitly (s):
    /// rapier's substep, `dt / solver_iterations`.
    pub drive_substep_s: f64,
    /// Walk time of the plan's first sample (s).
    pub t0_s: f64,
    /// Fall stop: torso tilt (rad).
    pub stop_tilt_rad: f64,
    /// Blow-up limits: speed (m/s), angular speed (rad/s), distance (m).
    pub limits: [f64; 3],
    /// Names in the model.
    pub names: mjcf::MjcfNames,
    /// Free joint start: UKKS position and quaternion (w x y z).
    pub torso_qpos: [f64; 7],
    /// Joint angles at the start (rad).
    pub q_start: [f64; 12],
    /// `units = 512 + sign q / unit` per joint.
    pub motor_sign: [f64; 12],
    /// [`POSITION_UNIT_RAD`].
    pub position_unit_rad: f64,
    /// [`POSITION_MIDDLE_UNITS`].
    pub position_middle_units: f64,
    /// The actuators.
    pub servo: ServoLaw,
    /// Per state `n` (after `n` steps): the plan's joint angles (the trace's
    /// `target` columns, the ideal servo's target for step `n - 1`).
    pub targets_q: Vec<[f64; 12]>,
    /// The same for the plan's joint velocities (the ideal servo's feed-forward).
    pub targets_qd: Vec<[f64; 12]>,
    /// Pushes: `(step n, force on the torso's centre of mass during it (N))`, nonzero only.
    pub forces: Vec<(u64, [f64; 3])>,
    /// A controlled experiment's MuJoCo settings ([`Experiment`]); empty = the documented defaults.
    pub mujoco_set: Experiment,
}

/// MuJoCo settings changed for a controlled experiment (`--mujoco-set KEY=VALUE`),
/// never for a cross-check's verdict: `solref` `[timeconst, dampratio]`,
/// `solimp` (5 values), `cone` (`pyramidal`/`elliptic`), `noslip_iterations`,
/// `impratio`, `integrator` (`euler`/`implicit`/`implicitfast`), `drive`
/// (`explicit`: the servo spring on the present angle only, without rapier's
/// implicit `kp h` term), `substeps` (MuJoCo steps of `dt / k` per physics step).
pub type Experiment = std::collections::BTreeMap<String, serde_json::Value>;

/// The keys of an [`Experiment`] the runner knows.
pub const EXPERIMENT_KEYS: [&str; 8] =
    ["solref", "solimp", "cone", "noslip_iterations", "impratio", "integrator", "drive", "substeps"];

/// Parses `KEY=VALUE` (VALUE as JSON, else as a string; `a,b` as a list of numbers).
pub fn parse_experiment(items: &[String]) -> Result<Experiment, String> {
    let mut e = Experiment::new();
    for item in items {
        let (k, v) = item.split_once('=').ok_or_else(|| format!("--mujoco-set {item}: expected KEY=VALUE"))?;
        if !EXPERIMENT_KEYS.contains(&k) {
            return Err(format!(
                "--mujoco-set {item}: unknown key `{k}`, expected one of {}",
                EXPERIMENT_KEYS.join(", ")
            ));
        }
        let value = serde_json::from_str(v)
            .or_else(|_| serde_json::from_str(&format!("[{v}]")))
            .unwrap_or_else(|_| serde_json::Value::String(v.to_string()));
        e.insert(k.to_string(), value);
    }
    Ok(e)
}

/// The input of a MuJoCo run of `plan` by `robot` with `cfg` (and the DX-117
/// stream, `None` = the plan's own), as [`biped_sim::step::step_rapier`] sets
/// up rapier, and its MJCF.
pub fn prepare(
    robot: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
    experiment: &Experiment,
) -> Result<(MujocoInput, String), CrosscheckError> {
    cfg.validate()?;
    if !matches!(cfg.base, Base::Floating) {
        return Err(CrosscheckError::Unsupported { reason: "the torso is fixed in the air (no walk)".into() });
    }
    let trajectory = JointTrajectory::from_plan(plan)?;
    let dt = cfg.solver.dt_s;
    let t0 = trajectory.start_s();
    let t_end = trajectory.end_s();
    let (q0, _) = trajectory.at(t0);
    let e = &cfg.start_pose_error_rad;
    let q_start: [f64; 12] = std::array::from_fn(|i| q0[i] + e[i]);
    let legs = [LegJoints::from_fn(|k, _| q_start[k]), LegJoints::from_fn(|k, _| q_start[6 + k])];
    let height = -biped_sim::robot::lowest_sole_corner_in_ukks(robot, &legs) + cfg.protocol.start_clearance_m;

    let settle_steps = (cfg.protocol.settle_s / dt).round() as u64;
    let walk_steps = ((t_end - t0) / dt).round() as u64;
    let hold_steps = (cfg.protocol.hold_s / dt).round() as u64;
    let total = settle_steps + walk_steps + hold_steps;
    let t_begin = t0 - settle_steps as f64 * dt;
    let time_of = |n: u64| t_begin + n as f64 * dt;

    let mut targets_q = Vec::with_capacity(total as usize + 1);
    let mut targets_qd = Vec::with_capacity(total as usize + 1);
    targets_q.push(q0);
    targets_qd.push([0.0; 12]);
    let mut forces = Vec::new();
    for n in 0..total {
        let (q, qd) = trajectory.at(time_of(n) + dt);
        targets_q.push(q);
        targets_qd.push(qd);
        let f: Vector3<f64> = cfg.protocol.disturbances.iter().map(|d| d.force_during(time_of(n), dt)).sum();
        if f != Vector3::zeros() {
            forces.push((n, [f.x, f.y, f.z]));
        }
    }

    let (servo, dynamics) = match &cfg.servo {
        ServoModel::Ideal(_) => {
            let motors = Side::BOTH
                .iter()
                .flat_map(|&s| robot.leg(s).joints.iter().map(|j| cfg.motor(j.effort)))
                .map(|m| [m.kp_nm_per_rad, m.kd_nm_s_per_rad, m.max_torque_nm])
                .collect();
            (ServoLaw::Ideal { motors }, [[0.0; 4]; 12])
        }
        ServoModel::Dx117 { servos, command_period_s, latency_s } => {
            let stream = match stream {
                Some(s) => s.clone(),
                None => ServoStream::from_plan(plan, *command_period_s)?,
            };
            let joints = servos
                .iter()
                .map(|d| Dx117Law {
                    stall_torque_nm: d.stall_torque_nm(),
                    back_emf_nm_s_per_rad: d.back_emf_nm_s_per_rad(),
                    no_load_speed_rad_s: d.no_load_speed_rad_s(),
                    limit: d.limit_fraction(),
                    punch: d.punch_fraction(),
                    ccw: d.margin_and_slope(1.0),
                    cw: d.margin_and_slope(-1.0),
                    resolution_units: if d.resolution_rad <= 0.0 { 0.0 } else { d.resolution_rad / POSITION_UNIT_RAD },
                })
                .collect();
            let commands = stream
                .commands
                .iter()
                .map(|c| Command12 {
                    t_s: c.t_s,
                    goal_units: c.goal_units,
                    moving_speed_rad_s: c.moving_speed.map(|v| (v > 0).then(|| f64::from(v) * SPEED_UNIT_RAD_S)),
                })
                .collect();
            let dynamics = std::array::from_fn(|i| {
                let d = &servos[i];
                [d.armature_kg_m2, d.damping_nm_s_per_rad(), d.coulomb_friction_nm, d.backlash_rad]
            });
            (
                ServoLaw::Dx117 {
                    latency_s: *latency_s,
                    joints,
                    goal0_units: std::array::from_fn(|i| units_from_joint(i, q0[i]).round()),
                    commands,
                },
                dynamics,
            )
        }
    };
    let world = cfg.world_config();
    let ground = world.ground.as_ref().map(|g| g.pieces()).unwrap_or_default();
    let g = world.gravity_m_per_s2;
    let (xml, names) = mjcf::mjcf(
        robot,
        &mjcf::MjcfOptions {
            dt_s: dt,
            gravity_m_per_s2: [g.x, g.y, g.z],
            ground,
            sole_friction: cfg.sole_friction,
            torso_mass_scale: cfg.torso_mass_scale,
            joint_limits: cfg.joint_limits,
            dynamics,
        },
    );
    let mass_kg =
        robot.torso.mass * cfg.torso_mass_scale + Side::BOTH.iter().map(|&s| robot.leg(s).mass()).sum::<f64>();
    let joint_names: Vec<String> =
        Side::BOTH.iter().flat_map(|&s| robot.leg(s).joints.iter().map(|j| j.name.clone())).collect();
    let meta = TraceMeta {
        engine: "mujoco".into(),
        dt_s: dt,
        t_begin_s: t_begin,
        settle_steps,
        walk_steps,
        hold_steps,
        fixed_torso: false,
        mass_kg,
        stop_tilt_rad: cfg.criteria.fall_tilt_rad,
        failure: None,
        joint_names,
        servo: cfg.servo.clone(),
        servo_joints: Vec::new(),
        // MuJoCo takes one step per dt (its Newton solver iterates to convergence).
        solver_iterations: 1,
        wall_time_s: 0.0,
        plan_fingerprint: plan_fingerprint(plan),
        // A MuJoCo run is judged once, by crosscheck, never re-judged from a file.
        setup_fingerprint: String::new(),
    };
    let input = MujocoInput {
        format: 1,
        mjcf_file: "model.xml".into(),
        trace_file: "trace.csv".into(),
        timing_file: "timing.json".into(),
        columns: columns(),
        meta,
        dt_s: dt,
        drive_substep_s: dt / cfg.solver.solver_iterations as f64,
        t0_s: t0,
        stop_tilt_rad: cfg.criteria.fall_tilt_rad,
        limits: [
            cfg.solver.limits.max_speed_m_per_s,
            cfg.solver.limits.max_angular_speed_rad_per_s,
            cfg.solver.limits.max_distance_m,
        ],
        names,
        torso_qpos: [0.0, 0.0, height, 1.0, 0.0, 0.0, 0.0],
        q_start,
        motor_sign: std::array::from_fn(motor_sign),
        position_unit_rad: POSITION_UNIT_RAD,
        position_middle_units: POSITION_MIDDLE_UNITS,
        servo,
        targets_q,
        targets_qd,
        forces,
        mujoco_set: experiment.clone(),
    };
    Ok((input, xml))
}

/// The Python interpreter: `$PYTHON`, else `python3`.
pub fn python() -> String {
    std::env::var(PYTHON_ENV).ok().filter(|s| !s.is_empty()).unwrap_or_else(|| "python3".into())
}

/// Checks that `python` imports `mujoco` at [`MUJOCO_VERSION`]; returns the version.
pub fn check_mujoco(python: &str) -> Result<String, CrosscheckError> {
    let missing = |reason: String| CrosscheckError::MujocoMissing { python: python.to_string(), reason };
    let out = Command::new(python)
        .args(["-c", "import mujoco; print(mujoco.__version__)"])
        .output()
        .map_err(|e| missing(format!("cannot run it ({e})")))?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let last = err.lines().last().unwrap_or("").trim().to_string();
        return Err(missing(format!("`import mujoco` failed: {last}")));
    }
    let version = String::from_utf8_lossy(&out.stdout).trim().to_string();
    if version != MUJOCO_VERSION {
        return Err(missing(format!("it has mujoco {version}; the runner is checked against {MUJOCO_VERSION}")));
    }
    Ok(version)
}

/// Writes the model, the input and the runner into `dir`, runs MuJoCo there
/// and reads its trace back. Files: `model.xml`, `input.json`, `walk.py`
/// (the embedded runner: `python3 walk.py input.json` repeats the run),
/// `trace.csv`, `timing.json`.
pub fn run_mujoco(
    robot: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
    experiment: &Experiment,
    dir: &Path,
) -> Result<(Trace, MujocoTiming), CrosscheckError> {
    let python = python();
    check_mujoco(&python)?;
    let (input, xml) = prepare(robot, plan, cfg, stream, experiment)?;
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let write = |name: &str, text: &str| -> Result<PathBuf, CrosscheckError> {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| io_err(&p, e))?;
        Ok(p)
    };
    write(&input.mjcf_file, &xml)?;
    let json = serde_json::to_string(&input).map_err(|e| io_err(&dir.join("input.json"), e))?;
    let input_path = write("input.json", &json)?;
    let script = write("walk.py", WALK_PY)?;
    let out = Command::new(&python).arg(&script).arg(&input_path).output().map_err(|e| {
        CrosscheckError::MujocoMissing { python: python.clone(), reason: format!("cannot run it ({e})") }
    })?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = err.lines().rev().take(12).collect();
        return Err(CrosscheckError::RunnerFailed {
            python,
            script: script.display().to_string(),
            status: out.status.to_string(),
            stderr: tail.into_iter().rev().collect::<Vec<_>>().join("\n"),
        });
    }
    let trace_path = dir.join(&input.trace_file);
    let file = std::fs::File::open(&trace_path).map_err(|e| io_err(&trace_path, e))?;
    let trace = read_trace(std::io::BufReader::new(file), &trace_path.display().to_string())?;
    let timing_path = dir.join(&input.timing_file);
    let timing = std::fs::read_to_string(&timing_path)
        .map_err(|e| io_err(&timing_path, e))
        .and_then(|t| serde_json::from_str(&t).map_err(|e| io_err(&timing_path, e)))?;
    Ok((trace, timing))
}

/// The runner's timing (`timing.json`: not deterministic) and the backlash play it saw.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MujocoTiming {
    /// MuJoCo's version.
    pub mujoco_version: String,
    /// Steps taken.
    pub steps: u64,
    /// Wall time of the whole stepping loop, servo law and measurements in Python included (s).
    pub loop_wall_s: f64,
    /// Wall time inside `mj_step` alone (s).
    pub mj_step_wall_s: f64,
    /// Per joint (left leg then right, thesis order): the largest |angle| of
    /// its backlash hinge over the run (rad; 0 without backlash): how far the
    /// stops at `+-b/2` let the play go.
    #[serde(default)]
    pub max_play_rad: Vec<f64>,
}

/// A scenario's physics stepped in MuJoCo and judged by the same monitors as
/// rapier's ([`biped_sim::rejudge`] with the configuration's criteria): what
/// [`crate::runner::simulate_physics`] gives for rapier, with the same physical
/// robot (a `[perturbation]` applied), configuration and command stream.
/// `dir` receives the runner's files.
pub fn simulate_mujoco(
    robot: &Robot,
    plan: &Plan,
    physics: &crate::scenario::PhysicsSpec,
    experiment: &Experiment,
    dir: &Path,
) -> Result<(biped_sim::SimRun, MujocoTiming), CrosscheckError> {
    let stream = crate::runner::servo_stream(plan, physics, None)?;
    let cfg = crate::runner::sim_config(physics);
    let (physical, cfg) = match &physics.perturbation {
        None => (None, cfg),
        Some(p) => {
            let (physical, cfg) = p
                .apply(robot, cfg)
                .map_err(|e| CrosscheckError::Unsupported { reason: format!("the [perturbation]: {e}") })?;
            (Some(physical), cfg)
        }
    };
    let (trace, timing) = run_mujoco(physical.as_ref().unwrap_or(robot), plan, &cfg, stream.as_ref(), experiment, dir)?;
    let run = biped_sim::rejudge(robot, plan, &trace, &cfg.criteria())?;
    Ok((run, timing))
}
