//! `--uncertainty FILE` (`biped robustness`, `biped sweep --samples`): the
//! `[uncertainty]` table of another scenario file, used for this scenario and
//! validated against this scenario's servo, with that file's name in the
//! messages.

use super::{DistToml, resolve_uncertainty};
use crate::scenario::{Scenario, ScenarioError, ScenarioToml};
use std::collections::BTreeMap;

/// The `[uncertainty]` table of an `--uncertainty` file `src` with the text
/// `text` (any scenario file; only this table is used).
pub fn uncertainty_file(src: &str, text: &str) -> Result<BTreeMap<String, DistToml>, ScenarioError> {
    match ScenarioToml::parse(text, src)?.uncertainty {
        Some(t) => Ok(t),
        None => Err(ScenarioError::Toml {
            path: src.to_string(),
            message: "no [uncertainty] table (expected one, for --uncertainty)".into(),
        }),
    }
}

/// Gives `scenario` the uncertainty of an `--uncertainty` file's `table`,
/// validated against the scenario's servo with that file's name in the messages.
pub fn use_uncertainty_file(
    scenario: &mut Scenario,
    src: &str,
    table: &BTreeMap<String, DistToml>,
) -> Result<(), ScenarioError> {
    scenario.uncertainty = resolve_uncertainty(src, table, &scenario.physics.servo.model)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_without_an_uncertainty_table_says_so() {
        let e = uncertainty_file("other.toml", "[gait]\nsteps = 2\n").unwrap_err().to_string();
        assert_eq!(e, "other.toml: no [uncertainty] table (expected one, for --uncertainty)");
        let t = uncertainty_file("u.toml", "[uncertainty]\nfriction = { min = 0.5, max = 1.0 }\n").unwrap();
        assert_eq!(t.keys().collect::<Vec<_>>(), ["friction"]);
    }
}
