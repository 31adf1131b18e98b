//! Parameter sweeps: many variants of a base scenario, each planned and simulated,
//! classified by prediction (static check) against outcome (physics).
//!
//! Rows are deterministic: a variant's row depends only on its parameters, never on
//! the number of threads, the shard or the order of completion. Rows are streamed
//! to `rows.csv` as variants finish (flushed one by one, so an interrupted sweep
//! resumes where it stopped); `sweep.csv` (sorted by variant) and `sweep.json` are
//! written at the end by [`finalize`], which `biped sweep merge` uses too, so a
//! merged set of shards gives the same bytes as a single run.
//!
//! Crash safety ([`crate::store`]): every row is appended with one write, flushed
//! and fsynced ([`RowWriter`](crate::store::RowWriter)); a file that is written
//! whole (the spec, a new `rows.csv`'s header, a repaired `rows.csv`, `sweep.csv`,
//! `sweep.json`) goes to a temporary file beside it, is fsynced and renamed over
//! the old one ([`write_atomic`](crate::store::write_atomic)), so a kill at any
//! moment leaves the old file or the new one, never a mix. A lock on the output
//! folder ([`lock_folder`](crate::store::lock_folder)) keeps a second process out.
//!
//! Where what is:
//!
//! | module | holds |
//! |---|---|
//! | [`grid`] | axes, variants, a variant as a scenario, sweep files |
//! | [`shard`] | which variants this process owns (`--shard`, Slurm, Kubernetes) |
//! | [`variant`] | one variant planned and simulated (rapier, MuJoCo or both), and its perturbed samples |
//! | [`run`] | the parallel run loop: rows streamed as variants finish, resumable |
//! | [`rows`] | a variant's result, its class, the CSV columns, reading rows back |
//! | `folder` | an output folder prepared (resume) and finalized (merge) |
//! | `summary` | `sweep.json` |
//! | [`predictors`] | static, ZMP and cart-table predictors scored against the outcome |
//! | [`pfall`] | P(fall) per variant with `--samples` |
//! | [`plots`] | the class, P(fall) and predictor maps |

mod folder;
pub mod grid;
pub mod pfall;
pub mod plots;
pub mod predictors;
pub mod rows;
pub mod run;
pub mod shard;
mod summary;
pub mod variant;

pub use folder::{finalize, prepare};
pub use grid::{Axis, Grid, KEYS, MAX_VARIANTS, SweepFile, parse_axis};
pub use rows::{
    Class, ENGINE_COLUMNS, MUJOCO_SAMPLE_COLUMNS, RESULT_COLUMNS, SAMPLE_COLUMNS, SampleCounts, SimFields,
    SweepSamples, SweepSpec, VariantError, VariantResult, column, engines_agree, header, header_for, mujoco_class_rows,
    open_rows, read_rows, read_rows_for, row,
};
pub use shard::Shard;
pub use summary::{DT_AXIS, convergence_line, convergence_summary, summary_json};
pub use variant::{Engine, run_samples, run_variant, simulate_in};

use crate::store::StoreError;
use thiserror::Error;

/// What can be wrong with a sweep.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SweepError {
    /// A `--grid` argument that is not `KEY=START:STOP:STEP` or `KEY=V1,V2,...`.
    #[error("--grid `{spec}`: {problem}")]
    Grid {
        /// The argument as given.
        spec: String,
        /// What is wrong with it.
        problem: String,
    },
    /// A `--shard` that is not `K/N` with 0 <= K < N.
    #[error("shard `{spec}`: {problem}")]
    Shard {
        /// The value as given (or the environment variables).
        spec: String,
        /// What is wrong with it.
        problem: String,
    },
    /// An output file could not be read or written, holds foreign content, or
    /// another process holds the folder ([`crate::store`]).
    #[error(transparent)]
    Store(#[from] StoreError),
    /// Ctrl-C: the run stopped between rows; every finished row is in `rows.csv`.
    #[error("interrupted: {done} of {owned} variants are in {rows}; run the same command again (same --out) to resume")]
    Interrupted {
        /// Variants done (before and during this run).
        done: usize,
        /// Variants this shard owns.
        owned: usize,
        /// The rows file.
        rows: String,
    },
    /// Folders that do not belong to the same sweep, or an incomplete set.
    #[error("{0}")]
    Mismatch(String),
}

impl SweepError {
    /// Whether the error is the environment's (the operating system refused a file,
    /// another run holds the folder) rather than the input's.
    pub fn is_environment(&self) -> bool {
        matches!(self, SweepError::Store(s) if s.is_environment())
    }
}

/// Output file names in a sweep folder.
pub mod files {
    /// The sweep's identity.
    pub const SPEC: &str = "sweep-spec.json";
    /// Rows as they finish.
    pub const ROWS: &str = "rows.csv";
    /// Rows sorted by variant: the result.
    pub const CSV: &str = "sweep.csv";
    /// Summary.
    pub const JSON: &str = "sweep.json";
    /// The folder's lock (holds the pid of the process writing into the folder).
    pub const LOCK: &str = crate::store::LOCK_FILE;
}
