//! The rows of a run: the columns (`sample`, the parameter columns of the
//! uncertainty, [`OUTCOME_COLUMNS`]), a sample's parameter fields, reading a
//! rows file back (each row checked against its sample), appending to one, and
//! a row's outcome parsed ([`RowOutcome`]). Lengths in mm, times in s, angles
//! in deg, as the column names say.

use super::files;
use super::setup::Setup;
use crate::scenario::uncertainty::Uncertainty;
use crate::store::{self, StoreError};
use crate::sweep::SweepError;
use std::collections::BTreeMap;
use std::path::Path;

/// The outcome columns of a row, after `sample` and the parameters.
pub const OUTCOME_COLUMNS: [&str; 13] = [
    "class",
    "fell",
    "fall_time_s",
    "numerical_failure",
    "distance_mm",
    "lateral_drift_mm",
    "max_tilt_deg",
    "max_slip_mm",
    "simulated_min_margin_mm",
    "prediction_held",
    "balance_lost",
    "balance_lost_s",
    "error",
];

/// The CSV header: `sample`, the parameter columns, [`OUTCOME_COLUMNS`].
pub fn header(u: &Uncertainty) -> Vec<String> {
    std::iter::once("sample".to_string())
        .chain(u.columns())
        .chain(OUTCOME_COLUMNS.iter().map(|s| s.to_string()))
        .collect()
}

/// Sample `i`'s parameter fields as written in a row (shortest exact decimal).
pub fn parameter_fields(u: &Uncertainty, seed: u64, i: usize) -> Vec<String> {
    u.sample(seed, i as u64).into_iter().flat_map(|(_, v)| v.into_iter().map(|x| x.to_string())).collect()
}

/// The rows of a rows file, by sample, each checked against its sample's parameters.
pub fn read_rows(path: &Path, setup: &Setup) -> Result<BTreeMap<usize, Vec<String>>, SweepError> {
    let u = &setup.scenario.uncertainty;
    let want = header(u);
    let class_col = want.iter().position(|h| h == "class").expect("a class column");
    let mut out = BTreeMap::new();
    for (line, i, rec) in
        store::read_numbered_rows(path, &want, setup.spec.samples, ("sample", "run", "robustness run"))?
    {
        let bad = |what: String| -> SweepError {
            StoreError::data(path, format!("line {line}: {what} (not a row of this run)")).into()
        };
        let params = parameter_fields(u, setup.spec.seed, i);
        if rec[1..1 + params.len()] != params[..] {
            return Err(bad(format!("the parameters are not sample {i}'s of seed {}", setup.spec.seed)));
        }
        if !["upright", "fell", "numerical_failure", "error"].contains(&rec[class_col].as_str()) {
            return Err(bad(format!("unknown class `{}`", rec[class_col])));
        }
        if let Some(old) = out.insert(i, rec.clone())
            && old != rec
        {
            return Err(bad(format!("sample {i} twice, with different rows")));
        }
    }
    Ok(out)
}

/// Opens the rows file of a locked folder for appending (the header written if new).
pub fn open_rows(out: &Path, setup: &Setup, fsync: bool) -> Result<store::RowWriter, SweepError> {
    Ok(store::open_rows(&out.join(files::ROWS), &header(&setup.scenario.uncertainty), fsync)?)
}

/// A parsed outcome of one row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowOutcome {
    /// A verdict (upright or fell), not a numerical failure or an error.
    pub verdict: bool,
    /// Fell.
    pub fell: bool,
    /// When, s.
    pub fall_time_s: Option<f64>,
    /// The static prediction held.
    pub prediction_held: bool,
    /// The balance analysis says balance was lost.
    pub balance_lost: bool,
    /// Torso forward travel, mm.
    pub distance_mm: Option<f64>,
    /// Largest tilt, deg.
    pub max_tilt_deg: Option<f64>,
    /// Largest slip, mm.
    pub max_slip_mm: Option<f64>,
    /// Smallest simulated margin, mm.
    pub margin_mm: Option<f64>,
}

/// Column index of `name` in the rows of `u`.
pub fn column(u: &Uncertainty, name: &str) -> usize {
    header(u).iter().position(|h| h == name).expect("a known column")
}

/// The outcome of a row.
pub fn outcome(u: &Uncertainty, r: &[String]) -> RowOutcome {
    let h = header(u);
    let cell = |name: &str| &r[h.iter().position(|c| c == name).expect("a known column")];
    let f = |name: &str| cell(name).parse::<f64>().ok();
    let flag = |name: &str| cell(name) == "1";
    let class = cell("class");
    RowOutcome {
        verdict: class == "upright" || class == "fell",
        fell: class == "fell",
        fall_time_s: f("fall_time_s"),
        prediction_held: flag("prediction_held"),
        balance_lost: flag("balance_lost"),
        distance_mm: f("distance_mm"),
        max_tilt_deg: f("max_tilt_deg"),
        max_slip_mm: f("max_slip_mm"),
        margin_mm: f("simulated_min_margin_mm"),
    }
}
