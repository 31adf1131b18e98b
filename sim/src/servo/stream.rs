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
//! Positions are motor positions: `units = 512 + (chi - 150 deg) / 0.293 deg`
//! with the motor angle `chi` of the joint angle by 5.1.4
//! ([`biped_model::thesis::motor_from_joint`]).
//!
//! **CSV** ([`ServoStream::write_csv`], [`ServoStream::read_csv`]): one row per
//! send time and servo, `t_ms, servo_id, joint, chi_deg, goal_position,
//! moving_speed` (`chi_deg` is the goal's exact motor angle before rounding,
//! for people; the reader needs `t_ms`, `servo_id`, `goal_position` and
//! `moving_speed` only).

use std::path::Path;

use biped_gait::Plan;
use biped_model::{Robot, Side, thesis};

use crate::SimError;
use crate::servo::{POSITION_MIDDLE_UNITS, POSITION_UNIT_RAD, SPEED_UNIT_RAD_S};
use crate::trajectory::JointTrajectory;

/// One send time: a goal and a moving speed for each of the twelve servos
/// (left leg then right, thesis order).
#[derive(Clone, Debug, PartialEq)]
pub struct ServoCommand {
    /// Send time (walk time, s).
    pub t_s: f64,
    /// Goal positions (units, 0..=1023).
    pub goal_units: [u16; 12],
    /// Moving speeds (units of about 0.111 rpm, 0..=1023; 0 = no limit).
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

/// Servo position (units, unrounded) of joint `i` (0..12) at angle `q_rad`.
pub fn units_from_joint(i: usize, q_rad: f64) -> f64 {
    let (side, k) = side_of(i);
    let chi = thesis::motor_from_joint(side, k, q_rad);
    POSITION_MIDDLE_UNITS + (chi - thesis::MOTOR_MIDDLE) / POSITION_UNIT_RAD
}

/// Joint angle (rad) of joint `i` at a servo position (units).
pub fn joint_from_units(i: usize, units: f64) -> f64 {
    let (side, k) = side_of(i);
    let chi = thesis::MOTOR_MIDDLE + (units - POSITION_MIDDLE_UNITS) * POSITION_UNIT_RAD;
    thesis::joint_from_motor(side, k, chi)
}

/// The sign between joint and motor angle of joint `i` (5.1.4's sigma):
/// a motor torque `tau` is a joint torque `sigma tau`.
pub fn motor_sign(i: usize) -> f64 {
    let (side, k) = side_of(i);
    thesis::motor_sign(side, k)
}

impl ServoStream {
    /// The stream a host sends to replay `plan` (see the module docs), a
    /// command every `period_s` (`None` = at every plan sample). An error if a
    /// goal falls outside the servo's 0..300 deg.
    pub fn from_plan(plan: &Plan, period_s: Option<f64>) -> Result<Self, SimError> {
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
                let (side, k) = side_of(i);
                let chi = thesis::motor_from_joint(side, k, q_goal[i]);
                if !(0.0..=thesis::MOTOR_RANGE).contains(&chi) {
                    return Err(SimError::InvalidServoStream {
                        file: "plan".into(),
                        line: 0,
                        reason: format!(
                            "joint {i} at t = {t} s needs motor angle {:.2} deg, outside the DX-117's 0..300 deg",
                            chi.to_degrees()
                        ),
                    });
                }
                goal_chi_rad[i] = chi;
                goal_units[i] = units_from_joint(i, q_goal[i]).round().clamp(0.0, 1023.0) as u16;
                let speed_rad_s = match next_t {
                    Some(nt) => (q_goal[i] - q_now[i]).abs() / (nt - t),
                    None => 0.0,
                };
                moving_speed[i] = (speed_rad_s / SPEED_UNIT_RAD_S).round().clamp(1.0, 1023.0) as u16;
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
    /// from the robot: rows grouped by `t_ms` (strictly increasing), each
    /// group with exactly one row per servo of `ids`. Errors name the line,
    /// the column and the value.
    pub fn read_csv(path: &Path, ids: &[u8; 12]) -> Result<Self, SimError> {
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
            let goal: u16 = goal_text
                .parse()
                .ok()
                .filter(|g| *g <= 1023)
                .ok_or_else(|| bad(line, format!("goal_position = `{goal_text}`: expected 0..=1023")))?;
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
            c.goal_chi_rad[i] = thesis::MOTOR_MIDDLE + (f64::from(goal) - POSITION_MIDDLE_UNITS) * POSITION_UNIT_RAD;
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
    fn a_plan_stream_reaches_each_next_sample_in_one_period() {
        let p = plan(&Robot::thesis(), &PlanConfig::thesis()).unwrap();
        let s = ServoStream::from_plan(&p, None).unwrap();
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
        let s = ServoStream::from_plan(&p, None).unwrap();
        let dir = std::env::temp_dir().join(format!("biped-servo-stream-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("servo.csv");
        s.write_csv(&Robot::thesis(), &DEFAULT_SERVO_IDS, &path).unwrap();
        let back = ServoStream::read_csv(&path, &DEFAULT_SERVO_IDS).unwrap();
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
        let err = ServoStream::read_csv(&path, &DEFAULT_SERVO_IDS).unwrap_err().to_string();
        assert!(err.contains("line 5") && err.contains("goal_position") && err.contains("2000"), "{err}");
        // A missing servo at the last send time.
        lines[4] = text.lines().nth(4).unwrap().to_string();
        lines.pop();
        std::fs::write(&path, lines.join("\n")).unwrap();
        let err = ServoStream::read_csv(&path, &DEFAULT_SERVO_IDS).unwrap_err().to_string();
        assert!(err.contains("servo_id 12"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
