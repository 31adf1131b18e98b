//! The command-line program's commands: their flags (clap) and what each does
//! with the library. One file per command; `main.rs` holds the command list,
//! `exit.rs` the exit codes.

pub mod bus;
pub mod crosscheck;
pub mod exit;
pub mod model;
pub mod plan;
pub mod record;
pub mod robustness;
pub mod servo;
pub mod simulate;
pub mod sweep;
pub mod tune;

use biped_model::{Knee, Side};
use clap::builder::TypedValueParser as _;

/// `--leg` of every command: `left` or `right` (`l`, `r` too), parsed into the model's [`Side`].
pub fn leg_parser() -> impl clap::builder::TypedValueParser<Value = Side> {
    clap::builder::PossibleValuesParser::new(["left", "right", "l", "r"])
        .map(|s| s.parse::<Side>().expect("one of the listed values"))
}

/// `--knee` of every command: `backward` or `forward`, parsed into the model's [`Knee`].
pub fn knee_parser() -> impl clap::builder::TypedValueParser<Value = Knee> {
    clap::builder::PossibleValuesParser::new(["backward", "forward"])
        .map(|s| s.parse::<Knee>().expect("one of the listed values"))
}
