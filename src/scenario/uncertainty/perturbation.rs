//! The `[perturbation]` table: one draw written as TOML
//! ([`perturbation_table`], the keys' units), read back and validated
//! ([`resolve_perturbation`], SI), and applied to the physics robot and the
//! simulation settings ([`Perturbation::apply`]); the planner keeps the
//! nominal robot.

use super::invalid;
use super::keys::{KEYS, Key, Shape, check_pairs, key, unknown_key};
use crate::scenario::ScenarioError;
use biped_model::Robot;
use biped_model::perturb::RobotPerturbation;
use biped_sim::{Disturbance, ServoModel, SimConfig};
use std::collections::BTreeMap;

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
            cfg.physical.friction = v[0];
        }
        if let biped_sim::SoleContact::Law(law) = &mut cfg.physical.contact {
            if let Some(v) = self.get("contact_stiffness_scale") {
                law.stiffness_n_per_m *= v[0];
                law.tangential_stiffness_n_per_m *= v[0];
            }
            if let Some(v) = self.get("contact_dissipation_s_per_m") {
                law.dissipation_s_per_m = v[0];
            }
        }
        if let ServoModel::Dx117 { servos, latency_s, .. } = &mut cfg.physical.servo {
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
                if let Some(v) = self.get("gear_friction_nm") {
                    s.coulomb_friction_nm = v[j];
                }
            }
            if let Some(v) = self.get("latency_ms") {
                *latency_s = v[0];
            }
        }
        // The sensors (read by a controller; DX-117 only): biases, noise, and
        // the noise's seed (`sensor_seed`: its whole part), so that every
        // sample of a robustness run can read its own noise.
        if let Some(v) = self.get("gyro_bias_deg_s") {
            cfg.physical.sensors.gyro.bias = v[0];
        }
        if let Some(v) = self.get("accel_bias_m_s2") {
            cfg.physical.sensors.accel.bias = v[0];
        }
        if let Some(v) = self.get("foot_bias_n") {
            cfg.physical.sensors.foot_force.bias = v[0];
        }
        if let Some(v) = self.get("sensor_noise_scale") {
            for c in [
                &mut cfg.physical.sensors.foot_force,
                &mut cfg.physical.sensors.gyro,
                &mut cfg.physical.sensors.accel,
                &mut cfg.physical.sensors.servo,
            ] {
                c.noise_sd *= v[0];
            }
        }
        if let Some(v) = self.get("sensor_seed") {
            cfg.physical.sensors.seed = v[0].floor() as u64;
        }
        if let Some(v) = self.get("floor_tilt_deg") {
            cfg.physical.floor_tilt_rad = v[0];
        }
        if let Some(v) = self.get("floor_tilt_direction_deg") {
            cfg.physical.floor_tilt_direction_rad = v[0];
        }
        if let Some(v) = self.get("start_pose_error_deg") {
            cfg.physical.start_pose_error_rad = std::array::from_fn(|j| v[j]);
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
    use crate::scenario::uncertainty::{DistToml, resolve_uncertainty};

    fn dist(text: &str) -> BTreeMap<String, DistToml> {
        toml::from_str(text).unwrap()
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

    #[test]
    fn contact_keys_scale_the_stated_law() {
        let table = toml::from_str("contact_stiffness_scale = 0.5\ncontact_dissipation_s_per_m = 7.0").unwrap();
        let p = resolve_perturbation("w.toml", &table, &ServoModel::default()).unwrap();
        let (_, cfg) = p.apply(&biped_model::Robot::thesis(), biped_sim::SimConfig::default()).unwrap();
        let d = biped_sim::SoleContactLaw::default();
        let law = cfg.physical.contact.law().copied().expect("the stated law");
        assert_eq!(law.stiffness_n_per_m, 0.5 * d.stiffness_n_per_m);
        assert_eq!(law.tangential_stiffness_n_per_m, 0.5 * d.tangential_stiffness_n_per_m);
        assert_eq!(law.dissipation_s_per_m, 7.0);
        assert_eq!(law.kinetic_friction_ratio, d.kinetic_friction_ratio);
    }
}
