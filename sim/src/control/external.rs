//! The owner's controller: a child process in lock-step with the simulation,
//! one JSON object per line each way (`docs/controller-protocol.md`).
//!
//! * Before the first period the simulation sends `{"type": "hello",
//!   "protocol": 2, "robot": RobotInfo}`; no reply is expected.
//! * Every period it sends `{"type": "period", ...ControlInput}` and waits for
//!   one line back: `{"period": k, "goal_position": [12 ints],
//!   "moving_speed": [12 ints], "estimate": {...}?}`.
//! * At the end it sends `{"type": "end"}` and closes the pipe.
//!
//! A reply that is late (more than the timeout, wall clock), not JSON, for
//! another period, with a wrong number of servos, a goal outside the servo's
//! positions (`position_max` of the hello's robot: 1023 on a DX-117, 4095 on
//! an MX or X) or a speed outside 0..=1023, or a controller that exits, ends the run with [`SimError::Controller`],
//! naming the period and the field. The child's stderr is the simulation's.

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::Duration;

use super::{ControlInput, ControlOutput, Controller, Estimate, RobotInfo};
use crate::SimError;

/// The protocol's version, in the hello message. 2: positions and speeds in
/// each servo's own units, the robot's `position_unit_rad`,
/// `speed_unit_rad_per_s` per joint with `position_middle`, `position_max`
/// and `servo_models` (1: a DX-117's, one scalar each).
pub const PROTOCOL_VERSION: u32 = 2;

/// A running external controller.
pub struct External {
    command: String,
    child: Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<std::io::Result<String>>,
    timeout: Duration,
    /// Each servo's largest goal position (from [`Controller::start`]).
    goal_max: [u16; 12],
}

impl External {
    /// Starts `command` with `sh -c`.
    pub fn spawn(command: &str, timeout: Duration) -> Result<Self, SimError> {
        let mut child = Command::new("sh")
            .arg("-c")
            .arg(command)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| SimError::Controller {
                period: 0,
                t_s: f64::NAN,
                field: "command".into(),
                reason: format!("cannot start `{command}`: {e}"),
            })?;
        let stdin = child.stdin.take();
        let stdout = child.stdout.take().expect("stdout was piped");
        let (tx, lines) = channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines() {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        Ok(Self { command: command.to_string(), child, stdin, lines, timeout, goal_max: [1023; 12] })
    }

    fn send(&mut self, period: u64, t_s: f64, json: &serde_json::Value) -> Result<(), SimError> {
        let gone = |e: String| SimError::Controller { period, t_s, field: "stdin".into(), reason: e };
        let stdin = self.stdin.as_mut().ok_or_else(|| gone("the pipe is closed".into()))?;
        let mut line = serde_json::to_string(json).map_err(|e| gone(e.to_string()))?;
        line.push('\n');
        stdin
            .write_all(line.as_bytes())
            .and_then(|()| stdin.flush())
            .map_err(|e| gone(format!("the controller stopped reading ({e}){}", self.exit_note())))
    }

    fn exit_note(&mut self) -> String {
        match self.child.try_wait() {
            Ok(Some(status)) => format!("; it exited with {status}"),
            _ => String::new(),
        }
    }
}

/// Parses and checks one reply line for `period`, the goals of servo `i` in
/// `0..=goal_max[i]`, the speeds in 0..=1023.
pub fn parse_reply(line: &str, period: u64, t_s: f64, goal_max: &[u16; 12]) -> Result<ControlOutput, SimError> {
    let err = |field: &str, reason: String| SimError::Controller { period, t_s, field: field.into(), reason };
    let v: serde_json::Value =
        serde_json::from_str(line).map_err(|e| err("reply", format!("not a JSON object ({e}): {line:.200}")))?;
    let obj = v.as_object().ok_or_else(|| err("reply", format!("not a JSON object: {line:.200}")))?;
    match obj.get("period").and_then(serde_json::Value::as_u64) {
        Some(p) if p == period => {}
        Some(p) => return Err(err("period", format!("answers period {p}, expected {period}"))),
        None => return Err(err("period", "missing or not a non-negative integer".into())),
    }
    let servos = |field: &str, max: &[u16; 12]| -> Result<[u16; 12], SimError> {
        let a = obj
            .get(field)
            .and_then(serde_json::Value::as_array)
            .ok_or_else(|| err(field, "missing or not an array".into()))?;
        if a.len() != 12 {
            return Err(err(field, format!("{} values, expected 12 (one per servo)", a.len())));
        }
        let mut out = [0u16; 12];
        for (i, x) in a.iter().enumerate() {
            out[i] = match x.as_u64() {
                Some(u) if u <= u64::from(max[i]) => u as u16,
                _ => {
                    return Err(err(&format!("{field}[{i}]"), format!("{x}: expected an integer in 0..={}", max[i])));
                }
            };
        }
        Ok(out)
    };
    let goal_position = servos("goal_position", goal_max)?;
    let moving_speed = servos("moving_speed", &[1023; 12])?;
    let estimate = match obj.get("estimate") {
        None | Some(serde_json::Value::Null) => Estimate::default(),
        Some(e) => serde_json::from_value(e.clone()).map_err(|e| err("estimate", e.to_string()))?,
    };
    for (name, v) in
        [("estimate.tilt_roll_rad", estimate.tilt_roll_rad), ("estimate.tilt_pitch_rad", estimate.tilt_pitch_rad)]
    {
        if v.is_some_and(|x| !x.is_finite()) {
            return Err(err(name, "not a finite number".into()));
        }
    }
    Ok(ControlOutput { period, goal_position, moving_speed, estimate, control_table: None, p_gain: None })
}

impl Controller for External {
    fn start(&mut self, robot: &RobotInfo) -> Result<(), SimError> {
        self.goal_max = robot.position_max;
        let hello = serde_json::json!({ "type": "hello", "protocol": PROTOCOL_VERSION, "robot": robot });
        self.send(0, f64::NAN, &hello)
    }

    fn command(&mut self, input: &ControlInput) -> Result<ControlOutput, SimError> {
        let (period, t_s) = (input.period, input.t_s);
        let mut msg = serde_json::to_value(input).map_err(|e| SimError::Controller {
            period,
            t_s,
            field: "input".into(),
            reason: e.to_string(),
        })?;
        msg.as_object_mut().expect("an object").insert("type".into(), "period".into());
        self.send(period, t_s, &msg)?;
        let line = match self.lines.recv_timeout(self.timeout) {
            Ok(Ok(line)) => line,
            Ok(Err(e)) => {
                return Err(SimError::Controller { period, t_s, field: "stdout".into(), reason: e.to_string() });
            }
            Err(RecvTimeoutError::Timeout) => {
                return Err(SimError::Controller {
                    period,
                    t_s,
                    field: "reply".into(),
                    reason: format!(
                        "no reply within {:.0} ms (controller.timeout_ms)",
                        self.timeout.as_secs_f64() * 1e3
                    ),
                });
            }
            Err(RecvTimeoutError::Disconnected) => {
                // Give the child a moment to be reaped so its status can be named.
                std::thread::sleep(Duration::from_millis(20));
                let note = self.exit_note();
                return Err(SimError::Controller {
                    period,
                    t_s,
                    field: "reply".into(),
                    reason: format!("`{}` closed its output before replying{note}", self.command),
                });
            }
        };
        parse_reply(&line, period, t_s, &self.goal_max)
    }

    fn finish(&mut self) {
        if let Some(mut stdin) = self.stdin.take() {
            let _ = stdin.write_all(b"{\"type\": \"end\"}\n");
        }
        // Closed pipe: a well-behaved controller exits; give it a second.
        for _ in 0..50 {
            if matches!(self.child.try_wait(), Ok(Some(_))) {
                return;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for External {
    fn drop(&mut self) {
        if matches!(self.child.try_wait(), Ok(None)) {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok_line() -> String {
        format!("{{\"period\": 3, \"goal_position\": {:?}, \"moving_speed\": {:?}}}", [512u16; 12], [10u16; 12])
    }

    #[test]
    fn a_well_formed_reply_is_read() {
        let r = parse_reply(&ok_line(), 3, 0.06, &[1023; 12]).unwrap();
        assert_eq!(r.goal_position, [512; 12]);
        assert_eq!(r.estimate, Estimate::default());
        // An MX's goal of 4000 is in range there, not on a DX-117.
        let mx = ok_line().replace("[512, 512,", "[4000, 512,");
        assert_eq!(parse_reply(&mx, 3, 0.06, &[4095; 12]).unwrap().goal_position[0], 4000);
        match parse_reply(&mx, 3, 0.06, &[1023; 12]) {
            Err(SimError::Controller { field, reason, .. }) => {
                assert!(field == "goal_position[0]" && reason.contains("0..=1023"), "{field}: {reason}")
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn every_malformed_reply_names_the_period_and_the_field() {
        let twelve = "[1,2,3,4,5,6,7,8,9,10,11,12]";
        let cases = [
            ("not json".to_string(), "reply"),
            ("[1, 2]".to_string(), "reply"),
            (ok_line().replace("\"period\": 3", "\"period\": 2"), "period"),
            (ok_line().replace("\"period\": 3,", ""), "period"),
            (ok_line().replace("\"period\": 3", "\"period\": -3"), "period"),
            (format!("{{\"period\": 3, \"moving_speed\": {twelve}}}"), "goal_position"),
            (format!("{{\"period\": 3, \"goal_position\": [1,2,3], \"moving_speed\": {twelve}}}"), "goal_position"),
            (
                format!(
                    "{{\"period\": 3, \"goal_position\": {}, \"moving_speed\": {twelve}}}",
                    twelve.replace("12]", "1024]")
                ),
                "goal_position[11]",
            ),
            (
                format!(
                    "{{\"period\": 3, \"goal_position\": {}, \"moving_speed\": {twelve}}}",
                    twelve.replace("[1,", "[-1,")
                ),
                "goal_position[0]",
            ),
            (
                format!(
                    "{{\"period\": 3, \"goal_position\": {}, \"moving_speed\": {twelve}}}",
                    twelve.replace("[1,", "[1.5,")
                ),
                "goal_position[0]",
            ),
            (format!("{{\"period\": 3, \"goal_position\": {twelve}, \"moving_speed\": \"fast\"}}"), "moving_speed"),
            (
                format!(
                    "{{\"period\": 3, \"goal_position\": {twelve}, \"moving_speed\": {twelve}, \"estimate\": {{\"tilt_roll_rad\": \"x\"}}}}"
                ),
                "estimate",
            ),
        ];
        for (line, field) in cases {
            match parse_reply(&line, 3, 0.06, &[1023; 12]) {
                Err(SimError::Controller { period: 3, field: f, .. }) => assert_eq!(f, field, "{line}"),
                other => panic!("{line}: {other:?}"),
            }
        }
    }
}
