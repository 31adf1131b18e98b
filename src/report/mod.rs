//! What the program reports, from one source per result:
//!
//! | module | holds |
//! |---|---|
//! | [`plan`] | `biped plan`'s `plan.csv`, `plan.json` and servo export |
//! | [`sim`] | `biped simulate`'s `report.json` (the sim crate's report, the scenario, the expectations) |
//! | [`summary`] | the human-readable summaries of both, as terminal text and as the recordings' markdown |
//! | [`plots`] | the PNG plots |
//!
//! `sim.csv` (one row per physics step) is written by the sim crate (`SimRun::write_csv`).

pub mod plan;
pub mod plots;
pub mod sim;
pub mod summary;
