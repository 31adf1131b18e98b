//! The MJCF `biped crosscheck` generates for MuJoCo has the robot of `biped
//! model`: the URDF's total mass, centre of mass at the zero pose, the foot
//! frames where `biped model` puts them, and every joint axis and anchor where
//! the model crate's kinematics put them (in MuJoCo's own forward kinematics).
//! Needs the `mujoco` feature.

#![cfg(feature = "mujoco")]

mod mujoco_support;

use biped_model::{LegJoints, Robot, Side};
use biped_sim::SimConfig;
use serde_json::Value;
use std::process::Command;

fn biped_model_json() -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_biped")).args(["model", "--json"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn the_exported_model_has_the_urdf_mass_com_feet_and_joint_axes() {
    let robot = Robot::thesis();
    for cfg in [SimConfig::default(), SimConfig::ideal()] {
        // With backlash (DX-117 default: each joint a motor hinge and a play hinge) and without.
        let xml = biped::crosscheck::model_xml(&robot, &cfg, &Default::default());
        let mj = mujoco_support::model_at_zero(&xml);
        let model = biped_model_json();

        // Mass: the URDF's links, plus 12 backlash bodies of 0.1 g with backlash.
        let backlash_kg =
            if cfg.physical.servo.name() == "dx117" { 12.0 * biped_sim::BACKLASH_BODY_MASS_KG } else { 0.0 };
        let mass = mj.mass_kg - backlash_kg;
        let urdf_mass = f(&model["total_mass_g"]) * 1e-3;
        assert!((mass - urdf_mass).abs() < 1e-9, "MuJoCo mass {mass} kg, biped model {urdf_mass} kg");
        // COM (torso frame = world here): within 0.1 mm; with backlash the 1.2 g of
        // small bodies at the hinges move it by at most ~0.02 mm.
        for a in 0..3 {
            let got = mj.com_m[a] * 1e3;
            let want = f(&model["zero_pose_com_ukks_mm"][a]);
            assert!((got - want).abs() < 0.1, "COM[{a}] MuJoCo {got} mm, biped model {want} mm");
        }
        // Foot frames (sole bodies).
        for (i, side) in Side::BOTH.iter().enumerate() {
            let sole = &robot.leg(*side).sole.name;
            for a in 0..3 {
                let got = mj.body_positions_m[sole][a] * 1e3;
                let want = f(&model["zero_pose_feet"][i]["ukks_mm"][a]);
                assert!((got - want).abs() < 1e-6, "{sole}[{a}] MuJoCo {got} mm, biped model {want} mm");
            }
        }
        // Joint axes and anchors, from the model crate's forward kinematics.
        for side in Side::BOTH {
            let leg = robot.leg(side);
            let frames = leg.frames(&LegJoints::zeros());
            for k in 0..6 {
                let name = &leg.joints[k].name;
                let axis = frames.axis_in_bbks(leg, k); // UKKS from BBKS is a translation
                let anchor = (leg.ukks_from_bbks * frames.bbks_from_joint[k]).translation.vector;
                for joint in [name.clone(), format!("{name}_play")] {
                    let Some((h_axis, h_anchor)) = mj.hinges.get(&joint) else {
                        assert!(joint.ends_with("_play") && backlash_kg == 0.0, "no hinge {joint} in the MJCF");
                        continue;
                    };
                    for a in 0..3 {
                        assert!((h_axis[a] - axis[a]).abs() < 1e-9, "{joint} axis {h_axis:?} vs {axis}");
                        assert!((h_anchor[a] - anchor[a]).abs() < 1e-9, "{joint} anchor {h_anchor:?} vs {anchor}");
                    }
                }
            }
        }
    }
}
