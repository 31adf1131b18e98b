//! The `[servo]` table of a scenario (and of the sweep keys and `biped simulate`
//! flags that set the same values): the joint actuators as the robot's owner
//! configures them, with units in the key names.
//!
//! ```toml
//! [servo]
//! model = "dx117"            # or "mx28", "mx64", "mx106" (the MX series), "xm430-w350",
//!                            # "xh540-w270" (the X series; sim::servo::ServoKind), or "ideal"
//!                            # (the PD servo; gains in [physics] kp_nm_per_rad / kd_nm_s_per_rad);
//!                            # unset = the robot's own ([servos] in its robot.toml), else "dx117"
//! p_gain = 32                # the MX series' P gain (1..=254), or the X series' Position P Gain
//!                            # (1..=16383, factory 800), instead of the compliance keys
//! pwm_limit = 885            # the X series' PWM Limit (0..=885), its torque limit
//! supply_v = 14.8
//! compliance_slope = 32      # both directions; cw_compliance_slope / ccw_compliance_slope for one
//! compliance_margin = 1      # likewise cw_ / ccw_
//! punch = 32
//! torque_limit = 1023
//! moving_speed = 0           # replaces the stream's speeds (0 = as fast as the motor goes); unset = the stream's
//! backlash_deg = 0.33
//! armature_kg_m2 = 0.012
//! gear_friction_nm = 0.09
//! viscous_friction_nm_s_per_rad = 0.012
//! resolution_deg = 0.2933
//! command_period_ms = 20     # unset = one goal per plan sample
//! latency_ms = 0
//!
//! [servo.ankles]             # per joint group: hips (roll, yaw, pitch), knees, ankles (pitch, roll)
//! compliance_slope = 8
//! [servo.knees]
//! model = "xh540-w270"       # a group's own servo type, over the top level's
//! ```
//!
//! Every per-servo key may appear at the top level (all twelve servos) and in
//! `[servo.hips]`, `[servo.knees]`, `[servo.ankles]` (that group, over the top
//! level). Unknown keys and out-of-range values are errors that name the key;
//! so is a key of another series (a compliance slope on an MX or X servo, a P
//! gain on a DX-117), and a top-level `p_gain` where the groups are of both
//! the MX and the X series (the two registers differ: set it per group).

use biped_sim::servo::{Dx117, ServoKind, ServoModel, ServoSeries as Series};
use serde::{Deserialize, Serialize};

use crate::scenario::ScenarioError;

/// Every key of `[servo]` (its own and the per-servo ones), for the message of a
/// typo there (serde names none for a flattened table).
pub const SERVO_KEYS: [&str; 26] = [
    "model",
    "p_gain",
    "pwm_limit",
    "hips",
    "knees",
    "ankles",
    "moving_speed",
    "command_period_ms",
    "latency_ms",
    "supply_v",
    "stall_torque_nm",
    "no_load_speed_rad_s",
    "reference_v",
    "compliance_slope",
    "cw_compliance_slope",
    "ccw_compliance_slope",
    "compliance_margin",
    "cw_compliance_margin",
    "ccw_compliance_margin",
    "punch",
    "torque_limit",
    "backlash_deg",
    "armature_kg_m2",
    "gear_friction_nm",
    "viscous_friction_nm_s_per_rad",
    "resolution_deg",
];

/// The per-servo keys: at the top level of `[servo]` and in each group table.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ServoParamsToml {
    /// Supply voltage, V.
    pub supply_v: Option<f64>,
    /// Stall torque at `reference_v`, N m [3.7, datasheet].
    pub stall_torque_nm: Option<f64>,
    /// No-load speed at `reference_v`, rad/s [8.90, datasheet].
    pub no_load_speed_rad_s: Option<f64>,
    /// The voltage stall torque and no-load speed are given at, V [18.5].
    pub reference_v: Option<f64>,
    /// Compliance slope register, both directions (1..=254; used in bins of 2, 4, ..., 128).
    pub compliance_slope: Option<i64>,
    /// CW compliance slope register.
    pub cw_compliance_slope: Option<i64>,
    /// CCW compliance slope register.
    pub ccw_compliance_slope: Option<i64>,
    /// Compliance margin, both directions, position units (0..=254).
    pub compliance_margin: Option<i64>,
    /// CW compliance margin.
    pub cw_compliance_margin: Option<i64>,
    /// CCW compliance margin.
    pub ccw_compliance_margin: Option<i64>,
    /// Punch (0..=1023 of full drive).
    pub punch: Option<i64>,
    /// Torque limit (0..=1023 of full drive).
    pub torque_limit: Option<i64>,
    /// Free play between motor and link, full width, deg.
    pub backlash_deg: Option<f64>,
    /// Reflected rotor inertia, kg m^2.
    pub armature_kg_m2: Option<f64>,
    /// Coulomb gear friction, N m (`--gear-friction-nm`, the grid's and
    /// `[uncertainty]`'s key of the same name).
    pub gear_friction_nm: Option<f64>,
    /// The old name of `gear_friction_nm`: refused with a message naming the new one.
    #[serde(default, skip_serializing)]
    pub friction_nm: Option<toml::Value>,
    /// Viscous gear friction, N m s/rad.
    pub viscous_friction_nm_s_per_rad: Option<f64>,
    /// Position resolution, deg (0 = continuous).
    pub resolution_deg: Option<f64>,
    /// The P gain register: the MX series' (1..=254) [32] or the X series'
    /// (1..=16383) [800]; the DX series has compliance keys instead.
    pub p_gain: Option<i64>,
    /// The X series' PWM Limit register (0..=885 of full duty) [885].
    pub pwm_limit: Option<i64>,
    /// A joint group's servo type (in `[servo.hips]` etc.; at the top level
    /// this is [`ServoToml::model`]).
    pub model: Option<String>,
}

/// The `[servo]` table.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ServoToml {
    /// Every joint's servo type (`"dx117"`, `"mx106"`, ..., `"ideal"`); a
    /// group's `model` beats it; unset: the robot's own (its robot.toml's
    /// `[servos]`), else `"dx117"`.
    pub model: Option<String>,
    /// Every servo.
    #[serde(flatten)]
    pub all: ServoParamsToml,
    /// Hip roll, yaw and pitch of both legs.
    pub hips: Option<ServoParamsToml>,
    /// Both knees.
    pub knees: Option<ServoParamsToml>,
    /// Ankle pitch and roll of both legs.
    pub ankles: Option<ServoParamsToml>,
    /// Moving speed register sent with every goal, replacing the stream's
    /// (0..=1023; 0 = as fast as the motor goes).
    pub moving_speed: Option<i64>,
    /// Period of the host's goals, ms [one per plan sample].
    pub command_period_ms: Option<f64>,
    /// Bus latency: a goal acts this long after it is sent, ms.
    pub latency_ms: Option<f64>,
}

impl ServoParamsToml {
    /// Values of `other` replace those of `self` where `other` has them.
    pub fn overlay(&mut self, other: &ServoParamsToml) {
        macro_rules! take {
            ($($f:ident),*) => { $( if other.$f.is_some() { self.$f = other.$f; } )* };
        }
        take!(
            supply_v,
            stall_torque_nm,
            no_load_speed_rad_s,
            reference_v,
            compliance_slope,
            cw_compliance_slope,
            ccw_compliance_slope,
            compliance_margin,
            cw_compliance_margin,
            ccw_compliance_margin,
            punch,
            torque_limit,
            backlash_deg,
            armature_kg_m2,
            gear_friction_nm,
            viscous_friction_nm_s_per_rad,
            resolution_deg,
            p_gain,
            pwm_limit
        );
        if other.friction_nm.is_some() {
            self.friction_nm.clone_from(&other.friction_nm);
        }
        if other.model.is_some() {
            self.model.clone_from(&other.model);
        }
    }

    /// A servo: `base` with these keys applied; `prefix` names the table in errors.
    fn apply(&self, base: Dx117, origin: &str, prefix: &str) -> Result<Dx117, ScenarioError> {
        let bad = |key: &str, value: String, expected: &str| ScenarioError::Invalid {
            path: origin.into(),
            field: format!("{prefix}{key}"),
            value,
            expected: expected.into(),
        };
        let real = |key: &str,
                    v: Option<f64>,
                    ok: &dyn Fn(f64) -> bool,
                    expected: &str|
         -> Result<Option<f64>, ScenarioError> {
            match v {
                Some(x) if !(x.is_finite() && ok(x)) => Err(bad(key, x.to_string(), expected)),
                other => Ok(other),
            }
        };
        let int = |key: &str, v: Option<i64>, lo: i64, hi: i64| -> Result<Option<i64>, ScenarioError> {
            match v {
                Some(x) if !(lo..=hi).contains(&x) => {
                    Err(bad(key, x.to_string(), &format!("a whole number {lo}..={hi}")))
                }
                other => Ok(other),
            }
        };
        if let Some(v) = &self.friction_nm {
            return Err(bad(
                "friction_nm",
                v.to_string(),
                "the new key `gear_friction_nm` (Coulomb gear friction, N m): `friction_nm` was renamed",
            ));
        }
        let mut s = base;
        let compliance = [
            ("compliance_slope", self.compliance_slope),
            ("cw_compliance_slope", self.cw_compliance_slope),
            ("ccw_compliance_slope", self.ccw_compliance_slope),
            ("compliance_margin", self.compliance_margin),
            ("cw_compliance_margin", self.cw_compliance_margin),
            ("ccw_compliance_margin", self.ccw_compliance_margin),
            ("punch", self.punch),
        ];
        let series = s.kind.series();
        let label = s.kind.label();
        match (series, self.p_gain) {
            (Series::Mx, Some(p)) => s.p_gain = Some(int("p_gain", Some(p), 1, 254)?.expect("given") as u16),
            (Series::X, Some(p)) => s.p_gain = Some(int("p_gain", Some(p), 1, 16383)?.expect("given") as u16),
            (Series::Dx, Some(p)) => {
                return Err(bad("p_gain", p.to_string(), "no P gain on a DX-117: its compliance slope and margin"));
            }
            (_, None) => {}
        }
        match (series, self.pwm_limit) {
            (Series::X, Some(l)) => s.pwm_limit = Some(int("pwm_limit", Some(l), 0, 885)?.expect("given") as u16),
            (_, Some(l)) => {
                return Err(bad(
                    "pwm_limit",
                    l.to_string(),
                    &format!("no PWM limit on an {label} (the X series' register): its `torque_limit`"),
                ));
            }
            (_, None) => {}
        }
        if series != Series::Dx
            && let Some((key, v)) = compliance.iter().find(|(_, v)| v.is_some())
        {
            let lead = if series == Series::Mx { "the MX series'" } else { "the X series'" };
            return Err(bad(
                key,
                v.expect("found").to_string(),
                &format!("no {key} on an {label}: {lead} position loop is its P gain, `p_gain`"),
            ));
        }
        if series == Series::X
            && let Some(v) = self.torque_limit
        {
            return Err(bad(
                "torque_limit",
                v.to_string(),
                &format!("no torque_limit on an {label}: the X series' is `pwm_limit` (0..=885)"),
            ));
        }
        if let Some(v) = real("supply_v", self.supply_v, &|x| x > 0.0 && x <= 30.0, "a voltage in (0, 30] V")? {
            s.supply_v = v;
        }
        if let Some(v) =
            real("stall_torque_nm", self.stall_torque_nm, &|x| x > 0.0 && x <= 100.0, "a torque in (0, 100] N m")?
        {
            s.stall_torque_at_reference_nm = v;
        }
        if let Some(v) = real(
            "no_load_speed_rad_s",
            self.no_load_speed_rad_s,
            &|x| x > 0.0 && x <= 100.0,
            "a speed in (0, 100] rad/s",
        )? {
            s.no_load_speed_at_reference_rad_s = v;
        }
        if let Some(v) = real("reference_v", self.reference_v, &|x| x > 0.0 && x <= 30.0, "a voltage in (0, 30] V")? {
            s.reference_v = v;
        }
        let c = &mut s.control;
        if let Some(v) = int("compliance_slope", self.compliance_slope, 1, 254)? {
            (c.cw_slope, c.ccw_slope) = (v as u8, v as u8);
        }
        if let Some(v) = int("cw_compliance_slope", self.cw_compliance_slope, 1, 254)? {
            c.cw_slope = v as u8;
        }
        if let Some(v) = int("ccw_compliance_slope", self.ccw_compliance_slope, 1, 254)? {
            c.ccw_slope = v as u8;
        }
        if let Some(v) = int("compliance_margin", self.compliance_margin, 0, 254)? {
            (c.cw_margin, c.ccw_margin) = (v as u8, v as u8);
        }
        if let Some(v) = int("cw_compliance_margin", self.cw_compliance_margin, 0, 254)? {
            c.cw_margin = v as u8;
        }
        if let Some(v) = int("ccw_compliance_margin", self.ccw_compliance_margin, 0, 254)? {
            c.ccw_margin = v as u8;
        }
        if let Some(v) = int("punch", self.punch, 0, 1023)? {
            c.punch = v as u16;
        }
        if let Some(v) = int("torque_limit", self.torque_limit, 0, 1023)? {
            c.torque_limit = v as u16;
        }
        if let Some(v) =
            real("backlash_deg", self.backlash_deg, &|x| (0.0..=10.0).contains(&x), "an angle in [0, 10] deg")?
        {
            s.backlash_rad = v.to_radians();
        }
        if let Some(v) =
            real("armature_kg_m2", self.armature_kg_m2, &|x| (0.0..=1.0).contains(&x), "an inertia in [0, 1] kg m^2")?
        {
            s.armature_kg_m2 = v;
        }
        if let Some(v) =
            real("gear_friction_nm", self.gear_friction_nm, &|x| (0.0..=10.0).contains(&x), "a torque in [0, 10] N m")?
        {
            s.coulomb_friction_nm = v;
        }
        if let Some(v) = real(
            "viscous_friction_nm_s_per_rad",
            self.viscous_friction_nm_s_per_rad,
            &|x| (0.0..=10.0).contains(&x),
            "a damping in [0, 10] N m s/rad",
        )? {
            s.viscous_friction_nm_s_per_rad = v;
        }
        if let Some(v) = real(
            "resolution_deg",
            self.resolution_deg,
            &|x| (0.0..=5.0).contains(&x),
            "an angle in [0, 5] deg (0 = continuous)",
        )? {
            s.resolution_rad = v.to_radians();
        }
        Ok(s)
    }
}

/// Which group a joint (0..6, thesis order) belongs to.
fn group_of(k: usize) -> usize {
    match k {
        0..=2 => 0,
        3 => 1,
        _ => 2,
    }
}

/// The resolved `[servo]` table: the model and whether it replaces the stream's moving speeds.
/// Default: twelve default DX-117s, the stream's speeds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ServoSpec {
    /// The actuator model (the ideal servo's gains come from `[physics]`).
    pub model: ServoModel,
    /// A moving speed register that replaces the stream's, if set.
    pub moving_speed: Option<u16>,
}

impl ServoToml {
    /// Values of `other` replace those of `self` where `other` has them; a
    /// top-level `model` in `other` (`biped simulate --servo`) is every
    /// joint's, so it also clears the groups' own types.
    pub fn overlay(&mut self, other: &ServoToml) {
        if other.model.is_some() {
            self.model.clone_from(&other.model);
            for g in [&mut self.hips, &mut self.knees, &mut self.ankles].into_iter().flatten() {
                g.model = None;
            }
        }
        self.all.overlay(&other.all);
        for (mine, theirs) in
            [(&mut self.hips, &other.hips), (&mut self.knees, &other.knees), (&mut self.ankles, &other.ankles)]
        {
            if let Some(t) = theirs {
                mine.get_or_insert_with(ServoParamsToml::default).overlay(t);
            }
        }
        macro_rules! take {
            ($($f:ident),*) => { $( if other.$f.is_some() { self.$f = other.$f; } )* };
        }
        take!(moving_speed, command_period_ms, latency_ms);
    }

    /// Validates the table; `origin` names the file in errors. `robot`: the
    /// robot's own servos (its robot.toml's `[servos]`, and that file's name),
    /// taken for a group whose type the table does not name.
    pub fn resolve(
        &self,
        origin: &str,
        robot: Option<(&biped_model::Servos, &str)>,
    ) -> Result<ServoSpec, ScenarioError> {
        let bad = |field: &str, value: String, expected: &str| ScenarioError::Invalid {
            path: origin.into(),
            field: format!("servo.{field}"),
            value,
            expected: expected.into(),
        };
        let known = "\"dx117\", \"mx28\", \"mx64\", \"mx106\", \"xm430-w350\", \"xh540-w270\"";
        let kind_of = |name: &str| ServoKind::ALL.into_iter().find(|k| k.key() == name);
        let groups = [("hips", &self.hips), ("knees", &self.knees), ("ankles", &self.ankles)];
        let model = self.model.as_deref().or(self.all.model.as_deref());
        let group_models = groups.map(|(_, t)| t.as_ref().and_then(|t| t.model.as_deref()));
        if model == Some("ideal") || group_models.contains(&Some("ideal")) {
            if model != Some("ideal")
                || self.all != (ServoParamsToml { model: self.all.model.clone(), ..ServoParamsToml::default() })
                || self.hips.is_some()
                || self.knees.is_some()
                || self.ankles.is_some()
                || self.moving_speed.is_some()
                || self.command_period_ms.is_some()
                || self.latency_ms.is_some()
            {
                return Err(bad(
                    "model",
                    "\"ideal\"".into(),
                    "the ideal servo on every joint and no servo keys with it (its gains are [physics] kp_nm_per_rad, kd_nm_s_per_rad)",
                ));
            }
            return Ok(ServoSpec { model: ServoModel::ideal(), moving_speed: None });
        }
        if let Some(m) = model
            && kind_of(m).is_none()
        {
            return Err(bad("model", format!("\"{m}\""), &format!("{known} or \"ideal\"")));
        }
        if let Some((r, file)) = robot {
            for (key, name) in [("model", &r.model), ("hips", &r.hips), ("knees", &r.knees), ("ankles", &r.ankles)] {
                if let Some(n) = name
                    && kind_of(n).is_none()
                {
                    return Err(ScenarioError::Invalid {
                        path: file.to_string(),
                        field: format!("servos.{key}"),
                        value: format!("\"{n}\""),
                        expected: known.into(),
                    });
                }
            }
        }
        let robot_groups = robot.map(|(r, _)| r.by_group()).unwrap_or_default();
        let mut kinds = [ServoKind::Dx117; 3];
        for (g, (name, _)) in groups.iter().enumerate() {
            kinds[g] = match (group_models[g], model, robot_groups[g]) {
                (Some(m), _, _) => {
                    kind_of(m).ok_or_else(|| bad(&format!("{name}.model"), format!("\"{m}\""), known))?
                }
                (None, Some(m), _) => {
                    kind_of(m).ok_or_else(|| bad("model", format!("\"{m}\""), &format!("{known} or \"ideal\"")))?
                }
                (None, None, Some(m)) => kind_of(m).ok_or_else(|| ScenarioError::Invalid {
                    path: robot.map(|(_, f)| f.to_string()).unwrap_or_default(),
                    field: format!("servos.{name}"),
                    value: format!("\"{m}\""),
                    expected: known.into(),
                })?,
                (None, None, None) => ServoKind::Dx117,
            };
        }
        let series: Vec<Series> = kinds.iter().map(|k| k.series()).collect();
        if let Some(p) = self.all.p_gain
            && series.contains(&Series::Mx)
            && series.contains(&Series::X)
        {
            return Err(bad(
                "p_gain",
                p.to_string(),
                "a P gain per group ([servo.hips] etc.): the groups are of the MX series (P 1..=254, factory 32) and the X series (P 1..=16383, factory 800)",
            ));
        }
        let mut per_group = [Dx117::default(); 3];
        for (g, (name, table)) in groups.iter().enumerate() {
            // A servo type from the robot's robot.toml: say so in an error.
            let from_robot = |e: ScenarioError| match (e, robot) {
                (ScenarioError::Invalid { path, field, value, expected }, Some((_, file)))
                    if group_models[g].is_none() && model.is_none() =>
                {
                    let expected = format!("{expected} (the {name}' servo type is the robot's, from {file} [servos])");
                    ScenarioError::Invalid { path, field, value, expected }
                }
                (e, _) => e,
            };
            let all = self.all.apply(kinds[g].servo(), origin, "servo.").map_err(from_robot)?;
            per_group[g] = match table {
                Some(t) => t.apply(all, origin, &format!("servo.{name}.")).map_err(from_robot)?,
                None => all,
            };
        }
        let servos: [Dx117; 12] = std::array::from_fn(|i| per_group[group_of(i % 6)]);
        let moving_speed = match self.moving_speed {
            None => None,
            Some(v) if (0..=1023).contains(&v) => Some(v as u16),
            Some(v) => return Err(bad("moving_speed", v.to_string(), "a whole number 0..=1023 (0 = no limit)")),
        };
        let command_period_s = match self.command_period_ms {
            None => None,
            Some(p) if p.is_finite() && p > 0.0 && p <= 1000.0 => Some(p * 1e-3),
            Some(p) => return Err(bad("command_period_ms", p.to_string(), "a period in (0, 1000] ms")),
        };
        let latency_s = match self.latency_ms {
            None => 0.0,
            Some(l) if l.is_finite() && (0.0..=1000.0).contains(&l) => l * 1e-3,
            Some(l) => return Err(bad("latency_ms", l.to_string(), "a latency in [0, 1000] ms")),
        };
        let model = ServoModel::Dx117 { servos: Box::new(servos), command_period_s, latency_s };
        model.validate().map_err(|e| bad("?", String::new(), &e.to_string()))?;
        Ok(ServoSpec { model, moving_speed })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<ServoSpec, ScenarioError> {
        let t: ServoToml =
            toml::from_str(text).map_err(|e| ScenarioError::Toml { path: "t".into(), message: e.to_string() })?;
        t.resolve("t.toml", None)
    }

    #[test]
    fn the_old_gear_friction_key_is_refused_naming_the_new_one() {
        let file = crate::scenario::ScenarioToml::parse("[servo]\nfriction_nm = 0.1\n", "t.toml").unwrap();
        let e = crate::scenario::Scenario::resolve(file, "t.toml", None).unwrap_err().to_string();
        assert!(e.contains("servo.friction_nm") && e.contains("gear_friction_nm"), "{e}");
        let file = crate::scenario::ScenarioToml::parse("[servo]\ngear_friction_nm = 0.1\n", "t.toml").unwrap();
        assert!(crate::scenario::Scenario::resolve(file, "t.toml", None).is_ok());
    }

    #[test]
    fn a_typo_in_servo_names_every_valid_key() {
        // Every key of the list is one `[servo]` takes (no "unknown field")...
        for k in SERVO_KEYS {
            let value = match k {
                "model" => "\"dx117\"".to_string(),
                "hips" | "knees" | "ankles" => "{}".to_string(),
                _ => "1".to_string(),
            };
            let text = format!("[servo]\n{k} = {value}\n");
            if let Err(e) = crate::scenario::ScenarioToml::parse(&text, "t.toml") {
                assert!(!e.to_string().contains("unknown field"), "{k}: {e}");
            }
        }
        // ... and every field of the structs is in the list (serialised with all set).
        let all = ServoParamsToml {
            supply_v: Some(1.0),
            stall_torque_nm: Some(1.0),
            no_load_speed_rad_s: Some(1.0),
            reference_v: Some(1.0),
            compliance_slope: Some(1),
            cw_compliance_slope: Some(1),
            ccw_compliance_slope: Some(1),
            compliance_margin: Some(1),
            cw_compliance_margin: Some(1),
            ccw_compliance_margin: Some(1),
            punch: Some(1),
            torque_limit: Some(1),
            backlash_deg: Some(1.0),
            armature_kg_m2: Some(1.0),
            gear_friction_nm: Some(1.0),
            // The refused old name: never written back.
            friction_nm: None,
            viscous_friction_nm_s_per_rad: Some(1.0),
            resolution_deg: Some(1.0),
            p_gain: Some(1),
            pwm_limit: Some(1),
            // The top level's type is ServoToml::model (below); a group's is its own.
            model: None,
        };
        let t = ServoToml {
            model: Some("dx117".into()),
            all: all.clone(),
            hips: Some(all.clone()),
            knees: Some(all.clone()),
            ankles: Some(all),
            moving_speed: Some(1),
            command_period_ms: Some(1.0),
            latency_ms: Some(1.0),
        };
        let v = toml::Value::try_from(&t).unwrap();
        for k in v.as_table().unwrap().keys() {
            assert!(SERVO_KEYS.contains(&k.as_str()), "`{k}` is missing from SERVO_KEYS");
        }
        // A typo is refused naming the file, the key and the valid ones.
        let e = crate::scenario::ScenarioToml::parse("[servo]\ncompliance_slop = 4\n", "t.toml").unwrap_err();
        let m = e.to_string();
        assert!(m.contains("t.toml") && m.contains("compliance_slop") && m.contains("`compliance_slope`"), "{m}");
    }

    #[test]
    fn groups_override_the_top_level() {
        let spec = parse("compliance_slope = 16\nsupply_v = 12.0\n[ankles]\ncompliance_slope = 4\n").unwrap();
        let ServoModel::Dx117 { servos, .. } = spec.model else { panic!("dx117 expected") };
        for i in 0..12 {
            let k = i % 6;
            assert_eq!(servos[i].supply_v, 12.0);
            assert_eq!(servos[i].control.cw_slope, if k >= 4 { 4 } else { 16 }, "joint {i}");
        }
    }

    #[test]
    fn bad_keys_and_values_name_the_key() {
        let err = parse("complience_slope = 16").unwrap_err().to_string();
        assert!(err.contains("complience_slope"), "{err}");
        let err = parse("[knees]\npunch = 2000").unwrap_err().to_string();
        assert!(err.contains("servo.knees.punch") && err.contains("2000"), "{err}");
        let err = parse("model = \"ideal\"\nbacklash_deg = 0.3").unwrap_err().to_string();
        assert!(err.contains("servo.model"), "{err}");
        let err = parse("latency_ms = -1").unwrap_err().to_string();
        assert!(err.contains("servo.latency_ms"), "{err}");
        let err = parse("model = \"xm430\"").unwrap_err().to_string();
        assert!(err.contains("dx117") && err.contains("mx106") && err.contains("xm430-w350"), "{err}");
        // The MX series: a P gain, no compliance keys; the DX series: no P gain.
        let err = parse("model = \"mx106\"\ncompliance_slope = 4").unwrap_err().to_string();
        assert!(err.contains("servo.compliance_slope") && err.contains("p_gain"), "{err}");
        let err = parse("p_gain = 64").unwrap_err().to_string();
        assert!(err.contains("servo.p_gain") && err.contains("DX-117"), "{err}");
        let err = parse("model = \"mx28\"\n[knees]\np_gain = 300").unwrap_err().to_string();
        assert!(err.contains("servo.knees.p_gain") && err.contains("1..=254"), "{err}");
        let ServoModel::Dx117 { servos, .. } = parse("model = \"mx106\"\n[knees]\np_gain = 64").unwrap().model else {
            panic!()
        };
        assert_eq!(
            (servos[0].kind, servos[0].p_gain, servos[3].p_gain),
            (biped_sim::servo::ServoKind::Mx106, Some(32), Some(64))
        );
    }

    #[test]
    fn a_group_has_its_own_type_and_each_series_its_own_registers() {
        use biped_sim::servo::ServoKind;
        let spec =
            parse("model = \"mx106\"\nsupply_v = 14.8\n[knees]\nmodel = \"xh540-w270\"\np_gain = 1600\n").unwrap();
        let ServoModel::Dx117 { servos, .. } = spec.model else { panic!() };
        for i in 0..12 {
            let (kind, p) = if i % 6 == 3 { (ServoKind::Xh540W270, 1600) } else { (ServoKind::Mx106, 32) };
            assert_eq!((servos[i].kind, servos[i].p_gain, servos[i].supply_v), (kind, Some(p), 14.8), "joint {i}");
        }
        assert_eq!(servos[3].pwm_limit, Some(885));
        // A top-level P gain over both series is refused: the registers differ.
        let err = parse("model = \"mx106\"\np_gain = 64\n[knees]\nmodel = \"xh540-w270\"\n").unwrap_err().to_string();
        assert!(err.contains("servo.p_gain") && err.contains("per group"), "{err}");
        // The X series' registers: P up to 16383, PWM limit up to 885, no torque limit, no slopes.
        let err = parse("model = \"xm430-w350\"\npwm_limit = 900").unwrap_err().to_string();
        assert!(err.contains("servo.pwm_limit") && err.contains("0..=885"), "{err}");
        let err = parse("model = \"xm430-w350\"\ntorque_limit = 500").unwrap_err().to_string();
        assert!(err.contains("servo.torque_limit") && err.contains("pwm_limit"), "{err}");
        let err = parse("model = \"xm430-w350\"\n[ankles]\ncompliance_slope = 4").unwrap_err().to_string();
        assert!(err.contains("servo.ankles.compliance_slope") && err.contains("X series"), "{err}");
        let err = parse("model = \"mx28\"\npwm_limit = 500").unwrap_err().to_string();
        assert!(err.contains("servo.pwm_limit") && err.contains("MX-28"), "{err}");
        let err = parse("[hips]\nmodel = \"mx999\"").unwrap_err().to_string();
        assert!(err.contains("servo.hips.model") && err.contains("mx999"), "{err}");
        // "ideal" is every joint or none.
        let err = parse("model = \"mx106\"\n[knees]\nmodel = \"ideal\"").unwrap_err().to_string();
        assert!(err.contains("servo.model") && err.contains("every joint"), "{err}");
    }

    #[test]
    fn the_robots_own_servos_fill_the_groups_the_table_leaves_open() {
        use biped_sim::servo::ServoKind;
        let own =
            biped_model::Servos { model: Some("mx106".into()), knees: Some("xh540-w270".into()), ..Default::default() };
        let with = |text: &str| {
            let t: ServoToml = toml::from_str(text).unwrap();
            t.resolve("t.toml", Some((&own, "robot.toml")))
        };
        let kinds = |spec: ServoSpec| {
            let ServoModel::Dx117 { servos, .. } = spec.model else { panic!() };
            [servos[0].kind, servos[3].kind, servos[10].kind]
        };
        assert_eq!(kinds(with("").unwrap()), [ServoKind::Mx106, ServoKind::Xh540W270, ServoKind::Mx106]);
        // A type in the scenario wins: at the top level for every group, or a group's own.
        assert_eq!(kinds(with("model = \"dx117\"").unwrap()), [ServoKind::Dx117; 3]);
        assert_eq!(
            kinds(with("[hips]\nmodel = \"mx64\"").unwrap()),
            [ServoKind::Mx64, ServoKind::Xh540W270, ServoKind::Mx106]
        );
        // A robot.toml naming an unknown servo is refused naming that file and key.
        let odd = biped_model::Servos { knees: Some("xh999".into()), ..Default::default() };
        let t = ServoToml::default();
        let err = t.resolve("t.toml", Some((&odd, "robot.toml"))).unwrap_err().to_string();
        assert!(err.contains("robot.toml") && err.contains("servos.knees") && err.contains("xh999"), "{err}");
    }

    #[test]
    fn an_empty_table_is_the_default() {
        assert_eq!(parse("").unwrap(), ServoSpec::default());
        let ServoModel::Dx117 { servos, .. } = parse("model = \"dx117\"").unwrap().model else { panic!() };
        assert_eq!(servos[0], Dx117::default());
    }
}
