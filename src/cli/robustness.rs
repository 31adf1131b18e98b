//! `biped robustness SCENARIO --samples N`: N perturbed robots walk the plan
//! made for the nominal one; and `biped robustness merge`.

use anyhow::{Context, Result, bail};
use biped::robustness::{self, RobustnessSpec, files};
use biped::sweep::Shard;
use biped::sweep::run as sweep_run;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// The text after `biped robustness --help`.
pub const AFTER_HELP: &str = "\
The scenario's [uncertainty] table (or --uncertainty FILE's, e.g. scenarios/uncertainty/thesis-robot.toml)
gives a distribution per parameter; sample i draws from a generator seeded by (seed, i), so the rows
are the same for any --jobs, shard split or resume. The plan is made once, for the nominal robot.

Output in --out: rows.csv (one row per sample, its parameters and outcome; appended and fsynced as
samples finish, sorted at the end), robustness.json (P(fall), P(prediction held), P(balance lost) with
95 % Wilson intervals, quantiles, the sensitivity ranking, the worst sample), worst.toml (the worst
sample as a scenario: `biped simulate worst.toml [--rrd FILE]` replays it) and PNGs.

Run again with the same --out to resume. Shards: `--shard K/N` runs samples i with i % N == K and
writes only rows.csv; `biped robustness merge DIR... --out DIR` joins them into the files a single run
writes.

Exit codes: 0 done; 2 bad input (scenario, [uncertainty], a folder of another run, damaged rows.csv);
3 the plan has violations (nothing to simulate); 6 I/O or environment (the folder locked by another
run, a file the system refuses); 130 interrupted by Ctrl-C (resume with the same command).";

/// `biped robustness [run flags] | biped robustness merge …`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct RobustnessCmd {
    #[command(subcommand)]
    action: Option<Action>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(clap::Subcommand, Debug)]
enum Action {
    /// Join the outputs of shards of one run into rows.csv, robustness.json, worst.toml and the PNGs.
    Merge {
        /// The shards' output folders.
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// Where to write the joined files.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Skip the PNG pictures.
        #[arg(long)]
        no_plots: bool,
    },
}

#[derive(clap::Args, Debug, Clone)]
struct RunArgs {
    /// The scenario (TOML) whose robot is uncertain.
    #[arg(value_name = "SCENARIO", required = true)]
    scenario: Option<PathBuf>,
    /// Take the [uncertainty] table from this file instead of the scenario's.
    #[arg(long, value_name = "FILE")]
    uncertainty: Option<PathBuf>,
    /// The robot: a built-in one (thesis, darwin-op, wolfgang-op), a robot.toml or a URDF
    /// file [default: the scenario's, or thesis].
    #[arg(long, value_name = "NAME|FILE")]
    robot: Option<String>,
    /// Number of perturbed robots.
    #[arg(long, value_name = "N", required = true)]
    samples: Option<usize>,
    /// Seed of the draws.
    #[arg(long, default_value_t = 0, value_name = "S")]
    seed: u64,
    /// Threads [default: all cores].
    #[arg(long, value_name = "J")]
    jobs: Option<usize>,
    /// Run only shard K of N (K from 0): samples i with i % N == K.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Output folder.
    #[arg(long, default_value = "out/robustness", value_name = "DIR")]
    out: PathBuf,
    /// Skip the PNG pictures.
    #[arg(long)]
    no_plots: bool,
    /// The physics engine of every sample: rapier; mujoco (MuJoCo 3.17 through the same
    /// loop; a build with the `mujoco` feature); drake (Drake 1.51's discrete plant through
    /// the same loop, `.ci/install-drake.sh`; the ideal servo only); or both: every sample in
    /// rapier and in MuJoCo, into DIR/rapier and DIR/mujoco, and P(fall) side by side with
    /// the samples where they differ.
    #[arg(long, value_enum, default_value = "rapier")]
    engine: biped::sweep::Engine,
}

/// `biped robustness`.
pub fn robustness(cmd: &RobustnessCmd) -> Result<ExitCode> {
    match &cmd.action {
        Some(Action::Merge { dirs, out, no_plots }) => merge(dirs, out, *no_plots),
        None => run(&cmd.run),
    }
}

/// `biped robustness merge` (and `biped sweep merge` of robustness folders).
pub(crate) fn merge(dirs: &[PathBuf], out: &Path, no_plots: bool) -> Result<ExitCode> {
    // No shard may still be writing, and no other merge into the same folder.
    for d in dirs {
        biped::store::check_not_locked(d)?;
    }
    let _lock = biped::store::lock_folder(out)?;
    let finished = robustness::finalize(dirs, out)?;
    report(&finished, out, no_plots)?;
    Ok(ExitCode::SUCCESS)
}

fn read(path: &Path, what: &str) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("cannot read {what} {}", path.display()))
}

fn run(args: &RunArgs) -> Result<ExitCode> {
    let scenario = args.scenario.as_ref().expect("clap requires SCENARIO");
    let samples = args.samples.expect("clap requires --samples");
    if samples == 0 || samples > 10_000_000 {
        bail!("--samples {samples}: expected 1 to 10000000 samples");
    }
    let jobs = crate::cli::sweep::jobs(args.jobs)?;
    if args.engine == biped::sweep::Engine::Both {
        return both(args);
    }
    let shard = match &args.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::ALL,
    };
    let spec = RobustnessSpec {
        scenario_source: scenario.display().to_string(),
        scenario_toml: crate::cli::plan::scenario_text(scenario, args.robot.as_deref())?,
        scenario_dir: scenario.parent().map(Path::to_path_buf),
        uncertainty_source: args.uncertainty.as_ref().map(|p| p.display().to_string()),
        uncertainty_toml: args.uncertainty.as_ref().map(|p| read(p, "uncertainty file")).transpose()?,
        seed: args.seed,
        samples,
        engine: args.engine.spec_name(),
    };
    let setup = match robustness::setup(spec)? {
        Ok(s) => s,
        Err(infeasible) => {
            eprintln!("error: {infeasible}");
            return Ok(ExitCode::from(crate::cli::exit::EXIT_INFEASIBLE));
        }
    };
    crate::cli::simulate::check_walk_duration(&setup.scenario)?;
    args.engine.check_scenario(&setup.scenario.physics).context("--engine drake")?;
    args.engine.check_available()?;
    let u = &setup.scenario.uncertainty;
    eprintln!(
        "robustness: {samples} samples of {} (shard {}/{}), {} uncertain parameters in {} keys, seed {}, {jobs} threads, out {}",
        setup.spec.scenario_source,
        shard.index,
        shard.count,
        u.columns().len(),
        u.params.len(),
        args.seed,
        args.out.display()
    );
    let lock = biped::store::lock_folder(&args.out)?;
    let out = lock.folder();
    let done = robustness::prepare(out, &setup)?;
    let writer = robustness::open_rows(out, &setup, crate::cli::sweep::fsync_from_env()?)?;
    let opts = sweep_run::RunOptions { jobs, fsync: true, stop: Some(crate::cli::sweep::stop_on_ctrl_c()) };
    let start = Instant::now();
    let stats = sweep_run::run_rows(samples, &done, shard, opts, writer, &out.join(files::ROWS), "samples", |i| {
        robustness::run_sample(&setup, i)
    })?;
    let wall = start.elapsed().as_secs_f64();
    eprintln!(
        "robustness: ran {} samples in {wall:.1} s ({:.2} s per sample, {:.1} samples/min), {} already done",
        stats.ran,
        if stats.ran > 0 { wall / stats.ran as f64 } else { 0.0 },
        if wall > 0.0 { stats.ran as f64 / wall * 60.0 } else { 0.0 },
        stats.skipped
    );
    if shard.count > 1 {
        println!(
            "shard {}/{} done: {} samples in {}/{}; join the shards with `biped robustness merge DIR... --out DIR`",
            shard.index,
            shard.count,
            stats.owned,
            args.out.display(),
            files::ROWS
        );
        return Ok(ExitCode::SUCCESS);
    }
    let finished = robustness::finalize(std::slice::from_ref(&args.out), &args.out)?;
    drop(lock);
    report(&finished, &args.out, args.no_plots)?;
    Ok(ExitCode::SUCCESS)
}

/// `--engine both`: the run once per engine into DIR/rapier and DIR/mujoco,
/// then `engines.json` in DIR: both P(fall) and the samples whose verdicts differ.
fn both(args: &RunArgs) -> Result<ExitCode> {
    biped::crosscheck::mujoco_available()?;
    if args.shard.is_some() {
        bail!("--engine both with --shard: run each engine's shards with --engine rapier and --engine mujoco");
    }
    let lock = biped::store::lock_folder(&args.out)?;
    let mut summaries = Vec::new();
    for (engine, sub) in [(biped::sweep::Engine::Rapier, "rapier"), (biped::sweep::Engine::Mujoco, "mujoco")] {
        println!("== {sub}");
        let one = RunArgs { engine, out: args.out.join(sub), ..args.clone() };
        let code = run(&one)?;
        if code != ExitCode::SUCCESS {
            return Ok(code);
        }
        let json = args.out.join(sub).join(files::JSON);
        let text = std::fs::read_to_string(&json).with_context(|| format!("cannot read {}", json.display()))?;
        summaries.push(serde_json::from_str::<serde_json::Value>(&text)?);
    }
    // Per sample: the two verdicts (rows.csv's `fell`), joined on the sample index.
    let fell = |sub: &str| -> Result<std::collections::BTreeMap<String, String>> {
        let path = args.out.join(sub).join(files::ROWS);
        let mut r = csv::Reader::from_path(&path).with_context(|| format!("cannot read {}", path.display()))?;
        let h = r.headers()?.clone();
        let col = h.iter().position(|c| c == "fell").context("rows.csv has no `fell` column")?;
        let mut out = std::collections::BTreeMap::new();
        for row in r.records() {
            let row = row?;
            out.insert(row[0].to_string(), row[col].to_string());
        }
        Ok(out)
    };
    let (r, m) = (fell("rapier")?, fell("mujoco")?);
    let differ: Vec<&String> = r.iter().filter(|(i, v)| m.get(*i).is_some_and(|w| w != *v)).map(|(i, _)| i).collect();
    let compared = r.keys().filter(|i| m.contains_key(*i)).count();
    let doc = serde_json::json!({
        "p_fall": {"rapier": summaries[0]["p_fall"], "mujoco": summaries[1]["p_fall"]},
        "samples_compared": compared,
        "verdicts_differ": differ.len(),
        "samples_differing": differ,
    });
    biped::store::write_atomic(
        &args.out.join("engines.json"),
        (serde_json::to_string_pretty(&doc)? + "\n").as_bytes(),
    )?;
    drop(lock);
    println!("\nP(fall) by engine, the same {compared} robots:");
    println!("  rapier  {}", pct(&summaries[0]["p_fall"]));
    println!("  MuJoCo  {}", pct(&summaries[1]["p_fall"]));
    println!(
        "  verdicts differ on {} of {compared} samples; wrote {}",
        differ.len(),
        args.out.join("engines.json").display()
    );
    Ok(ExitCode::SUCCESS)
}

fn pct(p: &serde_json::Value) -> String {
    let f = |k: &str| p[k].as_f64().map_or("-".to_string(), |x| format!("{:.1} %", 100.0 * x));
    format!("{} ({} of {}; 95 % interval {} - {})", f("estimate"), p["count"], p["n"], f("lo"), f("hi"))
}

/// Pictures and the printed summary.
fn report(f: &robustness::Finished, out: &Path, no_plots: bool) -> Result<()> {
    let mut written = vec![files::ROWS.to_string(), files::JSON.to_string()];
    if out.join(files::WORST).exists() {
        written.push(files::WORST.to_string());
    }
    if !no_plots {
        written.extend(robustness::plots::write_all(f, out)?);
    }
    let s = &f.summary;
    println!(
        "robustness of {} over {} samples (seed {})",
        s["scenario"].as_str().unwrap_or(""),
        s["samples"],
        s["seed"]
    );
    println!("  classes              {}", s["classes"]);
    println!("  P(fall)              {}", pct(&s["p_fall"]));
    println!("  P(prediction held)   {}", pct(&s["p_prediction_held"]));
    println!("  P(balance lost)      {}", pct(&s["p_balance_lost"]));
    let noise = s["sensitivity"]["noise_level_abs_rho"].as_f64();
    println!("  most sensitive (|Spearman rho| with the outcome: falls, fall time, simulated margin):");
    if let Some(level) = noise.filter(|&l| l >= 1.0) {
        println!(
            "    noise level: with so few samples no rank correlation can be told from noise (|rho| ~ {level:.2} by chance)"
        );
    } else if let Some(level) = noise {
        println!(
            "    noise level: with {} parameters and these samples, pure noise reaches |rho| ~ {level:.2}; \
             below it a rank says nothing",
            s["sensitivity"]["ranking"].as_array().map_or(0, Vec::len)
        );
    }
    for r in s["sensitivity"]["ranking"].as_array().into_iter().flatten().take(5) {
        let rho = r["spearman_rho"].as_f64();
        let mark = match (rho, noise) {
            (Some(x), Some(level)) if x.abs() < level => " (noise)",
            _ => "",
        };
        println!(
            "    {:<36} rho {:>6}{mark}   P(fall) lowest quarter {}, highest {}",
            r["parameter"].as_str().unwrap_or(""),
            rho.map_or("-".into(), |x| format!("{x:.2}")),
            r["p_fall_lowest_quarter"]["estimate"].as_f64().map_or("-".into(), |x| format!("{:.0} %", 100.0 * x)),
            r["p_fall_highest_quarter"]["estimate"].as_f64().map_or("-".into(), |x| format!("{:.0} %", 100.0 * x)),
        );
    }
    if let Some(w) = s["worst"].as_object() {
        println!(
            "  worst sample         #{} ({}): replay with `biped simulate {}`",
            w["sample"],
            if w["fell"] == true {
                format!("fell at {:.3} s", w["fall_time_s"].as_f64().unwrap_or(0.0))
            } else {
                "upright".into()
            },
            out.join(files::WORST).display()
        );
    }
    println!("  wrote {} in {}", written.join(", "), out.display());
    Ok(())
}
