//! Disturbances and their reporting: pushes, friction per ground region and per
//! sole, and a mass error. Each run is the thesis walk with one change; the
//! assertions check the mechanism, the printed numbers say what happened.

use std::sync::OnceLock;

use biped_gait::{Plan, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::{Disturbance, GroundRegion, SimConfig, SimReport, simulate};
use nalgebra::Vector3;

fn thesis() -> &'static (Robot, Plan) {
    static THESIS: OnceLock<(Robot, Plan)> = OnceLock::new();
    THESIS.get_or_init(|| {
        let robot = Robot::thesis();
        let p = plan(&robot, &PlanConfig::thesis()).unwrap();
        (robot, p)
    })
}

fn report(cfg: &SimConfig) -> SimReport {
    let (robot, p) = thesis();
    let r = simulate(robot, p, cfg).unwrap().report;
    println!(
        "fell {} at {:?} ({:?}); distance {:.1} mm, lateral {:.1} mm, max tilt {:.2} deg, slip L/R {:.2}/{:.2} mm",
        r.fell,
        r.fall_time_s,
        r.fall_cause,
        r.distance_mm,
        r.lateral_drift_mm,
        r.max_tilt_deg,
        r.max_slip_mm.left,
        r.max_slip_mm.right
    );
    r
}

#[test]
fn a_sideways_push_in_single_support_topples_the_robot() {
    // 1 N s to the left at t = 1 s, mid single support on the left foot: the
    // COG is ~17.5 mm inside the left sole's outer edge (the static margin,
    // thesis 5.3-5.5) and 0.33 m/s of extra
    // sideways speed carries it over. A fall, with its time and cause.
    let cfg = SimConfig {
        protocol: biped_sim::Protocol {
            disturbances: vec![Disturbance::Impulse { t_s: 1.0, impulse_n_s: Vector3::new(0.0, 1.0, 0.0) }],
            ..Default::default()
        },
        ..SimConfig::ideal()
    };
    let r = report(&cfg);
    assert!(r.fell && !r.numerical_failure && !r.completed);
    let t = r.fall_time_s.unwrap();
    assert!(t > 1.0 && t < 3.0, "fell at {t} s");
    assert!(r.lateral_drift_mm > 50.0, "fell to the left: {} mm", r.lateral_drift_mm);
    assert!(r.first_disagreement_s.unwrap() <= t);
}

#[test]
fn a_slippery_strip_under_the_robot_makes_the_soles_slide() {
    // The ground from x = -0.2 m to 0.3 m (everything the walk touches) at
    // friction 0.1 instead of 0.8: built as boxes instead of the half-space.
    let cfg = SimConfig {
        physical: biped_sim::PhysicalSetup {
            ground_regions: vec![GroundRegion { x_min_m: -0.2, x_max_m: 0.3, friction: 0.1 }],
            ..SimConfig::ideal().physical
        },
        ..SimConfig::ideal()
    };
    let slippery = report(&cfg);
    let uniform = report(&SimConfig {
        physical: biped_sim::PhysicalSetup { friction: 0.1, ..SimConfig::ideal().physical },
        ..SimConfig::ideal()
    });
    assert!(!slippery.numerical_failure);
    assert!(
        slippery.max_slip_mm.left > 5.0 && slippery.max_slip_mm.right > 5.0,
        "slip {:?} mm on friction 0.1",
        slippery.max_slip_mm
    );
    // The strip and a uniform ground of the same friction agree (1 mm: the same
    // physics through a box instead of a half-space).
    assert_eq!(slippery.fell, uniform.fell);
    assert!((slippery.max_slip_mm.left - uniform.max_slip_mm.left).abs() < 1.0);
}

#[test]
fn a_slippery_left_sole_slides_more_than_the_right() {
    // Left sole at friction 0.1 (a contact takes the lower of the sole's and
    // the ground's 0.8), right sole unchanged. On the default ground both soles
    // slip ~2 mm in an episode (the solver's creep, see the crate docs).
    let cfg = SimConfig {
        physical: biped_sim::PhysicalSetup { sole_friction: [Some(0.1), None], ..SimConfig::ideal().physical },
        ..SimConfig::ideal()
    };
    let r = report(&cfg);
    assert!(!r.numerical_failure);
    assert!(r.max_slip_mm.left > 5.0, "left sole slid {} mm", r.max_slip_mm.left);
    assert!(
        r.max_slip_mm.left > r.max_slip_mm.right,
        "left {} mm, right {} mm",
        r.max_slip_mm.left,
        r.max_slip_mm.right
    );
}

#[test]
fn a_heavier_torso_than_planned_is_simulated_not_planned() {
    // The plan keeps the nominal robot; the physics torso weighs 30 % more.
    let cfg = SimConfig {
        physical: biped_sim::PhysicalSetup { torso_mass_scale: 1.3, ..SimConfig::ideal().physical },
        ..SimConfig::ideal()
    };
    let r = report(&cfg);
    let nominal = 3.016585192;
    assert!((r.plan_mass_kg - nominal).abs() < 1e-6);
    assert!((r.mass_kg - (nominal + 0.3 * 1.8790305)).abs() < 1e-6, "simulated {} kg", r.mass_kg);
    assert!(!r.numerical_failure);
}

#[test]
fn a_heavier_torso_rocks_more_and_then_tips_over_sideways() {
    // The mechanism behind scenarios/heavy-torso.toml: the cubic spline's weight
    // shift rocks the robot onto the outer edge of its stance sole; a heavier
    // upper body (higher whole-body COM, more inertia about that edge, the same
    // servos) rocks further, and past the edge it tips over sideways (roll, not
    // pitch). At 3 s per step: at the thesis's 2 s the nominal robot falls too
    // under the stated sole contact law. Measured (`biped sweep` of the ideal
    // servo at 3 s, torso_mass_scale 1.0-1.5): max tilt 3.9 / 4.7 / 5.4 deg at
    // x1.0 / 1.1 / 1.2, x1.3 falls at 6.65 s (the third step, not the first
    // single support as on the native contact); and x1.5 walks (8.6 deg), not
    // asserted: the fall is not monotonic in the mass.
    let robot = Robot::thesis();
    let mut cfg = PlanConfig::thesis();
    cfg.params.step_duration_s = 3.0;
    let p = &plan(&robot, &cfg).unwrap();
    let robot = &robot;
    let run = |k: f64| {
        simulate(
            robot,
            p,
            &SimConfig {
                physical: biped_sim::PhysicalSetup { torso_mass_scale: k, ..SimConfig::ideal().physical },
                ..SimConfig::ideal()
            },
        )
        .unwrap()
    };
    let (nominal, heavier, heavy) = (run(1.0), run(1.1), run(1.3));
    for (k, r) in [(1.0, &nominal), (1.1, &heavier), (1.3, &heavy)] {
        println!(
            "torso x{k}: fell {} at {:?}, max tilt {:.2} deg, max torque {:.2} N m",
            r.report.fell, r.report.fall_time_s, r.report.max_tilt_deg, r.report.max_torque_nm
        );
    }
    assert!(!nominal.report.fell && !heavier.report.fell, "1.0 and 1.1 walk");
    assert!(
        heavier.report.max_tilt_deg > nominal.report.max_tilt_deg,
        "the heavier torso should rock more: {} vs {} deg",
        heavier.report.max_tilt_deg,
        nominal.report.max_tilt_deg
    );
    assert!(heavy.report.fell && !heavy.report.numerical_failure);
    // Not a servo limit: nothing saturates.
    assert!(heavy.report.torque_saturation_ratio == 0.0, "saturation {}", heavy.report.torque_saturation_ratio);
    let last = heavy.samples.last().unwrap();
    let [roll, pitch, _] = last.torso_rpy_rad;
    assert!(roll.abs() > 2.0 * pitch.abs(), "a sideways fall: roll {roll} rad, pitch {pitch} rad");
}
