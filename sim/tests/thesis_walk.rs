//! The thesis's reference walk (spec section 9: h 20, l 30, s 50, d 40 mm,
//! 4 steps, cubic spline every 20 ms) executed in physics at the crate's
//! defaults, friction 0.8, on the ideal servo, at **3 s per step**: at the
//! thesis's 2 s it falls under the stated sole contact law (1.97 s in rapier,
//! 1.96 s in MuJoCo, 2.04 s in Drake's continuous reference: docs/crosscheck.md),
//! and these tests are about a walk that completes. Run with `--nocapture` to
//! see the measured numbers.

use std::sync::OnceLock;

use biped_gait::{Plan, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::{SimConfig, SimRun, simulate};

fn thesis() -> &'static (Robot, Plan) {
    static THESIS: OnceLock<(Robot, Plan)> = OnceLock::new();
    THESIS.get_or_init(|| {
        let robot = Robot::thesis();
        let mut cfg = PlanConfig::thesis();
        cfg.params.step_duration_s = 3.0;
        let plan = plan(&robot, &cfg).expect("the thesis plan at 3 s per step is valid");
        (robot, plan)
    })
}

fn run(cfg: &SimConfig) -> SimRun {
    let (robot, plan) = thesis();
    simulate(robot, plan, cfg).expect("valid input")
}

/// The default run, shared by the tests of this file.
fn default_run() -> &'static SimRun {
    static RUN: OnceLock<SimRun> = OnceLock::new();
    RUN.get_or_init(|| run(&SimConfig::ideal()))
}

#[test]
fn thesis_walk_stays_upright_and_walks_the_planned_distance() {
    let r = &default_run().report;
    println!("{}", serde_json::to_string_pretty(r).unwrap());
    assert!(!r.numerical_failure, "numerical failure: {:?}", r.numerical_failure_message);
    assert!(!r.fell, "fell at {:?} s: {:?}", r.fall_time_s, r.fall_cause);
    assert!(r.completed);
    // The plan's forward travel: (steps - 1) x l = 3 x 30 mm.
    // (90.47 mm at 3 s per step: the plan's feet move against each other in
    // double support and the predicted travel integrates their mean; issue 23.)
    assert!((r.predicted_distance_mm - 90.0).abs() < 1.0, "planned {} mm", r.predicted_distance_mm);
    // 10 mm: where a foot lands is kinematic, but relative to a torso that
    // leans by up to ~4 deg while the robot rocks and sags with the servos'
    // compliance; 0.5 deg of pitch at touch-down is 2 mm over the 0.23 m leg,
    // so ~2 mm per step over 4 steps, plus the ~2 mm that rapier lets a loaded
    // sole creep in an episode (see the crate docs' limitations).
    assert!((r.distance_mm - 90.0).abs() < 10.0, "walked {:.1} mm, planned 90 mm", r.distance_mm);
    // Straight: a few mm sideways, a degree or so of yaw.
    assert!(r.lateral_drift_mm.abs() < 10.0, "drifted {:.1} mm sideways", r.lateral_drift_mm);
    assert!(r.yaw_drift_deg.abs() < 3.0, "turned {:.2} deg", r.yaw_drift_deg);
    // Slip (1.8 / 2.0 mm) and tilt (4.4 deg) are characterisations, set after
    // seeing the runs: pinned in tests/characterisation/scenarios.json
    // (thesis-walk-ideal-servo), not bounded here (issue 23).
    // Servos far from their limit: the static gait needs < 2 N m.
    assert!(r.max_torque_nm < 3.0 && r.torque_saturation_ratio == 0.0, "torque {} N m", r.max_torque_nm);
}

#[test]
fn thesis_walk_static_prediction_fails_by_rocking_not_by_falling() {
    // The plan is statically stable throughout (margin >= 17.6 mm), but it does
    // not start at rest: the spline's first joint velocities move the body
    // sideways at 0.13 m/s from t = 0, and the robot rocks onto its right foot
    // at once (the left sole lifts within 10 ms). In every weight shift the
    // spline then puts the unloading foot up to 3.3 mm below ground height (and
    // the foot that has just landed as much: docs/plan.md); its
    // leg pushes the robot onto the stance sole's outer edge and the other foot
    // lifts before the plan lifts it. It does not fall. This guards that
    // finding: should it change, the crate docs' account of the thesis walk is
    // stale.
    let r = &default_run().report;
    assert!(r.predicted_statically_stable);
    // (Its value, 17.6 mm, is a characterisation: tests/characterisation/plans.json.)
    assert!(r.predicted_min_margin_mm > 0.0, "plan margin {}", r.predicted_min_margin_mm);
    assert!(!r.prediction_held);
    let tip = r.first_tip_s.expect("a planned stance foot lifts");
    assert!(tip < 0.05, "first tipping at {tip} s");
    assert_eq!(r.first_disagreement_s, Some(tip));
    assert!(r.first_disagreement.as_deref().unwrap_or("").contains("left"), "{:?}", r.first_disagreement);
    // It rocks (the tipping above); how far (4.4 deg) is a characterisation
    // (tests/characterisation/scenarios.json).
    // Rocked onto one foot, the COG leaves the one-foot polygon: the simulated
    // static margin goes negative although the plan's never does.
    assert!(r.simulated_min_margin_mm.unwrap() < 0.0);
}

#[test]
fn halving_the_timestep_keeps_the_outcome() {
    // Surprise, found when this file moved to 3 s per step under the stated
    // sole contact law: that walk is NOT converged in dt (walks 91.1 mm at 0.5
    // ms, falls at 0.25 ms). So the convergence claim is checked where
    // `biped crosscheck --convergence` found it holds in both engines: the
    // B-spline plan with the torso 20 % heavier (scenarios/heavy-torso-bspline.toml:
    // 87.6 / 87.8 / 87.7 mm at 0.5 / 0.25 / 0.125 ms), 2 s per step.
    let robot = Robot::thesis();
    let p = plan(&robot, &PlanConfig { interp: biped_gait::Interpolation::BSpline, ..PlanConfig::thesis() }).unwrap();
    let dt = SimConfig::default().solver.dt_s;
    let at = |dt_s: f64| {
        simulate(
            &robot,
            &p,
            &SimConfig {
                solver: biped_sim::SolverOptions { dt_s, ..Default::default() },
                physical: biped_sim::PhysicalSetup { torso_mass_scale: 1.2, ..SimConfig::ideal().physical },
                ..SimConfig::ideal()
            },
        )
        .unwrap()
        .report
    };
    let (coarse, fine) = (at(dt), at(dt / 2.0));
    let change = (fine.distance_mm - coarse.distance_mm) / coarse.distance_mm;
    println!(
        "dt {:.2} ms: fell {}, {:.2} mm; dt / 2: fell {}, {:.2} mm ({:+.2} %); max tilt {:.2} / {:.2} deg",
        dt * 1e3,
        coarse.fell,
        coarse.distance_mm,
        fine.fell,
        fine.distance_mm,
        change * 100.0,
        coarse.max_tilt_deg,
        fine.max_tilt_deg
    );
    assert!(!fine.numerical_failure && !coarse.numerical_failure);
    assert_eq!(fine.fell, coarse.fell, "the outcome depends on the timestep");
    // The crate docs say "by about 1 %". 2 % is that claim with room for the
    // step-to-step noise; it was set after a measurement, so it guards the order
    // of magnitude, not a derived bound.
    assert!(change.abs() < 0.02, "distance changed by {:.2} %", change * 100.0);
}

#[test]
fn same_run_twice_is_identical() {
    let first = default_run();
    let second = run(&SimConfig::ideal());
    let strip = |r: &biped_sim::SimReport| {
        let mut v = serde_json::to_value(r).unwrap();
        let o = v.as_object_mut().unwrap();
        for wall in ["wall_time_s", "steps_per_wall_s", "realtime_factor"] {
            assert!(o.remove(wall).is_some(), "{wall} is in the report");
        }
        v
    };
    assert_eq!(strip(&first.report), strip(&second.report), "two runs of the same input differ");
    assert!(first.csv_bytes() == second.csv_bytes(), "the CSVs differ");
    assert_eq!(first.samples.len(), 601 + 50 + 25, "settle 1 s + walk 12 s + hold 0.5 s every 20 ms");
}

/// The stored run: written as `trace.csv`, read back and judged again, it gives
/// the same report and samples as the run in memory (the file's floats round-trip),
/// and stricter criteria re-judge it without stepping.
#[test]
fn a_stored_run_rejudges_to_the_same_report() {
    let (robot, plan) = thesis();
    let cfg = SimConfig::ideal();
    let (run, trace) = biped_sim::simulate_traced(robot, plan, &cfg, None).expect("valid input");
    let mut bytes = Vec::new();
    biped_sim::trace::write_trace(&trace, &mut bytes, "memory").unwrap();
    let back = biped_sim::trace::read_trace(std::io::Cursor::new(&bytes), "memory").unwrap();
    assert_eq!(back.meta, trace.meta, "the trace's metadata does not round-trip");
    assert_eq!(back.steps.len(), trace.steps.len());
    if let Some(n) = (0..trace.steps.len()).find(|&n| back.steps[n] != trace.steps[n]) {
        panic!("step {n} does not round-trip:\n{:?}\n{:?}", back.steps[n], trace.steps[n]);
    }
    let again = biped_sim::rejudge(robot, plan, &back, &cfg.criteria()).unwrap();
    assert_eq!(again.report, run.report);
    assert!(again.csv_bytes() == run.csv_bytes(), "the re-judged samples differ");
    // A fall criterion of 1 deg: the walk rocks the torso further (max_tilt_deg > 1), so it "falls".
    assert!(run.report.max_tilt_deg > 1.0, "the walk tilts {} deg", run.report.max_tilt_deg);
    let strict = biped_sim::Criteria { fall_tilt_rad: 1f64.to_radians(), ..cfg.criteria() };
    let judged = biped_sim::rejudge(robot, plan, &back, &strict).unwrap();
    assert!(judged.report.fell, "a 1 deg fall criterion on a walk that tilts {} deg", run.report.max_tilt_deg);
    // A looser one than the stepping stopped at cannot be answered from the run.
    let loose = biped_sim::Criteria { fall_tilt_rad: 60f64.to_radians(), ..cfg.criteria() };
    let err = biped_sim::rejudge(robot, plan, &back, &loose).unwrap_err().to_string();
    assert!(err.contains("fall_tilt_rad"), "{err}");
    // Another gait: refused.
    let other = biped_gait::plan(robot, &PlanConfig { dt_s: 0.04, ..PlanConfig::thesis() }).unwrap();
    let err = biped_sim::rejudge(robot, &other, &back, &cfg.criteria()).unwrap_err().to_string();
    assert!(err.contains("executed plan"), "{err}");
}
