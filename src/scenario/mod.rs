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

pub mod expect;
pub mod servo;
pub mod uncertainty;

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
    pub knee: Option<Knee>,
    /// Custom phase times, s: 4 * steps + 1 strictly increasing values.
    pub phase_times_s: Option<Vec<f64>>,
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
    /// Physics: the robot falls (torso tilt past the threshold, or a non-sole part on the ground).
    pub fell: Option<bool>,
    /// Physics: the simulation blows up.
    pub numerical_failure: Option<bool>,
    /// Physics: the static prediction held (predicted stable, stayed upright, no tipping).
    pub prediction_held: Option<bool>,
    /// Physics: torso forward travel during the walk at least this, mm.
    pub distance_mm_at_least: Option<f64>,
    /// Physics: torso forward travel during the walk at most this, mm.
    pub distance_mm_at_most: Option<f64>,
    /// Physics: |sideways drift| at most this, mm.
    pub lateral_drift_mm_at_most: Option<f64>,
    /// Physics: torso tilt at most this, deg.
    pub max_tilt_deg_at_most: Option<f64>,
    /// Physics: the larger foot slip at least this, mm.
    pub max_slip_mm_at_least: Option<f64>,
    /// Physics: the larger foot slip at most this, mm.
    pub max_slip_mm_at_most: Option<f64>,
}

/// The `[physics]` table; every key optional (defaults: the sim crate's).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PhysicsToml {
    /// Ground friction coefficient (Coulomb), both feet.
    pub friction: Option<f64>,
    /// Friction under the left foot (overrides `friction`).
    pub friction_left_foot: Option<f64>,
    /// Friction under the right foot (overrides `friction`).
    pub friction_right_foot: Option<f64>,
    /// Physics time step, ms (`[gait]`'s `dt_ms` is the plan's sample spacing).
    pub sim_dt_ms: Option<f64>,
    /// Solver iterations (substeps) per step.
    pub solver_iterations: Option<i64>,
    /// Standing still in the first configuration before the walk, s.
    pub settle_s: Option<f64>,
    /// Simulated time after the plan ends (holding the last configuration), s.
    pub hold_s: Option<f64>,
    /// The old name of `sim_dt_ms`: refused with a message naming the new one.
    #[serde(default, skip_serializing)]
    pub dt_ms: Option<toml::Value>,
    /// The old name of `hold_s`: refused with a message naming the new one.
    #[serde(default, skip_serializing)]
    pub after_s: Option<toml::Value>,
    /// PD stiffness, N m/rad.
    pub kp_nm_per_rad: Option<f64>,
    /// PD damping, N m s/rad.
    pub kd_nm_s_per_rad: Option<f64>,
    /// Torso tilt counted as a fall, deg.
    pub fall_tilt_deg: Option<f64>,
    /// Simulated torso (upper body) mass over the planned one (1.2 = 20 % heavier).
    pub torso_mass_scale: Option<f64>,
    /// Ground patches with their own friction.
    pub friction_region: Option<Vec<FrictionRegionToml>>,
}

/// A ground patch `x_min_mm <= x < x_max_mm` (world x, the walking direction) with its own friction.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionRegionToml {
    /// Start of the patch along world x, mm.
    pub x_min_mm: f64,
    /// End of the patch along world x, mm.
    pub x_max_mm: f64,
    /// Friction coefficient on the patch.
    pub friction: f64,
}

/// A `[[disturbance]]` entry: a push on the torso.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "lowercase")]
pub enum DisturbanceToml {
    /// An impulse at the torso's centre of mass at time `t_s` (walk time), world frame.
    Impulse {
        /// When, s after the walk starts.
        t_s: f64,
        /// Impulse, N s, world frame (x forward, y left, z up).
        impulse_n_s: [f64; 3],
    },
    /// A constant force at the torso's centre of mass from `t_s` for `duration_s`, world frame.
    Force {
        /// When it starts, s after the walk starts.
        t_s: f64,
        /// How long, s.
        duration_s: f64,
        /// Force, N, world frame.
        force_n: [f64; 3],
    },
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
    /// Physics settings.
    #[serde(default)]
    pub physics: PhysicsToml,
    /// The joint actuators.
    #[serde(default)]
    pub servo: crate::scenario::servo::ServoToml,
    /// Pushes on the torso.
    #[serde(default)]
    pub disturbance: Vec<DisturbanceToml>,
    /// Expected outcome.
    #[serde(default)]
    pub expect: ExpectToml,
    /// What is not known about the physical robot: a distribution per parameter
    /// (`biped robustness` draws from it; see [`crate::scenario::uncertainty`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<std::collections::BTreeMap<String, crate::scenario::uncertainty::DistToml>>,
    /// One draw of it: the physical robot's values, applied to the physics only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub perturbation: Option<std::collections::BTreeMap<String, toml::Value>>,
}

/// A push on the torso, SI, world frame.
#[derive(Debug, Clone, PartialEq)]
pub enum DisturbanceSpec {
    /// Impulse (N s) at walk time `t_s`.
    Impulse {
        /// When, s.
        t_s: f64,
        /// N s, world.
        impulse_n_s: [f64; 3],
    },
    /// Constant force (N) from `t_s` for `duration_s`.
    Force {
        /// Start, s.
        t_s: f64,
        /// Duration, s.
        duration_s: f64,
        /// N, world.
        force_n: [f64; 3],
    },
}

/// The `[physics]` table validated, SI; `None` = the sim crate's default.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PhysicsSpec {
    /// Ground friction.
    pub friction: Option<f64>,
    /// Per-foot friction overrides (left, right).
    pub foot_friction: [Option<f64>; 2],
    /// Time step, s.
    pub dt_s: Option<f64>,
    /// Solver iterations.
    pub solver_iterations: Option<usize>,
    /// Settle time, s.
    pub settle_s: Option<f64>,
    /// Time the last configuration is held after the walk, s.
    pub hold_s: Option<f64>,
    /// PD stiffness, N m/rad.
    pub kp_nm_per_rad: Option<f64>,
    /// PD damping, N m s/rad.
    pub kd_nm_s_per_rad: Option<f64>,
    /// Fall threshold, rad.
    pub fall_tilt_rad: Option<f64>,
    /// Torso mass scale of the simulated robot.
    pub torso_mass_scale: f64,
    /// Ground patches (x_min_m, x_max_m, friction).
    pub friction_regions: Vec<(f64, f64, f64)>,
    /// Pushes on the torso.
    pub disturbances: Vec<DisturbanceSpec>,
    /// The joint actuators (`[servo]`).
    pub servo: crate::scenario::servo::ServoSpec,
    /// The physical robot's deviation from the planned one (`[perturbation]`).
    pub perturbation: Option<crate::scenario::uncertainty::Perturbation>,
}

impl PhysicsToml {
    /// Values of `other` replace those of `self` where `other` has them.
    pub fn overlay(&mut self, other: &PhysicsToml) {
        macro_rules! take {
            ($($f:ident),*) => { $( if other.$f.is_some() { self.$f = other.$f.clone(); } )* };
        }
        take!(
            friction,
            friction_left_foot,
            friction_right_foot,
            sim_dt_ms,
            solver_iterations,
            settle_s,
            hold_s,
            dt_ms,
            after_s,
            kp_nm_per_rad,
            kd_nm_s_per_rad,
            fall_tilt_deg,
            torso_mass_scale,
            friction_region
        );
    }

    fn resolve(&self, origin: &str, disturbances: &[DisturbanceToml]) -> Result<PhysicsSpec, ScenarioError> {
        for (old, value, new, what) in [
            ("dt_ms", &self.dt_ms, "sim_dt_ms", "the physics step in ms; [gait] dt_ms is the plan's sample spacing"),
            ("after_s", &self.after_s, "hold_s", "how long the last configuration is held after the walk, s"),
        ] {
            if let Some(v) = value {
                return Err(ScenarioError::Invalid {
                    path: origin.into(),
                    field: format!("physics.{old}"),
                    value: v.to_string(),
                    expected: format!("the new key `physics.{new}` ({what}): `{old}` was renamed"),
                });
            }
        }
        let opt = |field: &str, v: Option<f64>, ok: &dyn Fn(f64) -> bool, expected: &str| {
            v.map(|x| check(origin, &format!("physics.{field}"), x, ok, expected)).transpose()
        };
        let mu = |x: f64| (0.0..=10.0).contains(&x);
        let mu_text = "a friction coefficient in [0, 10]";
        let solver_iterations = match self.solver_iterations {
            None => None,
            Some(n) if (1..=64).contains(&n) => Some(n as usize),
            Some(n) => {
                return Err(ScenarioError::Invalid {
                    path: origin.into(),
                    field: "physics.solver_iterations".into(),
                    value: n.to_string(),
                    expected: "a whole number from 1 to 64".into(),
                });
            }
        };
        let mut friction_regions = Vec::new();
        for (i, r) in self.friction_region.iter().flatten().enumerate() {
            let f = |k: &str| format!("physics.friction_region[{i}].{k}");
            check(origin, &f("x_min_mm"), r.x_min_mm, |_| true, "a finite position (mm)")?;
            check(origin, &f("x_max_mm"), r.x_max_mm, |x| x > r.x_min_mm, "a finite position above x_min_mm (mm)")?;
            check(origin, &f("friction"), r.friction, mu, mu_text)?;
            friction_regions.push((r.x_min_mm * 1e-3, r.x_max_mm * 1e-3, r.friction));
        }
        let mut out = Vec::new();
        for (i, d) in disturbances.iter().enumerate() {
            let f = |k: &str| format!("disturbance[{i}].{k}");
            let finite3 = |k: &str, v: &[f64; 3]| -> Result<(), ScenarioError> {
                for (j, x) in v.iter().enumerate() {
                    check(origin, &format!("{}[{j}]", f(k)), *x, |_| true, "a finite number")?;
                }
                Ok(())
            };
            out.push(match d {
                DisturbanceToml::Impulse { t_s, impulse_n_s } => {
                    check(origin, &f("t_s"), *t_s, |x| x >= 0.0, "a time >= 0 (s after the walk starts)")?;
                    finite3("impulse_n_s", impulse_n_s)?;
                    DisturbanceSpec::Impulse { t_s: *t_s, impulse_n_s: *impulse_n_s }
                }
                DisturbanceToml::Force { t_s, duration_s, force_n } => {
                    check(origin, &f("t_s"), *t_s, |x| x >= 0.0, "a time >= 0 (s after the walk starts)")?;
                    check(origin, &f("duration_s"), *duration_s, |x| x > 0.0, "a duration > 0 (s)")?;
                    finite3("force_n", force_n)?;
                    DisturbanceSpec::Force { t_s: *t_s, duration_s: *duration_s, force_n: *force_n }
                }
            });
        }
        Ok(PhysicsSpec {
            friction: opt("friction", self.friction, &mu, mu_text)?,
            foot_friction: [
                opt("friction_left_foot", self.friction_left_foot, &mu, mu_text)?,
                opt("friction_right_foot", self.friction_right_foot, &mu, mu_text)?,
            ],
            dt_s: opt("sim_dt_ms", self.sim_dt_ms, &|x| x > 0.0 && x <= 10.0, "a time step in (0, 10] ms")?
                .map(|x| x * 1e-3),
            solver_iterations,
            settle_s: opt("settle_s", self.settle_s, &|x| (0.0..=60.0).contains(&x), "a time in [0, 60] s")?,
            hold_s: opt("hold_s", self.hold_s, &|x| (0.0..=60.0).contains(&x), "a time in [0, 60] s")?,
            kp_nm_per_rad: opt("kp_nm_per_rad", self.kp_nm_per_rad, &|x| x > 0.0, "a stiffness > 0 (N m/rad)")?,
            kd_nm_s_per_rad: opt("kd_nm_s_per_rad", self.kd_nm_s_per_rad, &|x| x >= 0.0, "a damping >= 0 (N m s/rad)")?,
            fall_tilt_rad: opt(
                "fall_tilt_deg",
                self.fall_tilt_deg,
                &|x| x > 0.0 && x <= 90.0,
                "an angle in (0, 90] deg",
            )?
            .map(f64::to_radians),
            torso_mass_scale: opt(
                "torso_mass_scale",
                self.torso_mass_scale,
                &|x| x > 0.0 && x <= 10.0,
                "a factor in (0, 10] (1 = as planned)",
            )?
            .unwrap_or(1.0),
            friction_regions,
            disturbances: out,
            servo: crate::scenario::servo::ServoSpec::default(),
            perturbation: None,
        })
    }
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
    /// Physics settings and disturbances.
    pub physics: PhysicsSpec,
    /// Expected outcome.
    pub expect: ExpectToml,
    /// The gait table as resolved (for reports: the user's units).
    pub gait_toml: GaitToml,
    /// The physics table as given (for reports: the user's units).
    pub physics_toml: PhysicsToml,
    /// The servo table as given.
    pub servo_toml: crate::scenario::servo::ServoToml,
    /// The `[uncertainty]` table validated (empty without one).
    pub uncertainty: crate::scenario::uncertainty::Uncertainty,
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
        Scenario::load_with(path, overrides, &PhysicsToml::default())
    }

    /// As [`Scenario::load`], with physics overrides too.
    pub fn load_with(path: &Path, gait: &GaitToml, physics: &PhysicsToml) -> Result<Scenario, ScenarioError> {
        let mut file = ScenarioToml::read(path)?;
        file.gait.overlay(gait);
        file.physics.overlay(physics);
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
            // The walk's clock starts at 0 (disturbance times and sim_time count from it).
            if times[0] != 0.0 {
                return Err(ScenarioError::Invalid {
                    path: origin.to_string(),
                    field: "gait.phase_times_s[0]".into(),
                    value: times[0].to_string(),
                    expected: "0 (the walk starts at t = 0 s)".into(),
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
            knee: g.knee.unwrap_or(Knee::Backward),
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
        let mut physics = file.physics.resolve(origin, &file.disturbance)?;
        physics.servo = file.servo.resolve(origin)?;
        if matches!(physics.servo.model, biped_sim::ServoModel::Dx117 { .. })
            && (physics.kp_nm_per_rad.is_some() || physics.kd_nm_s_per_rad.is_some())
        {
            return Err(ScenarioError::Invalid {
                path: origin.to_string(),
                field: "physics.kp_nm_per_rad".into(),
                value: format!("{:?} / kd {:?}", physics.kp_nm_per_rad, physics.kd_nm_s_per_rad),
                expected: "PD gains only with the ideal servo: add [servo] model = \"ideal\" (the DX-117's stiffness is its compliance slope)".into(),
            });
        }
        if let Some(t) = &file.perturbation {
            physics.perturbation =
                Some(crate::scenario::uncertainty::resolve_perturbation(origin, t, &physics.servo.model)?);
        }
        let uncertainty = match &file.uncertainty {
            Some(t) => crate::scenario::uncertainty::resolve_uncertainty(origin, t, &physics.servo.model)?,
            None => Default::default(),
        };
        let urdf = file.urdf.as_ref().map(|u| base_dir.map(|b| b.join(u)).unwrap_or_else(|| u.clone()));
        Ok(Scenario {
            name,
            description: file.description.clone().unwrap_or_default(),
            source: origin.to_string(),
            urdf,
            plan,
            physics,
            expect: file.expect.clone(),
            gait_toml: file.gait.clone(),
            physics_toml: file.physics.clone(),
            servo_toml: file.servo.clone(),
            uncertainty,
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
            ("[gait]\nsteps = 1\nphase_times_s = [-5, 1, 2, 3, 4]\n", "gait.phase_times_s[0] = -5"),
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
    fn physics_and_disturbances_are_validated_with_their_keys() {
        let ok = resolve(
            "[physics]\nfriction = 0.1\ntorso_mass_scale = 1.2\n[[physics.friction_region]]\nx_min_mm = 0\nx_max_mm = 50\nfriction = 0.05\n\
             [[disturbance]]\nkind = \"impulse\"\nt_s = 3.0\nimpulse_n_s = [0, 0.5, 0]\n",
        )
        .unwrap();
        assert_eq!(ok.physics.friction, Some(0.1));
        assert_eq!(ok.physics.friction_regions, vec![(0.0, 0.05, 0.05)]);
        assert_eq!(ok.physics.disturbances.len(), 1);
        for (text, key) in [
            ("[physics]\nfriction = -1\n", "physics.friction = -1"),
            ("[physics]\nsim_dt_ms = 0\n", "physics.sim_dt_ms = 0"),
            ("[physics]\ndt_ms = 1\n", "physics.sim_dt_ms"),
            ("[physics]\nafter_s = 1\n", "physics.hold_s"),
            ("[physics]\nsolver_iterations = 0\n", "physics.solver_iterations = 0"),
            ("[physics]\ntorso_mass_scale = 0\n", "physics.torso_mass_scale = 0"),
            ("[physics]\nfrixion = 1\n", "frixion"),
            (
                "[[disturbance]]\nkind = \"force\"\nt_s = 1\nduration_s = -1\nforce_n = [0,0,0]\n",
                "disturbance[0].duration_s = -1",
            ),
            ("[[disturbance]]\nkind = \"kick\"\nt_s = 1\n", "kick"),
            (
                "[[physics.friction_region]]\nx_min_mm = 5\nx_max_mm = 1\nfriction = 1\n",
                "physics.friction_region[0].x_max_mm = 1",
            ),
        ] {
            let e = resolve(text).unwrap_err().to_string();
            assert!(e.contains(key), "`{text}` gave `{e}`");
        }
    }

    #[test]
    fn overlay_replaces_only_given_keys() {
        let mut a = GaitToml { step_length_mm: Some(30.0), steps: Some(4), ..Default::default() };
        a.overlay(&GaitToml { steps: Some(2), ..Default::default() });
        assert_eq!(a.step_length_mm, Some(30.0));
        assert_eq!(a.steps, Some(2));
    }
}
