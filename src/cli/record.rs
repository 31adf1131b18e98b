//! `--rrd FILE` / `--spawn` of `biped plan` and `biped simulate`: the Rerun recording.

use anyhow::{Context, Result, bail};
use biped::record::{self, RecordError, RecordingSummary};
use std::path::{Path, PathBuf};

/// Recording flags, shared by `plan` and `simulate`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct RecordArgs {
    /// Also write a Rerun recording (.rrd) of the run to FILE (headless: no viewer needed).
    /// Its folder is created if missing.
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
    /// Open the recording in the Rerun viewer (`rerun`, from `pip install rerun-sdk==0.36.3`) when done;
    /// without --rrd the recording goes to the output folder (plan.rrd or sim.rrd in --out).
    #[arg(long)]
    pub spawn: bool,
}

impl RecordArgs {
    /// Where to record, if anywhere: `--rrd FILE`, or `out/default_name` with
    /// `--spawn` alone. Done before the run: the file's folder is created (as
    /// `--out` is), and one that cannot be is an error naming the file and the folder.
    pub fn target(&self, out: &Path, default_name: &str) -> Result<Option<PathBuf>> {
        let Some(path) = &self.rrd else {
            return Ok(self.spawn.then(|| out.join(default_name)));
        };
        let folder = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        std::fs::create_dir_all(folder)
            .with_context(|| format!("--rrd {}: cannot create the folder `{}`", path.display(), folder.display()))?;
        if path.is_dir() {
            bail!(
                "--rrd {}: is a folder, expected a file name such as {}",
                path.display(),
                path.join(default_name).display()
            );
        }
        Ok(Some(path.clone()))
    }

    /// Reports a written recording (to stderr when stdout carries JSON) and
    /// opens it in the viewer with `--spawn`. A missing viewer is an
    /// environment failure (exit 6) reported after the file is written, so it
    /// is there to open later.
    pub fn finish(&self, written: Result<RecordingSummary, RecordError>, json: bool) -> Result<()> {
        let s = written?;
        let line = format!(
            "  recorded {} ({:.1} KiB, {} samples, sim_time {:.2}..{:.2} s)",
            s.path.display(),
            s.bytes as f64 / 1024.0,
            s.samples,
            s.time_range_s.0,
            s.time_range_s.1
        );
        if json {
            eprintln!("{}", line.trim_start());
        } else {
            println!("{line}");
        }
        if self.spawn {
            match record::open_in_viewer(&s.path) {
                Ok(_) => eprintln!("opened {} in the Rerun viewer", s.path.display()),
                // An environment failure (exit 6), after everything was written:
                // the recording is there to open later.
                Err(message) => {
                    return Err(anyhow::Error::new(std::io::Error::other(format!(
                        "--spawn: {message} (the recording is written: {})",
                        s.path.display()
                    ))));
                }
            }
        }
        Ok(())
    }
}
