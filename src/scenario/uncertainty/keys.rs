//! The uncertain parameters: each key's name, components ([`Shape`]), allowed
//! range and unit ([`KEYS`]), and the rules both tables (`[uncertainty]`,
//! `[perturbation]`) share: unknown keys, servo keys only with the DX-117,
//! a push's size and time together.
//!
//! Units are the key's own (its name says which: `_deg`, `_mm`, `_ms`, ...);
//! [`Key::to_si`] converts to SI. Components of a per-joint or per-link key are
//! left leg first, thesis order; a per-link key starts with the torso.

use super::invalid;
use crate::scenario::ScenarioError;
use biped_model::{JOINT_NAMES, Side};
use biped_sim::ServoModel;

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
        name: "contact_stiffness_scale",
        shape: Shape::Scalar,
        ok: |x| x > 0.0 && x <= 100.0,
        expected: "a factor in (0, 100] on the sole contact's normal and tangential stiffness",
        servo: false,
        to_si: 1.0,
    },
    Key {
        name: "contact_dissipation_s_per_m",
        shape: Shape::Scalar,
        ok: |x| (0.0..=1000.0).contains(&x),
        expected: "a Hunt-Crossley dissipation in [0, 1000] s/m",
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
        name: "gear_friction_nm",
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
        name: "gyro_bias_deg_s",
        shape: Shape::Scalar,
        ok: |x| x.abs() <= 300.0,
        expected: "a gyro bias of at most 300 deg/s",
        servo: true,
        to_si: DEG,
    },
    Key {
        name: "accel_bias_m_s2",
        shape: Shape::Scalar,
        ok: |x| x.abs() <= 30.0,
        expected: "an accelerometer bias of at most 30 m/s^2",
        servo: true,
        to_si: 1.0,
    },
    Key {
        name: "foot_bias_n",
        shape: Shape::Scalar,
        ok: |x| x.abs() <= 100.0,
        expected: "a sole force sensor bias of at most 100 N",
        servo: true,
        to_si: 1.0,
    },
    Key {
        name: "sensor_noise_scale",
        shape: Shape::Scalar,
        ok: |x| (0.0..=100.0).contains(&x),
        expected: "a factor in [0, 100] on every sensor's noise",
        servo: true,
        to_si: 1.0,
    },
    Key {
        name: "sensor_seed",
        shape: Shape::Scalar,
        ok: |x| (0.0..=1e15).contains(&x),
        expected: "a seed in [0, 1e15] (its whole part seeds the sensors' noise)",
        servo: true,
        to_si: 1.0,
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
pub(super) const IMPLIED: [(&str, &str); 2] =
    [("floor_tilt_deg", "floor_tilt_direction_deg"), ("push_impulse_n_s", "push_direction_deg")];

pub(super) fn unknown_key(origin: &str, table: &str, name: &str) -> ScenarioError {
    let known: Vec<&str> = KEYS.iter().map(|k| k.name).collect();
    invalid(origin, format!("{table}.{name}"), "given".into(), format!("one of the keys {}", known.join(", ")))
}

pub(super) fn check_pairs(
    origin: &str,
    table: &str,
    has: &dyn Fn(&str) -> bool,
    servo: &ServoModel,
) -> Result<(), ScenarioError> {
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
    if has("compliance_slope")
        && let ServoModel::Dx117 { servos, .. } = servo
        && let Some(s) = servos.iter().find(|s| s.kind.series() != biped_sim::servo::ServoSeries::Dx)
    {
        return Err(invalid(
            origin,
            format!("{table}.compliance_slope"),
            "given".into(),
            format!(
                "compliance_slope only on DX-117s: the {} closes its loop by its P gain and has no compliance slope",
                s.kind.label()
            ),
        ));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_follow_the_shapes() {
        assert_eq!(Shape::Joints.labels("backlash_deg")[3], "backlash_deg.l_knee");
        assert_eq!(Shape::Links.labels("inertia_scale")[0], "inertia_scale.torso");
        assert_eq!(Shape::LinksXyz.labels("com_offset_mm")[5], "com_offset_mm.l_hip_roll.z");
        for k in KEYS {
            assert_eq!(k.shape.labels(k.name).len(), k.shape.len());
        }
    }
}
