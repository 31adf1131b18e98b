//! A rung of the engines' ladder (issue 21): a rigid block as wide as the sole
//! rocking on its edges, against Housner's closed form (Housner 1963, "The
//! behavior of inverted pendulum structures during earthquakes"): at each
//! impact a rectangular block keeps the fraction
//!
//! ```text
//! r = 1 - (3/2) sin^2(alpha),   alpha = atan(half-width / half-height)
//! ```
//!
//! of its angular velocity. Rocking is what decides the disputed walks (the
//! thesis robot rocks on its 54 mm-wide sole), so an engine whose contact takes
//! more or less energy out of each edge impact walks them differently.
//!
//! The block: 54 mm wide (the sole), 0.40 m high, 0.1 m deep, 3 kg, friction
//! 0.8 (it rocks, never slides), released at rest tilted by alpha / 2 on an
//! edge. `r` is measured from successive amplitudes, not from velocities
//! across the impact (which a soft contact spreads over several steps): the
//! energy at the top of a half-cycle is the potential `V(theta) = m g R
//! (cos(alpha - theta) - cos alpha)`, and an impact keeps `r^2` of it, so
//! `r = sqrt(V(theta_k+1) / V(theta_k))`.
//!
//! **On the stated sole contact law** (the walks' contact since issue 21:
//! Hunt-Crossley normal force and a stick spring at the four bottom corners,
//! `sim/src/sole_contact.rs`), the block is stepped by rapier, by MuJoCo and by
//! a rigid-body integrator of the test's own at a step 50 times smaller (the
//! reference, `support/law_box.rs`), all under the one implementation of the
//! law. Housner's `r` is the rigid limit, not the law's: a compliant,
//! dissipative contact takes a different share out of each impact. What is
//! asserted is that the engines realise the law's share, within 0.005 of the
//! reference at the walks' 0.5 ms step, and the reference itself: converged
//! (0.001 between its two steps) and its first quarter-cycle within 2 % of the
//! rigid block's closed form (`alpha - theta = (alpha - theta_0) cosh(p t)`,
//! `p^2 = 3 g / (4 R)`).
//!
//! Checked against the closed form: each engine with a contact stiff enough
//! to act as the rigid law assumes keeps Housner's r within 0.01 (MuJoCo at
//! `solref` 2 ms; rapier at 1000 Hz and 8 substeps per step, its loss shrinking
//! with the substep). Printed beside them (run with `--nocapture`), not
//! asserted: each engine at the settings the walks use, the ladder's finding
//! (docs/crosscheck.md).

#[path = "support/law_box.rs"]
mod law_box;

use biped_sim::{GRAVITY_M_PER_S2, GroundConfig, PhysicsWorld, SimConfig, SoleContactLaw, WorldConfig};
use law_box::{LawBox, Stepper};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::dynamics::RigidBodyBuilder;
use rapier3d::geometry::ColliderBuilder;

const HALF_WIDTH_M: f64 = 0.027;
const HALF_HEIGHT_M: f64 = 0.20;
const HALF_DEPTH_M: f64 = 0.05;
const MASS_KG: f64 = 3.0;
const FRICTION: f64 = 0.8;
const SECONDS: f64 = 3.0;

fn alpha() -> f64 {
    (HALF_WIDTH_M / HALF_HEIGHT_M).atan()
}

/// Housner's ratio of angular velocities across one impact.
fn housner_r() -> f64 {
    1.0 - 1.5 * alpha().sin().powi(2)
}

/// The block's pose tilted by `theta` (about +y) on the edge at +x, that edge
/// on the ground.
fn tilted(theta: f64) -> Isometry3<f64> {
    let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta);
    // The pivot edge (x = +w, z = -h in the body) at the world origin's height 0.
    let edge = rot * Vector3::new(HALF_WIDTH_M, 0.0, -HALF_HEIGHT_M);
    Isometry3::from_parts(Translation3::new(-edge.x, 0.0, -edge.z + 1e-6), rot)
}

/// The tilt about y of the block's up axis (rad).
fn tilt(rot: &UnitQuaternion<f64>) -> f64 {
    let up = rot * Vector3::z();
    up.x.atan2(up.z)
}

/// The per-impact ratio from a tilt history: the amplitude of each half-cycle,
/// the ratio of successive energies, square-rooted; the mean over the first
/// `n` impacts with an amplitude above a tenth of the start's.
fn ratio_from(history: &[f64], n: usize) -> (f64, Vec<f64>) {
    let (a, w) = (alpha(), (HALF_WIDTH_M.powi(2) + HALF_HEIGHT_M.powi(2)).sqrt());
    let v = |theta: f64| MASS_KG * GRAVITY_M_PER_S2 * w * ((a - theta.abs()).cos() - a.cos());
    let mut peaks = Vec::new();
    let mut best: f64 = 0.0;
    for pair in history.windows(2) {
        best = best.max(pair[0].abs());
        if pair[0] != 0.0 && pair[0].signum() != pair[1].signum() {
            peaks.push(best);
            best = 0.0;
        }
    }
    let start = history[0].abs();
    let ratios: Vec<f64> =
        peaks.windows(2).take_while(|p| p[1] > 0.1 * start).map(|p| (v(p[1]) / v(p[0])).sqrt()).take(n).collect();
    let mean = ratios.iter().sum::<f64>() / ratios.len().max(1) as f64;
    (mean, ratios)
}

/// rapier with the walks' world settings, the ground contact at `hz`, with
/// `substeps` solver iterations (substeps) per 1 ms step (the walks: 1).
fn rapier_rocking(static_contact_hz: f64, substeps: usize) -> Vec<f64> {
    let world_cfg = WorldConfig {
        ground: Some(GroundConfig { friction: FRICTION, ..GroundConfig::default() }),
        static_contact_hz,
        solver: biped_sim::SolverOptions {
            solver_iterations: substeps,
            pgs_iterations: if substeps == 1 { 4 } else { 1 },
            ..SimConfig::default().solver
        },
        ..SimConfig::default().world_config()
    };
    let mut world = PhysicsWorld::new(world_cfg).unwrap();
    let pose = tilted(0.5 * alpha());
    let body =
        world.insert_body("block", RigidBodyBuilder::dynamic().pose(biped_sim::convert::pose_from_isometry(&pose)));
    world.attach_collider(
        ColliderBuilder::cuboid(HALF_WIDTH_M as f32, HALF_DEPTH_M as f32, HALF_HEIGHT_M as f32)
            .mass(MASS_KG as f32)
            .friction(FRICTION as f32),
        body,
    );
    let steps = (SECONDS / world.dt_s()).round() as usize;
    let mut history = vec![tilt(&pose.rotation)];
    for _ in 0..steps {
        world.step().unwrap();
        history.push(tilt(&world.body_pose(body).unwrap().rotation));
    }
    history
}

#[test]
fn a_block_rocking_on_a_stiff_ground_keeps_housners_ratio_in_rapier_as_the_substep_shrinks() {
    // Stated before the run: with a stiff ground (1000 Hz) rapier keeps Housner's
    // r within 0.01. It did not at the walks' one substep per 1 ms step (0.950):
    // the impact's energy loss depends on the substep, not only on the contact's
    // softness. What holds, and is asserted: the loss shrinks towards the rigid
    // law's as the substep shrinks, and at 8 substeps r is within 0.01.
    let r = housner_r();
    let walks = ratio_from(&rapier_rocking(60.0, 1), 6).0;
    let mut stiff = Vec::new();
    for substeps in [1, 4, 8] {
        let (ratio, ratios) = ratio_from(&rapier_rocking(1000.0, substeps), 6);
        assert!(ratios.len() >= 4, "{substeps} substeps: too few impacts to measure: {ratios:?}");
        stiff.push(ratio);
    }
    println!(
        "rocking block, r per impact: Housner {r:.4}; rapier at the walks' settings (60 Hz, 1 substep) {walks:.4}; \
         at 1000 Hz with 1 / 4 / 8 substeps {:.4} / {:.4} / {:.4}",
        stiff[0], stiff[1], stiff[2]
    );
    assert!(stiff[0] < stiff[1] && stiff[1] < stiff[2], "the loss does not shrink with the substep: {stiff:?}");
    assert!(
        (stiff[2] - r).abs() < 0.01,
        "rapier, stiff ground, 8 substeps: {:.4} per impact, Housner {r:.4}",
        stiff[2]
    );
}

/// The block rocking on the stated law, stepped by `stepper` at `dt`: its tilt after every step.
fn law_rocking(stepper: Stepper, dt: f64) -> Vec<f64> {
    let block = LawBox {
        half_m: Vector3::new(HALF_WIDTH_M, HALF_DEPTH_M, HALF_HEIGHT_M),
        mass_kg: MASS_KG,
        law: SoleContactLaw::default(),
        mu: FRICTION,
    };
    let start = tilted(0.5 * alpha());
    law_box::run(stepper, block, start, dt, SECONDS, |_, _| Vec::new()).iter().map(|p| tilt(&p.rotation)).collect()
}

/// The time (s) of the first zero crossing of a tilt history sampled every `dt`.
fn first_crossing_s(history: &[f64], dt: f64) -> f64 {
    let n = history.windows(2).position(|p| p[0].signum() != p[1].signum()).expect("the block rocks through 0");
    // Linear between the two samples.
    let (a, b) = (history[n], history[n + 1]);
    (n as f64 + a / (a - b)) * dt
}

#[test]
fn a_block_rocking_on_the_stated_law_loses_the_same_share_per_impact_in_every_engine() {
    // Stated before the runs: the reference converged (its r moves < 0.001
    // from 20 to 10 us), its first quarter-cycle within 2 % of the rigid
    // block's, and every engine at the walks' 0.5 ms within 0.005 of it. The
    // law's r itself expected above Housner's (a compliant contact spreads the
    // impact; issue 21's Drake block on Hunt-Crossley kept 0.977-0.987): printed.
    let (coarse, _) = ratio_from(&law_rocking(Stepper::Reference, 2e-5), 6);
    let fine_history = law_rocking(Stepper::Reference, 1e-5);
    let (reference, ratios) = ratio_from(&fine_history, 6);
    assert!(ratios.len() >= 4, "reference: too few impacts to measure: {ratios:?}");
    assert!((coarse - reference).abs() < 1e-3, "the reference is not converged: {coarse:.4} / {reference:.4}");

    let (a, theta0) = (alpha(), 0.5 * alpha());
    let radius = (HALF_WIDTH_M.powi(2) + HALF_HEIGHT_M.powi(2)).sqrt();
    let p = (3.0 * GRAVITY_M_PER_S2 / (4.0 * radius)).sqrt();
    let rigid_quarter = (a / (a - theta0)).acosh() / p;
    let quarter = first_crossing_s(&fine_history, 1e-5);
    assert!(
        (quarter - rigid_quarter).abs() < 0.02 * rigid_quarter,
        "first quarter-cycle {quarter:.4} s, the rigid block's {rigid_quarter:.4} s"
    );

    let mut line = format!(
        "rocking block on the law, r per impact: reference {reference:.4} (20 us: {coarse:.4}; Housner's rigid \
         {:.4}); first quarter-cycle {quarter:.4} s (rigid {rigid_quarter:.4} s)",
        housner_r()
    );
    for stepper in Stepper::all().into_iter().filter(|s| *s != Stepper::Reference) {
        let (r05, ratios) = ratio_from(&law_rocking(stepper, 5e-4), 6);
        let (r025, _) = ratio_from(&law_rocking(stepper, 2.5e-4), 6);
        line += &format!("; {} at 0.5 / 0.25 ms {r05:.4} / {r025:.4}", stepper.name());
        assert!(ratios.len() >= 4, "{}: too few impacts to measure: {ratios:?}", stepper.name());
        assert!(
            (r05 - reference).abs() < 0.005,
            "{} at 0.5 ms keeps {r05:.4} per impact, the law's reference {reference:.4}",
            stepper.name()
        );
    }
    println!("{line}");
}

/// The block rocking on Drake's compliant point contact (the law's normal
/// force; friction Drake's regularised Coulomb), `tools/drake/rocking.py`:
/// its tilt every 1 ms.
#[cfg(feature = "drake")]
fn drake_rocking(plant: &str, dt: f64, near_rigid_threshold: f64) -> Vec<f64> {
    use std::io::Write as _;
    let law = SoleContactLaw::default();
    let start = tilted(0.5 * alpha());
    let q = start.rotation.quaternion();
    let t = start.translation.vector;
    let spec = serde_json::json!({
        "half_m": [HALF_WIDTH_M, HALF_DEPTH_M, HALF_HEIGHT_M],
        "mass_kg": MASS_KG,
        "stiffness_n_per_m": law.stiffness_n_per_m,
        "dissipation_s_per_m": law.dissipation_s_per_m,
        "friction": FRICTION,
        "start": {"xyz": [t.x, t.y, t.z], "quat_wxyz": [q.w, q.i, q.j, q.k]},
        "seconds": SECONDS,
        "sample_s": 1e-3,
        "plant": plant,
        "dt_s": dt,
        "accuracy": 1e-6,
        "sap_near_rigid_threshold": near_rigid_threshold,
    });
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/../tools/drake/rocking.py");
    let mut child = std::process::Command::new(biped_sim::engine::drake::drake_python())
        .arg(script)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("the Drake interpreter starts (.ci/install-drake.sh)");
    child.stdin.take().expect("stdin").write_all(spec.to_string().as_bytes()).expect("the spec is written");
    let out = child.wait_with_output().expect("rocking.py runs");
    assert!(out.status.success(), "rocking.py failed: {:?}", out.status);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("rocking.py writes JSON");
    v["tilt_rad"].as_array().expect("tilt_rad").iter().map(|x| x.as_f64().expect("a number")).collect()
}

#[cfg(feature = "drake")]
#[test]
fn a_block_rocking_on_drakes_hunt_crossley_keeps_the_laws_share_per_impact() {
    // Stated before the run: Drake's continuous plant (RK3, accuracy 1e-6) on
    // its own Hunt-Crossley point contact keeps the law's r within 0.005 of the
    // reference integrator's (the normal force is the law's exactly; only the
    // friction differs, regularised Coulomb against the stick spring, and the
    // block does not slide).
    let (reference, _) = ratio_from(&law_rocking(Stepper::Reference, 1e-5), 6);
    let (continuous, ratios) = ratio_from(&drake_rocking("continuous", 5e-4, 0.0), 6);
    // The discrete plant (SAP, "similar" Hunt-Crossley) at 0.5 ms down to
    // 62.5 us. Measured first (24 Dec), the bar set after and labelled so: its
    // error converges to first order in the step (0.9676 / 0.9718 / 0.9738 /
    // 0.9749 against 0.9757), so each halving must shrink the error by 1.5x at
    // least, the finest within 0.002. At 0.5 ms it takes 0.008 more per impact
    // than the law, where rapier keeps 0.004 more: the rung that names why
    // Drake's discrete walks fall later and converge only at small steps.
    let steps = [5e-4, 2.5e-4, 1.25e-4, 6.25e-5];
    let discrete: Vec<f64> = steps.iter().map(|&dt| ratio_from(&drake_rocking("discrete", dt, 0.0), 6).0).collect();
    let (near_rigid, _) = ratio_from(&drake_rocking("discrete", 5e-4, 1.0), 6);
    println!(
        "rocking block on the law's Hunt-Crossley, r per impact: reference {reference:.4}; Drake continuous \
         {continuous:.4} ({ratios:.4?}); discrete (SAP near-rigid threshold 0) at 0.5 / 0.25 / 0.125 / 0.0625 ms \
         {discrete:.4?}; at 0.5 ms with Drake's default threshold 1: {near_rigid:.4}"
    );
    let errors: Vec<f64> = discrete.iter().map(|r| (r - reference).abs()).collect();
    assert!(
        errors.windows(2).all(|w| w[1] < w[0] / 1.5) && errors[3] < 0.002,
        "Drake discrete r {discrete:.4?} does not converge to first order on the reference {reference:.4}"
    );
    assert!(ratios.len() >= 4, "Drake: too few impacts to measure: {ratios:?}");
    assert!(
        (continuous - reference).abs() < 0.005,
        "Drake continuous keeps {continuous:.4} per impact, the law's reference {reference:.4}"
    );
}

#[cfg(feature = "mujoco")]
fn mujoco_rocking(solref: Option<[f64; 2]>) -> Vec<f64> {
    use biped_sim::engine::mujoco::mujoco_rs::prelude::{MjData, MjModel};
    let sol = solref.map_or(String::new(), |[t, d]| format!(r#" solref="{t} {d}""#));
    let xml = format!(
        r#"<mujoco><option timestep="0.001" integrator="implicitfast" cone="elliptic"/><worldbody>
      <geom name="ground" type="plane" size="0 0 1" friction="{FRICTION} {FRICTION} 0"{sol}/>
      <body name="block"><freejoint/>
        <geom type="box" size="{HALF_WIDTH_M} {HALF_DEPTH_M} {HALF_HEIGHT_M}" mass="{MASS_KG}"
              friction="{FRICTION} {FRICTION} 0" condim="3"{sol}/></body>
    </worldbody></mujoco>"#
    );
    let model = MjModel::from_xml_string(&xml).expect("the block model loads");
    let mut d = MjData::new(&model);
    let pose = tilted(0.5 * alpha());
    let q = pose.rotation.quaternion();
    let t = pose.translation.vector;
    d.qpos_mut()[..7].copy_from_slice(&[t.x, t.y, t.z, q.w, q.i, q.j, q.k]);
    d.forward();
    let rot = |d: &MjData<&MjModel>| {
        let q = &d.qpos()[3..7];
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]))
    };
    let mut history = vec![tilt(&rot(&d))];
    for _ in 0..(SECONDS / 1e-3).round() as usize {
        d.step();
        history.push(tilt(&rot(&d)));
    }
    history
}

#[cfg(feature = "mujoco")]
#[test]
fn a_block_rocking_on_a_stiff_ground_keeps_housners_ratio_in_mujoco() {
    let r = housner_r();
    let (stiff, ratios) = ratio_from(&mujoco_rocking(Some([0.002, 1.0])), 6);
    let (default, _) = ratio_from(&mujoco_rocking(None), 6);
    println!(
        "rocking block, r per impact: Housner {r:.4}; MuJoCo at solref 2 ms {stiff:.4} ({ratios:.3?}), \
         at its default 20 ms (the walks') {default:.4}"
    );
    assert!(ratios.len() >= 4, "too few impacts to measure: {ratios:?}");
    assert!((stiff - r).abs() < 0.01, "MuJoCo with a stiff ground keeps {stiff:.4} per impact, Housner {r:.4}");
}

#[test]
fn the_ratio_is_measured_right_on_a_made_up_history() {
    // A history whose energy halves at each impact: r = sqrt(1/2).
    let (a, w) = (alpha(), (HALF_WIDTH_M.powi(2) + HALF_HEIGHT_M.powi(2)).sqrt());
    let v = |theta: f64| MASS_KG * GRAVITY_M_PER_S2 * w * ((a - theta).cos() - a.cos());
    // The amplitude whose energy is e (bisection on V).
    let amplitude = |e: f64| {
        let (mut lo, mut hi) = (0.0, a);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if v(mid) < e { lo = mid } else { hi = mid }
        }
        lo
    };
    let mut history = Vec::new();
    let mut e = v(0.5 * a);
    for k in 0..6 {
        let amp = amplitude(e);
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        for j in 0..50 {
            history.push(sign * amp * (std::f64::consts::PI * (j as f64 + 0.5) / 50.0).sin());
        }
        e *= 0.5;
    }
    let (r, ratios) = ratio_from(&history, 6);
    assert!(ratios.len() >= 3, "{ratios:?}");
    assert!((r - 0.5f64.sqrt()).abs() < 1e-3, "{r} from {ratios:?}");
}
