//! `[uncertainty]` and `[perturbation]` in scenario files: what is not known
//! about the physical robot, and one draw of it.
//!
//! `[uncertainty]` gives, per parameter, a distribution with bounds, in the
//! units its key names. A key of several components (per link, per servo, per
//! joint) draws each component independently from the same distribution.
//!
//! ```toml
//! [uncertainty]
//! torso_mass_scale = { dist = "normal", mean = 1.0, sd = 0.03, min = 0.9, max = 1.1 }
//! com_offset_mm = { min = -3.0, max = 3.0 }              # dist = "uniform" is the default
//! compliance_slope = { dist = "choice", values = [16, 32] }
//! floor_tilt_deg = { min = 0.0, max = 1.0 }              # direction: uniform 0-360 deg
//! ```
//!
//! A normal distribution is truncated to `[min, max]` (rejection sampling;
//! `min <= mean <= max`). `min == max` is that value exactly, no draw.
//!
//! `[perturbation]` holds one draw: the same keys with values (a number, or an
//! array of one per component), applied to the physics robot and world only;
//! the planner keeps the nominal robot. `biped robustness` writes the worst
//! sample as a scenario with its `[perturbation]` (`worst.toml`), which
//! `biped simulate` replays.
//!
//! Keys ([`KEYS`]; components in [`Shape`] order):
//!
//! | key | components | unit, range |
//! |---|---|---|
//! | `torso_mass_scale` | 1 | factor on the torso's mass and inertia, (0, 10] |
//! | `link_mass_scale` | 12 leg links | factor on mass and inertia, (0, 10] |
//! | `inertia_scale` | torso + 12 links | further factor on the inertia tensor, (0, 10] |
//! | `com_offset_mm` | torso + 12 links, x y z | offset of the centre of mass in the link frame, mm, at most 50 |
//! | `friction` | 1 | ground friction coefficient, [0, 10] |
//! | `compliance_slope` | 12 servos | register (both directions), whole 1..=254 |
//! | `backlash_deg` | 12 servos | full width, deg, [0, 10] |
//! | `armature_kg_m2` | 12 servos | reflected rotor inertia, kg m^2, [0, 1] |
//! | `friction_nm` | 12 servos | Coulomb gear friction, N m, [0, 3.6] |
//! | `latency_ms` | 1 | bus latency, ms, [0, 1000] |
//! | `floor_tilt_deg` | 1 | floor slope, deg, [0, 28] |
//! | `floor_tilt_direction_deg` | 1 | where the floor falls to (yaw from +x), deg; uniform 0-360 when only the tilt is given |
//! | `start_pose_error_deg` | 12 joints | added to the plan's first pose, deg, at most 28 |
//! | `push_impulse_n_s` | 1 | a horizontal push on the torso, N s, [0, 100] (needs `push_t_s`) |
//! | `push_t_s` | 1 | when, s after the walk starts, >= 0 |
//! | `push_direction_deg` | 1 | push direction (yaw from +x), deg; uniform 0-360 when only the impulse is given |

use crate::scenario::ScenarioError;
use biped_model::perturb::RobotPerturbation;
use biped_model::{JOINT_NAMES, Robot, Side};
use biped_sim::{Disturbance, ServoModel, SimConfig};
use rand::SeedableRng as _;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// What a key's components are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// One value.
    Scalar,
    /// The twelve leg joints (or their links, or their servos), left leg first, thesis order.
    Joints,
    /// The torso, then the twelve leg links.
    Links,
    /// x, y, z of the torso, then of each of the twelve leg links.
    LinksXyz,
}

impl Shape {
    /// Number of components.
    pub fn len(self) -> usize {
        match self {
            Shape::Scalar => 1,
            Shape::Joints => 12,
            Shape::Links => 13,
            Shape::LinksXyz => 39,
        }
    }

    /// Whether there are no components (never).
    pub fn is_empty(self) -> bool {
        false
    }

    /// The column names of `key`'s components: `key`, `key.l_knee`, `key.torso`, `key.torso.x`.
    pub fn labels(self, key: &str) -> Vec<String> {
        let joints = || Side::BOTH.iter().flat_map(|s| JOINT_NAMES.iter().map(move |j| format!("{}_{j}", s.prefix())));
        match self {
            Shape::Scalar => vec![key.to_string()],
            Shape::Joints => joints().map(|j| format!("{key}.{j}")).collect(),
            Shape::Links => {
                std::iter::once("torso".to_string()).chain(joints()).map(|j| format!("{key}.{j}")).collect()
            }
            Shape::LinksXyz => std::iter::once("torso".to_string())
                .chain(joints())
                .flat_map(|j| ["x", "y", "z"].map(|a| format!("{key}.{j}.{a}")))
                .collect(),
        }
    }
}

/// One uncertain parameter.
#[derive(Debug, Clone, Copy)]
pub struct Key {
    /// Its name in `[uncertainty]` and `[perturbation]`.
    pub name: &'static str,
    /// Its components.
    pub shape: Shape,
    /// The values it may take (in the key's units).
    pub ok: fn(f64) -> bool,
    /// The same in words.
    pub expected: &'static str,
    /// A DX-117 parameter (not with the ideal servo).
    pub servo: bool,
    /// From the key's unit to SI.
    pub to_si: f64,
}

impl PartialEq for Key {
    fn eq(&self, other: &Key) -> bool {
        self.name == other.name
    }
}

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Every key, in the order of the rows' columns.
pub const KEYS: &[Key] = &[
    Key {
        name: "torso_mass_scale",
        shape: Shape::Scalar,
        ok: |x| x > 0.0 && x <= 10.0,
        expected: "a factor in (0, 10]",
        servo: false,
        to_si: 1.0,
    },
    Key {
        name: "link_mass_scale",
        shape: Shape::Joints,
        ok: |x| x > 0.0 && x <= 10.0,
        expected: "a factor in (0, 10]",
        servo: false,
        to_si: 1.0,
    },
    Key {
        name: "inertia_scale",
        shape: Shape::Links,
        ok: |x| x > 0.0 && x <= 10.0,
        expected: "a factor in (0, 10]",
        servo: false,
        to_si: 1.0,
    },
    Key {
        name: "com_offset_mm",
        shape: Shape::LinksXyz,
        ok: |x| x.abs() <= 50.0,
        expected: "an offset of at most 50 mm",
        servo: false,
        to_si: 1e-3,
    },
    Key {
        name: "friction",
        shape: Shape::Scalar,
        ok: |x| (0.0..=10.0).contains(&x),
        expected: "a friction coefficient in [0, 10]",
        servo: false,
        to_si: 1.0,
    },
    Key {
        name: "compliance_slope",
        shape: Shape::Joints,
        ok: |x| x.fract() == 0.0 && (1.0..=254.0).contains(&x),
        expected: "a register value, a whole number 1..=254",
        servo: true,
        to_si: 1.0,
    },
    Key {
        name: "backlash_deg",
        shape: Shape::Joints,
        ok: |x| (0.0..=10.0).contains(&x),
        expected: "a backlash in [0, 10] deg",
        servo: true,
        to_si: DEG,
    },
    Key {
        name: "armature_kg_m2",
        shape: Shape::Joints,
        ok: |x| (0.0..=1.0).contains(&x),
        expected: "an armature in [0, 1] kg m^2",
        servo: true,
        to_si: 1.0,
    },
    Key {
        name: "friction_nm",
        shape: Shape::Joints,
        ok: |x| (0.0..=3.6).contains(&x),
        expected: "a gear friction in [0, 3.6] N m",
        servo: true,
        to_si: 1.0,
    },
    Key {
        name: "latency_ms",
        shape: Shape::Scalar,
        ok: |x| (0.0..=1000.0).contains(&x),
        expected: "a latency in [0, 1000] ms",
        servo: true,
        to_si: 1e-3,
    },
    Key {
        name: "floor_tilt_deg",
        shape: Shape::Scalar,
        ok: |x| (0.0..=28.0).contains(&x),
        expected: "a tilt in [0, 28] deg",
        servo: false,
        to_si: DEG,
    },
    Key {
        name: "floor_tilt_direction_deg",
        shape: Shape::Scalar,
        ok: |x| x.abs() <= 3600.0,
        expected: "a direction in deg (yaw from +x), at most 3600 in size",
        servo: false,
        to_si: DEG,
    },
    Key {
        name: "start_pose_error_deg",
        shape: Shape::Joints,
        ok: |x| x.abs() <= 28.0,
        expected: "an error of at most 28 deg per joint",
        servo: false,
        to_si: DEG,
    },
    Key {
        name: "push_impulse_n_s",
        shape: Shape::Scalar,
        ok: |x| (0.0..=100.0).contains(&x),
        expected: "an impulse in [0, 100] N s",
        servo: false,
        to_si: 1.0,
    },
    Key {
        name: "push_t_s",
        shape: Shape::Scalar,
        ok: |x| (0.0..=600.0).contains(&x),
        expected: "a time in [0, 600] s after the walk starts",
        servo: false,
        to_si: 1.0,
    },
    Key {
        name: "push_direction_deg",
        shape: Shape::Scalar,
        ok: |x| x.abs() <= 3600.0,
        expected: "a direction in deg (yaw from +x), at most 3600 in size",
        servo: false,
        to_si: DEG,
    },
];

/// The key called `name`.
pub fn key(name: &str) -> Option<&'static Key> {
    KEYS.iter().find(|k| k.name == name)
}

/// Directions drawn uniformly when only their magnitude's key is given.
const IMPLIED: [(&str, &str); 2] =
    [("floor_tilt_deg", "floor_tilt_direction_deg"), ("push_impulse_n_s", "push_direction_deg")];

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

/// Box-Muller: one standard normal draw.
fn standard_normal(rng: &mut impl rand::Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The `[uncertainty]` table validated: each given key with its distribution, in [`KEYS`] order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Uncertainty {
    /// (key, distribution), [`KEYS`] order; implied directions included.
    pub params: Vec<(&'static Key, Dist)>,
}

fn invalid(origin: &str, field: String, value: String, expected: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid { path: origin.to_string(), field, value, expected: expected.into() }
}

fn resolve_dist(origin: &str, k: &Key, d: &DistToml) -> Result<Dist, ScenarioError> {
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

fn unknown_key(origin: &str, table: &str, name: &str) -> ScenarioError {
    let known: Vec<&str> = KEYS.iter().map(|k| k.name).collect();
    invalid(origin, format!("{table}.{name}"), "given".into(), format!("one of the keys {}", known.join(", ")))
}

fn check_pairs(origin: &str, table: &str, has: &dyn Fn(&str) -> bool, servo: &ServoModel) -> Result<(), ScenarioError> {
    for k in KEYS {
        if k.servo && has(k.name) && matches!(servo, ServoModel::Ideal(_)) {
            return Err(invalid(
                origin,
                format!("{table}.{}", k.name),
                "given".into(),
                "DX-117 keys only with [servo] model = \"dx117\" (the ideal servo has none)",
            ));
        }
    }
    if has("push_impulse_n_s") != has("push_t_s") {
        let (given, missing) =
            if has("push_t_s") { ("push_t_s", "push_impulse_n_s") } else { ("push_impulse_n_s", "push_t_s") };
        return Err(invalid(
            origin,
            format!("{table}.{given}"),
            "given".into(),
            format!("`{missing}` too (a push has a size and a time)"),
        ));
    }
    Ok(())
}

/// Validates an `[uncertainty]` table; `servo` is the scenario's resolved servo model.
pub fn resolve_uncertainty(
    origin: &str,
    table: &BTreeMap<String, DistToml>,
    servo: &ServoModel,
) -> Result<Uncertainty, ScenarioError> {
    for name in table.keys() {
        if key(name).is_none() {
            return Err(unknown_key(origin, "uncertainty", name));
        }
    }
    check_pairs(origin, "uncertainty", &|n| table.contains_key(n), servo)?;
    let mut params = Vec::new();
    for k in KEYS {
        if let Some(d) = table.get(k.name) {
            params.push((k, resolve_dist(origin, k, d)?));
        } else if let Some((magnitude, _)) = IMPLIED.iter().find(|(_, direction)| *direction == k.name)
            && table.contains_key(*magnitude)
        {
            params.push((k, Dist::Uniform { min: 0.0, max: 360.0 }));
        }
    }
    Ok(Uncertainty { params })
}

/// splitmix64's finaliser: a well-mixed 64-bit hash of a 64-bit value.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// FNV-1a of a key name (stable across builds and platforms, unlike std's hasher).
fn fnv(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

impl Uncertainty {
    /// Whether no key is given.
    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }

    /// The parameter columns of a row: every component of every key, in order.
    pub fn columns(&self) -> Vec<String> {
        self.params.iter().flat_map(|(k, _)| k.shape.labels(k.name)).collect()
    }

    /// Sample `i`'s values (key's units), one `Vec` per key. Depends only on
    /// `(seed, i)` and the key's distribution: each key draws from its own
    /// generator, seeded from a hash of (seed, i, key name), so adding or
    /// removing one key leaves the others' draws alone.
    pub fn sample(&self, seed: u64, i: u64) -> Vec<(&'static Key, Vec<f64>)> {
        self.params
            .iter()
            .map(|(k, d)| {
                let mut rng = rand::rngs::StdRng::seed_from_u64(mix(mix(seed) ^ mix(i).rotate_left(17) ^ fnv(k.name)));
                (*k, (0..k.shape.len()).map(|_| d.sample(&mut rng)).collect())
            })
            .collect()
    }
}

/// One draw as a `[perturbation]` table (TOML values in the keys' units).
pub fn perturbation_table(values: &[(&'static Key, Vec<f64>)]) -> BTreeMap<String, toml::Value> {
    values
        .iter()
        .map(|(k, v)| {
            let value = match k.shape {
                Shape::Scalar => toml::Value::Float(v[0]),
                Shape::Joints | Shape::Links => toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x)).collect()),
                Shape::LinksXyz => toml::Value::Array(
                    v.chunks(3)
                        .map(|c| toml::Value::Array(c.iter().map(|x| toml::Value::Float(*x)).collect()))
                        .collect(),
                ),
            };
            (k.name.to_string(), value)
        })
        .collect()
}

/// A validated `[perturbation]`: per key its components in SI.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Perturbation {
    /// (key, values in SI), in [`KEYS`] order.
    pub values: Vec<(&'static Key, Vec<f64>)>,
}

fn numbers(origin: &str, field: &str, v: &toml::Value, n: usize, shape: &str) -> Result<Vec<f64>, ScenarioError> {
    let num = |v: &toml::Value, f: String| -> Result<f64, ScenarioError> {
        match v {
            toml::Value::Float(x) => Ok(*x),
            toml::Value::Integer(i) => Ok(*i as f64),
            other => Err(invalid(origin, f, other.to_string(), "a number")),
        }
    };
    match (n, v) {
        (1, v) => Ok(vec![num(v, field.to_string())?]),
        (n, toml::Value::Array(a)) if a.len() == n => {
            a.iter().enumerate().map(|(i, x)| num(x, format!("{field}[{i}]"))).collect()
        }
        (n, other) => Err(invalid(origin, field.to_string(), other.to_string(), format!("an array of {n} {shape}"))),
    }
}

/// Validates a `[perturbation]` table; `servo` is the scenario's resolved servo model.
pub fn resolve_perturbation(
    origin: &str,
    table: &BTreeMap<String, toml::Value>,
    servo: &ServoModel,
) -> Result<Perturbation, ScenarioError> {
    for name in table.keys() {
        if key(name).is_none() {
            return Err(unknown_key(origin, "perturbation", name));
        }
    }
    check_pairs(origin, "perturbation", &|n| table.contains_key(n), servo)?;
    let mut values = Vec::new();
    for k in KEYS {
        let Some(v) = table.get(k.name) else { continue };
        let field = format!("perturbation.{}", k.name);
        let flat = match k.shape {
            Shape::Scalar => numbers(origin, &field, v, 1, "")?,
            Shape::Joints => numbers(origin, &field, v, 12, "numbers (left leg, then right, thesis order)")?,
            Shape::Links => numbers(origin, &field, v, 13, "numbers (torso, then the leg links)")?,
            Shape::LinksXyz => {
                let rows = match v {
                    toml::Value::Array(a) if a.len() == 13 => a,
                    other => {
                        return Err(invalid(
                            origin,
                            field,
                            other.to_string(),
                            "an array of 13 [x, y, z] (torso, then the leg links)",
                        ));
                    }
                };
                let mut flat = Vec::new();
                for (i, r) in rows.iter().enumerate() {
                    flat.extend(numbers(origin, &format!("{field}[{i}]"), r, 3, "numbers [x, y, z]")?);
                }
                flat
            }
        };
        let labels = k.shape.labels(k.name);
        for (x, label) in flat.iter().zip(&labels) {
            if !(x.is_finite() && (k.ok)(*x)) {
                return Err(invalid(origin, format!("perturbation.{label}"), x.to_string(), k.expected));
            }
        }
        values.push((k, flat.iter().map(|x| x * k.to_si).collect()));
    }
    Ok(Perturbation { values })
}

impl Perturbation {
    fn get(&self, name: &str) -> Option<&[f64]> {
        self.values.iter().find(|(k, _)| k.name == name).map(|(_, v)| v.as_slice())
    }

    /// The physical robot's mass properties.
    pub fn robot(&self) -> RobotPerturbation {
        let mut p = RobotPerturbation::default();
        if let Some(v) = self.get("torso_mass_scale") {
            p.torso.mass_scale = v[0];
        }
        let mut links: Vec<&mut biped_model::perturb::LinkPerturbation> =
            std::iter::once(&mut p.torso).chain(p.legs.iter_mut().flat_map(|l| l.iter_mut())).collect();
        if let Some(v) = self.get("link_mass_scale") {
            for (l, x) in links.iter_mut().skip(1).zip(v) {
                l.mass_scale = *x;
            }
        }
        if let Some(v) = self.get("inertia_scale") {
            for (l, x) in links.iter_mut().zip(v) {
                l.inertia_scale = *x;
            }
        }
        if let Some(v) = self.get("com_offset_mm") {
            for (l, c) in links.iter_mut().zip(v.chunks(3)) {
                l.com_offset_m = nalgebra::Vector3::new(c[0], c[1], c[2]);
            }
        }
        p
    }

    /// The physical robot and the simulation settings: `robot` and `cfg` with this perturbation.
    pub fn apply(&self, robot: &Robot, mut cfg: SimConfig) -> Result<(Robot, SimConfig), biped_model::ModelError> {
        let physical = biped_model::perturb::perturbed(robot, &self.robot())?;
        if let Some(v) = self.get("friction") {
            cfg.friction = v[0];
        }
        if let ServoModel::Dx117 { servos, latency_s, .. } = &mut cfg.servo {
            for (j, s) in servos.iter_mut().enumerate() {
                if let Some(v) = self.get("compliance_slope") {
                    s.control.cw_slope = v[j] as u8;
                    s.control.ccw_slope = v[j] as u8;
                }
                if let Some(v) = self.get("backlash_deg") {
                    s.backlash_rad = v[j];
                }
                if let Some(v) = self.get("armature_kg_m2") {
                    s.armature_kg_m2 = v[j];
                }
                if let Some(v) = self.get("friction_nm") {
                    s.coulomb_friction_nm = v[j];
                }
            }
            if let Some(v) = self.get("latency_ms") {
                *latency_s = v[0];
            }
        }
        if let Some(v) = self.get("floor_tilt_deg") {
            cfg.floor_tilt_rad = v[0];
        }
        if let Some(v) = self.get("floor_tilt_direction_deg") {
            cfg.floor_tilt_direction_rad = v[0];
        }
        if let Some(v) = self.get("start_pose_error_deg") {
            cfg.start_pose_error_rad = std::array::from_fn(|j| v[j]);
        }
        if let (Some(j), Some(t)) = (self.get("push_impulse_n_s"), self.get("push_t_s")) {
            let dir = self.get("push_direction_deg").map_or(0.0, |d| d[0]);
            cfg.protocol.disturbances.push(Disturbance::Impulse {
                t_s: t[0],
                impulse_n_s: nalgebra::Vector3::new(j[0] * dir.cos(), j[0] * dir.sin(), 0.0),
            });
        }
        Ok((physical, cfg))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dist(text: &str) -> BTreeMap<String, DistToml> {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn labels_follow_the_shapes() {
        assert_eq!(Shape::Joints.labels("backlash_deg")[3], "backlash_deg.l_knee");
        assert_eq!(Shape::Links.labels("inertia_scale")[0], "inertia_scale.torso");
        assert_eq!(Shape::LinksXyz.labels("com_offset_mm")[5], "com_offset_mm.l_hip_roll.z");
        for k in KEYS {
            assert_eq!(k.shape.labels(k.name).len(), k.shape.len());
        }
    }

    #[test]
    fn bad_tables_name_the_key() {
        let dx = ServoModel::default();
        for (text, needle) in [
            ("frixion = { min = 0.1, max = 0.2 }", "uncertainty.frixion"),
            ("friction = { min = 0.5, max = 0.2 }", "uncertainty.friction.max = 0.2"),
            ("friction = { min = -0.5, max = 0.2 }", "uncertainty.friction.min = -0.5"),
            ("friction = { min = 0.1 }", "uncertainty.friction.max"),
            (
                "friction = { dist = \"normal\", min = 0.1, max = 0.3, mean = 0.5, sd = 0.1 }",
                "uncertainty.friction.mean = 0.5",
            ),
            (
                "friction = { dist = \"normal\", min = 0.1, max = 0.3, mean = 0.2, sd = -1 }",
                "uncertainty.friction.sd = -1",
            ),
            ("friction = { dist = \"beta\", min = 0.1, max = 0.3 }", "uncertainty.friction.dist"),
            (
                "compliance_slope = { dist = \"choice\", values = [16, 300] }",
                "uncertainty.compliance_slope.values[1] = 300",
            ),
            (
                "compliance_slope = { dist = \"choice\", values = [16.5] }",
                "uncertainty.compliance_slope.values[0] = 16.5",
            ),
            ("push_t_s = { min = 1, max = 2 }", "push_impulse_n_s"),
            ("friction = { min = 0.1, max = 0.2, mena = 1 }", "mena"),
        ] {
            let e = toml::from_str::<BTreeMap<String, DistToml>>(text)
                .map_err(|e| e.to_string())
                .and_then(|t| resolve_uncertainty("u.toml", &t, &dx).map_err(|e| e.to_string()))
                .unwrap_err();
            assert!(e.contains(needle), "`{text}` gave `{e}`");
        }
        let e = resolve_uncertainty("u.toml", &dist("backlash_deg = { min = 0, max = 1 }"), &ServoModel::ideal())
            .unwrap_err()
            .to_string();
        assert!(e.contains("uncertainty.backlash_deg") && e.contains("dx117"), "{e}");
    }

    #[test]
    fn samples_depend_on_seed_and_index_only_and_stay_in_bounds() {
        let u = resolve_uncertainty(
            "u.toml",
            &dist("friction = { min = 0.2, max = 0.9 }\nbacklash_deg = { dist = \"normal\", mean = 0.3, sd = 0.2, min = 0.1, max = 0.5 }\nfloor_tilt_deg = { min = 1, max = 1 }"),
            &ServoModel::default(),
        )
        .unwrap();
        // The implied direction is a parameter too.
        assert_eq!(
            u.params.iter().map(|(k, _)| k.name).collect::<Vec<_>>(),
            ["friction", "backlash_deg", "floor_tilt_deg", "floor_tilt_direction_deg"]
        );
        assert_eq!(u.sample(7, 3), u.sample(7, 3));
        assert_ne!(u.sample(7, 3), u.sample(7, 4));
        assert_ne!(u.sample(7, 3), u.sample(8, 3));
        let mut mean = 0.0;
        for i in 0..2000 {
            let s = u.sample(1, i);
            assert!((0.2..=0.9).contains(&s[0].1[0]));
            assert!(s[1].1.iter().all(|x| (0.1..=0.5).contains(x)));
            assert_eq!(s[2].1[0], 1.0);
            mean += s[0].1[0] / 2000.0;
        }
        // Uniform on [0.2, 0.9]: mean 0.55, sd of the mean 0.2 / sqrt(2000) = 0.0045.
        assert!((mean - 0.55).abs() < 0.02, "mean {mean}");
        // A key's draws do not depend on the other keys.
        let only = resolve_uncertainty("u.toml", &dist("friction = { min = 0.2, max = 0.9 }"), &ServoModel::default())
            .unwrap();
        assert_eq!(only.sample(7, 3)[0], u.sample(7, 3)[0]);
    }

    #[test]
    fn a_perturbation_round_trips_through_its_table() {
        let u = resolve_uncertainty(
            "u.toml",
            &dist("com_offset_mm = { min = -3, max = 3 }\nstart_pose_error_deg = { min = -1, max = 1 }\ntorso_mass_scale = { min = 0.9, max = 1.1 }"),
            &ServoModel::default(),
        )
        .unwrap();
        let s = u.sample(42, 0);
        let text = toml::to_string(&perturbation_table(&s)).unwrap();
        let back: BTreeMap<String, toml::Value> = toml::from_str(&text).unwrap();
        let p = resolve_perturbation("w.toml", &back, &ServoModel::default()).unwrap();
        for ((k, a), (k2, b)) in s.iter().zip(&p.values) {
            assert_eq!(k.name, k2.name);
            let si: Vec<f64> = a.iter().map(|x| x * k.to_si).collect();
            assert_eq!(&si, b, "{}", k.name);
        }
        let e =
            resolve_perturbation("w.toml", &toml::from_str("friction = [0.1, 0.2]").unwrap(), &ServoModel::default())
                .unwrap_err()
                .to_string();
        assert!(e.contains("perturbation.friction"), "{e}");
        let e =
            resolve_perturbation("w.toml", &toml::from_str("backlash_deg = [1, 2]").unwrap(), &ServoModel::default())
                .unwrap_err()
                .to_string();
        assert!(e.contains("an array of 12"), "{e}");
    }
}
