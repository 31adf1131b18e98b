//! `biped crosscheck`: the same walk in a second engine, MuJoCo, beside rapier.
//!
//! One loop for both ([`biped_sim::engine`]): the same start, protocol,
//! command stream and servo law, pushes, fall stop and measurements; MuJoCo
//! only steps, realises each joint's drive and answers the geometry queries
//! (`biped_sim::engine::mujoco`). Its trace is judged by the same monitors with
//! the same criteria as rapier's: both reports have the same fields, computed
//! the same way ([`compare`] puts them side by side).
//!
//! MuJoCo is a cargo feature (`mujoco`, off by default: `cargo run` and
//! `cargo test --workspace` need no MuJoCo). A build without it says how to get
//! it and exits with its own code (7, see `biped --help`).
//!
//! # Limitations
//!
//! * The servo spring is clamped at the start of the step (the torque limit
//!   for the whole step when the law's torque on the present state reaches
//!   it); rapier clamps its implicit solution. Both are the same law away
//!   from the limit.
//! * MuJoCo's contacts are its own: soft by a time constant (`solref`), so
//!   their stiffness scales with the contact's effective mass; friction is
//!   MuJoCo's regularised elliptic cone, not rapier's Coulomb with creep.
//!   That difference is the point of the cross-check, not a bug to tune away.
//! * The whole-robot COM and the foot frames are MuJoCo's; the backlash bodies
//!   (0.1 g each) are left out of the COM, as rapier leaves them out.
//! * `TraceMeta::solver_iterations` is 1 for MuJoCo (one step per dt; its
//!   Newton solver iterates to convergence inside the step).
//! * A fixed torso (servo tracking in the air) is not cross-checked.

pub mod compare;
pub mod convergence;
pub mod probe;

use std::path::Path;

use biped_gait::Plan;
use biped_model::Robot;
pub use biped_sim::engine::mjcf::{self, MjcfNames, MujocoSettings};
use biped_sim::trace::Trace;
use biped_sim::{ServoStream, SimConfig, SimError};

/// The MuJoCo release the engine is built against (`mujoco-rs` 7.0's bindings).
pub const MUJOCO_VERSION: &str = "3.17.0";
/// How to get it: the library from the wheel, then a build with the feature.
pub const INSTALL_HINT: &str = "export MUJOCO_DYNAMIC_LINK_DIR=\"$(bash .ci/install-mujoco.sh | tail -1)\" \
     LD_LIBRARY_PATH=\"$MUJOCO_DYNAMIC_LINK_DIR\" && cargo run --features mujoco -- ...";

/// What can go wrong in a cross-check.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CrosscheckError {
    /// This build has no MuJoCo engine (the `mujoco` cargo feature is off).
    #[error(
        "MuJoCo is not in this build: {reason}. Build with the `mujoco` feature against libmujoco \
         {MUJOCO_VERSION}: {INSTALL_HINT}"
    )]
    MujocoMissing {
        /// Why.
        reason: String,
    },
    /// Drake (pydrake) is not installed for the interpreter the engine uses.
    #[error("{reason}")]
    DrakeMissing {
        /// Why, and how to get it.
        reason: String,
    },
    /// A run the cross-check cannot do.
    #[error("cannot cross-check this run: {reason}")]
    Unsupported {
        /// Why.
        reason: String,
    },
    /// A file could not be written or read.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What failed.
        message: String,
    },
    /// The sim crate refused the input or the run.
    #[error(transparent)]
    Sim(#[from] SimError),
}

impl CrosscheckError {
    /// The environment is at fault (MuJoCo missing, a file refused).
    pub fn is_environment(&self) -> bool {
        matches!(self, Self::MujocoMissing { .. } | Self::DrakeMissing { .. } | Self::Io { .. })
    }
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> CrosscheckError {
    CrosscheckError::Io { path: path.display().to_string(), message: e.to_string() }
}

/// `Ok` with MuJoCo's version when this build has the MuJoCo engine.
pub fn mujoco_available() -> Result<&'static str, CrosscheckError> {
    if cfg!(feature = "mujoco") {
        Ok(MUJOCO_VERSION)
    } else {
        Err(CrosscheckError::MujocoMissing { reason: "it was built without the `mujoco` cargo feature".into() })
    }
}

/// Parses `--mujoco-set KEY=VALUE` items ([`MujocoSettings::parse`]).
pub fn parse_experiment(items: &[String]) -> Result<MujocoSettings, String> {
    MujocoSettings::parse(items)
}

/// The MJCF of a MuJoCo run of `robot` with `cfg` and `settings`, as the engine loads it.
/// (A walk's: the torso on a free joint, whose start the engine sets.)
pub fn model_xml(robot: &Robot, cfg: &SimConfig, settings: &MujocoSettings) -> String {
    mjcf::model_xml(robot, cfg, settings, &nalgebra::Isometry3::identity()).0
}

/// What MuJoCo measured of itself (`timing.json`: not deterministic) and the
/// backlash play it saw.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MujocoTiming {
    /// MuJoCo's version.
    pub mujoco_version: String,
    /// Steps taken.
    pub steps: u64,
    /// Wall time of the whole stepping loop, servo law and measurements included (s).
    pub loop_wall_s: f64,
    /// Wall time inside `mj_step` alone (s).
    pub mj_step_wall_s: f64,
    /// Per joint (left leg then right, thesis order): the largest |angle| of
    /// its backlash hinge over the run (rad; 0 without backlash): how far the
    /// stops at `+-b/2` let the play go.
    #[serde(default)]
    pub max_play_rad: Vec<f64>,
}

/// Steps `plan` by `robot` with `cfg` in MuJoCo (the DX-117 stream `stream`,
/// `None` = the plan's own). With `dir`, writes there `model.xml` (the MJCF
/// the engine loaded) and `timing.json`; without, nothing (a sweep's runs).
pub fn run_mujoco(
    robot: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
    settings: &MujocoSettings,
    dir: Option<&Path>,
) -> Result<(Trace, MujocoTiming), CrosscheckError> {
    mujoco_available()?;
    cfg.validate()?;
    if !matches!(cfg.physical.base, biped_sim::Base::Floating) {
        return Err(CrosscheckError::Unsupported { reason: "the torso is fixed in the air (no walk)".into() });
    }
    if let Some(dir) = dir {
        std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
        let model = dir.join("model.xml");
        std::fs::write(&model, model_xml(robot, cfg, settings)).map_err(|e| io_err(&model, e))?;
    }
    let (trace, timing) = step(robot, plan, cfg, stream, settings)?;
    if let Some(dir) = dir {
        let path = dir.join("timing.json");
        let text = serde_json::to_string_pretty(&timing).map_err(|e| io_err(&path, e))?;
        std::fs::write(&path, text + "\n").map_err(|e| io_err(&path, e))?;
    }
    Ok((trace, timing))
}

#[cfg(feature = "mujoco")]
fn step(
    robot: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
    settings: &MujocoSettings,
) -> Result<(Trace, MujocoTiming), CrosscheckError> {
    let (trace, stats) = biped_sim::step::step_mujoco(robot, plan, cfg, stream, settings)?;
    let timing = MujocoTiming {
        mujoco_version: stats.mujoco_version,
        steps: stats.steps,
        loop_wall_s: trace.meta.wall_time_s,
        mj_step_wall_s: stats.mj_step_wall_s,
        max_play_rad: stats.max_play_rad,
    };
    Ok((trace, timing))
}

#[cfg(not(feature = "mujoco"))]
fn step(
    _: &Robot,
    _: &Plan,
    _: &SimConfig,
    _: Option<&ServoStream>,
    _: &MujocoSettings,
) -> Result<(Trace, MujocoTiming), CrosscheckError> {
    Err(mujoco_available().expect_err("the feature is off"))
}

/// A scenario's physics stepped in MuJoCo and judged by the same monitors as
/// rapier's ([`biped_sim::rejudge`] with the configuration's criteria): what
/// [`crate::runner::simulate_physics`] gives for rapier, with the same physical
/// robot (a `[perturbation]` applied), configuration and command stream.
/// `dir`, if any, receives `model.xml` and `timing.json`.
pub fn simulate_mujoco(
    robot: &Robot,
    plan: &Plan,
    physics: &crate::scenario::PhysicsSpec,
    experiment: &MujocoSettings,
    dir: Option<&Path>,
) -> Result<(biped_sim::SimRun, Trace, MujocoTiming), CrosscheckError> {
    // The setup assembled where rapier's is (one place: runner::physics_setup).
    let (physical, cfg, stream) = crate::runner::physics_setup(robot, plan, physics, None)?;
    let (trace, timing) = run_mujoco(physical.as_ref().unwrap_or(robot), plan, &cfg, stream.as_ref(), experiment, dir)?;
    let run = biped_sim::rejudge(robot, plan, &trace, &cfg.criteria())?;
    Ok((run, trace, timing))
}

/// A scenario's physics stepped in Drake ([`biped_sim::engine::drake`]) and
/// judged by the same monitors, as [`simulate_mujoco`] does for MuJoCo: the
/// ideal servo and the stated sole law only (else the engine says why).
pub fn simulate_drake(
    robot: &Robot,
    plan: &Plan,
    physics: &crate::scenario::PhysicsSpec,
    settings: &biped_sim::engine::drake::DrakeSettings,
) -> Result<(biped_sim::SimRun, f64), CrosscheckError> {
    biped_sim::engine::drake::drake_available(&settings.python)
        .map_err(|reason| CrosscheckError::DrakeMissing { reason })?;
    let (physical, cfg, _) = crate::runner::physics_setup(robot, plan, physics, None)?;
    let (trace, wall) = biped_sim::step::step_drake(physical.as_ref().unwrap_or(robot), plan, &cfg, settings)?;
    let run = biped_sim::rejudge(robot, plan, &trace, &cfg.criteria())?;
    Ok((run, wall))
}
