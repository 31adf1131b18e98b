//! Drake (pydrake 1.51) behind [`Engine`]: the third engine, a converged
//! reference for the ideal-servo walks.
//!
//! Drake has no Rust or C binding, so it runs as a child process
//! (`tools/drake/engine.py`, embedded here and passed to the interpreter with
//! `-c`), spoken to one JSON line per request: the robot to build, then per
//! step each joint's [`Drive`] and the torso's push; it replies with the state.
//! Everything else is the one loop's ([`super::run`]), as for rapier and
//! MuJoCo: the start, the protocol, the servo law, the pushes, the fall stop,
//! the measurements.
//!
//! * **The plant**: `continuous` (Drake's error-controlled integrator, RK3 at
//!   accuracy 1e-4 by default, steps of at most `dt`: the converged reference)
//!   or `discrete` (a time step of `dt`, Hunt-Crossley contact with the
//!   "similar" approximation).
//! * **The robot**: built from the same [`Robot`] as the other engines (torso,
//!   twelve revolute joints at their `parent_from_joint`, the links' masses,
//!   centres of mass and inertias; the sole welded to the foot).
//! * **The drive**: the clamped PD law of [`Drive`], evaluated on the state
//!   throughout the step (rapier's and MuJoCo's solve it implicitly over the
//!   step; the three agree as `dt -> 0`).
//! * **The sole contact**: the stated law ([`crate::sole_contact`]) realised by
//!   Drake's own compliant point contact at the four corners: Hunt-Crossley `k x
//!   (1 + d xdot)` exactly; friction Drake's regularised Coulomb (Stribeck,
//!   stiction tolerance 1e-4 m/s) instead of the law's stick spring, with the
//!   same coefficients (Drake's combination rule undone).
//!
//! Refused (with the reason): the DX-117 model (its armature, gear friction
//! and backlash hinge are not in this plant), a fixed torso, friction strips,
//! the engines' native contact. No link other than the soles touches the
//! ground in Drake: its falls are the torso's tilt only.

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use biped_model::{Robot, Side};
use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde_json::{Value, json};

use super::{Drive, Engine, JointState, Start};
use crate::config::SimConfig;
use crate::contact::ContactPoint;
use crate::trace::TraceStep;
use crate::{ServoModel, SimError};

/// The pydrake release the engine is written for.
pub const DRAKE_VERSION: &str = "1.51.1";

/// The engine's Python side.
pub const ENGINE_PY: &str = include_str!("../../../tools/drake/engine.py");

/// Which Drake plant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum DrakePlant {
    /// Continuous time, error-controlled integration (RK3): the reference.
    Continuous,
    /// A discrete plant at the loop's `dt`.
    Discrete,
}

impl DrakePlant {
    fn key(self) -> &'static str {
        match self {
            Self::Continuous => "continuous",
            Self::Discrete => "discrete",
        }
    }
}

/// How to run Drake.
#[derive(Clone, Debug, PartialEq)]
pub struct DrakeSettings {
    /// The plant.
    pub plant: DrakePlant,
    /// The continuous integrator's accuracy (Drake's `SimulatorConfig::accuracy`).
    pub accuracy: f64,
    /// The discrete plant's SAP near-rigid threshold (Drake's
    /// `MultibodyPlantConfig::sap_near_rigid_threshold`, default there 1): 0 keeps
    /// every contact at the law's stiffness, however stiff for the step (issue 21).
    pub sap_near_rigid_threshold: f64,
    /// The Python interpreter with pydrake ([`drake_python`]).
    pub python: String,
}

impl Default for DrakeSettings {
    fn default() -> Self {
        Self { plant: DrakePlant::Continuous, accuracy: 1e-4, sap_near_rigid_threshold: 0.0, python: drake_python() }
    }
}

/// The interpreter with pydrake: `BIPED_DRAKE_PYTHON`, else the one
/// `.ci/install-drake.sh` makes (`~/.cache/biped-testbed/drake-1.51.1/bin/python`).
pub fn drake_python() -> String {
    if let Ok(p) = std::env::var("BIPED_DRAKE_PYTHON") {
        return p;
    }
    let cache = std::env::var("XDG_CACHE_HOME")
        .map(std::path::PathBuf::from)
        .or_else(|_| std::env::var("HOME").map(|h| std::path::Path::new(&h).join(".cache")))
        .unwrap_or_else(|_| std::path::PathBuf::from(".cache"));
    cache.join(format!("biped-testbed/drake-{DRAKE_VERSION}/bin/python")).display().to_string()
}

/// Whether `python` imports pydrake (`Err` says how to get it).
pub fn drake_available(python: &str) -> Result<(), String> {
    let ok = Command::new(python)
        .args(["-c", "import pydrake.all"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if ok {
        Ok(())
    } else {
        Err(format!(
            "Drake is not installed for `{python}`: run `bash .ci/install-drake.sh` (pip install drake=={DRAKE_VERSION} \
             into a venv of its own) and set BIPED_DRAKE_PYTHON to the interpreter it prints"
        ))
    }
}

fn refused(reason: String) -> SimError {
    SimError::Engine { engine: "drake", reason }
}

/// Whether Drake's plant can run `cfg`, without starting it: the ideal servo,
/// a floating torso, the stated sole contact law, one ground friction; else
/// the reason (a many-runs command checks its base scenario with it before
/// any work).
pub fn check_supported(cfg: &SimConfig) -> Result<(), SimError> {
    if !matches!(cfg.physical.servo, ServoModel::Ideal(_)) {
        return Err(refused(
            "the ideal servo only ([servo] model = \"ideal\"): the DX-117's armature, gear friction and backlash hinge are not in the Drake plant"
                .into(),
        ));
    }
    if !matches!(cfg.physical.base, crate::Base::Floating) {
        return Err(refused("a floating torso only (a walk)".into()));
    }
    if cfg.physical.contact.law().is_none() {
        return Err(refused("the stated sole contact law only ([contact] law = \"hunt-crossley\")".into()));
    }
    if !cfg.physical.ground_regions.is_empty() {
        return Err(refused("one friction for the whole ground (no friction strips)".into()));
    }
    Ok(())
}

/// The Drake child process holding the robot.
pub struct DrakeEngine {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
    state: Value,
    drives: [Drive; 12],
    torso_force: Vector3<f64>,
    total_mass_kg: f64,
    /// Wall time of the Python side's steps (s).
    pub drake_wall_s: f64,
}

fn pose_json(x: &Isometry3<f64>) -> Value {
    let t = x.translation.vector;
    let q = x.rotation.quaternion();
    json!({"xyz": [t.x, t.y, t.z], "quat_wxyz": [q.w, q.i, q.j, q.k]})
}

fn matrix_json(m: &nalgebra::Matrix3<f64>) -> Value {
    json!([[m[(0, 0)], m[(0, 1)], m[(0, 2)]], [m[(1, 0)], m[(1, 1)], m[(1, 2)]], [m[(2, 0)], m[(2, 1)], m[(2, 2)]]])
}

/// Drake's friction for one side of a pair whose other side (the floor) has
/// `floor`: its combination `2 a b / (a + b)` then gives `target` (`<= floor`).
fn side_friction(target: f64, floor: f64) -> f64 {
    if target <= 0.0 { 0.0 } else { target * floor / (2.0 * floor - target) }
}

impl DrakeEngine {
    /// The robot of `cfg` in Drake at `start`, or the reason Drake cannot run it.
    pub fn new(robot: &Robot, cfg: &SimConfig, start: &Start, settings: &DrakeSettings) -> Result<Self, SimError> {
        check_supported(cfg)?;
        if !matches!(start.base, crate::Base::Floating) {
            return Err(refused("a floating torso only (a walk)".into()));
        }
        let Some(law) = cfg.physical.contact.law() else {
            return Err(refused("the stated sole contact law only ([contact] law = \"hunt-crossley\")".into()));
        };
        drake_available(&settings.python).map_err(refused)?;
        let g = cfg.world_config().gravity_m_per_s2;
        let mu = cfg.physical.friction;
        let legs: Vec<Value> = Side::BOTH
            .iter()
            .map(|&side| {
                let leg = robot.leg(side);
                // In chain order (torso to foot), each with its role.
                let links: Vec<Value> = leg
                    .chain
                    .iter()
                    .map(|&k| {
                        let (l, j) = (&leg.links[k], &leg.joints[k]);
                        let mut joint = pose_json(&j.parent_from_joint);
                        let o = joint.as_object_mut().expect("an object");
                        o.insert("name".into(), json!(j.name));
                        o.insert("axis".into(), json!([j.axis.x, j.axis.y, j.axis.z]));
                        o.insert("lower".into(), json!(j.lower));
                        o.insert("upper".into(), json!(j.upper));
                        json!({"name": l.name, "role": k, "mass_kg": l.mass, "com": [l.com.x, l.com.y, l.com.z],
                               "inertia": matrix_json(&l.inertia), "joint": joint})
                    })
                    .collect();
                let s = &leg.sole;
                let mut sole = pose_json(&leg.ankle_from_foot);
                let o = sole.as_object_mut().expect("an object");
                o.insert("name".into(), json!(s.name));
                o.insert("mass_kg".into(), json!(s.mass));
                o.insert("com".into(), json!([s.com.x, s.com.y, s.com.z]));
                o.insert("inertia".into(), matrix_json(&s.inertia));
                o.insert("corners".into(), json!(leg.sole_corners.map(|c| [c.x, c.y, leg.sole_z])));
                let target = cfg.physical.sole_friction[side.index()].map_or(mu, |m| m.min(mu));
                json!({"links": links, "sole": sole, "friction": side_friction(target, mu)})
            })
            .collect();
        let t = &robot.torso;
        let scale = cfg.physical.torso_mass_scale;
        // Frames and units of the spec: SI; a joint's `xyz`/`quat_wxyz` is
        // parent_from_joint (parent link frame; the torso's is UKKS), a sole's is
        // ankle_from_foot; masses kg, `com` and `inertia` (about the COM) in the
        // link's own frame; corners in the foot (sole) frame; `start` is
        // world_from_torso (UKKS in the world) and the joint angles in rad.
        let spec = json!({"build": {
            "dt_s": cfg.solver.dt_s,
            "plant": settings.plant.key(),
            "accuracy": settings.accuracy,
            "sap_near_rigid_threshold": settings.sap_near_rigid_threshold,
            "gravity_m_per_s2": [g.x, g.y, g.z],
            "joint_limits": cfg.physical.joint_limits,
            "law": law,
            "ground_friction": mu,
            "torso": {"name": t.name, "mass_kg": t.mass * scale, "com": [t.com.x, t.com.y, t.com.z],
                      "inertia": matrix_json(&(t.inertia * scale))},
            "legs": legs,
            "gains": start.motors.iter().flatten().map(|m| [m.kp_nm_per_rad, m.kd_nm_s_per_rad, m.max_torque_nm]).collect::<Vec<_>>(),
            "start": {
                "xyz": pose_json(&start.world_from_torso)["xyz"],
                "quat_wxyz": pose_json(&start.world_from_torso)["quat_wxyz"],
                "q": start.q.iter().flat_map(|l| l.iter().copied()).collect::<Vec<f64>>(),
            },
        }});
        let mut child = Command::new(&settings.python)
            .args(["-c", ENGINE_PY])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| refused(format!("cannot start `{}`: {e}", settings.python)))?;
        let stdin = child.stdin.take().expect("piped");
        let stdout = BufReader::new(child.stdout.take().expect("piped"));
        let mut engine = Self {
            child,
            stdin,
            stdout,
            state: Value::Null,
            drives: [Drive::OFF; 12],
            torso_force: Vector3::zeros(),
            total_mass_kg: 0.0,
            drake_wall_s: 0.0,
        };
        let reply = engine.request(&spec)?;
        engine.total_mass_kg = reply["mass_kg"].as_f64().unwrap_or(f64::NAN);
        engine.state = reply["state"].clone();
        Ok(engine)
    }

    fn request(&mut self, msg: &Value) -> Result<Value, SimError> {
        let gone = |e: std::io::Error| refused(format!("the Drake process: {e}"));
        writeln!(self.stdin, "{msg}").map_err(gone)?;
        self.stdin.flush().map_err(gone)?;
        let mut line = String::new();
        self.stdout.read_line(&mut line).map_err(gone)?;
        if line.is_empty() {
            return Err(refused("the Drake process ended (its error is above)".into()));
        }
        let reply: Value =
            serde_json::from_str(&line).map_err(|e| refused(format!("unreadable reply `{}`: {e}", line.trim())))?;
        if reply["ok"] != true {
            return Err(refused(reply["error"].as_str().unwrap_or("an error without a message").to_string()));
        }
        Ok(reply)
    }

    /// The torques Drake's drive applies to the twelve joints at each of
    /// `states` (`[targets, velocities, q, qd]`, 12 each, flat), with the
    /// built gains: for the test that it is [`Drive`]'s law. Moves the robot:
    /// not for a run.
    pub fn drake_drive_torques(&mut self, states: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, SimError> {
        let reply = self.request(&json!({ "check_law": states }))?;
        Ok(reply["torques"]
            .as_array()
            .map(|a| {
                a.iter()
                    .map(|t| t.as_array().map(|t| t.iter().filter_map(Value::as_f64).collect()).unwrap_or_default())
                    .collect()
            })
            .unwrap_or_default())
    }

    fn numbers(&self, key: &str) -> Vec<f64> {
        self.state[key].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default()
    }

    fn pose(v: &Value) -> Isometry3<f64> {
        let x: Vec<f64> = v.as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
        if x.len() != 7 {
            return Isometry3::identity();
        }
        Isometry3::from_parts(
            Translation3::new(x[0], x[1], x[2]),
            UnitQuaternion::from_quaternion(Quaternion::new(x[3], x[4], x[5], x[6])),
        )
    }
}

impl Drop for DrakeEngine {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Engine for DrakeEngine {
    fn name(&self) -> &'static str {
        "drake"
    }

    fn joints(&self) -> Result<JointState, SimError> {
        let (q, qd) = (self.numbers("q"), self.numbers("qd"));
        if q.len() != 12 || qd.len() != 12 {
            return Err(refused(format!("a state of {} / {} joints, not 12", q.len(), qd.len())));
        }
        let mut j = JointState::default();
        j.q_motor_rad.copy_from_slice(&q);
        j.q_link_rad.copy_from_slice(&q);
        j.qd_motor_rad_per_s.copy_from_slice(&qd);
        j.qd_link_rad_per_s.copy_from_slice(&qd);
        Ok(j)
    }

    fn set_drives(&mut self, drives: &[Drive; 12]) -> Result<(), SimError> {
        self.drives = *drives;
        Ok(())
    }

    fn set_torso_force(&mut self, force_in_world: &Vector3<f64>) -> Result<(), SimError> {
        self.torso_force = *force_in_world;
        Ok(())
    }

    fn native_sole_law(&self) -> bool {
        true
    }

    fn foot_poses(&self) -> Result<[Isometry3<f64>; 2], SimError> {
        let feet = &self.state["feet"];
        Ok([Self::pose(&feet[0]), Self::pose(&feet[1])])
    }

    fn set_foot_forces(&mut self, _: &[Vec<ContactPoint>; 2]) -> Result<(), SimError> {
        Err(refused("Drake realises the sole law itself".into()))
    }

    fn step(&mut self) -> Result<(), SimError> {
        let drives: Vec<[f64; 5]> = self
            .drives
            .iter()
            .map(|d| [d.kp_nm_per_rad, d.kd_nm_s_per_rad, d.target_rad, d.velocity_rad_per_s, d.max_torque_nm])
            .collect();
        let f = self.torso_force;
        let reply = self.request(&json!({"step": {"drives": drives, "torso_force": [f.x, f.y, f.z]}}))?;
        self.drake_wall_s += reply["wall_s"].as_f64().unwrap_or(0.0);
        self.state = reply["state"].clone();
        Ok(())
    }

    fn measure(&mut self, joints: &JointState, _soles: Option<[Vec<ContactPoint>; 2]>) -> Result<TraceStep, SimError> {
        let [left, right] = self.foot_poses()?;
        let contacts = |k: usize| -> Vec<ContactPoint> {
            self.state["contacts"][k]
                .as_array()
                .map(|a| {
                    a.iter()
                        .filter_map(|c| {
                            let x: Vec<f64> = c.as_array()?.iter().filter_map(Value::as_f64).collect();
                            let f = Vector3::new(x[3], x[4], x[5]);
                            let n = Vector3::z();
                            Some(ContactPoint {
                                point_in_world: Point3::new(x[0], x[1], x[2]),
                                normal_in_world: n,
                                normal_force_n: f.dot(&n).max(0.0),
                                friction_force_in_world: f - n * f.dot(&n),
                            })
                        })
                        .collect()
                })
                .unwrap_or_default()
        };
        let com = self.numbers("com");
        let com = Point3::new(com[0], com[1], com[2]);
        let torso = Self::pose(&self.state["torso"]);
        Ok(TraceStep::measured(torso, com, [(left, contacts(0)), (right, contacts(1))], joints, None))
    }

    fn total_mass_kg(&self) -> f64 {
        self.total_mass_kg
    }

    fn solver_iterations(&self) -> usize {
        1
    }

    fn rejudgeable(&self) -> bool {
        false
    }
}
