//! What a URDF does not say about a biped: `robot.toml`, next to the URDF.
//!
//! ```toml
//! name = "darwin-op"            # how commands and reports call it
//! urdf = "robot.urdf"           # relative to this file
//! source = "bit-bots/robotis_op_common: darwin_description/urdf/robot.urdf"
//! licence = "BSD-2-Clause (LICENSE next to this file)"
//!
//! # Optional: found from the URDF's structure when left out.
//! torso = "MP_BODY"             # the link both legs hang from (UKKS)
//! [feet]                        # the last link of each leg's six joints
//! left = "MP_ANKLE2_L"
//! right = "MP_ANKLE2_R"
//! [frozen_deg]                  # joints outside the legs, held at these angles
//! LShoulderRoll = -45.0         # (every other one at 0)
//!
//! # A correction of the URDF, stated with its evidence:
//! inertia_scale = 1e-3          # every link's inertia tensor times this
//! point_masses = ["MP_BACK_L"]  # placeholder tensors: these links as point masses
//!
//! [servos]                      # the leg servos (sim::servo::ServoKind keys),
//! model = "mx106"               # every joint; per group over it:
//! knees = "xh540-w270"          # hips (yaw, roll, pitch), knees, ankles (pitch, roll)
//! ```
//!
//! Every field is optional: a URDF whose structure shows the legs (two chains
//! of six revolute joints from one link) loads with none of them.

use crate::ModelError;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A robot's description beside its URDF (module docs).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotDescription {
    /// The robot's name in reports; the URDF's `<robot name>` when absent.
    pub name: Option<String>,
    /// The URDF, relative to the description file.
    pub urdf: Option<PathBuf>,
    /// Where the URDF came from (informational).
    pub source: Option<String>,
    /// Its licence (informational).
    pub licence: Option<String>,
    /// The link both legs hang from; its frame is UKKS (x forward, z up),
    /// moved to midway between the legs' first joints. Default: the link where
    /// the two legs' chains meet.
    pub torso: Option<String>,
    /// The foot links: each leg's last moving link. Default: the ends of the
    /// two chains of six revolute joints, left the one at +y.
    pub feet: Option<Feet>,
    /// Angles (deg) of joints outside the legs (arms, head), frozen there and
    /// merged into the torso; a joint not named is frozen at 0.
    #[serde(default)]
    pub frozen_deg: BTreeMap<String, f64>,
    /// A factor on every link's inertia tensor (a URDF written in the wrong
    /// unit); 1 when absent.
    pub inertia_scale: Option<f64>,
    /// The sole frames: links fixed to each foot whose axes are the sole's, z
    /// up, x forward (Wolfgang-OP's `l_sole` at its cleats' tips); the origin
    /// moves along z to the foot's lowest collision point. The sole rectangle
    /// is the footprint of the shapes within 1 mm of that plane. Default: the
    /// foot's lowest collision box.
    pub soles: Option<Soles>,
    /// With `soles`: collision shapes whose lowest point is within this height
    /// above the sole plane (mm) are the sole's (not fall colliders); those
    /// within 1 mm of it make the rectangle. Default 2 mm.
    pub sole_band_mm: Option<f64>,
    /// The standing pose (deg) where q = 0 is not one (Wolfgang-OP's knees are
    /// hyperextended at 0): the gait's stance starts from it. Joints not named
    /// stand at 0.
    #[serde(default)]
    pub standing_deg: BTreeMap<String, f64>,
    /// Links whose inertia tensor is a placeholder (copied from another link):
    /// taken as point masses at their centre of mass (tensor zero).
    #[serde(default)]
    pub point_masses: Vec<String>,
    /// The leg servos the robot is built with (names as a scenario's `[servo]
    /// model`, checked there): a scenario on this robot that names no servo
    /// model runs on these.
    pub servos: Option<Servos>,
}

/// The leg servos by joint group: `model` for every joint, a group's over it.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Servos {
    /// Every leg joint's servo.
    pub model: Option<String>,
    /// Hip yaw, roll and pitch.
    pub hips: Option<String>,
    /// The knees.
    pub knees: Option<String>,
    /// Ankle pitch and roll.
    pub ankles: Option<String>,
}

impl Servos {
    /// The servo of each group (hips, knees, ankles), `None` where neither the
    /// group nor `model` names one.
    pub fn by_group(&self) -> [Option<&str>; 3] {
        [&self.hips, &self.knees, &self.ankles].map(|g| g.as_deref().or(self.model.as_deref()))
    }
}

/// The two sole frame links.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Soles {
    /// The left sole's frame link.
    pub left: String,
    /// The right sole's frame link.
    pub right: String,
}

/// The two foot links.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Feet {
    /// The left foot's link (+y).
    pub left: String,
    /// The right foot's link (-y).
    pub right: String,
}

impl RobotDescription {
    /// Parses a description's TOML text; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<RobotDescription, ModelError> {
        let d: RobotDescription = toml::from_str(text)
            .map_err(|e| ModelError::Description { file: file.to_string(), message: e.to_string() })?;
        if let Some(s) = d.inertia_scale
            && !(s.is_finite() && s > 0.0)
        {
            return Err(ModelError::Description {
                file: file.to_string(),
                message: format!("`inertia_scale` = {s}: expected a finite number > 0"),
            });
        }
        if let Some(b) = d.sole_band_mm
            && !(b.is_finite() && b >= 0.0)
        {
            return Err(ModelError::Description {
                file: file.to_string(),
                message: format!("`sole_band_mm` = {b}: expected a finite height >= 0 in mm"),
            });
        }
        for (joint, deg) in d.standing_deg.iter().chain(&d.frozen_deg) {
            if !deg.is_finite() {
                return Err(ModelError::Description {
                    file: file.to_string(),
                    message: format!("`{joint}` = {deg}: expected a finite angle in degrees"),
                });
            }
        }
        Ok(d)
    }

    /// Reads a description file.
    pub fn from_file(path: &Path) -> Result<RobotDescription, ModelError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ModelError::Io { path: path.display().to_string(), message: e.to_string() })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// The description of a robot as `--robot` and a scenario's `robot = ...`
    /// name it (a built-in name, a robot.toml, or a URDF: none), with the
    /// file to name in errors (`assets/robots/NAME/robot.toml` for a built-in one).
    pub fn for_name_or_path(robot: &str) -> Result<Option<(RobotDescription, String)>, ModelError> {
        if let Some(b) = crate::BUILTIN_ROBOTS.iter().find(|b| b.name == robot) {
            let file = format!("assets/robots/{}/robot.toml", b.name);
            return b.description.map(|text| Self::from_toml_str(text, &file).map(|d| (d, file))).transpose();
        }
        let path = Path::new(robot);
        if path.extension().is_some_and(|e| e == "toml") {
            return Self::from_file(path).map(|d| Some((d, path.display().to_string())));
        }
        Ok(None)
    }
}
