//! Rerun recordings (`.rrd`): the planned gait played by the kinematic robot
//! ([`record_plan`]), the simulated walk beside its prediction ([`record_sim`]),
//! and the drawing kit both use ([`Recorder`]).
//!
//! [`record_plan`] writes one file, headless (no viewer, no display): the robot's
//! links as their URDF visuals moving with the planned joints, the ground, the
//! planned foot paths, the COG and the support polygon per sample, the
//! stability series, the planned joint angles, the support schedule, the
//! violations as events, and the scenario as a markdown document. Open it with
//! `rerun FILE.rrd` (the viewer of the same version, e.g. from
//! `pip install rerun-sdk==0.36.3`).
//!
//! [`record_sim`] writes the physics run (`biped_sim::SimRun`) the same way:
//! the simulated robot (posed by forward kinematics from the measured torso
//! pose and joint angles), a blue wireframe ghost of the planned robot where
//! the simulation's prediction has it, each foot's contact points, centre of
//! pressure and normal-force arrow, both COGs and polygons, planned and actual
//! foot paths, predicted and simulated series, the tracking error and torque of
//! every joint, state lanes, the fall and the first disagreement as events, and
//! the scenario with the report's verdicts and a colour legend as markdown.
//!
//! # Where what is
//!
//! | file | holds |
//! |---|---|
//! | `mod.rs` | this overview, errors, [`Layer`], the colours, the viewer launcher |
//! | [`paths`] (`paths.rs`) | every entity path, and the table of them |
//! | `recorder.rs` | [`Recorder`]: the file, the timeline, series, states, events, documents |
//! | `scene.rs` | the drawing layers of the 3D view: ground, COG, polygon, contacts, foot paths |
//! | `robot.rs` | the robot's links: geometry, poses from joint angles, the simulated torso pose |
//! | `blueprint.rs` | the layouts ([`default_blueprint`], [`sim_blueprint`]) with camera, plot ranges, legends |
//! | `plan.rs` | [`record_plan`]: the kinematic robot placed in the world by the plan's planted feet |
//! | `sim.rs` | [`record_sim`]: the simulation and its prediction |
//! | `balance.rs` | the dynamic prediction: planned ZMP, capture point, their series, balance lost |
//! | `doc.rs` | the markdown documents ([`plan_markdown`], [`sim_markdown`]) with the colour legend |
//!
//! **Adding a layer** (as `balance.rs` adds the ZMP and the capture point): a
//! path in [`paths`], a colour here, one `Recorder::log_*` method (in `scene.rs`
//! for a per-sample 3D layer, each logging at the current time and clearing
//! itself with an empty value, or a file of its own), its call in `sim.rs` /
//! `plan.rs`, a view in `blueprint.rs` for new series, a line in
//! [`legend_md`], and the path in `tests/rerun_recording.rs`.
//!
//! # Time, frames and units
//!
//! * One timeline, [`TIMELINE`] = `sim_time`, a duration in seconds: the plan's
//!   `t_s` (walk time, 0 at the first sample). A simulation recording starts in
//!   the settle, at negative times, and ends after the hold. Rerun's wall-clock `log_time`
//!   timeline is switched off, so the recording's content depends only on its input.
//! * The world is Z-up, metres ([`rerun::ViewCoordinates::RIGHT_HAND_Z_UP`], logged once,
//!   static, at the root `/`); the ground is the plane z = 0.
//! * The ground picture (COGs, polygons, contact points, centres of pressure)
//!   is drawn [`MARKING_LIFT_M`] = 10 mm above the ground, on top of the 8 mm
//!   sole plates, so the soles do not hide it; the 3D positions (COM, force
//!   arrows' tops, the robot) are drawn where they are.
//! * Series are in the units their path names say: `margin_mm`, `joints_deg`;
//!   `stable_x` / `stable_y` are the thesis's normalised positions (|v| <= 1 inside).
//!
//! # Where the kinematic robot stands
//!
//! A plan gives joint angles and foot targets relative to the torso (UKKS), not
//! a torso pose in the world. Both recordings place it with the one rule the
//! simulation's prediction uses, [`biped_gait::planned_ukks_origins`] (the sim
//! crate's `simulate::planned_ukks_origins` re-exports it): a foot the plan has down
//! at a sample and the one before is planted and stays where it is in the
//! world; the torso (upright, UKKS axes = world axes) sits where the planted
//! feet's UKKS positions meet their world positions (their mean in double
//! support). The plan recording starts with the UKKS origin above the world
//! origin at the height that puts the first stance sole's bottom on z = 0
//! ([`plan_world_from_ukks`]); the simulation recording anchors it at the
//! simulated torso after the settle ([`predicted_ukks_origins`]). Where the plan
//! moves a planted foot in UKKS (the natural spline's 0.2 mm ringing) the torso
//! moves instead; where it moves the other foot below the ground the recording
//! shows the penetration: this is the plan as planned, not as it would happen.
//!
//! The predicted COG is drawn as the plan computes it: the COM's UKKS (x, y)
//! on the ground (the static test's assumption of an upright torso), and the
//! polygon is the plan's UKKS ground-plane polygon, both carried into the
//! world with the torso position.
//!
//! # Layout (blueprint)
//!
//! The Rust SDK 0.36 can send a blueprint ([`rerun::blueprint`], "experimental"
//! in its docs); [`default_blueprint`] (plan) and [`sim_blueprint`] are written
//! into every file and made the active and default layout; `blueprint.rs`
//! describes them. "Reset to default blueprint" in the viewer brings it back.
//!
//! # Limits
//!
//! * The sim crate reports per foot the contact points, the total normal force
//!   and the *magnitude* of the friction force, not per-point forces or the
//!   friction direction: the arrow is the normal force only (the friction
//!   magnitude is in its label).
//! * Rerun's own `set_duration_secs` cannot set negative times (it goes through
//!   `std::time::Duration`); [`Recorder::set_time_s`] sets nanoseconds directly.
//! * The Rust SDK's blueprint builder has no view properties (camera, axis
//!   range, legend); `blueprint.rs` logs them into the same blueprint store
//!   next to the builder's views.

mod balance;
mod blueprint;
mod doc;
pub mod paths;
mod plan;
mod recorder;
mod robot;
mod scene;
mod sim;

pub use blueprint::{Camera, default_blueprint, sim_blueprint};
pub use doc::{legend_md, plan_markdown, sim_markdown};
pub use plan::{RecordingSummary, plan_world_from_ukks, record_plan};
pub use recorder::{EventLevel, Recorder};
pub use robot::{link_poses_in_world, robot_links, sim_leg_joints, sim_world_from_ukks};
pub use scene::Ground;
pub use sim::{predicted_ukks_origins, record_sim};

use std::path::{Path, PathBuf};
use thiserror::Error;

/// The timeline every time-varying entity is logged on: walk time in seconds.
pub const TIMELINE: &str = "sim_time";

/// The application id of every recording (the viewer groups recordings by it).
pub const APPLICATION_ID: &str = "biped-testbed";

/// Colour of the predicted (planned) COG, polygon, foot paths, ghost and series (RGBA): blue.
pub const PREDICTED: [u8; 4] = [30, 136, 229, 255];

/// Colour of the simulated COG, polygon, foot paths and series (RGBA): red.
pub const SIMULATED: [u8; 4] = [229, 57, 53, 255];

/// Colour of the simulated feet's ground contact points (RGBA): yellow.
pub const CONTACT: [u8; 4] = [255, 214, 0, 255];

/// Colour of the centres of pressure and the normal-force arrows (RGBA): magenta.
pub const PRESSURE: [u8; 4] = [216, 27, 196, 255];

/// Series and lane colours of the left and the right foot (RGBA): green, brown
/// (not blue or red, which mean predicted and simulated, nor the ZMP's orange
/// or the capture point's purple).
pub const FOOT_COLOURS: [[u8; 4]; 2] = [[46, 160, 67, 255], [121, 85, 72, 255]];

/// Colour of the planned ZMP (orange, beside the COGs' blue and red).
pub const ZMP_COLOUR: [u8; 4] = [251, 140, 0, 255];

/// Colour of the capture point (purple).
pub const CAPTURE_POINT_COLOUR: [u8; 4] = [142, 36, 170, 255];

/// Colour of a link visual whose URDF gives none (RGBA).
pub const DEFAULT_LINK_COLOUR: [u8; 4] = [180, 180, 185, 255];

/// Height above the ground at which the ground picture (COGs, polygons,
/// contact points, centres of pressure) is drawn, m: 2 mm above the 8 mm sole
/// plates, so they do not hide it.
pub const MARKING_LIFT_M: f64 = 0.010;

/// Length of a foot's normal-force arrow per newton, m (the 3 kg robot's weight, 30 N, is 60 mm).
pub const FORCE_ARROW_M_PER_N: f64 = 0.002;

/// Colour of the planned robot's ghost beside the simulated one: a wireframe in
/// [`PREDICTED`] blue, a little translucent.
pub const GHOST: [u8; 4] = [30, 136, 229, 210];

/// Series colours of a leg's six joints, hip roll first (RGBA): solid for the
/// simulated angle, faded for the planned one.
pub const JOINT_COLOURS: [[u8; 4]; 6] = [
    [31, 119, 180, 255],
    [255, 127, 14, 255],
    [44, 160, 44, 255],
    [214, 39, 40, 255],
    [148, 103, 189, 255],
    [140, 86, 75, 255],
];

/// Colour of the ±1 lines of the normalised stability plots (the polygon's edge).
pub const EDGE_LINE: [u8; 4] = [120, 120, 120, 255];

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

    /// The legend word: `predicted` or `simulated`.
    pub fn label(self) -> &'static str {
        match self {
            Layer::Plan => "predicted",
            Layer::Sim => "simulated",
        }
    }
}

/// `colour` with its alpha set to `alpha` (0..=255).
fn with_alpha(mut colour: [u8; 4], alpha: u8) -> [u8; 4] {
    colour[3] = alpha;
    colour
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
