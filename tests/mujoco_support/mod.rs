//! What the MuJoCo tests share: the controlled experiments on MuJoCo's side,
//! run through the bindings the engine uses (`biped_sim::engine::mujoco`).
//!
//! The MuJoCo tests are compiled with the `mujoco` cargo feature only
//! (`#![cfg(feature = "mujoco")]` in each): `cargo test --workspace` on a fresh
//! machine needs no MuJoCo; `.ci/run` installs libmujoco and runs them all.

#![allow(dead_code)] // reason: each test target uses part of this module

use biped_sim::engine::mujoco::mujoco_rs::prelude::{MjData, MjModel, MjtJoint, MjtObjBase};

/// MuJoCo settings as the walk's: timestep 1 ms, implicitfast, elliptic cones,
/// solref/solimp defaults.
const OPTION: &str = r#"<option timestep="0.001" integrator="implicitfast" cone="elliptic"/>"#;

/// A 1 kg box, 100 x 100 x 50 mm, dropped from 20 mm onto the ground (friction
/// 0.8): its centre's height after 1 s (m) and its speed (m/s).
pub fn box_rest() -> (f64, f64) {
    let xml = format!(
        r#"<mujoco>{OPTION}<worldbody>
      <geom name="ground" type="plane" size="0 0 1" friction="0.8 0.8 0"/>
      <body name="box" pos="0 0 0.045"><freejoint/>
        <geom type="box" size="0.05 0.05 0.025" mass="1" friction="0.8 0.8 0" condim="3"/></body>
    </worldbody></mujoco>"#
    );
    let model = MjModel::from_xml_string(&xml).expect("the box model loads");
    let mut d = MjData::new(&model);
    for _ in 0..1000 {
        d.step();
    }
    let v = &d.qvel()[..3];
    (d.qpos()[2], (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
}

/// A 0.5 kg box, 20 x 20 x 200 mm, on a y hinge 100 mm above its centre,
/// released at 5 deg: its period (s) from the zero crossings over 6 s, and
/// how many crossings.
pub fn pendulum_period() -> (f64, usize) {
    let xml = format!(
        r#"<mujoco>{OPTION}<option gravity="0 0 -9.81"/><worldbody>
      <body name="base" pos="0 0 1"><body name="link" pos="0 0 -0.1">
        <joint name="hinge" type="hinge" axis="0 1 0" pos="0 0 0.1"/>
        <geom type="box" size="0.01 0.01 0.1" mass="0.5" contype="0" conaffinity="0"/></body></body>
    </worldbody></mujoco>"#
    );
    let model = MjModel::from_xml_string(&xml).expect("the pendulum model loads");
    let mut d = MjData::new(&model);
    d.qpos_mut()[0] = 5f64.to_radians();
    let mut samples = vec![(0.0, d.qpos()[0])];
    for _ in 0..6000 {
        d.step();
        samples.push((d.ffi().time, d.qpos()[0]));
    }
    let crossings: Vec<f64> = samples
        .windows(2)
        .filter(|w| w[0].1 != 0.0 && w[0].1.signum() != w[1].1.signum())
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
        .collect();
    let n = crossings.len();
    (2.0 * (crossings[n - 1] - crossings[0]) / (n - 1) as f64, n)
}

/// An MJCF at the zero pose, torso at the origin, in MuJoCo's own kinematics.
pub struct ModelAtZero {
    /// Total mass (kg).
    pub mass_kg: f64,
    /// Whole-robot centre of mass (m).
    pub com_m: [f64; 3],
    /// Every hinge by name: axis and anchor in the world (m).
    pub hinges: std::collections::BTreeMap<String, ([f64; 3], [f64; 3])>,
    /// Every body's position by name (m).
    pub body_positions_m: std::collections::BTreeMap<String, [f64; 3]>,
}

/// Loads `xml` and reads it at the zero pose.
pub fn model_at_zero(xml: &str) -> ModelAtZero {
    let model = MjModel::from_xml_string(xml).expect("the generated model loads");
    let mut d = MjData::new(&model);
    d.qpos_mut().fill(0.0);
    d.qpos_mut()[3] = 1.0;
    d.forward();
    let m = d.model();
    let mut hinges = std::collections::BTreeMap::new();
    for (j, kind) in m.jnt_type().iter().enumerate() {
        if matches!(kind, MjtJoint::mjJNT_HINGE) {
            let name = m.id_to_name(MjtObjBase::mjOBJ_JOINT, j).unwrap().to_string();
            hinges.insert(name, (d.xaxis()[j], d.xanchor()[j]));
        }
    }
    let mut body_positions_m = std::collections::BTreeMap::new();
    for b in 1..m.ffi().nbody as usize {
        body_positions_m.insert(m.id_to_name(MjtObjBase::mjOBJ_BODY, b).unwrap().to_string(), d.xpos()[b]);
    }
    ModelAtZero { mass_kg: m.body_mass().iter().sum(), com_m: d.subtree_com()[1], hinges, body_positions_m }
}
