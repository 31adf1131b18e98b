//! `biped simulate`: the planned walk in physics, compared with the static prediction.

use crate::plan_cmd::GaitArgs;
use anyhow::{Context, Result};
use biped::expect;
use biped::runner::{outcome, run_scenario_with};
use biped::scenario::{PhysicsToml, Scenario};
use biped_gait::Plan;
use biped_sim::{SimReport, SimRun};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Exit code: an `[expect]` of the scenario did not hold.
pub const EXIT_EXPECTATION: u8 = 4;
/// Exit code: the simulation blew up (numerical failure).
pub const EXIT_NUMERICAL: u8 = 5;

/// The built-in main scenario: `biped` without arguments simulates it.
pub const THESIS_WALK_TOML: &str = include_str!("../scenarios/thesis-walk.toml");

/// Physics flags; each overrides the scenario's `[physics]`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct PhysicsArgs {
    /// Ground friction coefficient (Coulomb) [default: 0.8].
    #[arg(long, value_name = "MU", allow_hyphen_values = true)]
    pub friction: Option<f64>,
    /// Physics time step, ms [default: 1].
    #[arg(long = "sim-dt-ms", value_name = "DT", allow_hyphen_values = true)]
    pub sim_dt_ms: Option<f64>,
    /// Solver iterations (substeps) per physics step [default: 1, with 4 PGS iterations each].
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub solver_iterations: Option<i64>,
    /// Simulated torso mass over the planned one (1.2 = 20 % heavier) [default: 1].
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub torso_mass_scale: Option<f64>,
}

impl PhysicsArgs {
    fn overrides(&self) -> PhysicsToml {
        PhysicsToml {
            friction: self.friction,
            dt_ms: self.sim_dt_ms,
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
    let (gait_over, phys_over) = (gait.overrides(), physics.overrides());
    let changed = gait_over != biped::scenario::GaitToml::default() || phys_over != PhysicsToml::default();
    let mut scenario = scenario_with(gait, &gait_over, &phys_over)?;
    if changed && scenario.expect != biped::scenario::ExpectToml::default() {
        eprintln!("note: flags change `{}`, so its [expect] block is not checked", scenario.name);
        scenario.expect = biped::scenario::ExpectToml::default();
    }
    Ok(scenario)
}

fn scenario_with(gait: &GaitArgs, gait_over: &biped::scenario::GaitToml, phys_over: &PhysicsToml) -> Result<Scenario> {
    Ok(match &gait.scenario {
        Some(path) => Scenario::load_with(path, gait_over, phys_over)?,
        None => {
            let mut file = biped::scenario::ScenarioToml::parse(THESIS_WALK_TOML, "scenarios/thesis-walk.toml")?;
            file.gait.overlay(gait_over);
            file.physics.overlay(phys_over);
            Scenario::resolve(file, "scenarios/thesis-walk.toml (built in)", None)?
        }
    })
}

/// Options of `biped simulate`.
pub struct SimOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Print report.json instead of the table.
    pub json: bool,
    /// The Rerun recording to write, if any.
    pub record: crate::record_cmd::RecordArgs,
}

/// `biped simulate`.
pub fn simulate(gait: &GaitArgs, physics: &PhysicsArgs, opts: &SimOptions) -> Result<ExitCode> {
    let scenario = scenario(gait, physics)?;
    // The output folders exist before the run, so a folder that cannot be made
    // fails in a moment, not after the whole walk.
    std::fs::create_dir_all(&opts.out).with_context(|| format!("cannot create {}", opts.out.display()))?;
    let rrd = opts.record.target(&opts.out, "sim.rrd")?;
    let robot = biped::runner::robot_for(&scenario)?;
    let (plan, run) = run_scenario_with(&robot, &scenario)?;
    run.write_csv(opts.out.join("sim.csv"))?;
    let checks = expect::check(&scenario.expect, &outcome(&plan, Some(&run.report)));
    let report = report_json(&scenario, &run, &checks);
    let path = opts.out.join("report.json");
    std::fs::write(&path, serde_json::to_string_pretty(&report)? + "\n")
        .with_context(|| format!("cannot write {}", path.display()))?;
    if opts.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_summary(&scenario, &plan, &run.report, &checks, &opts.out);
    }
    if let Some(path) = rrd {
        opts.record.finish(biped::record::record_sim(&robot, &plan, &run, &scenario, &path), opts.json)?;
    }
    Ok(if run.report.numerical_failure {
        ExitCode::from(EXIT_NUMERICAL)
    } else if !expect::all_hold(&checks) {
        ExitCode::from(EXIT_EXPECTATION)
    } else {
        ExitCode::SUCCESS
    })
}

/// `report.json`: the sim crate's report with the scenario and the checked expectations.
pub fn report_json(scenario: &Scenario, run: &SimRun, checks: &[expect::Check]) -> serde_json::Value {
    let mut v = serde_json::to_value(&run.report).expect("the report serialises");
    let obj = v.as_object_mut().expect("the report is an object");
    obj.insert(
        "scenario".into(),
        json!({"name": scenario.name, "source": scenario.source, "description": scenario.description}),
    );
    obj.insert("expectations".into(), serde_json::to_value(checks).expect("checks serialise"));
    obj.insert("expectations_hold".into(), json!(expect::all_hold(checks)));
    v
}

fn print_summary(scenario: &Scenario, plan: &Plan, r: &SimReport, checks: &[expect::Check], out: &Path) {
    println!("simulate `{}` ({})", scenario.name, scenario.source);
    if !scenario.description.is_empty() {
        println!("  {}", scenario.description);
    }
    println!(
        "  gait: {}; physics: dt {} ms, {} solver iterations",
        biped::plan_out::gait_line(plan),
        r.dt_s * 1e3,
        r.solver_iterations
    );
    let yes = |b: bool| if b { "yes" } else { "no" };
    let opt_s = |t: Option<f64>| t.map_or("-".to_string(), |t| format!("{t:.3} s"));
    let rows: Vec<(&str, String)> = vec![
        (
            "statically stable (plan)",
            format!("{} (min margin {:.1} mm)", yes(r.predicted_statically_stable), r.predicted_min_margin_mm),
        ),
        ("fell", format!("{}{}", yes(r.fell), r.fall_time_s.map_or(String::new(), |t| format!(" at {t:.3} s")))),
        ("numerical failure", yes(r.numerical_failure).to_string()),
        ("distance walked", format!("{:.1} mm (planned {:.1} mm)", r.distance_mm, r.predicted_distance_mm)),
        ("lateral drift / yaw drift", format!("{:.1} mm / {:.2} deg", r.lateral_drift_mm, r.yaw_drift_deg)),
        ("max torso tilt", format!("{:.2} deg", r.max_tilt_deg)),
        ("max slip left / right", format!("{:.2} / {:.2} mm", r.max_slip_mm.left, r.max_slip_mm.right)),
        ("simulated min margin", r.simulated_min_margin_mm.map_or("-".into(), |m| format!("{m:.1} mm"))),
        ("prediction held", yes(r.prediction_held).to_string()),
        (
            "first disagreement",
            format!(
                "{}{}",
                opt_s(r.first_disagreement_s),
                r.first_disagreement.as_ref().map_or(String::new(), |d| format!(" ({d})"))
            ),
        ),
        ("tracking error max / rms", format!("{:.2} / {:.2} deg", r.max_tracking_error_deg, r.rms_tracking_error_deg)),
        (
            "torque saturation",
            format!("{:.1} % of joint-steps (max {:.2} N m)", r.torque_saturation_ratio * 100.0, r.max_torque_nm),
        ),
        (
            "settle",
            format!(
                "{:.1} s: sank {:.2} mm, tilt {:.2} deg, both feet down: {}",
                r.settle.settle_s,
                r.settle.sink_mm,
                r.settle.tilt_deg,
                yes(r.settle.both_feet_down)
            ),
        ),
        (
            "speed",
            format!(
                "{:.2} s simulated in {:.2} s wall ({:.1}x real time)",
                r.sim_time_s, r.wall_time_s, r.realtime_factor
            ),
        ),
    ];
    println!();
    for (k, v) in rows {
        println!("  {k:<26} {v}");
    }
    if !checks.is_empty() {
        println!("\n  expectations:");
        for c in checks {
            let mark = match c.ok {
                Some(true) => "ok  ",
                Some(false) => "FAIL",
                None => "--  ",
            };
            println!("    {mark} {:<26} expected {:<14} got {}", c.key, c.expected, c.actual);
        }
    }
    println!("\n  wrote {}/report.json and sim.csv", out.display());
}
