//! A stored run: what an engine measured after every physics step, before any
//! verdict. The stepping ([`crate::step`], rapier; or another engine writing
//! the same file) produces a [`Trace`]; the monitors ([`crate::monitors`])
//! judge it. A threshold can therefore change without stepping again
//! (`biped simulate --rejudge DIR`).
//!
//! Frames: every pose is in the world (Z up, the flat ground at z = 0).
//! `torso` is `world_from_ukks` (the torso frame UKKS), a foot's pose is
//! `world_from_foot` (the sole link: the force-sensor point on the sole).
//!
//! # File format (`trace.csv`)
//!
//! Line 1 is `# ` followed by the [`TraceMeta`] as one line of JSON; line 2 is
//! the CSV header, then one row per step, `steps[0]` being the state before the
//! first step. SI units (m, rad, N, N m, s); floats are written in their
//! shortest round-trip form, so a run read back judges exactly as in memory.
//! Columns ([`columns`]): `t_s`, the torso pose `torso_{x,y,z,qw,qx,qy,qz}`,
//! the whole-robot COM `com_{x,y,z}`, the whole-robot centre of pressure
//! `cop_{x,y,z}` (empty when nothing touches), then per foot `l`/`r`:
//! `foot_l_{x,y,z,qw,qx,qy,qz}`, `fn_l_n` (normal force), `ft_l_n` (friction
//! force magnitude), `cop_l_{x,y,z}` and `contacts_l` (the contact points,
//! `x y z` triples separated by `;`); then per joint `j` 0..12 (left leg then
//! right, thesis order): `q_j`, `qd_j`, `target_j`, `goal_j`, `setpoint_j`,
//! `tau_j`, `sat_j` (0/1), `headroom_j` (N m to the torque-speed envelope),
//! `vlim_j` (0/1: the motor at 90 % of its speed limit or more); `touching` and
//! `touching_n` (the most loaded non-sole link on the ground and its normal
//! force, or empty); then the controller's columns.
//!
//! The metadata carries [`TRACE_FORMAT`]; a file of another format is refused
//! with what to do (re-run it).

use std::io::{BufRead, Write};

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion};

use crate::SimError;
use crate::servo::ServoModel;
use crate::trajectory::Joints12;

/// The trace file format this build writes and reads (`trace_format` in the
/// metadata): 2 added the servo envelope columns and the link-touch force.
pub const TRACE_FORMAT: u32 = 2;

/// A non-sole link on the ground after a step: the most loaded one.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkTouch {
    /// The link's URDF name.
    pub link: String,
    /// The total normal force of its ground contacts (N, >= 0).
    pub normal_force_n: f64,
}

/// One foot after one step.
#[derive(Clone, Debug, PartialEq)]
pub struct FootMeasure {
    /// The foot frame (sole link) in the world.
    pub world_from_foot: Isometry3<f64>,
    /// Total normal force from the ground (N).
    pub normal_force_n: f64,
    /// Magnitude of the total friction force (N).
    pub tangential_force_n: f64,
    /// Centre of pressure of its ground contacts (world, m), if loaded.
    pub cop_in_world: Option<Point3<f64>>,
    /// Its contact points with the ground (world, m): drawing only, no verdict uses them.
    pub contact_points_in_world: Vec<Point3<f64>>,
}

/// The robot after one step.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceStep {
    /// Torso (UKKS) in the world.
    pub torso: Isometry3<f64>,
    /// Whole-robot centre of mass (world, m).
    pub com_in_world: Point3<f64>,
    /// Centre of pressure of all the feet's ground contacts (world, m).
    pub cop_in_world: Option<Point3<f64>>,
    /// Left and right foot.
    pub feet: [FootMeasure; 2],
    /// Joint angles (rad).
    pub q_rad: Joints12,
    /// Joint velocities (rad/s).
    pub qd_rad_per_s: Joints12,
    /// The plan's joint angles at this step (rad): tracking is judged against these.
    pub q_target_rad: Joints12,
    /// The goal each servo holds (rad as a joint angle).
    pub q_goal_rad: Joints12,
    /// Each servo's internal set point (rad as a joint angle).
    pub q_set_point_rad: Joints12,
    /// Servo torques on the joints (N m).
    pub torque_nm: Joints12,
    /// Each servo's drive at its limit in the step.
    pub saturated: [bool; 12],
    /// Each servo's headroom to its torque-speed envelope (N m; 0 = on it).
    pub headroom_nm: Joints12,
    /// Each servo's motor side at >= 90 % of its speed limit (DX-117; never for the ideal servo).
    pub speed_limited: [bool; 12],
    /// The most loaded non-sole link in contact with the ground, if any.
    pub touching: Option<LinkTouch>,
    /// The controller's last period at this step (held until the next):
    /// sensor readings, estimate, correction; `None` without sensors (ideal servo).
    pub control: Option<std::sync::Arc<crate::control::ControlSample>>,
}

impl FootMeasure {
    /// A foot's measurement from its frame in the world and its ground
    /// contacts of the last step, whatever engine found them.
    pub fn from_contacts(world_from_foot: Isometry3<f64>, contacts: &[crate::ContactPoint]) -> Self {
        let up = nalgebra::Vector3::z();
        let total = crate::total_force_in_world(contacts);
        FootMeasure {
            world_from_foot,
            normal_force_n: contacts.iter().map(|c| c.normal_force_n).sum(),
            tangential_force_n: (total - up * total.dot(&up)).norm(),
            cop_in_world: crate::center_of_pressure(contacts),
            contact_points_in_world: contacts.iter().map(|c| c.point_in_world).collect(),
        }
    }
}

impl TraceStep {
    /// The measured part of a step, as every engine measures it: the torso
    /// (UKKS in the world), the whole-robot centre of mass (world, m), each
    /// foot's frame (world) and ground contacts (left, right), the joints,
    /// and a non-sole link on the ground. The servo columns are zero, for the
    /// loop to fill.
    pub fn measured(
        torso: Isometry3<f64>,
        com_in_world: Point3<f64>,
        feet: [(Isometry3<f64>, Vec<crate::ContactPoint>); 2],
        joints: &crate::JointState,
        touching: Option<LinkTouch>,
    ) -> Self {
        let all: Vec<crate::ContactPoint> = feet.iter().flat_map(|(_, c)| c.iter().cloned()).collect();
        TraceStep {
            torso,
            com_in_world,
            cop_in_world: crate::center_of_pressure(&all),
            feet: feet.map(|(pose, contacts)| FootMeasure::from_contacts(pose, &contacts)),
            q_rad: joints.q_link_rad,
            qd_rad_per_s: joints.qd_link_rad_per_s,
            q_target_rad: [0.0; 12],
            q_goal_rad: [0.0; 12],
            q_set_point_rad: [0.0; 12],
            torque_nm: [0.0; 12],
            saturated: [false; 12],
            headroom_nm: [0.0; 12],
            speed_limited: [false; 12],
            touching,
            control: None,
        }
    }
}

/// What a run is, besides its steps.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TraceMeta {
    /// The engine that stepped it (`rapier`, `mujoco`).
    pub engine: String,
    /// Physics step (s).
    pub dt_s: f64,
    /// Walk time of `steps[0]` (s): negative, the settle's length before the plan's start.
    pub t_begin_s: f64,
    /// Steps of the settle, the walk and the hold the protocol asked for.
    pub settle_steps: u64,
    /// Steps of the walk.
    pub walk_steps: u64,
    /// Steps of the hold.
    pub hold_steps: u64,
    /// The torso was fixed in the air (no ground: only tracking and torque mean anything).
    pub fixed_torso: bool,
    /// Simulated robot mass (kg).
    pub mass_kg: f64,
    /// The trace file format ([`TRACE_FORMAT`]).
    pub trace_format: u32,
    /// The stepping stopped at a torso tilt beyond this (rad)
    /// ([`crate::Protocol::stop_tilt_rad`]): a fall criterion looser than this
    /// cannot be judged.
    pub stop_tilt_rad: f64,
    /// The stepping stopped at a non-sole link on the ground with more than
    /// this normal force (N) ([`crate::Protocol::stop_link_touch_n`]): a
    /// link-touch criterion above it cannot be judged.
    pub stop_link_touch_n: f64,
    /// The physics blew up: walk time (s) and message.
    pub failure: Option<(f64, String)>,
    /// URDF joint names in the order of the joint columns.
    pub joint_names: Vec<String>,
    /// The actuator model, as stepped.
    pub servo: ServoModel,
    /// Per joint: the servo's largest torque at standstill (N m), the
    /// envelope's top ([`crate::JointServoReport::torque_limit_nm`]).
    pub servo_torque_limit_nm: Vec<f64>,
    /// Solver iterations (substeps) per step.
    pub solver_iterations: usize,
    /// Wall-clock time of the stepping (s): the only non-deterministic field.
    pub wall_time_s: f64,
    /// A fingerprint of the plan the run executed ([`plan_fingerprint`]): a
    /// stored run is judged only against the same plan.
    pub plan_fingerprint: String,
    /// A fingerprint of what was stepped ([`setup_fingerprint`]: the physical
    /// robot, the configuration but its criteria, the command stream); empty
    /// when the engine did not record one. `biped simulate --rejudge` refuses a
    /// run whose setup differs from the scenario and flags given.
    #[serde(default)]
    pub setup_fingerprint: String,
    /// Who commanded the servos: `open-loop`, `stabiliser`, `external`.
    #[serde(default = "open_loop")]
    pub controller: String,
    /// The controller failed and the stepping stopped there: walk time (s) and
    /// message ([`SimError::Controller`]); the steps before it are whole.
    #[serde(default)]
    pub controller_error: Option<(f64, String)>,
}

fn open_loop() -> String {
    "open-loop".into()
}

/// A stored run: its metadata and the state after every step.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// Engine, protocol, what the stepping knew.
    pub meta: TraceMeta,
    /// `steps[n]`: the state after `n` steps (`steps[0]`: the start).
    pub steps: Vec<TraceStep>,
}

impl Trace {
    /// Walk time after `n` steps (s).
    pub fn time_of(&self, n: usize) -> f64 {
        self.meta.t_begin_s + n as f64 * self.meta.dt_s
    }
}

/// FNV-1a over bytes.
fn fnv1a(bytes: impl IntoIterator<Item = u8>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// A fingerprint of what a run steps: FNV-1a over the exact (`Debug`, which
/// prints floats round-trip) description of the physical robot, the
/// configuration with its judging criteria zeroed (they may change on a
/// re-judge; the stop tilt is checked on its own), and the servo command stream.
pub fn setup_fingerprint(
    robot: &biped_model::Robot,
    cfg: &crate::SimConfig,
    stream: Option<&crate::ServoStream>,
) -> String {
    let mut cfg = crate::SimConfig { criteria: crate::Criteria::default(), ..cfg.clone() };
    // The stop is checked on its own (Criteria::judgeable), so a run stepped
    // to a stricter stop re-judges with the flags it was made with.
    let stop = crate::Protocol::default();
    (cfg.protocol.stop_tilt_rad, cfg.protocol.stop_link_touch_n) = (stop.stop_tilt_rad, stop.stop_link_touch_n);
    format!("{:016x}", fnv1a(format!("{robot:?}|{cfg:?}|{stream:?}").into_bytes()))
}

/// A fingerprint of a plan: FNV-1a over its sample times and joint angles (bit
/// patterns), hex. Not cryptographic; it catches judging a run against another gait.
pub fn plan_fingerprint(plan: &biped_gait::Plan) -> String {
    let mut bytes = Vec::new();
    let mut eat = |x: f64| bytes.extend(x.to_bits().to_le_bytes());
    for s in &plan.samples {
        eat(s.t_s);
        for leg in &s.legs {
            for &q in leg.q.iter() {
                eat(q);
            }
        }
    }
    format!("{:016x}", fnv1a(bytes))
}

const FOOT: [&str; 2] = ["l", "r"];
const JOINT_FIELDS: [&str; 9] = ["q", "qd", "target", "goal", "setpoint", "tau", "sat", "headroom", "vlim"];

/// The CSV header of a trace file.
pub fn columns() -> Vec<String> {
    let mut c: Vec<String> = vec!["t_s".into()];
    let pose = |p: &str| ["x", "y", "z", "qw", "qx", "qy", "qz"].map(|a| format!("{p}_{a}"));
    c.extend(pose("torso"));
    c.extend(["com_x", "com_y", "com_z", "cop_x", "cop_y", "cop_z"].map(String::from));
    for f in FOOT {
        c.extend(pose(&format!("foot_{f}")));
        c.push(format!("fn_{f}_n"));
        c.push(format!("ft_{f}_n"));
        c.extend(["x", "y", "z"].map(|a| format!("cop_{f}_{a}")));
        c.push(format!("contacts_{f}"));
    }
    for j in 0..12 {
        c.extend(JOINT_FIELDS.map(|f| format!("{f}_{j}")));
    }
    c.push("touching".into());
    c.push("touching_n".into());
    c.extend(control_columns());
    c
}

/// The controller's columns (held from its last period; empty without sensors).
fn control_columns() -> Vec<String> {
    let mut c: Vec<String> = vec!["ctl_t_s".into()];
    for f in FOOT {
        c.extend([format!("sense_fz_{f}_n"), format!("sense_mx_{f}_nm"), format!("sense_my_{f}_nm")]);
    }
    c.extend(
        ["gyro_x_rad_s", "gyro_y_rad_s", "gyro_z_rad_s", "accel_x_m_s2", "accel_y_m_s2", "accel_z_m_s2"]
            .map(String::from),
    );
    c.extend(["est_roll_rad", "est_pitch_rad"].map(String::from));
    for j in 0..12 {
        c.extend([
            format!("present_pos_{j}"),
            format!("present_speed_{j}"),
            format!("present_load_{j}"),
            format!("corr_{j}_rad"),
        ]);
    }
    c
}

fn control_cells(c: Option<&crate::control::ControlSample>, row: &mut Vec<String>) {
    let Some(c) = c else {
        row.extend(std::iter::repeat_n(String::new(), control_columns().len()));
        return;
    };
    let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    row.push(c.t_s.to_string());
    for f in &c.sensors.feet {
        row.extend([f.force_n, f.moment_x_nm, f.moment_y_nm].map(|v| v.to_string()));
    }
    row.extend(c.sensors.gyro_rad_per_s.map(|v| v.to_string()));
    row.extend(c.sensors.accel_m_per_s2.map(|v| v.to_string()));
    row.push(opt(c.estimate.tilt_roll_rad));
    row.push(opt(c.estimate.tilt_pitch_rad));
    for j in 0..12 {
        let s = &c.sensors.servos[j];
        row.extend([s.position.to_string(), s.speed.to_string(), s.load.to_string(), c.correction_rad[j].to_string()]);
    }
}

fn io_error(path: &str, e: impl std::fmt::Display) -> SimError {
    SimError::Io { path: path.to_string(), message: e.to_string() }
}

/// Writes `trace` to `out` in the format of the module docs.
pub fn write_trace(trace: &Trace, mut out: impl Write, path: &str) -> Result<(), SimError> {
    let meta = serde_json::to_string(&trace.meta).map_err(|e| io_error(path, e))?;
    writeln!(out, "# {meta}").map_err(|e| io_error(path, e))?;
    let mut w = csv::Writer::from_writer(out);
    w.write_record(columns()).map_err(|e| io_error(path, e))?;
    let mut row: Vec<String> = Vec::with_capacity(columns().len());
    let opt = |p: Option<Point3<f64>>| -> [String; 3] {
        p.map_or_else(|| [String::new(), String::new(), String::new()], |p| [p.x, p.y, p.z].map(|v| v.to_string()))
    };
    let pose = |iso: &Isometry3<f64>| -> [String; 7] {
        let t = iso.translation.vector;
        let q = iso.rotation.quaternion();
        [t.x, t.y, t.z, q.w, q.i, q.j, q.k].map(|v| v.to_string())
    };
    for (n, s) in trace.steps.iter().enumerate() {
        row.clear();
        row.push(trace.time_of(n).to_string());
        row.extend(pose(&s.torso));
        row.extend([s.com_in_world.x, s.com_in_world.y, s.com_in_world.z].map(|v| v.to_string()));
        row.extend(opt(s.cop_in_world));
        for f in &s.feet {
            row.extend(pose(&f.world_from_foot));
            row.push(f.normal_force_n.to_string());
            row.push(f.tangential_force_n.to_string());
            row.extend(opt(f.cop_in_world));
            row.push(
                f.contact_points_in_world
                    .iter()
                    .map(|p| format!("{} {} {}", p.x, p.y, p.z))
                    .collect::<Vec<_>>()
                    .join(";"),
            );
        }
        for j in 0..12 {
            row.extend(
                [
                    s.q_rad[j],
                    s.qd_rad_per_s[j],
                    s.q_target_rad[j],
                    s.q_goal_rad[j],
                    s.q_set_point_rad[j],
                    s.torque_nm[j],
                ]
                .map(|v| v.to_string()),
            );
            row.push(u8::from(s.saturated[j]).to_string());
            row.push(s.headroom_nm[j].to_string());
            row.push(u8::from(s.speed_limited[j]).to_string());
        }
        match &s.touching {
            Some(t) => row.extend([t.link.clone(), t.normal_force_n.to_string()]),
            None => row.extend([String::new(), String::new()]),
        }
        control_cells(s.control.as_deref(), &mut row);
        w.write_record(&row).map_err(|e| io_error(path, e))?;
    }
    w.flush().map_err(|e| io_error(path, e))?;
    Ok(())
}

/// Reads a trace written by [`write_trace`] (or by another engine in the same
/// format). `file` names it in errors.
pub fn read_trace(mut input: impl BufRead, file: &str) -> Result<Trace, SimError> {
    let bad = |line: u64, reason: String| SimError::InvalidTrace { file: file.to_string(), line, reason };
    let mut first = String::new();
    input.read_line(&mut first).map_err(|e| bad(1, e.to_string()))?;
    let json = first
        .trim_end()
        .strip_prefix("# ")
        .ok_or_else(|| bad(1, "expected `# ` and the run's metadata as JSON on the first line".into()))?;
    let format = serde_json::from_str::<serde_json::Value>(json)
        .map_err(|e| bad(1, format!("metadata: {e}")))?
        .get("trace_format")
        .and_then(serde_json::Value::as_u64)
        .unwrap_or(1);
    if format != u64::from(TRACE_FORMAT) {
        return Err(bad(
            1,
            format!(
                "trace_format {format}: this build reads format {TRACE_FORMAT} (written by another version of biped); \
                 run the scenario again to get a trace it can judge"
            ),
        ));
    }
    let meta: TraceMeta = serde_json::from_str(json).map_err(|e| bad(1, format!("metadata: {e}")))?;
    if !(meta.dt_s.is_finite() && meta.dt_s > 0.0) {
        return Err(bad(1, format!("dt_s = {}: expected a positive step", meta.dt_s)));
    }
    if meta.joint_names.len() != 12 {
        return Err(bad(1, format!("joint_names has {} names: expected 12", meta.joint_names.len())));
    }
    let mut r = csv::ReaderBuilder::new().has_headers(true).from_reader(input);
    let header = r.headers().map_err(|e| bad(2, e.to_string()))?.clone();
    let expected = columns();
    if header.len() != expected.len() || header.iter().zip(&expected).any(|(a, b)| a != b) {
        let first_bad =
            header.iter().zip(&expected).position(|(a, b)| a != b).unwrap_or(header.len().min(expected.len()));
        return Err(bad(
            2,
            format!(
                "header: column {} is `{}`, expected `{}` ({} columns, expected {})",
                first_bad + 1,
                header.get(first_bad).unwrap_or(""),
                expected.get(first_bad).map_or("", String::as_str),
                header.len(),
                expected.len()
            ),
        ));
    }
    let mut steps = Vec::new();
    let mut last_control: Option<std::sync::Arc<crate::control::ControlSample>> = None;
    for (k, rec) in r.records().enumerate() {
        let line = k as u64 + 3;
        let rec = rec.map_err(|e| bad(line, e.to_string()))?;
        let cells: Vec<&str> = rec.iter().collect();
        let f = |c: usize| -> Result<f64, SimError> {
            let v: f64 = cells[c]
                .parse()
                .map_err(|_| bad(line, format!("{} = `{}`: expected a number", expected[c], cells[c])))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(bad(line, format!("{} = {v}: expected a finite number", expected[c])))
            }
        };
        let opt_point = |c: usize| -> Result<Option<Point3<f64>>, SimError> {
            if cells[c].is_empty() && cells[c + 1].is_empty() && cells[c + 2].is_empty() {
                Ok(None)
            } else {
                Ok(Some(Point3::new(f(c)?, f(c + 1)?, f(c + 2)?)))
            }
        };
        let pose = |c: usize| -> Result<Isometry3<f64>, SimError> {
            let q = Quaternion::new(f(c + 3)?, f(c + 4)?, f(c + 5)?, f(c + 6)?);
            if (q.norm() - 1.0).abs() > 1e-6 {
                return Err(bad(
                    line,
                    format!("{}..{}: quaternion of norm {}, expected 1", expected[c + 3], expected[c + 6], q.norm()),
                ));
            }
            Ok(Isometry3::from_parts(Translation3::new(f(c)?, f(c + 1)?, f(c + 2)?), UnitQuaternion::new_unchecked(q)))
        };
        let mut c = 1;
        let torso = pose(c)?;
        c += 7;
        let com_in_world = Point3::new(f(c)?, f(c + 1)?, f(c + 2)?);
        let cop_in_world = opt_point(c + 3)?;
        c += 6;
        let mut feet = Vec::with_capacity(2);
        for _ in FOOT {
            let world_from_foot = pose(c)?;
            let normal_force_n = f(c + 7)?;
            let tangential_force_n = f(c + 8)?;
            let cop = opt_point(c + 9)?;
            let points = cells[c + 12]
                .split(';')
                .filter(|p| !p.trim().is_empty())
                .map(|p| {
                    let v: Vec<f64> = p.split_whitespace().filter_map(|x| x.parse().ok()).collect();
                    if v.len() == 3 {
                        Ok(Point3::new(v[0], v[1], v[2]))
                    } else {
                        Err(bad(
                            line,
                            format!("{} = `{p}`: expected `x y z` triples separated by `;`", expected[c + 12]),
                        ))
                    }
                })
                .collect::<Result<Vec<_>, _>>()?;
            feet.push(FootMeasure {
                world_from_foot,
                normal_force_n,
                tangential_force_n,
                cop_in_world: cop,
                contact_points_in_world: points,
            });
            c += 13;
        }
        let mut j12 = [[0.0; 12]; 6];
        let mut saturated = [false; 12];
        let mut headroom_nm = [0.0; 12];
        let mut speed_limited = [false; 12];
        let flag = |c: usize| match cells[c] {
            "0" => Ok(false),
            "1" => Ok(true),
            v => Err(bad(line, format!("{} = `{v}`: expected 0 or 1", expected[c]))),
        };
        for j in 0..12 {
            for (k, arr) in j12.iter_mut().enumerate() {
                arr[j] = f(c + k)?;
            }
            saturated[j] = flag(c + 6)?;
            headroom_nm[j] = f(c + 7)?;
            speed_limited[j] = flag(c + 8)?;
            c += JOINT_FIELDS.len();
        }
        let touching = match (cells[c].is_empty(), cells[c + 1].is_empty()) {
            (true, true) => None,
            (false, false) => {
                let normal_force_n = f(c + 1)?;
                if normal_force_n < 0.0 {
                    return Err(bad(line, format!("touching_n = {normal_force_n}: expected a force >= 0 N")));
                }
                Some(LinkTouch { link: cells[c].to_string(), normal_force_n })
            }
            _ => {
                return Err(bad(
                    line,
                    format!(
                        "touching = `{}`, touching_n = `{}`: expected both (a link and its force) or neither",
                        cells[c],
                        cells[c + 1]
                    ),
                ));
            }
        };
        c += 2;
        let control = if cells[c].is_empty() {
            None
        } else {
            let t_s = f(c)?;
            match &last_control {
                Some(l) if l.t_s == t_s => Some(l.clone()),
                _ => {
                    let u16_at = |c: usize| -> Result<u16, SimError> {
                        cells[c].parse().map_err(|_| {
                            bad(line, format!("{} = `{}`: expected an integer in 0..=2047", expected[c], cells[c]))
                        })
                    };
                    let opt = |c: usize| -> Result<Option<f64>, SimError> {
                        if cells[c].is_empty() { Ok(None) } else { f(c).map(Some) }
                    };
                    let mut s = crate::control::ControlSample { t_s, ..Default::default() };
                    let mut k = c + 1;
                    for foot in &mut s.sensors.feet {
                        *foot = crate::sensors::FootReading {
                            force_n: f(k)?,
                            moment_x_nm: f(k + 1)?,
                            moment_y_nm: f(k + 2)?,
                        };
                        k += 3;
                    }
                    s.sensors.t_s = t_s;
                    s.sensors.gyro_rad_per_s = [f(k)?, f(k + 1)?, f(k + 2)?];
                    s.sensors.accel_m_per_s2 = [f(k + 3)?, f(k + 4)?, f(k + 5)?];
                    k += 6;
                    s.estimate = crate::control::Estimate { tilt_roll_rad: opt(k)?, tilt_pitch_rad: opt(k + 1)? };
                    k += 2;
                    for j in 0..12 {
                        s.sensors.servos[j] = crate::sensors::ServoReading {
                            position: u16_at(k)?,
                            speed: u16_at(k + 1)?,
                            load: u16_at(k + 2)?,
                        };
                        s.correction_rad[j] = f(k + 3)?;
                        k += 4;
                    }
                    let s = std::sync::Arc::new(s);
                    last_control = Some(s.clone());
                    Some(s)
                }
            }
        };
        let [q_rad, qd_rad_per_s, q_target_rad, q_goal_rad, q_set_point_rad, torque_nm] = j12;
        steps.push(TraceStep {
            torso,
            com_in_world,
            cop_in_world,
            feet: feet.try_into().expect("two feet"),
            q_rad,
            qd_rad_per_s,
            q_target_rad,
            q_goal_rad,
            q_set_point_rad,
            torque_nm,
            saturated,
            headroom_nm,
            speed_limited,
            touching,
            control,
        });
    }
    if steps.is_empty() {
        return Err(bad(0, "no steps: expected at least the start state".into()));
    }
    Ok(Trace { meta, steps })
}
