//! The sensors on the standing robot (issue 24), against statics: the robot
//! stands on the thesis gait's first pose (twelve DX-117s told to hold it for
//! the plan's 2 s, the stated sole contact law), its sensors read every 20 ms
//! command period. The DX-117 model buzzes standing (backlash and the
//! compliance margin: a limit cycle of a few microns, torso accelerations of
//! +-20 m/s^2 at 100-300 Hz, seen before these tests in `trace.csv`), so one
//! reading is not statics; the mean over the 100 periods is. Expectations
//! written before the runs:
//!
//! * the two sole force sensors add up to the robot's weight `m g`, within 1 %;
//! * with force-moment sensors, the centre of pressure a controller computes
//!   from them (each foot's `(-M_y / F, M_x / F)` in its frame, the two
//!   weighted by their forces, placed with the feet's poses) is the centre of
//!   mass's vertical projection, within 2 mm (statics: the floor's reaction has
//!   no moment about the COG's vertical);
//! * with force-only sensors the CoP lies on the line between the two sensor
//!   points (the foot frames' origins), whatever the COG does: the thesis's
//!   single force sensor per sole cannot place the pressure within a foot
//!   (standing on the first pose the COG is 3.6 mm ahead of that line, by the
//!   plan's design);
//! * the IMU reads gravity: the mean specific force is `(0, 0, g)` rotated
//!   into the torso frame to 0.1 m/s^2, the mean gyro under 0.5 deg/s. (The
//!   accelerometer missed this at its first 50 Hz bandwidth: see the test.)
//!
//! In MuJoCo too with the feature `mujoco`.

use biped_gait::{GaitParams, Plan, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::control::ControlSample;
use biped_sim::sensors::{FootSensorKind, SensorSpec};
use biped_sim::trace::{Trace, TraceStep};
use biped_sim::{GRAVITY_M_PER_S2, Protocol, SimConfig};
use nalgebra::{Point3, Vector3};

fn short() -> (Robot, Plan) {
    let robot = Robot::thesis();
    let cfg = PlanConfig { params: GaitParams { steps: 1, ..GaitParams::thesis() }, ..PlanConfig::thesis() };
    (robot.clone(), plan(&robot, &cfg).expect("a valid one-step plan"))
}

/// The robot standing: the plan's first pose held for the 2 s of the plan's first
/// step (every command of its stream replaced by the first), in every engine built in.
fn standing(kind: FootSensorKind) -> Vec<(&'static str, Trace)> {
    let (robot, plan) = short();
    let cfg = SimConfig {
        protocol: Protocol { settle_s: 1.0, hold_s: 0.0, ..Protocol::default() },
        physical: biped_sim::PhysicalSetup {
            sensors: SensorSpec { foot_kind: kind, ..SensorSpec::default() },
            ..SimConfig::default().physical
        },
        ..SimConfig::default()
    };
    let mut cut = plan.clone();
    cut.samples.truncate(101);
    let mut hold = biped_sim::ServoStream::from_plan(&cut, None, &[biped_sim::ServoUnits::DX; 12]).unwrap();
    let first = hold.commands[0].clone();
    for c in &mut hold.commands {
        c.goal_units = first.goal_units;
    }
    #[allow(unused_mut)]
    let mut out = vec![("rapier", biped_sim::step::step_rapier(&robot, &cut, &cfg, Some(&hold)).expect("rapier runs"))];
    #[cfg(feature = "mujoco")]
    {
        let settings = biped_sim::engine::mujoco::MujocoSettings::default();
        out.push((
            "mujoco",
            biped_sim::step::step_mujoco(&robot, &cut, &cfg, Some(&hold), &settings).expect("MuJoCo runs").0,
        ));
    }
    for (engine, t) in &out {
        assert!(t.meta.failure.is_none() && t.steps.len() > 5000, "{engine} stopped early: {:?}", t.meta.failure);
    }
    out
}

/// Every period's reading with the step it was read at.
fn readings(trace: &Trace) -> Vec<(&TraceStep, &ControlSample)> {
    let mut out: Vec<(&TraceStep, &ControlSample)> = Vec::new();
    for s in &trace.steps {
        if let Some(c) = s.control.as_deref()
            && out.last().is_none_or(|(_, l)| l.t_s != c.t_s)
        {
            out.push((s, c));
        }
    }
    assert!(out.len() >= 100, "{} periods read", out.len());
    out
}

fn mean(v: impl Iterator<Item = Vector3<f64>>) -> Vector3<f64> {
    let (sum, n) = v.fold((Vector3::zeros(), 0.0), |(s, n), x| (s + x, n + 1.0));
    sum / n
}

/// The CoP a controller computes from the sole sensors, placed in the world with the feet's poses.
fn sensed_cop_in_world(step: &TraceStep, c: &ControlSample) -> Point3<f64> {
    let mut weighted = Vector3::zeros();
    let mut total = 0.0;
    for (f, foot) in c.sensors.feet.iter().enumerate() {
        let cop = foot.cop_in_foot_m(1.0).expect("both feet loaded");
        let p = step.feet[f].world_from_foot * Point3::new(cop[0], cop[1], 0.0);
        weighted += p.coords * foot.force_n;
        total += foot.force_n;
    }
    Point3::from(weighted / total)
}

#[test]
fn standing_the_sole_sensors_weigh_the_robot_and_place_its_centre_of_mass() {
    for (engine, trace) in standing(FootSensorKind::ForceMoment) {
        let r = readings(&trace);
        let weight = trace.meta.mass_kg * GRAVITY_M_PER_S2;
        let sums: Vec<f64> = r.iter().map(|(_, c)| c.sensors.feet.iter().map(|f| f.force_n).sum()).collect();
        let sum = sums.iter().sum::<f64>() / sums.len() as f64;
        assert!(
            (sum - weight).abs() < 0.01 * weight,
            "{engine}: sensors sum to {sum:.2} N on average, m g = {weight:.2} N"
        );
        let gap = mean(r.iter().map(|(s, c)| (sensed_cop_in_world(s, c) - s.com_in_world).xy().push(0.0)));
        assert!(
            gap.norm() < 2e-3,
            "{engine}: sensed CoP {:.2} mm from the COG's projection on average",
            gap.norm() * 1e3
        );
        let spread = sums.iter().map(|x| (x - sum).abs()).fold(0.0, f64::max);
        println!(
            "{engine}: sole sensors {sum:.2} N (m g {weight:.2} N), single readings within {spread:.2} N; CoP - COG {:.2} mm",
            gap.norm() * 1e3
        );
    }
}

#[test]
fn standing_force_only_sensors_place_the_pressure_at_the_sensor_points() {
    for (engine, trace) in standing(FootSensorKind::Force) {
        for (step, c) in readings(&trace) {
            let mut weighted = Vector3::zeros();
            let mut total = 0.0;
            for (f, foot) in c.sensors.feet.iter().enumerate() {
                assert_eq!((foot.moment_x_nm, foot.moment_y_nm), (0.0, 0.0), "{engine}: a force-only sensor");
                weighted += step.feet[f].world_from_foot.translation.vector * foot.force_n;
                total += foot.force_n;
            }
            let cop = sensed_cop_in_world(step, c);
            assert!(
                (cop.coords - weighted / total).xy().norm() < 1e-9,
                "{engine}: the CoP is where the two sensors are"
            );
        }
    }
}

#[test]
fn standing_the_imu_reads_gravity_and_no_rotation() {
    for (engine, trace) in standing(FootSensorKind::ForceMoment) {
        let r = readings(&trace);
        let expected =
            mean(r.iter().map(|(s, _)| s.torso.rotation.inverse() * Vector3::new(0.0, 0.0, GRAVITY_M_PER_S2)));
        let got = mean(r.iter().map(|(_, c)| Vector3::from(c.sensors.accel_m_per_s2)));
        // The truth at every step (second differences of the torso's position), over the same span.
        let dt = trace.meta.dt_s;
        let first = trace.steps.iter().position(|s| s.control.is_some()).unwrap();
        let spec = |n: usize| {
            let p = |k: usize| trace.steps[k].torso.translation.vector;
            let a = (p(n) - 2.0 * p(n - 1) + p(n - 2)) / (dt * dt);
            trace.steps[n].torso.rotation.inverse() * (a + Vector3::new(0.0, 0.0, GRAVITY_M_PER_S2))
        };
        let all = mean((first..trace.steps.len()).map(spec));
        let at_samples: Vec<usize> = (first..trace.steps.len()).step_by(20).collect();
        let sampled = mean(at_samples.iter().map(|&n| spec(n)));
        println!("{engine}: truth mean over every step {all:?}, at 100 Hz instants {sampled:?}, reading mean {got:?}");
        // Statics: the true specific force, averaged over every step, is gravity.
        assert!(
            (all - expected).norm() < 0.02,
            "{engine}: true specific force {all:?} on average, expected {expected:?}"
        );
        // The readings: the bar stated first, 0.1 m/s^2. With the accelerometer
        // first filtered at 50 Hz it failed (0.12 m/s^2 off in z, rapier): the
        // buzz is locked to the command period, so sampling it at 100 Hz aliases
        // part of it to a constant (the truth at the sampling instants alone is
        // 0.34 m/s^2 off), and a first-order 50 Hz filter passes a quarter of a
        // 200 Hz buzz. The default is now 20 Hz, a fifth of the sample rate
        // (sim/src/sensors.rs), which holds the bar (0.06 m/s^2, rapier).
        assert!((got - expected).norm() < 0.1, "{engine}: accelerometer {got:?} on average, expected {expected:?}");
        let w = mean(r.iter().map(|(_, c)| Vector3::from(c.sensors.gyro_rad_per_s))).norm();
        assert!(w < 0.5f64.to_radians(), "{engine}: gyro {:.2} deg/s on average standing", w.to_degrees());
    }
}
