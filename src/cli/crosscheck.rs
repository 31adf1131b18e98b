//! `biped crosscheck SCENARIO`: the scenario's walk in rapier and in MuJoCo,
//! judged by the same monitors, side by side ([`biped::crosscheck`]).

use anyhow::{Context, Result};
use biped::crosscheck::{self, compare};
use biped::runner::outcome;
use biped::scenario::expect;
use biped_sim::SimRun;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::cli::exit::{EXIT_EXPECTATION, EXIT_NUMERICAL};

/// The text after `biped crosscheck --help`.
pub const AFTER_HELP: &str = "\
Both engines run the same Rust loop (servo law, protocol, pushes, measurements, monitors);
MuJoCo only steps and answers the geometry queries.

Without a scenario: the thesis walk. The gait, physics and servo flags are `biped simulate`'s and
override the scenario's, so a variant needs no file of its own, e.g.
  biped crosscheck --compliance-slope 4 --step-duration-s 2.5
(a scenario's [expect] is not checked when a flag changes it).

Files in --out: rapier/report.json and sim.csv; mujoco/model.xml (the MJCF generated from the
robot, as MuJoCo loaded it), mujoco/trace.csv (every step, the format of `simulate --trace`),
mujoco/timing.json, mujoco/report.json and sim.csv (judged by the same monitors as rapier's);
crosscheck.json (both values of every headline field, contact agreement, roll/pitch RMS difference,
the agreement criteria).

MuJoCo 3.17.0 is the cargo feature `mujoco` (off by default), linked against libmujoco:
  export MUJOCO_DYNAMIC_LINK_DIR=\"$(bash .ci/install-mujoco.sh | tail -1)\"
  export LD_LIBRARY_PATH=\"$MUJOCO_DYNAMIC_LINK_DIR\"
  cargo run --features mujoco -- crosscheck SCENARIO

--convergence adds each engine's runs at dt/2 and dt/4 (rapier also at twice its iterations) to
crosscheck.json (`convergence`); a verdict that changes with the step is not converged, and the
agreement is then not decided (exit 4).

--probe N runs the scenario N more times in each engine with every joint's start pose off by at
most --probe-deg (0.01 deg): an engine whose N runs do not all give one verdict is marginal
there (crosscheck.json `probe`), and the agreement is then not decided (exit 4): ask for P(fall)
over perturbed robots instead (`biped robustness --engine both`).

--drake continuous|discrete adds Drake 1.51 (pydrake) as a third engine behind the same loop
(drake/report.json, crosscheck.json `drake`): the ideal servo and the stated sole law only. Install
it with `bash .ci/install-drake.sh` (a venv of its own; BIPED_DRAKE_PYTHON names its interpreter).
The continuous plant is the converged reference and takes minutes per walk.

Exit codes: 0 the engines agree by the criteria of docs/crosscheck.md; 2 bad input; 4 they disagree (or a verdict did not converge);
5 either engine blew up (numerical failure); 6 I/O or environment;
7 this build has no MuJoCo, or --drake finds no pydrake (the message says how to get it).";

/// `biped crosscheck`.
#[derive(clap::Args, Debug)]
pub struct CrosscheckCmd {
    /// The scenario (positional) and gait flags, as `biped simulate` takes them.
    #[command(flatten)]
    pub gait: crate::cli::plan::GaitArgs,
    /// Physics, servo and controller flags, as `biped simulate` takes them.
    #[command(flatten)]
    pub physics: crate::cli::simulate::PhysicsArgs,
    /// Output folder [default: out/crosscheck/<scenario name>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print crosscheck.json instead of the side-by-side table.
    #[arg(long)]
    pub json: bool,
    /// A controlled experiment: change a MuJoCo setting (solref=0.005,1; solimp=..; cone=pyramidal;
    /// noslip_iterations=N; impratio=R; integrator=euler|implicit|implicitfast; drive=explicit;
    /// substeps=K). Never for a verdict: docs/crosscheck.md's table uses none.
    #[arg(long, value_name = "KEY=VALUE")]
    pub mujoco_set: Vec<String>,
    /// Also run each engine at dt/2 and dt/4 (rapier also at twice its solver iterations): a
    /// verdict that changes with the step is reported as not converged, never as a verdict.
    #[arg(long)]
    pub convergence: bool,
    /// Also run Drake (pydrake 1.51, `.ci/install-drake.sh`), the third engine: `continuous`
    /// (error-controlled RK3, the converged reference; slow: minutes per walk) or `discrete`
    /// (a time step of dt). The ideal servo and the stated sole law only.
    #[arg(long, value_name = "PLANT")]
    pub drake: Option<DrakePlantArg>,
    /// Also run N copies in each engine with a start pose off by at most --probe-deg per joint:
    /// is each engine's verdict firm (all N agree) or marginal?
    #[arg(long, value_name = "N")]
    pub probe: Option<usize>,
    /// The probe's start-pose error, deg per joint (uniform in +-DEG).
    #[arg(long, value_name = "DEG", default_value_t = crosscheck::probe::PROBE_AMPLITUDE_DEG)]
    pub probe_deg: f64,
}

/// `--drake`'s plant.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DrakePlantArg {
    /// Continuous time, RK3 with error control (accuracy 1e-4).
    Continuous,
    /// A discrete plant at the scenario's dt.
    Discrete,
}

/// Each engine's ladder of steps ([`crosscheck::convergence`]).
fn convergence(
    robot: &biped_model::Robot,
    plan: &biped_gait::Plan,
    physics: &biped::scenario::PhysicsSpec,
    experiment: &crosscheck::MujocoSettings,
    base: (&SimRun, &SimRun),
) -> Result<serde_json::Value> {
    use crosscheck::convergence::{StepRun, judge};
    let cfg = biped::runner::sim_config(physics);
    let (dt, n) = (cfg.solver.dt_s, cfg.solver.solver_iterations);
    let planned = base.0.report.predicted_distance_mm;
    let with = |dt_s: f64, iterations: usize| biped::scenario::PhysicsSpec {
        dt_s: Some(dt_s),
        solver_iterations: Some(iterations),
        ..physics.clone()
    };
    let mut rapier = vec![StepRun::of(&base.0.report, dt, n)];
    for (d, k) in [(dt / 2.0, n), (dt / 4.0, n), (dt, 2 * n)] {
        let run = biped::runner::simulate_physics(robot, plan, &with(d, k), None)?;
        rapier.push(StepRun::of(&run.report, d, k));
    }
    let mut mujoco = vec![StepRun::of(&base.1.report, dt, 1)];
    for d in [dt / 2.0, dt / 4.0] {
        let (run, _, _) = crosscheck::simulate_mujoco(robot, plan, &with(d, n), experiment, None)?;
        mujoco.push(StepRun::of(&run.report, d, 1));
    }
    let (r, m) = (judge(rapier, Some(planned)), judge(mujoco, Some(planned)));
    Ok(json!({"converged": r.converged && m.converged, "rapier": r, "mujoco": m}))
}

fn write_json(path: &Path, v: &serde_json::Value) -> Result<()> {
    std::fs::write(path, serde_json::to_string_pretty(v)? + "\n")
        .with_context(|| format!("cannot write {}", path.display()))
}

/// `report.json` of one engine, with the scenario's `[expect]` checked against it.
fn write_report(scenario: &biped::scenario::Scenario, plan: &biped_gait::Plan, run: &SimRun, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let checks = expect::check(&scenario.expect, &outcome(plan, Some(&run.report)));
    run.write_csv(dir.join("sim.csv"))?;
    write_json(&dir.join("report.json"), &biped::report::sim::report_json(scenario, run, &checks))
}

/// Runs `biped crosscheck`.
pub fn crosscheck(cmd: &CrosscheckCmd) -> Result<ExitCode> {
    let scenario = crate::cli::simulate::scenario(&cmd.gait, &cmd.physics)?;
    crate::cli::simulate::check_walk_duration(&scenario)?;
    let experiment = crosscheck::parse_experiment(&cmd.mujoco_set).map_err(|e| anyhow::anyhow!(e))?;
    // MuJoCo (and Drake, if asked for) first: without them nothing else is worth computing.
    crosscheck::mujoco_available()?;
    if cmd.drake.is_some() {
        biped_sim::engine::drake::drake_available(&biped_sim::engine::drake::drake_python())
            .map_err(|reason| crosscheck::CrosscheckError::DrakeMissing { reason })?;
    }
    let out = cmd.out.clone().unwrap_or_else(|| PathBuf::from("out/crosscheck").join(&scenario.name));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let robot = biped::runner::robot_for(&scenario)?;
    let plan = biped_gait::plan(&robot, &scenario.plan).map_err(|e| anyhow::anyhow!("{}: {e}", scenario.source))?;

    let (trace_r, cfg) = biped::runner::step_physics(&robot, &plan, &scenario.physics, None)
        .map_err(|e| anyhow::anyhow!("{}: {e}", scenario.source))?;
    let run_r = biped_sim::rejudge(&robot, &plan, &trace_r, &cfg.criteria())?;
    drop(trace_r);

    // The same physical robot, configuration and stream as rapier's.
    let (run_m, run_m_trace, timing) =
        crosscheck::simulate_mujoco(&robot, &plan, &scenario.physics, &experiment, Some(&out.join("mujoco")))
            .map_err(|e| anyhow::Error::new(e).context(format!("{}: MuJoCo", scenario.source)))?;

    write_report(&scenario, &plan, &run_r, &out.join("rapier"))?;
    write_report(&scenario, &plan, &run_m, &out.join("mujoco"))?;
    let c = compare::compare(&run_r, &run_m);
    let conv = if cmd.convergence {
        Some(convergence(&robot, &plan, &scenario.physics, &experiment, (&run_r, &run_m))?)
    } else {
        None
    };
    let converged = conv.as_ref().is_none_or(|v| v["converged"] == true);
    let probe = match cmd.probe {
        None | Some(0) => None,
        Some(n) => {
            // The scenario file's own [perturbation] stays under the probe's error.
            let text = match &cmd.gait.scenario {
                Some(path) => {
                    std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?
                }
                None => crate::cli::simulate::THESIS_WALK_TOML.to_string(),
            };
            let toml = biped::scenario::ScenarioToml::parse(&text, &scenario.source)?;
            let own = toml.perturbation.as_ref();
            let mut engines = Vec::new();
            for (name, engine) in [("rapier", biped::sweep::Engine::Rapier), ("mujoco", biped::sweep::Engine::Mujoco)] {
                let p = crosscheck::probe::run(engine, &scenario, own, &robot, &plan, n, cmd.probe_deg)
                    .map_err(|e| anyhow::anyhow!("--probe: {e}"))?;
                engines.push((name, p));
            }
            Some(engines)
        }
    };
    let probe_firm = probe.as_ref().is_none_or(|p| p.iter().all(|(_, e)| e.firm));
    let probe_json = probe.as_ref().map(|p| {
        let mut m = serde_json::Map::new();
        m.insert("amplitude_deg".into(), json!(cmd.probe_deg));
        m.insert("firm".into(), json!(probe_firm));
        for (name, e) in p {
            m.insert((*name).into(), json!(e));
        }
        serde_json::Value::Object(m)
    });
    let drake = match cmd.drake {
        None => None,
        Some(p) => {
            use biped_sim::engine::drake::{DrakePlant, DrakeSettings};
            let plant = match p {
                DrakePlantArg::Continuous => DrakePlant::Continuous,
                DrakePlantArg::Discrete => DrakePlant::Discrete,
            };
            let settings = DrakeSettings { plant, ..DrakeSettings::default() };
            let (run_d, wall) = crosscheck::simulate_drake(&robot, &plan, &scenario.physics, &settings)
                .map_err(|e| anyhow::Error::new(e).context(format!("{}: Drake", scenario.source)))?;
            write_report(&scenario, &plan, &run_d, &out.join("drake"))?;
            let (mut vr, mut vm) = (compare::compare(&run_r, &run_d), compare::compare(&run_m, &run_d));
            // compare() names its two sides rapier and MuJoCo: here the second is Drake.
            for c in &mut vr.criteria {
                c.actual = c.actual.replace("MuJoCo fell", "Drake fell");
            }
            for c in &mut vm.criteria {
                c.actual = c.actual.replace("MuJoCo fell", "Drake fell").replace("rapier fell", "MuJoCo fell");
            }
            let r = &run_d.report;
            Some(json!({
                "plant": format!("{plant:?}").to_lowercase(),
                "accuracy": settings.accuracy,
                "drake_version": biped_sim::engine::drake::DRAKE_VERSION,
                "fell": r.fell, "fall_time_s": r.fall_time_s, "fall_cause": r.fall_cause,
                "numerical_failure": r.numerical_failure,
                "distance_mm": r.distance_mm, "max_tilt_deg": r.max_tilt_deg,
                "lateral_drift_mm": r.lateral_drift_mm,
                "drake_wall_s": wall,
                "agrees_with_rapier": vr.agree, "criteria_vs_rapier": vr.criteria,
                "agrees_with_mujoco": vm.agree, "criteria_vs_mujoco": vm.criteria,
            }))
        }
    };
    let drake_agrees =
        drake.as_ref().is_none_or(|d| d["agrees_with_rapier"] == true && d["agrees_with_mujoco"] == true);
    let trace_m = out.join("mujoco/trace.csv");
    let file = std::fs::File::create(&trace_m).with_context(|| format!("cannot write {}", trace_m.display()))?;
    biped_sim::trace::write_trace(&run_m_trace, std::io::BufWriter::new(file), &trace_m.display().to_string())?;
    drop(run_m_trace);
    let doc = json!({
        "scenario": {"name": scenario.name, "source": scenario.source, "description": scenario.description},
        "comparison": c,
        "mujoco_timing": timing,
        "mujoco_set": experiment,
        "convergence": conv,
        "probe": probe_json,
        "drake": drake,
        "mujoco_settings": "timestep = rapier dt, integrator implicitfast, elliptic cones, condim 3, Newton solver, the soles on the stated contact law (forces from the loop; [contact] law = \"native\" for MuJoCo's own), other geoms solref/solimp defaults, stiff joint stops",
    });
    write_json(&out.join("crosscheck.json"), &doc)?;
    if cmd.json {
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        println!("crosscheck `{}` ({})", scenario.name, scenario.source);
        if !scenario.description.is_empty() {
            println!("  {}", scenario.description);
        }
        println!("  gait: {}", biped::report::plan::gait_line(&plan));
        println!(
            "  MuJoCo {}: {} steps in {:.2} s wall ({:.2} s in mj_step)\n",
            timing.mujoco_version, timing.steps, timing.loop_wall_s, timing.mj_step_wall_s
        );
        print!("{}", compare::summary(&c));
        if let Some(v) = &conv {
            println!("\n  convergence in the step (dt, dt/2, dt/4; rapier also 2x iterations):");
            for engine in ["rapier", "mujoco"] {
                let e = &v[engine];
                let runs: Vec<String> = e["runs"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .map(|r| {
                        let verdict = match r["fall_time_s"].as_f64() {
                            Some(t) => format!("fell {t:.3} s"),
                            None => format!("walked {:.1} mm", r["distance_mm"].as_f64().unwrap_or(f64::NAN)),
                        };
                        format!(
                            "{:.3} ms x{}: {verdict}",
                            r["dt_s"].as_f64().unwrap_or(0.0) * 1e3,
                            r["solver_iterations"]
                        )
                    })
                    .collect();
                let word = if e["converged"] == true { "converged" } else { "NOT CONVERGED" };
                println!("    {engine:7} {word:14} {}", runs.join("; "));
                for reason in e["reasons"].as_array().into_iter().flatten() {
                    println!("            {}", reason.as_str().unwrap_or(""));
                }
            }
            if !converged {
                println!("  a verdict changes with the step: the engines' agreement is not decided");
            }
        }
        if let Some(p) = &probe {
            println!("\n  the verdict under a start pose off by up to {} deg per joint:", cmd.probe_deg);
            for (engine, e) in p {
                let word = if e.firm { "firm" } else { "MARGINAL" };
                println!("    {engine:7} {word:14} {}", e.line());
            }
            if !probe_firm {
                println!(
                    "  a marginal verdict is not a verdict: the agreement is not decided (ask for P(fall): \
                     biped robustness --engine both)"
                );
            }
        }
        if let Some(d) = &drake {
            let verdict = match d["fall_time_s"].as_f64() {
                Some(t) => format!("fell at {t:.3} s ({})", d["fall_cause"].as_str().unwrap_or("")),
                None => format!("walked {:.1} mm", d["distance_mm"].as_f64().unwrap_or(f64::NAN)),
            };
            println!(
                "\n  Drake {} ({} plant): {verdict}, max tilt {:.2} deg ({:.1} s in Drake)",
                d["drake_version"].as_str().unwrap_or(""),
                d["plant"].as_str().unwrap_or(""),
                d["max_tilt_deg"].as_f64().unwrap_or(f64::NAN),
                d["drake_wall_s"].as_f64().unwrap_or(0.0)
            );
            for (who, key) in [("rapier", "agrees_with_rapier"), ("MuJoCo", "agrees_with_mujoco")] {
                println!("    with {who:7} {}", if d[key] == true { "agree" } else { "DISAGREE" });
            }
        }
        println!("\n  wrote {}/crosscheck.json, rapier/ and mujoco/", out.display());
    }
    Ok(if c.numerical_failure.rapier || c.numerical_failure.mujoco {
        ExitCode::from(EXIT_NUMERICAL)
    } else if !c.agree || !converged || !drake_agrees || !probe_firm {
        ExitCode::from(EXIT_EXPECTATION)
    } else {
        ExitCode::SUCCESS
    })
}
