//! `sweep.json`: the grid, the classes and confusion matrix, where along each axis
//! the class changes, the predictors' scores and the engines' agreement.

use super::SweepSpec;
use super::rows::{Class, column, header_for};
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The summary: the grid, the confusion matrix, and per axis where the class changes.
pub fn summary_json(spec: &SweepSpec, rows: &[Vec<String>]) -> Value {
    let g = &spec.grid;
    let ci = column(g, "class");
    let class_of = |r: &Vec<String>| Class::from_name(&r[ci]).expect("rows were written by this program");
    let mut counts: BTreeMap<Class, usize> = BTreeMap::new();
    for r in rows {
        *counts.entry(class_of(r)).or_default() += 1;
    }
    let c = |k: Class| counts.get(&k).copied().unwrap_or(0);
    let confusion = json!({
        "predicted_stable": {"upright": c(Class::PredictedStableUpright), "fell": c(Class::PredictedStableFell)},
        "predicted_unstable": {"upright": c(Class::PredictedUnstableUpright), "fell": c(Class::PredictedUnstableFell)},
        "infeasible_plan": c(Class::InfeasiblePlan),
        "numerical_failure": c(Class::NumericalFailure),
        "simulation_error": c(Class::SimulationError),
    });
    // Boundaries: along each axis, with the other axes fixed, where the class changes.
    let mut boundaries = Vec::new();
    for (k, axis) in g.axes.iter().enumerate() {
        let stride: usize = g.axes[k + 1..].iter().map(|a| a.values.len()).product();
        let len = axis.values.len();
        let mut changes = Vec::new();
        for base in 0..g.len() {
            if !(base / stride).is_multiple_of(len) {
                continue;
            }
            for j in 0..len.saturating_sub(1) {
                let (a, b) = (base + j * stride, base + (j + 1) * stride);
                let (ca, cb) = (class_of(&rows[a]), class_of(&rows[b]));
                if ca != cb {
                    let others: BTreeMap<&str, f64> = g
                        .axes
                        .iter()
                        .enumerate()
                        .filter(|(m, _)| *m != k)
                        .map(|(m, ax)| (ax.key.as_str(), g.variant(a)[m]))
                        .collect();
                    changes.push(json!({
                        "between": [axis.values[j], axis.values[j + 1]],
                        "from": ca.name(),
                        "to": cb.name(),
                        "others": others,
                    }));
                }
            }
        }
        boundaries.push(json!({"axis": axis.key, "changes": changes}));
    }
    let mut text = String::new();
    for a in &g.axes {
        let _ = write!(text, "{} x{} ", a.key, a.values.len());
    }
    json!({
        "base": spec.base_source,
        "grid": g.axes.iter().map(|a| json!({"key": a.key, "values": a.values})).collect::<Vec<_>>(),
        "variants": rows.len(),
        "classes": Class::ALL.iter().map(|k| (k.name().to_string(), json!(c(*k)))).collect::<serde_json::Map<_, _>>(),
        "confusion_matrix": confusion,
        "boundaries": boundaries,
        "predictors": crate::sweep::predictors::summary(spec, rows),
        "engines": engines_summary(spec, rows),
    })
}

/// With `--engine both`: how many variants the engines agree on, and rapier's
/// classes split by it; otherwise only which engine ran.
fn engines_summary(spec: &SweepSpec, rows: &[Vec<String>]) -> Value {
    if spec.engine.as_deref() != Some("both") {
        return json!({"engine": spec.engine.as_deref().unwrap_or("rapier")});
    }
    let h = header_for(spec);
    let col = |name: &str| h.iter().position(|c| c == name).expect("engine columns");
    let (ai, ci) = (col("engines_agree"), col("class"));
    let mut by_class: BTreeMap<String, [usize; 3]> = BTreeMap::new();
    let mut total = [0usize; 3];
    for r in rows {
        let k = match r.get(ai).map(String::as_str) {
            Some("1") => 0,
            Some("0") => 1,
            _ => 2,
        };
        total[k] += 1;
        by_class.entry(r[ci].clone()).or_default()[k] += 1;
    }
    let cell = |c: &[usize; 3]| json!({"agree": c[0], "disagree": c[1], "no_verdict": c[2]});
    json!({
        "engine": "both",
        "criterion": "same fell, no blow-up, fall times within 0.25 s when both fall (rapier's class)",
        "agreement": cell(&total),
        "by_rapier_class": by_class.iter().map(|(k, v)| (k.clone(), cell(v))).collect::<serde_json::Map<_, _>>(),
    })
}
