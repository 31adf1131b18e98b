//! An output folder: prepared (the spec written or checked, the rows already
//! there for a resume) and finalized (shards joined, `rows.csv` sorted,
//! `robustness.json` and `worst.toml` written, each whole or not at all).

use super::files;
use super::rows::{header, read_rows};
use super::setup::{RobustnessSpec, Setup, setup};
use super::summary::summary;
use super::worst::{worst, worst_scenario};
use crate::store::{self, StoreError};
use crate::sweep::SweepError;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn io_err(path: &Path, e: impl std::fmt::Display) -> SweepError {
    StoreError::io(path, e).into()
}

/// Prepares an output folder: writes the spec, or checks that the one there is
/// the same run; returns the samples already in `rows.csv` (checked: each row's
/// parameters must be its sample's).
pub fn prepare(out: &Path, setup: &Setup) -> Result<std::collections::BTreeSet<usize>, SweepError> {
    std::fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    let spec_path = out.join(files::SPEC);
    if spec_path.exists() {
        let old = read_spec(out)?;
        if old != setup.spec {
            return Err(SweepError::Mismatch(format!(
                "{} holds a different robustness run (other scenario, uncertainty, seed or sample count); \
                 use another --out or delete it",
                out.display()
            )));
        }
    } else {
        let text = serde_json::to_string_pretty(&setup.spec).expect("a spec serialises") + "\n";
        store::write_atomic(&spec_path, text.as_bytes())?;
    }
    let rows = out.join(files::ROWS);
    if !rows.exists() {
        return Ok(Default::default());
    }
    Ok(read_rows(&rows, setup)?.into_keys().collect())
}

fn read_spec(dir: &Path) -> Result<RobustnessSpec, SweepError> {
    let p = dir.join(files::SPEC);
    let bytes = std::fs::read(&p).map_err(|e| io_err(&p, e))?;
    serde_json::from_slice(&bytes)
        .map_err(|e| StoreError::data(&p, format!("{e} (not a robustness spec this program wrote)")).into())
}

/// The finished run's rows, by sample, and the setup they belong to.
pub struct Finished {
    /// The run.
    pub setup: Setup,
    /// Every sample's row, in order.
    pub rows: Vec<Vec<String>>,
    /// The summary written to `robustness.json`.
    pub summary: Value,
}

/// Joins the rows of one or more folders of the same run and writes `rows.csv`
/// (sorted by sample), `robustness.json` and `worst.toml` into `out`, each
/// whole or not at all. Every sample must be there.
pub fn finalize(dirs: &[PathBuf], out: &Path) -> anyhow::Result<Finished> {
    let mut spec: Option<RobustnessSpec> = None;
    for d in dirs {
        let s = read_spec(d)?;
        match &spec {
            None => spec = Some(s),
            Some(first) if *first != s => {
                return Err(SweepError::Mismatch(format!(
                    "{} belongs to a different robustness run than {}",
                    d.display(),
                    dirs[0].display()
                ))
                .into());
            }
            _ => {}
        }
    }
    let spec = spec.ok_or_else(|| SweepError::Mismatch("no robustness folders given".into()))?;
    let setup = match setup(spec)? {
        Ok(s) => s,
        Err(e) => anyhow::bail!(e),
    };
    let mut rows: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    for d in dirs {
        let p = d.join(files::ROWS);
        if !p.exists() {
            continue;
        }
        for (i, r) in read_rows(&p, &setup)? {
            if let Some(old) = rows.insert(i, r.clone())
                && old != r
            {
                return Err(
                    SweepError::Mismatch(format!("sample {i} has two different rows (in {})", d.display())).into()
                );
            }
        }
    }
    let n = setup.spec.samples;
    let missing: Vec<usize> = (0..n).filter(|i| !rows.contains_key(i)).collect();
    if !missing.is_empty() {
        return Err(SweepError::Mismatch(format!(
            "{} of {n} samples are missing (first: {:?}); run the missing shards or resume the run",
            missing.len(),
            &missing[..missing.len().min(5)]
        ))
        .into());
    }
    std::fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    let spec_text = serde_json::to_string_pretty(&setup.spec)? + "\n";
    store::write_atomic(&out.join(files::SPEC), spec_text.as_bytes())?;
    let rows: Vec<Vec<String>> = rows.into_values().collect();
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header(&setup.scenario.uncertainty))?;
    for r in &rows {
        w.write_record(r)?;
    }
    store::write_atomic(&out.join(files::ROWS), &w.into_inner().map_err(|e| e.into_error())?)?;
    let summary = summary(&setup, &rows);
    store::write_atomic(&out.join(files::JSON), (serde_json::to_string_pretty(&summary)? + "\n").as_bytes())?;
    if let Some(i) = worst(&setup, &rows) {
        store::write_atomic(&out.join(files::WORST), worst_scenario(&setup, i, &rows[i])?.as_bytes())?;
    } else {
        let _ = std::fs::remove_file(out.join(files::WORST));
    }
    Ok(Finished { setup, rows, summary })
}
