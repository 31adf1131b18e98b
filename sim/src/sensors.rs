//! The robot's sensors as the thesis built or planned them (ch. 2.3, 4.3, 8),
//! read by a controller every command period ([`crate::control`]).
//!
//! | sensor | where, frame | what it gives (units on the wire) |
//! |---|---|---|
//! | sole force sensor, one per foot | the foot frame's origin (the thesis's "force-sensor contact point", rear third of the sole), foot frame | normal force `force_n` (N); with [`FootSensorKind::ForceMoment`] also the tipping moments `moment_x_nm`, `moment_y_nm` (N m) about the origin |
//! | IMU on the torso | UKKS origin, torso frame | gyro (rad/s), accelerometer: specific force `R^T (a - g)` (m/s^2) |
//! | each servo (read over the bus) | its joint | present position (in its own units: a DX-117's 0..1023 of 0.293 deg, an MX's or X's 0..4095 of 0.088 deg), present speed and present load (0..2047, bit 10 = clockwise), the protocol 1.0 control table's encodings |
//!
//! **Which force sensor.** The thesis names one strain-gauge force sensor per
//! sole, at the foot frame's origin, "later to measure the ZMP"; it does not say
//! how many axes its body resolves. A single-axis load cell gives the normal
//! force only, and then no controller can place the centre of pressure inside a
//! foot: only between the two sensor points. Measuring the ZMP, as the thesis
//! meant to, needs the two tipping moments too. Both are modelled
//! ([`FootSensorKind`]); the default is `force-moment`, what the thesis aimed
//! at, and `force` is the single-axis body.
//!
//! **Every channel** ([`Channel`]) samples at its rate; a reading at time `t`
//! is the last sample taken at or before `t - latency`, plus the channel's bias
//! and a Gaussian noise draw, rounded to the channel's resolution. The noise of
//! a sample is a pure function of the run's seed, the channel and the sample's
//! index ([`noise`]), so the same seed gives the same readings however often a
//! controller reads. The true values behind the readings are the engine's
//! measurement after each physics step: the feet's contact forces and centres
//! of pressure ([`crate::trace::FootMeasure`]), the torso's pose differenced for its
//! angular velocity and (twice) its acceleration — so the vibration the servos
//! cause is in the IMU's signal as the physics has it — and the joints' state
//! and the servo torque estimate.
//!
//! Defaults (each field's docs give its source): 100 Hz, no latency, the noise
//! of parts of the thesis's time (ADXRS150 gyro, ADXL330 accelerometer, a
//! 10-bit ADC over each range), a 20 Hz analogue filter on each.

use std::collections::VecDeque;

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

use crate::SimError;
use crate::servo::ServoUnits;
use crate::servo::stream::motor_sign;
use crate::trace::TraceStep;
use crate::trajectory::Joints12;

/// One sensor channel's sampling and errors.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Channel {
    /// Sample rate (Hz); a reading is the last sample at or before `t - latency`.
    pub rate_hz: f64,
    /// Delay from sample to reading (s).
    pub latency_s: f64,
    /// Quantisation step (the channel's unit); 0 = none.
    pub resolution: f64,
    /// Standard deviation of the white noise added to every sample (the channel's unit).
    pub noise_sd: f64,
    /// Constant offset added to every component (the channel's unit).
    pub bias: f64,
    /// Bandwidth of the sensor's own analogue filter (Hz): a first-order
    /// low-pass on the true signal, at the physics step, before sampling (no
    /// real sensor samples a contact's kHz ringing raw); 0 = none.
    pub bandwidth_hz: f64,
}

impl Channel {
    /// `fields`: the settings' names in errors (rate, latency, resolution, noise, bias, bandwidth).
    fn validate(&self, fields: [&'static str; 6]) -> Result<(), SimError> {
        use crate::config::check;
        check(
            self.rate_hz.is_finite() && self.rate_hz > 0.0 && self.rate_hz <= 1e5,
            fields[0],
            self.rate_hz,
            "0 < rate <= 100000 Hz",
        )?;
        check(
            self.latency_s.is_finite() && (0.0..=1.0).contains(&self.latency_s),
            fields[1],
            self.latency_s * 1e3,
            "0..=1000 ms",
        )?;
        check(self.resolution.is_finite() && self.resolution >= 0.0, fields[2], self.resolution, "a step >= 0")?;
        check(
            self.noise_sd.is_finite() && self.noise_sd >= 0.0,
            fields[3],
            self.noise_sd,
            "a standard deviation >= 0",
        )?;
        check(self.bias.is_finite(), fields[4], self.bias, "a finite offset")?;
        check(
            self.bandwidth_hz.is_finite() && self.bandwidth_hz >= 0.0,
            fields[5],
            self.bandwidth_hz,
            "a bandwidth >= 0 Hz (0 = unfiltered)",
        )
    }

    /// The low-pass's gain per step of `dt_s`: `1 - exp(-2 pi f dt)` (1 = unfiltered).
    fn filter_gain(&self, dt_s: f64) -> f64 {
        if self.bandwidth_hz > 0.0 { 1.0 - (-std::f64::consts::TAU * self.bandwidth_hz * dt_s).exp() } else { 1.0 }
    }

    /// The reading of a true value: bias and noise added, quantised.
    fn read(&self, truth: f64, noise: f64) -> f64 {
        let v = truth + self.bias + self.noise_sd * noise;
        if self.resolution > 0.0 { (v / self.resolution).round() * self.resolution } else { v }
    }

    /// The index of the last sample at or before `t_s - latency` (samples at `k / rate`).
    fn sample_index(&self, t_s: f64) -> i64 {
        ((t_s - self.latency_s) * self.rate_hz + 1e-9).floor() as i64
    }
}

/// What the sole force sensor's body resolves.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FootSensorKind {
    /// Normal force and the two tipping moments about the sensor (the ZMP
    /// within each foot is measurable): what the thesis aimed at.
    #[default]
    ForceMoment,
    /// Normal force only (a single-axis load cell): the moments read 0.
    Force,
}

/// The robot's sensors (`[sensors]` in a scenario).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SensorSpec {
    /// The sole force sensors' body.
    pub foot_kind: FootSensorKind,
    /// Sole force (N; the moments use the same channel in N m x 0.01, i.e. a
    /// noise of `noise_sd` N at 10 mm lever). Default: 100 Hz; a strain-gauge
    /// bridge on a 10-bit ADC over 0..50 N, 0.05 N per count, noise one count;
    /// its amplifier filtered at 20 Hz (a fifth of the sample rate, as the IMU).
    pub foot_force: Channel,
    /// Gyro (rad/s). Default: ADXRS150 (Analog Devices, 2004): noise density
    /// 0.05 deg/s/sqrt(Hz) over a 50 Hz bandwidth, ~0.45 deg/s rms; a 10-bit
    /// ADC over +-150 deg/s, 0.29 deg/s per count. Bandwidth 20 Hz: the part's
    /// is set by a capacitor, chosen here for the 100 Hz sampling (a fifth of
    /// the rate: a first-order filter at Nyquist/2.5 still lets an eighth of the
    /// servos' 200 Hz buzz alias; at 50 Hz the tilt estimate was 2-3 deg off standing).
    pub gyro: Channel,
    /// Accelerometer (m/s^2). Default: ADXL330 (Analog Devices, 2006): 280
    /// ug/sqrt(Hz) over 50 Hz, ~0.025 m/s^2 rms; a 10-bit ADC over +-3 g,
    /// 0.057 m/s^2 per count; 20 Hz (0.27 uF on its filter pins, the datasheet's
    /// `f = 5 uF / C`), as the gyro.
    pub accel: Channel,
    /// Time constant of the tilt estimate's complementary filter (s): gyro
    /// above `1 / (2 pi tau)`, accelerometer below. Default 1 s, the order S.
    /// Colton's "The Balance Filter" (MIT, 2007) recommends: a gyro bias `b`
    /// then costs `b tau` of tilt (1 deg at the 1 deg/s the thesis robot's
    /// uncertainty allows), the weight shift's lateral accelerations less than
    /// 2 deg (on the B-spline thesis walk: 3 deg at 0.5 s, 1.5 deg at 5 s).
    pub tilt_filter_s: f64,
    /// The servos' read-back over the bus (present position in units: the
    /// channel's noise and bias in units; speed and load are read with the
    /// same rate and latency). Default: every 10 ms, no latency, no noise
    /// (the control table's own 1-unit steps are the resolution).
    pub servo: Channel,
    /// Seed of every channel's noise.
    pub seed: u64,
}

impl Default for SensorSpec {
    fn default() -> Self {
        let hz = 100.0;
        Self {
            foot_kind: FootSensorKind::default(),
            foot_force: Channel {
                rate_hz: hz,
                latency_s: 0.0,
                resolution: 0.05,
                noise_sd: 0.05,
                bias: 0.0,
                bandwidth_hz: 20.0,
            },
            gyro: Channel {
                rate_hz: hz,
                latency_s: 0.0,
                resolution: (300.0f64 / 1024.0).to_radians(),
                noise_sd: 0.45f64.to_radians(),
                bias: 0.0,
                bandwidth_hz: 20.0,
            },
            accel: Channel {
                rate_hz: hz,
                latency_s: 0.0,
                resolution: 6.0 * crate::GRAVITY_M_PER_S2 / 1024.0,
                noise_sd: 0.025,
                bias: 0.0,
                bandwidth_hz: 20.0,
            },
            tilt_filter_s: 1.0,
            servo: Channel {
                rate_hz: hz,
                latency_s: 0.0,
                resolution: 0.0,
                noise_sd: 0.0,
                bias: 0.0,
                bandwidth_hz: 0.0,
            },
            seed: 0,
        }
    }
}

impl SensorSpec {
    /// Checks every value; the error names the field.
    pub fn validate(&self) -> Result<(), SimError> {
        macro_rules! fields {
            ($c:literal) => {
                [
                    concat!("sensors.", $c, ".rate_hz"),
                    concat!("sensors.", $c, ".latency_ms"),
                    concat!("sensors.", $c, ".resolution"),
                    concat!("sensors.", $c, ".noise_sd"),
                    concat!("sensors.", $c, ".bias"),
                    concat!("sensors.", $c, ".bandwidth_hz"),
                ]
            };
        }
        self.foot_force.validate(fields!("foot_force"))?;
        self.gyro.validate(fields!("gyro"))?;
        self.accel.validate(fields!("accel"))?;
        self.servo.validate(fields!("servo"))?;
        if !(self.tilt_filter_s.is_finite() && self.tilt_filter_s > 0.0 && self.tilt_filter_s <= 100.0) {
            return Err(SimError::InvalidConfig {
                field: "sensors.tilt_filter_s",
                value: self.tilt_filter_s,
                expected: "0 < tau <= 100 s",
            });
        }
        Ok(())
    }
}

/// One sole force sensor's reading (foot frame, at its origin).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FootReading {
    /// Normal force (N), pushing the foot up.
    pub force_n: f64,
    /// Moment about the foot frame's x axis at the sensor (N m); 0 for a force-only sensor.
    pub moment_x_nm: f64,
    /// Moment about the foot frame's y axis at the sensor (N m); 0 for a force-only sensor.
    pub moment_y_nm: f64,
}

impl FootReading {
    /// The centre of pressure in the foot frame (m; x, y), as a controller
    /// computes it from the reading: `(-M_y / F, M_x / F)`; `None` below `min_force_n`.
    pub fn cop_in_foot_m(&self, min_force_n: f64) -> Option<[f64; 2]> {
        (self.force_n > min_force_n).then(|| [-self.moment_y_nm / self.force_n, self.moment_x_nm / self.force_n])
    }
}

/// One servo's read-back, in the control table's encodings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ServoReading {
    /// Present position in the servo's units ([`ServoUnits`]: a DX-117's
    /// 0..=1023 of 0.293 deg, 512 = the zero pose; an MX's or X's 0..=4095, 2048).
    pub position: u16,
    /// Present speed (0..=2047): magnitude in the servo's speed units (0.111 rpm on a DX-117, 0.114 on an MX, 0.229 on an X), bit 10 (1024) set when turning clockwise (position decreasing).
    pub speed: u16,
    /// Present load (0..=2047): magnitude in 1/1023 of the stall torque, bit 10 set for a clockwise load.
    pub load: u16,
}

/// What a controller reads at one command period: every sensor's last reading.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SensorReading {
    /// Walk time of the reading (s).
    pub t_s: f64,
    /// Left and right sole force sensors.
    pub feet: [FootReading; 2],
    /// Gyro (torso frame, rad/s).
    pub gyro_rad_per_s: [f64; 3],
    /// Accelerometer: specific force (torso frame, m/s^2); `(0, 0, g)` standing upright.
    pub accel_m_per_s2: [f64; 3],
    /// The twelve servos (left leg then right, thesis order).
    pub servos: [ServoReading; 12],
}

/// Signed magnitude with the control table's direction bit (bit 10 = negative).
pub fn encode_signed(value: f64) -> u16 {
    let m = value.abs().round().min(1023.0) as u16;
    if value < 0.0 && m > 0 { m | 1024 } else { m }
}

/// The signed value of a control-table word with a direction bit.
pub fn decode_signed(word: u16) -> f64 {
    let m = f64::from(word & 1023);
    if word & 1024 != 0 { -m } else { m }
}

/// The true values behind one step's readings.
#[derive(Clone, Copy, Debug)]
struct Truth {
    t_s: f64,
    feet: [FootReading; 2],
    gyro: Vector3<f64>,
    accel: Vector3<f64>,
    position_units: [f64; 12],
    speed_units: [f64; 12],
    load_units: [f64; 12],
}

/// The sensors of one run: the true values of the recent steps, read with
/// each channel's rate, latency and errors.
pub struct Sensors {
    spec: SensorSpec,
    gravity_in_world: Vector3<f64>,
    history: VecDeque<Truth>,
    keep_s: f64,
    last_pose: Option<(Isometry3<f64>, Option<Vector3<f64>>)>,
    dt_s: f64,
    stall_nm: [f64; 12],
    /// Each servo's position and speed units.
    units: [ServoUnits; 12],
    /// The analogue filters' outputs (`None` before the first step).
    filtered: Option<([FootReading; 2], Vector3<f64>, Vector3<f64>)>,
}

/// A standard normal draw from two uniforms in (0, 1] and [0, 1) (Box-Muller).
pub fn box_muller(u1: f64, u2: f64) -> f64 {
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The noise of one sample: a standard normal, a pure function of the seed,
/// the channel, the sample index and the component (SplitMix64 hashing).
pub fn noise(seed: u64, channel: u64, sample: i64, component: u64) -> f64 {
    let mix = |mut z: u64| {
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    let key = mix(seed ^ mix(channel.wrapping_add(0x9e37_79b9_7f4a_7c15)))
        ^ mix((sample as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ component.wrapping_mul(0xd1b5_4a32_d192_ed03));
    let a = mix(key);
    let b = mix(a ^ 0x5851_f42d_4c95_7f2d);
    let unit = |x: u64| (x >> 11) as f64 / (1u64 << 53) as f64;
    box_muller(1.0 - unit(a), unit(b))
}

const FOOT: u64 = 1;
const GYRO: u64 = 2;
const ACCEL: u64 = 3;
const SERVO: u64 = 4;

impl Sensors {
    /// The sensors of a run stepped every `dt_s` under `gravity_in_world`
    /// (m/s^2), the servos' loads read against their stall torques `stall_nm`,
    /// their positions and speeds in `units`.
    pub fn new(
        spec: SensorSpec,
        gravity_in_world: Vector3<f64>,
        dt_s: f64,
        stall_nm: [f64; 12],
        units: [ServoUnits; 12],
    ) -> Result<Self, SimError> {
        spec.validate()?;
        let chans = [spec.foot_force, spec.gyro, spec.accel, spec.servo];
        let keep_s = chans.iter().map(|c| c.latency_s + 1.0 / c.rate_hz).fold(0.0, f64::max) + 4.0 * dt_s;
        Ok(Self {
            spec,
            gravity_in_world,
            history: VecDeque::new(),
            keep_s,
            last_pose: None,
            dt_s,
            stall_nm,
            units,
            filtered: None,
        })
    }

    /// The specification.
    pub fn spec(&self) -> &SensorSpec {
        &self.spec
    }

    /// Records the true values after a step (its walk time, the measurement,
    /// the servos' torque estimate).
    pub fn record(&mut self, t_s: f64, step: &TraceStep, torque_nm: &Joints12) {
        let torso = step.torso;
        let (gyro, velocity) = match self.last_pose {
            Some((prev, _)) => {
                let rel: UnitQuaternion<f64> = prev.rotation.inverse() * torso.rotation;
                (rel.scaled_axis() / self.dt_s, Some((torso.translation.vector - prev.translation.vector) / self.dt_s))
            }
            None => (Vector3::zeros(), Some(Vector3::zeros())),
        };
        let accel_world = match (self.last_pose.and_then(|(_, v)| v), velocity) {
            (Some(v0), Some(v1)) if !self.history.is_empty() => (v1 - v0) / self.dt_s,
            _ => Vector3::zeros(),
        };
        let accel = torso.rotation.inverse() * (accel_world - self.gravity_in_world);
        self.last_pose = Some((torso, velocity));
        let kind = self.spec.foot_kind;
        let feet = step.feet.each_ref().map(|f| {
            let force_n = f.normal_force_n;
            let r =
                f.cop_in_world.map(|c| f.world_from_foot.inverse_transform_point(&c)).unwrap_or_else(Point3::origin);
            match kind {
                FootSensorKind::ForceMoment => {
                    FootReading { force_n, moment_x_nm: r.y * force_n, moment_y_nm: -r.x * force_n }
                }
                FootSensorKind::Force => FootReading { force_n, moment_x_nm: 0.0, moment_y_nm: 0.0 },
            }
        });
        // The sensors' analogue filters.
        let (feet, gyro, accel) = match self.filtered {
            None => (feet, gyro, accel),
            Some((f0, g0, a0)) => {
                let kf = self.spec.foot_force.filter_gain(self.dt_s);
                let kg = self.spec.gyro.filter_gain(self.dt_s);
                let ka = self.spec.accel.filter_gain(self.dt_s);
                let lp = |y: f64, x: f64, k: f64| y + k * (x - y);
                let feet = std::array::from_fn(|i| FootReading {
                    force_n: lp(f0[i].force_n, feet[i].force_n, kf),
                    moment_x_nm: lp(f0[i].moment_x_nm, feet[i].moment_x_nm, kf),
                    moment_y_nm: lp(f0[i].moment_y_nm, feet[i].moment_y_nm, kf),
                });
                (feet, g0 + (gyro - g0) * kg, a0 + (accel - a0) * ka)
            }
        };
        self.filtered = Some((feet, gyro, accel));
        let position_units = std::array::from_fn(|i| self.units[i].position(motor_sign(i), step.q_rad[i]));
        let speed_units =
            std::array::from_fn(|i| motor_sign(i) * step.qd_rad_per_s[i] / self.units[i].speed_unit_rad_s);
        let load_units = std::array::from_fn(|i| motor_sign(i) * torque_nm[i] / self.stall_nm[i] * 1023.0);
        self.history.push_back(Truth { t_s, feet, gyro, accel, position_units, speed_units, load_units });
        while self.history.len() > 2 && self.history[1].t_s < t_s - self.keep_s {
            self.history.pop_front();
        }
    }

    /// The truth a channel's sample `k` saw: the last recorded step at or before its time.
    fn at(&self, c: &Channel, k: i64) -> &Truth {
        let t = k as f64 / c.rate_hz + 1e-9;
        self.history.iter().rev().find(|h| h.t_s <= t).unwrap_or(&self.history[0])
    }

    /// Every sensor's reading at walk time `t_s` (after at least one [`Self::record`]).
    pub fn read(&self, t_s: f64) -> SensorReading {
        let s = &self.spec;
        let seed = s.seed;
        let kf = s.foot_force.sample_index(t_s);
        let foot_truth = self.at(&s.foot_force, kf);
        let moment = Channel {
            resolution: s.foot_force.resolution * 0.01,
            noise_sd: s.foot_force.noise_sd * 0.01,
            bias: s.foot_force.bias * 0.01,
            ..s.foot_force
        };
        let feet = std::array::from_fn(|f| {
            let t = foot_truth.feet[f];
            let n = |c: u64| noise(seed, FOOT, kf, 3 * f as u64 + c);
            let r = FootReading {
                force_n: s.foot_force.read(t.force_n, n(0)).max(0.0),
                moment_x_nm: moment.read(t.moment_x_nm, n(1)),
                moment_y_nm: moment.read(t.moment_y_nm, n(2)),
            };
            match s.foot_kind {
                FootSensorKind::ForceMoment => r,
                FootSensorKind::Force => FootReading { moment_x_nm: 0.0, moment_y_nm: 0.0, ..r },
            }
        });
        let kg = s.gyro.sample_index(t_s);
        let g = self.at(&s.gyro, kg).gyro;
        let gyro_rad_per_s = std::array::from_fn(|a| s.gyro.read(g[a], noise(seed, GYRO, kg, a as u64)));
        let ka = s.accel.sample_index(t_s);
        let acc = self.at(&s.accel, ka).accel;
        let accel_m_per_s2 = std::array::from_fn(|a| s.accel.read(acc[a], noise(seed, ACCEL, ka, a as u64)));
        let ks = s.servo.sample_index(t_s);
        let sv = self.at(&s.servo, ks);
        let servos = std::array::from_fn(|i| {
            let p = s.servo.read(sv.position_units[i], noise(seed, SERVO, ks, i as u64));
            ServoReading {
                position: p.round().clamp(0.0, f64::from(self.units[i].position_max)) as u16,
                speed: encode_signed(sv.speed_units[i]),
                load: encode_signed(sv.load_units[i]),
            }
        });
        SensorReading { t_s, feet, gyro_rad_per_s, accel_m_per_s2, servos }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::FootMeasure;
    use nalgebra::{Translation3, Vector3};

    const DT: f64 = 1e-4;
    const G: f64 = crate::GRAVITY_M_PER_S2;

    /// A step with the torso at `torso` and a foot force `f` (N) at each foot frame's origin.
    fn step(torso: Isometry3<f64>, f: f64) -> TraceStep {
        let foot = |y: f64| FootMeasure {
            world_from_foot: Isometry3::translation(0.0, y, 0.0),
            normal_force_n: f,
            tangential_force_n: 0.0,
            cop_in_world: Some(Point3::new(0.01, y + 0.002, 0.0)),
            contact_points_in_world: Vec::new(),
        };
        let mut s = TraceStep::measured(
            torso,
            Point3::origin(),
            [(Isometry3::identity(), Vec::new()), (Isometry3::identity(), Vec::new())],
            &crate::JointState::default(),
            None,
        );
        s.feet = [foot(0.05), foot(-0.05)];
        s
    }

    /// Every channel exact: no noise, bias, quantisation or filter, sampled at every step.
    fn exact() -> SensorSpec {
        let c =
            Channel { rate_hz: 1.0 / DT, latency_s: 0.0, resolution: 0.0, noise_sd: 0.0, bias: 0.0, bandwidth_hz: 0.0 };
        SensorSpec { foot_force: c, gyro: c, accel: c, servo: c, ..SensorSpec::default() }
    }

    fn sensors(spec: SensorSpec) -> Sensors {
        Sensors::new(spec, Vector3::new(0.0, 0.0, -G), DT, [2.0; 12], [ServoUnits::DX; 12]).unwrap()
    }

    #[test]
    fn the_noise_is_standard_normal_and_independent_per_component() {
        let n = 100_000;
        let a: Vec<f64> = (0..n).map(|k| noise(7, GYRO, k, 0)).collect();
        let b: Vec<f64> = (0..n).map(|k| noise(7, GYRO, k, 1)).collect();
        let mean = a.iter().sum::<f64>() / n as f64;
        let sd = (a.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
        let corr = a.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>() / n as f64;
        // Expected: mean 0 +- 4 / sqrt(n) = 0.013, sd 1 +- 1 %, correlation 0 +- 0.013.
        assert!(mean.abs() < 0.013, "mean {mean}");
        assert!((sd - 1.0).abs() < 0.01, "sd {sd}");
        assert!(corr.abs() < 0.013, "correlation {corr}");
        // A pure function of (seed, channel, sample, component).
        assert_eq!(noise(7, GYRO, 12, 0), noise(7, GYRO, 12, 0));
        assert_ne!(noise(7, GYRO, 12, 0), noise(8, GYRO, 12, 0));
    }

    #[test]
    fn a_reading_has_the_channels_bias_noise_and_quantisation() {
        let mut spec = exact();
        spec.foot_force = Channel { noise_sd: 0.2, bias: 0.5, resolution: 0.05, rate_hz: 100.0, ..spec.foot_force };
        let mut s = sensors(spec);
        let mut readings = Vec::new();
        for n in 0..=200_000u64 {
            let t = n as f64 * DT;
            s.record(t, &step(Isometry3::translation(0.0, 0.0, 0.2), 10.0), &[0.0; 12]);
            if n % 100 == 0 {
                readings.push(s.read(t).feet[0].force_n);
            }
        }
        let k = readings.len() as f64;
        let mean = readings.iter().sum::<f64>() / k;
        let sd = (readings.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / k).sqrt();
        // Expected: 10.5 N +- 4 sd / sqrt(k) (0.011 N); sd 0.2 N and the 0.05 N step's
        // sqrt(0.2^2 + 0.05^2 / 12) = 0.2005 N, +- 4 %.
        assert!((mean - 10.5).abs() < 0.011, "mean {mean}");
        assert!((sd - 0.2005).abs() < 0.008, "sd {sd}");
        for r in &readings {
            assert!(((r / 0.05) - (r / 0.05).round()).abs() < 1e-9, "{r} is not a multiple of 0.05 N");
        }
    }

    #[test]
    fn latency_is_a_time_shift_and_the_rate_a_hold() {
        let mut spec = exact();
        spec.foot_force = Channel { rate_hz: 100.0, latency_s: 0.007, ..spec.foot_force };
        let mut s = sensors(spec);
        let force = |t: f64| 10.0 + 100.0 * t;
        for n in 0..=5_000u64 {
            let t = n as f64 * DT;
            s.record(t, &step(Isometry3::identity(), force(t)), &[0.0; 12]);
            if n >= 200 && n % 37 == 0 {
                // The last 100 Hz sample at or before t - 7 ms.
                let sample_t = ((t - 0.007) * 100.0 + 1e-9).floor() / 100.0;
                let r = s.read(t).feet[0].force_n;
                assert!((r - force(sample_t)).abs() < 1e-9, "t {t}: read {r}, expected {}", force(sample_t));
            }
        }
    }

    #[test]
    fn a_first_order_filter_reaches_63_percent_after_its_time_constant() {
        let mut spec = exact();
        spec.foot_force.bandwidth_hz = 50.0;
        let mut s = sensors(spec);
        s.record(0.0, &step(Isometry3::identity(), 0.0), &[0.0; 12]);
        let tau = 1.0 / (std::f64::consts::TAU * 50.0);
        let n = (tau / DT).round() as u64;
        for k in 1..=n {
            s.record(k as f64 * DT, &step(Isometry3::identity(), 10.0), &[0.0; 12]);
        }
        let r = s.read(n as f64 * DT).feet[0].force_n;
        // Expected 10 (1 - 1/e) = 6.32 N, to the step's discretisation (n = 32 steps of 0.1 ms).
        assert!((r - 6.321).abs() < 0.05, "{r} N after tau");
    }

    #[test]
    fn the_moments_place_the_centre_of_pressure_and_a_force_sensor_has_none() {
        let mut s = sensors(exact());
        s.record(0.0, &step(Isometry3::identity(), 12.0), &[0.0; 12]);
        let cop = s.read(0.0).feet[0].cop_in_foot_m(1.0).unwrap();
        // The step's CoP is 10 mm ahead of and 2 mm left of the left foot's origin.
        assert!((cop[0] - 0.01).abs() < 1e-12 && (cop[1] - 0.002).abs() < 1e-12, "{cop:?}");
        let mut s = sensors(SensorSpec { foot_kind: FootSensorKind::Force, ..exact() });
        s.record(0.0, &step(Isometry3::identity(), 12.0), &[0.0; 12]);
        let f = s.read(0.0).feet[0];
        assert_eq!((f.force_n, f.moment_x_nm, f.moment_y_nm), (12.0, 0.0, 0.0));
    }

    /// A simple pendulum of length L whose bob carries the IMU (its frame turning
    /// with the rod): the gyro reads the swing rate about y, and the
    /// accelerometer only the rod's pull, `(0, 0, g cos phi + L phi'^2)` in the
    /// bob's frame: closed form, with phi(t) integrated by RK4.
    #[test]
    fn the_imu_on_a_pendulum_reads_its_swing_rate_and_the_rods_pull() {
        let l = 0.25;
        let mut s = sensors(exact());
        let (mut phi, mut w) = (0.4f64, 0.0f64);
        let f = |phi: f64, w: f64| (w, -G / l * phi.sin());
        let mut worst = (0.0f64, 0.0f64, 0.0f64);
        for n in 0..20_000u64 {
            let t = n as f64 * DT;
            let r = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), phi);
            let p = r * Vector3::new(0.0, 0.0, -l);
            s.record(t, &step(Isometry3::from_parts(Translation3::from(p), r), 0.0), &[0.0; 12]);
            if n > 10 {
                let reading = s.read(t);
                // The readings are differences over the last step(s): compare at their midpoints.
                let gyro_err = (reading.gyro_rad_per_s[1] - (w - 0.5 * DT * f(phi, w).1)).abs();
                let [fx, fy, fz] = reading.accel_m_per_s2;
                let pull = G * phi.cos() + l * w * w;
                worst.0 = worst.0.max(gyro_err + reading.gyro_rad_per_s[0].abs() + reading.gyro_rad_per_s[2].abs());
                worst.1 = worst.1.max(fx.abs() + fy.abs());
                worst.2 = worst.2.max((fz - pull).abs());
            }
            // RK4 step.
            let (k1p, k1w) = f(phi, w);
            let (k2p, k2w) = f(phi + 0.5 * DT * k1p, w + 0.5 * DT * k1w);
            let (k3p, k3w) = f(phi + 0.5 * DT * k2p, w + 0.5 * DT * k2w);
            let (k4p, k4w) = f(phi + DT * k3p, w + DT * k3w);
            phi += DT / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
            w += DT / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
        }
        // Expected: the differences' O(dt) errors, ~ phi'' dt ~ 4e-3 rad/s and ~ 0.03 m/s^2.
        assert!(worst.0 < 5e-3, "gyro off by {} rad/s", worst.0);
        assert!(worst.1 < 0.05, "tangential specific force {} m/s^2 (expected 0)", worst.1);
        assert!(worst.2 < 0.05, "rod pull off by {} m/s^2", worst.2);
    }

    #[test]
    fn direction_bits_encode_the_sign() {
        assert_eq!(encode_signed(5.2), 5);
        assert_eq!(encode_signed(-5.2), 1024 + 5);
        assert_eq!(encode_signed(-0.2), 0);
        assert_eq!(encode_signed(5000.0), 1023);
        assert_eq!(decode_signed(1029), -5.0);
        assert_eq!(decode_signed(5), 5.0);
    }
}
