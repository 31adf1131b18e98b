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
                    let others = others_of(g, k, a);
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
        "convergence": convergence_summary(spec, rows),
    })
}

/// Variant `v`'s value on every axis but axis `k`, by key.
fn others_of(g: &crate::sweep::Grid, k: usize, v: usize) -> BTreeMap<&str, f64> {
    let values = g.variant(v);
    g.axes.iter().enumerate().filter(|(m, _)| *m != k).map(|(m, ax)| (ax.key.as_str(), values[m])).collect()
}

/// The grid's physics-step axis.
pub const DT_AXIS: &str = "sim_dt_ms";

/// With a [`DT_AXIS`] of two or more steps: the cells (the variants that
/// differ only in the step) and, per engine, whether each cell's verdict
/// converged in the step by crosscheck's criteria
/// ([`crate::crosscheck::convergence`]: the same `fell`, no blow-up, fall
/// times within 0.25 s; the rows carry no planned distance, so distances are
/// not judged), the largest step the base; with `--engine both`, whether the
/// engines agree (at the base step) on the cells where both converged. `None`
/// without such an axis.
pub fn convergence_summary(spec: &SweepSpec, rows: &[Vec<String>]) -> Option<Value> {
    use crate::crosscheck::convergence::{StepRun, judge};
    let g = &spec.grid;
    let k = g.axes.iter().position(|a| a.key == DT_AXIS)?;
    let axis = &g.axes[k];
    if axis.values.len() < 2 {
        return None;
    }
    let stride: usize = g.axes[k + 1..].iter().map(|a| a.values.len()).product();
    let len = axis.values.len();
    // The steps largest first: the base, then the refinements.
    let mut order: Vec<usize> = (0..len).collect();
    order.sort_by(|&a, &b| axis.values[b].total_cmp(&axis.values[a]));
    let h = header_for(spec);
    let col = |name: &str| h.iter().position(|c| c == name);
    let both = spec.engine.as_deref() == Some("both");
    let engines: Vec<(&str, &str)> =
        if both { vec![("rapier", ""), ("mujoco", "mujoco_")] } else { vec![("rapier", "")] };
    let agree_col = col("engines_agree");
    let mut cells = Vec::new();
    let mut counts: BTreeMap<&str, [usize; 4]> = BTreeMap::new();
    let (mut both_converged, mut agree, mut disagree) = (0usize, 0usize, 0usize);
    // `fell` alone: the same at every step, no blow-up (fall times free).
    let (mut both_fell_converged, mut fell_agree, mut fell_disagree) = (0usize, 0usize, 0usize);
    for base in (0..g.len()).filter(|v| (v / stride).is_multiple_of(len)) {
        let members: Vec<usize> = order.iter().map(|&j| base + j * stride).collect();
        let others = others_of(g, k, base);
        let mut cell = serde_json::Map::new();
        cell.insert("others".into(), json!(others));
        let mut all_converged = true;
        let mut base_fell: Vec<Option<bool>> = Vec::new();
        for (engine, prefix) in &engines {
            let field = |r: &Vec<String>, name: &str| col(&format!("{prefix}{name}")).and_then(|c| r.get(c)).cloned();
            let runs: Option<Vec<StepRun>> = members
                .iter()
                .map(|&v| {
                    let r = &rows[v];
                    let fell = field(r, "fell").filter(|f| !f.is_empty())?;
                    Some(StepRun {
                        dt_s: g.variant(v)[k] * 1e-3,
                        solver_iterations: 1,
                        fell: fell == "1",
                        fall_time_s: field(r, "fall_time_s").and_then(|t| t.parse().ok()),
                        numerical_failure: field(r, "numerical_failure").as_deref() == Some("1"),
                        distance_mm: field(r, "distance_mm").and_then(|t| t.parse().ok()).unwrap_or(f64::NAN),
                    })
                })
                .collect();
            let slot = counts.entry(engine).or_default();
            match runs {
                Some(runs) => {
                    let fell_converged = runs.iter().all(|r| !r.numerical_failure && r.fell == runs[0].fell);
                    base_fell.push(fell_converged.then_some(runs[0].fell));
                    slot[3] += usize::from(fell_converged);
                    let c = judge(runs, None);
                    slot[if c.converged { 0 } else { 1 }] += 1;
                    all_converged &= c.converged;
                    let mut v = json!(c);
                    v["fell_converged"] = json!(fell_converged);
                    cell.insert((*engine).into(), v);
                }
                None => {
                    slot[2] += 1;
                    all_converged = false;
                    base_fell.push(None);
                    cell.insert((*engine).into(), Value::Null);
                }
            }
        }
        if both && all_converged {
            both_converged += 1;
            let verdict = agree_col.and_then(|c| rows[members[0]].get(c)).map(String::as_str);
            match verdict {
                Some("1") => agree += 1,
                Some("0") => disagree += 1,
                _ => {}
            }
            cell.insert("engines_agree".into(), json!(verdict == Some("1")));
        }
        if let [Some(r), Some(m)] = base_fell[..] {
            both_fell_converged += 1;
            if r == m {
                fell_agree += 1
            } else {
                fell_disagree += 1
            }
            cell.insert("engines_agree_on_fell".into(), json!(r == m));
        }
        cells.push(Value::Object(cell));
    }
    let per_engine: serde_json::Map<String, Value> = counts
        .iter()
        .map(|(e, c)| {
            (
                e.to_string(),
                json!({"converged": c[0], "not_converged": c[1], "no_verdict": c[2], "fell_converged": c[3]}),
            )
        })
        .collect();
    let steps: Vec<f64> = order.iter().map(|&j| axis.values[j]).collect();
    Some(json!({
        "axis": DT_AXIS,
        "steps_ms": steps,
        "criterion": "every step gives the base (largest) step's verdict: same fell, no blow-up, fall times within 0.25 s (distances not judged: no planned distance in the rows)",
        "cells": cells.len(),
        "engines": per_engine,
        "both_converged": if both { json!(both_converged) } else { Value::Null },
        "agree_where_both_converged": if both { json!({"agree": agree, "disagree": disagree}) } else { Value::Null },
        "fell_alone": {
            "criterion": "the same fell at every step and no blow-up (fall times not judged)",
            "both_converged": if both { json!(both_fell_converged) } else { Value::Null },
            "agree_where_both_converged": if both { json!({"agree": fell_agree, "disagree": fell_disagree}) } else { Value::Null },
        },
        "by_cell": cells,
    }))
}

/// The terminal's line for [`convergence_summary`].
pub fn convergence_line(c: &Value) -> String {
    let steps: Vec<String> = c["steps_ms"].as_array().into_iter().flatten().map(|v| v.to_string()).collect();
    // One sentence per criterion: each engine's converged cells (`key`), then
    // the cells both converged on and the engines' agreement there (`both`).
    let sentence = |head: String, key: &str, both: &Value| {
        let mut line = head;
        for engine in ["rapier", "mujoco"] {
            let n = &c["engines"][engine];
            if n.is_object() {
                let _ = write!(line, " {engine} {} of {} cells,", n[key], c["cells"]);
            }
        }
        if both["both_converged"].is_number() {
            let a = &both["agree_where_both_converged"];
            let _ = write!(
                line,
                " both {}: the engines agree on {} of them, disagree on {}",
                both["both_converged"], a["agree"], a["disagree"]
            );
        }
        line.trim_end_matches(',').to_string()
    };
    let full =
        sentence(format!("  verdicts converged in the step ({DT_AXIS} {}) on", steps.join(", ")), "converged", c);
    let fell =
        sentence("  whether it falls alone (fall times free): converged on".into(), "fell_converged", &c["fell_alone"]);
    format!("{full}\n{fell}")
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Grid;

    #[test]
    fn convergence_groups_the_steps_of_a_cell_and_judges_each_engine() {
        // Two cells (friction 0.5, 0.8) at three steps; the values set by hand.
        let grid = Grid::parse(&["friction=0.5,0.8".into(), "sim_dt_ms=0.25,0.5,0.125".into()]).unwrap();
        let spec = SweepSpec {
            base_source: "test".into(),
            base_toml: String::new(),
            grid: grid.clone(),
            samples: None,
            engine: Some("both".into()),
        };
        let h = header_for(&spec);
        let c = |name: &str| h.iter().position(|x| x == name).unwrap();
        // Per variant (friction slowest; steps in the order given: 0.25, 0.5,
        // 0.125): rapier (fell, t), MuJoCo (fell, t), agree.
        let table = [
            // friction 0.5: rapier falls at 1.0 / 1.1 / 1.6 s (`fell` converged,
            // the fall time not), MuJoCo walks at 0.25 ms only (not converged)
            ("1", "1.1", "0", "", "0"),
            ("1", "1.0", "1", "1.0", "1"),
            ("1", "1.6", "1", "1.02", "1"),
            // friction 0.8: both walk at every step (converged, agree)
            ("0", "", "0", "", "1"),
            ("0", "", "0", "", "1"),
            ("0", "", "0", "", "1"),
        ];
        let rows: Vec<Vec<String>> = table
            .iter()
            .enumerate()
            .map(|(v, (rf, rt, mf, mt, a))| {
                let mut r = vec![String::new(); h.len()];
                r[0] = v.to_string();
                for (k, x) in grid.variant(v).iter().enumerate() {
                    r[1 + k] = x.to_string();
                }
                for (name, val) in [
                    ("fell", rf),
                    ("fall_time_s", rt),
                    ("numerical_failure", &"0"),
                    ("mujoco_fell", mf),
                    ("mujoco_fall_time_s", mt),
                    ("mujoco_numerical_failure", &"0"),
                    ("engines_agree", a),
                ] {
                    r[c(name)] = val.to_string();
                }
                r
            })
            .collect();
        let s = convergence_summary(&spec, &rows).expect("a sim_dt_ms axis");
        assert_eq!(s["steps_ms"], json!([0.5, 0.25, 0.125]), "the largest step is the base");
        assert_eq!(s["cells"], 2);
        assert_eq!(s["engines"]["rapier"]["converged"], 1);
        assert_eq!(s["engines"]["mujoco"]["converged"], 1);
        assert_eq!(s["engines"]["mujoco"]["not_converged"], 1);
        assert_eq!(s["both_converged"], 1);
        assert_eq!(s["agree_where_both_converged"]["agree"], 1);
        let reasons = &s["by_cell"][0]["mujoco"]["reasons"];
        assert!(reasons[0].as_str().unwrap().contains("dt 0.2500 ms x 1 iterations: fell false"), "{reasons}");
        let line = convergence_line(&s);
        assert!(line.contains("rapier 1 of 2 cells, mujoco 1 of 2 cells, both 1"), "{line}");
        assert!(s["by_cell"][0]["rapier"]["reasons"][0].as_str().unwrap().contains("falls at 1.600 s"));
        // `fell` alone: MuJoCo's walk at 0.25 ms breaks it too; rapier's
        // fall times move, its `fell` does not.
        assert_eq!(s["engines"]["rapier"]["fell_converged"], 2);
        assert_eq!(s["engines"]["mujoco"]["fell_converged"], 1);
        assert_eq!(s["fell_alone"]["both_converged"], 1);
        assert_eq!(s["fell_alone"]["agree_where_both_converged"]["agree"], 1);
        // Without the axis, nothing.
        let flat = SweepSpec { grid: Grid::parse(&["friction=0.5,0.8".into()]).unwrap(), ..spec };
        assert!(convergence_summary(&flat, &rows[..2]).is_none());
    }
}
