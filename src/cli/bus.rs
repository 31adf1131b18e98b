//! `biped bus`: the scenario's servos on a virtual Dynamixel bus, driven by
//! the owner's host program (issue 28; `biped_sim::control::bus`).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Result, bail};

use crate::cli::plan::{GaitArgs, parse_ids};
use crate::cli::simulate::{JudgeArgs, PhysicsArgs, SimOptions, simulate};

pub const AFTER_HELP: &str = "\
Lock-step: the simulation stops at every command period (the plan's sample spacing, or
[servo] command_period_ms) and serves the bus until your program's next SYNC_WRITE, which is
that period's command; the same program gives the same run twice. Between two SYNC_WRITEs it
may PING, READ_DATA (present position, speed, load, moving), WRITE_DATA, REG_WRITE/ACTION and
RESET, answered as a DX-117 does (status return level, broadcast, error bits). Goal position
and moving speed act as a command stream does; compliance margins and slopes, punch and torque
limit act at once; everything else is stored and read back, not simulated (torque enable: the
simulated servos stay powered). Example, two terminals:

  biped bus --port /tmp/ttyBIPED --out out/bus
  python3 my_host.py /tmp/ttyBIPED        # dynamixel_sdk.PortHandler('/tmp/ttyBIPED'), protocol 1.0

Exit codes as `biped simulate`'s; 8 when the host sends no SYNC_WRITE within --timeout-ms.";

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
    /// How long your program may take to send one period's SYNC_WRITE, ms of wall clock.
    #[arg(long, default_value_t = 10_000.0, value_name = "MS")]
    pub timeout_ms: f64,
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
    if matches!(cmd.physics.servo.servo, Some(crate::cli::simulate::ServoKind::Ideal)) {
        bail!("--servo ideal: the idealised PD servo has no bus; the virtual bus serves DX-117s");
    }
    // The servos' IDs: --servo-ids (in joint order, as for --servo-stream), else 1..12.
    let ids: [u8; 12] = match &cmd.physics.servo.servo_ids {
        Some(v) => parse_ids(&v.iter().map(u8::to_string).collect::<Vec<_>>().join(","))?,
        None => std::array::from_fn(|j| j as u8 + 1),
    };
    if !(cmd.timeout_ms.is_finite() && cmd.timeout_ms > 0.0) {
        bail!("--timeout-ms {}: expected a time > 0 ms", cmd.timeout_ms);
    }
    std::fs::create_dir_all(&cmd.out)?;
    let controller = biped_sim::control::ControllerSpec::Bus {
        port: cmd.port.clone(),
        ids,
        timeout_s: cmd.timeout_ms * 1e-3,
        log: Some(cmd.out.join("bus.log")),
    };
    eprintln!("bus: DX-117 ids {ids:?} on {} (lock-step; one SYNC_WRITE per command period)", cmd.port.display());
    simulate(
        &cmd.gait,
        &cmd.physics,
        &SimOptions {
            out: cmd.out.clone(),
            judge: cmd.judge.clone(),
            json: cmd.json,
            record: cmd.record.clone(),
            controller: Some(controller),
        },
    )
}
