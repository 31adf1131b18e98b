//! One parameter's distribution: as written in `[uncertainty]` ([`DistToml`]),
//! validated against its key's range ([`Dist`], in the key's units), and one
//! draw of it.

use super::invalid;
use super::keys::Key;
use crate::scenario::ScenarioError;
use serde::{Deserialize, Serialize};

/// A distribution as written in `[uncertainty]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DistToml {
    /// `uniform` (default), `normal` (truncated to [min, max]) or `choice`.
    pub dist: Option<String>,
    /// Lower bound.
    pub min: Option<f64>,
    /// Upper bound.
    pub max: Option<f64>,
    /// Normal: mean.
    pub mean: Option<f64>,
    /// Normal: standard deviation.
    pub sd: Option<f64>,
    /// Choice: the values, drawn with equal probability.
    pub values: Option<Vec<f64>>,
}

/// A validated distribution, in the key's units.
#[derive(Debug, Clone, PartialEq)]
pub enum Dist {
    /// Uniform on `[min, max]`.
    Uniform {
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// Normal, truncated to `[min, max]`.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        sd: f64,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// One of the values, each equally likely.
    Choice(Vec<f64>),
}

impl Dist {
    /// Whether every draw is the same value.
    pub fn is_fixed(&self) -> bool {
        match self {
            Dist::Uniform { min, max } | Dist::Normal { min, max, .. } => min == max,
            Dist::Choice(v) => v.iter().all(|x| *x == v[0]),
        }
    }

    /// One draw.
    pub fn sample(&self, rng: &mut impl rand::Rng) -> f64 {
        match *self {
            Dist::Uniform { min, max } if min == max => min,
            Dist::Uniform { min, max } => min + (max - min) * rng.random::<f64>(),
            Dist::Normal { min, max, .. } if min == max => min,
            Dist::Normal { mean, sd: 0.0, .. } => mean,
            Dist::Normal { mean, sd, min, max } => {
                // Rejection: exact for the truncated normal. A window so narrow
                // against sd that 10 000 draws miss it is uniform to within the
                // window's width; draw uniformly then.
                for _ in 0..10_000 {
                    let x = mean + sd * standard_normal(rng);
                    if (min..=max).contains(&x) {
                        return x;
                    }
                }
                min + (max - min) * rng.random::<f64>()
            }
            Dist::Choice(ref v) => v[rng.random_range(0..v.len())],
        }
    }
}

/// One standard normal draw: the sensors' Box-Muller (`biped_sim::sensors::box_muller`, one law).
fn standard_normal(rng: &mut impl rand::Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    biped_sim::sensors::box_muller(u1, u2)
}

pub(super) fn resolve_dist(origin: &str, k: &Key, d: &DistToml) -> Result<Dist, ScenarioError> {
    let field = |f: &str| format!("uncertainty.{}.{f}", k.name);
    let kind = d.dist.as_deref().unwrap_or("uniform");
    let need = |f: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
        let v = v.ok_or_else(|| invalid(origin, field(f), "missing".into(), format!("`{f}` for dist = \"{kind}\"")))?;
        if !(v.is_finite() && (k.ok)(v)) {
            return Err(invalid(origin, field(f), v.to_string(), k.expected));
        }
        Ok(v)
    };
    let unused = |names: &[(&str, bool)]| -> Result<(), ScenarioError> {
        match names.iter().find(|(_, given)| *given) {
            Some((f, _)) => Err(invalid(origin, field(f), "given".into(), format!("no `{f}` with dist = \"{kind}\""))),
            None => Ok(()),
        }
    };
    match kind {
        "uniform" | "normal" => {
            unused(&[("values", d.values.is_some())])?;
            let (min, max) = (need("min", d.min)?, need("max", d.max)?);
            if min > max {
                return Err(invalid(origin, field("max"), max.to_string(), format!("max >= min ({min})")));
            }
            if kind == "uniform" {
                unused(&[("mean", d.mean.is_some()), ("sd", d.sd.is_some())])?;
                return Ok(Dist::Uniform { min, max });
            }
            let mean = need("mean", d.mean)?;
            if !(min..=max).contains(&mean) {
                return Err(invalid(
                    origin,
                    field("mean"),
                    mean.to_string(),
                    format!("a mean in [min, max] = [{min}, {max}]"),
                ));
            }
            let sd =
                d.sd.ok_or_else(|| invalid(origin, field("sd"), "missing".into(), "`sd` for dist = \"normal\""))?;
            if !(sd.is_finite() && sd >= 0.0) {
                return Err(invalid(origin, field("sd"), sd.to_string(), "a standard deviation >= 0"));
            }
            Ok(Dist::Normal { mean, sd, min, max })
        }
        "choice" => {
            unused(&[
                ("min", d.min.is_some()),
                ("max", d.max.is_some()),
                ("mean", d.mean.is_some()),
                ("sd", d.sd.is_some()),
            ])?;
            let values = d.values.clone().unwrap_or_default();
            if values.is_empty() {
                return Err(invalid(origin, field("values"), "[]".into(), "at least one value"));
            }
            for (i, v) in values.iter().enumerate() {
                if !(v.is_finite() && (k.ok)(*v)) {
                    return Err(invalid(origin, format!("{}[{i}]", field("values")), v.to_string(), k.expected));
                }
            }
            Ok(Dist::Choice(values))
        }
        other => Err(invalid(origin, field("dist"), format!("\"{other}\""), "\"uniform\", \"normal\" or \"choice\"")),
    }
}
