//! A sweep's output folder: prepared (its spec written, or checked to be the same
//! sweep when resuming) and finalized (the rows of one or more shards' folders
//! joined into `sweep.csv` and `sweep.json`, which `biped sweep merge` uses too).

use super::rows::{header_for, read_rows_for};
use super::{SweepError, SweepSpec, files, summary::summary_json};
use crate::store::{StoreError, write_atomic};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn io_err(path: &Path, e: impl std::fmt::Display) -> SweepError {
    StoreError::io(path, e).into()
}

fn data_err(path: &Path, e: impl std::fmt::Display) -> SweepError {
    StoreError::data(path, e).into()
}

/// Prepares an output folder: writes the spec, or checks that the one already there is
/// the same sweep; returns the variants already done (from `rows.csv`) for resuming.
pub fn prepare(out: &Path, spec: &SweepSpec) -> Result<std::collections::BTreeSet<usize>, SweepError> {
    std::fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    let spec_path = out.join(files::SPEC);
    let text = serde_json::to_string_pretty(spec).map_err(|e| data_err(&spec_path, e))? + "\n";
    if spec_path.exists() {
        let old = std::fs::read(&spec_path).map_err(|e| io_err(&spec_path, e))?;
        let old: SweepSpec = serde_json::from_slice(&old).map_err(|e| {
            data_err(
                &spec_path,
                format!("{e} (not a sweep spec this program wrote; delete the folder or use another --out)"),
            )
        })?;
        if &old != spec {
            return Err(SweepError::Mismatch(format!(
                "{} holds a different sweep (other base scenario or grid); use another --out or delete it",
                out.display()
            )));
        }
    } else {
        write_atomic(&spec_path, text.as_bytes())?;
    }
    let rows_path = out.join(files::ROWS);
    let mut done = std::collections::BTreeSet::new();
    if rows_path.exists() {
        for r in read_rows_for(&rows_path, spec)? {
            done.insert(r.0);
        }
    }
    Ok(done)
}

/// Joins the rows of one or more folders of the same sweep and writes `sweep.csv`,
/// `sweep.json` (and returns the parsed rows for the pictures) into `out`, each
/// whole or not at all ([`write_atomic`]).
pub fn finalize(dirs: &[PathBuf], out: &Path) -> Result<(SweepSpec, Vec<Vec<String>>), SweepError> {
    let mut spec: Option<SweepSpec> = None;
    let mut rows: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    for d in dirs {
        let p = d.join(files::SPEC);
        let s: SweepSpec = serde_json::from_slice(&std::fs::read(&p).map_err(|e| io_err(&p, e))?)
            .map_err(|e| data_err(&p, format!("{e} (not a sweep spec this program wrote)")))?;
        match &spec {
            None => spec = Some(s),
            Some(first) if *first != s => {
                return Err(SweepError::Mismatch(format!(
                    "{} belongs to a different sweep than {}",
                    d.display(),
                    dirs[0].display()
                )));
            }
            _ => {}
        }
        let this = spec.as_ref().expect("set above");
        let rows_path = d.join(files::ROWS);
        if !rows_path.exists() {
            continue;
        }
        for (v, r) in read_rows_for(&rows_path, this)? {
            if let Some(old) = rows.insert(v, r.clone())
                && old != r
            {
                return Err(SweepError::Mismatch(format!("variant {v} has two different rows (in {})", d.display())));
            }
        }
    }
    let spec = spec.ok_or_else(|| SweepError::Mismatch("no sweep folders given".into()))?;
    let n = spec.grid.len();
    let missing: Vec<usize> = (0..n).filter(|v| !rows.contains_key(v)).collect();
    if !missing.is_empty() {
        return Err(SweepError::Mismatch(format!(
            "{} of {n} variants are missing (first: {:?}); run the missing shards or resume the sweep",
            missing.len(),
            &missing[..missing.len().min(5)]
        )));
    }
    std::fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    let csv_path = out.join(files::CSV);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header_for(&spec)).map_err(|e| io_err(&csv_path, e))?;
    for r in rows.values() {
        w.write_record(r).map_err(|e| io_err(&csv_path, e))?;
    }
    let bytes = w.into_inner().map_err(|e| io_err(&csv_path, e.error()))?;
    write_atomic(&csv_path, &bytes)?;
    let rows: Vec<Vec<String>> = rows.into_values().collect();
    let summary = summary_json(&spec, &rows);
    let json_path = out.join(files::JSON);
    let text = serde_json::to_string_pretty(&summary).map_err(|e| data_err(&json_path, e))? + "\n";
    write_atomic(&json_path, text.as_bytes())?;
    Ok((spec, rows))
}
