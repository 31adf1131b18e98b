//! A tuning study's search space (`--space FILE`): each parameter's key, kind
//! and range, and a point of it applied to a scenario.
//!
//! ```toml
//! [params.step_duration_s]
//! kind = "continuous"          # a real number in [min, max]
//! min = 2.0
//! max = 4.0
//! [params.steps]
//! kind = "integer"             # a whole number in [min, max]
//! min = 3
//! max = 5
//! [params.compliance_slope]
//! kind = "ordinal"             # one of ordered numbers (the slope bins)
//! values = [2, 4, 8, 16, 32]
//! [params.interp]
//! kind = "categorical"         # one of unordered names
//! values = ["cubic", "bspline"]
//! ```
//!
//! Keys: the sweep grid's ([`crate::sweep::KEYS`]: the gait's five parameters
//! and its step count, friction, torso mass, the ideal servo's gains, the
//! servos' control table and model, for all twelve servos); a joint group's
//! control table, `hips_KEY`, `knees_KEY`, `ankles_KEY` for KEY one of
//! compliance_slope, compliance_margin, punch, torque_limit, p_gain (the MX
//! and X series' P gain register) (`[servo.hips]`
//! and so on); the built-in stabiliser's gains ([`STABILISER_KEYS`]: setting
//! one turns the stabiliser on, `[controller] kind = "stabiliser"`); and
//! `interp` (categorical only).
//! Units as the key names say (mm, s, deg; register values for the control
//! table).

use crate::scenario::ScenarioToml;
use crate::sweep::grid::{Axis, Grid, KEYS};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A bad space file: the file, the key and what was wrong.
#[derive(Debug, thiserror::Error)]
pub enum SpaceError {
    /// The file is not TOML of the expected shape.
    #[error("{file}: {reason}")]
    Parse {
        /// The file.
        file: String,
        /// What the parser said.
        reason: String,
    },
    /// A parameter is not valid.
    #[error("{file}: params.{key}: {reason}")]
    Param {
        /// The file.
        file: String,
        /// The parameter's key.
        key: String,
        /// What was wrong and what was expected.
        reason: String,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SpaceToml {
    #[allow(dead_code)] // reason: a description for the reader of the file
    description: Option<String>,
    #[serde(default)]
    params: BTreeMap<String, ParamToml>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamToml {
    kind: String,
    min: Option<f64>,
    max: Option<f64>,
    values: Option<Vec<toml::Value>>,
}

/// What values a parameter takes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Kind {
    /// A real number in `[min, max]`.
    Continuous {
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// A whole number in `[min, max]`.
    Integer {
        /// Lower bound.
        min: i64,
        /// Upper bound.
        max: i64,
    },
    /// One of ordered numbers.
    Ordinal {
        /// The values, ascending.
        values: Vec<f64>,
    },
    /// One of unordered names.
    Categorical {
        /// The names.
        values: Vec<String>,
    },
}

/// One parameter of the space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Param {
    /// The scenario key it sets.
    pub key: String,
    /// Its kind and range.
    #[serde(flatten)]
    pub kind: Kind,
}

/// A parameter's value at one point of the space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Value {
    /// A number.
    Number(f64),
    /// A name (categorical).
    Name(String),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Number(x) => write!(f, "{x}"),
            Value::Name(s) => write!(f, "{s}"),
        }
    }
}

/// The search space: its parameters in key order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Space {
    /// The parameters.
    pub params: Vec<Param>,
}

/// Keys whose values are whole numbers (register contents, the step count).
const WHOLE: [&str; 7] =
    ["steps", "compliance_slope", "compliance_margin", "punch", "torque_limit", "p_gain", "moving_speed"];

/// The joint groups whose control table a space may vary on its own.
pub const GROUPS: [&str; 3] = ["hips", "knees", "ankles"];

/// The control-table keys of a joint group (`hips_compliance_slope`, ...).
pub const GROUP_KEYS: [&str; 5] = ["compliance_slope", "compliance_margin", "punch", "torque_limit", "p_gain"];

/// The built-in stabiliser's gains a space may vary (`[controller]` keys).
pub const STABILISER_KEYS: [&str; 6] =
    ["tilt_ankle", "tilt_hip", "rate_ankle_s", "rate_hip_s", "cop_damping_nm_s_per_rad", "sag_gain_per_s"];

/// A joint group's key (`knees_compliance_slope`): `(group, control-table key)`.
fn group_key(key: &str) -> Option<(&str, &str)> {
    GROUPS.iter().find_map(|g| {
        let k = key.strip_prefix(g)?.strip_prefix('_')?;
        GROUP_KEYS.contains(&k).then_some((*g, k))
    })
}

impl Space {
    /// Parses a space file's `text`; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Space, SpaceError> {
        let t: SpaceToml =
            toml::from_str(text).map_err(|e| SpaceError::Parse { file: file.into(), reason: e.to_string() })?;
        if t.params.is_empty() {
            return Err(SpaceError::Parse {
                file: file.into(),
                reason: "no [params.KEY] table: nothing to tune".into(),
            });
        }
        let mut params = Vec::new();
        for (key, p) in t.params {
            let bad = |reason: String| SpaceError::Param { file: file.into(), key: key.clone(), reason };
            let numeric = KEYS.iter().any(|(k, _)| *k == key)
                || group_key(&key).is_some()
                || STABILISER_KEYS.contains(&key.as_str());
            if !numeric && key != "interp" {
                let known: Vec<String> = KEYS
                    .iter()
                    .map(|(k, _)| k.to_string())
                    .chain(["GROUP_KEY (GROUP hips, knees, ankles; KEY compliance_slope, compliance_margin, punch, torque_limit, p_gain)".into()])
                    .chain(STABILISER_KEYS.iter().map(|k| k.to_string()))
                    .chain(["interp".into()])
                    .collect();
                return Err(bad(format!("unknown key; expected one of {}", known.join(", "))));
            }
            let whole = WHOLE.contains(&key.as_str()) || group_key(&key).is_some();
            let range = || -> Result<(f64, f64), SpaceError> {
                if p.values.is_some() {
                    return Err(bad(format!("kind = \"{}\" takes min and max, not values", p.kind)));
                }
                match (p.min, p.max) {
                    (Some(a), Some(b)) if a.is_finite() && b.is_finite() && a < b => Ok((a, b)),
                    (Some(a), Some(b)) => Err(bad(format!("min = {a}, max = {b}: expected finite bounds, min < max"))),
                    _ => Err(bad(format!("kind = \"{}\" needs min and max", p.kind))),
                }
            };
            let list = || -> Result<&Vec<toml::Value>, SpaceError> {
                if p.min.is_some() || p.max.is_some() {
                    return Err(bad(format!("kind = \"{}\" takes values, not min and max", p.kind)));
                }
                match &p.values {
                    Some(v) if v.len() >= 2 => Ok(v),
                    _ => Err(bad(format!("kind = \"{}\" needs values = [...] with two or more entries", p.kind))),
                }
            };
            let kind = match (p.kind.as_str(), numeric) {
                ("continuous", true) if whole => {
                    return Err(bad("a whole-number key: expected kind = \"integer\" or \"ordinal\"".into()));
                }
                ("continuous", true) => {
                    let (min, max) = range()?;
                    Kind::Continuous { min, max }
                }
                ("integer", true) => {
                    let (min, max) = range()?;
                    if min.fract() != 0.0 || max.fract() != 0.0 {
                        return Err(bad(format!("min = {min}, max = {max}: expected whole numbers")));
                    }
                    Kind::Integer { min: min as i64, max: max as i64 }
                }
                ("ordinal", true) => {
                    let mut values = Vec::new();
                    for v in list()? {
                        let x = v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
                        match x {
                            Some(x) if x.is_finite() && (!whole || x.fract() == 0.0) => values.push(x),
                            _ => {
                                return Err(bad(format!(
                                    "values: `{v}` is not a {}",
                                    if whole { "whole number" } else { "finite number" }
                                )));
                            }
                        }
                    }
                    if values.windows(2).any(|w| w[0] >= w[1]) {
                        return Err(bad(
                            "values: expected them ascending, each once (an ordinal's order is its meaning)".into(),
                        ));
                    }
                    Kind::Ordinal { values }
                }
                ("categorical", false) => {
                    let mut values = Vec::new();
                    for v in list()? {
                        let Some(name) = v.as_str() else {
                            return Err(bad(format!("values: `{v}` is not a name (a string)")));
                        };
                        let check = format!("[gait]\ninterp = \"{name}\"\n");
                        if ScenarioToml::parse(&check, file).is_err() {
                            return Err(bad(format!(
                                "values: `{name}` is not an interpolation (none, cubic, cubic-clamped, bspline)"
                            )));
                        }
                        if values.contains(&name.to_string()) {
                            return Err(bad(format!("values: `{name}` twice")));
                        }
                        values.push(name.to_string());
                    }
                    Kind::Categorical { values }
                }
                ("categorical", true) => {
                    return Err(bad("a numeric key: expected kind = \"ordinal\" for a list of numbers".into()));
                }
                (_, false) => return Err(bad(format!("kind = \"{}\": interp is kind = \"categorical\"", p.kind))),
                (other, true) => {
                    return Err(bad(format!(
                        "kind = \"{other}\": expected continuous, integer, ordinal or categorical"
                    )));
                }
            };
            params.push(Param { key, kind });
        }
        Ok(Space { params })
    }

    /// Every corner a parameter can reach, one parameter at a time (its
    /// bounds, every ordinal and category): the points [`crate::tune`] checks
    /// against the scenario before any work, so an out-of-range bound is bad
    /// input naming its key.
    pub fn extremes(&self) -> Vec<(String, Value)> {
        let mut out = Vec::new();
        for p in &self.params {
            let vals: Vec<Value> = match &p.kind {
                Kind::Continuous { min, max } => vec![Value::Number(*min), Value::Number(*max)],
                Kind::Integer { min, max } => vec![Value::Number(*min as f64), Value::Number(*max as f64)],
                Kind::Ordinal { values } => values.iter().map(|v| Value::Number(*v)).collect(),
                Kind::Categorical { values } => values.iter().map(|v| Value::Name(v.clone())).collect(),
            };
            out.extend(vals.into_iter().map(|v| (p.key.clone(), v)));
        }
        out
    }
}

/// `base` with the values of one point set (`point[i]` for `params[i]`).
pub fn apply(base: &ScenarioToml, params: &[Param], point: &[Value]) -> ScenarioToml {
    let mut axes = Vec::new();
    let mut t = base.clone();
    for (p, v) in params.iter().zip(point) {
        match v {
            Value::Number(x) if group_key(&p.key).is_some() => {
                let (g, k) = group_key(&p.key).expect("checked");
                let table = match g {
                    "hips" => &mut t.servo.hips,
                    "knees" => &mut t.servo.knees,
                    _ => &mut t.servo.ankles,
                };
                let table = table.get_or_insert_with(Default::default);
                let v = Some(*x as i64);
                match k {
                    "compliance_slope" => table.compliance_slope = v,
                    "compliance_margin" => table.compliance_margin = v,
                    "punch" => table.punch = v,
                    "p_gain" => table.p_gain = v,
                    _ => table.torque_limit = v,
                }
            }
            Value::Number(x) if STABILISER_KEYS.contains(&p.key.as_str()) => {
                let c = &mut t.controller;
                c.kind = Some("stabiliser".into());
                let v = Some(*x);
                match p.key.as_str() {
                    "tilt_ankle" => c.tilt_ankle = v,
                    "tilt_hip" => c.tilt_hip = v,
                    "rate_ankle_s" => c.rate_ankle_s = v,
                    "rate_hip_s" => c.rate_hip_s = v,
                    "cop_damping_nm_s_per_rad" => c.cop_damping_nm_s_per_rad = v,
                    _ => c.sag_gain_per_s = v,
                }
            }
            Value::Number(x) => axes.push(Axis { key: p.key.clone(), values: vec![*x] }),
            Value::Name(name) => {
                let g = ScenarioToml::parse(&format!("[gait]\ninterp = \"{name}\"\n"), "space")
                    .expect("the space's names were checked when it was parsed");
                t.gait.overlay(&g.gait);
            }
        }
    }
    Grid { axes }.apply(&t, 0)
}
