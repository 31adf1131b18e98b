//! The entity paths of this project's recordings, in one place.
//!
//! | path | what | when |
//! |---|---|---|
//! | `/` | `ViewCoordinates` RIGHT_HAND_Z_UP | static |
//! | `world/ground`, `world/ground/grid`, `world/axes` | ground box, 50 mm grid, world axes (at the ground's front-left corner) | static |
//! | `world/{layer}/robot/{link}` | `Transform3D` world_from_link | per sample |
//! | `world/{layer}/robot/{link}/boxes` (`cylinders`, `spheres`) | the link's URDF visuals, in the link frame | static (the simulation's ghost: from t = 0) |
//! | `world/{layer}/cog`, `world/{layer}/cog/ring` | COG on the ground: a ball, and a ring around it (its geometry once, from the layer's first sample, then a `Transform3D`) | per sample |
//! | `world/{layer}/com` | COM (3D) | per sample |
//! | `world/{layer}/polygon` | support polygon (closed line strip) | per sample |
//! | `world/{layer}/foot_paths/{left,right}` | foot paths | static |
//! | `plots/stable_x/{layer}`, `plots/stable_y/{layer}` | `Scalars`, normalised COG position | per sample |
//! | `plots/stable_x/edge`, `plots/stable_y/edge` | `Scalars` +1 and -1: the polygon's edge | at the first and last time |
//! | `plots/margin_mm/{layer}` | `Scalars`, signed COG margin | per sample |
//! | `plots/joints_deg/{left,right}/{joint}/{layer}` | `Scalars`, joint angle | per sample |
//! | `lanes/{lane}` | `StateChange` (see [`Lane`]) | on change |
//! | `events/{layer}` | `TextLog`: support changes, violations, fall | on event |
//! | `info/scenario` | `TextDocument` (markdown): legend, scenario, parameters, verdicts | static |
//!
//! A simulation recording has, besides `world/sim/...` and `world/plan/...`
//! (the ghost) as above:
//!
//! | path | what | when |
//! |---|---|---|
//! | `world/sim/contacts/{left,right}/points` | the foot's ground contact points | per sample |
//! | `world/sim/contacts/{left,right}/cop`, `world/sim/cop` | centre of pressure per foot, of both feet | per sample |
//! | `world/sim/contacts/{left,right}/force` | normal force, a vertical arrow from the foot's CoP ([`super::FORCE_ARROW_M_PER_N`]) | per sample |
//! | `plots/torso_deg/{roll,pitch}/{layer}` | torso attitude (the plan's is 0: upright) | per sample |
//! | `plots/slip_mm/{left,right}/sim`, `plots/normal_force_n/{left,right}/sim` | slip in the contact episode, normal force | per sample |
//! | `plots/tracking_error_deg/{left,right}/{joint}/sim`, `plots/torque_nm/{left,right}/{joint}/sim` | target - measured, servo torque | per sample |
//! | `world/plan/zmp`, `world/plan/zmp_path` | the planned ZMP in the world ([`super::ZMP_COLOUR`]), its path | per walk sample, static |
//! | `world/sim/capture_point` | the capture point c + c'/omega ([`super::CAPTURE_POINT_COLOUR`]) | per sample |
//! | `plots/zmp/gap_mm/plan`, `plots/zmp/error_mm/sim`, `plots/zmp/capture_margin_mm/sim` | planned \|zmp - cog\|, \|CoP - planned ZMP\|, capture-point margin | per sample |
//! | `events/sim` | also "balance lost" ([`biped_sim::balance`]) | on event |
//!
//! `{layer}` is `plan` (the prediction, [`super::PREDICTED`] colour) or `sim`
//! (the simulation, [`super::SIMULATED`] colour).

use super::Layer;
use biped_model::Side;
use rerun::{EntityPath, EntityPathPart};

/// The 3D scene's root (the 3D view's origin).
pub const WORLD: &str = "world";
/// The ground box.
pub const GROUND: &str = "world/ground";
/// The ground grid lines.
pub const GROUND_GRID: &str = "world/ground/grid";
/// The world axes (x red, y green, z blue).
pub const WORLD_AXES: &str = "world/axes";
/// The scenario document.
pub const SCENARIO_DOC: &str = "info/scenario";
/// Root of the time series.
pub const PLOTS: &str = "plots";
/// Root of the forward stability series (`stable_x`).
pub const STABLE_X: &str = "plots/stable_x";
/// Root of the sideways stability series (`stable_y`).
pub const STABLE_Y: &str = "plots/stable_y";
/// Root of the margin series.
pub const MARGIN_MM: &str = "plots/margin_mm";
/// Root of the joint-angle series.
pub const JOINTS_DEG: &str = "plots/joints_deg";
/// Root of the state lanes.
pub const LANES: &str = "lanes";
/// Root of the event logs.
pub const EVENTS: &str = "events";
/// Root of the torso attitude series.
pub const TORSO_DEG: &str = "plots/torso_deg";
/// Root of the per-foot slip series.
pub const SLIP_MM: &str = "plots/slip_mm";
/// Root of the per-foot normal force series.
pub const NORMAL_FORCE_N: &str = "plots/normal_force_n";
/// Root of the per-joint tracking error series.
pub const TRACKING_ERROR_DEG: &str = "plots/tracking_error_deg";
/// Root of the per-joint motor torque series.
pub const TORQUE_NM: &str = "plots/torque_nm";
/// Root of the per-joint servo series: goal received, internal set point, angle.
pub const SERVO_DEG: &str = "plots/servo_deg";
/// The controller's correction to the plan's goal per joint (deg).
pub const CORRECTION_DEG: &str = "plots/correction_deg";
/// The planned ZMP in the world (on the ground picture).
pub const ZMP: &str = "world/plan/zmp";
/// The planned ZMP's path (static).
pub const ZMP_PATH: &str = "world/plan/zmp_path";
/// The simulated capture point `c + c'/omega`.
pub const CAPTURE_POINT: &str = "world/sim/capture_point";
/// Root of the ZMP and capture-point series.
pub const ZMP_PLOTS: &str = "plots/zmp";
/// The planned |zmp - cog| series, mm.
pub const ZMP_GAP_MM: &str = "plots/zmp/gap_mm/plan";
/// The |CoP - planned ZMP| series, mm.
pub const ZMP_ERROR_MM: &str = "plots/zmp/error_mm/sim";
/// The capture-point margin series, mm.
pub const CAPTURE_MARGIN_MM: &str = "plots/zmp/capture_margin_mm/sim";

/// A state lane: its entity name reads as the lane's label in the viewer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lane {
    /// The feet the plan puts down: both / left / right.
    PlannedSupport,
    /// The plan's static verdict per sample: stable / unstable.
    PlannedStability,
    /// The feet the simulation has on the ground: both / left / right / none.
    FeetOnGround,
    /// settle / walk / hold.
    Phase,
    /// The simulation against the plan: agrees / disagrees / fallen / blown up.
    Verdict,
}

impl Lane {
    /// The lane's entity name under [`LANES`] (words joined by `_`).
    pub fn name(self) -> &'static str {
        match self {
            Lane::PlannedSupport => "planned_support",
            Lane::PlannedStability => "planned_stability",
            Lane::FeetOnGround => "feet_on_ground",
            Lane::Phase => "phase",
            Lane::Verdict => "sim_vs_plan",
        }
    }
}

fn join(parts: &[&str]) -> EntityPath {
    EntityPath::new(parts.iter().map(|p| EntityPathPart::from(*p)).collect())
}

/// `world/{layer}/robot`: the parent of the robot's links.
pub fn robot(layer: Layer) -> EntityPath {
    join(&["world", layer.name(), "robot"])
}

/// `world/{layer}/robot/{link}`: a link's pose (its geometry is below it).
pub fn link(layer: Layer, link: &str) -> EntityPath {
    join(&["world", layer.name(), "robot", link])
}

/// `world/{layer}/robot/{link}/{kind}`: a link's visuals of one shape kind
/// (`boxes`, `cylinders`, `spheres`).
pub fn link_visuals(layer: Layer, link: &str, kind: &str) -> EntityPath {
    join(&["world", layer.name(), "robot", link, kind])
}

/// `world/{layer}/cog`: the COG on the ground and its plumb line.
pub fn cog(layer: Layer) -> EntityPath {
    join(&["world", layer.name(), "cog"])
}

/// `world/{layer}/cog/ring`: the ring around the COG.
pub fn cog_ring(layer: Layer) -> EntityPath {
    join(&["world", layer.name(), "cog", "ring"])
}

/// `world/{layer}/com`: the centre of mass in 3D.
pub fn com(layer: Layer) -> EntityPath {
    join(&["world", layer.name(), "com"])
}

/// `world/{layer}/polygon`: the support polygon on the ground.
pub fn polygon(layer: Layer) -> EntityPath {
    join(&["world", layer.name(), "polygon"])
}

/// `world/{layer}/foot_paths/{left|right}`: a foot's path.
pub fn foot_path(layer: Layer, side: Side) -> EntityPath {
    join(&["world", layer.name(), "foot_paths", side.name()])
}

/// `plots/{stable_x|stable_y}/{layer}`.
pub fn stability(layer: Layer, axis: &str) -> EntityPath {
    join(&["plots", axis, layer.name()])
}

/// `plots/{stable_x|stable_y}/edge`: the +1 and -1 lines.
pub fn stability_edge(axis: &str) -> EntityPath {
    join(&["plots", axis, "edge"])
}

/// `plots/margin_mm/{layer}`.
pub fn margin_mm(layer: Layer) -> EntityPath {
    join(&["plots", "margin_mm", layer.name()])
}

/// `plots/joints_deg/{left|right}/{joint}/{layer}`.
pub fn joint_deg(layer: Layer, side: Side, joint: &str) -> EntityPath {
    join(&["plots", "joints_deg", side.name(), joint, layer.name()])
}

/// `plots/servo_deg/{left|right}/{joint}/{goal|set_point|angle}`: what the
/// joint's servo holds as its goal, its internal set point, and the joint angle.
pub fn servo_deg(side: Side, joint: &str, what: &str) -> EntityPath {
    join(&["plots", "servo_deg", side.name(), joint, what])
}

/// `lanes/{lane}`: a state lane.
pub fn lane(lane: Lane) -> EntityPath {
    join(&[LANES, lane.name()])
}

/// `events/{layer}`: the layer's text log.
pub fn events(layer: Layer) -> EntityPath {
    join(&["events", layer.name()])
}

/// `world/sim/contacts/{left|right}/{what}`: a simulated foot's contact
/// `points`, centre of pressure `cop` and normal `force` arrow.
pub fn contact(side: Side, what: &str) -> EntityPath {
    join(&["world", "sim", "contacts", side.name(), what])
}

/// `world/sim/cop`: the centre of pressure of all the feet's ground contacts.
pub fn cop() -> EntityPath {
    join(&["world", "sim", "cop"])
}

/// `plots/torso_deg/{roll|pitch}/{layer}`.
pub fn torso_deg(layer: Layer, axis: &str) -> EntityPath {
    join(&["plots", "torso_deg", axis, layer.name()])
}

/// `plots/torso_deg/{roll|pitch}/estimate`: the controller's tilt estimate,
/// beside the simulated torso's attitude.
pub fn tilt_estimate_deg(axis: &str) -> EntityPath {
    join(&["plots", "torso_deg", axis, "estimate"])
}

/// `plots/normal_force_n/{left|right}/sensed`: what the sole force sensor
/// read, beside the simulated contact force.
pub fn sensed_force_n(side: Side) -> EntityPath {
    join(&["plots", "normal_force_n", side.name(), "sensed"])
}

/// `{root}/{left|right}/sim`: a simulated per-foot series under `root`
/// ([`SLIP_MM`], [`NORMAL_FORCE_N`]).
pub fn per_foot(root: &str, side: Side) -> EntityPath {
    let mut parts: Vec<&str> = root.split('/').collect();
    parts.extend([side.name(), Layer::Sim.name()]);
    join(&parts)
}

/// `{root}/{left|right}/{joint}/sim`: a simulated per-joint series under
/// `root` ([`TRACKING_ERROR_DEG`], [`TORQUE_NM`]).
pub fn per_joint(root: &str, side: Side, joint: &str) -> EntityPath {
    let mut parts: Vec<&str> = root.split('/').collect();
    parts.extend([side.name(), joint, Layer::Sim.name()]);
    join(&parts)
}
