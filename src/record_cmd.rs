//! `--rrd FILE` / `--spawn` of `biped plan` and `biped simulate`: the Rerun recording.

use std::path::PathBuf;

/// Recording flags, shared by `plan` and `simulate`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct RecordArgs {
    /// Also write a Rerun recording (.rrd) of the run to FILE (headless: no viewer needed).
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
    /// Open the recording in the Rerun viewer (`rerun`, from `pip install rerun-sdk==0.36.3`) when done.
    #[arg(long)]
    pub spawn: bool,
}
