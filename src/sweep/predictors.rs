//! Which predictor is right, and when: over a sweep's simulated variants, a
//! confusion matrix per predictor of the outcome against the physics'.
//!
//! Predictors (each says "stable" or "unstable" from the plan alone):
//!
//! * `static`: the thesis's check (5.2), the COG in the planned support
//!   polygon at every sample (the row's `predicted_statically_stable`);
//! * `zmp`: the planned multi-body ZMP ([`biped_gait::zmp`]) in the planned
//!   polygon at every sample;
//! * `cart_table`: its cart-table estimate c - (c_z / g) c'' in the polygon;
//! * `static_and_zmp`: both the static and the ZMP check pass.
//!
//! The ZMP margins are not in the sweep's rows: each variant is planned again
//! from the sweep's base scenario and the variant's axis values (planning is
//! deterministic, milliseconds per variant; no physics is rerun).
//!
//! Per predictor: `stable_upright`, `stable_fell` (**false safe**: predicted
//! stable, fell), `unstable_upright` (false alarm), `unstable_fell`;
//! `accuracy` = (stable_upright + unstable_fell) / all, `false_safe_rate` =
//! stable_fell / (variants that fell) (the share of falls the predictor
//! missed) and `fell_when_predicted_stable` = stable_fell / (predicted
//! stable). Only variants with a feasible plan and a simulation without
//! numerical failure count.

use std::path::Path;

use biped_gait::{BOUNDARY_TOLERANCE_M, static_stability, zmp::min_zmp_margin_m};
use serde_json::{Value, json};

use crate::scenario::{Scenario, ScenarioToml};
use crate::sweep::{Class, SweepSpec, column};

/// The four cells of a confusion matrix (positive = predicted stable).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Confusion {
    /// Predicted stable, stayed up.
    pub stable_upright: usize,
    /// Predicted stable, fell: false safe.
    pub stable_fell: usize,
    /// Predicted unstable, stayed up: false alarm.
    pub unstable_upright: usize,
    /// Predicted unstable, fell.
    pub unstable_fell: usize,
}

impl Confusion {
    /// Counts one variant.
    pub fn add(&mut self, predicted_stable: bool, fell: bool) {
        match (predicted_stable, fell) {
            (true, false) => self.stable_upright += 1,
            (true, true) => self.stable_fell += 1,
            (false, false) => self.unstable_upright += 1,
            (false, true) => self.unstable_fell += 1,
        }
    }

    /// Variants counted.
    pub fn total(&self) -> usize {
        self.stable_upright + self.stable_fell + self.unstable_upright + self.unstable_fell
    }

    /// Share of right predictions; `None` when nothing was counted.
    pub fn accuracy(&self) -> Option<f64> {
        ratio(self.stable_upright + self.unstable_fell, self.total())
    }

    /// Share of the falls predicted stable.
    pub fn false_safe_rate(&self) -> Option<f64> {
        ratio(self.stable_fell, self.stable_fell + self.unstable_fell)
    }

    /// Share of the variants predicted stable that fell.
    pub fn fell_when_predicted_stable(&self) -> Option<f64> {
        ratio(self.stable_fell, self.stable_fell + self.stable_upright)
    }

    /// As JSON, with the rates.
    pub fn to_json(&self) -> Value {
        json!({
            "stable_upright": self.stable_upright,
            "stable_fell": self.stable_fell,
            "unstable_upright": self.unstable_upright,
            "unstable_fell": self.unstable_fell,
            "accuracy": self.accuracy(),
            "false_safe_rate": self.false_safe_rate(),
            "fell_when_predicted_stable": self.fell_when_predicted_stable(),
        })
    }
}

fn ratio(a: usize, b: usize) -> Option<f64> {
    (b > 0).then(|| a as f64 / b as f64)
}

/// The predictors' names, in report order.
pub const PREDICTORS: [&str; 4] = ["static", "zmp", "cart_table", "static_and_zmp"];

/// One variant's plan-side margins, m: (static, ZMP, cart-table), each the
/// minimum over the plan.
pub fn plan_margins(scenario: &Scenario) -> Result<(f64, Option<f64>, Option<f64>), String> {
    let robot = crate::runner::robot_for(scenario).map_err(|e| format!("{e:#}"))?;
    let plan = biped_gait::plan(&robot, &scenario.plan).map_err(|e| e.to_string())?;
    let zmp = biped_gait::planned_zmp(&robot, &plan).map_err(|e| e.to_string())?;
    let cart = zmp.as_ref().map(|z| {
        plan.samples
            .iter()
            .zip(z)
            .map(|(s, z)| static_stability(&s.polygon_in_ukks, z.cart_table_in_ukks).margin_m)
            .fold(f64::INFINITY, f64::min)
    });
    Ok((plan.min_margin_m(), zmp.as_deref().map(min_zmp_margin_m), cart))
}

/// One variant's verdict per predictor, in [`PREDICTORS`] order (`true`:
/// predicted stable), and the plan-side margins behind them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VariantVerdicts {
    /// Variant index (the row's first column).
    pub variant: usize,
    /// Index of its row in the rows given.
    pub row: usize,
    /// Per predictor: predicted stable.
    pub stable: [bool; 4],
    /// Smallest planned-ZMP margin, m.
    pub zmp_margin_m: f64,
    /// Smallest cart-table margin, m.
    pub cart_table_margin_m: f64,
}

/// Every predictor's verdict on each row for which `keep` holds: the static
/// one from the row (`predicted_statically_stable`), the others from the
/// variant planned again from the sweep's base scenario. Rows that cannot
/// be planned (or have no ZMP: no interpolation) are left out and named in
/// the second list. `Err`: the base scenario does not parse.
pub fn verdicts(
    spec: &SweepSpec,
    rows: &[Vec<String>],
    keep: impl Fn(&[String]) -> bool,
) -> Result<(Vec<VariantVerdicts>, Vec<String>), String> {
    let base: ScenarioToml = toml::from_str(&spec.base_toml).map_err(|e| format!("{}: {e}", spec.base_source))?;
    let dir = Path::new(&spec.base_source).parent().map(Path::to_path_buf);
    let g = &spec.grid;
    let si = column(g, "predicted_statically_stable");
    let mut out = Vec::new();
    let mut errors = Vec::new();
    for (row, r) in rows.iter().enumerate() {
        if !keep(r) {
            continue;
        }
        let Ok(v) = r[0].parse::<usize>() else { continue };
        let static_ok = r[si] == "1";
        let scenario = match Scenario::resolve(g.apply(&base, v), &spec.base_source, dir.as_deref()) {
            Ok(s) => s,
            Err(e) => {
                errors.push(format!("variant {v}: {e}"));
                continue;
            }
        };
        let (zmp, cart) = match plan_margins(&scenario) {
            Ok((_, Some(zmp), Some(cart))) => (zmp, cart),
            Ok(_) => {
                errors.push(format!("variant {v}: no ZMP (no interpolation)"));
                continue;
            }
            Err(e) => {
                errors.push(format!("variant {v}: {e}"));
                continue;
            }
        };
        let zmp_ok = zmp >= -BOUNDARY_TOLERANCE_M;
        let cart_ok = cart >= -BOUNDARY_TOLERANCE_M;
        out.push(VariantVerdicts {
            variant: v,
            row,
            stable: [static_ok, zmp_ok, cart_ok, static_ok && zmp_ok],
            zmp_margin_m: zmp,
            cart_table_margin_m: cart,
        });
    }
    Ok((out, errors))
}

/// The confusion matrices of every predictor over a sweep's rows, as the
/// `predictors` block of `sweep.json`.
pub fn summary(spec: &SweepSpec, rows: &[Vec<String>]) -> Value {
    let g = &spec.grid;
    let (ci, fi) = (column(g, "class"), column(g, "fell"));
    let simulated = |r: &[String]| {
        matches!(
            Class::from_name(&r[ci]),
            Some(
                Class::PredictedStableUpright
                    | Class::PredictedStableFell
                    | Class::PredictedUnstableUpright
                    | Class::PredictedUnstableFell
            )
        )
    };
    let (verdicts, errors) = match verdicts(spec, rows, simulated) {
        Ok(v) => v,
        Err(e) => return json!({"error": e}),
    };
    let mut m = [Confusion::default(); 4];
    let mut per_variant = Vec::new();
    for v in &verdicts {
        let fell = rows[v.row][fi] == "1";
        for (k, &ok) in v.stable.iter().enumerate() {
            m[k].add(ok, fell);
        }
        per_variant.push(json!({
            "variant": v.variant,
            "fell": fell,
            "min_zmp_margin_mm": v.zmp_margin_m * 1e3,
            "min_cart_table_margin_mm": v.cart_table_margin_m * 1e3,
        }));
    }
    json!({
        "note": "per predictor, the plan's verdict against the simulated outcome over the simulated variants; \
                 false_safe_rate = falls predicted stable / falls (src/sweep/predictors.rs)",
        "confusion": PREDICTORS.iter().zip(&m).map(|(n, c)| (n.to_string(), c.to_json())).collect::<serde_json::Map<_, _>>(),
        "variants": per_variant,
        "errors": errors,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_follow_their_definitions() {
        let mut c = Confusion::default();
        for (p, f) in [(true, false), (true, false), (true, true), (false, true), (false, true), (false, false)] {
            c.add(p, f);
        }
        assert_eq!(c, Confusion { stable_upright: 2, stable_fell: 1, unstable_upright: 1, unstable_fell: 2 });
        assert_eq!(c.accuracy(), Some(4.0 / 6.0));
        assert_eq!(c.false_safe_rate(), Some(1.0 / 3.0));
        assert_eq!(c.fell_when_predicted_stable(), Some(1.0 / 3.0));
        assert_eq!(Confusion::default().accuracy(), None);
    }
}
