//! A validated scenario ([`Scenario`], SI) and how a file becomes one: load,
//! apply the command-line overrides, check `[gait]` into the planner's
//! [`PlanConfig`] (ranges in the file's units, then mm -> m, ms -> s), and
//! resolve `[physics]`, `[servo]`, `[perturbation]` and `[uncertainty]`.

use super::{ExpectToml, GaitToml, PhysicsSpec, PhysicsToml, ScenarioError, ScenarioToml, check};
use biped_gait::{GaitParams, Interpolation, PlanConfig};
use biped_model::{IkConfig, Knee};
use std::path::Path;

/// A validated scenario, SI units.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// Where it came from (`built-in` for the defaults).
    pub source: String,
    /// The robot, if not the thesis's: a built-in name, or a robot.toml or URDF
    /// path (resolved against the scenario's folder).
    pub robot: Option<String>,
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
        // Below the leg length: the thesis robot's 266.5 mm here; another
        // robot's own, when its plan is made (`support_points_from`).
        let thesis_robot = file.robot.as_deref().is_none_or(|r| r == "thesis") && file.urdf.is_none();
        let low = if thesis_robot {
            check(
                origin,
                "gait.lowering_mm",
                g.lowering_mm.unwrap_or(d.lowering_m * 1e3),
                |x| (0.0..266.5).contains(&x),
                "a finite value in [0, 266.5) mm (below the leg length)",
            )?
        } else {
            mm("lowering_mm", g.lowering_mm, d.lowering_m)?
        };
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
        let in_dir = |u: &Path| base_dir.map(|b| b.join(u)).unwrap_or_else(|| u.to_path_buf()).display().to_string();
        let robot = match (&file.urdf, &file.robot) {
            (Some(_), Some(_)) => {
                return Err(ScenarioError::Invalid {
                    path: origin.to_string(),
                    field: "robot".into(),
                    value: file.robot.clone().unwrap_or_default(),
                    expected: "either `robot` or `urdf`, not both".into(),
                });
            }
            (Some(u), None) => Some(in_dir(u)),
            (None, Some(r)) if biped_model::BUILTIN_ROBOTS.iter().any(|b| b.name == r.as_str()) => Some(r.clone()),
            (None, Some(r)) => Some(in_dir(Path::new(r))),
            (None, None) => None,
        };
        // The robot's own servos, for the groups `[servo]` names no type for.
        let description = match &robot {
            Some(r) => biped_model::RobotDescription::for_name_or_path(r).map_err(|e| ScenarioError::Invalid {
                path: origin.to_string(),
                field: "robot".into(),
                value: r.clone(),
                expected: format!("a robot whose description reads: {e}"),
            })?,
            None => None,
        };
        let robot_servos = description.as_ref().and_then(|(d, f)| d.servos.as_ref().map(|s| (s, f.as_str())));
        let mut physics = file.physics.resolve(origin, &file.disturbance)?;
        physics.servo = file.servo.resolve(origin, robot_servos)?;
        physics.contact = file.contact.resolve(origin)?;
        physics.sensors = file.sensors.resolve(origin)?;
        physics.controller = file.controller.resolve(origin)?;
        if !matches!(physics.controller, biped_sim::control::ControllerSpec::OpenLoop)
            && !matches!(physics.servo.model, biped_sim::ServoModel::Dx117 { .. })
        {
            return Err(ScenarioError::Invalid {
                path: origin.to_string(),
                field: "controller.kind".into(),
                value: format!("\"{}\"", physics.controller.name()),
                expected: "a controller with the DX-117 servo ([servo] model = \"dx117\"): it sends goal positions and moving speeds, which the ideal servo does not take".into(),
            });
        }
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
        if physics.contact == biped_sim::SoleContact::Native {
            let tables = [
                ("uncertainty", file.uncertainty.as_ref().map(|t| t.keys().collect::<Vec<_>>())),
                ("perturbation", file.perturbation.as_ref().map(|t| t.keys().collect::<Vec<_>>())),
            ];
            for (table, keys) in tables {
                if let Some(k) = keys.into_iter().flatten().find(|k| k.starts_with("contact_")) {
                    return Err(ScenarioError::Invalid {
                        path: origin.to_string(),
                        field: format!("{table}.{k}"),
                        value: String::new(),
                        expected:
                            "contact keys only with the stated law: [contact] law = \"native\" has no parameter to vary"
                                .into(),
                    });
                }
            }
        }
        Ok(Scenario {
            name,
            description: file.description.clone().unwrap_or_default(),
            source: origin.to_string(),
            robot,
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
}
