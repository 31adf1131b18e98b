//! `robustness.json` ([`summary`]): the run, P(fall) and the other
//! probabilities with their Wilson intervals, the quantiles, the sensitivity
//! ranking ([`sensitivity`], [`SENSITIVITY_METHOD`]) and the worst sample.

use super::files;
use super::rows::{RowOutcome, column, outcome};
use super::setup::Setup;
use super::stats::{Proportion, Quantiles, spearman};
use super::worst::worst;
use crate::scenario::uncertainty::{Dist, Uncertainty};
use serde::Serialize;
use serde_json::{Value, json};

fn dist_json(d: &Dist) -> Value {
    match d {
        Dist::Uniform { min, max } => json!({"dist": "uniform", "min": min, "max": max}),
        Dist::Normal { mean, sd, min, max } => {
            json!({"dist": "normal", "mean": mean, "sd": sd, "min": min, "max": max})
        }
        Dist::Choice(v) => json!({"dist": "choice", "values": v}),
    }
}

/// One parameter's line of the sensitivity ranking.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// The column (`friction`, `backlash_deg.l_knee`).
    pub parameter: String,
    /// Spearman's rank correlation with the outcome in the worst-sample order
    /// ([`severity`]; `None`: the parameter does not vary). Negative: larger
    /// values make it worse.
    pub spearman_rho: Option<f64>,
    /// Spearman's rank correlation with the simulated margin alone.
    pub spearman_rho_margin: Option<f64>,
    /// Spearman's rank correlation with the fall (0/1) (`None`: either does not vary).
    pub spearman_rho_fall: Option<f64>,
    /// P(fall) among the samples in the parameter's lowest quarter.
    pub p_fall_lowest_quarter: Proportion,
    /// P(fall) among the samples in the parameter's highest quarter.
    pub p_fall_highest_quarter: Proportion,
    /// What the ranking sorts by: |spearman_rho| (0 when undefined).
    pub score: f64,
}

/// How good a sample's outcome is, as a number whose order is the
/// worst-sample order ([`worst`]): every fall below every upright sample, an
/// earlier fall below a later one, an upright sample by its simulated margin
/// (mm; none counts as the lowest). Only its order is used.
pub fn severity(o: &RowOutcome) -> f64 {
    if o.fell { -1e9 + o.fall_time_s.unwrap_or(0.0) } else { o.margin_mm.unwrap_or(-1e8) }
}

/// The method, in words, for the summary.
pub const SENSITIVITY_METHOD: &str = "Parameters ranked by |Spearman rank correlation| between the parameter's \
     value and the outcome in the worst-sample order: every fall below every upright sample, an earlier fall below \
     a later one, upright samples by their simulated minimum static margin (the simulated COG's distance inside the \
     polygon of the feet in contact, negative outside). Why: it is defined in every sample, so the ranking works \
     at P(fall) = 0 or 1, where a split by outcome is empty, and a fall counts as worse than any margin; a rank \
     correlation needs no model of the relation and no scale for mixing fall times with margins. Beside it: the rank \
     correlation with the margin alone and with the fall (0/1), and P(fall) in the lowest and highest quarter of \
     each parameter (Wilson 95 %). A parameter that does not vary has no correlation, scores 0 and ranks last; with \
     n samples, |rho| below about 2/sqrt(n) is noise.";

/// The |rho| the largest of `k` correlations of pure noise reaches with `n`
/// samples, about `sqrt(2 ln(2k) / n)` (the maximum of `k` normal variables
/// of standard deviation `1/sqrt(n)`): a ranking's top entry below it says
/// nothing. `None` without samples or parameters.
pub fn noise_level(k: usize, n: usize) -> Option<f64> {
    (k > 0 && n > 0).then(|| (2.0 * (2.0 * k as f64).ln() / n as f64).sqrt())
}

/// The ranking over every parameter column, strongest first.
pub fn sensitivity(u: &Uncertainty, rows: &[Vec<String>]) -> Vec<Sensitivity> {
    let kept: Vec<&Vec<String>> = rows.iter().filter(|r| outcome(u, r).verdict).collect();
    let margin: Vec<f64> = kept.iter().map(|r| outcome(u, r).margin_mm.unwrap_or(f64::NEG_INFINITY)).collect();
    let fell: Vec<f64> = kept.iter().map(|r| f64::from(u8::from(outcome(u, r).fell))).collect();
    let severity: Vec<f64> = kept.iter().map(|r| severity(&outcome(u, r))).collect();
    let mut out: Vec<Sensitivity> = u
        .columns()
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let x: Vec<f64> = kept.iter().map(|r| r[1 + k].parse().unwrap_or(f64::NAN)).collect();
            let q = Quantiles::of(x.iter().copied());
            let split = |keep: &dyn Fn(f64) -> bool| {
                let sel: Vec<usize> = (0..x.len()).filter(|&j| keep(x[j])).collect();
                Proportion::new(sel.iter().filter(|&&j| fell[j] > 0.5).count(), sel.len())
            };
            let (p25, p75) = (q.p25.unwrap_or(f64::NAN), q.p75.unwrap_or(f64::NAN));
            let rho = spearman(&x, &severity);
            Sensitivity {
                parameter: name.clone(),
                spearman_rho: rho,
                spearman_rho_margin: spearman(&x, &margin),
                spearman_rho_fall: spearman(&x, &fell),
                p_fall_lowest_quarter: split(&|v| v <= p25),
                p_fall_highest_quarter: split(&|v| v >= p75),
                score: rho.map_or(0.0, f64::abs),
            }
        })
        .collect();
    // Stable: equal scores keep the columns' order.
    out.sort_by(|a, b| b.score.total_cmp(&a.score));
    out
}

/// `robustness.json`: the run, the probabilities with their intervals, the
/// quantiles, the sensitivity ranking, the worst sample. No clock, no path of
/// the output folder: the same rows give the same bytes.
pub fn summary(setup: &Setup, rows: &[Vec<String>]) -> Value {
    let u = &setup.scenario.uncertainty;
    let outs: Vec<RowOutcome> = rows.iter().map(|r| outcome(u, r)).collect();
    let verdicts: Vec<&RowOutcome> = outs.iter().filter(|o| o.verdict).collect();
    let n = verdicts.len();
    let count = |f: &dyn Fn(&RowOutcome) -> bool| verdicts.iter().filter(|o| f(o)).count();
    let class_count = |c: &str| rows.iter().filter(|r| r[column(u, "class")] == c).count();
    let q = |f: &dyn Fn(&RowOutcome) -> Option<f64>| Quantiles::of(verdicts.iter().filter_map(|o| f(o)));
    let ranking = sensitivity(u, rows);
    let worst = worst(setup, rows).map(|i| {
        let o = outs[i];
        json!({
            "sample": i,
            "fell": o.fell,
            "fall_time_s": o.fall_time_s,
            "simulated_min_margin_mm": o.margin_mm,
            "distance_mm": o.distance_mm,
            "file": files::WORST,
            "rule": "a fall before no fall; the earliest fall; else the smallest simulated margin",
        })
    });
    json!({
        "scenario": setup.spec.scenario_source,
        "uncertainty_source": setup.spec.uncertainty_source.as_deref().unwrap_or(&setup.spec.scenario_source),
        "seed": setup.spec.seed,
        "samples": setup.spec.samples,
        "engine": setup.spec.engine.as_deref().unwrap_or("rapier"),
        "uncertainty": u.params.iter().map(|(k, d)| {
            let mut v = dist_json(d);
            v["key"] = json!(k.name);
            v["components"] = json!(k.shape.len());
            v
        }).collect::<Vec<_>>(),
        "plan": {
            "statically_stable": setup.plan.statically_stable(),
            "min_margin_mm": setup.plan.min_margin_m() * 1e3,
        },
        "classes": {
            "upright": class_count("upright"),
            "fell": class_count("fell"),
            "numerical_failure": class_count("numerical_failure"),
            "error": class_count("error"),
        },
        "interval": "95 % Wilson score interval over the samples with a verdict (upright or fell)",
        "p_fall": Proportion::new(count(&|o| o.fell), n),
        "p_prediction_held": Proportion::new(count(&|o| o.prediction_held), n),
        "p_balance_lost": Proportion::new(count(&|o| o.balance_lost), n),
        "quantiles": {
            "distance_mm": q(&|o| o.distance_mm),
            "max_tilt_deg": q(&|o| o.max_tilt_deg),
            "max_slip_mm": q(&|o| o.max_slip_mm),
            "simulated_min_margin_mm": q(&|o| o.margin_mm),
            "fall_time_s": q(&|o| o.fall_time_s),
        },
        "sensitivity": {
            "method": SENSITIVITY_METHOD,
            "noise_level_abs_rho": noise_level(u.columns().len(), n),
            "ranking": ranking,
        },
        "worst": worst,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_noise_level_is_the_largest_of_k_noise_correlations() {
        // docs/robustness.md's figures: 117 parameters, 100 samples ~ 0.33; 20 samples ~ 0.74.
        assert!((noise_level(117, 100).unwrap() - 0.33).abs() < 0.005);
        assert!((noise_level(117, 20).unwrap() - 0.74).abs() < 0.005);
        assert_eq!(noise_level(0, 20), None);
        // Against pure noise: the mean over 40 trials of the largest |rho| of 117
        // independent uniform parameters with an independent outcome, 20 samples.
        // The formula is the asymptotic maximum of k normals; for the |rho| of 20
        // ranks it is a slight overestimate, expected within 20 %.
        use rand::{Rng, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let (k, n, trials) = (117, 20, 40);
        let mut mean = 0.0;
        for _ in 0..trials {
            let y: Vec<f64> = (0..n).map(|_| rng.random::<f64>()).collect();
            let mut best: f64 = 0.0;
            for _ in 0..k {
                let x: Vec<f64> = (0..n).map(|_| rng.random::<f64>()).collect();
                best = best.max(spearman(&x, &y).unwrap().abs());
            }
            mean += best / trials as f64;
        }
        let level = noise_level(k, n).unwrap();
        assert!((mean - level).abs() < 0.2 * level, "noise maxima average {mean:.3}, level {level:.3}");
    }
}
