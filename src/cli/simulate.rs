//! `biped simulate`: the planned walk in physics, compared with the static prediction.

use crate::cli::exit::{EXIT_CONTROLLER, EXIT_EXPECTATION, EXIT_NUMERICAL};
use crate::cli::plan::GaitArgs;
use anyhow::{Context, Result};
use biped::report::summary;
use biped::runner::outcome;
use biped::scenario::expect;
use biped::scenario::{PhysicsToml, Scenario};
use biped_gait::Plan;
use biped_sim::SimReport;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The built-in main scenario: `biped` without arguments simulates it.
pub const THESIS_WALK_TOML: &str = include_str!("../../scenarios/thesis-walk.toml");

/// Physics flags; each overrides the scenario's `[physics]`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct PhysicsArgs {
    /// Ground friction coefficient (Coulomb) [default: 0.8].
    #[arg(long, value_name = "MU", allow_hyphen_values = true)]
    pub friction: Option<f64>,
    /// Physics time step, ms [default: 0.5].
    #[arg(long = "sim-dt-ms", value_name = "DT", allow_hyphen_values = true)]
    pub sim_dt_ms: Option<f64>,
    /// Solver iterations (substeps) per physics step [default: 1, with 4 PGS iterations each].
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub solver_iterations: Option<i64>,
    /// Simulated torso mass over the planned one (1.2 = 20 % heavier) [default: 1].
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub torso_mass_scale: Option<f64>,
    #[command(flatten)]
    pub servo: ServoArgs,
    /// Your own controller in the loop: CMD runs with `sh -c`, in lock-step, one JSON line per
    /// command period each way (docs/controller-protocol.md; example: tools/controller/stabiliser.py).
    /// DX-117 servo only.
    #[arg(long, value_name = "CMD", conflicts_with = "stabiliser")]
    pub controller: Option<String>,
    /// The built-in stabiliser in the loop (the scenario's [controller] gains, else the defaults).
    #[arg(long)]
    pub stabiliser: bool,
    /// How long --controller may take to answer one period, ms of wall clock [default: 1000].
    #[arg(long, value_name = "MS", requires = "controller")]
    pub controller_timeout_ms: Option<f64>,
}

impl PhysicsArgs {
    /// Applies `--controller`/`--stabiliser` to a scenario's `[controller]`; whether they change it.
    pub fn overlay_controller(&self, c: &mut biped::scenario::control::ControllerToml) -> bool {
        let before = c.clone();
        if let Some(cmd) = &self.controller {
            *c = biped::scenario::control::ControllerToml {
                kind: Some("external".into()),
                command: Some(cmd.clone()),
                timeout_ms: self.controller_timeout_ms,
                ..Default::default()
            };
        } else if self.stabiliser {
            c.kind = Some("stabiliser".into());
            c.command = None;
            c.timeout_ms = None;
        }
        *c != before
    }
}

/// `--servo`: the names `[servo] model` takes, from the sim crate's one list
/// (`ideal` and every [`biped_sim::servo::ServoKind`]), kept as the name the
/// scenario table resolves.
fn servo_model_parser() -> clap::builder::PossibleValuesParser {
    let mut names = vec![
        clap::builder::PossibleValue::new("ideal")
            .help("the idealised PD servo (352 N m/rad on the tracking error, velocity fed forward, 3.6 N m clamp)"),
    ];
    names.extend(biped_sim::servo::ServoKind::ALL.iter().map(|k| clap::builder::PossibleValue::new(k.key())));
    clap::builder::PossibleValuesParser::new(names)
}

/// Servo flags; each overrides the scenario's `[servo]` (all twelve servos).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ServoArgs {
    /// Actuator model, every joint [default: the scenario's, else the robot's own (its robot.toml), else dx117].
    #[arg(long, value_parser = servo_model_parser())]
    pub servo: Option<String>,
    /// Compliance slope register, both directions (1..=254, in bins 2, 4, ..., 128) [factory: 32].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub compliance_slope: Option<i64>,
    /// Compliance margin, both directions, position units (0..=254) [factory: 1].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub compliance_margin: Option<i64>,
    /// Punch (0..=1023) [factory: 32].
    #[arg(long, value_name = "P", allow_hyphen_values = true)]
    pub punch: Option<i64>,
    /// Torque limit (0..=1023) [factory: 1023].
    #[arg(long, value_name = "L", allow_hyphen_values = true)]
    pub torque_limit: Option<i64>,
    /// Supply voltage, V [default: 14.8].
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub supply_v: Option<f64>,
    /// Gear backlash (full free play), deg [default: 0.33].
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub backlash_deg: Option<f64>,
    /// Reflected rotor inertia, kg m^2 [default: 0.012].
    #[arg(long, value_name = "I", allow_hyphen_values = true)]
    pub armature_kg_m2: Option<f64>,
    /// Coulomb gear friction, N m [default: 0.09].
    #[arg(long, value_name = "NM", allow_hyphen_values = true)]
    pub gear_friction_nm: Option<f64>,
    /// Moving speed register sent with every goal, replacing the stream's (0 = as fast as the motor goes).
    #[arg(long, value_name = "UNITS", allow_hyphen_values = true)]
    pub moving_speed: Option<i64>,
    /// Period of the host's goals, ms [default: one per plan sample].
    #[arg(long, value_name = "MS", allow_hyphen_values = true)]
    pub command_period_ms: Option<f64>,
    /// Bus latency, ms [default: 0].
    #[arg(long, value_name = "MS", allow_hyphen_values = true)]
    pub latency_ms: Option<f64>,
    /// Replay this servo stream (the CSV of `biped plan --export-servo`, hand-edited or logged
    /// from the robot) instead of the plan's own; the plan still gives the start pose and the prediction.
    #[arg(long, value_name = "FILE")]
    pub servo_stream: Option<PathBuf>,
    /// Servo IDs of the stream's rows, l_hip_roll..l_ankle_roll then r_hip_roll..r_ankle_roll, comma-separated
    /// [default: 1,2,...,12].
    #[arg(long, value_name = "ID,..", value_parser = crate::cli::plan::servo_ids_arg)]
    pub servo_ids: Option<[u8; 12]>,
}

impl ServoArgs {
    /// The flags as a `[servo]` overlay.
    pub fn overrides(&self) -> biped::scenario::servo::ServoToml {
        use biped::scenario::servo::{ServoParamsToml, ServoToml};
        ServoToml {
            model: self.servo.clone(),
            all: ServoParamsToml {
                supply_v: self.supply_v,
                compliance_slope: self.compliance_slope,
                compliance_margin: self.compliance_margin,
                punch: self.punch,
                torque_limit: self.torque_limit,
                backlash_deg: self.backlash_deg,
                armature_kg_m2: self.armature_kg_m2,
                gear_friction_nm: self.gear_friction_nm,
                ..Default::default()
            },
            moving_speed: self.moving_speed,
            command_period_ms: self.command_period_ms,
            latency_ms: self.latency_ms,
            ..Default::default()
        }
    }

    /// The replay stream, if `--servo-stream` was given, for servos of `units`.
    pub fn stream(&self, units: &[biped_sim::ServoUnits; 12]) -> Result<Option<biped_sim::ServoStream>> {
        let Some(path) = &self.servo_stream else { return Ok(None) };
        let ids = self.servo_ids.unwrap_or(biped_sim::servo::stream::DEFAULT_SERVO_IDS);
        Ok(Some(biped_sim::ServoStream::read_csv(path, &ids, units)?))
    }
}

impl PhysicsArgs {
    fn overrides(&self) -> PhysicsToml {
        PhysicsToml {
            friction: self.friction,
            sim_dt_ms: self.sim_dt_ms,
            solver_iterations: self.solver_iterations,
            torso_mass_scale: self.torso_mass_scale,
            ..Default::default()
        }
    }
}

/// The scenario for `simulate`: the file, or the built-in thesis walk, with all flags applied.
///
/// A flag that changes the gait or the physics makes a different experiment: the
/// scenario's `[expect]` block (written for the file's values) is then not checked,
/// and a note says so.
pub fn scenario(gait: &GaitArgs, physics: &PhysicsArgs) -> Result<Scenario> {
    let (gait_over, phys_over, servo_over) = (gait.overrides(), physics.overrides(), physics.servo.overrides());
    let changed = gait_over != biped::scenario::GaitToml::default()
        || phys_over != PhysicsToml::default()
        || servo_over != biped::scenario::servo::ServoToml::default()
        || physics.servo.servo_stream.is_some()
        || physics.controller.is_some()
        || physics.stabiliser
        || gait.robot.is_some();
    let mut scenario = scenario_with(gait, physics, &gait_over, &phys_over, &servo_over)?;
    if changed && scenario.expect != biped::scenario::ExpectToml::default() {
        eprintln!("note: flags change `{}`, so its [expect] block is not checked", scenario.name);
        scenario.expect = biped::scenario::ExpectToml::default();
    }
    Ok(scenario)
}

fn scenario_with(
    gait: &GaitArgs,
    physics: &PhysicsArgs,
    gait_over: &biped::scenario::GaitToml,
    phys_over: &PhysicsToml,
    servo_over: &biped::scenario::servo::ServoToml,
) -> Result<Scenario> {
    Ok(match &gait.scenario {
        Some(path) => {
            let mut file = biped::scenario::ScenarioToml::read(path)?;
            file.gait.overlay(gait_over);
            gait.overlay_robot(&mut file);
            file.physics.overlay(phys_over);
            file.servo.overlay(servo_over);
            physics.overlay_controller(&mut file.controller);
            Scenario::resolve(file, &path.display().to_string(), path.parent())?
        }
        None => {
            let mut file = biped::scenario::ScenarioToml::parse(THESIS_WALK_TOML, "scenarios/thesis-walk.toml")?;
            file.gait.overlay(gait_over);
            gait.overlay_robot(&mut file);
            file.physics.overlay(phys_over);
            file.servo.overlay(servo_over);
            physics.overlay_controller(&mut file.controller);
            Scenario::resolve(file, "scenarios/thesis-walk.toml (built in)", None)?
        }
    })
}

/// The criteria a run is judged by; each overrides the scenario's. They do
/// not change the experiment (the scenario's `[expect]` is still checked), and
/// with `--rejudge` they re-judge a stored run without stepping again.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct JudgeArgs {
    /// Also write the stored run, every physics step before any verdict, as
    /// trace.csv in --out (about 2.3 kB per simulated ms: 22 MB for the thesis walk).
    #[arg(long, conflicts_with = "rejudge")]
    pub trace: bool,
    /// Judge the stored run DIR/trace.csv (written by an earlier `simulate --trace --out DIR`
    /// of the same scenario and flags) instead of stepping the physics again.
    #[arg(long, value_name = "DIR")]
    pub rejudge: Option<PathBuf>,
    /// Torso tilt counted as a fall, deg [default: the scenario's `fall_tilt_deg`, else 45]:
    /// a fresh run is stepped until it; with --rejudge at most the tilt the run was
    /// stepped with (the stepping stopped there).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub fall_tilt_deg: Option<f64>,
    /// A non-sole link on the ground is a fall above this normal force, N [default: the
    /// scenario's `link_touch_n`, else 0]: a fresh run is stepped until it; with --rejudge
    /// at most the force the run was stepped with.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub link_touch_n: Option<f64>,
    /// A foot is in contact above this ground force, N [default: 0.3].
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub contact_threshold_n: Option<f64>,
    /// Support mismatches shorter than this are touch-down timing, ms [default: 50].
    #[arg(long, value_name = "MS", allow_hyphen_values = true)]
    pub support_debounce_ms: Option<f64>,
}

impl JudgeArgs {
    /// `criteria` with the flags applied; bad values are bad input naming the flag.
    pub fn apply(&self, mut criteria: biped_sim::Criteria) -> Result<biped_sim::Criteria> {
        let bad = |flag: &str, v: f64, expected: &str| anyhow::anyhow!("--{flag} {v}: expected {expected}");
        if let Some(d) = self.fall_tilt_deg {
            if !biped_sim::Criteria::fall_tilt_valid(d.to_radians()) {
                return Err(bad("fall-tilt-deg", d, biped_sim::monitors::FALL_TILT_EXPECTED));
            }
            criteria.fall_tilt_rad = d.to_radians();
        }
        if let Some(n) = self.link_touch_n {
            if !(n.is_finite() && (0.0..=1000.0).contains(&n)) {
                return Err(bad("link-touch-n", n, "a force in [0, 1000] N"));
            }
            criteria.link_touch_n = n;
        }
        if let Some(n) = self.contact_threshold_n {
            if !(n.is_finite() && n >= 0.0) {
                return Err(bad("contact-threshold-n", n, "a finite force >= 0 N"));
            }
            criteria.contact_threshold_n = n;
        }
        if let Some(ms) = self.support_debounce_ms {
            if !(ms.is_finite() && (0.0..=10_000.0).contains(&ms)) {
                return Err(bad("support-debounce-ms", ms, "a duration in [0, 10000] ms"));
            }
            criteria.support_debounce_s = ms * 1e-3;
        }
        Ok(criteria)
    }
}

/// Options of `biped simulate`.
pub struct SimOptions {
    /// Output folder.
    pub out: PathBuf,
    /// The judging criteria and `--rejudge`.
    pub judge: JudgeArgs,
    /// Print report.json instead of the table.
    pub json: bool,
    /// The Rerun recording to write, if any.
    pub record: crate::cli::record::RecordArgs,
    /// A controller in place of the scenario's and the flags' (`biped bus`'s bus).
    pub controller: Option<biped_sim::control::ControllerSpec>,
}

/// The longest walk `simulate` runs, s of simulated time: an hour, about four
/// minutes of computing at the release build's ~15 x real time. Without a bound a
/// well-formed but absurd file (`step_duration_s = 1e6` with `dt_ms = 1e9`) would
/// run for ever; `biped plan` has no such limit.
pub const MAX_WALK_S: f64 = 3600.0;

/// Refuses a walk longer than [`MAX_WALK_S`] (bad input, naming the values).
pub fn check_walk_duration(scenario: &Scenario) -> Result<()> {
    let p = &scenario.plan;
    let walk_s = match &p.phase_times_s {
        Some(t) => t.last().copied().unwrap_or(0.0),
        None => f64::from(p.params.steps) * p.params.step_duration_s,
    };
    if !(walk_s.is_finite() && walk_s <= MAX_WALK_S) {
        anyhow::bail!(
            "{}: the walk lasts {walk_s} s ({} steps of {} s): expected at most {MAX_WALK_S} s of simulated time \
             (about 4 min of computing per simulated hour); `biped plan` has no such limit",
            scenario.source,
            p.params.steps,
            p.params.step_duration_s
        );
    }
    Ok(())
}

/// `biped simulate`.
pub fn simulate(gait: &GaitArgs, physics: &PhysicsArgs, opts: &SimOptions) -> Result<ExitCode> {
    let mut scenario = scenario(gait, physics)?;
    if let Some(c) = &opts.controller {
        if matches!(c, biped_sim::control::ControllerSpec::Bus { .. })
            && matches!(scenario.physics.servo.model, biped_sim::servo::ServoModel::Ideal(_))
        {
            anyhow::bail!(
                "{}: [servo] model = \"ideal\": the idealised PD servo has no bus; the virtual bus serves DX-117s \
                 (model = \"dx117\")",
                scenario.source
            );
        }
        scenario.physics.controller = c.clone();
    }
    check_walk_duration(&scenario)?;
    if opts.judge.rejudge.is_none() {
        // A fresh run is stepped until the fall criterion it is judged by.
        let criteria = opts.judge.apply(biped::runner::sim_config(&scenario.physics).criteria())?;
        scenario.physics.fall_tilt_rad = Some(criteria.fall_tilt_rad);
        scenario.physics.link_touch_n = Some(criteria.link_touch_n);
    }
    // The output folders exist before the run, so a folder that cannot be made
    // fails in a moment, not after the whole walk.
    std::fs::create_dir_all(&opts.out).with_context(|| format!("cannot create {}", opts.out.display()))?;
    let rrd = opts.record.target(&opts.out, "sim.rrd")?;
    let robot = biped::runner::robot_for(&scenario)?;
    let replay = physics.servo.stream(&scenario.physics.servo.model.units())?;
    let plan = biped_gait::plan(&robot, &scenario.plan).map_err(|e| anyhow::anyhow!("{}: {e}", scenario.source))?;
    let (trace, cfg) = match &opts.judge.rejudge {
        Some(dir) => {
            let path = dir.join("trace.csv");
            let file =
                std::fs::File::open(&path).with_context(|| format!("cannot read the stored run {}", path.display()))?;
            let trace = biped_sim::trace::read_trace(std::io::BufReader::new(file), &path.display().to_string())?;
            let expected = biped::runner::setup_fingerprint(&robot, &plan, &scenario.physics, replay.as_ref())?;
            if trace.meta.setup_fingerprint != expected {
                anyhow::bail!(
                    "{}: the stored run was stepped with another robot, physics or servo setup (fingerprint {}) \
                     than `{}` with these flags gives ({expected}): re-judge it with the scenario and flags it was made with",
                    path.display(),
                    if trace.meta.setup_fingerprint.is_empty() { "none" } else { &trace.meta.setup_fingerprint },
                    scenario.source
                );
            }
            (trace, biped::runner::sim_config(&scenario.physics))
        }
        None => {
            let (trace, cfg) = biped::runner::step_physics(&robot, &plan, &scenario.physics, replay.as_ref())
                .map_err(|e| anyhow::anyhow!("{}: {e}", scenario.source))?;
            if opts.judge.trace {
                let mut bytes = Vec::new();
                let path = opts.out.join("trace.csv");
                biped_sim::trace::write_trace(&trace, &mut bytes, &path.display().to_string())?;
                biped::store::write_atomic(&path, &bytes)?;
            }
            (trace, cfg)
        }
    };
    let criteria = opts.judge.apply(cfg.criteria())?;
    let run = biped_sim::rejudge(&robot, &plan, &trace, &criteria).map_err(|e| match &opts.judge.rejudge {
        Some(dir) => anyhow::anyhow!("{}: {e}", dir.join("trace.csv").display()),
        None => anyhow::anyhow!("{}: {e}", scenario.source),
    })?;
    run.write_csv(opts.out.join("sim.csv"))?;
    let checks = expect::check(&scenario.expect, &outcome(&plan, Some(&run.report)));
    let report = biped::report::sim::report_json(&scenario, &run, &checks);
    let path = opts.out.join("report.json");
    std::fs::write(&path, serde_json::to_string_pretty(&report)? + "\n")
        .with_context(|| format!("cannot write {}", path.display()))?;
    if opts.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_summary(&scenario, &plan, &run.report, &checks, &opts.out, gait.scenario.is_none());
    }
    if let Some(path) = rrd {
        opts.record.finish(biped::record::record_sim(&robot, &plan, &run, &scenario, &path), opts.json)?;
    }
    if let Some(e) = &run.report.control.error {
        eprintln!(
            "error: the run stopped: {e}\n  {}/report.json and sim.csv hold the run up to there (report: control.error)",
            opts.out.display()
        );
    }
    Ok(if run.report.numerical_failure {
        ExitCode::from(EXIT_NUMERICAL)
    } else if run.report.control.error.is_some() {
        ExitCode::from(EXIT_CONTROLLER)
    } else if !expect::all_hold(&checks) {
        ExitCode::from(EXIT_EXPECTATION)
    } else {
        ExitCode::SUCCESS
    })
}

fn print_summary(
    scenario: &Scenario,
    plan: &Plan,
    r: &SimReport,
    checks: &[expect::Check],
    out: &Path,
    built_in: bool,
) {
    println!("simulate `{}` ({})", scenario.name, scenario.source);
    if !scenario.description.is_empty() {
        println!("  {}", scenario.description);
    }
    println!("  gait: {}", biped::report::plan::gait_line(plan));
    print!("{}", summary::text(&summary::sim_sections(r, checks)));
    println!("\n  wrote {}/report.json and sim.csv", out.display());
    println!("\n  {}", meaning(plan, r));
    if built_in {
        println!("  {NEXT_AFTER_THE_THESIS_WALK}");
    }
}

/// What a run means, in one line: the verdict against the static prediction.
pub fn meaning(plan: &Plan, r: &SimReport) -> String {
    let predicted = if plan.statically_stable() {
        format!("the static plan predicted a stable walk (margin {:.1} mm)", plan.min_margin_m() * 1e3)
    } else {
        "the static plan itself is not stable throughout".to_string()
    };
    if r.numerical_failure {
        "meaning: the simulation blew up, so there is no verdict; try a smaller step (--sim-dt-ms 0.5)".into()
    } else if r.fell {
        let when = r.fall_time_s.map_or(String::new(), |t| format!(" at {t:.2} s"));
        format!("meaning: the robot fell{when}, where {predicted}; an [expect] ok means the scenario expected it")
    } else {
        format!(
            "meaning: the robot walked {:.1} of the planned {:.1} mm without falling; {predicted}",
            r.distance_mm, r.predicted_distance_mm
        )
    }
}

/// The built-in run's next step (`cargo run` with no arguments).
const NEXT_AFTER_THE_THESIS_WALK: &str = "\
This is the testbed's first finding: on factory-set DX-117 servos (compliance slope 32) the
  thesis gait falls in its first step. Next, walks that stand (rapier and MuJoCo agree): slope 2 at
  3 s per step, `cargo run -- simulate scenarios/thesis-walk-stiff-slow.toml`, or at the thesis's 2 s on its
  B-spline, `scenarios/thesis-walk-bspline-stiff.toml`; close the loop: `--stabiliser`, `--controller CMD`;
  watch one: add `--rrd out/walk.rrd`; every command: `cargo run -- --help`.";
