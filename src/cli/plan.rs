//! `biped plan`: the analytic planner and its static stability check.

use crate::cli::exit::EXIT_INFEASIBLE;
use anyhow::{Context, Result, bail};
use biped::report::plan as plan_out;
use biped::report::plots;
use biped::scenario::{GaitToml, Scenario};
use biped_gait::{Interpolation, Plan};
use biped_model::Robot;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Gait flags, shared by `plan` and (later) `simulate`; each overrides the scenario file.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct GaitArgs {
    /// Scenario file (TOML) [default: the thesis walk, scenarios/thesis-walk.toml's values].
    pub scenario: Option<PathBuf>,
    /// Step height h, mm [thesis: 20].
    #[arg(long, value_name = "H", allow_hyphen_values = true)]
    pub step_height_mm: Option<f64>,
    /// Step length l, mm [thesis: 30].
    #[arg(long, value_name = "L", allow_hyphen_values = true)]
    pub step_length_mm: Option<f64>,
    /// Lateral weight shift s, mm [thesis: 50].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub lateral_shift_mm: Option<f64>,
    /// Body lowering d, mm [thesis: 40].
    #[arg(long, value_name = "D", allow_hyphen_values = true)]
    pub lowering_mm: Option<f64>,
    /// Step duration t, s [thesis: 2].
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub step_duration_s: Option<f64>,
    /// Number of steps [thesis: 4].
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub steps: Option<i64>,
    /// Interpolation: none, cubic (natural spline), cubic-clamped (at rest at both ends) or bspline [default: cubic].
    #[arg(long)]
    pub interp: Option<Interpolation>,
    /// Sample spacing of the trajectory check, ms [default: 20].
    #[arg(long, value_name = "DT", allow_hyphen_values = true)]
    pub dt_ms: Option<f64>,
    /// Knee branch: backward (the thesis's original pattern) or forward (its modified pattern) [default: backward].
    #[arg(long, value_parser = crate::cli::knee_parser())]
    pub knee: Option<biped_model::Knee>,
    /// The robot: a built-in one (thesis, darwin-op), a robot.toml or a URDF file [default: the scenario's, or thesis].
    #[arg(long, value_name = "NAME|FILE")]
    pub robot: Option<String>,
}

impl GaitArgs {
    /// The flags as a `[gait]` overlay.
    pub fn overrides(&self) -> GaitToml {
        GaitToml {
            step_height_mm: self.step_height_mm,
            step_length_mm: self.step_length_mm,
            lateral_shift_mm: self.lateral_shift_mm,
            lowering_mm: self.lowering_mm,
            step_duration_s: self.step_duration_s,
            steps: self.steps,
            interp: self.interp,
            dt_ms: self.dt_ms,
            knee: self.knee,
            phase_times_s: None,
        }
    }

    /// The scenario: the file (or the built-in thesis walk) with the flags applied.
    pub fn scenario(&self) -> Result<Scenario> {
        let overrides = self.overrides();
        let mut file = match &self.scenario {
            Some(path) => biped::scenario::ScenarioToml::read(path)?,
            None => biped::scenario::ScenarioToml::default(),
        };
        file.gait.overlay(&overrides);
        self.overlay_robot(&mut file);
        Ok(match &self.scenario {
            Some(path) => Scenario::resolve(file, &path.display().to_string(), path.parent())?,
            None => Scenario::resolve(file, "built-in thesis walk", None)?,
        })
    }

    /// `--robot` over the file's `robot` / `urdf`: a built-in name as it is, a
    /// file relative to the working folder (made absolute, since the file's
    /// own paths are relative to its folder).
    pub fn overlay_robot(&self, file: &mut biped::scenario::ScenarioToml) {
        if let Some(r) = &self.robot {
            set_robot(file, r);
        }
    }
}

/// Puts `robot` (a `--robot` value) in the file in place of its `robot` / `urdf`
/// ([`GaitArgs::overlay_robot`]'s rule).
fn set_robot(file: &mut biped::scenario::ScenarioToml, robot: &str) {
    let builtin = biped_model::BUILTIN_ROBOTS.iter().any(|b| b.name == robot);
    let p = std::path::PathBuf::from(robot);
    file.robot =
        Some(if builtin { robot.to_string() } else { std::path::absolute(&p).unwrap_or(p).display().to_string() });
    file.urdf = None;
}

/// A scenario file's text as the many-run commands store it in their spec
/// (`biped sweep`, `robustness`, `tune`): the file itself, or with `--robot`
/// the file with that robot in it, written out again (so a resumed or merged
/// run sees the robot it was started on, and another robot is another run).
pub fn scenario_text(path: &std::path::Path, robot: Option<&str>) -> Result<String> {
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read scenario {}", path.display()))?;
    with_robot(&text, &path.display().to_string(), robot)
}

/// Scenario text with `--robot` in it ([`scenario_text`]); `origin` names it.
pub fn with_robot(text: &str, origin: &str, robot: Option<&str>) -> Result<String> {
    let Some(robot) = robot else { return Ok(text.to_string()) };
    let mut file = biped::scenario::ScenarioToml::parse(text, origin)?;
    set_robot(&mut file, robot);
    let body = toml::to_string(&file).with_context(|| format!("cannot write {origin} with --robot {robot}"))?;
    // What is written must read back as what was read: a key the writer
    // leaves out (the refused old names `physics.dt_ms`, `physics.after_s`)
    // would otherwise vanish here instead of being refused.
    let again = biped::scenario::ScenarioToml::parse(&body, origin)?;
    if again != file {
        bail!(
            "{origin}: cannot rewrite it with --robot {robot}: it holds a key that is not written back \
             (an old name such as physics.dt_ms or physics.after_s); `biped plan {origin}` names it and its new name"
        );
    }
    Ok(format!("# {origin} with --robot {robot}\n{body}"))
}

/// `--servo-ids` of every command (`plan`, `simulate`, `bus`, ...): twelve
/// distinct Dynamixel IDs, comma-separated, in joint order (l_hip_roll..l_ankle_roll,
/// r_hip_roll..r_ankle_roll). clap's value parser: its message names the flag.
pub fn servo_ids_arg(text: &str) -> std::result::Result<[u8; 12], String> {
    let ids: Vec<u8> = text
        .split(',')
        .map(|s| s.trim().parse::<u8>().map_err(|_| format!("`{s}` is not a servo ID (0..253)")))
        .collect::<std::result::Result<_, _>>()?;
    let Ok(ids) = <[u8; 12]>::try_from(ids.clone()) else {
        return Err(format!("expected 12 IDs (l_hip_roll..l_ankle_roll, r_hip_roll..r_ankle_roll), got {}", ids.len()));
    };
    if let Some(bad) = ids.iter().find(|&&i| i > 253) {
        return Err(format!("{bad} is not a Dynamixel ID (0..253; 254 is broadcast)"));
    }
    let mut sorted = ids;
    sorted.sort_unstable();
    if sorted.windows(2).any(|w| w[0] == w[1]) {
        return Err(format!("every servo needs its own ID, got `{text}`"));
    }
    Ok(ids)
}

pub struct PlanOptions<'a> {
    pub out: &'a Path,
    pub export_servo: Option<&'a Path>,
    pub servo_ids: [u8; 12],
    pub json: bool,
    pub plots: bool,
    /// The Rerun recording to write, if any.
    pub record: &'a crate::cli::record::RecordArgs,
}

/// Runs the planner and writes its outputs; returns the plan for callers that go on.
pub fn run(args: &GaitArgs, opts: &PlanOptions) -> Result<(Scenario, Robot, Plan)> {
    let ids = opts.servo_ids;
    let scenario = args.scenario()?;
    let robot = biped::runner::robot_for(&scenario)?;
    let plan = biped_gait::plan(&robot, &scenario.plan).map_err(|e| anyhow::anyhow!("{}: {e}", scenario.source))?;
    std::fs::create_dir_all(opts.out).with_context(|| format!("cannot create output folder {}", opts.out.display()))?;
    let zmp = biped_gait::planned_zmp(&robot, &plan).map_err(|e| anyhow::anyhow!("{}: {e}", scenario.source))?;
    plan_out::write_csv(&plan, zmp.as_deref(), &opts.out.join("plan.csv"))?;
    let summary = plan_out::summary_json(&plan, zmp.as_deref(), &scenario);
    std::fs::write(opts.out.join("plan.json"), serde_json::to_string_pretty(&summary)? + "\n")
        .with_context(|| format!("cannot write {}", opts.out.join("plan.json").display()))?;
    if opts.plots {
        let names = [0, 1].map(|l| std::array::from_fn(|k| robot.legs()[l].joints[k].name.clone()));
        plots::stability(&plan, &opts.out.join("stability.png"))?;
        plots::feet(&plan, &opts.out.join("feet.png"))?;
        plots::joints(&plan, &names, &opts.out.join("joints.png"))?;
    }
    if let Some(path) = opts.export_servo {
        if plan.limits_ok() {
            plan_out::write_servo_csv(&plan, &robot, &ids, &scenario.physics.servo.model.units(), path)?;
        } else {
            // The plan is still written (exit 3): only the replay file is withheld.
            eprintln!(
                "warning: servo export to {} skipped: the plan has joint-range violations (see plan.json); \
                 a servo cannot replay it",
                path.display()
            );
        }
    }
    Ok((scenario, robot, plan))
}

/// `biped plan`: exit 0 when the plan has no violation, 3 when it was written with some.
pub fn plan(args: &GaitArgs, opts: &PlanOptions) -> Result<ExitCode> {
    let rrd = opts.record.target(opts.out, "plan.rrd")?;
    let (scenario, robot, plan) = run(args, opts)?;
    // The plan carries it; this only collects it.
    let zmp = biped_gait::planned_zmp(&robot, &plan).map_err(|e| anyhow::anyhow!("{}: {e}", scenario.source))?;
    if opts.json {
        println!("{}", serde_json::to_string_pretty(&plan_out::summary_json(&plan, zmp.as_deref(), &scenario))?);
    } else {
        print_summary(&scenario, &plan, zmp.as_deref(), opts.out, opts.plots);
    }
    if let Some(path) = rrd {
        opts.record.finish(biped::record::record_plan(&robot, &plan, &scenario, &path), opts.json)?;
    }
    Ok(if plan.violations.is_empty() { ExitCode::SUCCESS } else { ExitCode::from(EXIT_INFEASIBLE) })
}

fn print_summary(scenario: &Scenario, plan: &Plan, zmp: Option<&[biped_gait::ZmpSample]>, out: &Path, plots: bool) {
    println!("plan `{}` ({})", scenario.name, scenario.source);
    println!("  {} every {} ms, knee {}", plan_out::gait_line(plan), plan.config.dt_s * 1e3, plan.config.knee);
    print!("{}", biped::report::summary::text(&biped::report::summary::plan_sections(plan, zmp)));
    let files = if plots { "plan.csv, plan.json, stability.png, feet.png, joints.png" } else { "plan.csv, plan.json" };
    println!("\n  wrote {}/{{{files}}}", out.display());
}

#[cfg(test)]
mod tests {
    use super::with_robot;

    #[test]
    fn with_robot_puts_the_robot_in_and_keeps_every_other_key() {
        let text = "[gait]\nstep_length_mm = 40.0\n[physics]\nsim_dt_ms = 0.5\n";
        let out = with_robot(text, "a.toml", Some("darwin-op")).unwrap();
        let file = biped::scenario::ScenarioToml::parse(&out, "out").unwrap();
        assert_eq!(file.robot.as_deref(), Some("darwin-op"));
        let mut want = biped::scenario::ScenarioToml::parse(text, "a.toml").unwrap();
        want.robot = Some("darwin-op".into());
        assert_eq!(file, want);
    }

    #[test]
    fn with_robot_refuses_a_key_it_could_not_write_back() {
        // `physics.dt_ms` is an old name, read (to be refused later, with its
        // new name) but never written: rewriting would silently drop it.
        let text = "[physics]\ndt_ms = 1.0\n";
        let err = with_robot(text, "old.toml", Some("darwin-op")).unwrap_err().to_string();
        assert!(err.contains("old.toml") && err.contains("physics.dt_ms"), "{err}");
    }
}
