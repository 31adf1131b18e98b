//! The owner's host program over a virtual Dynamixel bus (issue 28): the
//! simulated servos answer on a pseudo-terminal (`biped-bus`) as the real
//! DX-117s would, and what the host writes is what the servos do.
//!
//! **Lock-step** (the only clock so far): the host's k-th SYNC_WRITE is the
//! command of the k-th command period, however fast or slow the host and the
//! simulation are, so the same host script gives the same run twice. A
//! server thread answers the bus at all times (during the settle too, as
//! powered servos do); each SYNC_WRITE's goals, speeds and control tables are
//! queued, and the simulation takes one per period, waiting for it when the
//! host is behind. Reads between two SYNC_WRITEs answer from the tables as of
//! the last period the simulation reached (present position, speed and load
//! from the sensors then, [`crate::sensors::ServoReading`]), which may be
//! behind a fast host: an open-loop host is exact, a host that reacts to what
//! it reads is deterministic only if it waits for the simulation (the
//! real-time clock, `--clock real`, is not built yet).
//!
//! What acts on the simulated servo, at the period's SYNC_WRITE:
//! * goal position and moving speed (whatever instruction wrote them), as the
//!   command stream does, with the bus latency;
//! * the compliance margins and slopes, the punch and the torque limit
//!   (each joint's [`ControlTable`]), at once.
//!
//! Stored but not simulated (written and read back like any register): the
//! ID, baud rate, return delay, angle limits, temperature and voltage limits,
//! alarms, LED, lock, and torque enable (the simulated servos are always
//! powered: a host that never enables torque still drives them; said in the
//! run's `bus.log` at the first period).
//!
//! A host that sends no SYNC_WRITE for `timeout` (wall clock) ends the run
//! with [`SimError::Controller`] naming the period, as a late external
//! controller does. Every frame in and out is logged with its wall and
//! simulation time (`bus.log`, flushed per period).

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use biped_bus::{Bus, Event, Frame, Parser, Port};

use super::{ControlInput, ControlOutput, Controller, Estimate, RobotInfo};
use crate::SimError;
use crate::servo::ControlTable;

/// What one SYNC_WRITE commands: per joint goal, speed and control table.
type Command = ([u16; 12], [u16; 12], [ControlTable; 12]);

/// A bus controller: the server thread, the queue of SYNC_WRITEs, the tables.
pub struct BusController {
    bus: Arc<Mutex<Bus>>,
    /// The simulation time of the last period, for the log (f64 bits).
    t_s: Arc<AtomicU64>,
    commands: Receiver<Result<Command, String>>,
    stop: Arc<AtomicBool>,
    server: Option<std::thread::JoinHandle<()>>,
    /// Servo ID of each joint (left leg then right, thesis order).
    ids: [u8; 12],
    timeout: Duration,
    device: PathBuf,
}

fn err(period: u64, t_s: f64, field: &str, reason: impl Into<String>) -> SimError {
    SimError::Controller { period, t_s, field: field.into(), reason: reason.into() }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02X}")).collect::<Vec<_>>().join(" ")
}

/// The command the tables hold now (after a SYNC_WRITE), or why not.
fn snapshot(bus: &Bus, ids: &[u8; 12]) -> Result<Command, String> {
    let mut c: Command = ([0; 12], [0; 12], [ControlTable::FACTORY; 12]);
    for (j, id) in ids.iter().enumerate() {
        let Some(s) = bus.servo(*id) else {
            return Err(format!("no servo answers as ID {id} any more (joint {j}): its ID was changed or reset"));
        };
        let v = |name: &str| s.memory.value(name).unwrap_or(0);
        c.0[j] = v("goal_position");
        c.1[j] = v("moving_speed");
        c.2[j] = ControlTable {
            cw_margin: v("cw_compliance_margin") as u8,
            ccw_margin: v("ccw_compliance_margin") as u8,
            cw_slope: v("cw_compliance_slope") as u8,
            ccw_slope: v("ccw_compliance_slope") as u8,
            punch: v("punch"),
            torque_limit: v("torque_limit"),
        };
    }
    Ok(c)
}

impl BusController {
    /// Opens the port at `port` (a symlink to a new pty) for servos with `ids`,
    /// their tables at `tables` (the scenario's control tables), logging every
    /// frame to `log`, and starts serving.
    pub fn open(
        port: &Path,
        ids: [u8; 12],
        tables: [ControlTable; 12],
        timeout: Duration,
        log: Option<PathBuf>,
    ) -> Result<Self, SimError> {
        let mut port = Port::open(port).map_err(|e| err(0, f64::NAN, "port", e.to_string()))?;
        let mut bus = Bus::dx117(ids);
        for (servo, t) in bus.servos.iter_mut().zip(tables) {
            let m = &mut servo.memory;
            m.set_value("cw_compliance_margin", t.cw_margin.into());
            m.set_value("ccw_compliance_margin", t.ccw_margin.into());
            m.set_value("cw_compliance_slope", t.cw_slope.into());
            m.set_value("ccw_compliance_slope", t.ccw_slope.into());
            m.set_value("punch", t.punch);
            m.set_value("torque_limit", t.torque_limit);
        }
        let mut log = match log {
            Some(p) => Some(std::io::BufWriter::new(
                std::fs::File::create(&p).map_err(|e| err(0, f64::NAN, "bus.log", format!("{}: {e}", p.display())))?,
            )),
            None => None,
        };
        let device = port.device().to_path_buf();
        if let Some(l) = log.as_mut() {
            let _ = writeln!(
                l,
                "# wall_s sim_t_s dir bytes; bus on {} ({}), ids {ids:?}",
                port.link().display(),
                device.display()
            );
            let _ = l.flush();
        }
        let bus = Arc::new(Mutex::new(bus));
        let t_s = Arc::new(AtomicU64::new(f64::NAN.to_bits()));
        let stop = Arc::new(AtomicBool::new(false));
        let (tx, commands) = channel();
        let server = {
            let (bus, t_s, stop) = (bus.clone(), t_s.clone(), stop.clone());
            std::thread::spawn(move || {
                let started = Instant::now();
                let mut parser = Parser::new();
                let mut warned_torque = false;
                while !stop.load(Ordering::Relaxed) {
                    let turn = {
                        let mut b = bus.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                        match port.pump(&mut parser, &mut b, Duration::from_millis(2)) {
                            Ok(turn) => {
                                for (_, outcome) in &turn {
                                    if outcome.events.contains(&Event::SyncWrite) {
                                        if !warned_torque
                                            && b.servos.iter().any(|s| s.memory.value("torque_enable") == Some(0))
                                        {
                                            warned_torque = true;
                                            if let Some(l) = log.as_mut() {
                                                let _ = writeln!(
                                                    l,
                                                    "# torque_enable is 0 on some servo: stored, not simulated (the servos stay powered)"
                                                );
                                            }
                                        }
                                        let _ = tx.send(snapshot(&b, &ids));
                                    }
                                }
                                turn
                            }
                            Err(e) => {
                                let _ = tx.send(Err(e.to_string()));
                                break;
                            }
                        }
                    };
                    if let Some(l) = log.as_mut() {
                        let wall = started.elapsed().as_secs_f64();
                        let t = f64::from_bits(t_s.load(Ordering::Relaxed));
                        // Before the first period: the settle (no walk time yet).
                        let t = if t.is_finite() { format!("{t:.4}") } else { "-".to_string() };
                        for (frame, outcome) in &turn {
                            let what = match frame {
                                Frame::Packet(p) => format!("in  {}", hex(&p.to_bytes())),
                                Frame::BadChecksum { bytes, .. } => format!("in  {} (bad checksum)", hex(bytes)),
                                Frame::Garbage(g) => format!("in  {} (garbage)", hex(g)),
                            };
                            let _ = writeln!(l, "{wall:.6} {t} {what}");
                            for r in &outcome.replies {
                                let _ = writeln!(l, "{wall:.6} {t} out {}", hex(&r.to_bytes()));
                            }
                        }
                        if !turn.is_empty() {
                            let _ = l.flush();
                        }
                    }
                }
                if let Some(l) = log.as_mut() {
                    let _ = writeln!(l, "# end");
                    let _ = l.flush();
                }
                // The port (and its symlink) goes with the thread.
            })
        };
        Ok(Self { bus, t_s, commands, stop, server: Some(server), ids, timeout, device })
    }

    /// The pty's device path (what the port's symlink points to).
    pub fn device(&self) -> &Path {
        &self.device
    }

    fn shutdown(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.server.take() {
            let _ = h.join();
        }
    }
}

impl Controller for BusController {
    fn start(&mut self, _robot: &RobotInfo) -> Result<(), SimError> {
        Ok(())
    }

    fn command(&mut self, input: &ControlInput) -> Result<ControlOutput, SimError> {
        let (period, t_s) = (input.period, input.t_s);
        {
            let mut bus = self.bus.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
            for (j, reading) in input.sensors.servos.iter().enumerate() {
                if let Some(s) = bus.servo_mut(self.ids[j]) {
                    let m = &mut s.memory;
                    if period == 0 {
                        // At power-on a servo's goal is where it stands.
                        m.set_value("goal_position", reading.position);
                    }
                    m.set_value("present_position", reading.position);
                    m.set_value("present_speed", reading.speed);
                    m.set_value("present_load", reading.load);
                    let goal = m.value("goal_position").unwrap_or(reading.position);
                    m.set_value("moving", u16::from(goal.abs_diff(reading.position) > 1));
                }
            }
        }
        self.t_s.store(t_s.to_bits(), Ordering::Relaxed);
        let (goal_position, moving_speed, tables) = match self.commands.recv_timeout(self.timeout) {
            Ok(Ok(c)) => c,
            Ok(Err(reason)) => return Err(err(period, t_s, "bus", reason)),
            Err(RecvTimeoutError::Timeout) => {
                return Err(err(
                    period,
                    t_s,
                    "bus",
                    format!(
                        "the host sent no SYNC_WRITE for {:.1} s (lock-step: one per command period)",
                        self.timeout.as_secs_f64()
                    ),
                ));
            }
            Err(RecvTimeoutError::Disconnected) => return Err(err(period, t_s, "bus", "the bus server stopped")),
        };
        Ok(ControlOutput {
            period,
            goal_position,
            moving_speed,
            estimate: Estimate::default(),
            control_table: Some(tables),
        })
    }

    fn finish(&mut self) {
        self.shutdown();
    }
}

impl Drop for BusController {
    fn drop(&mut self) {
        self.shutdown();
    }
}
