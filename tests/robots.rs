//! The robots shipped beside the thesis robot (issue 26), through the whole
//! tool: each robot's scenarios plan without violations on the robot's own
//! geometry, and where a scenario says its gait is the thesis's scaled to the
//! robot, its numbers are the scaling rule's (`GaitParams::scaled`), so the
//! file and the rule cannot drift apart. What the walks do is in
//! `tests/characterisation.rs` (rapier) and `tests/cli_crosscheck.rs` (both
//! engines).

use biped::runner::robot_for;
use biped::scenario::{GaitToml, Scenario};
use biped_gait::{GaitParams, Stance};
use std::path::Path;

fn scenario(name: &str) -> Scenario {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(name);
    Scenario::load(&p, &GaitToml::default()).unwrap()
}

#[test]
fn every_robot_scenario_plans_on_its_own_robot_without_violations() {
    for (file, robot, mass_kg) in [
        ("darwin-op-walk.toml", "darwin-op", 3.219),
        ("darwin-op-factory-servos.toml", "darwin-op", 3.219),
        ("wolfgang-op-walk.toml", "wolfgang-op", 6.117),
        ("wolfgang-op-dx117.toml", "wolfgang-op", 6.117),
        ("darwin-op-mx28-factory.toml", "darwin-op", 3.219),
        ("darwin-op-mx28-p128.toml", "darwin-op", 3.219),
        ("wolfgang-op-mx106.toml", "wolfgang-op", 6.117),
        ("wolfgang-op-own-servos.toml", "wolfgang-op", 6.117),
    ] {
        let s = scenario(file);
        assert_eq!(s.robot.as_deref(), Some(robot), "{file}");
        let r = robot_for(&s).unwrap();
        assert!((r.total_mass() - mass_kg).abs() < 1e-3, "{file}: {} kg", r.total_mass());
        let plan = biped_gait::plan(&r, &s.plan).unwrap();
        assert!(plan.violations.is_empty(), "{file}: {:?}", plan.violations.first());
    }
}

#[test]
fn the_wolfgang_scenarios_gait_is_the_thesis_gait_scaled_by_the_rule() {
    for file in
        ["wolfgang-op-walk.toml", "wolfgang-op-dx117.toml", "wolfgang-op-mx106.toml", "wolfgang-op-own-servos.toml"]
    {
        let s = scenario(file);
        let r = robot_for(&s).unwrap();
        let want = GaitParams::thesis().scaled(&Stance::THESIS, &Stance::of(&r));
        let got = s.plan.params;
        // The file gives 0.1 mm.
        for (name, a, b) in [
            ("step_height", got.step_height_m, want.step_height_m),
            ("step_length", got.step_length_m, want.step_length_m),
            ("lateral_shift", got.lateral_shift_m, want.lateral_shift_m),
            ("lowering", got.lowering_m, want.lowering_m),
        ] {
            assert!((a - b).abs() <= 0.05e-3 + 1e-12, "{file}: {name} {a} m, the rule gives {b} m");
        }
    }
}

#[test]
fn a_scenario_that_names_no_servo_runs_on_the_robots_own() {
    use biped_sim::servo::ServoKind;
    // Wolfgang's robot.toml: MX-106 hips and ankles, XH540-W270 knees.
    let s = scenario("wolfgang-op-own-servos.toml");
    let biped_sim::ServoModel::Dx117 { servos, .. } = &s.physics.servo.model else { panic!("servos expected") };
    for (i, servo) in servos.iter().enumerate() {
        let want = if i % 6 == 3 { ServoKind::Xh540W270 } else { ServoKind::Mx106 };
        assert_eq!((servo.kind, servo.supply_v), (want, 14.8), "joint {i}");
    }
    // The same file on the thesis robot (no robot.toml): the DX-117, the default.
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/wolfgang-op-own-servos.toml");
    let mut file = biped::scenario::ScenarioToml::read(&p).unwrap();
    file.robot = None;
    let t = Scenario::resolve(file, "t.toml", None).unwrap();
    let biped_sim::ServoModel::Dx117 { servos, .. } = &t.physics.servo.model else { panic!("servos expected") };
    assert!(servos.iter().all(|s| s.kind == ServoKind::Dx117));
    // Darwin's: MX-28 everywhere.
    let mut file = biped::scenario::ScenarioToml::read(&p).unwrap();
    file.robot = Some("darwin-op".into());
    let d = Scenario::resolve(file, "t.toml", None).unwrap();
    let biped_sim::ServoModel::Dx117 { servos, .. } = &d.physics.servo.model else { panic!("servos expected") };
    assert!(servos.iter().all(|s| s.kind == ServoKind::Mx28));
}
