//! The built-in stabiliser: the plan's pattern modified every command period
//! from the sensors, by three named laws, each bounded.
//!
//! 1. **Tilt estimate**, a complementary filter (S. Colton, "The Balance
//!    Filter", MIT 2007): `roll = a (roll + w_x T) + (1 - a) atan2(f_y, f_z)`,
//!    `pitch = a (pitch + w_y T) + (1 - a) atan2(-f_x, sqrt(f_y^2 + f_z^2))`, with
//!    `a = tau / (tau + T)`, `w` the gyro and `f` the accelerometer (torso
//!    frame), `T` the period; started from the accelerometer alone.
//! 2. **Attitude feedback, ankle and hip strategy** (Horak and Nashner 1986
//!    for the strategies; on a position-controlled biped as in Kajita et al.,
//!    "Biped walking stabilization based on linear inverted pendulum
//!    tracking", IROS 2010, sec. III's body-inclination control): the torso
//!    should turn back by `u = k tilt + d rate` about x (roll) and y (pitch).
//!    With a foot on the ground, moving joint `j` by `delta` turns the torso by
//!    `-delta a_j` (its axis `a_j`), so each supporting leg's ankle gets
//!    `delta = k_ankle u s_j` and its hip `k_hip u s_j`, `s_j` the sign of
//!    the joint's axis along x (roll joints) or y (pitch joints).
//! 3. **CoP damping control** (Kajita et al. 2010, eq. (19)'s ankle torque
//!    control; Sugihara's "ZMP-based compliance"): in single support, the
//!    stance foot's rotation `r` (about x and y of the foot) follows
//!    `dr/dt = (M - M_ref) / D - r / T_c`, `M` the sole sensor's moment and
//!    `M_ref` the moment the planned centre of mass over the foot would give
//!    (`M_ref,x = y_ref F`, `M_ref,y = -x_ref F`); the foot yields to a
//!    pressure it was not planned to carry, and returns with `T_c`. Needs the
//!    force-moment sensor; off with force-only sensors and in double support
//!    (where it decays with `T_c`).
//!
//! 4. **Sag compensation** (integral action on the servos' read-back, the
//!    usual remedy for hobby servos' proportional-only position loop): each
//!    joint's correction grows by `k_s T (q_goal,last - q_present)`, the servo's
//!    error against the plan's previous goal, so a joint that sags under its
//!    load is driven back to the plan in about `1 / k_s`. Off by default.
//!
//! Every joint's total correction is clamped to `+-max_correction_rad` and
//! every goal to the joint's range, so a bad gain saturates, never explodes.
//! The goal is the plan's plus the correction in servo units, rounded; the
//! moving speed is the plan's plus what the correction's change since the
//! last period needs in one period (so with zero gains the stream is the plan's).
//!
//! `tools/controller/stabiliser.py` is the same law in Python for the
//! external-controller protocol; `tests/cli_controller.rs` checks that both give the same report.

use super::{ControlInput, ControlOutput, Controller, Estimate, RobotInfo};
use crate::SimError;
use crate::sensors::FootSensorKind;

/// The stabiliser's gains (`[controller]` in a scenario).
///
/// Defaults: the ankle strategy alone at 0.25 rad/rad. Chosen on the B-spline
/// thesis walk on factory DX-117s at the default 0.5 ms step, where it walked
/// open loop (5.8 deg of torso tilt at most): 0.25 and 0.5 kept it walking with
/// less tilt (3.9, 4.2 deg), 0.75 made it fall, as did every rate gain of
/// +-0.05 s, a hip gain of +-0.5 and CoP damping below D = 20 N m s/rad. That
/// run was not converged in the step (at 0.125 ms the walk falls at 3.2 s
/// whatever the gains), so the choice rests on a step-size artefact; kept
/// because no gain did better at the converged step. On the walk that stands
/// (`scenarios/thesis-walk-bspline-stiff.toml`) these defaults keep the nominal
/// robot walking but make 35-50 % of the plausible robots fall (docs/controller.md,
/// "Sensors, a stabiliser, and your own controller"): through compliant,
/// lagging servos at a 20 ms period, feedback is easily destabilising.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StabiliserGains {
    /// Ankle correction per rad of estimated tilt (rad/rad).
    pub tilt_ankle: f64,
    /// Hip correction per rad of estimated tilt (rad/rad).
    pub tilt_hip: f64,
    /// Ankle correction per rad/s of gyro rate (s).
    pub rate_ankle_s: f64,
    /// Hip correction per rad/s of gyro rate (s).
    pub rate_hip_s: f64,
    /// The CoP damping's `D` (N m s/rad); 0 = off.
    pub cop_damping_nm_s_per_rad: f64,
    /// The CoP damping's return time constant `T_c` (s).
    pub cop_return_s: f64,
    /// Largest correction of any joint (rad).
    pub max_correction_rad: f64,
    /// Sag compensation's integral rate (1/s): each joint's correction grows
    /// by `rate T` times its servo's error (the plan's last goal minus the
    /// present position read back); 0 = off.
    #[serde(default)]
    pub sag_gain_per_s: f64,
}

impl Default for StabiliserGains {
    fn default() -> Self {
        Self {
            tilt_ankle: 0.25,
            tilt_hip: 0.0,
            rate_ankle_s: 0.0,
            rate_hip_s: 0.0,
            cop_damping_nm_s_per_rad: 0.0,
            cop_return_s: 0.2,
            max_correction_rad: 10f64.to_radians(),
            sag_gain_per_s: 0.0,
        }
    }
}

impl StabiliserGains {
    /// Checks every value; the error names the field.
    pub fn validate(&self) -> Result<(), SimError> {
        let gain = |v: f64, field: &'static str| {
            if v.is_finite() && v.abs() <= 100.0 {
                Ok(())
            } else {
                Err(SimError::InvalidConfig { field, value: v, expected: "a finite gain, |gain| <= 100" })
            }
        };
        gain(self.tilt_ankle, "controller.tilt_ankle")?;
        gain(self.tilt_hip, "controller.tilt_hip")?;
        gain(self.rate_ankle_s, "controller.rate_ankle_s")?;
        gain(self.rate_hip_s, "controller.rate_hip_s")?;
        gain(self.sag_gain_per_s, "controller.sag_gain_per_s")?;
        let d = self.cop_damping_nm_s_per_rad;
        if !(d.is_finite() && (d == 0.0 || d >= 0.01)) {
            return Err(SimError::InvalidConfig {
                field: "controller.cop_damping_nm_s_per_rad",
                value: d,
                expected: "0 (off) or >= 0.01 N m s/rad",
            });
        }
        let tc = self.cop_return_s;
        if !(tc.is_finite() && tc > 0.0) {
            return Err(SimError::InvalidConfig { field: "controller.cop_return_s", value: tc, expected: "> 0 s" });
        }
        let m = self.max_correction_rad;
        if !(m.is_finite() && m > 0.0 && m <= 45f64.to_radians()) {
            return Err(SimError::InvalidConfig {
                field: "controller.max_correction_deg",
                value: m.to_degrees(),
                expected: "0 < max <= 45 deg",
            });
        }
        Ok(())
    }
}

/// Below this normal force (N) a foot's sensor is not trusted for its CoP.
pub const MIN_FOOT_FORCE_N: f64 = 1.0;

/// The CoP damping's reference stays this far inside the sole's edges (m).
pub const COP_REF_MARGIN_M: f64 = 0.01;

/// Joint indices within a leg (thesis order).
const HIP_ROLL: usize = 0;
const HIP_PITCH: usize = 2;
const ANKLE_PITCH: usize = 4;
const ANKLE_ROLL: usize = 5;

/// The stabiliser's state.
pub struct Stabiliser {
    gains: StabiliserGains,
    robot: Option<RobotInfo>,
    tilt: Option<[f64; 2]>,
    last_t_s: Option<f64>,
    /// CoP damping's foot rotations (rad; left, right; about x, y).
    foot_rotation: [[f64; 2]; 2],
    /// The last period's correction (goal minus the plan's, units).
    last_correction: [i32; 12],
    /// The sag compensation's integrals (rad, per joint).
    sag_rad: [f64; 12],
    /// The plan's goals of the last period: where each servo should be now.
    last_plan_goal: Option<[u16; 12]>,
}

impl Stabiliser {
    /// A stabiliser with these gains.
    pub fn new(gains: StabiliserGains) -> Self {
        Self {
            gains,
            robot: None,
            tilt: None,
            last_t_s: None,
            foot_rotation: [[0.0; 2]; 2],
            last_correction: [0; 12],
            sag_rad: [0.0; 12],
            last_plan_goal: None,
        }
    }
}

fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl Controller for Stabiliser {
    fn start(&mut self, robot: &RobotInfo) -> Result<(), SimError> {
        self.robot = Some(robot.clone());
        Ok(())
    }

    fn command(&mut self, input: &ControlInput) -> Result<ControlOutput, SimError> {
        let robot = self.robot.as_ref().ok_or(SimError::Controller {
            period: input.period,
            t_s: input.t_s,
            field: "start".into(),
            reason: "the stabiliser was not started".into(),
        })?;
        let g = &self.gains;
        let s = &input.sensors;
        let period_s = match self.last_t_s {
            Some(t) => input.t_s - t,
            None => robot.period_s,
        };
        self.last_t_s = Some(input.t_s);

        // 1. Tilt estimate.
        let [fx, fy, fz] = s.accel_m_per_s2;
        let [wx, wy, _] = s.gyro_rad_per_s;
        let roll_acc = fy.atan2(fz);
        let pitch_acc = (-fx).atan2((fy * fy + fz * fz).sqrt());
        let tilt = match self.tilt {
            None => [roll_acc, pitch_acc],
            Some([roll, pitch]) => {
                let a = robot.tilt_filter_s / (robot.tilt_filter_s + period_s);
                [a * (roll + wx * period_s) + (1.0 - a) * roll_acc, a * (pitch + wy * period_s) + (1.0 - a) * pitch_acc]
            }
        };
        self.tilt = Some(tilt);

        // 2. Attitude feedback on the supporting legs.
        let supporting = match input.plan.support.as_str() {
            "left" => [true, false],
            "right" => [false, true],
            _ => [true, true],
        };
        let u = tilt;
        let rate = [wx, wy];
        let mut delta = [0.0f64; 12];
        let axis_sign = |i: usize, axis: usize| sign(robot.joint_axes_in_ukks[i][axis]);
        for (leg, &on) in supporting.iter().enumerate() {
            if !on {
                continue;
            }
            for (axis, (ankle, hip)) in [(ANKLE_ROLL, HIP_ROLL), (ANKLE_PITCH, HIP_PITCH)].into_iter().enumerate() {
                let ia = 6 * leg + ankle;
                let ih = 6 * leg + hip;
                delta[ia] += (g.tilt_ankle * u[axis] + g.rate_ankle_s * rate[axis]) * axis_sign(ia, axis);
                delta[ih] += (g.tilt_hip * u[axis] + g.rate_hip_s * rate[axis]) * axis_sign(ih, axis);
            }
        }

        // 3. CoP damping on every loaded supporting foot.
        let damping = g.cop_damping_nm_s_per_rad > 0.0 && robot.foot_sensor == FootSensorKind::ForceMoment;
        for leg in 0..2 {
            let foot = &s.feet[leg];
            let r = &mut self.foot_rotation[leg];
            let mut rate_of = [-r[0] / g.cop_return_s, -r[1] / g.cop_return_s];
            if damping && supporting[leg] && foot.force_n > MIN_FOOT_FORCE_N {
                let sole = &robot.sole_in_foot_m[leg];
                let inside = |v: f64, [lo, hi]: [f64; 2]| {
                    let m = COP_REF_MARGIN_M.min(0.25 * (hi - lo));
                    v.clamp(lo + m, hi - m)
                };
                let x_ref = inside(input.plan.cog_in_foot_m[leg][0], sole[0]);
                let y_ref = inside(input.plan.cog_in_foot_m[leg][1], sole[1]);
                let m_ref = [y_ref * foot.force_n, -x_ref * foot.force_n];
                let m = [foot.moment_x_nm, foot.moment_y_nm];
                for a in 0..2 {
                    rate_of[a] += (m[a] - m_ref[a]) / g.cop_damping_nm_s_per_rad;
                }
            }
            for a in 0..2 {
                r[a] += period_s * rate_of[a];
            }
            let ir = 6 * leg + ANKLE_ROLL;
            let ip = 6 * leg + ANKLE_PITCH;
            delta[ir] += r[0] * axis_sign(ir, 0);
            delta[ip] += r[1] * axis_sign(ip, 1);
        }

        // 4. Sag compensation: integral action on each servo's read-back.
        if let Some(prev) = self.last_plan_goal {
            for i in 0..12 {
                let err_units = f64::from(prev[i]) - f64::from(s.servos[i].position);
                let err_rad = robot.motor_sign[i] * err_units * robot.position_unit_rad[i];
                self.sag_rad[i] = (self.sag_rad[i] + period_s * g.sag_gain_per_s * err_rad)
                    .clamp(-g.max_correction_rad, g.max_correction_rad);
            }
        }
        self.last_plan_goal = Some(input.plan.goal_position);
        for i in 0..12 {
            delta[i] += self.sag_rad[i];
        }

        // Bounded, in servo units; the moving speed is the plan's plus what
        // the correction's change since the last period needs.
        let mut goal_position = [0u16; 12];
        let mut moving_speed = [0u16; 12];
        let mut correction = [0i32; 12];
        for i in 0..12 {
            let d = delta[i].clamp(-g.max_correction_rad, g.max_correction_rad);
            let goal = f64::from(input.plan.goal_position[i]) + robot.motor_sign[i] * d / robot.position_unit_rad[i];
            let units_per_speed_unit = robot.speed_unit_rad_per_s[i] / robot.position_unit_rad[i];
            let [lo, hi] = robot.goal_limits[i];
            goal_position[i] = goal.round().clamp(f64::from(lo), f64::from(hi)) as u16;
            correction[i] = i32::from(goal_position[i]) - i32::from(input.plan.goal_position[i]);
            let planned = input.plan.moving_speed[i];
            let changed = f64::from((correction[i] - self.last_correction[i]).unsigned_abs());
            moving_speed[i] = if planned == 0 {
                0
            } else {
                let extra = (changed / period_s / units_per_speed_unit).ceil();
                (f64::from(planned) + extra).min(1023.0) as u16
            };
        }
        self.last_correction = correction;
        Ok(ControlOutput {
            period: input.period,
            goal_position,
            moving_speed,
            estimate: Estimate { tilt_roll_rad: Some(tilt[0]), tilt_pitch_rad: Some(tilt[1]) },
            control_table: None,
            p_gain: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{ControlInput, PlannedCommand};
    use crate::sensors::SensorReading;
    use biped_model::{LegJoints, Robot, Side};
    use nalgebra::UnitQuaternion;

    const G: f64 = crate::GRAVITY_M_PER_S2;

    fn setup() -> (Robot, RobotInfo, ControlInput) {
        let robot = Robot::thesis();
        let plan = biped_gait::plan(&robot, &biped_gait::PlanConfig::thesis()).unwrap();
        let info = crate::engine::robot_info(&robot, &plan, &crate::SimConfig::default());
        let stream = crate::ServoStream::from_plan(&plan, None, &[crate::ServoUnits::DX; 12]).unwrap();
        let planned: PlannedCommand = crate::engine::planned_command(&robot, &plan, &stream.commands[0]);
        let input = ControlInput {
            period: 0,
            t_s: 0.0,
            sensors: SensorReading { accel_m_per_s2: [0.0, 0.0, G], ..SensorReading::default() },
            plan: planned,
        };
        (robot, info, input)
    }

    fn stabiliser(gains: StabiliserGains, info: &RobotInfo) -> Stabiliser {
        let mut s = Stabiliser::new(gains);
        s.start(info).unwrap();
        s
    }

    #[test]
    fn upright_and_at_rest_it_sends_the_plan_unchanged() {
        let (_, info, input) = setup();
        let gains = StabiliserGains { cop_damping_nm_s_per_rad: 1.0, ..StabiliserGains::default() };
        let out = stabiliser(gains, &info).command(&input).unwrap();
        assert_eq!(out.goal_position, input.plan.goal_position);
        assert_eq!(out.moving_speed, input.plan.moving_speed);
        assert_eq!(out.estimate.tilt_roll_rad, Some(0.0));
    }

    /// The sign of the attitude law, checked with the model's kinematics: the
    /// ankle corrections the stabiliser sends for a torso rolled (pitched) by
    /// `phi`, applied to the leg with its foot held flat on the ground, turn
    /// the torso back by `k phi`.
    #[test]
    fn the_ankle_correction_turns_the_torso_back_against_the_tilt() {
        let (robot, info, mut input) = setup();
        let phi = 0.05f64;
        for (axis, reading) in
            [(0usize, [0.0, G * phi.sin(), G * phi.cos()]), (1, [-G * phi.sin(), 0.0, G * phi.cos()])]
        {
            input.sensors.accel_m_per_s2 = reading;
            let k = 0.8;
            let gains = StabiliserGains { tilt_ankle: k, rate_ankle_s: 0.0, ..StabiliserGains::default() };
            let out = stabiliser(gains, &info).command(&input).unwrap();
            for (s, side) in Side::BOTH.into_iter().enumerate() {
                let leg = robot.leg(side);
                let q_of = |goals: &[u16; 12]| {
                    LegJoints::from_fn(|j, _| {
                        crate::servo::stream::joint_from_units(6 * s + j, f64::from(goals[6 * s + j]))
                    })
                };
                let before = leg.bbks_from_foot(&q_of(&input.plan.goal_position)).rotation;
                let after = leg.bbks_from_foot(&q_of(&out.goal_position)).rotation;
                // Foot fixed: the torso in the foot frame is the inverse; its change, in the torso frame.
                let turn: UnitQuaternion<f64> = before * after.inverse();
                let got = turn.scaled_axis()[axis];
                // Expected -k phi, to the goals' 0.29 deg (5 mrad) rounding.
                assert!(
                    (got + k * phi).abs() < 6e-3,
                    "axis {axis}, {side:?} leg: torso turned {got} rad, expected {}",
                    -k * phi
                );
            }
        }
    }

    #[test]
    fn with_zero_gains_it_is_the_open_loop_whatever_the_sensors_read() {
        let (_, info, mut input) = setup();
        let zero = StabiliserGains {
            tilt_ankle: 0.0,
            tilt_hip: 0.0,
            rate_ankle_s: 0.0,
            rate_hip_s: 0.0,
            cop_damping_nm_s_per_rad: 0.0,
            ..StabiliserGains::default()
        };
        let mut s = stabiliser(zero, &info);
        for period in 0..20u64 {
            input.period = period;
            input.t_s = period as f64 * 0.02;
            let x = period as f64;
            input.sensors.accel_m_per_s2 = [(0.3 * x).sin(), (0.7 * x).cos(), G];
            input.sensors.gyro_rad_per_s = [(1.1 * x).sin(), (0.5 * x).cos(), 0.2];
            let out = s.command(&input).unwrap();
            assert_eq!(out.goal_position, input.plan.goal_position);
            assert_eq!(out.moving_speed, input.plan.moving_speed);
        }
    }

    #[test]
    fn a_bad_gain_saturates_at_the_bound_and_the_joint_range() {
        let (_, info, mut input) = setup();
        input.sensors.accel_m_per_s2 = [3.0, 3.0, 9.0];
        input.sensors.gyro_rad_per_s = [50.0, -50.0, 0.0];
        let gains = StabiliserGains {
            tilt_ankle: 100.0,
            tilt_hip: -100.0,
            rate_ankle_s: 100.0,
            rate_hip_s: 100.0,
            ..StabiliserGains::default()
        };
        let mut s = stabiliser(gains, &info);
        for period in 0..5 {
            input.period = period;
            input.t_s = period as f64 * 0.02;
            let out = s.command(&input).unwrap();
            for i in 0..12 {
                let d = (i32::from(out.goal_position[i]) - i32::from(input.plan.goal_position[i])).abs();
                // 10 deg is 34.1 units; the rounding adds at most one.
                assert!(d <= 35, "joint {i}: {d} units from the plan");
                let [lo, hi] = info.goal_limits[i];
                assert!((lo..=hi).contains(&out.goal_position[i]));
                assert!(out.moving_speed[i] <= 1023);
            }
        }
    }

    #[test]
    fn the_moving_speed_covers_a_corrected_goal_in_one_period() {
        let (_, mut info, mut input) = setup();
        // A filter that follows the accelerometer at once, so the second period corrects in full.
        info.tilt_filter_s = 1e-6;
        let mut s = stabiliser(StabiliserGains { tilt_ankle: 1.0, ..StabiliserGains::default() }, &info);
        let first = s.command(&input).unwrap();
        input.period = 1;
        input.t_s = 0.02;
        let phi = 0.1f64;
        input.sensors.accel_m_per_s2 = [0.0, G * phi.sin(), G * phi.cos()];
        let out = s.command(&input).unwrap();
        let i = ANKLE_ROLL;
        let moved = f64::from((i32::from(out.goal_position[i]) - i32::from(first.goal_position[i])).unsigned_abs());
        assert!(moved > 0.0);
        let covered = f64::from(out.moving_speed[i]) * info.speed_unit_rad_per_s[i] / info.position_unit_rad[i] * 0.02;
        assert!(
            covered >= moved,
            "speed {} covers {covered} units in a period, the goal moved {moved}",
            out.moving_speed[i]
        );
    }
}
