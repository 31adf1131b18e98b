//! The command-line program's commands: their flags (clap) and what each does
//! with the library. One file per command; `main.rs` holds the command list and
//! the exit codes.

pub mod bus;
pub mod crosscheck;
pub mod model;
pub mod plan;
pub mod record;
pub mod robustness;
pub mod servo;
pub mod simulate;
pub mod sweep;
pub mod tune;
