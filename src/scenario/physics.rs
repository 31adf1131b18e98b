//! `[physics]` and `[[disturbance]]` validated into SI ([`PhysicsSpec`]):
//! each value range-checked in the file's units, so a message names the key
//! the user wrote, then converted (mm -> m, ms -> s, deg -> rad).
//! `[servo]` and `[perturbation]` are filled in by [`Scenario::resolve`](crate::scenario::Scenario::resolve).

use super::{ContactToml, DisturbanceToml, PhysicsToml, ScenarioError, check};
use biped_sim::{Disturbance, SoleContact, SoleContactLaw};
use nalgebra::Vector3;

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
    /// Fall threshold, rad (a verdict and the stepping's stop).
    pub fall_tilt_rad: Option<f64>,
    /// A non-sole link on the ground is a fall above this force, N (a verdict
    /// and the stepping's stop).
    pub link_touch_n: Option<f64>,
    /// Torso mass scale of the simulated robot.
    pub torso_mass_scale: f64,
    /// Ground patches (x_min_m, x_max_m, friction).
    pub friction_regions: Vec<(f64, f64, f64)>,
    /// Pushes on the torso.
    pub disturbances: Vec<Disturbance>,
    /// The joint actuators (`[servo]`).
    pub servo: crate::scenario::servo::ServoSpec,
    /// How the soles touch the ground (`[contact]`).
    pub contact: SoleContact,
    /// The robot's sensors (`[sensors]`).
    pub sensors: biped_sim::sensors::SensorSpec,
    /// Who commands the servos (`[controller]`).
    pub controller: biped_sim::control::ControllerSpec,
    /// The physical robot's deviation from the planned one (`[perturbation]`).
    pub perturbation: Option<crate::scenario::uncertainty::Perturbation>,
}

impl PhysicsToml {
    pub(super) fn resolve(&self, origin: &str, disturbances: &[DisturbanceToml]) -> Result<PhysicsSpec, ScenarioError> {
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
                    Disturbance::Impulse { t_s: *t_s, impulse_n_s: Vector3::from(*impulse_n_s) }
                }
                DisturbanceToml::Force { t_s, duration_s, force_n } => {
                    check(origin, &f("t_s"), *t_s, |x| x >= 0.0, "a time >= 0 (s after the walk starts)")?;
                    check(origin, &f("duration_s"), *duration_s, |x| x > 0.0, "a duration > 0 (s)")?;
                    finite3("force_n", force_n)?;
                    Disturbance::Force { t_s: *t_s, duration_s: *duration_s, force_n: Vector3::from(*force_n) }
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
                &|x| biped_sim::Criteria::fall_tilt_valid(x.to_radians()),
                biped_sim::monitors::FALL_TILT_EXPECTED,
            )?
            .map(f64::to_radians),
            link_touch_n: opt(
                "link_touch_n",
                self.link_touch_n,
                &|x| (0.0..=1000.0).contains(&x),
                "a force in [0, 1000] N",
            )?,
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
            contact: SoleContact::default(),
            sensors: Default::default(),
            controller: Default::default(),
            perturbation: None,
        })
    }
}

impl ContactToml {
    /// The law of `[contact]`: each key range-checked in its units.
    pub(super) fn resolve(&self, origin: &str) -> Result<SoleContact, ScenarioError> {
        let d = SoleContactLaw::default();
        let positive = |field: &str, v: Option<f64>, default: f64, expected: &str| {
            check(origin, &format!("contact.{field}"), v.unwrap_or(default), |x| x > 0.0 && x < 1e12, expected)
        };
        let law = SoleContactLaw {
            stiffness_n_per_m: positive(
                "stiffness_n_per_m",
                self.stiffness_n_per_m,
                d.stiffness_n_per_m,
                "a stiffness in (0, 1e12) N/m per sole corner",
            )?,
            dissipation_s_per_m: check(
                origin,
                "contact.dissipation_s_per_m",
                self.dissipation_s_per_m.unwrap_or(d.dissipation_s_per_m),
                |x| (0.0..=1e3).contains(&x),
                "a Hunt-Crossley dissipation in [0, 1000] s/m",
            )?,
            tangential_stiffness_n_per_m: positive(
                "tangential_stiffness_n_per_m",
                self.tangential_stiffness_n_per_m,
                // k / 3 of the stiffness given, unless set itself.
                self.stiffness_n_per_m.map_or(d.tangential_stiffness_n_per_m, |k| k / 3.0),
                "a stiffness in (0, 1e12) N/m per sole corner",
            )?,
            kinetic_friction_ratio: check(
                origin,
                "contact.kinetic_friction_ratio",
                self.kinetic_friction_ratio.unwrap_or(d.kinetic_friction_ratio),
                |x| x > 0.0 && x <= 1.0,
                "a ratio in (0, 1] (kinetic over static friction)",
            )?,
        };
        match self.law.as_deref() {
            None | Some("hunt-crossley") => Ok(SoleContact::Law(law)),
            Some("native") => {
                let set = [
                    ("stiffness_n_per_m", self.stiffness_n_per_m),
                    ("dissipation_s_per_m", self.dissipation_s_per_m),
                    ("tangential_stiffness_n_per_m", self.tangential_stiffness_n_per_m),
                    ("kinetic_friction_ratio", self.kinetic_friction_ratio),
                ];
                if let Some((k, v)) = set.iter().find(|(_, v)| v.is_some()) {
                    return Err(ScenarioError::Invalid {
                        path: origin.into(),
                        field: format!("contact.{k}"),
                        value: format!("{}", v.unwrap_or_default()),
                        expected: "no law parameter with contact.law = \"native\" (the engines' own contact has none a user can measure)".into(),
                    });
                }
                Ok(SoleContact::Native)
            }
            Some(other) => Err(ScenarioError::Invalid {
                path: origin.into(),
                field: "contact.law".into(),
                value: format!("\"{other}\""),
                expected: "\"hunt-crossley\" (the stated law, default) or \"native\" (each engine's own contact)"
                    .into(),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::scenario::{Scenario, ScenarioError, ScenarioToml};

    fn resolve(text: &str) -> Result<Scenario, ScenarioError> {
        Scenario::resolve(ScenarioToml::parse(text, "test.toml")?, "test.toml", None)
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
            ("[contact]\nstiffness_n_per_m = -5\n", "contact.stiffness_n_per_m = -5"),
            ("[contact]\nlaw = \"soft\"\n", "contact.law = \"soft\""),
            ("[contact]\nlaw = \"native\"\nstiffness_n_per_m = 1e5\n", "contact.stiffness_n_per_m"),
            ("[contact]\nkinetic_friction_ratio = 1.5\n", "contact.kinetic_friction_ratio = 1.5"),
            ("[contact]\nstifness = 1\n", "stifness"),
            (
                "[[physics.friction_region]]\nx_min_mm = 5\nx_max_mm = 1\nfriction = 1\n",
                "physics.friction_region[0].x_max_mm = 1",
            ),
        ] {
            let e = resolve(text).unwrap_err().to_string();
            assert!(e.contains(key), "`{text}` gave `{e}`");
        }
    }
}
