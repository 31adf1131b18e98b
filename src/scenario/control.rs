//! `[sensors]` and `[controller]`: the robot's sensors and who commands the
//! servos every period (`biped_sim::sensors`, `biped_sim::control`), each key
//! in the unit its name says, range-checked here so an error names the key
//! the user wrote, then converted to SI.

use super::{ScenarioError, check};
use biped_sim::control::ControllerSpec;
use biped_sim::control::stabiliser::StabiliserGains;
use biped_sim::sensors::{Channel, FootSensorKind, SensorSpec};
use serde::{Deserialize, Serialize};

/// The `[sensors]` table; every key optional (defaults: `SensorSpec::default`'s, with their sources).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SensorsToml {
    /// `"force-moment"` (normal force and tipping moments, default) or `"force"` (normal force only).
    pub foot_sensor: Option<String>,
    /// Sole force sensor: sample rate, Hz.
    pub foot_rate_hz: Option<f64>,
    /// Sole force sensor: latency, ms.
    pub foot_latency_ms: Option<f64>,
    /// Sole force sensor: quantisation step, N.
    pub foot_resolution_n: Option<f64>,
    /// Sole force sensor: noise standard deviation, N.
    pub foot_noise_n: Option<f64>,
    /// Sole force sensor: bias, N.
    pub foot_bias_n: Option<f64>,
    /// Sole force sensor: analogue bandwidth, Hz (0 = unfiltered).
    pub foot_bandwidth_hz: Option<f64>,
    /// Gyro: sample rate, Hz.
    pub gyro_rate_hz: Option<f64>,
    /// Gyro: latency, ms.
    pub gyro_latency_ms: Option<f64>,
    /// Gyro: quantisation step, deg/s.
    pub gyro_resolution_deg_s: Option<f64>,
    /// Gyro: noise standard deviation, deg/s.
    pub gyro_noise_deg_s: Option<f64>,
    /// Gyro: bias on every axis, deg/s.
    pub gyro_bias_deg_s: Option<f64>,
    /// Gyro: analogue bandwidth, Hz (0 = unfiltered).
    pub gyro_bandwidth_hz: Option<f64>,
    /// Accelerometer: sample rate, Hz.
    pub accel_rate_hz: Option<f64>,
    /// Accelerometer: latency, ms.
    pub accel_latency_ms: Option<f64>,
    /// Accelerometer: quantisation step, m/s^2.
    pub accel_resolution_m_s2: Option<f64>,
    /// Accelerometer: noise standard deviation, m/s^2.
    pub accel_noise_m_s2: Option<f64>,
    /// Accelerometer: bias on every axis, m/s^2.
    pub accel_bias_m_s2: Option<f64>,
    /// Accelerometer: analogue bandwidth, Hz (0 = unfiltered).
    pub accel_bandwidth_hz: Option<f64>,
    /// Servo read-back: rate, Hz.
    pub servo_rate_hz: Option<f64>,
    /// Servo read-back: latency, ms.
    pub servo_latency_ms: Option<f64>,
    /// Servo read-back: position noise, in the servo's position units (a DX-117's 0.293 deg, an MX's or X's 0.088 deg).
    pub servo_noise_units: Option<f64>,
    /// Servo read-back: position bias, units.
    pub servo_bias_units: Option<f64>,
    /// The tilt estimate's complementary-filter time constant, s.
    pub tilt_filter_s: Option<f64>,
    /// Seed of the sensors' noise.
    pub seed: Option<u64>,
}

/// The `[controller]` table.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerToml {
    /// `"open-loop"` (default), `"stabiliser"` or `"external"`.
    pub kind: Option<String>,
    /// External: the command line (run with `sh -c` in the current directory).
    pub command: Option<String>,
    /// External: how long a reply may take, ms (wall clock).
    pub timeout_ms: Option<f64>,
    /// Stabiliser: ankle correction per rad of tilt.
    pub tilt_ankle: Option<f64>,
    /// Stabiliser: hip correction per rad of tilt.
    pub tilt_hip: Option<f64>,
    /// Stabiliser: ankle correction per rad/s of gyro rate, s.
    pub rate_ankle_s: Option<f64>,
    /// Stabiliser: hip correction per rad/s of gyro rate, s.
    pub rate_hip_s: Option<f64>,
    /// Stabiliser: CoP damping D, N m s/rad (0 = off).
    pub cop_damping_nm_s_per_rad: Option<f64>,
    /// Stabiliser: CoP damping's return time constant, s.
    pub cop_return_s: Option<f64>,
    /// Stabiliser: largest correction of any joint, deg.
    pub max_correction_deg: Option<f64>,
    /// Stabiliser: sag compensation's integral rate, 1/s (0 = off).
    pub sag_gain_per_s: Option<f64>,
}

/// The default timeout of an external controller's reply (ms).
pub const DEFAULT_TIMEOUT_MS: f64 = 1000.0;

impl SensorsToml {
    /// The sensors, SI, each key range-checked.
    pub fn resolve(&self, origin: &str) -> Result<SensorSpec, ScenarioError> {
        let d = SensorSpec::default();
        let nonneg = |f: &str, v: Option<f64>, default: f64, scale: f64, unit: &str| -> Result<f64, ScenarioError> {
            match v {
                None => Ok(default),
                Some(v) => {
                    check(origin, &format!("sensors.{f}"), v, |x| (0.0..1e9).contains(&x), &format!(">= 0 {unit}"))
                        .map(|x| x * scale)
                }
            }
        };
        let finite = |f: &str, v: Option<f64>, default: f64, scale: f64, unit: &str| -> Result<f64, ScenarioError> {
            match v {
                None => Ok(default),
                Some(v) => {
                    check(origin, &format!("sensors.{f}"), v, |x| x.abs() < 1e9, &format!("a finite offset ({unit})"))
                        .map(|x| x * scale)
                }
            }
        };
        let rate = |f: &str, v: Option<f64>, default: f64| -> Result<f64, ScenarioError> {
            match v {
                None => Ok(default),
                Some(v) => check(origin, &format!("sensors.{f}"), v, |x| x > 0.0 && x <= 1e5, "0 < rate <= 100000 Hz"),
            }
        };
        let latency = |f: &str, v: Option<f64>, default: f64| -> Result<f64, ScenarioError> {
            match v {
                None => Ok(default),
                Some(v) => check(origin, &format!("sensors.{f}"), v, |x| (0.0..=1000.0).contains(&x), "0..=1000 ms")
                    .map(|x| x * 1e-3),
            }
        };
        let deg = 1f64.to_radians();
        let foot_kind = match self.foot_sensor.as_deref() {
            None | Some("force-moment") => FootSensorKind::ForceMoment,
            Some("force") => FootSensorKind::Force,
            Some(other) => {
                return Err(ScenarioError::Invalid {
                    path: origin.into(),
                    field: "sensors.foot_sensor".into(),
                    value: format!("\"{other}\""),
                    expected: "\"force-moment\" (normal force and tipping moments) or \"force\" (normal force only)"
                        .into(),
                });
            }
        };
        Ok(SensorSpec {
            foot_kind,
            foot_force: Channel {
                rate_hz: rate("foot_rate_hz", self.foot_rate_hz, d.foot_force.rate_hz)?,
                latency_s: latency("foot_latency_ms", self.foot_latency_ms, d.foot_force.latency_s)?,
                resolution: nonneg("foot_resolution_n", self.foot_resolution_n, d.foot_force.resolution, 1.0, "N")?,
                noise_sd: nonneg("foot_noise_n", self.foot_noise_n, d.foot_force.noise_sd, 1.0, "N")?,
                bias: finite("foot_bias_n", self.foot_bias_n, d.foot_force.bias, 1.0, "N")?,
                bandwidth_hz: nonneg(
                    "foot_bandwidth_hz",
                    self.foot_bandwidth_hz,
                    d.foot_force.bandwidth_hz,
                    1.0,
                    "Hz",
                )?,
            },
            gyro: Channel {
                rate_hz: rate("gyro_rate_hz", self.gyro_rate_hz, d.gyro.rate_hz)?,
                latency_s: latency("gyro_latency_ms", self.gyro_latency_ms, d.gyro.latency_s)?,
                resolution: nonneg(
                    "gyro_resolution_deg_s",
                    self.gyro_resolution_deg_s,
                    d.gyro.resolution,
                    deg,
                    "deg/s",
                )?,
                noise_sd: nonneg("gyro_noise_deg_s", self.gyro_noise_deg_s, d.gyro.noise_sd, deg, "deg/s")?,
                bias: finite("gyro_bias_deg_s", self.gyro_bias_deg_s, d.gyro.bias, deg, "deg/s")?,
                bandwidth_hz: nonneg("gyro_bandwidth_hz", self.gyro_bandwidth_hz, d.gyro.bandwidth_hz, 1.0, "Hz")?,
            },
            accel: Channel {
                rate_hz: rate("accel_rate_hz", self.accel_rate_hz, d.accel.rate_hz)?,
                latency_s: latency("accel_latency_ms", self.accel_latency_ms, d.accel.latency_s)?,
                resolution: nonneg(
                    "accel_resolution_m_s2",
                    self.accel_resolution_m_s2,
                    d.accel.resolution,
                    1.0,
                    "m/s^2",
                )?,
                noise_sd: nonneg("accel_noise_m_s2", self.accel_noise_m_s2, d.accel.noise_sd, 1.0, "m/s^2")?,
                bias: finite("accel_bias_m_s2", self.accel_bias_m_s2, d.accel.bias, 1.0, "m/s^2")?,
                bandwidth_hz: nonneg("accel_bandwidth_hz", self.accel_bandwidth_hz, d.accel.bandwidth_hz, 1.0, "Hz")?,
            },
            servo: Channel {
                rate_hz: rate("servo_rate_hz", self.servo_rate_hz, d.servo.rate_hz)?,
                latency_s: latency("servo_latency_ms", self.servo_latency_ms, d.servo.latency_s)?,
                resolution: d.servo.resolution,
                noise_sd: nonneg("servo_noise_units", self.servo_noise_units, d.servo.noise_sd, 1.0, "units")?,
                bias: finite("servo_bias_units", self.servo_bias_units, d.servo.bias, 1.0, "units")?,
                bandwidth_hz: d.servo.bandwidth_hz,
            },
            tilt_filter_s: match self.tilt_filter_s {
                None => d.tilt_filter_s,
                Some(v) => check(origin, "sensors.tilt_filter_s", v, |x| x > 0.0 && x <= 100.0, "0 < tau <= 100 s")?,
            },
            seed: self.seed.unwrap_or(d.seed),
        })
    }
}

impl ControllerToml {
    /// The controller, SI, each key range-checked; keys of another kind refused.
    pub fn resolve(&self, origin: &str) -> Result<ControllerSpec, ScenarioError> {
        let kind = self.kind.as_deref().unwrap_or("open-loop");
        let gains = [
            ("tilt_ankle", self.tilt_ankle),
            ("tilt_hip", self.tilt_hip),
            ("rate_ankle_s", self.rate_ankle_s),
            ("rate_hip_s", self.rate_hip_s),
            ("cop_damping_nm_s_per_rad", self.cop_damping_nm_s_per_rad),
            ("cop_return_s", self.cop_return_s),
            ("max_correction_deg", self.max_correction_deg),
            ("sag_gain_per_s", self.sag_gain_per_s),
        ];
        let external = [("command", self.command.as_ref().map(|_| 0.0)), ("timeout_ms", self.timeout_ms)];
        let refuse = |keys: &[(&str, Option<f64>)], only: &str| -> Result<(), ScenarioError> {
            match keys.iter().find(|(_, v)| v.is_some()) {
                Some((k, _)) => Err(ScenarioError::Invalid {
                    path: origin.into(),
                    field: format!("controller.{k}"),
                    value: String::new(),
                    expected: format!("only with controller.kind = \"{only}\" (this one is \"{kind}\")"),
                }),
                None => Ok(()),
            }
        };
        match kind {
            "open-loop" => {
                refuse(&gains, "stabiliser")?;
                refuse(&external, "external")?;
                Ok(ControllerSpec::OpenLoop)
            }
            "stabiliser" => {
                refuse(&external, "external")?;
                let d = StabiliserGains::default();
                let gain = |f: &str, v: Option<f64>, default: f64| -> Result<f64, ScenarioError> {
                    match v {
                        None => Ok(default),
                        Some(v) => {
                            check(origin, &format!("controller.{f}"), v, |x| x.abs() <= 100.0, "a gain, |gain| <= 100")
                        }
                    }
                };
                let g = StabiliserGains {
                    tilt_ankle: gain("tilt_ankle", self.tilt_ankle, d.tilt_ankle)?,
                    tilt_hip: gain("tilt_hip", self.tilt_hip, d.tilt_hip)?,
                    rate_ankle_s: gain("rate_ankle_s", self.rate_ankle_s, d.rate_ankle_s)?,
                    rate_hip_s: gain("rate_hip_s", self.rate_hip_s, d.rate_hip_s)?,
                    cop_damping_nm_s_per_rad: match self.cop_damping_nm_s_per_rad {
                        None => d.cop_damping_nm_s_per_rad,
                        Some(v) => check(
                            origin,
                            "controller.cop_damping_nm_s_per_rad",
                            v,
                            |x| x == 0.0 || (0.01..1e6).contains(&x),
                            "0 (off) or 0.01 .. 1e6 N m s/rad",
                        )?,
                    },
                    cop_return_s: match self.cop_return_s {
                        None => d.cop_return_s,
                        Some(v) => {
                            check(origin, "controller.cop_return_s", v, |x| x > 0.0 && x <= 100.0, "0 < T_c <= 100 s")?
                        }
                    },
                    sag_gain_per_s: gain("sag_gain_per_s", self.sag_gain_per_s, d.sag_gain_per_s)?,
                    max_correction_rad: match self.max_correction_deg {
                        None => d.max_correction_rad,
                        Some(v) => check(
                            origin,
                            "controller.max_correction_deg",
                            v,
                            |x| x > 0.0 && x <= 45.0,
                            "0 < max <= 45 deg",
                        )?
                        .to_radians(),
                    },
                };
                Ok(ControllerSpec::Stabiliser(g))
            }
            "external" => {
                refuse(&gains, "stabiliser")?;
                let command = match self.command.as_deref().map(str::trim) {
                    Some(c) if !c.is_empty() => c.to_string(),
                    _ => {
                        return Err(ScenarioError::Invalid {
                            path: origin.into(),
                            field: "controller.command".into(),
                            value: String::new(),
                            expected: "the command line of the controller (run with `sh -c`)".into(),
                        });
                    }
                };
                let timeout_ms = match self.timeout_ms {
                    None => DEFAULT_TIMEOUT_MS,
                    Some(v) => check(
                        origin,
                        "controller.timeout_ms",
                        v,
                        |x| x > 0.0 && x <= 600_000.0,
                        "0 < timeout <= 600000 ms",
                    )?,
                };
                Ok(ControllerSpec::External { command, timeout_s: timeout_ms * 1e-3 })
            }
            other => Err(ScenarioError::Invalid {
                path: origin.into(),
                field: "controller.kind".into(),
                value: format!("\"{other}\""),
                expected:
                    "\"open-loop\" (the plan's stream, default), \"stabiliser\" (built in) or \"external\" (a program)"
                        .into(),
            }),
        }
    }
}
