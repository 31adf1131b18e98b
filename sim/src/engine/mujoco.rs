//! MuJoCo behind [`Engine`] (feature `mujoco`), through the `mujoco-rs` crate
//! (7.0, MuJoCo 3.17.0, linked from `MUJOCO_DYNAMIC_LINK_DIR`;
//! `.ci/install-mujoco.sh` gets the library from the `mujoco` wheel).
//!
//! The robot is the MJCF of [`mjcf`](super::mjcf), built from the same
//! [`Robot`] as rapier's multibody. Per step the engine realises each joint's
//! [`Drive`] as rapier's implicit, clamped ForceBased motor does, on a general
//! actuator (gain `kp` on `ctrl`, affine bias `-kp q - kv qd`): with `h` the
//! step over which rapier solves the motor (its substep, `dt /
//! solver_iterations`) rapier's `tau = kp (qt - q_next) + kd (vt - qd_next)`,
//! `q_next = q + h qd_next`, is `kp (qt + (kd + kp h) vt / kp - q) - (kd + kp
//! h) qd_next`, which MuJoCo's `implicitfast` integrator solves implicitly in
//! the actuator's velocity bias. Where the law's torque at the present state
//! reaches the limit, the actuator gives the limit (constant) for the step;
//! rapier clamps its implicit solution, so the two are the same law away from
//! the limit. Back-EMF and viscous gear friction are the joint's `damping`,
//! Coulomb gear friction its `frictionloss`, the rotor inertia its `armature`
//! (in the MJCF).
//!
//! Measurements after each step: body poses and the centre of mass from
//! `mj_kinematics` on the new state; each sole's contacts of the step just
//! taken (`mj_contactForce`, contact frame -> world), as the [`ContactPoint`]s
//! rapier's measurement builds, so the centre of pressure is the same function.
//!
//! Blow-up check (the same limits as rapier's, [`crate::BlowUpLimits`]): a
//! non-finite state, MuJoCo's bad-acceleration warning, or a body beyond the
//! distance, speed or angular speed limit.
//!
//! `unsafe` is confined to this module: `mujoco-rs` marks the writes to a
//! model's actuator parameters unsafe (a model change could break sizes the
//! data relies on; gains and biases do not).
#![allow(unsafe_code)]

/// The bindings, for controlled experiments on models of their own (the tests'
/// box and pendulum).
pub use mujoco_rs;

use std::collections::HashMap;
use std::time::Instant;

use biped_model::Robot;
use mujoco_rs::prelude::{MjData, MjModel, MjtObjBase as MjtObj};
use mujoco_rs::wrappers::mj_data::MjtWarning;
use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::mjcf::model_xml;
pub use super::mjcf::{MjcfNames, MujocoSettings};
use super::{Drive, Engine, JointState, Start};
use crate::config::SimConfig;
use crate::contact::ContactPoint;
use crate::trace::{LinkTouch, TraceStep};
use crate::{Base, BlowUpLimits, SimError};

/// The MuJoCo release the bindings are generated for (the library linked must be it).
pub const MUJOCO_VERSION: &str = "3.17.0";

/// What MuJoCo measured of itself over a run (not deterministic: wall times).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MujocoStats {
    /// MuJoCo's version.
    pub mujoco_version: String,
    /// Physics steps taken.
    pub steps: u64,
    /// Wall time inside `mj_step` alone (s).
    pub mj_step_wall_s: f64,
    /// Per joint (left leg then right, thesis order): the largest |angle| of
    /// its backlash hinge over the run (rad; 0 without backlash): how far the
    /// stops at `+-b/2` let the play go.
    pub max_play_rad: Vec<f64>,
}

/// Addresses of the model's parts the engine reads and writes.
struct Index {
    motor_q: [usize; 12],
    motor_v: [usize; 12],
    play_q: [Option<usize>; 12],
    play_v: [Option<usize>; 12],
    actuator: [usize; 12],
    torso: usize,
    /// Foot geoms (sole first) and the sole body, per foot.
    foot_geoms: [Vec<usize>; 2],
    foot_body: [usize; 2],
    fall_geoms: HashMap<usize, String>,
    ground: Vec<usize>,
    /// Bodies of the whole-robot centre of mass, with their masses.
    com_bodies: Vec<(usize, f64)>,
}

/// A MuJoCo model and its data holding the robot.
pub struct MujocoEngine {
    data: MjData<Box<MjModel>>,
    idx: Index,
    total_mass_kg: f64,
    /// The step over which the drives are solved implicitly (s), 0 = explicit.
    h: f64,
    substeps: u32,
    dt: f64,
    limits: BlowUpLimits,
    stats: MujocoStats,
}

fn refused(reason: String) -> SimError {
    SimError::Engine { engine: "mujoco", reason }
}

impl MujocoEngine {
    /// The robot of `cfg` in MuJoCo at `start`.
    pub fn new(robot: &Robot, cfg: &SimConfig, start: &Start, settings: &MujocoSettings) -> Result<Self, SimError> {
        let floating = matches!(start.base, Base::Floating);
        let (xml, names) = model_xml(robot, cfg, settings, &start.world_from_torso);
        let model =
            MjModel::from_xml_string(&xml).map_err(|e| refused(format!("MuJoCo refused the generated model: {e}")))?;
        let id = |kind: MjtObj, name: &str| {
            model.name_to_id(kind, name).ok_or_else(|| refused(format!("`{name}` is not in the generated model")))
        };
        let jnt_q = model.jnt_qposadr();
        let jnt_v = model.jnt_dofadr();
        let mut idx = Index {
            motor_q: [0; 12],
            motor_v: [0; 12],
            play_q: [None; 12],
            play_v: [None; 12],
            actuator: [0; 12],
            torso: id(MjtObj::mjOBJ_BODY, &names.torso_body)?,
            foot_geoms: [Vec::new(), Vec::new()],
            foot_body: [0; 2],
            fall_geoms: HashMap::new(),
            ground: Vec::new(),
            com_bodies: Vec::new(),
        };
        for (i, (motor, play, act)) in names.joints.iter().enumerate() {
            let j = id(MjtObj::mjOBJ_JOINT, motor)?;
            idx.motor_q[i] = jnt_q[j] as usize;
            idx.motor_v[i] = jnt_v[j] as usize;
            if let Some(p) = play {
                let j = id(MjtObj::mjOBJ_JOINT, p)?;
                idx.play_q[i] = Some(jnt_q[j] as usize);
                idx.play_v[i] = Some(jnt_v[j] as usize);
            }
            idx.actuator[i] = id(MjtObj::mjOBJ_ACTUATOR, act)?;
        }
        for (k, (geoms, body)) in names.feet.iter().enumerate() {
            idx.foot_geoms[k] = geoms.iter().map(|g| id(MjtObj::mjOBJ_GEOM, g)).collect::<Result<_, _>>()?;
            idx.foot_body[k] = id(MjtObj::mjOBJ_BODY, body)?;
        }
        for (g, link) in &names.fall_geoms {
            idx.fall_geoms.insert(id(MjtObj::mjOBJ_GEOM, g)?, link.clone());
        }
        idx.ground = names.ground_geoms.iter().map(|g| id(MjtObj::mjOBJ_GEOM, g)).collect::<Result<_, _>>()?;
        let masses = model.body_mass();
        for b in &names.com_bodies {
            let b = id(MjtObj::mjOBJ_BODY, b)?;
            idx.com_bodies.push((b, masses[b]));
        }
        let total_mass_kg = idx.com_bodies.iter().map(|&(_, m)| m).sum();
        // The free joint's address, for a floating torso (a fixed one is placed by the MJCF).
        let root_q = floating.then(|| jnt_q[model.body_jntadr()[idx.torso] as usize] as usize);

        let mut data = MjData::new(Box::new(model));
        {
            let qpos = data.qpos_mut();
            let t = start.world_from_torso.translation.vector;
            let r = start.world_from_torso.rotation.quaternion();
            if let Some(root_q) = root_q {
                qpos[root_q..root_q + 7].copy_from_slice(&[t.x, t.y, t.z, r.w, r.i, r.j, r.k]);
            }
            for i in 0..12 {
                qpos[idx.motor_q[i]] = start.q[i / 6][i % 6];
            }
        }
        data.forward();
        let h = if settings.explicit_drive { 0.0 } else { cfg.solver.dt_s / cfg.solver.solver_iterations as f64 };
        Ok(Self {
            data,
            idx,
            total_mass_kg,
            h,
            substeps: settings.substeps(),
            dt: cfg.solver.dt_s,
            limits: cfg.solver.limits.clone(),
            stats: MujocoStats {
                mujoco_version: MUJOCO_VERSION.into(),
                max_play_rad: vec![0.0; 12],
                ..MujocoStats::default()
            },
        })
    }

    /// What MuJoCo measured of itself so far.
    pub fn stats(&self) -> MujocoStats {
        self.stats.clone()
    }

    fn pose(&self, body: usize) -> Isometry3<f64> {
        let p = self.data.xpos()[body];
        let q = self.data.xquat()[body];
        Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
        )
    }

    fn blow_up(&self) -> Option<SimError> {
        let step = self.stats.steps;
        let time_s = step as f64 * self.dt;
        let non_finite = |quantity| SimError::NonFinite { body: "MuJoCo state".into(), quantity, step, time_s };
        if !self.data.qpos().iter().all(|x| x.is_finite()) {
            return Some(non_finite("position (qpos)"));
        }
        if !self.data.qvel().iter().all(|x| x.is_finite()) {
            return Some(non_finite("velocity (qvel)"));
        }
        if self.data.warning()[MjtWarning::mjWARN_BADQACC as usize].number > 0 {
            return Some(non_finite("acceleration (MuJoCo's mjWARN_BADQACC)"));
        }
        let model = self.data.model();
        let names =
            |b: usize| model.id_to_name(MjtObj::mjOBJ_BODY, b).map_or_else(|| format!("body {b}"), str::to_string);
        // Body velocities: cvel is [angular; linear] at the subtree COM of the body's root.
        let root = model.body_rootid();
        let subtree = self.data.subtree_com();
        for b in 1..model.ffi().nbody as usize {
            let cv = self.data.cvel()[b];
            let w = Vector3::new(cv[0], cv[1], cv[2]);
            let c = subtree[root[b] as usize];
            let x = self.data.xipos()[b];
            let r = Vector3::new(x[0] - c[0], x[1] - c[1], x[2] - c[2]);
            let v = Vector3::new(cv[3], cv[4], cv[5]) + w.cross(&r);
            let p = self.data.xpos()[b];
            let l = &self.limits;
            for (quantity, value, limit) in [
                ("distance from the origin (m)", Vector3::new(p[0], p[1], p[2]).norm(), l.max_distance_m),
                ("speed (m/s)", v.norm(), l.max_speed_m_per_s),
                ("angular speed (rad/s)", w.norm(), l.max_angular_speed_rad_per_s),
            ] {
                if value > limit {
                    return Some(SimError::Runaway { body: names(b), quantity, value, limit, step, time_s });
                }
            }
        }
        None
    }
}

impl Engine for MujocoEngine {
    fn name(&self) -> &'static str {
        "mujoco"
    }

    fn joints(&self) -> Result<JointState, SimError> {
        let (qpos, qvel) = (self.data.qpos(), self.data.qvel());
        let mut j = JointState::default();
        for i in 0..12 {
            j.q_motor_rad[i] = qpos[self.idx.motor_q[i]];
            j.qd_motor_rad_per_s[i] = qvel[self.idx.motor_v[i]];
            j.q_link_rad[i] = j.q_motor_rad[i] + self.idx.play_q[i].map_or(0.0, |a| qpos[a]);
            j.qd_link_rad_per_s[i] = j.qd_motor_rad_per_s[i] + self.idx.play_v[i].map_or(0.0, |a| qvel[a]);
        }
        Ok(j)
    }

    fn set_drives(&mut self, drives: &[Drive; 12]) -> Result<(), SimError> {
        let state = self.joints()?;
        let h = self.h;
        // Per actuator: gain, bias (constant, position, velocity), control.
        let mut aim = [(0.0, [0.0; 3], 0.0); 12];
        for (i, d) in drives.iter().enumerate() {
            let raw = d.raw_torque_nm(state.q_motor_rad[i], state.qd_motor_rad_per_s[i]);
            aim[i] = if d.max_torque_nm <= 0.0 {
                (0.0, [0.0; 3], 0.0)
            } else if raw.abs() >= d.max_torque_nm {
                (0.0, [d.max_torque_nm.copysign(raw), 0.0, 0.0], 0.0)
            } else {
                let kv = d.kd_nm_s_per_rad + d.kp_nm_per_rad * h;
                if d.kp_nm_per_rad > 0.0 {
                    let ctrl = d.target_rad + kv * d.velocity_rad_per_s / d.kp_nm_per_rad;
                    (d.kp_nm_per_rad, [0.0, -d.kp_nm_per_rad, -kv], ctrl)
                } else {
                    (1.0, [0.0, 0.0, -kv], kv * d.velocity_rad_per_s)
                }
            };
        }
        // SAFETY: only the values of the actuators' gain and bias parameters
        // change, no size, address or type: MuJoCo reads them afresh each step.
        let model = unsafe { self.data.model_mut() };
        {
            let gain = unsafe { model.actuator_gainprm_mut() };
            for (i, a) in aim.iter().enumerate() {
                gain[self.idx.actuator[i]][0] = a.0;
            }
        }
        {
            let bias = model.actuator_biasprm_mut();
            for (i, a) in aim.iter().enumerate() {
                bias[self.idx.actuator[i]][..3].copy_from_slice(&a.1);
            }
        }
        let ctrl = self.data.ctrl_mut();
        for (i, a) in aim.iter().enumerate() {
            ctrl[self.idx.actuator[i]] = a.2;
        }
        Ok(())
    }

    fn set_torso_force(&mut self, force_in_world: &Vector3<f64>) -> Result<(), SimError> {
        let f = &mut self.data.xfrc_applied_mut()[self.idx.torso];
        f[..3].copy_from_slice(force_in_world.as_slice());
        f[3..].fill(0.0);
        Ok(())
    }

    fn foot_poses(&self) -> Result<[Isometry3<f64>; 2], SimError> {
        Ok(self.idx.foot_body.map(|b| self.pose(b)))
    }

    fn set_foot_forces(&mut self, contacts: &[Vec<ContactPoint>; 2]) -> Result<(), SimError> {
        for (k, points) in contacts.iter().enumerate() {
            let b = self.idx.foot_body[k];
            // xfrc_applied acts at the body's centre of mass (xipos).
            let x = self.data.xipos()[b];
            let com = Point3::new(x[0], x[1], x[2]);
            let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
            for c in points {
                let f = c.force_in_world();
                force += f;
                torque += (c.point_in_world - com).cross(&f);
            }
            let w = &mut self.data.xfrc_applied_mut()[b];
            w[..3].copy_from_slice(force.as_slice());
            w[3..].copy_from_slice(torque.as_slice());
        }
        Ok(())
    }

    fn step(&mut self) -> Result<(), SimError> {
        let clock = Instant::now();
        for _ in 0..self.substeps {
            self.data.step();
        }
        self.stats.mj_step_wall_s += clock.elapsed().as_secs_f64();
        self.stats.steps += 1;
        // Positions and velocities of the new state, for the check and the measurement.
        self.data.kinematics();
        self.data.com_pos();
        self.data.com_vel();
        let qpos = self.data.qpos();
        for (i, a) in self.idx.play_q.iter().enumerate() {
            if let Some(a) = a {
                self.stats.max_play_rad[i] = self.stats.max_play_rad[i].max(qpos[*a].abs());
            }
        }
        match self.blow_up() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    fn measure(&mut self, joints: &JointState, soles: Option<[Vec<ContactPoint>; 2]>) -> Result<TraceStep, SimError> {
        let given = soles.is_some();
        let mut points: [Vec<ContactPoint>; 2] = soles.unwrap_or_default();
        let mut link_force: std::collections::BTreeMap<&str, f64> = std::collections::BTreeMap::new();
        for (c, con) in self.data.contact().iter().enumerate() {
            if con.efc_address < 0 {
                continue;
            }
            let (g1, g2) = (con.geom[0] as usize, con.geom[1] as usize);
            // The force on geom2 is +f in the contact frame, on geom1 its opposite.
            let (other, sign) = if self.idx.ground.contains(&g1) {
                (g2, 1.0)
            } else if self.idx.ground.contains(&g2) {
                (g1, -1.0)
            } else {
                continue;
            };
            let f = self.data.contact_force(c);
            let fr = &con.frame;
            // Contact frame rows: the normal (from geom1 to geom2), then two tangents.
            let axis = |r: usize| Vector3::new(fr[3 * r], fr[3 * r + 1], fr[3 * r + 2]);
            let normal = axis(0) * sign;
            let friction = (axis(1) * f[1] + axis(2) * f[2]) * sign;
            let point = Point3::new(con.pos[0], con.pos[1], con.pos[2]);
            for k in 0..2 {
                if !given && self.idx.foot_geoms[k].contains(&other) {
                    points[k].push(ContactPoint {
                        point_in_world: point,
                        normal_in_world: normal,
                        normal_force_n: f[0],
                        friction_force_in_world: friction,
                    });
                }
            }
            if f[0] > 0.0
                && let Some(name) = self.idx.fall_geoms.get(&other)
            {
                *link_force.entry(name.as_str()).or_insert(0.0) += f[0];
            }
        }
        // The most loaded non-sole link on the ground (the first of equals by name).
        let touching = link_force.into_iter().fold(None::<LinkTouch>, |best, (link, force)| match best {
            Some(b) if b.normal_force_n >= force => Some(b),
            _ => Some(LinkTouch { link: link.to_string(), normal_force_n: force }),
        });
        let [left, right] = points;
        let feet = [(self.pose(self.idx.foot_body[0]), left), (self.pose(self.idx.foot_body[1]), right)];
        let mut weighted = Vector3::zeros();
        for &(b, m) in &self.idx.com_bodies {
            let x = self.data.xipos()[b];
            weighted += Vector3::new(x[0], x[1], x[2]) * m;
        }
        let com = Point3::from(weighted / self.total_mass_kg);
        Ok(TraceStep::measured(self.pose(self.idx.torso), com, feet, joints, touching))
    }

    fn total_mass_kg(&self) -> f64 {
        self.total_mass_kg
    }

    fn solver_iterations(&self) -> usize {
        // One MuJoCo step per dt (its Newton solver iterates to convergence inside it).
        1
    }

    fn rejudgeable(&self) -> bool {
        false
    }
}
