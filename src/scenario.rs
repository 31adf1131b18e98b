//! Scenario files: TOML -> a serde struct mirroring the file -> a validated
//! scenario in SI units (the three layers of ripgrep's lowargs/hiargs).
//!
//! Keys carry their units (`step_length_mm`, `dt_ms`, `step_duration_s`); unknown
//! keys are rejected, so a typo is an error and not a silently ignored setting.
//! Command-line flags override the file key by key ([`GaitToml::overlay`]).
//!
//! ```toml
//! name = "thesis-walk"
//! description = "The thesis's reference walk (spec section 9)"
//!
//! [gait]
//! step_height_mm = 20.0
//! step_length_mm = 30.0
//! lateral_shift_mm = 50.0
//! lowering_mm = 40.0
//! step_duration_s = 2.0
//! steps = 4
//! interp = "cubic"      # none | cubic | bspline
//! dt_ms = 20.0
//! knee = "backward"     # backward | forward
//! # phase_times_s = [...]  # optional: 4 * steps + 1 strictly increasing times
//!
//! [expect]
//! statically_stable = true
//! ```

use biped_gait::{GaitParams, Interpolation, PlanConfig};
use biped_model::{IkConfig, Knee};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// What can be wrong with a scenario.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file cannot be read.
    #[error("cannot read scenario `{path}`: {message}")]
    Read {
        /// The file.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// Not valid TOML, an unknown key, or a value of the wrong type.
    #[error("{path}: {message}")]
    Toml {
        /// The file.
        path: String,
        /// The TOML parser's message (line, column, key).
        message: String,
    },
    /// A value outside its allowed range.
    #[error("{path}: {field} = {value}: expected {expected}")]
    Invalid {
        /// The file, or `command line`.
        path: String,
        /// The key, e.g. `gait.step_length_mm`.
        field: String,
        /// The value as given.
        value: String,
        /// What is allowed.
        expected: String,
    },
}

/// The `[gait]` table; every key optional, defaults are the thesis's set.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GaitToml {
    /// Step height h, mm.
    pub step_height_mm: Option<f64>,
    /// Step length l, mm.
    pub step_length_mm: Option<f64>,
    /// Lateral weight shift s, mm.
    pub lateral_shift_mm: Option<f64>,
    /// Body lowering d, mm.
    pub lowering_mm: Option<f64>,
    /// Step duration t, s.
    pub step_duration_s: Option<f64>,
    /// Number of steps.
    pub steps: Option<i64>,
    /// Interpolation: none, cubic, bspline.
    pub interp: Option<Interpolation>,
    /// Sample spacing of the trajectory check, ms.
    pub dt_ms: Option<f64>,
    /// Knee branch: backward (thesis original) or forward (modified pattern).
    pub knee: Option<KneeToml>,
    /// Custom phase times, s: 4 * steps + 1 strictly increasing values.
    pub phase_times_s: Option<Vec<f64>>,
}

/// The knee branch as written in a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum KneeToml {
    /// Bird-like.
    Backward,
    /// Human-like.
    Forward,
}

impl std::str::FromStr for KneeToml {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "backward" => Ok(KneeToml::Backward),
            "forward" => Ok(KneeToml::Forward),
            other => Err(format!("unknown knee branch `{other}`: expected `backward` or `forward`")),
        }
    }
}

impl From<KneeToml> for Knee {
    fn from(k: KneeToml) -> Knee {
        match k {
            KneeToml::Backward => Knee::Backward,
            KneeToml::Forward => Knee::Forward,
        }
    }
}

impl GaitToml {
    /// Values of `other` replace those of `self` where `other` has them.
    pub fn overlay(&mut self, other: &GaitToml) {
        macro_rules! take {
            ($($f:ident),*) => { $( if other.$f.is_some() { self.$f = other.$f.clone(); } )* };
        }
        take!(
            step_height_mm,
            step_length_mm,
            lateral_shift_mm,
            lowering_mm,
            step_duration_s,
            steps,
            interp,
            dt_ms,
            knee,
            phase_times_s
        );
    }
}

/// The `[expect]` table: the outcome the scenario claims. Every key optional.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ExpectToml {
    /// The plan is statically stable at every sample.
    pub statically_stable: Option<bool>,
    /// Every IK solve converges.
    pub ik_ok: Option<bool>,
    /// Every joint stays inside its range.
    pub limits_ok: Option<bool>,
    /// The smallest static margin over the plan is at least this, mm.
    pub min_margin_mm_at_least: Option<f64>,
    /// The smallest static margin over the plan is at most this, mm.
    pub min_margin_mm_at_most: Option<f64>,
}

/// The whole file.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioToml {
    /// Short name; defaults to the file stem.
    pub name: Option<String>,
    /// What the scenario shows.
    pub description: Option<String>,
    /// URDF of the robot, relative to the scenario file [default: the built-in robot].
    pub urdf: Option<PathBuf>,
    /// The gait.
    #[serde(default)]
    pub gait: GaitToml,
    /// Expected outcome.
    #[serde(default)]
    pub expect: ExpectToml,
}

/// A validated scenario, SI units.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// Where it came from (`built-in` for the defaults).
    pub source: String,
    /// URDF to load, if not the built-in robot.
    pub urdf: Option<PathBuf>,
    /// The plan to compute.
    pub plan: PlanConfig,
    /// Expected outcome.
    pub expect: ExpectToml,
    /// The gait table as resolved (for reports: the user's units).
    pub gait_toml: GaitToml,
}

impl ScenarioToml {
    /// Reads and parses a scenario file (no validation yet).
    pub fn read(path: &Path) -> Result<ScenarioToml, ScenarioError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ScenarioError::Read { path: path.display().to_string(), message: e.to_string() })?;
        ScenarioToml::parse(&text, &path.display().to_string())
    }

    /// Parses scenario text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<ScenarioToml, ScenarioError> {
        toml::from_str(text).map_err(|e| ScenarioError::Toml { path: origin.to_string(), message: e.to_string() })
    }
}

fn check(
    origin: &str,
    field: &str,
    value: f64,
    ok: impl Fn(f64) -> bool,
    expected: &str,
) -> Result<f64, ScenarioError> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(ScenarioError::Invalid {
            path: origin.to_string(),
            field: field.to_string(),
            value: value.to_string(),
            expected: expected.to_string(),
        })
    }
}

impl Scenario {
    /// The thesis walk on built-in defaults, no file.
    pub fn thesis() -> Scenario {
        Scenario::resolve(ScenarioToml::default(), "built-in", None).expect("the defaults are valid")
    }

    /// Loads a scenario file, applies command-line overrides, validates.
    pub fn load(path: &Path, overrides: &GaitToml) -> Result<Scenario, ScenarioError> {
        let mut file = ScenarioToml::read(path)?;
        file.gait.overlay(overrides);
        let origin = path.display().to_string();
        Scenario::resolve(file, &origin, path.parent())
    }

    /// Validates a parsed file. Range checks happen here, once, in the file's units,
    /// so messages name the key the user wrote.
    pub fn resolve(file: ScenarioToml, origin: &str, base_dir: Option<&Path>) -> Result<Scenario, ScenarioError> {
        let g = &file.gait;
        let d = GaitParams::thesis();
        let nonneg = |x: f64| x >= 0.0;
        let mm = |field: &str, v: Option<f64>, default_m: f64| {
            check(origin, &format!("gait.{field}"), v.unwrap_or(default_m * 1e3), nonneg, "a finite value >= 0 (mm)")
        };
        let h = mm("step_height_mm", g.step_height_mm, d.step_height_m)?;
        let l = mm("step_length_mm", g.step_length_mm, d.step_length_m)?;
        let s = mm("lateral_shift_mm", g.lateral_shift_mm, d.lateral_shift_m)?;
        let low = check(
            origin,
            "gait.lowering_mm",
            g.lowering_mm.unwrap_or(d.lowering_m * 1e3),
            |x| (0.0..266.5).contains(&x),
            "a finite value in [0, 266.5) mm (below the leg length)",
        )?;
        let t = check(
            origin,
            "gait.step_duration_s",
            g.step_duration_s.unwrap_or(d.step_duration_s),
            |x| x > 0.0,
            "a finite value > 0 (s)",
        )?;
        let steps = g.steps.unwrap_or(d.steps as i64);
        if !(1..=biped_gait::MAX_STEPS as i64).contains(&steps) {
            return Err(ScenarioError::Invalid {
                path: origin.to_string(),
                field: "gait.steps".into(),
                value: steps.to_string(),
                expected: format!("a whole number from 1 to {}", biped_gait::MAX_STEPS),
            });
        }
        let dt_ms = check(
            origin,
            "gait.dt_ms",
            g.dt_ms.unwrap_or(20.0),
            |x| x > 0.0 && x <= 1000.0 * t,
            "a finite value > 0 and at most one step duration (ms)",
        )?;
        let params = GaitParams {
            step_height_m: h * 1e-3,
            step_length_m: l * 1e-3,
            lateral_shift_m: s * 1e-3,
            lowering_m: low * 1e-3,
            step_duration_s: t,
            steps: steps as u32,
        };
        if let Some(times) = &g.phase_times_s {
            let n = params.support_point_count();
            if times.len() != n {
                return Err(ScenarioError::Invalid {
                    path: origin.to_string(),
                    field: "gait.phase_times_s".into(),
                    value: format!("{} entries", times.len()),
                    expected: format!("{n} entries (4 * steps + 1)"),
                });
            }
            for (i, w) in times.windows(2).enumerate() {
                if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
                    return Err(ScenarioError::Invalid {
                        path: origin.to_string(),
                        field: format!("gait.phase_times_s[{}]", i + 1),
                        value: w[1].to_string(),
                        expected: format!("a finite time greater than the previous entry ({} s)", w[0]),
                    });
                }
            }
        }
        let plan = PlanConfig {
            params,
            phase_times_s: g.phase_times_s.clone(),
            interp: g.interp.unwrap_or(Interpolation::Cubic),
            dt_s: dt_ms * 1e-3,
            knee: g.knee.map(Knee::from).unwrap_or(Knee::Backward),
            ik: IkConfig::default(),
        };
        plan.validate().map_err(|e| ScenarioError::Invalid {
            path: origin.to_string(),
            field: "gait".into(),
            value: String::new(),
            expected: e.to_string(),
        })?;
        let name = file.name.clone().unwrap_or_else(|| {
            Path::new(origin).file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| origin.into())
        });
        let urdf = file.urdf.as_ref().map(|u| base_dir.map(|b| b.join(u)).unwrap_or_else(|| u.clone()));
        Ok(Scenario {
            name,
            description: file.description.clone().unwrap_or_default(),
            source: origin.to_string(),
            urdf,
            plan,
            expect: file.expect.clone(),
            gait_toml: file.gait.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resolve(text: &str) -> Result<Scenario, ScenarioError> {
        Scenario::resolve(ScenarioToml::parse(text, "test.toml")?, "test.toml", None)
    }

    #[test]
    fn defaults_are_the_thesis_set() {
        let s = Scenario::thesis();
        assert_eq!(s.plan.params, GaitParams::thesis());
        assert_eq!(s.plan.interp, Interpolation::Cubic);
        assert!((s.plan.dt_s - 0.02).abs() < 1e-15);
        assert_eq!(s.plan.knee, Knee::Backward);
    }

    #[test]
    fn unknown_key_is_rejected_with_its_name() {
        let e = resolve("[gait]\nstep_lenght_mm = 30\n").unwrap_err().to_string();
        assert!(e.contains("step_lenght_mm") && e.contains("test.toml"), "{e}");
    }

    #[test]
    fn out_of_range_values_name_key_value_and_range() {
        for (text, key) in [
            ("[gait]\nstep_length_mm = -5\n", "gait.step_length_mm = -5"),
            ("[gait]\nsteps = 0\n", "gait.steps = 0"),
            ("[gait]\nstep_duration_s = 0\n", "gait.step_duration_s = 0"),
            ("[gait]\nlowering_mm = 300\n", "gait.lowering_mm = 300"),
            ("[gait]\ndt_ms = nan\n", "gait.dt_ms = NaN"),
            ("[gait]\nsteps = 1\nphase_times_s = [0, 1, 1, 2, 3]\n", "gait.phase_times_s[2] = 1"),
            ("[gait]\nsteps = 1\nphase_times_s = [0, 1]\n", "gait.phase_times_s = 2 entries"),
        ] {
            let e = resolve(text).unwrap_err().to_string();
            assert!(e.contains(key) && e.contains("expected"), "`{text}` gave `{e}`");
        }
    }

    #[test]
    fn wrong_enum_value_lists_the_choices() {
        let e = resolve("[gait]\ninterp = \"linear\"\n").unwrap_err().to_string();
        assert!(e.contains("linear") && e.contains("cubic"), "{e}");
    }

    #[test]
    fn overlay_replaces_only_given_keys() {
        let mut a = GaitToml { step_length_mm: Some(30.0), steps: Some(4), ..Default::default() };
        a.overlay(&GaitToml { steps: Some(2), ..Default::default() });
        assert_eq!(a.step_length_mm, Some(30.0));
        assert_eq!(a.steps, Some(2));
    }
}
