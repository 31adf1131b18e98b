//! The `biped` command-line program's library half: scenario files and the
//! outputs of `biped plan` (CSV, JSON, plots, servo export), so that integration
//! tests can use them directly.

pub mod expect;
pub mod plan_out;
pub mod plots;
pub mod scenario;
