//! What the host sends the twelve servos: a goal position and a moving speed
//! per servo, every command period ([`ServoStream`]). The same stream is what
//! `biped plan --export-servo` writes and what `biped simulate` sends the
//! simulated servos by default, so a replayed export and a simulated plan are
//! the same experiment.
//!
//! **From a plan** ([`ServoStream::from_plan`]): at each send time `t_i` (the
//! plan's samples, or every `command_period_s`), each servo gets as its goal
//! the position the plan has at the *next* send time `t_i + period`, rounded
//! to whole units, and the moving speed that takes it there in one period,
//! `|delta| / period` in units of [`SPEED_UNIT_RAD_S`] (at least 1: 0 would
//! mean "no speed control"). The last command holds the plan's last pose.
//! Before the first command the servos hold the plan's first pose.
//!
//! Positions and speeds are in each servo's own units ([`ServoUnits`]: a
//! DX-117's 1023 over 300 deg and 0.111 rpm, an MX's 4096 counts a turn and
//! 0.114 rpm, an X's 4096 and 0.229 rpm), the joint's zero at the middle
//! (512, 2048): `units = middle + sigma q / unit`, with 5.1.4's sign sigma
//! between joint and motor angle ([`motor_sign`]; on the thesis robot this is
//! 5.1.4's `chi = 150 deg + sigma delta`, [`biped_model::thesis::motor_from_joint`]).
//! A robot other than the thesis's is mounted the same way: the sign of
//! 5.1.4, the zero pose at the middle.
//!
//! **CSV** ([`ServoStream::write_csv`], [`ServoStream::read_csv`]): one row per
//! send time and servo, `t_ms, servo_id, joint, chi_deg, goal_position,
//! moving_speed` (`chi_deg` is the goal's exact motor angle from position 0
//! before rounding, for people; the reader needs `t_ms`, `servo_id`,
//! `goal_position` and `moving_speed` only).

use std::path::Path;

use biped_gait::Plan;
use biped_model::{Robot, Side, thesis};

use crate::SimError;
use crate::servo::ServoUnits;
use crate::trajectory::JointTrajectory;

/// One send time: a goal and a moving speed for each of the twelve servos
/// (left leg then right, thesis order).
#[derive(Clone, Debug, PartialEq)]
pub struct ServoCommand {
    /// Send time (walk time, s).
    pub t_s: f64,
    /// Goal positions (each servo's units, 0..=its maximum).
    pub goal_units: [u16; 12],
    /// Moving speeds (each servo's speed units, 0..=1023; 0 = no limit).
    pub moving_speed: [u16; 12],
    /// The goals' exact motor angles before rounding (rad), for the CSV.
    pub goal_chi_rad: [f64; 12],
}

/// A stream of servo commands, send times strictly increasing.
#[derive(Clone, Debug, PartialEq)]
pub struct ServoStream {
    /// The commands in send order.
    pub commands: Vec<ServoCommand>,
}

/// The servo IDs of the export by default: 1..=12, left hip roll first.
pub const DEFAULT_SERVO_IDS: [u8; 12] = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12];

fn side_of(i: usize) -> (Side, usize) {
    if i < 6 { (Side::Left, i) } else { (Side::Right, i - 6) }
}

/// The servo model's internal position (units of 0.293 deg about 512, the
/// DX-117's own, unrounded) of joint `i` (0..12) at angle `q_rad`.
pub fn units_from_joint(i: usize, q_rad: f64) -> f64 {
    ServoUnits::DX.position(motor_sign(i), q_rad)
}

/// Joint angle (rad) of joint `i` at an internal position ([`units_from_joint`]).
pub fn joint_from_units(i: usize, units: f64) -> f64 {
    ServoUnits::DX.joint_rad(motor_sign(i), units)
}

/// The sign between joint and motor angle of joint `i` (5.1.4's sigma):
/// a motor torque `tau` is a joint torque `sigma tau`.
pub fn motor_sign(i: usize) -> f64 {
    let (side, k) = side_of(i);
    thesis::motor_sign(side, k)
}

impl ServoStream {
    /// The stream a host sends to replay `plan` (see the module docs) to
    /// servos of `units`, a command every `period_s` (`None` = at every plan
    /// sample). An error if a goal falls outside a servo's range.
    pub fn from_plan(plan: &Plan, period_s: Option<f64>, units: &[ServoUnits; 12]) -> Result<Self, SimError> {
        let traj = JointTrajectory::from_plan(plan)?;
        let times: Vec<f64> = match period_s {
            None => plan.samples.iter().map(|s| s.t_s).collect(),
            Some(p) => {
                let n = ((traj.end_s() - traj.start_s()) / p + 1e-9).floor() as usize;
                (0..=n).map(|k| traj.start_s() + k as f64 * p).collect()
            }
        };
        let mut commands = Vec::with_capacity(times.len());
        for (c, &t) in times.iter().enumerate() {
            let next_t = times.get(c + 1).copied();
            let (q_now, _) = traj.at(t);
            let (q_goal, _) = traj.at(next_t.unwrap_or(t));
            let mut goal_units = [0u16; 12];
            let mut moving_speed = [0u16; 12];
            let mut goal_chi_rad = [0.0; 12];
            for i in 0..12 {
                let u = &units[i];
                let position = u.position(motor_sign(i), q_goal[i]);
                let max = f64::from(u.position_max);
                if !(0.0..=max).contains(&position) {
                    return Err(SimError::InvalidServoStream {
                        file: "plan".into(),
                        line: 0,
                        reason: format!(
                            "joint {i} at t = {t} s needs motor angle {:.2} deg, outside the servo's 0..{:.1} deg \
                             (positions 0..={}, the zero pose at {})",
                            u.motor_rad(position).to_degrees(),
                            u.motor_rad(max).to_degrees(),
                            u.position_max,
                            u.position_middle
                        ),
                    });
                }
                goal_chi_rad[i] = u.motor_rad(position);
                goal_units[i] = position.round().clamp(0.0, max) as u16;
                let speed_rad_s = match next_t {
                    Some(nt) => (q_goal[i] - q_now[i]).abs() / (nt - t),
                    None => 0.0,
                };
                moving_speed[i] = (speed_rad_s / u.speed_unit_rad_s).round().clamp(1.0, 1023.0) as u16;
            }
            commands.push(ServoCommand { t_s: t, goal_units, moving_speed, goal_chi_rad });
        }
        Ok(Self { commands })
    }

    /// Writes the stream as CSV (see the module docs), servo `i` named by
    /// `ids[i]` and the robot's joint names; written to a temporary file and
    /// renamed, so a kill leaves either the old file or the whole new one.
    pub fn write_csv(&self, robot: &Robot, ids: &[u8; 12], path: &Path) -> Result<(), SimError> {
        let io = |e: &dyn std::fmt::Display| SimError::Io { path: path.display().to_string(), message: e.to_string() };
        let names: Vec<&str> =
            Side::BOTH.iter().flat_map(|&s| robot.leg(s).joints.iter().map(|j| j.name.as_str())).collect();
        let tmp = path.with_extension("csv.tmp");
        {
            let mut w = csv::Writer::from_path(&tmp).map_err(|e| io(&e))?;
            w.write_record(["t_ms", "servo_id", "joint", "chi_deg", "goal_position", "moving_speed"])
                .map_err(|e| io(&e))?;
            for c in &self.commands {
                for i in 0..12 {
                    w.write_record([
                        format!("{}", (c.t_s * 1e3).round()),
                        ids[i].to_string(),
                        names[i].to_string(),
                        format!("{:.4}", c.goal_chi_rad[i].to_degrees()),
                        c.goal_units[i].to_string(),
                        c.moving_speed[i].to_string(),
                    ])
                    .map_err(|e| io(&e))?;
                }
            }
            w.flush().map_err(|e| io(&e))?;
            w.into_inner().map_err(|e| io(&e))?.sync_all().map_err(|e| io(&e))?;
        }
        std::fs::rename(&tmp, path).map_err(|e| io(&e))
    }

    /// Reads a stream written by [`Self::write_csv`], hand-edited or logged
    /// from the robot, for servos of `units`: rows grouped by `t_ms`
    /// (strictly increasing), each group with exactly one row per servo of
    /// `ids`. Errors name the line, the column and the value.
    pub fn read_csv(path: &Path, ids: &[u8; 12], units: &[ServoUnits; 12]) -> Result<Self, SimError> {
        let file = path.display().to_string();
        let bad = |line: u64, reason: String| SimError::InvalidServoStream { file: file.clone(), line, reason };
        let mut r = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| bad(0, format!("cannot read: {e}")))?;
        let headers = r.headers().map_err(|e| bad(1, format!("bad header: {e}")))?.clone();
        let col = |name: &str| {
            headers.iter().position(|h| h == name).ok_or_else(|| bad(1, format!("no column `{name}` in the header")))
        };
        let (c_t, c_id, c_goal, c_speed) =
            (col("t_ms")?, col("servo_id")?, col("goal_position")?, col("moving_speed")?);
        let mut commands: Vec<ServoCommand> = Vec::new();
        let mut seen = [false; 12];
        let mut group_line = 0;
        let finish = |c: &ServoCommand, seen: &[bool; 12], line: u64| -> Result<(), SimError> {
            if let Some(i) = seen.iter().position(|s| !s) {
                return Err(bad(
                    line,
                    format!("t_ms = {} has no row for servo_id {} (every send time needs all 12)", c.t_s * 1e3, ids[i]),
                ));
            }
            Ok(())
        };
        for (n, rec) in r.records().enumerate() {
            let line = n as u64 + 2;
            let rec = rec.map_err(|e| bad(line, format!("unreadable row: {e}")))?;
            let field = |c: usize, name: &str| -> Result<&str, SimError> {
                rec.get(c).ok_or_else(|| bad(line, format!("column `{name}` is missing")))
            };
            let t_ms: f64 = field(c_t, "t_ms")?
                .parse()
                .map_err(|_| bad(line, format!("t_ms = `{}` is not a number", rec.get(c_t).unwrap_or(""))))?;
            if !t_ms.is_finite() || t_ms.abs() > 1e9 {
                return Err(bad(line, format!("t_ms = {t_ms}: expected a finite time in ms")));
            }
            let id_text = field(c_id, "servo_id")?;
            let id: u8 =
                id_text.parse().map_err(|_| bad(line, format!("servo_id = `{id_text}`: expected an id 0..=253")))?;
            let Some(i) = ids.iter().position(|&x| x == id) else {
                return Err(bad(line, format!("servo_id = {id} is not one of the robot's servo ids {ids:?}")));
            };
            let goal_text = field(c_goal, "goal_position")?;
            let max = units[i].position_max;
            let goal: u16 = goal_text.parse().ok().filter(|g| *g <= max).ok_or_else(|| {
                bad(line, format!("goal_position = `{goal_text}`: expected 0..={max} (servo_id {id}'s positions)"))
            })?;
            let speed_text = field(c_speed, "moving_speed")?;
            let speed: u16 = speed_text
                .parse()
                .ok()
                .filter(|s| *s <= 1023)
                .ok_or_else(|| bad(line, format!("moving_speed = `{speed_text}`: expected 0..=1023")))?;
            let t_s = t_ms * 1e-3;
            let new_group = commands.last().is_none_or(|c| c.t_s != t_s);
            if new_group {
                if let Some(last) = commands.last() {
                    finish(last, &seen, group_line)?;
                    if t_s <= last.t_s {
                        return Err(bad(
                            line,
                            format!("t_ms = {t_ms} is not after the previous send time {}", last.t_s * 1e3),
                        ));
                    }
                }
                seen = [false; 12];
                group_line = line;
                commands.push(ServoCommand {
                    t_s,
                    goal_units: [0; 12],
                    moving_speed: [0; 12],
                    goal_chi_rad: [0.0; 12],
                });
            }
            let c = commands.last_mut().expect("pushed above");
            if seen[i] {
                return Err(bad(line, format!("servo_id {id} appears twice at t_ms = {t_ms}")));
            }
            seen[i] = true;
            c.goal_units[i] = goal;
            c.moving_speed[i] = speed;
            c.goal_chi_rad[i] = units[i].motor_rad(f64::from(goal));
        }
        match commands.last() {
            None => return Err(bad(0, "no commands".into())),
            Some(last) => finish(last, &seen, group_line)?,
        }
        Ok(Self { commands })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use biped_gait::{PlanConfig, plan};

    #[test]
    fn units_and_joint_angles_invert_and_the_zero_pose_is_512() {
        for i in 0..12 {
            assert!((units_from_joint(i, 0.0) - 512.0).abs() < 1e-12);
            for q in [-0.7, -0.1, 0.0, 0.3, 1.2] {
                assert!((joint_from_units(i, units_from_joint(i, q)) - q).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn the_dx_positions_are_5_1_4s_motor_angles() {
        // Independent of ServoUnits: 5.1.4's chi = 150 deg + sigma delta, 150
        // deg at 512, 1023 units over 300 deg.
        for (i, (side, k)) in (0..12).map(|i| (i, side_of(i))) {
            for q in [-0.7, 0.0, 0.4] {
                let chi = thesis::motor_from_joint(side, k, q);
                let want = 512.0 + (chi - 150f64.to_radians()) / (300f64.to_radians() / 1023.0);
                assert!((units_from_joint(i, q) - want).abs() < 1e-9, "joint {i} at {q} rad");
                assert!((ServoUnits::DX.motor_rad(want) - chi).abs() < 1e-12, "the CSV's chi is 5.1.4's");
            }
        }
    }

    #[test]
    fn an_mx_stream_commands_the_same_angles_in_its_own_finer_units() {
        let p = plan(&Robot::thesis(), &PlanConfig::thesis()).unwrap();
        let dx = ServoStream::from_plan(&p, None, &[ServoUnits::DX; 12]).unwrap();
        let mx = ServoStream::from_plan(&p, None, &[ServoUnits::MX; 12]).unwrap();
        let u = ServoUnits::MX;
        for ((a, b), next) in dx.commands.iter().zip(&mx.commands).zip(p.samples.iter().skip(1)) {
            for i in 0..12 {
                let q = if i < 6 { next.legs[0].q[i] } else { next.legs[1].q[i - 6] };
                // Each within half of its own unit of the planned angle.
                let mx_err = (u.joint_rad(motor_sign(i), f64::from(b.goal_units[i])) - q).abs();
                assert!(mx_err <= 0.5 * u.position_unit_rad + 1e-12, "joint {i}: {mx_err} rad");
                let dx_err = (joint_from_units(i, f64::from(a.goal_units[i])) - q).abs();
                assert!(dx_err <= 0.5 * ServoUnits::DX.position_unit_rad + 1e-12);
                // The same speed in rad/s, in units 0.111 / 0.114 rpm apart.
                let (va, vb) = (f64::from(a.moving_speed[i]) * 0.111, f64::from(b.moving_speed[i]) * 0.114);
                assert!((va - vb).abs() <= 0.5 * 0.114 + 0.5 * 0.111 + 1e-9, "joint {i}: {va} vs {vb} rpm");
            }
        }
        // The zero pose is at the middle of each: 2048 on an MX.
        assert!((u.position(-1.0, 0.0) - 2048.0).abs() < 1e-12);
    }

    #[test]
    fn a_plan_stream_reaches_each_next_sample_in_one_period() {
        let p = plan(&Robot::thesis(), &PlanConfig::thesis()).unwrap();
        let s = ServoStream::from_plan(&p, None, &[ServoUnits::DX; 12]).unwrap();
        assert_eq!(s.commands.len(), p.samples.len());
        for (c, next) in s.commands.iter().zip(p.samples.iter().skip(1)) {
            for i in 0..12 {
                let q = if i < 6 { next.legs[0].q[i] } else { next.legs[1].q[i - 6] };
                // The goal is the next sample's position, within half a unit.
                assert!((f64::from(c.goal_units[i]) - units_from_joint(i, q)).abs() <= 0.5 + 1e-9);
                assert!(c.moving_speed[i] >= 1);
            }
        }
    }

    #[test]
    fn csv_round_trip_and_errors_name_the_line() {
        let p = plan(&Robot::thesis(), &PlanConfig::thesis()).unwrap();
        let s = ServoStream::from_plan(&p, None, &[ServoUnits::DX; 12]).unwrap();
        let dir = std::env::temp_dir().join(format!("biped-servo-stream-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("servo.csv");
        s.write_csv(&Robot::thesis(), &DEFAULT_SERVO_IDS, &path).unwrap();
        let back = ServoStream::read_csv(&path, &DEFAULT_SERVO_IDS, &[ServoUnits::DX; 12]).unwrap();
        assert_eq!(back.commands.len(), s.commands.len());
        for (a, b) in back.commands.iter().zip(&s.commands) {
            assert_eq!(a.goal_units, b.goal_units);
            assert_eq!(a.moving_speed, b.moving_speed);
            assert!((a.t_s - b.t_s).abs() < 1e-9);
        }
        // A hand edit gone wrong: a goal out of range on line 5.
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let mut cols: Vec<String> = lines[4].split(',').map(String::from).collect();
        cols[4] = "2000".into();
        lines[4] = cols.join(",");
        std::fs::write(&path, lines.join("\n")).unwrap();
        let err = ServoStream::read_csv(&path, &DEFAULT_SERVO_IDS, &[ServoUnits::DX; 12]).unwrap_err().to_string();
        assert!(err.contains("line 5") && err.contains("goal_position") && err.contains("2000"), "{err}");
        // A missing servo at the last send time.
        lines[4] = text.lines().nth(4).unwrap().to_string();
        lines.pop();
        std::fs::write(&path, lines.join("\n")).unwrap();
        let err = ServoStream::read_csv(&path, &DEFAULT_SERVO_IDS, &[ServoUnits::DX; 12]).unwrap_err().to_string();
        assert!(err.contains("servo_id 12"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
