//! The file as written: serde structs mirroring a scenario file key by key,
//! in the file's units (mm, ms, s, deg: each key's name says which). Every key
//! is optional and unknown keys are refused (`deny_unknown_fields`); the only
//! checks here are TOML's (syntax, key names, types). Also: reading and
//! parsing a file, and the command-line overlays ([`GaitToml::overlay`],
//! [`PhysicsToml::overlay`]).

use super::ScenarioError;
use biped_gait::Interpolation;
use biped_model::Knee;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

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
    /// A non-sole link on the ground is a fall above this normal force, N.
    pub link_touch_n: Option<f64>,
    /// Simulated torso (upper body) mass over the planned one (1.2 = 20 % heavier).
    pub torso_mass_scale: Option<f64>,
    /// Ground patches with their own friction.
    pub friction_region: Option<Vec<FrictionRegionToml>>,
}

/// The `[contact]` table: the sole-floor contact law (`biped_sim::sole_contact`);
/// every key optional (defaults: the sim crate's, with their sources).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ContactToml {
    /// `"hunt-crossley"` (the stated law, the default) or `"native"` (each engine's own contact).
    pub law: Option<String>,
    /// Normal stiffness per sole corner, N/m.
    pub stiffness_n_per_m: Option<f64>,
    /// Hunt-Crossley dissipation, s/m.
    pub dissipation_s_per_m: Option<f64>,
    /// Tangential (stick-spring) stiffness per sole corner, N/m.
    pub tangential_stiffness_n_per_m: Option<f64>,
    /// Kinetic over static friction coefficient, (0, 1].
    pub kinetic_friction_ratio: Option<f64>,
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
    /// The robot: a built-in one by name (`thesis`, `darwin-op`), or a
    /// `robot.toml` or URDF file relative to the scenario file [default: thesis].
    pub robot: Option<String>,
    /// The gait.
    #[serde(default)]
    pub gait: GaitToml,
    /// Physics settings.
    #[serde(default)]
    pub physics: PhysicsToml,
    /// The joint actuators.
    #[serde(default)]
    pub servo: crate::scenario::servo::ServoToml,
    /// How the soles touch the ground (the stated law's parameters).
    #[serde(default)]
    pub contact: ContactToml,
    /// The robot's sensors.
    #[serde(default)]
    pub sensors: crate::scenario::control::SensorsToml,
    /// Who commands the servos every period.
    #[serde(default)]
    pub controller: crate::scenario::control::ControllerToml,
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
            link_touch_n,
            torso_mass_scale,
            friction_region
        );
    }
}

impl ScenarioToml {
    /// Makes the robot's file paths absolute (they were relative to
    /// `scenario_dir`), for a copy of this scenario written elsewhere.
    pub fn absolute_robot_paths(&mut self, scenario_dir: Option<&Path>) {
        let absolute = |p: PathBuf| {
            let p = scenario_dir.map_or(p.clone(), |d| d.join(&p));
            std::path::absolute(&p).unwrap_or(p)
        };
        if let Some(urdf) = self.urdf.take() {
            self.urdf = Some(absolute(urdf));
        }
        if let Some(r) = self.robot.take() {
            let builtin = biped_model::BUILTIN_ROBOTS.iter().any(|b| b.name == r);
            self.robot = Some(if builtin { r } else { absolute(PathBuf::from(r)).display().to_string() });
        }
    }

    /// Reads and parses a scenario file (no validation yet).
    pub fn read(path: &Path) -> Result<ScenarioToml, ScenarioError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ScenarioError::Read { path: path.display().to_string(), message: e.to_string() })?;
        ScenarioToml::parse(&text, &path.display().to_string())
    }

    /// Parses scenario text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<ScenarioToml, ScenarioError> {
        toml::from_str(text).map_err(|e| {
            let mut message = e.to_string();
            // `[servo]` flattens the per-servo keys, and serde then names no valid
            // keys for a typo there: name them here, as every other table does.
            if message.contains("unknown field") && !message.contains("expected") {
                message = format!(
                    "{}, expected one of {}",
                    message.trim_end(),
                    crate::scenario::servo::SERVO_KEYS.map(|k| format!("`{k}`")).join(", ")
                );
            }
            ScenarioError::Toml { path: origin.to_string(), message }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlay_replaces_only_given_keys() {
        let mut a = GaitToml { step_length_mm: Some(30.0), steps: Some(4), ..Default::default() };
        a.overlay(&GaitToml { steps: Some(2), ..Default::default() });
        assert_eq!(a.step_length_mm, Some(30.0));
        assert_eq!(a.steps, Some(2));
    }
}
