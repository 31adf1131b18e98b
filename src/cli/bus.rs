//! `biped bus`: the scenario's servos on a virtual Dynamixel bus, driven by
//! the owner's host program (issue 28; `biped_sim::control::bus`).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Result, bail};

use crate::cli::plan::GaitArgs;
use crate::cli::simulate::{JudgeArgs, PhysicsArgs, SimOptions, simulate};

pub const AFTER_HELP: &str = "\
Lock-step (--clock lockstep, the default): the simulation stops at every command period (the
plan's sample spacing, or [servo] command_period_ms) and serves the bus until your program's
next SYNC_WRITE, which is that period's command (protocol 2.0's BULK_WRITE counts as one; on a
bus of both protocols, one of each); the same program gives the same run twice. Between two
SYNC_WRITEs it may PING, READ_DATA (present position, speed or velocity, load or current,
moving), WRITE_DATA, REG_WRITE/ACTION and RESET, and on protocol 2.0 SYNC_READ, BULK_READ,
REBOOT and CLEAR, answered as each joint's servo type does (the scenario's, else the robot's
own: DX-117, MX-28, MX-64, MX-106 on protocol 1.0; XM430-W350, XH540-W270 on 2.0; their model
numbers, tables, status return level, broadcast, error bits or numbers). Goal position and
moving speed (an X's profile velocity) act as a command stream does, in the servo's own units
(a DX-117's 0..1023 over 300 deg, an MX's or X's 0..4095 over a turn); a DX-117's compliance
margins and slopes, punch and torque limit, an MX's P gain and torque limit, an X's position P
gain act at once; everything else is stored and read back, not simulated (torque enable: the
simulated servos stay powered, though an X refuses EEPROM writes while it is on, as a real one
does; an MX's D and I gains; an X's D, I and feedforward gains, operating mode, goal PWM).

Real clock (--clock real): the port appears once the robot has settled (start your program
after it exists); the walk starts at your program's first SYNC_WRITE; from then on each
command period is simulated when the wall clock reaches it, with the goals your program has
written by then (SYNC_WRITE, WRITE_DATA or ACTION; the last write wins). Not deterministic. If
the simulation is slower than the wall clock it runs late: the summary and bus_clock.json say by
how much. Example, two terminals:

  biped bus --port /tmp/ttyBIPED --out out/bus
  python3 my_host.py /tmp/ttyBIPED        # dynamixel_sdk.PortHandler('/tmp/ttyBIPED'), PacketHandler(1.0 or 2.0)

Exit codes as `biped simulate`'s; 8 when the host sends no SYNC_WRITE within --timeout-ms (real
clock: no packet at all).";

/// `--clock`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClockArg {
    /// One command period per SYNC_WRITE: deterministic.
    Lockstep,
    /// The simulation paced to the wall clock from the first SYNC_WRITE.
    Real,
}

/// `biped bus`.
#[derive(clap::Args, Debug)]
pub struct BusCmd {
    #[command(flatten)]
    pub gait: GaitArgs,
    #[command(flatten)]
    pub physics: PhysicsArgs,
    /// Where the bus appears: a symlink to a new pseudo-terminal, as /dev/ttyUSB0 would be.
    #[arg(long, value_name = "PATH")]
    pub port: PathBuf,
    /// How long your program may take to send one period's SYNC_WRITE, ms of wall clock (real
    /// clock: how long it may stay silent).
    #[arg(long, default_value_t = 10_000.0, value_name = "MS")]
    pub timeout_ms: f64,
    /// Who keeps time: lockstep (one period per SYNC_WRITE) or real (the wall clock).
    #[arg(long, value_enum, default_value_t = ClockArg::Lockstep)]
    pub clock: ClockArg,
    /// Output folder.
    #[arg(long, default_value = "out/bus")]
    pub out: PathBuf,
    /// Print report.json instead of the summary table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub judge: JudgeArgs,
    #[command(flatten)]
    pub record: crate::cli::record::RecordArgs,
}

pub fn bus(cmd: &BusCmd) -> Result<ExitCode> {
    if cmd.physics.controller.is_some() || cmd.physics.stabiliser {
        bail!("--controller and --stabiliser: the bus is the controller here (your program on --port)");
    }
    if cmd.physics.servo.servo.as_deref() == Some("ideal") {
        bail!("--servo ideal: the idealised PD servo has no bus; the virtual bus serves Dynamixels (DX-117, MX)");
    }
    // The servos' IDs: --servo-ids (in joint order, as for --servo-stream), else 1..12.
    let ids = cmd.physics.servo.servo_ids.unwrap_or(biped_sim::servo::stream::DEFAULT_SERVO_IDS);
    if !(cmd.timeout_ms.is_finite() && cmd.timeout_ms > 0.0) {
        bail!("--timeout-ms {}: expected a time > 0 ms", cmd.timeout_ms);
    }
    std::fs::create_dir_all(&cmd.out)?;
    // One run per output folder: a second `biped bus` on it would interleave
    // bus.log and overwrite the report (exit 6, naming the holder's pid).
    let _lock = biped::store::lock_folder(&cmd.out)?;
    let clock_path = cmd.out.join("bus_clock.json");
    // A lock-step run leaves no clock account; an earlier run's would mislead.
    let _ = std::fs::remove_file(&clock_path);
    let clock = match cmd.clock {
        ClockArg::Lockstep => biped_sim::control::BusClock::Lockstep,
        ClockArg::Real => biped_sim::control::BusClock::Real,
    };
    let controller = biped_sim::control::ControllerSpec::Bus {
        port: cmd.port.clone(),
        ids,
        timeout_s: cmd.timeout_ms * 1e-3,
        log: Some(cmd.out.join("bus.log")),
        clock,
        clock_report: Some(clock_path.clone()),
    };
    eprintln!(
        "bus: servo ids {ids:?} on {} ({}; each joint the scenario's servo type, protocol 1.0)",
        cmd.port.display(),
        match cmd.clock {
            ClockArg::Lockstep => "lock-step; one SYNC_WRITE per command period",
            ClockArg::Real => "real clock from the first SYNC_WRITE",
        }
    );
    let code = simulate(
        &cmd.gait,
        &cmd.physics,
        &SimOptions {
            out: cmd.out.clone(),
            judge: cmd.judge.clone(),
            json: cmd.json,
            record: cmd.record.clone(),
            controller: Some(controller),
        },
    )?;
    if let Ok(text) = std::fs::read_to_string(&clock_path)
        && let Ok(r) = serde_json::from_str::<serde_json::Value>(&text)
    {
        let f = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
        eprintln!(
            "real clock: {} of {} periods late (more than one period behind the wall clock); behind by at most {:.1} ms \
             (at {:.3} s), {:.1} ms on average; {}",
            f("late_periods"),
            f("periods"),
            f("max_lag_ms"),
            f("max_lag_at_s"),
            f("mean_lag_ms"),
            clock_path.display()
        );
    }
    Ok(code)
}
