//! `biped`: the biped-testbed command-line program.
//!
//! Exit codes: 0 done; 2 bad input (arguments, files, parameters); 3 the
//! computation ran but the answer is "no" (no IK solution, a plan with
//! violations); 4 a scenario's `[expect]` failed; 5 numerical failure in the
//! simulation; 6 an I/O or environment failure (a file or folder the system
//! refuses to write or read, a full disk, an output folder locked by another
//! run); 7 no MuJoCo in this build; 8 the run's controller failed; 130 a sweep interrupted by Ctrl-C; 141 stdout or stderr closed by its
//! reader (a broken pipe, `biped urdf | head -1`: quiet, as a Unix tool). See
//! `biped --help`. [`exit_code`] decides between 2 and 6 from the error's chain.

mod cli;

use biped_model::{Knee, Side};
use clap::{Parser, Subcommand};
use cli::exit::{
    EXIT_BAD_INPUT, EXIT_BROKEN_PIPE, EXIT_CODES_HELP, EXIT_ENGINE_MISSING, EXIT_ENVIRONMENT, EXIT_INTERRUPTED,
};
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "biped",
    version,
    about = "Statically planned biped gaits (2007 Mannheim thesis robot), checked in kinematics and physics",
    after_help = EXIT_CODES_HELP,
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Without a command: the default run's output folder (as `simulate --out`).
    #[arg(long, value_name = "DIR", default_value = "out/sim")]
    out: PathBuf,
}

/// Options shared by the commands that load a robot.
#[derive(clap::Args, Debug, Clone)]
struct RobotArgs {
    /// URDF file of the robot [default: the built-in assets/fellmann_biped.urdf].
    #[arg(long, value_name = "FILE", conflicts_with = "robot")]
    urdf: Option<PathBuf>,
    /// The robot: a built-in one (thesis, darwin-op), a robot.toml or a URDF file [default: thesis].
    #[arg(long, value_name = "NAME|FILE")]
    robot: Option<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Subcommand, Debug)]
#[allow(clippy::large_enum_variant)] // reason: parsed once per run; boxing flattened clap args buys nothing
enum Command {
    /// Masses, zero-pose foot points and centre of mass, joint ranges (delta and motor angles).
    Model {
        #[command(flatten)]
        robot: RobotArgs,
    },
    /// Forward kinematics of one leg: foot pose in BBKS (mm, deg) and every joint frame origin.
    Fk {
        /// Which leg.
        #[arg(long, value_parser = cli::leg_parser())]
        leg: Side,
        /// Joint angles delta1..delta6 in degrees, comma-separated (hip roll .. ankle roll).
        #[arg(long, allow_hyphen_values = true, value_name = "Q1,..,Q6")]
        deg: String,
        #[command(flatten)]
        robot: RobotArgs,
    },
    /// Inverse kinematics of one foot pose given in BBKS (mm, deg).
    Ik {
        /// Which leg.
        #[arg(long, value_parser = cli::leg_parser())]
        leg: Side,
        /// Target foot pose x,y,z (mm), roll,pitch,yaw (deg), in the leg's BBKS.
        #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z,R,P,Y")]
        target: String,
        /// Seed joint angles in degrees [default: the zero pose, or the knee-forward pose with --knee forward].
        #[arg(long, allow_hyphen_values = true, value_name = "Q1,..,Q6")]
        seed_deg: Option<String>,
        /// Knee branch: backward (bird-like, the thesis's original pattern) or forward (human-like).
        #[arg(long, default_value = "backward", value_parser = cli::knee_parser())]
        knee: Knee,
        #[command(flatten)]
        robot: RobotArgs,
    },
    /// Plan a gait and check it statically (thesis 6.3.3): plan.csv, plan.json and plots in --out.
    #[command(after_help = "Exit codes: 0 plan written and free of violations; 2 bad input; \
                            3 plan written, but with violations (IK failure, joint range, statically unstable).")]
    Plan {
        #[command(flatten)]
        gait: cli::plan::GaitArgs,
        /// Output folder.
        #[arg(long, default_value = "out/plan")]
        out: PathBuf,
        /// Also write a servo replay CSV (DX-117 goal positions and moving speeds) to FILE.
        #[arg(long, value_name = "FILE")]
        export_servo: Option<PathBuf>,
        /// Servo IDs of l_hip_roll..l_ankle_roll, r_hip_roll..r_ankle_roll for --export-servo.
        #[arg(long, default_value = "1,2,3,4,5,6,7,8,9,10,11,12", value_name = "ID,..", value_parser = cli::plan::servo_ids_arg)]
        servo_ids: [u8; 12],
        /// Skip the PNG plots.
        #[arg(long)]
        no_plots: bool,
        /// Print the plan summary (plan.json) instead of a table.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        record: cli::record::RecordArgs,
    },
    /// Plan and simulate a walk in physics (rapier3d); report.json and sim.csv in --out.
    #[command(after_help = "Exit codes: 0 simulated and the scenario's [expect] holds; 2 bad input; \
                            4 an [expect] of the scenario failed; 5 the simulation blew up (numerical failure); \
                            8 the run's controller failed (--controller, [controller]).")]
    Simulate {
        #[command(flatten)]
        gait: cli::plan::GaitArgs,
        #[command(flatten)]
        physics: cli::simulate::PhysicsArgs,
        /// Output folder.
        #[arg(long, default_value = "out/sim")]
        out: PathBuf,
        /// Print report.json instead of the summary table.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        judge: cli::simulate::JudgeArgs,
        #[command(flatten)]
        record: cli::record::RecordArgs,
    },
    /// The scenario's twelve DX-117s on a virtual Dynamixel bus (protocol 1.0) at --port: your robot's
    /// own host program drives the simulated robot, one SYNC_WRITE per command period (lock-step);
    /// report.json, sim.csv and bus.log (every frame in and out) in --out.
    #[command(after_help = cli::bus::AFTER_HELP)]
    Bus(cli::bus::BusCmd),
    /// Plan and simulate every combination of a parameter grid; sweep.csv, sweep.json and maps in --out.
    #[command(after_help = cli::sweep::AFTER_HELP)]
    Sweep(cli::sweep::SweepCmd),
    /// The scenario's walk in rapier and in MuJoCo, judged by the same monitors, side by side.
    #[command(after_help = cli::crosscheck::AFTER_HELP)]
    Crosscheck(cli::crosscheck::CrosscheckCmd),
    /// Walk the plan with N perturbed robots drawn from the scenario's [uncertainty]:
    /// P(fall) with its interval, the parameters that matter, the worst sample.
    #[command(after_help = cli::robustness::AFTER_HELP)]
    Robustness(cli::robustness::RobustnessCmd),
    /// Search a space of gait and servo parameters for the walk most likely to succeed
    /// (P(walk) over perturbed robots): best.toml, its servo export and control table.
    #[command(after_help = cli::tune::AFTER_HELP)]
    Tune(cli::tune::TuneArgs),
    /// Print the URDF generated from the thesis tables (the source of assets/fellmann_biped.urdf).
    Urdf,
    /// One DX-117 configuration's characteristic, without physics: drive and torque against
    /// position error, torque against speed (PNG); `--error-deg E --speed-rad-s W` for one point.
    Servo(cli::servo::ServoCmd),
}

fn main() -> ExitCode {
    quiet_on_broken_pipe();
    let cli = Cli::parse();
    match std::panic::catch_unwind(move || run(cli)) {
        Ok(Ok(code)) => code,
        Ok(Err(e)) => {
            let code = exit_code(&e);
            // stderr may be the closed pipe itself: nothing more to say then.
            let _ = writeln!(std::io::stderr(), "error: {e:#}");
            ExitCode::from(code)
        }
        Err(payload) if is_broken_pipe(payload.as_ref()) => ExitCode::from(EXIT_BROKEN_PIPE),
        // A bug: the default hook has printed it; keep Rust's exit code for panics.
        Err(payload) => std::panic::resume_unwind(payload),
    }
}

/// Exit code of an error: 130 for an interrupted sweep; 6 when the system refused a
/// file (an I/O error other than "not found", "not valid data", "a folder where a
/// file was expected", which are the input's fault; a sweep folder locked or
/// unwritable; a recording or sim.csv that cannot be written); else 2, bad input.
fn exit_code(e: &anyhow::Error) -> u8 {
    use biped::record::RecordError;
    use biped::sweep::SweepError;
    use std::io::ErrorKind;
    for cause in e.chain() {
        if let Some(s) = cause.downcast_ref::<SweepError>() {
            if matches!(s, SweepError::Interrupted { .. }) {
                return EXIT_INTERRUPTED;
            }
            if s.is_environment() {
                return EXIT_ENVIRONMENT;
            }
        }
        if let Some(s) = cause.downcast_ref::<biped::store::StoreError>()
            && s.is_environment()
        {
            return EXIT_ENVIRONMENT;
        }
        if let Some(c) = cause.downcast_ref::<biped::crosscheck::CrosscheckError>() {
            if matches!(
                c,
                biped::crosscheck::CrosscheckError::MujocoMissing { .. }
                    | biped::crosscheck::CrosscheckError::DrakeMissing { .. }
            ) {
                return EXIT_ENGINE_MISSING;
            }
            if c.is_environment() {
                return EXIT_ENVIRONMENT;
            }
        }
        if let Some(io) = cause.downcast_ref::<std::io::Error>()
            && !matches!(
                io.kind(),
                ErrorKind::NotFound | ErrorKind::InvalidData | ErrorKind::InvalidInput | ErrorKind::IsADirectory
            )
        {
            return EXIT_ENVIRONMENT;
        }
        if cause.downcast_ref::<csv::Error>().is_some_and(csv::Error::is_io_error)
            || matches!(
                cause.downcast_ref::<RecordError>(),
                Some(RecordError::Create { .. } | RecordError::Finish { .. })
            )
            || matches!(cause.downcast_ref::<biped_sim::SimError>(), Some(biped_sim::SimError::Io { .. }))
        {
            return EXIT_ENVIRONMENT;
        }
    }
    EXIT_BAD_INPUT
}

/// Whether a panic is std's "failed printing to stdout/stderr: Broken pipe".
fn is_broken_pipe(payload: &(dyn std::any::Any + Send)) -> bool {
    let text = payload.downcast_ref::<String>().map(String::as_str).or_else(|| payload.downcast_ref::<&str>().copied());
    text.is_some_and(|t| t.starts_with("failed printing to std") && t.contains("Broken pipe"))
}

/// `println!` panics when its reader has gone (`biped urdf | head -1`); such a panic
/// is not a bug: silence the hook for it, and [`main`] exits with [`EXIT_BROKEN_PIPE`].
fn quiet_on_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !is_broken_pipe(info.payload()) {
            default(info);
        }
    }));
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        None => cli::simulate::simulate(
            &cli::plan::GaitArgs::default(),
            &cli::simulate::PhysicsArgs::default(),
            &cli::simulate::SimOptions {
                out: cli.out,
                judge: Default::default(),
                json: false,
                record: Default::default(),
                controller: None,
            },
        ),
        Some(Command::Simulate { gait, physics, out, json, judge, record }) => cli::simulate::simulate(
            &gait,
            &physics,
            &cli::simulate::SimOptions { out, judge, json, record, controller: None },
        ),
        Some(Command::Bus(cmd)) => cli::bus::bus(&cmd),
        Some(Command::Sweep(cmd)) => cli::sweep::sweep(&cmd),
        Some(Command::Crosscheck(cmd)) => cli::crosscheck::crosscheck(&cmd),
        Some(Command::Robustness(cmd)) => cli::robustness::robustness(&cmd),
        Some(Command::Tune(args)) => cli::tune::tune(&args),
        Some(Command::Servo(cmd)) => cli::servo::servo(&cmd),
        Some(Command::Model { robot }) => cli::model::model(&robot),
        Some(Command::Fk { leg, deg, robot }) => cli::model::fk(leg, &deg, &robot),
        Some(Command::Ik { leg, target, seed_deg, knee, robot }) => {
            cli::model::ik(leg, &target, seed_deg.as_deref(), knee, &robot)
        }
        Some(Command::Plan { gait, out, export_servo, servo_ids, no_plots, json, record }) => cli::plan::plan(
            &gait,
            &cli::plan::PlanOptions {
                out: &out,
                export_servo: export_servo.as_deref(),
                servo_ids,
                json,
                plots: !no_plots,
                record: &record,
            },
        ),
        Some(Command::Urdf) => {
            print!("{}", biped_model::urdf_gen::thesis_urdf());
            Ok(ExitCode::SUCCESS)
        }
    }
}
