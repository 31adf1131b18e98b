//! Robustness runs: how sure a verdict is when the physical robot is not the
//! model. N perturbed robots (drawn from the scenario's `[uncertainty]`,
//! [`crate::scenario::uncertainty`]) execute the plan made for the nominal robot
//! (the planner does not know the error); the rows, the fall probability with
//! its interval, the parameters that matter.
//!
//! Sample `i`'s parameters depend only on `(seed, i)`
//! ([`Uncertainty::sample`](crate::scenario::uncertainty::Uncertainty::sample)), so the
//! rows are the same for any number of threads, any shard split and a resumed
//! run. The machinery is the sweep's: the folder lock, rows appended, flushed
//! and fsynced one by one ([`crate::store::RowWriter`]), resume from `rows.csv`,
//! whole-or-nothing writes of the final files ([`crate::store::write_atomic`]),
//! shards joined by [`finalize`] (`biped robustness merge`) into the bytes a
//! single run writes.
//!
//! Files in the output folder: `robustness-spec.json` (what the run is: the
//! scenario's text, the uncertainty's, seed and sample count), `rows.csv` (one
//! row per sample: its parameters and its outcome; sorted by sample at the
//! end), `robustness.json` ([`summary`]), `worst.toml` (the worst sample as a
//! plain scenario, [`worst_scenario`]) and the PNGs of [`plots`].
//!
//! Where what is:
//!
//! | module | holds |
//! |---|---|
//! | [`files`] | the output files' names |
//! | `setup` | the run's spec; the scenario, robot and plan every sample shares |
//! | `sample` | one sample: its `[perturbation]`, its physics, its row |
//! | `rows` | the columns, a row's outcome, reading and appending rows |
//! | `folder` | an output folder prepared (resume) and finalized (merge) |
//! | `worst` | the worst sample and `worst.toml` |
//! | `summary` | `robustness.json` and the sensitivity ranking |
//! | [`stats`] | Wilson intervals, quantiles, Spearman's rho |
//! | [`plots`] | the PNGs |

mod folder;
pub mod plots;
mod rows;
mod sample;
mod setup;
pub mod stats;
mod summary;
mod worst;

pub use folder::{Finished, finalize, prepare};
pub use rows::{OUTCOME_COLUMNS, RowOutcome, column, header, open_rows, outcome, parameter_fields, read_rows};
pub use sample::{perturbation_of, run_sample, sample_physics, sample_table};
pub use setup::{RobustnessSpec, Setup, setup};
pub use summary::{SENSITIVITY_METHOD, Sensitivity, sensitivity, severity, summary};
pub use worst::{worst, worst_scenario};

/// Output file names.
pub mod files {
    /// What the run is.
    pub const SPEC: &str = "robustness-spec.json";
    /// One row per sample.
    pub const ROWS: &str = "rows.csv";
    /// The summary.
    pub const JSON: &str = "robustness.json";
    /// The worst sample as a scenario.
    pub const WORST: &str = "worst.toml";
}
