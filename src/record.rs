//! Rerun recordings (`.rrd`): the planned gait played by the kinematic robot
//! ([`record_plan`]), the simulated walk beside its prediction ([`record_sim`]),
//! and the drawing kit both use ([`Recorder`]).
//!
//! [`record_plan`] writes one file, headless (no viewer, no display): the robot's
//! links as their URDF visuals moving with the planned joints, the ground, the
//! planned foot paths, the COG ground point and the support polygon per sample,
//! the stability series, the planned joint angles, the support schedule, the
//! violations as events, and the scenario as a markdown document. Open it with
//! `rerun FILE.rrd` (the viewer of the same version, e.g. from
//! `pip install rerun-sdk==0.36.3`).
//!
//! [`record_sim`] writes the physics run (`biped_sim::SimRun`) the same way:
//! the simulated robot (posed by forward kinematics from the measured torso
//! pose and joint angles), a translucent ghost of the planned robot where the
//! simulation's prediction has it, each foot's contact points, centre of
//! pressure and normal-force arrow, both COGs and polygons, planned and actual
//! foot paths, predicted and simulated series, the tracking error and torque of
//! every joint, state lanes, the fall and the first disagreement as events, and
//! the scenario with the report's verdicts as markdown (see its docs).
//!
//! [`Recorder`] is the reusable half: it wraps a `rerun::RecordingStream` and
//! knows this project's entity paths, colours and the `sim_time` timeline. The
//! simulation recording calls the same methods with [`Layer::Sim`], so predicted
//! and simulated quantities land side by side in the same views, in two colours
//! ([`Layer::colour`]).
//!
//! # Time, frames and units
//!
//! * One timeline, [`TIMELINE`] = `sim_time`, a duration in seconds: the plan's
//!   `t_s` (walk time, 0 at the first sample). A simulation recording starts in
//!   the settle, at negative times, and ends after the hold. Rerun's wall-clock `log_time`
//!   timeline is switched off, so the recording's content depends only on its input.
//! * The world is Z-up, metres ([`ViewCoordinates::RIGHT_HAND_Z_UP`], logged once,
//!   static, at the root `/`); the ground is the plane z = 0.
//! * Series are in the units their path names say: `margin_mm`, `joints_deg`;
//!   `stable_x` / `stable_y` are the thesis's normalised positions (|v| <= 1 inside).
//!
//! # Where the kinematic robot stands
//!
//! A plan gives joint angles and foot targets relative to the torso (UKKS), not
//! a torso pose in the world. [`kinematic_world_from_ukks`] places it with one
//! rule: **the anchor foot stays where it is in the world**. The anchor is the
//! stance foot of the plan's first single-support phase (the left foot for the
//! thesis gait); it stays the anchor while the schedule has it on the ground and
//! passes to the other foot at the first sample where the schedule lifts it.
//! At t = 0 the world origin is on the ground directly below the UKKS origin
//! (world x, y = 0) and the height is chosen so that the anchor's sole bottom is
//! at z = 0: UKKS z above ground = -(sole bottom z in UKKS). Every later torso
//! pose is `world_from_anchor * ukks_from_anchor⁻¹`, so the torso advances with
//! the feet and nothing jumps when the anchor changes (its world pose is frozen
//! at the previous sample). Where the plan moves the anchor foot in UKKS while
//! it is down (the natural spline's 0.2 mm ringing), the torso moves instead;
//! where it moves the other foot below the ground, the recording shows the
//! penetration: this is the plan as planned, not as it would happen.
//!
//! The COG is drawn as the plan computes it: the COM's UKKS (x, y) dropped onto
//! the ground (the static test's assumption of an upright torso), and the polygon
//! is the plan's UKKS ground-plane polygon, both carried into the world with the
//! torso pose and drawn a millimetre above z = 0 so the ground does not hide them.
//!
//! # Entity paths
//!
//! | path | what | when |
//! |---|---|---|
//! | `/` | `ViewCoordinates` RIGHT_HAND_Z_UP | static |
//! | `world/ground`, `world/ground/grid`, `world/axes` | ground box, 50 mm grid, world axes | static |
//! | `world/{layer}/robot/{link}` | `Transform3D` world_from_link | per sample |
//! | `world/{layer}/robot/{link}/boxes` (`cylinders`, `spheres`) | the link's URDF visuals, in the link frame | static |
//! | `world/{layer}/cog`, `world/{layer}/com` | COG ground point, COM (3D) | per sample |
//! | `world/{layer}/polygon` | support polygon (closed line strip) | per sample |
//! | `world/{layer}/foot_paths/{left,right}` | foot target paths | static |
//! | `plots/stability/stable_{x,y}/{layer}` | `Scalars` | per sample |
//! | `plots/margin_mm/{layer}` | `Scalars`, signed COG margin | per sample |
//! | `plots/joints_deg/{left,right}/{joint}/{layer}` | `Scalars`, joint angle | per sample |
//! | `plots/states/{layer}/support`, `plots/states/{layer}/static` | `StateChange` (both/left/right, stable/unstable) | on change |
//! | `events/{layer}` | `TextLog`: support changes, violations | on event |
//! | `info/scenario` | `TextDocument` (markdown): scenario, parameters, verdicts | static |
//!
//! A simulation recording ([`record_sim`]) has, besides `world/sim/...` and
//! `world/plan/...` (the ghost) as above:
//!
//! | path | what | when |
//! |---|---|---|
//! | `world/sim/contacts/{left,right}/points` | the foot's ground contact points | per sample |
//! | `world/sim/contacts/{left,right}/cop`, `world/sim/cop` | centre of pressure per foot, of both | per sample |
//! | `world/sim/contacts/{left,right}/force` | normal force, a vertical arrow from the foot's CoP ([`FORCE_ARROW_M_PER_N`]) | per sample |
//! | `plots/torso_deg/{roll,pitch}/{layer}` | torso attitude (the plan's is 0: upright) | per sample |
//! | `plots/slip_mm/{left,right}/sim`, `plots/normal_force_n/{left,right}/sim` | slip in the contact episode, normal force | per sample |
//! | `plots/tracking_error_deg/{left,right}/{joint}/sim`, `plots/torque_nm/{left,right}/{joint}/sim` | target - measured, servo torque | per sample |
//! | `plots/states/sim/{contact,phase,verdict}` | feet in contact (both/left/right/none), settle/walk/hold, agrees/disagrees/fallen/blown up | on change |
//! | `world/plan/zmp`, `world/plan/zmp_path` | the planned ZMP in the world ([`ZMP_COLOUR`]), its path | per walk sample, static |
//! | `world/sim/capture_point` | the capture point c + c'/omega ([`CAPTURE_POINT_COLOUR`]) | per sample |
//! | `plots/zmp/gap_mm/plan`, `plots/zmp/error_mm/sim`, `plots/zmp/capture_margin_mm/sim` | planned \|zmp - cog\|, \|CoP - planned ZMP\|, capture-point margin | per sample |
//! | `events/sim` | also "balance lost" ([`biped_sim::balance`]) | on event |
//!
//! `{layer}` is `plan` (the prediction, [`PREDICTED`] colour) or `sim` (the
//! simulation, [`SIMULATED`] colour).
//!
//! # Layout (blueprint)
//!
//! The Rust SDK 0.36 can send a blueprint ([`rerun::blueprint`], "experimental"
//! in its docs); [`default_blueprint`] is written into every plan file and made the
//! active and default layout: the 3D view (origin `world`) with the support
//! state timeline, the events and the scenario document below it, and the time
//! series (stability, margin, left and right joints) on the right; the time
//! panel is set to `sim_time`. "Reset to default blueprint" in the viewer brings
//! it back. [`sim_blueprint`] is the same left column with more series tabs on
//! the right (torso, slip and foot loads; joints, tracking errors, torques per leg).
//!
//! # Limits
//!
//! * The sim crate reports per foot the contact points, the total normal force
//!   and the *magnitude* of the friction force, not per-point forces or the
//!   friction direction: the arrow is the normal force only (the friction
//!   magnitude is in its label).
//! * Rerun's own `set_duration_secs` cannot set negative times (it goes through
//!   `std::time::Duration`); [`Recorder::set_time_s`] sets nanoseconds directly.

use crate::scenario::Scenario;
use biped_gait::{Plan, Support};
use biped_model::{LegJoints, Robot, Shape, Side};
use biped_sim::{Phase, SimRun, SimSample};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use rerun::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial3DView, StateTimelineView, Tabs, TextDocumentView, TextLogView,
    TimePanel, TimeSeriesView, Vertical,
};
use rerun::{
    Arrows3D, Boxes3D, Cylinders3D, Ellipsoids3D, EntityPath, FillMode, LineStrips3D, Points3D, RecordingStream,
    Scalars, SeriesLines, StateChange, StateConfiguration, TextDocument, TextLog, Transform3D, ViewCoordinates,
};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The timeline every time-varying entity is logged on: walk time in seconds.
pub const TIMELINE: &str = "sim_time";

/// The application id of every recording (the viewer groups recordings by it).
pub const APPLICATION_ID: &str = "biped-testbed";

/// Colour of the predicted (planned) COG, polygon, foot paths and series (RGBA).
pub const PREDICTED: [u8; 4] = [30, 136, 229, 255];

/// Colour reserved for the simulated COG, polygon, contact paths and series (RGBA).
pub const SIMULATED: [u8; 4] = [229, 57, 53, 255];

/// Colour of a link visual whose URDF gives none (RGBA).
pub const DEFAULT_LINK_COLOUR: [u8; 4] = [180, 180, 185, 255];

/// Height above the ground at which ground markings (COG, polygon, paths) are drawn, m.
pub const MARKING_LIFT_M: f64 = 0.001;

/// Series colours of a leg's six joints, hip roll first (RGBA).
const JOINT_COLOURS: [[u8; 4]; 6] = [
    [31, 119, 180, 255],
    [255, 127, 14, 255],
    [44, 160, 44, 255],
    [214, 39, 40, 255],
    [148, 103, 189, 255],
    [140, 86, 75, 255],
];

/// Series colours of the left and the right foot (RGBA).
const FOOT_COLOURS: [[u8; 4]; 2] = [[66, 165, 245, 255], [255, 167, 38, 255]];

/// The support lane's states and colours (which feet are down).
const SUPPORT_STATES: &[(&str, [u8; 4])] =
    &[("both", [120, 120, 120, 255]), ("left", FOOT_COLOURS[0]), ("right", FOOT_COLOURS[1])];

/// What can go wrong while writing a recording.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum RecordError {
    /// The file cannot be created (folder missing, no permission).
    #[error("cannot create recording `{path}`: {message}")]
    Create {
        /// The file.
        path: String,
        /// Rerun's or the operating system's reason.
        message: String,
    },
    /// Rerun refused a logged value (a bug here, or a Rerun limit).
    #[error("cannot log `{entity}` to the recording: {message}")]
    Log {
        /// The entity path.
        entity: String,
        /// Rerun's reason.
        message: String,
    },
    /// The recording could not be written out completely.
    #[error("cannot finish recording `{path}`: {message}")]
    Finish {
        /// The file.
        path: String,
        /// Rerun's or the operating system's reason.
        message: String,
    },
    /// There is nothing to record.
    #[error("the plan has no samples: nothing to record")]
    EmptyPlan,
    /// The simulation recorded no sample.
    #[error("the simulation run has no samples: nothing to record")]
    EmptyRun,
}

/// Whose quantities an entity shows: the plan's prediction or the simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Layer {
    /// The plan (the static prediction, the kinematic robot).
    Plan,
    /// The physics simulation.
    Sim,
}

impl Layer {
    /// The path segment: `plan` or `sim`.
    pub fn name(self) -> &'static str {
        match self {
            Layer::Plan => "plan",
            Layer::Sim => "sim",
        }
    }

    /// The layer's colour: [`PREDICTED`] or [`SIMULATED`].
    pub fn colour(self) -> [u8; 4] {
        match self {
            Layer::Plan => PREDICTED,
            Layer::Sim => SIMULATED,
        }
    }

    /// The legend suffix: `predicted` or `simulated`.
    pub fn label(self) -> &'static str {
        match self {
            Layer::Plan => "predicted",
            Layer::Sim => "simulated",
        }
    }
}

/// The entity paths of this project's recordings, in one place (see the module docs).
pub mod paths {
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
    /// Root of the stability series (`stable_x`, `stable_y`).
    pub const STABILITY: &str = "plots/stability";
    /// Root of the margin series.
    pub const MARGIN_MM: &str = "plots/margin_mm";
    /// Root of the joint-angle series.
    pub const JOINTS_DEG: &str = "plots/joints_deg";
    /// Root of the state lanes (support, static stability, contact).
    pub const STATES: &str = "plots/states";
    /// Root of the event logs.
    pub const EVENTS: &str = "events";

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

    /// `world/{layer}/cog`: the COG on the ground.
    pub fn cog(layer: Layer) -> EntityPath {
        join(&["world", layer.name(), "cog"])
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

    /// `plots/stability/{stable_x|stable_y}/{layer}`.
    pub fn stability(layer: Layer, axis: &str) -> EntityPath {
        join(&["plots", "stability", axis, layer.name()])
    }

    /// `plots/margin_mm/{layer}`.
    pub fn margin_mm(layer: Layer) -> EntityPath {
        join(&["plots", "margin_mm", layer.name()])
    }

    /// `plots/joints_deg/{left|right}/{joint}/{layer}`.
    pub fn joint_deg(layer: Layer, side: Side, joint: &str) -> EntityPath {
        join(&["plots", "joints_deg", side.name(), joint, layer.name()])
    }

    /// `plots/states/{layer}/{name}`: a state lane (`support`, `static`, ...).
    pub fn state(layer: Layer, name: &str) -> EntityPath {
        join(&["plots", "states", layer.name(), name])
    }

    /// `events/{layer}`: the layer's text log.
    pub fn events(layer: Layer) -> EntityPath {
        join(&["events", layer.name()])
    }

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
}

/// How important an event is (a `TextLog` level).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventLevel {
    /// Something that happens as planned (a support change).
    Info,
    /// Something that is wrong (a violation, a fall).
    Warn,
    /// A failure (the simulation blew up).
    Error,
}

impl EventLevel {
    fn as_str(self) -> &'static str {
        match self {
            EventLevel::Info => rerun::components::TextLogLevel::INFO,
            EventLevel::Warn => rerun::components::TextLogLevel::WARN,
            EventLevel::Error => rerun::components::TextLogLevel::ERROR,
        }
    }
}

/// The ground as drawn: a thin box whose top face is z = 0 and a grid on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    /// World x range, m.
    pub x_range_m: (f64, f64),
    /// World y range, m.
    pub y_range_m: (f64, f64),
    /// Grid spacing, m (0 = no grid).
    pub grid_m: f64,
}

impl Ground {
    /// A ground around the given world points (the feet's paths), with `margin_m`
    /// on every side, at least 0.6 m x 0.4 m, grid every 50 mm.
    pub fn around(points: impl IntoIterator<Item = Point3<f64>>, margin_m: f64) -> Ground {
        let (mut x0, mut x1, mut y0, mut y1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for p in points {
            if p.x.is_finite() && p.y.is_finite() {
                x0 = x0.min(p.x);
                x1 = x1.max(p.x);
                y0 = y0.min(p.y);
                y1 = y1.max(p.y);
            }
        }
        let widen = |a: f64, b: f64, min: f64| {
            let (a, b) = (a - margin_m, b + margin_m);
            let grow = ((min - (b - a)) / 2.0).max(0.0);
            (a - grow, b + grow)
        };
        Ground { x_range_m: widen(x0, x1, 0.6), y_range_m: widen(y0, y1, 0.4), grid_m: 0.05 }
    }
}

/// How the SDK groups logged rows into chunks: no time-based flush (Rerun's
/// default ticks every 200 ms, which makes the chunking depend on the machine's
/// speed), one flush per 8 MiB of pending data and at [`Recorder::finish`].
/// Fewer, larger chunks: a third of the file size and half the logging time
/// of the default on a simulated walk.
const BATCHER: rerun::log::ChunkBatcherConfig = rerun::log::ChunkBatcherConfig {
    flush_tick: std::time::Duration::MAX,
    flush_num_bytes: 8 * 1024 * 1024,
    ..rerun::log::ChunkBatcherConfig::DEFAULT
};

/// Writes one `.rrd` file; the methods log this project's entities (see the module docs).
///
/// Create it with [`Recorder::create`], set the time with [`Recorder::set_time_s`]
/// before logging time-varying values, and end with [`Recorder::finish`], which
/// writes the file's footer (a file whose recorder was dropped without `finish`
/// is finished on drop too, but errors are then lost).
pub struct Recorder {
    rec: RecordingStream,
    path: PathBuf,
}

fn f3(p: &Point3<f64>) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}

fn quat_xyzw(iso: &Isometry3<f64>) -> rerun::Quaternion {
    let q = iso.rotation.quaternion();
    rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32])
}

fn rgba_u8(rgba: Option<[f64; 4]>, alpha: f64) -> [u8; 4] {
    match rgba {
        Some(c) => {
            let u = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
            [u(c[0]), u(c[1]), u(c[2]), u(c[3] * alpha)]
        }
        None => {
            let mut c = DEFAULT_LINK_COLOUR;
            c[3] = (f64::from(c[3]) * alpha.clamp(0.0, 1.0)).round() as u8;
            c
        }
    }
}

impl Recorder {
    /// Creates `path` (overwriting it) and writes the header, the recording's
    /// name and the [`default_blueprint`]. Headless: no viewer is started.
    /// Recording is forced on (the `RERUN=off` environment variable does not
    /// silently produce an empty file).
    pub fn create(path: &Path, recording_name: &str) -> Result<Recorder, RecordError> {
        Recorder::create_with_blueprint(path, recording_name, default_blueprint())
    }

    /// As [`Recorder::create`], with another layout (e.g. [`sim_blueprint`]).
    pub fn create_with_blueprint(
        path: &Path,
        recording_name: &str,
        blueprint: Blueprint,
    ) -> Result<Recorder, RecordError> {
        let rec = rerun::RecordingStreamBuilder::new(APPLICATION_ID)
            .enabled(true)
            .recording_name(recording_name)
            .batcher_config(BATCHER)
            .with_blueprint(blueprint)
            .save(path)
            .map_err(|e| RecordError::Create { path: path.display().to_string(), message: e.to_string() })?;
        // Wall-clock time would make every file different and says nothing about the walk.
        rec.set_log_time_enabled(false);
        Ok(Recorder { rec, path: path.to_path_buf() })
    }

    /// The underlying stream, for anything this type does not cover.
    pub fn stream(&self) -> &RecordingStream {
        &self.rec
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Sets the current time on the [`TIMELINE`] (`sim_time`), s; negative
    /// times (the settle before a simulated walk) included, rounded to the
    /// nanosecond. (`RecordingStream::set_duration_secs` goes through
    /// `std::time::Duration` and silently drops a negative time: the rows would
    /// land on no timeline.)
    pub fn set_time_s(&self, t_s: f64) {
        let nanos = (t_s * 1e9).round();
        // Durations beyond +-292 years do not exist here; saturate like Rerun's own columns.
        let nanos = nanos.clamp(-9.2e18, 9.2e18) as i64;
        self.rec.set_time(TIMELINE, rerun::TimeCell::from_duration_nanos(nanos));
    }

    fn log(&self, entity: impl Into<EntityPath>, what: &impl rerun::AsComponents) -> Result<(), RecordError> {
        let entity = entity.into();
        self.rec
            .log(entity.clone(), what)
            .map_err(|e| RecordError::Log { entity: entity.to_string(), message: e.to_string() })
    }

    fn log_static(&self, entity: impl Into<EntityPath>, what: &impl rerun::AsComponents) -> Result<(), RecordError> {
        let entity = entity.into();
        self.rec
            .log_static(entity.clone(), what)
            .map_err(|e| RecordError::Log { entity: entity.to_string(), message: e.to_string() })
    }

    /// The static scene: Z-up at the root, the ground (a box whose top is z = 0,
    /// and grid lines), the world axes (100 mm).
    pub fn log_static_scene(&self, ground: &Ground) -> Result<(), RecordError> {
        self.log_static(EntityPath::root(), &ViewCoordinates::RIGHT_HAND_Z_UP())?;
        let (x0, x1) = ground.x_range_m;
        let (y0, y1) = ground.y_range_m;
        let thickness = 0.004;
        let center = Point3::new((x0 + x1) / 2.0, (y0 + y1) / 2.0, -thickness / 2.0);
        self.log_static(
            paths::GROUND,
            &Boxes3D::from_centers_and_sizes([f3(&center)], [[(x1 - x0) as f32, (y1 - y0) as f32, thickness as f32]])
                .with_colors([[120u8, 125, 120, 255]])
                .with_fill_mode(FillMode::Solid),
        )?;
        if ground.grid_m > 0.0 {
            let z = 0.0002;
            let mut strips: Vec<Vec<[f32; 3]>> = Vec::new();
            let first = |a: f64| (a / ground.grid_m).ceil() as i64;
            let last = |b: f64| (b / ground.grid_m).floor() as i64;
            for i in first(x0)..=last(x1) {
                let x = i as f64 * ground.grid_m;
                strips.push(vec![[x as f32, y0 as f32, z], [x as f32, y1 as f32, z]]);
            }
            for j in first(y0)..=last(y1) {
                let y = j as f64 * ground.grid_m;
                strips.push(vec![[x0 as f32, y as f32, z], [x1 as f32, y as f32, z]]);
            }
            self.log_static(
                paths::GROUND_GRID,
                &LineStrips3D::new(strips).with_colors([[90u8, 95, 90, 255]]).with_radii([0.0004f32]),
            )?;
        }
        self.log_static(
            paths::WORLD_AXES,
            &Arrows3D::from_vectors([[0.1f32, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]])
                .with_colors([[230u8, 40, 40, 255], [40, 200, 40, 255], [40, 80, 230, 255]])
                .with_radii([0.001f32]),
        )?;
        Ok(())
    }

    /// The robot's visual geometry, static, under `world/{layer}/robot/{link}`:
    /// every link's URDF visuals (boxes, cylinders along their z axis, spheres)
    /// in the link frame, in their URDF colours with the alpha scaled by `alpha`
    /// (1 = as in the URDF; e.g. 0.35 for a ghost of the plan beside the simulation).
    pub fn log_robot_geometry(&self, layer: Layer, robot: &Robot, alpha: f64) -> Result<(), RecordError> {
        for link in robot_links(robot) {
            let mut boxes = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
            let mut cyl = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
            let mut spheres = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            for g in &link.visuals {
                let c = f3(&Point3::from(g.link_from_shape.translation.vector));
                let q = quat_xyzw(&g.link_from_shape);
                let colour = rgba_u8(g.rgba, alpha);
                match g.shape {
                    Shape::Box { size } => {
                        boxes.0.push(c);
                        boxes.1.push([size[0] as f32 / 2.0, size[1] as f32 / 2.0, size[2] as f32 / 2.0]);
                        boxes.2.push(q);
                        boxes.3.push(colour);
                        boxes.4.push(g.name.clone());
                    }
                    Shape::Cylinder { radius, length } => {
                        cyl.0.push(c);
                        cyl.1.push(length as f32);
                        cyl.2.push(radius as f32);
                        cyl.3.push(q);
                        cyl.4.push(colour);
                        cyl.5.push(g.name.clone());
                    }
                    Shape::Sphere { radius } => {
                        spheres.0.push(c);
                        spheres.1.push(radius as f32);
                        spheres.2.push(colour);
                        spheres.3.push(g.name.clone());
                    }
                }
            }
            if !boxes.0.is_empty() {
                self.log_static(
                    paths::link_visuals(layer, &link.name, "boxes"),
                    &Boxes3D::from_centers_and_half_sizes(boxes.0, boxes.1)
                        .with_quaternions(boxes.2)
                        .with_colors(boxes.3)
                        .with_labels(boxes.4)
                        .with_show_labels(false)
                        .with_fill_mode(FillMode::Solid),
                )?;
            }
            if !cyl.0.is_empty() {
                self.log_static(
                    paths::link_visuals(layer, &link.name, "cylinders"),
                    &Cylinders3D::from_lengths_and_radii(cyl.1, cyl.2)
                        .with_centers(cyl.0)
                        .with_quaternions(cyl.3)
                        .with_colors(cyl.4)
                        .with_labels(cyl.5)
                        .with_show_labels(false)
                        .with_fill_mode(FillMode::Solid),
                )?;
            }
            if !spheres.0.is_empty() {
                self.log_static(
                    paths::link_visuals(layer, &link.name, "spheres"),
                    &Ellipsoids3D::from_centers_and_radii(spheres.0, spheres.1)
                        .with_colors(spheres.2)
                        .with_labels(spheres.3)
                        .with_show_labels(false)
                        .with_fill_mode(FillMode::Solid),
                )?;
            }
        }
        Ok(())
    }

    /// The links' world poses at the current time: one `Transform3D`
    /// (world_from_link) per `(link name, pose)` on `world/{layer}/robot/{link}`.
    pub fn log_robot_pose<'a>(
        &self,
        layer: Layer,
        world_from_links: impl IntoIterator<Item = (&'a str, Isometry3<f64>)>,
    ) -> Result<(), RecordError> {
        for (name, pose) in world_from_links {
            let t = pose.translation.vector;
            self.log(
                paths::link(layer, name),
                &Transform3D::from_translation_rotation([t.x as f32, t.y as f32, t.z as f32], quat_xyzw(&pose)),
            )?;
        }
        Ok(())
    }

    /// The COG (a point on the ground), optionally the COM (3D) and the support
    /// polygon (a closed line strip on the ground) at the current time, in the
    /// layer's colour. Points are in the world; ground points are drawn
    /// [`MARKING_LIFT_M`] above z = 0. An empty polygon clears the previous one.
    pub fn log_cog_and_polygon(
        &self,
        layer: Layer,
        cog_in_world: Point3<f64>,
        com_in_world: Option<Point3<f64>>,
        polygon_in_world: &[Point3<f64>],
    ) -> Result<(), RecordError> {
        let colour = layer.colour();
        let lift = |p: &Point3<f64>| [p.x as f32, p.y as f32, (p.z + MARKING_LIFT_M) as f32];
        self.log(
            paths::cog(layer),
            &Points3D::new([lift(&cog_in_world)])
                .with_colors([colour])
                .with_radii([0.004f32])
                .with_labels([format!("COG ({})", layer.label())])
                .with_show_labels(false),
        )?;
        if let Some(com) = com_in_world {
            self.log(paths::com(layer), &Points3D::new([f3(&com)]).with_colors([colour]).with_radii([0.006f32]))?;
        }
        let mut strip: Vec<[f32; 3]> = polygon_in_world.iter().map(lift).collect();
        if let Some(first) = strip.first().copied() {
            strip.push(first);
        }
        self.log(paths::polygon(layer), &LineStrips3D::new([strip]).with_colors([colour]).with_radii([0.0012f32]))?;
        Ok(())
    }

    /// A simulated sample's ground contacts at the current time: per foot the
    /// contact points, the centre of pressure and the normal force as a vertical
    /// arrow from it ([`FORCE_ARROW_M_PER_N`]), and the centre of pressure of
    /// both feet; a foot without load clears its entities.
    pub fn log_contacts(&self, s: &SimSample) -> Result<(), RecordError> {
        for (f, side) in Side::BOTH.into_iter().enumerate() {
            let foot = &s.feet[f];
            let colour = FOOT_COLOURS[f];
            let points: Vec<[f32; 3]> = foot.contact_points_in_world.iter().map(f3).collect();
            self.log(
                paths::contact(side, "points"),
                &Points3D::new(points).with_colors([colour]).with_radii([0.0015f32]),
            )?;
            let cop: Vec<[f32; 3]> = foot.cop_in_world.iter().map(f3).collect();
            self.log(
                paths::contact(side, "cop"),
                &Points3D::new(cop.clone()).with_colors([colour]).with_radii([0.003f32]),
            )?;
            let arrow = [0.0, 0.0, (foot.normal_force_n * FORCE_ARROW_M_PER_N) as f32];
            let label = format!("{side}: N {:.1} N, T {:.1} N", foot.normal_force_n, foot.tangential_force_n);
            self.log(
                paths::contact(side, "force"),
                &Arrows3D::from_vectors(cop.iter().map(|_| arrow))
                    .with_origins(cop.clone())
                    .with_colors([colour])
                    .with_radii([0.001f32])
                    .with_labels(cop.iter().map(|_| label.clone()))
                    .with_show_labels(false),
            )?;
        }
        let cop: Vec<[f32; 3]> = s.cop_in_world.iter().map(f3).collect();
        self.log(paths::cop(), &Points3D::new(cop).with_colors([SIMULATED]).with_radii([0.005f32]))
    }

    /// Static foot paths (world points in time order), one line strip per foot.
    pub fn log_foot_paths(&self, layer: Layer, left: &[Point3<f64>], right: &[Point3<f64>]) -> Result<(), RecordError> {
        let mut colour = layer.colour();
        for (side, pts) in [(Side::Left, left), (Side::Right, right)] {
            // Left a little lighter than right, both in the layer's hue.
            colour[3] = if side == Side::Left { 255 } else { 170 };
            let strip: Vec<[f32; 3]> = pts.iter().map(f3).collect();
            self.log_static(
                paths::foot_path(layer, side),
                &LineStrips3D::new([strip])
                    .with_colors([colour])
                    .with_radii([0.0008f32])
                    .with_labels([format!("{} foot ({})", side.name(), layer.label())])
                    .with_show_labels(false),
            )?;
        }
        Ok(())
    }

    /// Names and colours a series (static `SeriesLines` on its path): the legend entry.
    pub fn style_series(&self, entity: impl Into<EntityPath>, name: &str, colour: [u8; 4]) -> Result<(), RecordError> {
        self.log_static(entity, &SeriesLines::new().with_names([name]).with_colors([colour]).with_widths([1.5f32]))
    }

    /// One scalar at the current time. Non-finite values are skipped (a gap in the plot).
    pub fn log_scalar(&self, entity: impl Into<EntityPath>, value: f64) -> Result<(), RecordError> {
        if value.is_finite() { self.log(entity, &Scalars::single(value)) } else { Ok(()) }
    }

    /// Declares a state lane's values and colours (static `StateConfiguration`).
    pub fn style_states(&self, entity: impl Into<EntityPath>, values: &[(&str, [u8; 4])]) -> Result<(), RecordError> {
        self.log_static(
            entity,
            &StateConfiguration::new()
                .with_values(values.iter().map(|(v, _)| *v))
                .with_labels(values.iter().map(|(v, _)| *v))
                .with_colors(values.iter().map(|(_, c)| rerun::Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3]))),
        )
    }

    /// A state lane changes to `state` at the current time (`StateChange`).
    pub fn log_state(&self, entity: impl Into<EntityPath>, state: &str) -> Result<(), RecordError> {
        self.log(entity, &StateChange::single(state))
    }

    /// An event at the current time on `events/{layer}` (a `TextLog` line).
    pub fn mark_event(&self, layer: Layer, level: EventLevel, text: &str) -> Result<(), RecordError> {
        self.log(paths::events(layer), &TextLog::new(text).with_level(level.as_str()))
    }

    /// A static markdown document (e.g. the scenario) at `entity`.
    pub fn log_markdown(&self, entity: impl Into<EntityPath>, markdown: &str) -> Result<(), RecordError> {
        self.log_static(entity, &TextDocument::from_markdown(markdown))
    }

    /// Flushes everything and closes the file (writes its footer). Returns the file size in bytes.
    pub fn finish(self) -> Result<u64, RecordError> {
        let Recorder { rec, path } = self;
        let err = |message: String| RecordError::Finish { path: path.display().to_string(), message };
        rec.flush_blocking().map_err(|e| err(e.to_string()))?;
        // Dropping the last handle joins the writer thread, which writes the footer.
        drop(rec);
        std::fs::metadata(&path).map(|m| m.len()).map_err(|e| err(e.to_string()))
    }
}

/// The layout of a plan recording: the 3D view and the plots (see the module docs).
pub fn default_blueprint() -> Blueprint {
    let stability = TimeSeriesView::new("stable_x, stable_y (|v| <= 1 inside)").with_origin(paths::STABILITY);
    let margin = TimeSeriesView::new("COG margin to the polygon edge (mm)").with_origin(paths::MARGIN_MM);
    let right = Vertical::new([
        ContainerLike::from(stability),
        ContainerLike::from(margin),
        per_leg_tabs(&[(paths::JOINTS_DEG, "joints (deg)")]),
    ]);
    layout("support and static stability", right)
}

/// The layout of a simulation recording: the 3D view (simulated robot, plan
/// ghost, contacts), the state lanes and events, and the predicted-vs-simulated
/// series in tabs (stability and margin; torso attitude, slip and foot loads;
/// joints, tracking errors and torques per leg).
pub fn sim_blueprint() -> Blueprint {
    let series = |title: &str, origin: &str| ContainerLike::from(TimeSeriesView::new(title).with_origin(origin));
    let right = Vertical::new([
        ContainerLike::from(Tabs::new([
            series("stable_x, stable_y (|v| <= 1 inside)", paths::STABILITY),
            series("COG margin to the polygon edge (mm)", paths::MARGIN_MM),
        ])),
        ContainerLike::from(Tabs::new([
            series("torso roll, pitch (deg)", paths::TORSO_DEG),
            series("slip per foot (mm)", paths::SLIP_MM),
            series("normal force per foot (N)", paths::NORMAL_FORCE_N),
        ])),
        per_leg_tabs(&[
            (paths::JOINTS_DEG, "joints (deg)"),
            (paths::TRACKING_ERROR_DEG, "tracking error (deg)"),
            (paths::TORQUE_NM, "motor torque (N m)"),
        ]),
    ]);
    layout("support, contact and agreement", right)
}

/// One tab per leg and per `(series root, title)`: `{root}/left`, `{root}/right`.
fn per_leg_tabs(roots: &[(&str, &str)]) -> ContainerLike {
    let views = roots.iter().flat_map(|(root, title)| {
        Side::BOTH.map(|side| {
            ContainerLike::from(
                TimeSeriesView::new(format!("{} leg {title}", side.name())).with_origin(format!("{root}/{side}")),
            )
        })
    });
    ContainerLike::from(Tabs::new(views))
}

/// The 3D view with the state lanes, the scenario and the events on the left, `right` on the right.
fn layout(states_title: &str, right: Vertical) -> Blueprint {
    let view3d = Spatial3DView::new("robot (world, Z up)").with_origin(paths::WORLD);
    let states = StateTimelineView::new(states_title).with_origin(paths::STATES);
    let events = TextLogView::new("events").with_origin(paths::EVENTS);
    let doc = TextDocumentView::new("scenario").with_origin(paths::SCENARIO_DOC);
    let left = Vertical::new([
        ContainerLike::from(view3d),
        ContainerLike::from(states),
        ContainerLike::from(Tabs::new([ContainerLike::from(doc), ContainerLike::from(events)])),
    ])
    .with_row_shares([0.62f32, 0.13, 0.25]);
    Blueprint::new(
        Horizontal::new([ContainerLike::from(left), ContainerLike::from(right)]).with_column_shares([0.58f32, 0.42]),
    )
    .with_time_panel(TimePanel::new().with_timeline(TIMELINE))
}

/// Every link of the robot with its name and visuals: the torso, then each leg's
/// six joint links and its sole, left leg first.
pub fn robot_links(robot: &Robot) -> Vec<&biped_model::LinkInertial> {
    let mut out = vec![&robot.torso];
    for leg in robot.legs() {
        out.extend(leg.links.iter());
        out.push(&leg.sole);
    }
    out
}

/// World poses of every link (same order as [`robot_links`]) for the torso pose
/// `world_from_ukks` and the joint angles of both legs: link k of a leg is joint
/// frame k (`Leg::frames`), the sole link is the foot frame.
pub fn link_poses_in_world<'r>(
    robot: &'r Robot,
    world_from_ukks: &Isometry3<f64>,
    q: [&LegJoints; 2],
) -> Vec<(&'r str, Isometry3<f64>)> {
    let mut out = vec![(robot.torso.name.as_str(), *world_from_ukks)];
    for (leg, q) in robot.legs().iter().zip(q) {
        let frames = leg.frames(q);
        let world_from_bbks = world_from_ukks * leg.ukks_from_bbks;
        for k in 0..6 {
            out.push((leg.links[k].name.as_str(), world_from_bbks * frames.bbks_from_joint[k]));
        }
        out.push((leg.sole.name.as_str(), world_from_bbks * frames.bbks_from_foot));
    }
    out
}

fn side_index(side: Side) -> usize {
    match side {
        Side::Left => 0,
        Side::Right => 1,
    }
}

fn other(side: Side) -> Side {
    match side {
        Side::Left => Side::Right,
        Side::Right => Side::Left,
    }
}

fn is_down(support: Support, side: Side) -> bool {
    match side {
        Side::Left => support.left_down(),
        Side::Right => support.right_down(),
    }
}

/// The kinematic robot's torso pose in the world per plan sample (the anchor-foot
/// rule of the module docs): the anchor foot stays fixed, its sole bottom on z = 0;
/// world x, y = 0 below the UKKS origin at the first sample.
pub fn kinematic_world_from_ukks(robot: &Robot, plan: &Plan) -> Vec<Isometry3<f64>> {
    let Some(first) = plan.samples.first() else { return Vec::new() };
    let ukks_from_foot = |i: usize, side: Side| {
        let leg = robot.leg(side);
        leg.ukks_from_bbks * leg.foot_in_bbks(&plan.samples[i].legs[side_index(side)].q)
    };
    let mut anchor = plan
        .samples
        .iter()
        .find_map(|s| match s.support {
            Support::Left => Some(Side::Left),
            Support::Right => Some(Side::Right),
            Support::Both => None,
        })
        .unwrap_or(Side::Left);
    if !is_down(first.support, anchor) {
        anchor = other(anchor);
    }
    let sole_bottom_in_ukks = ukks_from_foot(0, anchor) * Point3::new(0.0, 0.0, robot.leg(anchor).sole_z);
    let world_from_ukks0 = Isometry3::translation(0.0, 0.0, -sole_bottom_in_ukks.z);
    let mut world_from_anchor = world_from_ukks0 * ukks_from_foot(0, anchor);
    let mut out: Vec<Isometry3<f64>> = Vec::with_capacity(plan.samples.len());
    for (i, s) in plan.samples.iter().enumerate() {
        if i > 0 && !is_down(s.support, anchor) {
            let next = other(anchor);
            world_from_anchor = out[i - 1] * ukks_from_foot(i - 1, next);
            anchor = next;
        }
        out.push(world_from_anchor * ukks_from_foot(i, anchor).inverse());
    }
    out
}

/// What [`record_plan`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingSummary {
    /// The file.
    pub path: PathBuf,
    /// Number of plan samples recorded.
    pub samples: usize,
    /// First and last `sim_time`, s.
    pub time_range_s: (f64, f64),
    /// File size, bytes.
    pub bytes: u64,
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}")).unwrap_or_else(|| "—".into())
}

/// The plan's gait parameters as a markdown table (with its heading).
fn gait_table_md(plan: &Plan) -> String {
    use std::fmt::Write as _;
    let p = &plan.config.params;
    let mut md = String::from("## Gait parameters\n\n| parameter | value |\n|---|---|\n");
    for (k, v) in [
        ("step height h", format!("{} mm", p.step_height_m * 1e3)),
        ("step length l", format!("{} mm", p.step_length_m * 1e3)),
        ("lateral shift s", format!("{} mm", p.lateral_shift_m * 1e3)),
        ("lowering d", format!("{} mm", p.lowering_m * 1e3)),
        ("step duration t", format!("{} s", p.step_duration_s)),
        ("steps", p.steps.to_string()),
        ("interpolation", plan.config.interp.to_string()),
        ("sample spacing", format!("{} ms", plan.config.dt_s * 1e3)),
        ("knee", plan.config.knee.to_string()),
    ] {
        let _ = writeln!(md, "| {k} | {v} |");
    }
    md
}

/// The scenario's `[physics]` table as given, as a markdown TOML block (empty if there is none).
fn physics_md(scenario: &Scenario, heading: &str) -> String {
    let physics = toml::to_string(&scenario.physics_toml).unwrap_or_default();
    if physics.trim().is_empty() { String::new() } else { format!("\n## {heading}\n\n```toml\n{physics}```\n") }
}

/// The scenario, its parameters and the plan's verdicts as markdown: what the recording shows.
pub fn plan_markdown(plan: &Plan, scenario: &Scenario) -> String {
    use std::fmt::Write as _;
    let mut md = header_md(scenario, "The kinematic robot follows the planned joints (no physics).");
    md.push_str(&gait_table_md(plan));
    md.push_str(&plan_verdicts_md(plan));
    md.push_str(&physics_md(scenario, "Physics settings (for the simulation)"));
    let _ = writeln!(
        md,
        "\n## Reading the recording\n\n\
         * Timeline `sim_time` (s). World Z-up, metres, ground z = 0.\n\
         * Placement: the anchor (stance) foot is held fixed in the world, its sole on the ground; \
           the anchor passes to the other foot when the schedule lifts it.\n\
         * Blue = predicted (plan); red is reserved for the simulation.\n\
         * {STABILITY_NOTE}"
    );
    md
}

/// What `stable_x`, `stable_y` and `margin_mm` mean, for the documents.
const STABILITY_NOTE: &str = "`stable_x`, `stable_y`: the COG's normalised position on the polygon chords \
    (|v| <= 1 inside); `margin_mm`: signed distance of the COG to the polygon edge (positive inside).";

/// Title, description and source of the scenario, and `note` on what the robot shows.
fn header_md(scenario: &Scenario, note: &str) -> String {
    let mut md = format!("# {}\n\n", scenario.name);
    if !scenario.description.is_empty() {
        md.push_str(&format!("{}\n\n", scenario.description));
    }
    md.push_str(&format!("Source: `{}`. {note}\n\n", scenario.source));
    md
}

/// The plan's verdicts, its per-phase stability table and its violations.
fn plan_verdicts_md(plan: &Plan) -> String {
    use std::fmt::Write as _;
    let mut md = String::new();
    let t_end = plan.samples.last().map_or(0.0, |s| s.t_s);
    let _ = writeln!(md, "\n## Plan\n");
    let _ = writeln!(md, "* {} samples over {t_end:.3} s; {}", plan.samples.len(), plan.sampling_note);
    let _ = writeln!(
        md,
        "* statically stable: **{}**, IK ok: **{}**, joints in range: **{}**, smallest margin {:.1} mm",
        plan.statically_stable(),
        plan.ik_ok(),
        plan.limits_ok(),
        plan.min_margin_m() * 1e3
    );
    let _ = writeln!(md, "\n| support | samples | stable_x | stable_y | margin (mm) |\n|---|---|---|---|---|");
    for st in plan.phase_stats() {
        let r = |r: Option<(f64, f64)>, s: f64, d: usize| {
            r.map(|(a, b)| format!("{} .. {}", fmt_opt(Some(a * s), d), fmt_opt(Some(b * s), d)))
                .unwrap_or_else(|| "—".into())
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            st.support,
            st.samples,
            r(st.stable_x, 1.0, 2),
            r(st.stable_y, 1.0, 2),
            r(st.margin_m, 1e3, 1)
        );
    }
    let intervals = crate::plan_out::violation_intervals(plan);
    let _ = writeln!(md, "\n## Violations\n");
    if intervals.is_empty() {
        let _ = writeln!(md, "None.");
    }
    for iv in &intervals {
        let _ = writeln!(
            md,
            "* {:.2}..{:.2} s: {}{}{} ({} samples, worst {}) {}",
            iv.t_start_s,
            iv.t_end_s,
            iv.kind,
            iv.leg.map(|s| format!(", {s} leg")).unwrap_or_default(),
            iv.joint.as_ref().map(|j| format!(", {j}")).unwrap_or_default(),
            iv.samples,
            fmt_opt(iv.worst, 1),
            iv.detail
        );
    }
    md
}

/// Writes the recording of a plan to `path`: the kinematic robot following the
/// planned joints on the `sim_time` timeline, with the ground, the planned foot
/// paths, the COG and support polygon, the stability and joint series, the
/// support schedule, the violations and the scenario (see the module docs).
pub fn record_plan(
    robot: &Robot,
    plan: &Plan,
    scenario: &Scenario,
    path: &Path,
) -> Result<RecordingSummary, RecordError> {
    if plan.samples.is_empty() {
        return Err(RecordError::EmptyPlan);
    }
    let layer = Layer::Plan;
    let world_from_ukks = kinematic_world_from_ukks(robot, plan);
    let foot_paths: [Vec<Point3<f64>>; 2] = Side::BOTH.map(|side| {
        let leg = robot.leg(side);
        plan.samples
            .iter()
            .zip(&world_from_ukks)
            .map(|(s, w)| w * leg.ukks_from_bbks * s.legs[side_index(side)].target_in_bbks)
            .collect()
    });

    let rec = Recorder::create(path, &format!("plan: {}", scenario.name))?;
    rec.log_markdown(paths::SCENARIO_DOC, &plan_markdown(plan, scenario))?;
    rec.log_static_scene(&Ground::around(foot_paths.iter().flatten().copied(), 0.15))?;
    rec.log_robot_geometry(layer, robot, 1.0)?;
    rec.log_foot_paths(layer, &foot_paths[0], &foot_paths[1])?;

    // Series styles (legend names and colours).
    let colour = layer.colour();
    rec.style_series(paths::stability(layer, "stable_x"), &format!("stable_x ({})", layer.label()), colour)?;
    let mut colour_y = colour;
    colour_y[3] = 150;
    rec.style_series(paths::stability(layer, "stable_y"), &format!("stable_y ({})", layer.label()), colour_y)?;
    rec.style_series(paths::margin_mm(layer), &format!("margin mm ({})", layer.label()), colour)?;
    for leg in robot.legs() {
        for (k, j) in leg.joints.iter().enumerate() {
            rec.style_series(
                paths::joint_deg(layer, leg.side, &j.name),
                &format!("{} ({})", j.name, layer.label()),
                JOINT_COLOURS[k],
            )?;
        }
    }
    rec.style_states(paths::state(layer, "support"), SUPPORT_STATES)?;
    rec.style_states(
        paths::state(layer, "static"),
        &[("stable", [67, 160, 71, 255]), ("unstable", [229, 57, 53, 255])],
    )?;

    let intervals = crate::plan_out::violation_intervals(plan);
    let mut next_interval = 0;
    let mut last_support: Option<Support> = None;
    let mut last_stable: Option<bool> = None;
    for (i, s) in plan.samples.iter().enumerate() {
        rec.set_time_s(s.t_s);
        let w = &world_from_ukks[i];
        rec.log_robot_pose(layer, link_poses_in_world(robot, w, [&s.legs[0].q, &s.legs[1].q]))?;

        // The static test's picture, in the world: ground-plane UKKS points at the ground's height.
        let ground_z_in_ukks = (w.inverse() * Point3::origin()).z;
        let on_ground = |x: f64, y: f64| {
            let mut p = w * Point3::new(x, y, ground_z_in_ukks);
            p.z = 0.0;
            p
        };
        let cog = on_ground(s.com_in_ukks.x, s.com_in_ukks.y);
        let polygon: Vec<Point3<f64>> = s.polygon_in_ukks.iter().map(|p| on_ground(p.x, p.y)).collect();
        rec.log_cog_and_polygon(layer, cog, Some(w * s.com_in_ukks), &polygon)?;

        rec.log_scalar(paths::stability(layer, "stable_x"), s.stability.stable_x.unwrap_or(f64::NAN))?;
        rec.log_scalar(paths::stability(layer, "stable_y"), s.stability.stable_y.unwrap_or(f64::NAN))?;
        rec.log_scalar(paths::margin_mm(layer), s.stability.margin_m * 1e3)?;
        for (leg, ls) in robot.legs().iter().zip(&s.legs) {
            for (k, j) in leg.joints.iter().enumerate() {
                rec.log_scalar(paths::joint_deg(layer, leg.side, &j.name), ls.q[k].to_degrees())?;
            }
        }

        if last_support != Some(s.support) {
            rec.log_state(paths::state(layer, "support"), s.support.as_str())?;
            let text = match s.support {
                Support::Both => "double support".to_string(),
                Support::Left => "single support on the left foot (right foot swings)".to_string(),
                Support::Right => "single support on the right foot (left foot swings)".to_string(),
            };
            rec.mark_event(layer, EventLevel::Info, &format!("t = {:.2} s: {text}", s.t_s))?;
            last_support = Some(s.support);
        }
        if last_stable != Some(s.stability.stable) {
            rec.log_state(paths::state(layer, "static"), if s.stability.stable { "stable" } else { "unstable" })?;
            last_stable = Some(s.stability.stable);
        }
        while next_interval < intervals.len() && intervals[next_interval].t_start_s <= s.t_s {
            let iv = &intervals[next_interval];
            let text = format!(
                "t = {:.2}..{:.2} s: {}{}{} over {} samples (worst {}): {}",
                iv.t_start_s,
                iv.t_end_s,
                iv.kind,
                iv.leg.map(|s| format!(", {s} leg")).unwrap_or_default(),
                iv.joint.as_ref().map(|j| format!(", {j}")).unwrap_or_default(),
                iv.samples,
                fmt_opt(iv.worst, 1),
                iv.detail
            );
            rec.mark_event(layer, EventLevel::Warn, &text)?;
            next_interval += 1;
        }
    }
    let bytes = rec.finish()?;
    let t0 = plan.samples[0].t_s;
    let t1 = plan.samples[plan.samples.len() - 1].t_s;
    Ok(RecordingSummary { path: path.to_path_buf(), samples: plan.samples.len(), time_range_s: (t0, t1), bytes })
}

/// Length of a foot's normal-force arrow per newton, m (the 3 kg robot's weight, 30 N, is 60 mm).
pub const FORCE_ARROW_M_PER_N: f64 = 0.002;

/// World pose of UKKS from a simulated sample: the UKKS origin `torso_in_world`
/// and `R = RotZ(yaw) RotY(pitch) RotX(roll)` from `torso_rpy_rad`.
pub fn sim_world_from_ukks(s: &SimSample) -> Isometry3<f64> {
    let [roll, pitch, yaw] = s.torso_rpy_rad;
    Isometry3::from_parts(
        Translation3::from(s.torso_in_world.coords),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

/// The measured joint angles of a simulated sample as the two legs' `LegJoints`.
pub fn sim_leg_joints(s: &SimSample) -> [LegJoints; 2] {
    [LegJoints::from_fn(|k, _| s.q_rad[k]), LegJoints::from_fn(|k, _| s.q_rad[6 + k])]
}

/// The plan as the simulation predicts it, in the world: per plan sample the
/// UKKS origin of [`biped_sim::simulate::planned_ukks_origins`] (planted feet
/// do not slip, the torso stays upright), anchored where the simulation
/// anchored it, at the torso (UKKS origin) of the run's first walk sample
/// (t = 0, the settle's end). `None` when the run has no walk sample (a fall or
/// a blow-up in the settle).
pub fn predicted_ukks_origins(robot: &Robot, plan: &Plan, run: &SimRun) -> Option<Vec<Point3<f64>>> {
    let start = run.samples.iter().find(|s| s.phase == Phase::Walk)?.torso_in_world;
    Some(biped_sim::simulate::planned_ukks_origins(robot, plan, start))
}

/// The plan sample at or before walk time `t_s` (the first before the plan, the last after it).
fn plan_index_at(plan: &Plan, t_s: f64) -> usize {
    plan.samples.partition_point(|s| s.t_s <= t_s + 1e-9).max(1) - 1
}

/// The scenario, its parameters, the simulation's verdicts and the plan's as markdown.
pub fn sim_markdown(plan: &Plan, run: &SimRun, scenario: &Scenario) -> String {
    use std::fmt::Write as _;
    let r = &run.report;
    let mut md = header_md(
        scenario,
        "The robot is the rapier3d simulation, posed from the measured torso pose and joint angles; \
         the translucent ghost is the plan as predicted (planted feet, upright torso).",
    );
    md.push_str(&gait_table_md(plan));
    md.push_str(&physics_md(scenario, "Physics settings"));
    let yes = |b: bool| if b { "yes" } else { "no" };
    let opt_s = |t: Option<f64>| t.map_or("—".to_string(), |t| format!("{t:.3} s"));
    let _ = writeln!(md, "\n## Simulation\n\n| | |\n|---|---|");
    for (k, v) in [
        ("prediction held", format!("**{}**", yes(r.prediction_held))),
        ("fell", format!("**{}**{}", yes(r.fell), r.fall_time_s.map_or(String::new(), |t| format!(" at {t:.3} s")))),
        ("fall cause", r.fall_cause.clone().unwrap_or_else(|| "—".into())),
        (
            "numerical failure",
            format!("**{}** {}", yes(r.numerical_failure), r.numerical_failure_message.as_deref().unwrap_or("")),
        ),
        (
            "first disagreement",
            format!("{} {}", opt_s(r.first_disagreement_s), r.first_disagreement.as_deref().unwrap_or("")),
        ),
        ("first tipping / scuffing", format!("{} / {}", opt_s(r.first_tip_s), opt_s(r.first_scuff_s))),
        ("tipping / scuffing time", format!("{:.2} s / {:.2} s", r.tip_time_s, r.scuff_time_s)),
        ("distance walked", format!("{:.1} mm (predicted {:.1} mm)", r.distance_mm, r.predicted_distance_mm)),
        ("lateral / yaw drift", format!("{:.1} mm / {:.2} deg", r.lateral_drift_mm, r.yaw_drift_deg)),
        ("max torso tilt", format!("{:.2} deg", r.max_tilt_deg)),
        ("max slip left / right", format!("{:.2} / {:.2} mm", r.max_slip_mm.left, r.max_slip_mm.right)),
        (
            "min margin predicted / simulated",
            format!("{:.1} mm / {}", r.predicted_min_margin_mm, fmt_opt(r.simulated_min_margin_mm, 1) + " mm"),
        ),
        ("max COG error / CoP offset", format!("{:.1} mm / {:.1} mm", r.max_cog_error_mm, r.max_cop_offset_mm)),
        ("tracking error max / rms", format!("{:.2} / {:.2} deg", r.max_tracking_error_deg, r.rms_tracking_error_deg)),
        (
            "torque max / saturated",
            format!("{:.2} N m / {:.1} % of joint-steps", r.max_torque_nm, r.torque_saturation_ratio * 100.0),
        ),
        (
            "settle",
            format!("{:.2} s, sank {:.2} mm, tilt {:.2} deg", r.settle.settle_s, r.settle.sink_mm, r.settle.tilt_deg),
        ),
        (
            "physics",
            format!(
                "dt {} ms, {} solver iterations, {} steps, {:.3} s simulated",
                r.dt_s * 1e3,
                r.solver_iterations,
                r.steps,
                r.sim_time_s
            ),
        ),
        ("mass simulated / planned", format!("{:.3} kg / {:.3} kg", r.mass_kg, r.plan_mass_kg)),
    ] {
        let _ = writeln!(md, "| {k} | {v} |");
    }
    md.push_str(&plan_verdicts_md(plan));
    let _ = writeln!(
        md,
        "\n## Reading the recording\n\n\
         * Timeline `sim_time` (s): walk time, 0 at the plan's first sample. The simulation's samples \
           start in the settle (negative times) and end after the hold; the prediction (plan layer) covers the walk.\n\
         * World Z-up, metres, ground z = 0. Blue = predicted (plan), red = simulated.\n\
         * Contacts: per foot the contact points, the centre of pressure and its normal force as a \
           vertical arrow ({:.0} mm per N); `world/sim/cop` is the centre of pressure of both feet.\n\
         * Slip: net sole displacement in the current contact episode. Tracking error: target - measured.\n\
         * {STABILITY_NOTE}",
        FORCE_ARROW_M_PER_N * 1e3
    );
    md
}

/// Writes the recording of a simulated walk to `path`.
///
/// On the `sim_time` timeline (walk time, s), **settle included**: every
/// [`SimSample`] of the run is recorded, from the settle's first (negative t)
/// through the walk and the hold to the last (or the fall's). The predicted
/// (plan) layer starts at t = 0 and covers the plan's samples. In the world
/// (Z-up, m):
///
/// * `world/sim/robot/{link}`: every link's URDF visuals, posed by the model's
///   forward kinematics from the measured torso (UKKS origin and roll/pitch/yaw,
///   [`sim_world_from_ukks`]) and joint angles `q_rad`;
/// * `world/plan/robot/{link}`: a translucent ghost of the planned robot at the
///   predicted torso position ([`predicted_ukks_origins`], upright, planned joints);
/// * `world/sim/contacts/{left,right}/{points,cop,force}` and `world/sim/cop`;
/// * `world/{plan,sim}/cog`, `world/{plan,sim}/polygon`: the predicted COG and
///   the plan's polygon carried into the world, and the simulated COG over the
///   polygon of the feet in contact; `world/plan/com` the predicted COM;
/// * `world/{plan,sim}/foot_paths/{left,right}`: the planned foot-frame paths
///   and the simulated ones (static).
///
/// Series under `plots/` (predicted and simulated stability, margin, torso
/// roll/pitch, joint angles; simulated slip, normal force, tracking error and
/// torque per joint), state lanes (`plots/states/plan/support`,
/// `plots/states/sim/{contact,phase,verdict}`), events (`events/sim`: walk
/// start and end, first disagreement, first tipping and scuffing, fall,
/// blow-up) and the markdown document `info/scenario`.
pub fn record_sim(
    robot: &Robot,
    plan: &Plan,
    run: &SimRun,
    scenario: &Scenario,
    path: &Path,
) -> Result<RecordingSummary, RecordError> {
    let (Some(first), Some(last)) = (run.samples.first(), run.samples.last()) else {
        return Err(RecordError::EmptyRun);
    };
    if plan.samples.is_empty() {
        return Err(RecordError::EmptyPlan);
    }
    let origins = predicted_ukks_origins(robot, plan, run);
    let planned_feet: [Vec<Point3<f64>>; 2] = Side::BOTH.map(|side| {
        let leg = robot.leg(side);
        origins
            .iter()
            .flat_map(|o| {
                plan.samples.iter().zip(o).map(|(s, o)| o + (leg.ukks_from_bbks * s.leg(side).target_in_bbks).coords)
            })
            .collect()
    });
    let sim_feet: [Vec<Point3<f64>>; 2] =
        [0, 1].map(|f| run.samples.iter().map(|s| s.feet[f].world_from_foot * Point3::origin()).collect());

    let rec = Recorder::create_with_blueprint(path, &format!("simulate: {}", scenario.name), sim_blueprint())?;
    rec.log_markdown(paths::SCENARIO_DOC, &sim_markdown(plan, run, scenario))?;
    let all_feet = planned_feet.iter().chain(&sim_feet).flatten().copied();
    rec.log_static_scene(&Ground::around(all_feet, 0.15))?;
    rec.log_robot_geometry(Layer::Sim, robot, 1.0)?;
    rec.log_robot_geometry(Layer::Plan, robot, GHOST_ALPHA)?;
    rec.log_foot_paths(Layer::Plan, &planned_feet[0], &planned_feet[1])?;
    rec.log_foot_paths(Layer::Sim, &sim_feet[0], &sim_feet[1])?;
    style_sim_series(&rec, robot)?;

    let mut last_contact: Option<&str> = None;
    let mut last_phase: Option<Phase> = None;
    let mut last_support: Option<Support> = None;
    let mut plan_done: Option<usize> = None;
    for s in &run.samples {
        rec.set_time_s(s.t_s);
        let w = sim_world_from_ukks(s);
        let q = sim_leg_joints(s);
        rec.log_robot_pose(Layer::Sim, link_poses_in_world(robot, &w, [&q[0], &q[1]]))?;
        let polygon: Vec<Point3<f64>> = s.polygon_in_world.iter().map(|p| Point3::new(p.x, p.y, 0.0)).collect();
        rec.log_cog_and_polygon(Layer::Sim, Point3::new(s.cog_in_world.x, s.cog_in_world.y, 0.0), None, &polygon)?;
        rec.log_contacts(s)?;
        log_stability(&rec, Layer::Sim, &s.stability)?;
        rec.log_scalar(paths::torso_deg(Layer::Sim, "roll"), s.torso_rpy_rad[0].to_degrees())?;
        rec.log_scalar(paths::torso_deg(Layer::Sim, "pitch"), s.torso_rpy_rad[1].to_degrees())?;
        for (f, side) in Side::BOTH.into_iter().enumerate() {
            rec.log_scalar(paths::per_foot(paths::SLIP_MM, side), s.feet[f].slip_m * 1e3)?;
            rec.log_scalar(paths::per_foot(paths::NORMAL_FORCE_N, side), s.feet[f].normal_force_n)?;
        }
        for (l, leg) in robot.legs().iter().enumerate() {
            for (k, j) in leg.joints.iter().enumerate() {
                let i = 6 * l + k;
                rec.log_scalar(paths::joint_deg(Layer::Sim, leg.side, &j.name), s.q_rad[i].to_degrees())?;
                rec.log_scalar(
                    paths::per_joint(paths::TRACKING_ERROR_DEG, leg.side, &j.name),
                    (s.q_target_rad[i] - s.q_rad[i]).to_degrees(),
                )?;
                rec.log_scalar(paths::per_joint(paths::TORQUE_NM, leg.side, &j.name), s.torque_nm[i])?;
            }
        }
        let contact = match (s.feet[0].contact, s.feet[1].contact) {
            (true, true) => "both",
            (true, false) => "left",
            (false, true) => "right",
            (false, false) => "none",
        };
        if last_contact != Some(contact) {
            rec.log_state(paths::state(Layer::Sim, "contact"), contact)?;
            last_contact = Some(contact);
        }
        if last_phase != Some(s.phase) {
            rec.log_state(paths::state(Layer::Sim, "phase"), s.phase.as_str())?;
            last_phase = Some(s.phase);
        }

        // The prediction at the walk's samples (the plan's grid).
        let Some(origins) = &origins else { continue };
        if s.phase != Phase::Walk {
            continue;
        }
        let i = plan_index_at(plan, s.t_s);
        if plan_done.is_some_and(|d| d >= i) {
            continue; // a fall's own sample between two plan samples
        }
        plan_done = Some(i);
        let ps = &plan.samples[i];
        let o = origins[i];
        rec.log_robot_pose(
            Layer::Plan,
            link_poses_in_world(robot, &Isometry3::from(Translation3::from(o.coords)), [&ps.legs[0].q, &ps.legs[1].q]),
        )?;
        let polygon: Vec<Point3<f64>> =
            ps.polygon_in_ukks.iter().map(|p| Point3::new(o.x + p.x, o.y + p.y, 0.0)).collect();
        let cog = Point3::new(s.predicted_cog_in_world.x, s.predicted_cog_in_world.y, 0.0);
        rec.log_cog_and_polygon(Layer::Plan, cog, Some(o + ps.com_in_ukks.coords), &polygon)?;
        log_stability(&rec, Layer::Plan, &s.predicted_stability)?;
        // The static model's torso is upright.
        rec.log_scalar(paths::torso_deg(Layer::Plan, "roll"), 0.0)?;
        rec.log_scalar(paths::torso_deg(Layer::Plan, "pitch"), 0.0)?;
        for (leg, ls) in robot.legs().iter().zip(&ps.legs) {
            for (k, j) in leg.joints.iter().enumerate() {
                rec.log_scalar(paths::joint_deg(Layer::Plan, leg.side, &j.name), ls.q[k].to_degrees())?;
            }
        }
        if last_support != Some(ps.support) {
            rec.log_state(paths::state(Layer::Plan, "support"), ps.support.as_str())?;
            last_support = Some(ps.support);
        }
    }
    log_sim_events(&rec, plan, run)?;
    log_balance(&rec, robot, plan, run)?;
    let bytes = rec.finish()?;
    Ok(RecordingSummary {
        path: path.to_path_buf(),
        samples: run.samples.len(),
        time_range_s: (first.t_s, last.t_s),
        bytes,
    })
}

/// Colour of the planned ZMP (orange, beside the COGs' blue and red).
pub const ZMP_COLOUR: [u8; 4] = [251, 140, 0, 255];
/// Colour of the capture point (purple).
pub const CAPTURE_POINT_COLOUR: [u8; 4] = [142, 36, 170, 255];

/// The dynamic prediction beside the static one ([`biped_gait::zmp`],
/// [`biped_sim::balance`]): the planned ZMP and its path, the capture point,
/// the static-to-dynamic gap, the ZMP error and the capture margin as series,
/// and the balance-lost event. A run without a planned ZMP (no interpolation)
/// gets the capture point and its margin only.
fn log_balance(rec: &Recorder, robot: &Robot, plan: &Plan, run: &SimRun) -> Result<(), RecordError> {
    use biped_sim::balance::{BalanceConfig, balance_rows, balance_samples};
    let zmp = biped_gait::planned_zmp(robot, plan).ok().flatten();
    let samples = balance_samples(robot, plan, zmp.as_deref(), &run.samples);
    let rows = balance_rows(&samples, &BalanceConfig::default());
    let (gap, error, margin) = ("plots/zmp/gap_mm/plan", "plots/zmp/error_mm/sim", "plots/zmp/capture_margin_mm/sim");
    rec.style_series(gap, "|zmp - cog| planned (mm)", ZMP_COLOUR)?;
    rec.style_series(error, "|CoP - planned ZMP| (mm)", SIMULATED)?;
    rec.style_series(margin, "capture point margin (mm)", CAPTURE_POINT_COLOUR)?;
    let lift = |p: nalgebra::Point2<f64>| [p.x as f32, p.y as f32, 0.001f32];
    let mut path = Vec::new();
    for ((s, b), r) in run.samples.iter().zip(&samples).zip(&rows) {
        rec.set_time_s(s.t_s);
        if let Some(z) = b.planned_zmp_in_world {
            path.push(lift(z));
            rec.log("world/plan/zmp", &Points3D::new([lift(z)]).with_colors([ZMP_COLOUR]).with_radii([0.004f32]))?;
            let i = plan.samples.partition_point(|p| p.t_s <= s.t_s + 1e-9).max(1) - 1;
            if let Some(zs) = zmp.as_ref().and_then(|z| z.get(i)) {
                rec.log_scalar(gap, zs.gap_m * 1e3)?;
            }
        }
        if r.capture_point_in_world.x.is_finite() {
            rec.log(
                "world/sim/capture_point",
                &Points3D::new([lift(r.capture_point_in_world)])
                    .with_colors([CAPTURE_POINT_COLOUR])
                    .with_radii([0.004f32]),
            )?;
        }
        if let Some(e) = r.zmp_error_m {
            rec.log_scalar(error, e * 1e3)?;
        }
        rec.log_scalar(margin, r.capture_margin_m * 1e3)?;
    }
    if !path.is_empty() {
        rec.log_static(
            "world/plan/zmp_path",
            &LineStrips3D::new([path]).with_colors([ZMP_COLOUR]).with_radii([0.0008f32]),
        )?;
    }
    if let Some(t) = run.report.balance.balance_lost_s {
        rec.set_time_s(t);
        rec.mark_event(
            Layer::Sim,
            EventLevel::Warn,
            "balance lost: the capture point outside the feet's polygon and the CoP at its edge for 100 ms",
        )?;
    }
    Ok(())
}

/// Alpha of the planned robot's ghost beside the simulated one.
pub const GHOST_ALPHA: f64 = 0.3;

/// `stable_x`, `stable_y` (gaps where undefined) and `margin_mm` (a gap without a polygon) of a layer.
fn log_stability(rec: &Recorder, layer: Layer, st: &biped_gait::Stability) -> Result<(), RecordError> {
    rec.log_scalar(paths::stability(layer, "stable_x"), st.stable_x.unwrap_or(f64::NAN))?;
    rec.log_scalar(paths::stability(layer, "stable_y"), st.stable_y.unwrap_or(f64::NAN))?;
    rec.log_scalar(paths::margin_mm(layer), st.margin_m * 1e3)
}

/// Legend names and colours of the simulation recording's series, and its state lanes.
fn style_sim_series(rec: &Recorder, robot: &Robot) -> Result<(), RecordError> {
    for layer in [Layer::Plan, Layer::Sim] {
        let colour = layer.colour();
        let mut faded = colour;
        faded[3] = 150;
        for (axis, c) in [("stable_x", colour), ("stable_y", faded)] {
            rec.style_series(paths::stability(layer, axis), &format!("{axis} ({})", layer.label()), c)?;
        }
        rec.style_series(paths::margin_mm(layer), &format!("margin mm ({})", layer.label()), colour)?;
        for (axis, c) in [("roll", colour), ("pitch", faded)] {
            rec.style_series(paths::torso_deg(layer, axis), &format!("torso {axis} ({})", layer.label()), c)?;
        }
    }
    for side in Side::BOTH {
        for root in [paths::SLIP_MM, paths::NORMAL_FORCE_N] {
            rec.style_series(paths::per_foot(root, side), &format!("{side} foot"), FOOT_COLOURS[side_index(side)])?;
        }
    }
    for leg in robot.legs() {
        for (k, j) in leg.joints.iter().enumerate() {
            for layer in [Layer::Plan, Layer::Sim] {
                let mut c = JOINT_COLOURS[k];
                if layer == Layer::Plan {
                    c[3] = 110;
                }
                rec.style_series(
                    paths::joint_deg(layer, leg.side, &j.name),
                    &format!("{} ({})", j.name, layer.label()),
                    c,
                )?;
            }
            rec.style_series(
                paths::per_joint(paths::TRACKING_ERROR_DEG, leg.side, &j.name),
                &j.name,
                JOINT_COLOURS[k],
            )?;
            rec.style_series(paths::per_joint(paths::TORQUE_NM, leg.side, &j.name), &j.name, JOINT_COLOURS[k])?;
        }
    }
    rec.style_states(paths::state(Layer::Plan, "support"), SUPPORT_STATES)?;
    let mut contact = SUPPORT_STATES.to_vec();
    contact.push(("none", [229, 57, 53, 255]));
    rec.style_states(paths::state(Layer::Sim, "contact"), &contact)?;
    rec.style_states(
        paths::state(Layer::Sim, "phase"),
        &[("settle", [158, 158, 158, 255]), ("walk", [67, 160, 71, 255]), ("hold", [120, 144, 156, 255])],
    )?;
    rec.style_states(
        paths::state(Layer::Sim, "verdict"),
        &[
            ("agrees", [67, 160, 71, 255]),
            ("disagrees", [251, 140, 0, 255]),
            ("fallen", [229, 57, 53, 255]),
            ("blown up", [106, 27, 154, 255]),
        ],
    )
}

/// The run's events on `events/sim` and the `plots/states/sim/verdict` lane, each at its own time.
fn log_sim_events(rec: &Recorder, plan: &Plan, run: &SimRun) -> Result<(), RecordError> {
    let r = &run.report;
    let Some(first) = run.samples.first() else { return Ok(()) };
    let t_end = plan.samples.last().map_or(0.0, |s| s.t_s);
    // (time, level, new verdict state, text)
    let mut events: Vec<(f64, EventLevel, Option<&str>, String)> =
        vec![(first.t_s, EventLevel::Info, Some("agrees"), "settle starts".into())];
    if run.samples.iter().any(|s| s.phase == Phase::Walk) {
        let text = format!(
            "walk starts (the settle sank the torso {:.2} mm, tilt {:.2} deg)",
            r.settle.sink_mm, r.settle.tilt_deg
        );
        events.push((0.0, EventLevel::Info, None, text));
    }
    if r.completed {
        let text = format!("walk ends ({:.1} mm walked, {:.1} mm predicted)", r.distance_mm, r.predicted_distance_mm);
        events.push((t_end, EventLevel::Info, None, text));
    }
    if let Some(t) = r.first_tip_s {
        events.push((t, EventLevel::Warn, None, "first tipping (a planned stance foot off the ground)".into()));
    }
    if let Some(t) = r.first_scuff_s {
        events.push((t, EventLevel::Warn, None, "first scuffing (a planned swing foot on the ground)".into()));
    }
    if let (Some(t), Some(what)) = (r.first_disagreement_s, &r.first_disagreement) {
        events.push((t, EventLevel::Warn, Some("disagrees"), format!("first disagreement with the plan: {what}")));
    }
    if let (Some(t), Some(cause)) = (r.fall_time_s, &r.fall_cause) {
        events.push((t, EventLevel::Error, Some("fallen"), format!("FALL: {cause}")));
    }
    if let Some(t) = r.numerical_failure_time_s {
        let text = format!(
            "numerical failure, the run says nothing about the robot: {}",
            r.numerical_failure_message.as_deref().unwrap_or("")
        );
        events.push((t, EventLevel::Error, Some("blown up"), text));
    }
    for (t, level, state, text) in events {
        rec.set_time_s(t);
        if let Some(state) = state {
            rec.log_state(paths::state(Layer::Sim, "verdict"), state)?;
        }
        rec.mark_event(Layer::Sim, level, &format!("t = {t:.3} s: {text}"))?;
    }
    Ok(())
}

/// Whether a Rerun viewer can be started: the path of the `rerun` executable
/// found on `PATH`, or a message that says how to get one (for a `--spawn` flag).
pub fn spawn_viewer_available() -> Result<PathBuf, String> {
    let exe = format!("rerun{}", std::env::consts::EXE_SUFFIX);
    let path_var = std::env::var_os("PATH").unwrap_or_default();
    for dir in std::env::split_paths(&path_var) {
        let candidate = dir.join(&exe);
        if candidate.is_file() {
            return Ok(candidate);
        }
    }
    Err("no `rerun` executable on PATH: install the viewer of the recording's version with \
         `python3 -m pip install rerun-sdk==0.36.3` (or `bash .ci/install-rerun.sh`), \
         or open the .rrd file later with `rerun FILE.rrd`"
        .to_string())
}

/// Starts the Rerun viewer on a written recording (`rerun FILE`), detached.
/// Errors with [`spawn_viewer_available`]'s message when there is no viewer.
pub fn open_in_viewer(path: &Path) -> Result<std::process::Child, String> {
    let exe = spawn_viewer_available()?;
    std::process::Command::new(&exe)
        .arg(path)
        .stdin(std::process::Stdio::null())
        .spawn()
        .map_err(|e| format!("cannot start `{} {}`: {e}", exe.display(), path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use biped_gait::PlanConfig;

    fn one_step() -> (Robot, Plan) {
        let robot = Robot::thesis();
        let mut cfg = PlanConfig::thesis();
        cfg.params.steps = 2;
        let plan = biped_gait::plan(&robot, &cfg).unwrap();
        (robot, plan)
    }

    #[test]
    fn anchor_foot_stays_put_with_its_sole_on_the_ground() {
        let (robot, plan) = one_step();
        let w = kinematic_world_from_ukks(&robot, &plan);
        assert_eq!(w.len(), plan.samples.len());
        assert!(w[0].translation.x.abs() < 1e-12 && w[0].translation.y.abs() < 1e-12);
        for side in Side::BOTH {
            let leg = robot.leg(side);
            let mut fixed: Option<Point3<f64>> = None;
            for (i, s) in plan.samples.iter().enumerate() {
                let stance = match s.support {
                    Support::Left => Side::Left,
                    Support::Right => Side::Right,
                    Support::Both => {
                        fixed = None;
                        continue;
                    }
                };
                if stance != side {
                    continue;
                }
                let sole = w[i]
                    * leg.ukks_from_bbks
                    * leg.foot_in_bbks(&s.legs[side_index(side)].q)
                    * Point3::new(0.0, 0.0, leg.sole_z);
                assert!(sole.z.abs() < 1e-3, "{side} stance sole {:.4} m off the ground at t = {}", sole.z, s.t_s);
                let f = *fixed.get_or_insert(sole);
                assert!((sole - f).norm() < 1e-9, "{side} stance foot slid at t = {}", s.t_s);
            }
        }
    }

    #[test]
    fn torso_advances_with_the_feet() {
        let (robot, plan) = one_step();
        let w = kinematic_world_from_ukks(&robot, &plan);
        let dx = w.last().unwrap().translation.x - w[0].translation.x;
        // Two steps (half, half) of l = 30 mm: the body ends 30 mm ahead.
        assert!((dx - plan.config.params.step_length_m).abs() < 2e-3, "torso moved {dx} m");
        let poses = link_poses_in_world(&robot, &w[0], [&plan.samples[0].legs[0].q, &plan.samples[0].legs[1].q]);
        assert_eq!(poses.len(), robot_links(&robot).len());
    }

    #[test]
    fn every_link_has_a_visual_to_draw() {
        let robot = Robot::thesis();
        let links = robot_links(&robot);
        assert_eq!(links.len(), 15, "torso + per leg 6 joint links and the sole");
        for l in links {
            assert!(!l.visuals.is_empty(), "link {} has no visual: the viewer would not show it", l.name);
        }
    }

    #[test]
    fn ground_covers_the_points_with_a_margin() {
        let g = Ground::around([Point3::new(0.5, -0.1, 0.0), Point3::new(-0.1, 0.2, 0.0)], 0.1);
        assert!(g.x_range_m.0 <= -0.2 && g.x_range_m.1 >= 0.6);
        assert!(g.y_range_m.0 <= -0.2 && g.y_range_m.1 >= 0.3);
    }
}
