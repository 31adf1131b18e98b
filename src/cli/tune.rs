//! `biped tune SCENARIO --space FILE --trials N --samples M`: the walk most
//! likely to succeed in a space of gait and servo parameters ([`biped::tune`]).

use anyhow::{Context, Result, bail};
use biped::sweep::Engine;
use biped::tune::{self, Sampler, Status, TrialRecord, TuneSetup, TuneSpec};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// The text after `biped tune --help`.
pub const AFTER_HELP: &str = "\
The space file (TOML) gives each parameter's key, kind and range:
  [params.step_duration_s]   kind = \"continuous\", min = 2.0, max = 4.0
  [params.steps]             kind = \"integer\", min = 3, max = 5
  [params.compliance_slope]  kind = \"ordinal\", values = [2, 4, 8, 16, 32]
  [params.interp]            kind = \"categorical\", values = [\"cubic\", \"bspline\"]
(keys: those of `biped sweep --grid`; a joint group's control table hips_KEY, knees_KEY, ankles_KEY for
compliance_slope, compliance_margin, punch, torque_limit, p_gain; the stabiliser's gains tilt_ankle, tilt_hip,
rate_ankle_s, rate_hip_s, cop_damping_nm_s_per_rad, sag_gain_per_s (one of them turns it on); and interp).
Example: scenarios/tune/thesis-walk.toml.

Each trial's objective is the lower end of the 95 % Wilson interval of P(walk) over --samples perturbed
robots (the scenario's [uncertainty] or --uncertainty's; the same robots in every trial), the worse
engine's with --engine both; ties go to the faster gait, then the larger static margin. A plan the robot
cannot follow, or not statically stable, costs no physics. The best three are re-run on fresh robots
with --recheck-samples; the winner is the best re-run.

Output in --out: trials.jsonl (one trial per line, appended and fsynced: run the same command again to
resume, or with a larger --trials to extend), trials.csv, study.json, best.toml (`biped simulate
best.toml` replays the winner; `biped robustness best.toml --samples N` measures it), best-servo.csv
(the servo export of its plan), best-control-table.csv (the control table to flash per servo ID),
history.png (each trial's objective, the best so far) and importance.png (|Spearman rho| of each
parameter with the objective).

Exit codes: 0 done; 2 bad input (scenario, space, uncertainty, a folder of another study);
6 I/O or environment (the folder locked by another run); 7 --engine mujoco|both without MuJoCo.";

/// `biped tune` flags.
#[derive(clap::Args, Debug, Clone)]
pub struct TuneArgs {
    /// The base scenario (TOML): everything the space does not vary.
    #[arg(value_name = "SCENARIO")]
    scenario: PathBuf,
    /// The search space (TOML, see below).
    #[arg(long, value_name = "FILE")]
    space: PathBuf,
    /// Number of trials.
    #[arg(long, value_name = "N")]
    trials: usize,
    /// Perturbed robots per trial.
    #[arg(long, value_name = "M", default_value_t = 20)]
    samples: usize,
    /// Robots per re-run of the best trials [default: 2 x --samples].
    #[arg(long, value_name = "M")]
    recheck_samples: Option<usize>,
    /// Take the [uncertainty] table from this file instead of the scenario's.
    #[arg(long, value_name = "FILE")]
    uncertainty: Option<PathBuf>,
    /// The robot: a built-in one (thesis, darwin-op, wolfgang-op), a robot.toml or a URDF
    /// file [default: the scenario's, or thesis].
    #[arg(long, value_name = "NAME|FILE")]
    robot: Option<String>,
    /// The engine of every walk: rapier, mujoco, or both (the worse of the two counts).
    #[arg(long, value_enum, default_value = "rapier")]
    engine: Engine,
    /// How the next point is chosen: tpe, or random (the baseline).
    #[arg(long, value_enum, default_value = "tpe")]
    sampler: Sampler,
    /// Threads for a trial's samples [default: all cores]; the study is the same for any count.
    #[arg(long, value_name = "J")]
    jobs: Option<usize>,
    /// Seed of the sampler and of the robots.
    #[arg(long, default_value_t = 0, value_name = "S")]
    seed: u64,
    /// Output folder.
    #[arg(long, default_value = "out/tune", value_name = "DIR")]
    out: PathBuf,
    /// Skip the PNG pictures (history.png, importance.png).
    #[arg(long)]
    no_plots: bool,
}

fn read(path: &Path, what: &str) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("cannot read {what} {}", path.display()))
}

/// The stored trials of a study folder (a torn last line dropped).
fn read_trials(path: &Path) -> Result<Vec<TrialRecord>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    let complete = match text.rfind('\n') {
        Some(i) => &text[..=i],
        None => "",
    };
    if complete.len() < text.len() {
        // A kill mid-line: keep the whole lines (write new, then rename).
        biped::store::write_atomic(path, complete.as_bytes())?;
    }
    complete
        .lines()
        .enumerate()
        .map(|(i, l)| {
            serde_json::from_str(l)
                .with_context(|| format!("{} line {}: not a trial of this study (damaged?)", path.display(), i + 1))
        })
        .collect()
}

/// `biped tune`.
pub fn tune(args: &TuneArgs) -> Result<ExitCode> {
    if args.trials == 0 || args.trials > 100_000 {
        bail!("--trials {}: expected 1 to 100000 trials", args.trials);
    }
    if args.samples == 0 || args.samples > 100_000 {
        bail!("--samples {}: expected 1 to 100000 robots per trial", args.samples);
    }
    let recheck = args.recheck_samples.unwrap_or(2 * args.samples);
    if recheck == 0 || recheck > 1_000_000 {
        bail!("--recheck-samples {recheck}: expected 1 to 1000000 robots");
    }
    let jobs = crate::cli::sweep::jobs(args.jobs)?;
    let engines: Vec<Engine> = match args.engine {
        Engine::Both => vec![Engine::Rapier, Engine::Mujoco],
        e => vec![e],
    };
    let spec = TuneSpec {
        scenario_source: args.scenario.display().to_string(),
        scenario_toml: crate::cli::plan::scenario_text(&args.scenario, args.robot.as_deref())?,
        scenario_dir: args.scenario.parent().map(Path::to_path_buf),
        space_source: args.space.display().to_string(),
        space_toml: read(&args.space, "space file")?,
        uncertainty_source: args.uncertainty.as_ref().map(|p| p.display().to_string()),
        uncertainty_toml: args.uncertainty.as_ref().map(|p| read(p, "uncertainty file")).transpose()?,
        samples: args.samples,
        seed: args.seed,
        engines: engines.iter().map(|e| e.spec_name().unwrap_or_else(|| "rapier".into())).collect(),
        sampler: args.sampler,
    };
    let setup = TuneSetup::new(spec)?;
    for e in &setup.engines {
        e.check_available()?;
    }
    let lock = biped::store::lock_folder(&args.out)?;
    let out = lock.folder().to_path_buf();
    // The same study resumes; another is refused.
    let spec_path = out.join("study-spec.json");
    match std::fs::read_to_string(&spec_path) {
        Ok(text) => {
            let stored: TuneSpec = serde_json::from_str(&text)
                .with_context(|| format!("{}: not a study's spec (damaged?)", spec_path.display()))?;
            if stored != setup.spec {
                bail!(
                    "{} holds another study (scenario, space, uncertainty, samples, seed, engine or sampler differ): use another --out",
                    out.display()
                );
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            biped::store::write_atomic(&spec_path, (serde_json::to_string_pretty(&setup.spec)? + "\n").as_bytes())?;
        }
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", spec_path.display())),
    }
    let jsonl = out.join("trials.jsonl");
    let done = read_trials(&jsonl)?;
    let resumed = done.len();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build()?;
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&jsonl)
        .with_context(|| format!("cannot open {}", jsonl.display()))?;
    eprintln!(
        "tune: {} trials ({} done) of {} over {} parameters, {} robots each in {}, sampler {:?}, seed {}, {jobs} threads, out {}",
        args.trials,
        resumed.min(args.trials),
        setup.spec.scenario_source,
        setup.space.params.len(),
        args.samples,
        setup.spec.engines.join(" + "),
        args.sampler,
        args.seed,
        out.display()
    );
    let start = Instant::now();
    let trials = tune::run_study(
        &setup.space,
        args.sampler,
        args.seed,
        args.trials,
        done,
        |i, point, best| {
            let s = pool.install(|| tune::evaluate(&setup, point, args.samples, args.seed, best));
            let shown: Vec<String> = setup
                .space
                .params
                .iter()
                .zip(point)
                .map(|(p, v)| match v {
                    tune::Value::Number(x) => format!("{} {}", p.key, (x * 1e3).round() / 1e3),
                    tune::Value::Name(n) => format!("{} {n}", p.key),
                })
                .collect();
            eprintln!(
                "  trial {i:>4}: {:<20} {:>7}  [{}]{}",
                s.status.name(),
                if s.status == Status::Ok { format!("{:.3}", s.objective) } else { "-".into() },
                shown.join(", "),
                if s.stopped_early { "  (stopped early)" } else { "" }
            );
            s
        },
        |t| {
            let line = serde_json::to_string(t)? + "\n";
            file.write_all(line.as_bytes()).with_context(|| format!("cannot append to {}", jsonl.display()))?;
            file.sync_data().with_context(|| format!("cannot sync {}", jsonl.display()))?;
            Ok(())
        },
    )?;
    let trials = &trials[..args.trials.min(trials.len())];
    let wall = start.elapsed().as_secs_f64();
    write_trials_csv(&setup, trials, &out.join("trials.csv"))?;
    if !args.no_plots {
        tune::plots::write_all(
            &setup.space,
            trials,
            &format!("{} ({:?})", setup.spec.scenario_source, args.sampler),
            &out,
        )?;
    }

    // The best few again, on fresh robots with more samples.
    let recheck_seed = args.seed.wrapping_add(1_000_003);
    let ranked: Vec<&TrialRecord> =
        tune::ranked(trials).into_iter().filter(|t| t.score.status == Status::Ok).take(tune::RECHECK_BEST).collect();
    eprintln!(
        "tune: {} trials in {wall:.0} s; re-running the best {} on {recheck} fresh robots",
        trials.len(),
        ranked.len()
    );
    let mut rechecked: Vec<(&TrialRecord, tune::Score)> = ranked
        .iter()
        .map(|t| (*t, pool.install(|| tune::evaluate(&setup, &t.point, recheck, recheck_seed, None))))
        .collect();
    rechecked.sort_by(|a, b| {
        b.1.objective
            .total_cmp(&a.1.objective)
            .then(b.1.speed_m_per_s.total_cmp(&a.1.speed_m_per_s))
            .then(a.0.trial.cmp(&b.0.trial))
    });
    let summary = study_json(&setup, trials, &rechecked, recheck, recheck_seed, wall);
    biped::store::write_atomic(&out.join("study.json"), (serde_json::to_string_pretty(&summary)? + "\n").as_bytes())?;
    match rechecked.first() {
        None => {
            println!("no trial had a plan the robot can follow statically: nothing to hand out (trials.csv has why)");
        }
        Some((winner, score)) => {
            write_best(&setup, winner, score, recheck, &out)?;
            print_summary(&setup, winner, score, trials.len(), &out);
        }
    }
    drop(lock);
    Ok(ExitCode::SUCCESS)
}

fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

fn write_trials_csv(setup: &TuneSetup, trials: &[TrialRecord], path: &Path) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = vec!["trial".into()];
    header.extend(setup.space.params.iter().map(|p| p.key.clone()));
    header.extend(["status", "objective", "speed_mm_s", "margin_mm", "stopped_early"].map(String::from));
    for e in &setup.spec.engines {
        header.extend([format!("{e}_walks"), format!("{e}_n"), format!("{e}_p_walk_lo"), format!("{e}_p_walk_hi")]);
    }
    header.push("note".into());
    w.write_record(&header)?;
    for t in trials {
        let s = &t.score;
        let mut row = vec![t.trial.to_string()];
        row.extend(t.point.iter().map(ToString::to_string));
        row.extend([
            s.status.name().to_string(),
            format!("{:.6}", s.objective),
            format!("{:.3}", s.speed_m_per_s * 1e3),
            format!("{:.3}", s.margin_m * 1e3),
            u8::from(s.stopped_early).to_string(),
        ]);
        for k in 0..setup.spec.engines.len() {
            match s.engines.get(k) {
                Some(e) => {
                    let (lo, hi) = e.interval();
                    row.extend([e.walks.to_string(), e.n.to_string(), format!("{lo:.6}"), format!("{hi:.6}")]);
                }
                None => row.extend(std::iter::repeat_n(String::new(), 4)),
            }
        }
        row.push(s.note.clone());
        w.write_record(&row)?;
    }
    biped::store::write_atomic(path, &w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?)?;
    Ok(())
}

fn point_json(setup: &TuneSetup, t: &TrialRecord) -> serde_json::Value {
    setup.space.params.iter().zip(&t.point).map(|(p, v)| (p.key.clone(), serde_json::to_value(v).unwrap())).collect()
}

fn score_json(setup: &TuneSetup, s: &tune::Score) -> serde_json::Value {
    let engines: serde_json::Map<String, serde_json::Value> = setup
        .spec
        .engines
        .iter()
        .zip(&s.engines)
        .map(|(name, e)| {
            let (lo, hi) = e.interval();
            (
                name.clone(),
                serde_json::json!({"walks": e.walks, "n": e.n, "p_walk_lo": lo, "p_walk_hi": hi,
                    "p_fall_estimate": 1.0 - e.walks as f64 / e.n.max(1) as f64, "p_fall_lo": 1.0 - hi, "p_fall_hi": 1.0 - lo}),
            )
        })
        .collect();
    serde_json::json!({"status": s.status.name(), "objective": s.objective, "speed_mm_s": s.speed_m_per_s * 1e3,
        "margin_mm": s.margin_m * 1e3, "stopped_early": s.stopped_early, "engines": engines, "note": s.note})
}

fn study_json(
    setup: &TuneSetup,
    trials: &[TrialRecord],
    rechecked: &[(&TrialRecord, tune::Score)],
    recheck: usize,
    recheck_seed: u64,
    wall_s: f64,
) -> serde_json::Value {
    let count = |st: Status| trials.iter().filter(|t| t.score.status == st).count();
    let best_so_far: Vec<f64> = trials
        .iter()
        .scan(f64::NEG_INFINITY, |b, t| {
            *b = b.max(t.score.objective);
            Some(*b)
        })
        .collect();
    serde_json::json!({
        "spec": {"scenario": setup.spec.scenario_source, "space": setup.spec.space_source,
            "uncertainty": setup.spec.uncertainty_source, "samples": setup.spec.samples, "seed": setup.spec.seed,
            "engines": setup.spec.engines, "sampler": setup.spec.sampler},
        "space": setup.space.params,
        "objective": "lower end of the 95 % Wilson interval of P(walk) over the perturbed robots, the worse engine's; ties: speed, then static margin",
        "trials": trials.len(),
        "by_status": {"ok": count(Status::Ok), "infeasible": count(Status::Infeasible),
            "statically_unstable": count(Status::StaticallyUnstable), "error": count(Status::Error)},
        "stopped_early": trials.iter().filter(|t| t.score.stopped_early).count(),
        "importance": tune::plots::importance(&setup.space, trials).into_iter().map(|(k, rho)| serde_json::json!({"key": k, "abs_spearman_rho": rho})).collect::<Vec<_>>(),
        "best_so_far": best_so_far,
        "recheck": {"samples": recheck, "seed": recheck_seed, "trials": rechecked.iter().map(|(t, s)| serde_json::json!({
            "trial": t.trial, "point": point_json(setup, t), "study": score_json(setup, &t.score), "recheck": score_json(setup, s)})).collect::<Vec<_>>()},
        "winner": rechecked.first().map(|(t, s)| serde_json::json!({"trial": t.trial, "point": point_json(setup, t), "score": score_json(setup, s)})),
        "wall_time_s": wall_s,
    })
}

fn write_best(setup: &TuneSetup, winner: &TrialRecord, score: &tune::Score, recheck: usize, out: &Path) -> Result<()> {
    let mut t = setup.scenario_toml(&winner.point);
    t.name = Some(format!("{}-tuned", t.name.clone().unwrap_or_else(|| "scenario".into())));
    t.description = Some(format!("The winner (trial {}) of `biped tune {}`", winner.trial, setup.spec.scenario_source));
    t.expect = Default::default();
    if let Some(u) = &setup.uncertainty {
        t.uncertainty = Some(u.1.clone());
    }
    t.absolute_robot_paths(setup.spec.scenario_dir.as_deref());
    let values: Vec<String> =
        setup.space.params.iter().zip(&winner.point).map(|(p, v)| format!("{} = {v}", p.key)).collect();
    let mut head = format!(
        "# The winner of `biped tune {} --space {} --samples {} --seed {}` (trial {}): {}.\n",
        setup.spec.scenario_source,
        setup.spec.space_source,
        setup.spec.samples,
        setup.spec.seed,
        winner.trial,
        values.join(", ")
    );
    for (name, e) in setup.spec.engines.iter().zip(&score.engines) {
        let (lo, hi) = e.interval();
        head += &format!(
            "# Re-run on {recheck} fresh robots in {name}: walks {} of {} (P(fall) {}, 95 % interval {} - {}).\n",
            e.walks,
            e.n,
            pct(1.0 - e.walks as f64 / e.n.max(1) as f64),
            pct(1.0 - hi),
            pct(1.0 - lo)
        );
    }
    head += "# Replay: biped simulate THIS_FILE; measure: biped robustness THIS_FILE --samples N.\n\n";
    biped::store::write_atomic(&out.join("best.toml"), (head + &toml::to_string(&t)?).as_bytes())?;
    let scenario = biped::scenario::Scenario::resolve(t, "best.toml", setup.spec.scenario_dir.as_deref())?;
    let plan = biped_gait::plan(&setup.robot, &scenario.plan)?;
    let ids = biped_sim::servo::stream::DEFAULT_SERVO_IDS;
    let units = scenario.physics.servo.model.units();
    biped::report::plan::write_servo_csv(&plan, &setup.robot, &ids, &units, &out.join("best-servo.csv"))?;
    // The control table to flash, per servo ID: each series' own registers.
    let csv = match &scenario.physics.servo.model {
        biped_sim::ServoModel::Dx117 { servos, .. } => {
            let names: Vec<String> =
                setup.robot.legs().iter().flat_map(|l| l.joints.iter().map(|j| j.name.clone())).collect();
            control_table_csv(&ids, &names, servos)
        }
        biped_sim::ServoModel::Ideal(_) => CONTROL_TABLE_HEADER.to_string(),
    };
    biped::store::write_atomic(&out.join("best-control-table.csv"), csv.as_bytes())?;
    Ok(())
}

/// The header of `best-control-table.csv`.
const CONTROL_TABLE_HEADER: &str = "id,joint,model,cw_compliance_margin,ccw_compliance_margin,cw_compliance_slope,\
     ccw_compliance_slope,punch,torque_limit,p_gain,pwm_limit\n";

/// `best-control-table.csv`: per servo ID its type and the registers its series
/// has, blank where it has none: the DX series' compliance margins (addresses
/// 26, 27), slopes (28, 29), punch (48) and torque limit (34); the MX series' P
/// gain (28) and torque limit (34); the X series' Position P Gain (84) and PWM
/// Limit (36).
fn control_table_csv(ids: &[u8; 12], names: &[String], servos: &[biped_sim::servo::Dx117; 12]) -> String {
    use biped_sim::servo::ServoSeries;
    let mut csv = CONTROL_TABLE_HEADER.to_string();
    for (i, s) in servos.iter().enumerate() {
        let c = &s.control;
        let p = s.p_gain.map_or(String::new(), |p| p.to_string());
        let row = match s.kind.series() {
            ServoSeries::Dx => format!(
                "{},{},{},{},{},{},,",
                c.cw_margin, c.ccw_margin, c.cw_slope, c.ccw_slope, c.punch, c.torque_limit
            ),
            ServoSeries::Mx => format!(",,,,,{},{p},", c.torque_limit),
            ServoSeries::X => format!(",,,,,,{p},{}", s.pwm_limit.unwrap_or(biped_sim::servo::X_PWM_FULL)),
        };
        let name = names.get(i).map_or("", String::as_str);
        csv += &format!("{},{name},{},{row}\n", ids[i], s.kind.key());
    }
    csv
}

fn print_summary(setup: &TuneSetup, winner: &TrialRecord, score: &tune::Score, n: usize, out: &Path) {
    println!("tune of {} over {n} trials", setup.spec.scenario_source);
    for (p, v) in setup.space.params.iter().zip(&winner.point) {
        println!("  {:<22} {v}", p.key);
    }
    for (name, e) in setup.spec.engines.iter().zip(&score.engines) {
        let (lo, hi) = e.interval();
        println!(
            "  P(fall) in {name:<7} {} ({} of {} fresh robots fell; 95 % interval {} - {})",
            pct(1.0 - e.walks as f64 / e.n.max(1) as f64),
            e.n - e.walks,
            e.n,
            pct(1.0 - hi),
            pct(1.0 - lo)
        );
    }
    println!("  speed {:.1} mm/s, static margin {:.1} mm", score.speed_m_per_s * 1e3, score.margin_m * 1e3);
    println!(
        "  wrote best.toml (replay: biped simulate {}), best-servo.csv, best-control-table.csv, study.json, trials.csv in {}",
        out.join("best.toml").display(),
        out.display()
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use biped_sim::servo::ServoKind;

    #[test]
    fn the_control_table_to_flash_has_each_series_own_registers() {
        let mut servos = [ServoKind::Mx106.servo(); 12];
        servos[3].kind = ServoKind::Xh540W270;
        servos[3] = biped_sim::servo::Dx117 { p_gain: Some(1600), ..ServoKind::Xh540W270.servo() };
        servos[0] = biped_sim::servo::Dx117 { p_gain: Some(64), ..servos[0] };
        servos[6] = biped_sim::servo::Dx117::default();
        let names: Vec<String> = (0..12).map(|i| format!("j{i}")).collect();
        let csv = control_table_csv(&biped_sim::servo::stream::DEFAULT_SERVO_IDS, &names, &servos);
        let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), 13);
        assert!(rows.iter().all(|r| r.len() == rows[0].len()), "{csv}");
        let col = |name: &str| rows[0].iter().position(|h| *h == name).unwrap();
        // An MX-106: P gain and torque limit, no compliance.
        assert_eq!(
            (rows[1][col("model")], rows[1][col("p_gain")], rows[1][col("torque_limit")]),
            ("mx106", "64", "1023")
        );
        assert_eq!(rows[1][col("cw_compliance_slope")], "");
        // An XH540-W270: its P gain and PWM limit, no torque limit.
        assert_eq!(
            (rows[4][col("model")], rows[4][col("p_gain")], rows[4][col("pwm_limit")]),
            ("xh540-w270", "1600", "885")
        );
        assert_eq!(rows[4][col("torque_limit")], "");
        // A DX-117: the compliance registers, no P gain.
        assert_eq!(
            (rows[7][col("cw_compliance_slope")], rows[7][col("punch")], rows[7][col("p_gain")]),
            ("32", "32", "")
        );
    }
}
