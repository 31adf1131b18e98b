//! The grid of a sweep: its axes (`--grid KEY=START:STOP:STEP` or
//! `KEY=V1,V2,...`), the variants as their cartesian product, each variant as a
//! scenario, and sweep files (`scenarios/sweeps/*.toml`).

use super::SweepError;
use crate::scenario::{GaitToml, PhysicsToml, ScenarioToml};
use crate::store::StoreError;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The keys a grid may vary: the scenario's parameters named as the plan's and
/// simulate's flags with underscores, with the table they live in.
pub const KEYS: &[(&str, &str)] = &[
    ("step_height_mm", "gait"),
    ("step_length_mm", "gait"),
    ("lateral_shift_mm", "gait"),
    ("lowering_mm", "gait"),
    ("step_duration_s", "gait"),
    ("steps", "gait"),
    ("friction", "physics"),
    ("torso_mass_scale", "physics"),
    ("kp_nm_per_rad", "physics"),
    ("kd_nm_s_per_rad", "physics"),
    ("sim_dt_ms", "physics"),
    ("compliance_slope", "servo"),
    ("compliance_margin", "servo"),
    ("punch", "servo"),
    ("torque_limit", "servo"),
    ("p_gain", "servo"),
    ("supply_v", "servo"),
    ("backlash_deg", "servo"),
    ("armature_kg_m2", "servo"),
    ("gear_friction_nm", "servo"),
    ("moving_speed", "servo"),
    ("command_period_ms", "servo"),
    ("latency_ms", "servo"),
];

/// Servo keys whose values are register contents: whole numbers.
const WHOLE_SERVO_KEYS: [&str; 6] =
    ["compliance_slope", "compliance_margin", "punch", "torque_limit", "p_gain", "moving_speed"];

/// Most variants one sweep may have (a typo like `:0.0001` should not start a month of work).
pub const MAX_VARIANTS: usize = 1_000_000;

/// One axis of the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The key, e.g. `step_length_mm`.
    pub key: String,
    /// Its values, in order.
    pub values: Vec<f64>,
}

fn number(spec: &str, what: &str, text: &str) -> Result<f64, SweepError> {
    let v: f64 = text.trim().parse().map_err(|_| SweepError::Grid {
        spec: spec.to_string(),
        problem: format!("{what} `{text}` is not a number"),
    })?;
    if !v.is_finite() {
        return Err(SweepError::Grid { spec: spec.to_string(), problem: format!("{what} `{text}` is not finite") });
    }
    Ok(v)
}

/// Rounds away the binary noise of `start + i * step` (12 significant digits).
pub(crate) fn tidy(v: f64) -> f64 {
    if v == 0.0 {
        return 0.0;
    }
    let digits = 12 - v.abs().log10().ceil() as i32;
    let scale = 10f64.powi(digits.clamp(-300, 300));
    (v * scale).round() / scale
}

/// Parses `KEY=START:STOP:STEP` (STOP included when the steps land on it) or `KEY=V1,V2,...`.
pub fn parse_axis(spec: &str) -> Result<Axis, SweepError> {
    let err = |problem: String| SweepError::Grid { spec: spec.to_string(), problem };
    let (key, rest) =
        spec.split_once('=').ok_or_else(|| err("expected KEY=START:STOP:STEP or KEY=V1,V2,...".into()))?;
    let key = key.trim();
    if !KEYS.iter().any(|(k, _)| *k == key) {
        let known: Vec<&str> = KEYS.iter().map(|(k, _)| *k).collect();
        return Err(err(format!("unknown key `{key}`; expected one of {}", known.join(", "))));
    }
    let values = if rest.contains(':') {
        let parts: Vec<&str> = rest.split(':').collect();
        if parts.len() != 3 {
            return Err(err("a range is START:STOP:STEP".into()));
        }
        let (start, stop, step) =
            (number(spec, "START", parts[0])?, number(spec, "STOP", parts[1])?, number(spec, "STEP", parts[2])?);
        if step <= 0.0 {
            return Err(err(format!("STEP must be > 0, got {step}")));
        }
        if stop < start {
            return Err(err(format!("empty range: STOP {stop} is below START {start}")));
        }
        // Count in f64 first: a huge range must be an error, not an overflow.
        let count = ((stop - start) / step + 1e-9).floor() + 1.0;
        if !count.is_finite() || count > MAX_VARIANTS as f64 {
            return Err(err(format!("{count:e} values: at most {MAX_VARIANTS}")));
        }
        let n = count as usize;
        (0..n).map(|i| tidy(start + i as f64 * step)).collect()
    } else {
        let values: Vec<f64> = rest.split(',').map(|t| number(spec, "value", t)).collect::<Result<_, _>>()?;
        if values.is_empty() {
            return Err(err("no values".into()));
        }
        values
    };
    if WHOLE_SERVO_KEYS.contains(&key) && values.iter().any(|v| v.fract() != 0.0) {
        return Err(err(format!("{key} is a servo register: whole numbers only")));
    }
    if key == "steps" && values.iter().any(|v| v.fract() != 0.0 || *v < 1.0) {
        return Err(err("steps must be whole numbers >= 1".into()));
    }
    Ok(Axis { key: key.to_string(), values })
}

/// The whole grid: the cartesian product of its axes, the first axis varying slowest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// The axes, in the order given.
    pub axes: Vec<Axis>,
}

impl Grid {
    /// Parses every `--grid` argument; a key given twice is an error.
    pub fn parse(specs: &[String]) -> Result<Grid, SweepError> {
        if specs.is_empty() {
            return Err(SweepError::Grid { spec: String::new(), problem: "give at least one --grid".into() });
        }
        let mut axes: Vec<Axis> = Vec::new();
        for s in specs {
            let a = parse_axis(s)?;
            if axes.iter().any(|b| b.key == a.key) {
                return Err(SweepError::Grid { spec: s.clone(), problem: format!("key `{}` given twice", a.key) });
            }
            axes.push(a);
        }
        let g = Grid { axes };
        let n = g.axes.iter().try_fold(1usize, |acc, a| acc.checked_mul(a.values.len()));
        match n {
            Some(n) if n <= MAX_VARIANTS => Ok(g),
            _ => Err(SweepError::Grid { spec: specs.join(" "), problem: format!("more than {MAX_VARIANTS} variants") }),
        }
    }

    /// Number of variants.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Whether the grid is empty (never, for a parsed grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values of variant `i`, one per axis.
    pub fn variant(&self, mut i: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            out[k] = a.values[i % a.values.len()];
            i /= a.values.len();
        }
        out
    }

    /// The base scenario with variant `i`'s values set.
    pub fn apply(&self, base: &ScenarioToml, i: usize) -> ScenarioToml {
        let mut s = base.clone();
        let mut gait = GaitToml::default();
        let mut physics = PhysicsToml::default();
        let mut servo = crate::scenario::servo::ServoToml::default();
        for (axis, v) in self.axes.iter().zip(self.variant(i)) {
            match axis.key.as_str() {
                "step_height_mm" => gait.step_height_mm = Some(v),
                "step_length_mm" => gait.step_length_mm = Some(v),
                "lateral_shift_mm" => gait.lateral_shift_mm = Some(v),
                "lowering_mm" => gait.lowering_mm = Some(v),
                "step_duration_s" => gait.step_duration_s = Some(v),
                "steps" => gait.steps = Some(v as i64),
                "friction" => physics.friction = Some(v),
                "torso_mass_scale" => physics.torso_mass_scale = Some(v),
                "kp_nm_per_rad" => physics.kp_nm_per_rad = Some(v),
                "kd_nm_s_per_rad" => physics.kd_nm_s_per_rad = Some(v),
                "sim_dt_ms" => physics.sim_dt_ms = Some(v),
                "compliance_slope" => servo.all.compliance_slope = Some(v as i64),
                "compliance_margin" => servo.all.compliance_margin = Some(v as i64),
                "punch" => servo.all.punch = Some(v as i64),
                "torque_limit" => servo.all.torque_limit = Some(v as i64),
                "p_gain" => servo.all.p_gain = Some(v as i64),
                "supply_v" => servo.all.supply_v = Some(v),
                "backlash_deg" => servo.all.backlash_deg = Some(v),
                "armature_kg_m2" => servo.all.armature_kg_m2 = Some(v),
                "gear_friction_nm" => servo.all.gear_friction_nm = Some(v),
                "moving_speed" => servo.moving_speed = Some(v as i64),
                "command_period_ms" => servo.command_period_ms = Some(v),
                "latency_ms" => servo.latency_ms = Some(v),
                other => unreachable!("key `{other}` was validated against KEYS"),
            }
        }
        s.gait.overlay(&gait);
        s.physics.overlay(&physics);
        s.servo.overlay(&servo);
        s
    }
}

/// A sweep file: a base scenario, grid axes and maps, so that a sweep that answers a
/// question is kept in the repository (`scenarios/sweeps/`) and rerun with one command.
#[derive(Debug, Default, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// What the sweep asks.
    pub name: Option<String>,
    /// In words.
    pub description: Option<String>,
    /// The base scenario, relative to the sweep file [default: the thesis walk].
    pub base: Option<PathBuf>,
    /// Grid axes, as `--grid` takes them.
    pub grid: Vec<String>,
    /// Maps, as `--map` takes them.
    #[serde(default)]
    pub maps: Vec<String>,
}

impl SweepFile {
    /// Parses a sweep file's text; `origin` (the file's name) starts every message.
    /// The grid axes are checked as `--grid` strings ([`Grid::parse`]).
    pub fn parse(text: &str, origin: &str) -> Result<SweepFile, SweepError> {
        let file: SweepFile =
            toml::from_str(text).map_err(|e| StoreError::Data { path: origin.to_string(), message: e.to_string() })?;
        if file.grid.is_empty() {
            return Err(StoreError::Data {
                path: origin.to_string(),
                message: "`grid` is empty: expected at least one axis like \"step_length_mm=10:100:10\"".into(),
            }
            .into());
        }
        Grid::parse(&file.grid)
            .map_err(|e| StoreError::Data { path: origin.to_string(), message: format!("grid: {e}") })?;
        Ok(file)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sweep_guide_lists_every_grid_key() {
        // docs/sweeps.md once listed the gait and physics keys only (issue 23).
        let guide = include_str!("../../docs/sweeps.md");
        let keys_paragraph =
            guide.split("Keys:").nth(1).and_then(|t| t.split("\n\n").next()).expect("a Keys: paragraph");
        for (key, _) in KEYS {
            assert!(keys_paragraph.contains(&format!("`{key}`")), "docs/sweeps.md's Keys: paragraph lacks `{key}`");
        }
    }

    #[test]
    fn ranges_include_the_stop_and_lose_binary_noise() {
        let a = parse_axis("step_length_mm=10:30:10").unwrap();
        assert_eq!(a.values, vec![10.0, 20.0, 30.0]);
        let b = parse_axis("step_duration_s=0.1:0.3:0.1").unwrap();
        assert_eq!(b.values, vec![0.1, 0.2, 0.3]);
        let c = parse_axis("friction=0.05,0.2,0.8").unwrap();
        assert_eq!(c.values, vec![0.05, 0.2, 0.8]);
    }

    #[test]
    fn bad_grids_say_what_is_wrong() {
        for (spec, needle) in [
            ("step_lenght_mm=1:2:1", "unknown key `step_lenght_mm`"),
            ("step_length_mm=30:10:5", "empty range"),
            ("step_length_mm=10:30:0", "STEP must be > 0"),
            ("step_length_mm=10:abc:5", "`abc` is not a number"),
            ("step_length_mm", "expected KEY="),
            ("friction=0.1,,0.2", "is not a number"),
            ("steps=1.5,2", "whole numbers"),
        ] {
            let e = parse_axis(spec).unwrap_err().to_string();
            assert!(e.contains(needle), "`{spec}` gave `{e}`");
        }
        let e = Grid::parse(&["friction=1".into(), "friction=2".into()]).unwrap_err().to_string();
        assert!(e.contains("twice"));
    }

    #[test]
    fn variants_enumerate_the_product_first_axis_slowest() {
        let g = Grid::parse(&["step_length_mm=10,20".into(), "friction=0.1,0.2,0.3".into()]).unwrap();
        assert_eq!(g.len(), 6);
        assert_eq!(g.variant(0), vec![10.0, 0.1]);
        assert_eq!(g.variant(2), vec![10.0, 0.3]);
        assert_eq!(g.variant(3), vec![20.0, 0.1]);
        let s = g.apply(&ScenarioToml::default(), 4);
        assert_eq!(s.gait.step_length_mm, Some(20.0));
        assert_eq!(s.physics.friction, Some(0.2));
    }
}
