//! Scenario files: TOML -> a serde struct mirroring the file -> a validated
//! scenario in SI units (the three layers of ripgrep's lowargs/hiargs).
//!
//! Keys carry their units (`step_length_mm`, `dt_ms`, `step_duration_s`); unknown
//! keys are rejected, so a typo is an error and not a silently ignored setting.
//! Command-line flags override the file key by key ([`GaitToml::overlay`]).
//!
//! ```toml
//! name = "thesis-walk"
//! description = "The thesis's reference walk (spec section 9)"
//!
//! [gait]
//! step_height_mm = 20.0
//! step_length_mm = 30.0
//! lateral_shift_mm = 50.0
//! lowering_mm = 40.0
//! step_duration_s = 2.0
//! steps = 4
//! interp = "cubic"      # none | cubic | bspline
//! dt_ms = 20.0
//! knee = "backward"     # backward | forward
//! # phase_times_s = [...]  # optional: 4 * steps + 1 strictly increasing times
//!
//! [expect]
//! statically_stable = true
//! ```
//!
//! Where what is:
//!
//! | module | holds |
//! |---|---|
//! | `file` | the file as written: `[gait]`, `[physics]`, `[[disturbance]]`, `[expect]` tables (serde, file units); reading, parsing, overlays |
//! | `physics` | `[physics]` and `[[disturbance]]` validated into SI ([`PhysicsSpec`]) |
//! | `resolve` | the validated [`Scenario`]: loading, `[gait]` into a `PlanConfig`, the tables resolved together |
//! | [`servo`] | `[servo]` |
//! | [`uncertainty`] | `[uncertainty]` and `[perturbation]` |
//! | [`expect`] | `[expect]` checked against a run |
//!
//! [`ScenarioError`] (here) is every message a bad file gives.

pub mod control;
pub mod expect;
mod file;
mod physics;
mod resolve;
pub mod servo;
pub mod uncertainty;

pub use file::{ContactToml, DisturbanceToml, ExpectToml, FrictionRegionToml, GaitToml, PhysicsToml, ScenarioToml};
pub use physics::PhysicsSpec;
pub use resolve::Scenario;

use thiserror::Error;

/// What can be wrong with a scenario.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file cannot be read.
    #[error("cannot read scenario `{path}`: {message}")]
    Read {
        /// The file.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// Not valid TOML, an unknown key, or a value of the wrong type.
    #[error("{path}: {message}")]
    Toml {
        /// The file.
        path: String,
        /// The TOML parser's message (line, column, key).
        message: String,
    },
    /// A value outside its allowed range.
    #[error("{path}: {field} = {value}: expected {expected}")]
    Invalid {
        /// The file, or `command line`.
        path: String,
        /// The key, e.g. `gait.step_length_mm`.
        field: String,
        /// The value as given.
        value: String,
        /// What is allowed.
        expected: String,
    },
}

fn check(
    origin: &str,
    field: &str,
    value: f64,
    ok: impl Fn(f64) -> bool,
    expected: &str,
) -> Result<f64, ScenarioError> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(ScenarioError::Invalid {
            path: origin.to_string(),
            field: field.to_string(),
            value: value.to_string(),
            expected: expected.to_string(),
        })
    }
}
