//! The `biped` command-line program's library half: scenario files, running a
//! scenario (plan + physics), the outputs of `biped plan` (CSV, JSON, plots, servo
//! export), Rerun recordings and parameter sweeps, so that integration tests can
//! use them directly.

pub mod crosscheck;
pub mod expect;
pub mod plan_out;
pub mod plots;
pub mod record;
pub mod robustness;
pub mod runner;
pub mod scenario;
pub mod servo_toml;
pub mod sweep;
pub mod sweep_pfall;
pub mod sweep_plots;
pub mod sweep_predictors;
pub mod sweep_run;
pub mod uncertainty_toml;
