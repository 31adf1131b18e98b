//! `biped sweep`: a parameter grid, every variant planned and simulated, classified
//! by prediction (static check) against outcome (physics); and `biped sweep merge`.

use crate::cli::simulate::THESIS_WALK_TOML;
use anyhow::{Context, Result, bail};
use biped::runner::robot_for;
use biped::scenario::{Scenario, ScenarioToml};
use biped::sweep::variant::{uncertainty_table, with_uncertainty};
use biped::sweep::{self, Class, Engine, Grid, Shard, SweepFile, SweepSpec, run_samples, run_variant};
use biped::sweep::{plots as sweep_plots, run as sweep_run};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// The text after `biped sweep --help`.
pub const AFTER_HELP: &str = "\
Grid keys: step_height_mm, step_length_mm, lateral_shift_mm, lowering_mm, step_duration_s, steps,
friction, torso_mass_scale, kp_nm_per_rad, kd_nm_s_per_rad (ideal servo only), sim_dt_ms (the physics
step, as --sim-dt-ms); servo (all twelve, the [servo] keys): compliance_slope, compliance_margin, punch,
torque_limit, p_gain (MX / X series), moving_speed (whole numbers), supply_v, backlash_deg, armature_kg_m2, gear_friction_nm,
command_period_ms, latency_ms.
  --grid step_length_mm=20:80:10     START:STOP:STEP, STOP included
  --grid friction=0.1,0.3,0.8        a list

Rows go to DIR/rows.csv as variants finish; a sweep run again with the same --out skips the
variants already there. At the end DIR/sweep.csv (one row per variant, sorted), DIR/sweep.json
(grid, confusion matrix, boundaries) and PNG maps are written.

Shards: `--shard K/N` runs variants i with i % N == K (K from 0) and writes only rows.csv;
`biped sweep merge DIR... --out DIR` joins them into the files a single run writes.
Without --shard, SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT (Slurm job array) or
JOB_COMPLETION_INDEX with --shard-count (Kubernetes indexed Job) choose the shard.

Crash safety: every row is flushed and fsynced as it is written (BIPED_SWEEP_FSYNC=0 turns the
fsync off); a kill loses at most the variants running; the folder is locked (sweep.lock holds the
pid), so a second sweep on the same --out exits with code 6. Ctrl-C stops between rows (code 130);
run the same command again to resume.

Exit codes: 0 done; 2 bad input (grid, scenario, shard, a folder of another sweep, a damaged
rows.csv: the message names the line); 6 I/O or environment (a file the system refuses to write,
disk full, the folder locked by another sweep); 130 interrupted by Ctrl-C (resume with the same command).";

/// `biped sweep [run flags] | biped sweep merge …`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepCmd {
    #[command(subcommand)]
    action: Option<SweepAction>,
    #[command(flatten)]
    run: SweepArgs,
}

#[derive(clap::Subcommand, Debug)]
enum SweepAction {
    /// Join the outputs of shards of one sweep into sweep.csv, sweep.json and the maps.
    Merge {
        /// The shards' output folders.
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// Where to write the joined files.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        #[command(flatten)]
        plots: PlotArgs,
    },
}

/// Which pictures to draw.
#[derive(clap::Args, Debug, Clone, Default)]
struct PlotArgs {
    /// A class map over two grid axes, `X_KEY,Y_KEY` (repeatable) [default: the first two axes].
    #[arg(long, value_name = "X,Y")]
    map: Vec<String>,
    /// Skip the PNG pictures.
    #[arg(long)]
    no_plots: bool,
}

/// Flags of a sweep run.
#[derive(clap::Args, Debug, Clone)]
struct SweepArgs {
    /// A sweep file (TOML: `base`, `grid`, `maps`; see scenarios/sweeps/); flags add to it.
    #[arg(long, value_name = "SWEEP.toml")]
    sweep: Option<PathBuf>,
    /// Base scenario (TOML) that the grid varies [default: the sweep file's `base`, else the thesis walk].
    #[arg(long, value_name = "BASE.toml")]
    scenario: Option<PathBuf>,
    /// The robot: a built-in one (thesis, darwin-op, wolfgang-op), a robot.toml or a URDF
    /// file [default: the base scenario's, or thesis].
    #[arg(long, value_name = "NAME|FILE")]
    robot: Option<String>,
    /// A grid axis, `KEY=START:STOP:STEP` or `KEY=V1,V2,...` (repeatable; see below).
    #[arg(long, value_name = "KEY=RANGE", required_unless_present = "sweep", allow_hyphen_values = true)]
    grid: Vec<String>,
    /// Threads [default: all cores].
    #[arg(long, value_name = "N")]
    jobs: Option<usize>,
    /// Run only shard K of N (K from 0): variants i with i % N == K.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Number of shards when the shard index comes from JOB_COMPLETION_INDEX (Kubernetes).
    #[arg(long, value_name = "N")]
    shard_count: Option<usize>,
    /// Output folder.
    #[arg(long, default_value = "out/sweep", value_name = "DIR")]
    out: PathBuf,
    /// Also run N perturbed robots per variant (the base scenario's [uncertainty], or
    /// --uncertainty's), in the --engine's physics (not with --engine both): sweep.csv
    /// gets P(fall) with its interval, and a P(fall) map.
    #[arg(long, value_name = "N")]
    samples: Option<usize>,
    /// Seed of the perturbed robots' draws (sample j is the same robot in every variant).
    #[arg(long, default_value_t = 0, value_name = "S", requires = "samples")]
    seed: u64,
    /// Take the [uncertainty] table from this file (with --samples).
    #[arg(long, value_name = "FILE", requires = "samples")]
    uncertainty: Option<PathBuf>,
    /// The physics engine of every variant: rapier; mujoco (MuJoCo 3.17 through the same loop,
    /// as `biped crosscheck` runs it; a build with the `mujoco` feature); drake (Drake 1.51's
    /// discrete plant through the same loop, `.ci/install-drake.sh`; the ideal servo only);
    /// both (rapier's verdict in the usual columns, MuJoCo's
    /// beside it, the engines' agreement in sweep.csv and sweep.json, and a map of where
    /// they disagree).
    #[arg(long, value_enum, default_value = "rapier")]
    engine: Engine,
    #[command(flatten)]
    plots: PlotArgs,
}

/// `biped sweep`.
pub fn sweep(cmd: &SweepCmd) -> Result<ExitCode> {
    match &cmd.action {
        Some(SweepAction::Merge { dirs, out, plots }) => {
            // Shards of a robustness run merge here too (the same files as `biped robustness merge`).
            if dirs.iter().any(|d| d.join(biped::robustness::files::SPEC).exists()) {
                return crate::cli::robustness::merge(dirs, out, plots.no_plots);
            }
            // No shard may still be writing, and no other merge into the same folder.
            for d in dirs {
                biped::store::check_not_locked(d)?;
            }
            let _lock = biped::store::lock_folder(out)?;
            let (spec, rows) = sweep::finalize(dirs, out)?;
            report(&spec, &rows, out, plots)?;
            Ok(ExitCode::SUCCESS)
        }
        None => run(&cmd.run),
    }
}

/// The run's flags with a sweep file's contents merged in (flags add to the file).
fn with_sweep_file(args: &SweepArgs) -> Result<SweepArgs> {
    let Some(path) = &args.sweep else { return Ok(args.clone()) };
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read sweep file {}", path.display()))?;
    let file = SweepFile::parse(&text, &path.display().to_string())?;
    eprintln!(
        "sweep `{}` ({}): {}",
        file.name.as_deref().unwrap_or("unnamed"),
        path.display(),
        file.description.as_deref().unwrap_or("")
    );
    let mut out = args.clone();
    out.grid = file.grid.into_iter().chain(args.grid.iter().cloned()).collect();
    out.plots.map = file.maps.into_iter().chain(args.plots.map.iter().cloned()).collect();
    if out.scenario.is_none() {
        out.scenario = file.base.map(|b| path.parent().unwrap_or(Path::new(".")).join(b));
    }
    Ok(out)
}

/// The base scenario: its file's text and where it came from, parsed.
fn base(args: &SweepArgs) -> Result<(String, String, Option<PathBuf>, ScenarioToml)> {
    let (source, text, dir) = match &args.scenario {
        Some(p) => (
            p.display().to_string(),
            crate::cli::plan::scenario_text(p, args.robot.as_deref())?,
            p.parent().map(Path::to_path_buf),
        ),
        None => {
            let source = "scenarios/thesis-walk.toml (built in)".to_string();
            let text = crate::cli::plan::with_robot(THESIS_WALK_TOML, &source, args.robot.as_deref())?;
            (source, text, None)
        }
    };
    let toml = ScenarioToml::parse(&text, &source)?;
    // The base must be valid on its own, so that a typo there is one error, not N.
    Scenario::resolve(toml.clone(), &source, dir.as_deref())?;
    Ok((source, text, dir, toml))
}

fn run(args: &SweepArgs) -> Result<ExitCode> {
    // Everything that can be wrong with the input is checked before any work starts.
    let args = &with_sweep_file(args)?;
    let grid = Grid::parse(&args.grid)?;
    let (source, text, dir, toml) = base(args)?;
    let shard = match &args.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::from_env(|k| std::env::var(k).ok(), args.shard_count)?.unwrap_or(Shard::ALL),
    };
    let jobs = jobs(args.jobs)?;
    for m in &args.plots.map {
        map_axes(&grid, m)?;
    }
    let samples = match args.samples {
        None => None,
        Some(n) if n == 0 || n > 1_000_000 => {
            bail!("--samples {n}: expected 1 to 1000000 perturbed robots per variant")
        }
        Some(n) => Some(sweep::SweepSamples {
            samples: n,
            seed: args.seed,
            uncertainty_source: args.uncertainty.as_ref().map(|p| p.display().to_string()),
            uncertainty_toml: args
                .uncertainty
                .as_ref()
                .map(|p| std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display())))
                .transpose()?,
        }),
    };
    let uncertainty = uncertainty_table(samples.as_ref())?;
    // A value out of a parameter's range (friction -1, lowering 300 mm) is bad input,
    // not an outcome: every variant's scenario is validated here, before any work.
    for i in 0..grid.len() {
        let values: Vec<String> =
            grid.axes.iter().zip(grid.variant(i)).map(|(a, v)| format!("{}={v}", a.key)).collect();
        let origin = format!("--grid variant {i} ({})", values.join(", "));
        let mut variant = Scenario::resolve(grid.apply(&toml, i), &origin, dir.as_deref())?;
        // A walk that would be simulated for ever is bad input too (as in `simulate`).
        crate::cli::simulate::check_walk_duration(&variant)?;
        args.engine.check_scenario(&variant.physics).with_context(|| format!("{origin}: --engine drake"))?;
        if let Some(s) = &samples {
            with_uncertainty(&mut variant, s, uncertainty.as_ref())?;
            if variant.uncertainty.is_empty() {
                bail!(
                    "--samples: {origin} has no [uncertainty] to draw from; add one to {source} or give --uncertainty FILE"
                );
            }
        }
    }
    args.engine.check_available()?;
    let robot = robot_for(&Scenario::resolve(toml.clone(), &source, dir.as_deref())?)?;
    let spec = SweepSpec {
        base_source: source.clone(),
        base_toml: text,
        grid,
        samples: samples.clone(),
        engine: args.engine.spec_name(),
    };
    eprintln!(
        "sweep: {} variants over {} (shard {}/{}), {jobs} threads, base {source}, out {}",
        spec.grid.len(),
        spec.grid.axes.iter().map(|a| format!("{} ({})", a.key, a.values.len())).collect::<Vec<_>>().join(" x "),
        shard.index,
        shard.count,
        args.out.display()
    );
    let start = Instant::now();
    let opts = sweep_run::RunOptions { jobs, fsync: fsync_from_env()?, stop: Some(stop_on_ctrl_c()) };
    let lock = biped::store::lock_folder(&args.out)?;
    let stats = sweep_run::run(&spec, &toml, shard, opts, &lock, |variant, i| {
        let origin = format!("{source} variant {i}");
        let mut r = run_variant(&robot, variant, &origin, dir.as_deref(), args.engine);
        if let Some(s) = &samples {
            r.samples =
                Some(run_samples(&robot, variant, &origin, dir.as_deref(), s, uncertainty.as_ref(), args.engine));
        }
        r
    })?;
    let wall = start.elapsed().as_secs_f64();
    eprintln!(
        "sweep: ran {} variants in {wall:.1} s ({:.1} variants/min), {} already done",
        stats.ran,
        if wall > 0.0 { stats.ran as f64 / wall * 60.0 } else { 0.0 },
        stats.skipped
    );
    if shard.count > 1 {
        println!(
            "shard {}/{} done: {} variants in {}/{}; join the shards with `biped sweep merge DIR... --out DIR`",
            shard.index,
            shard.count,
            stats.owned,
            args.out.display(),
            sweep::files::ROWS
        );
        return Ok(ExitCode::SUCCESS);
    }
    let (spec, rows) = sweep::finalize(std::slice::from_ref(&args.out), &args.out)?;
    report(&spec, &rows, &args.out, &args.plots)?;
    Ok(ExitCode::SUCCESS)
}

/// `BIPED_SWEEP_FSYNC`: unset or `1` fsyncs every row (the default), `0` does not.
pub(crate) fn fsync_from_env() -> Result<bool> {
    match std::env::var("BIPED_SWEEP_FSYNC").as_deref() {
        Err(_) | Ok("1") => Ok(true),
        Ok("0") => Ok(false),
        Ok(other) => bail!("BIPED_SWEEP_FSYNC={other}: expected 0 (no fsync per row) or 1 (the default)"),
    }
}

/// A flag that the first Ctrl-C sets (the sweep then stops between rows); a second
/// Ctrl-C ends the process at once (exit 130): rows written so far are whole, the
/// variants running are lost and rerun on resume.
pub(crate) fn stop_on_ctrl_c() -> &'static AtomicBool {
    static STOP: AtomicBool = AtomicBool::new(false);
    let installed = ctrlc::set_handler(|| {
        if STOP.swap(true, Ordering::SeqCst) {
            eprintln!("\nsweep: second Ctrl-C, stopping now; the rows written so far are kept");
            std::process::exit(130);
        }
        eprintln!("\nsweep: Ctrl-C, finishing the variants running (Ctrl-C again to stop now)");
    });
    if let Err(e) = installed {
        // Without a handler Ctrl-C ends the process as before: the rows are still whole.
        eprintln!("sweep: cannot install a Ctrl-C handler ({e}); Ctrl-C will stop at once");
    }
    &STOP
}

/// `--jobs`: the thread count asked for (1 to 1024), or every core.
pub(crate) fn jobs(asked: Option<usize>) -> Result<usize> {
    match asked {
        Some(0) => bail!("--jobs 0: expected at least 1 thread"),
        Some(n) if n > 1024 => bail!("--jobs {n}: expected at most 1024 threads (this machine has {} cores)", cores()),
        Some(n) => Ok(n),
        None => Ok(cores()),
    }
}

/// The machine's cores (1 if it cannot tell).
pub(crate) fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The two axis keys of a `--map X,Y`, checked against the grid.
fn map_axes<'a>(grid: &Grid, spec: &'a str) -> Result<(&'a str, &'a str)> {
    let Some((x, y)) = spec.split_once(',') else {
        bail!("--map `{spec}`: expected X_KEY,Y_KEY (two grid axes)");
    };
    let (x, y) = (x.trim(), y.trim());
    for k in [x, y] {
        if !grid.axes.iter().any(|a| a.key == k) {
            bail!(
                "--map `{spec}`: `{k}` is not an axis of this grid ({})",
                grid.axes.iter().map(|a| a.key.as_str()).collect::<Vec<_>>().join(", ")
            );
        }
    }
    if x == y {
        bail!("--map `{spec}`: the two axes must differ");
    }
    Ok((x, y))
}

/// Pictures and the printed summary of a finished sweep.
fn report(spec: &SweepSpec, rows: &[Vec<String>], out: &Path, plots: &PlotArgs) -> Result<()> {
    let grid = &spec.grid;
    let mut written = vec![sweep::files::CSV.to_string(), sweep::files::JSON.to_string()];
    if !plots.no_plots {
        let maps: Vec<(String, String)> = if plots.map.is_empty() {
            match grid.axes.as_slice() {
                [a, b, ..] => vec![(a.key.clone(), b.key.clone())],
                _ => vec![],
            }
        } else {
            plots
                .map
                .iter()
                .map(|m| map_axes(grid, m).map(|(x, y)| (x.to_string(), y.to_string())))
                .collect::<Result<_>>()?
        };
        for (x, y) in &maps {
            let name = format!("map_{x}_{y}.png");
            sweep_plots::class_map(spec, rows, x, y, &out.join(&name))?;
            written.push(name);
        }
        if spec.samples.is_some() {
            for (x, y) in &maps {
                let name = format!("pfall_map_{x}_{y}.png");
                biped::sweep::pfall::pfall_map(spec, rows, x, y, None, &out.join(&name))?;
                written.push(name);
                if spec.engine.as_deref() == Some("both") {
                    // The same robots in MuJoCo, side by side.
                    let name = format!("pfall_map_mujoco_{x}_{y}.png");
                    biped::sweep::pfall::pfall_map(spec, rows, x, y, Some("mujoco"), &out.join(&name))?;
                    written.push(name);
                }
            }
        }
        if spec.engine.as_deref() == Some("both") {
            // MuJoCo's classes on the same axes: the cells where the two maps differ are
            // where the engines disagree.
            let rows_m = sweep::mujoco_class_rows(spec, rows);
            for (x, y) in &maps {
                let name = format!("map_mujoco_{x}_{y}.png");
                sweep_plots::class_map(spec, &rows_m, x, y, &out.join(&name))?;
                written.push(name);
                let name = format!("map_engines_{x}_{y}.png");
                sweep_plots::engines_map(spec, rows, x, y, &out.join(&name))?;
                written.push(name);
                if sweep::convergence_summary(spec, rows).is_some() {
                    let name = format!("map_convergence_{x}_{y}.png");
                    sweep_plots::convergence_map(spec, rows, x, y, &out.join(&name))?;
                    written.push(name);
                }
            }
        }
        let name = "margin_vs_outcome.png".to_string();
        sweep_plots::margin_vs_outcome(grid, rows, &out.join(&name))?;
        written.push(name);
    }
    let ci = sweep::column(grid, "class");
    println!("sweep over {} variants ({})", rows.len(), spec.base_source);
    for class in Class::ALL {
        let n = rows.iter().filter(|r| r[ci] == class.name()).count();
        println!("  {:<32} {n:>6}", class.name());
    }
    if spec.engine.as_deref() == Some("both") {
        let a = sweep::summary_json(spec, rows)["engines"]["agreement"].clone();
        println!(
            "  engines (rapier's classes above) agree on {} variants, disagree on {}, no verdict {}",
            a["agree"], a["disagree"], a["no_verdict"]
        );
    }
    if let Some(c) = sweep::convergence_summary(spec, rows) {
        println!("{}", sweep::convergence_line(&c));
    }
    println!("  wrote {} in {}", written.join(", "), out.display());
    Ok(())
}
