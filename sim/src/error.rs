//! The crate's error type.

use thiserror::Error;

/// Everything that can go wrong in the physics crate.
///
/// Bodies are named by the label given when they were inserted (see
/// [`PhysicsWorld::insert_body`](crate::PhysicsWorld::insert_body)), or by
/// their rapier handle when they have none. No rapier type appears in a variant,
/// so rapier's version does not leak through this enum.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A configuration value is out of its valid range.
    #[error("invalid simulation setting {field} = {value}: expected {expected}")]
    InvalidConfig {
        /// Which setting (a field path such as `ground.friction`).
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// The accepted range, in words.
        expected: &'static str,
    },

    /// The run's controller failed: a reply late, malformed, for another
    /// period, with a wrong servo count or a value out of range, or the
    /// controller exited. The run stops there; what was stepped is kept.
    #[error("controller, period {period} (t = {t_s:.3} s), {field}: {reason}")]
    Controller {
        /// The command period (0 = the first send time).
        period: u64,
        /// Its send time (walk time, s).
        t_s: f64,
        /// What was wrong: the reply's field (`goal_position[3]`, `period`, ...) or `reply`, `command`, `stdin`.
        field: String,
        /// Why, and what was expected.
        reason: String,
    },

    /// The stated sole contact law ([`crate::SoleContactLaw`]) is explicit and
    /// would not be stable at this step on this robot's feet.
    #[error(
        "the sole contact law (k {} N/m, d {} s/m, k_t {} N/m per corner) is not stable at dt = {:.4} ms on this robot's feet: \
         the largest stable step is {:.4} ms (sim_dt_ms in [physics]; or a softer contact, or contact.law = \"native\")",
        .law.stiffness_n_per_m,
        .law.dissipation_s_per_m,
        .law.tangential_stiffness_n_per_m,
        .dt_s * 1e3,
        .largest_stable_dt_s * 1e3
    )]
    ContactUnstable {
        /// The step asked for (s).
        dt_s: f64,
        /// The largest step the law is stable at (s).
        largest_stable_dt_s: f64,
        /// The law.
        law: crate::SoleContactLaw,
    },

    /// An engine cannot run this setup (a model it refused to load, a base
    /// it does not support).
    #[error("{engine}: {reason}")]
    Engine {
        /// The engine (`mujoco`, ...).
        engine: &'static str,
        /// What it cannot do, and what it expected.
        reason: String,
    },

    /// A body's pose or velocity went NaN or infinite.
    ///
    /// rapier 0.36 also quarantines such bodies on its own (disables them and
    /// rolls them back to their last finite pose); this error is raised in
    /// both cases, so the simulation is never silently continued.
    #[error("body {body}: {quantity} went non-finite at step {step} (t = {time_s:.4} s)")]
    NonFinite {
        /// The body's label.
        body: String,
        /// What went non-finite (`"position"`, `"linear velocity"`, ...).
        quantity: &'static str,
        /// The step (counted from 1) after which it was detected.
        step: u64,
        /// Simulated time after that step (s).
        time_s: f64,
    },

    /// A body's state is finite but physically absurd for this testbed (a
    /// blow-up in progress): too fast, spinning too fast or too far away.
    #[error("body {body}: {quantity} = {value:.3} exceeds the limit {limit:.3} at step {step} (t = {time_s:.4} s)")]
    Runaway {
        /// The body's label.
        body: String,
        /// Which quantity, with its unit (`"speed (m/s)"`, ...).
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// The limit it exceeded (see [`BlowUpLimits`](crate::BlowUpLimits)).
        limit: f64,
        /// The step (counted from 1) after which it was detected.
        step: u64,
        /// Simulated time after that step (s).
        time_s: f64,
    },

    /// A rigid-body handle that is not (or no longer) in this world.
    #[error("unknown body {body}")]
    UnknownBody {
        /// The handle, formatted.
        body: String,
    },

    /// A multibody-joint handle that is not (or no longer) in this world.
    #[error("unknown multibody joint {joint}")]
    UnknownJoint {
        /// The handle, formatted.
        joint: String,
    },

    /// A multibody joint that rapier refused to insert (the child already has a
    /// parent, or the joint would close a loop).
    #[error("cannot join {parent} -> {child} in a multibody: {reason}")]
    InvalidMultibodyJoint {
        /// The parent body's label.
        parent: String,
        /// The child body's label.
        child: String,
        /// Why, in words.
        reason: &'static str,
    },

    /// An operation for one-degree-of-freedom revolute joints was used on a
    /// joint of another kind.
    #[error("multibody joint {joint} is not a revolute joint ({ndofs} degrees of freedom)")]
    NotRevolute {
        /// The joint (its child body's label).
        joint: String,
        /// Its number of degrees of freedom.
        ndofs: usize,
    },

    /// The robot cannot be simulated as given.
    #[error("link `{link}`: {reason}")]
    InvalidRobot {
        /// The URDF link.
        link: String,
        /// Why, in words.
        reason: &'static str,
    },

    /// The plan cannot be executed (no samples, non-finite joint angles, ...).
    #[error("invalid plan at sample {sample}: {reason}")]
    InvalidPlan {
        /// Index of the offending sample.
        sample: usize,
        /// What is wrong with it.
        reason: String,
    },

    /// A servo command stream (CSV) that cannot be replayed.
    #[error("servo stream {file}, line {line}: {reason}")]
    InvalidServoStream {
        /// The file (or `"plan"` for a stream made from a plan).
        file: String,
        /// The 1-based line (the header is line 1; 0 = the file as a whole).
        line: u64,
        /// What is wrong, naming the column and value.
        reason: String,
    },

    /// A file could not be written.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's or the encoder's message.
        message: String,
    },

    /// A stored run (trace) that cannot be read or judged.
    #[error("run trace {file}, line {line}: {reason}")]
    InvalidTrace {
        /// The file (or `"run"` for a run in memory).
        file: String,
        /// The 1-based line (the metadata is line 1; 0 = the run as a whole).
        line: u64,
        /// What is wrong, naming the column or field and the value.
        reason: String,
    },
}
