//! The thesis biped as a kinematic model loaded from a URDF.
//!
//! [`Robot`] is immutable: it is parsed and validated once from
//! `assets/fellmann_biped.urdf` (or any URDF with the same joint names) and then
//! answers forward kinematics, the geometric Jacobian, inverse kinematics, joint
//! velocities, the whole-robot centre of mass and the foot sole corners for a
//! joint configuration given by the caller. It holds no state between calls.
//!
//! # Frames and units
//!
//! SI throughout: metres, kilograms, radians, seconds. The thesis's millimetres
//! and degrees appear only at the edges (the CLI) and in names that say so.
//!
//! * **UKKS** (lower-body frame) is the URDF's `torso` link frame: origin midway
//!   between the hips, x forward (walking direction), z up (against gravity while
//!   the upper body is upright), y to the robot's left.
//! * **BBKS** (leg base frame, one per leg) has the UKKS orientation and its
//!   origin at the intersection of the hip roll and hip yaw axes: the origin of
//!   the `*_hip_roll` joint, at UKKS y = +50 mm (left) and -50 mm (right).
//! * **Joint frame k** is the URDF child link frame of joint k: its origin lies
//!   on the joint axis and it turns with the joint. It equals the thesis's DH
//!   frame k-1 (Table 5.2) rotated by the joint angle about its x axis.
//! * **Foot frame** (`*_sole` link): origin at the force-sensor point on the sole,
//!   orientation equal to BBKS at the zero pose (the thesis's DH frame 7).
//!
//! Transforms are named `a_from_b` (`bbks_from_foot` maps foot-frame
//! coordinates to BBKS), quantities `x_in_frame` (`cog_in_ukks`).
//!
//! Joint angles are the thesis's delta (zero pose = all zeros, legs straight
//! down), in the order hip roll, hip yaw, hip pitch, knee, ankle pitch, ankle
//! roll; [`JOINT_NAMES`] gives the URDF names. Motor angles chi (0..300 deg of a
//! Dynamixel DX-117) map to delta per section 5.1.4, see [`thesis`].
//!
//! # Example
//!
//! ```
//! use biped_model::{Robot, Side, LegJoints};
//! let robot = Robot::thesis();
//! let bbks_from_foot = robot.leg(Side::Left).bbks_from_foot(&LegJoints::zeros());
//! // Zero pose foot point (eqs. 5.3-5.5): (-7.7, -9.5, -266.5) mm.
//! assert!((bbks_from_foot.translation.z + 0.2665).abs() < 1e-12);
//! ```

mod describe;
mod error;
mod ik;
mod kinematics;
mod load;
pub mod perturb;
mod robot;
pub mod thesis;
pub mod urdf_gen;

pub use describe::{Feet, RobotDescription, Servos, Soles};
pub use error::ModelError;
pub use ik::{IkConfig, IkFailure, IkSolution, Knee};
pub use kinematics::{FootPose, LegFrames, angular_velocity_from_rpy_rates, rpy_from_rotation};
pub use robot::{Geom, JointInfo, Leg, LinkInertial, Robot, Shape};

/// Joint angles of one leg, radians, in thesis order (delta1..delta6).
pub type LegJoints = nalgebra::Vector6<f64>;

/// The leg's geometric Jacobian, 6x6: rows (vx, vy, vz, wx, wy, wz) of the foot
/// frame origin in BBKS, columns the joints.
pub type Jacobian = nalgebra::Matrix6<f64>;

/// Which leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    /// The robot's left leg (+y).
    Left,
    /// The robot's right leg (-y).
    Right,
}

impl Side {
    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// The index of this side in per-side arrays: left 0, right 1 (the order of [`Side::BOTH`]).
    pub fn index(self) -> usize {
        match self {
            Side::Left => 0,
            Side::Right => 1,
        }
    }

    /// The joint-name prefix: `l` or `r`.
    pub fn prefix(self) -> &'static str {
        match self {
            Side::Left => "l",
            Side::Right => "r",
        }
    }

    /// `left` or `right`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// +1 for left, -1 for right: the sign of the leg's UKKS y.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Side {
    type Err = ModelError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "left" | "l" => Ok(Side::Left),
            "right" | "r" => Ok(Side::Right),
            other => Err(ModelError::UnknownSide { value: other.to_string() }),
        }
    }
}

/// Magnitude of gravity (m/s^2), the one value every crate uses (the ZMP, the
/// simulation's world `(0, 0, -9.81)`, Z up).
pub const GRAVITY_M_PER_S2: f64 = 9.81;

/// Joint name suffixes in thesis order; the URDF joint is `{l|r}_{suffix}`.
pub const JOINT_NAMES: [&str; 6] = ["hip_roll", "hip_yaw", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"];

/// Suffix of the fixed joint from the ankle-roll link to the foot (sole) frame.
pub const SOLE_JOINT: &str = "sole_joint";

/// Name of the root link: the torso, whose frame is UKKS.
pub const TORSO_LINK: &str = "torso";

/// The URDF joint name of joint `index` (0-based) of a leg, e.g. `l_knee`.
pub fn joint_name(side: Side, index: usize) -> String {
    format!("{}_{}", side.prefix(), JOINT_NAMES[index])
}

/// The assets URDF, compiled in, so the default robot needs no file lookup.
pub const THESIS_URDF: &str = include_str!("../../assets/fellmann_biped.urdf");

/// A robot shipped with the testbed, compiled in (`assets/robots/NAME/`).
#[derive(Debug, Clone, Copy)]
pub struct BuiltinRobot {
    /// Its name on the command line (`--robot NAME`) and in scenarios (`robot = "NAME"`).
    pub name: &'static str,
    /// Its URDF.
    pub urdf: &'static str,
    /// Its description (`robot.toml`), when it needs one.
    pub description: Option<&'static str>,
}

impl BuiltinRobot {
    /// Loads it.
    pub fn load(&self) -> Result<Robot, ModelError> {
        match self.description {
            None => Robot::from_urdf_str(self.urdf),
            Some(d) => {
                let desc = RobotDescription::from_toml_str(d, &format!("assets/robots/{}/robot.toml", self.name))?;
                Robot::from_urdf_described(self.urdf, &desc)
            }
        }
    }
}

/// The robots shipped: the thesis robot (the default) and others.
pub const BUILTIN_ROBOTS: &[BuiltinRobot] = &[
    BuiltinRobot { name: "thesis", urdf: THESIS_URDF, description: None },
    BuiltinRobot {
        name: "darwin-op",
        urdf: include_str!("../../assets/robots/darwin-op/robot.urdf"),
        description: Some(include_str!("../../assets/robots/darwin-op/robot.toml")),
    },
    BuiltinRobot {
        name: "wolfgang-op",
        urdf: include_str!("../../assets/robots/wolfgang-op/robot.urdf"),
        description: Some(include_str!("../../assets/robots/wolfgang-op/robot.toml")),
    },
];
