//! The `biped` command-line program's library half, so that integration tests
//! can use it directly:
//!
//! * [`scenario`]: scenario files (`[gait]`, `[physics]`, `[servo]`,
//!   `[uncertainty]`, `[expect]`) and their checks;
//! * [`runner`]: a scenario planned and simulated (rapier), stepped or judged;
//! * [`report`]: what `biped plan` writes (CSV, JSON, servo export, plots);
//! * [`record`]: Rerun recordings;
//! * [`sweep`]: parameter sweeps (grid, shards, streamed rows, run loop, maps,
//!   predictors, P(fall));
//! * [`robustness`]: walks under the robot's uncertainty;
//! * [`crosscheck`]: the same walk in MuJoCo.
//!
//! The command-line types (clap) are the binary's `cli` module.

pub mod crosscheck;
pub mod record;
pub mod report;
pub mod robustness;
pub mod runner;
pub mod scenario;
pub mod store;
pub mod sweep;
pub mod tune;
