//! [`record_sim`]: a simulated walk beside its prediction.

use super::blueprint::sim_blueprint;
use super::paths::{self, Lane};
use super::plan::{RecordingSummary, camera_on, planned_foot_paths, predicted_picture};
use super::robot::{Look, link_poses_in_world, sim_leg_joints, sim_world_from_ukks};
use super::scene::feet_states;
use super::{EventLevel, FOOT_COLOURS, GHOST, Ground, JOINT_COLOURS, Layer, PREDICTED, RecordError, Recorder};
use super::{doc, with_alpha};
use crate::scenario::Scenario;
use biped_gait::{Plan, Support};
use biped_model::{Robot, Side};
use biped_sim::{Phase, SimRun};
use nalgebra::{Isometry3, Point3, Translation3};
use std::path::Path;

/// The plan as the simulation predicts it, in the world: per plan sample the
/// UKKS origin of [`biped_gait::planned_ukks_origins`] (planted feet
/// do not slip, the torso stays upright), anchored where the simulation
/// anchored it, at the torso (UKKS origin) of the run's first walk sample
/// (t = 0, the settle's end). `None` when the run has no walk sample (a fall or
/// a blow-up in the settle).
pub fn predicted_ukks_origins(robot: &Robot, plan: &Plan, run: &SimRun) -> Option<Vec<Point3<f64>>> {
    let start = run.samples.iter().find(|s| s.phase == Phase::Walk)?.torso_in_world;
    Some(biped_gait::planned_ukks_origins(robot, plan, start))
}

/// The plan sample at or before walk time `t_s` (the first before the plan, the last after it).
fn plan_index_at(plan: &Plan, t_s: f64) -> usize {
    plan.samples.partition_point(|s| s.t_s <= t_s + 1e-9).max(1) - 1
}

/// Writes the recording of a simulated walk to `path`.
///
/// On the `sim_time` timeline (walk time, s), **settle included**: every
/// [`biped_sim::SimSample`] of the run is recorded, from the settle's first
/// (negative t) through the walk and the hold to the last (or the fall's). The
/// predicted (plan) layer starts at t = 0 and covers the plan's samples; its
/// ghost robot is drawn from t = 0 only. In the world (Z-up, m):
///
/// * `world/sim/robot/{link}`: every link's URDF visuals, posed by the model's
///   forward kinematics from the measured torso (UKKS origin and roll/pitch/yaw,
///   [`sim_world_from_ukks`]) and joint angles `q_rad`;
/// * `world/plan/robot/{link}`: a blue wireframe ghost of the planned robot at
///   the predicted torso position ([`predicted_ukks_origins`], upright, planned joints);
/// * `world/sim/contacts/{left,right}/{points,cop,force}` and `world/sim/cop`;
/// * `world/{plan,sim}/cog`, `world/{plan,sim}/polygon`: the predicted COG and
///   the plan's polygon carried into the world, and the simulated COG over the
///   polygon of the feet in contact; `world/plan/com` the predicted COM;
/// * `world/{plan,sim}/foot_paths/{left,right}`: the planned foot-frame paths
///   and the simulated ones (static).
///
/// Series under `plots/` (predicted and simulated stability, margin, torso
/// roll/pitch, joint angles; simulated slip, normal force, tracking error and
/// torque per joint), state lanes (`lanes/planned_support`, `lanes/feet_on_ground`,
/// `lanes/phase`, `lanes/sim_vs_plan`), events (`events/sim`: walk start and
/// end, first disagreement, first tipping and scuffing, fall, blow-up) and the
/// markdown document `info/scenario`.
pub fn record_sim(
    robot: &Robot,
    plan: &Plan,
    run: &SimRun,
    scenario: &Scenario,
    path: &Path,
) -> Result<RecordingSummary, RecordError> {
    let (Some(first), Some(last)) = (run.samples.first(), run.samples.last()) else {
        return Err(RecordError::EmptyRun);
    };
    if plan.samples.is_empty() {
        return Err(RecordError::EmptyPlan);
    }
    let origins = predicted_ukks_origins(robot, plan, run);
    let planned_feet: [Vec<Point3<f64>>; 2] = match &origins {
        Some(o) => {
            let poses: Vec<Isometry3<f64>> = o.iter().map(|o| Isometry3::from(Translation3::from(o.coords))).collect();
            planned_foot_paths(robot, plan, &poses)
        }
        None => [Vec::new(), Vec::new()],
    };
    let sim_feet: [Vec<Point3<f64>>; 2] =
        [0, 1].map(|f| run.samples.iter().map(|s| s.feet[f].world_from_foot * Point3::origin()).collect());
    let camera = camera_on(run.samples.iter().filter(|s| s.phase != Phase::Settle).map(|s| s.torso_in_world));

    let rec = Recorder::create(path, &format!("simulate: {}", scenario.name), &sim_blueprint(&camera))?;
    let zmp = biped_gait::planned_zmp(robot, plan).ok().flatten();
    rec.log_markdown(paths::SCENARIO_DOC, &doc::sim_markdown(plan, zmp.as_deref(), run, scenario))?;
    let all_feet = planned_feet.iter().chain(&sim_feet).flatten().copied();
    rec.log_static_scene(&Ground::around(all_feet, 0.15))?;
    rec.log_robot_geometry(Layer::Sim, robot, Look::Urdf(1.0), true)?;
    if origins.is_some() {
        // The ghost has a pose from t = 0 on; before that it is not drawn.
        rec.set_time_s(0.0);
        rec.log_robot_geometry(Layer::Plan, robot, Look::Wireframe(GHOST), false)?;
    }
    rec.log_foot_paths(Layer::Plan, &planned_feet[0], &planned_feet[1])?;
    rec.log_foot_paths(Layer::Sim, &sim_feet[0], &sim_feet[1])?;
    style_sim_series(&rec, robot)?;
    rec.log_stability_edges(first.t_s, last.t_s)?;

    let mut last_contact: Option<&str> = None;
    let mut last_phase: Option<Phase> = None;
    let mut last_support: Option<Support> = None;
    let mut plan_done: Option<usize> = None;
    for s in &run.samples {
        rec.set_time_s(s.t_s);
        let w = sim_world_from_ukks(s);
        let q = sim_leg_joints(s);
        rec.log_robot_pose(Layer::Sim, link_poses_in_world(robot, &w, [&q[0], &q[1]]))?;
        let polygon: Vec<Point3<f64>> = s.polygon_in_world.iter().map(|p| Point3::new(p.x, p.y, 0.0)).collect();
        rec.log_cog(Layer::Sim, Point3::new(s.cog_in_world.x, s.cog_in_world.y, 0.0), None)?;
        rec.log_polygon(Layer::Sim, &polygon)?;
        rec.log_contacts(s)?;
        log_stability(&rec, Layer::Sim, &s.stability)?;
        rec.log_scalar(paths::torso_deg(Layer::Sim, "roll"), s.torso_rpy_rad[0].to_degrees())?;
        rec.log_scalar(paths::torso_deg(Layer::Sim, "pitch"), s.torso_rpy_rad[1].to_degrees())?;
        for (f, side) in Side::BOTH.into_iter().enumerate() {
            rec.log_scalar(paths::per_foot(paths::SLIP_MM, side), s.feet[f].slip_m * 1e3)?;
            rec.log_scalar(paths::per_foot(paths::NORMAL_FORCE_N, side), s.feet[f].normal_force_n)?;
        }
        for (l, leg) in robot.legs().iter().enumerate() {
            for (k, j) in leg.joints.iter().enumerate() {
                let i = 6 * l + k;
                rec.log_scalar(paths::joint_deg(Layer::Sim, leg.side, &j.name), s.q_rad[i].to_degrees())?;
                rec.log_scalar(
                    paths::per_joint(paths::TRACKING_ERROR_DEG, leg.side, &j.name),
                    (s.q_target_rad[i] - s.q_rad[i]).to_degrees(),
                )?;
                rec.log_scalar(paths::per_joint(paths::TORQUE_NM, leg.side, &j.name), s.torque_nm[i])?;
                // The servo's side: goal received (whole units), set point, angle.
                rec.log_scalar(paths::servo_deg(leg.side, &j.name, "goal"), s.q_goal_rad[i].to_degrees())?;
                rec.log_scalar(paths::servo_deg(leg.side, &j.name, "set_point"), s.q_set_point_rad[i].to_degrees())?;
                rec.log_scalar(paths::servo_deg(leg.side, &j.name, "angle"), s.q_rad[i].to_degrees())?;
                if let Some(c) = s.control.as_deref() {
                    rec.log_scalar(
                        paths::per_joint(paths::CORRECTION_DEG, leg.side, &j.name),
                        c.correction_rad[i].to_degrees(),
                    )?;
                }
            }
        }
        // The controller's last period: what the sole sensors read and its tilt estimate.
        if let Some(c) = s.control.as_deref() {
            for (f, side) in Side::BOTH.into_iter().enumerate() {
                rec.log_scalar(paths::sensed_force_n(side), c.sensors.feet[f].force_n)?;
            }
            for (axis, v) in [("roll", c.estimate.tilt_roll_rad), ("pitch", c.estimate.tilt_pitch_rad)] {
                if let Some(v) = v {
                    rec.log_scalar(paths::tilt_estimate_deg(axis), v.to_degrees())?;
                }
            }
        }
        let contact = match (s.feet[0].contact, s.feet[1].contact) {
            (true, true) => "both",
            (true, false) => "left",
            (false, true) => "right",
            (false, false) => "none",
        };
        if last_contact != Some(contact) {
            rec.log_state(Lane::FeetOnGround, contact)?;
            last_contact = Some(contact);
        }
        if last_phase != Some(s.phase) {
            rec.log_state(Lane::Phase, s.phase.as_str())?;
            last_phase = Some(s.phase);
        }

        // The prediction at the walk's samples (the plan's grid).
        let Some(origins) = &origins else { continue };
        if s.phase != Phase::Walk {
            continue;
        }
        let i = plan_index_at(plan, s.t_s);
        if plan_done.is_some_and(|d| d >= i) {
            continue; // a fall's own sample between two plan samples
        }
        plan_done = Some(i);
        let ps = &plan.samples[i];
        let o = origins[i];
        rec.log_robot_pose(
            Layer::Plan,
            link_poses_in_world(robot, &Isometry3::from(Translation3::from(o.coords)), [&ps.legs[0].q, &ps.legs[1].q]),
        )?;
        let (_, com, polygon) = predicted_picture(o, ps);
        let cog = Point3::new(s.predicted_cog_in_world.x, s.predicted_cog_in_world.y, 0.0);
        rec.log_cog(Layer::Plan, cog, Some(com))?;
        rec.log_polygon(Layer::Plan, &polygon)?;
        log_stability(&rec, Layer::Plan, &s.predicted_stability)?;
        // The static model's torso is upright: roll = pitch = 0.
        rec.log_scalar(paths::torso_deg(Layer::Plan, "upright"), 0.0)?;
        for (leg, ls) in robot.legs().iter().zip(&ps.legs) {
            for (k, j) in leg.joints.iter().enumerate() {
                rec.log_scalar(paths::joint_deg(Layer::Plan, leg.side, &j.name), ls.q[k].to_degrees())?;
            }
        }
        if last_support != Some(ps.support) {
            rec.log_state(Lane::PlannedSupport, ps.support.as_str())?;
            last_support = Some(ps.support);
        }
    }
    log_sim_events(&rec, plan, run)?;
    rec.log_balance(robot, plan, zmp.as_deref(), run)?;
    let bytes = rec.finish()?;
    Ok(RecordingSummary {
        path: path.to_path_buf(),
        samples: run.samples.len(),
        time_range_s: (first.t_s, last.t_s),
        bytes,
    })
}

/// `stable_x`, `stable_y` (gaps where undefined) and `margin_mm` (a gap without a polygon) of a layer.
fn log_stability(rec: &Recorder, layer: Layer, st: &biped_gait::Stability) -> Result<(), RecordError> {
    rec.log_scalar(paths::stability(layer, "stable_x"), st.stable_x.unwrap_or(f64::NAN))?;
    rec.log_scalar(paths::stability(layer, "stable_y"), st.stable_y.unwrap_or(f64::NAN))?;
    rec.log_scalar(paths::margin_mm(layer), st.margin_m * 1e3)
}

/// Legend names and colours of the simulation recording's series, and its state lanes.
fn style_sim_series(rec: &Recorder, robot: &Robot) -> Result<(), RecordError> {
    for layer in [Layer::Plan, Layer::Sim] {
        let colour = layer.colour();
        for axis in ["stable_x", "stable_y"] {
            rec.style_series(paths::stability(layer, axis), &format!("{axis} {}", layer.label()), colour)?;
        }
        rec.style_series(paths::margin_mm(layer), &format!("margin {}", layer.label()), colour)?;
    }
    rec.style_series(paths::torso_deg(Layer::Plan, "upright"), "roll = pitch = 0 predicted", PREDICTED)?;
    rec.style_series(paths::torso_deg(Layer::Sim, "roll"), "roll simulated", Layer::Sim.colour())?;
    rec.style_series(paths::torso_deg(Layer::Sim, "pitch"), "pitch simulated", [255, 152, 0, 255])?;
    rec.style_series(
        paths::tilt_estimate_deg("roll"),
        "roll estimated (controller)",
        with_alpha(Layer::Sim.colour(), 120),
    )?;
    rec.style_series(paths::tilt_estimate_deg("pitch"), "pitch estimated (controller)", [255, 152, 0, 120])?;
    for side in Side::BOTH {
        let colour = FOOT_COLOURS[side.index()];
        for root in [paths::SLIP_MM, paths::NORMAL_FORCE_N] {
            rec.style_series(paths::per_foot(root, side), &format!("{side} foot"), colour)?;
        }
        rec.style_series(paths::sensed_force_n(side), &format!("{side} sole sensor"), with_alpha(colour, 120))?;
    }
    for leg in robot.legs() {
        for (k, j) in leg.joints.iter().enumerate() {
            let words = doc::joint_words(&j.name);
            rec.style_series(
                paths::joint_deg(Layer::Sim, leg.side, &j.name),
                &format!("{words} simulated"),
                JOINT_COLOURS[k],
            )?;
            rec.style_series(
                paths::joint_deg(Layer::Plan, leg.side, &j.name),
                &format!("{words} planned"),
                with_alpha(JOINT_COLOURS[k], 110),
            )?;
            rec.style_series(paths::per_joint(paths::TRACKING_ERROR_DEG, leg.side, &j.name), &words, JOINT_COLOURS[k])?;
            rec.style_series(paths::per_joint(paths::TORQUE_NM, leg.side, &j.name), &words, JOINT_COLOURS[k])?;
            rec.style_series(paths::per_joint(paths::CORRECTION_DEG, leg.side, &j.name), &words, JOINT_COLOURS[k])?;
        }
    }
    rec.style_lane(Lane::PlannedSupport, &feet_states(false))?;
    rec.style_lane(Lane::FeetOnGround, &feet_states(true))?;
    rec.style_lane(
        Lane::Phase,
        &[("settle", [158, 158, 158, 255]), ("walk", [67, 160, 71, 255]), ("hold", [120, 144, 156, 255])],
    )?;
    rec.style_lane(
        Lane::Verdict,
        &[
            ("agrees", [67, 160, 71, 255]),
            ("disagrees", [251, 140, 0, 255]),
            ("fallen", [229, 57, 53, 255]),
            ("blown up", [106, 27, 154, 255]),
        ],
    )
}

/// The run's events on `events/sim` and the verdict lane, each at its own time.
fn log_sim_events(rec: &Recorder, plan: &Plan, run: &SimRun) -> Result<(), RecordError> {
    let r = &run.report;
    let Some(first) = run.samples.first() else { return Ok(()) };
    let t_end = plan.samples.last().map_or(0.0, |s| s.t_s);
    // (time, level, new verdict state, text)
    let mut events: Vec<(f64, EventLevel, Option<&str>, String)> =
        vec![(first.t_s, EventLevel::Info, Some("agrees"), "settle starts".into())];
    if run.samples.iter().any(|s| s.phase == Phase::Walk) {
        let text = format!(
            "walk starts (the settle sank the torso {:.2} mm, tilt {:.2} deg)",
            r.settle.sink_mm, r.settle.tilt_deg
        );
        events.push((0.0, EventLevel::Info, None, text));
    }
    if r.completed {
        let text = format!("walk ends ({:.1} mm walked, {:.1} mm predicted)", r.distance_mm, r.predicted_distance_mm);
        events.push((t_end, EventLevel::Info, None, text));
    }
    if let Some(t) = r.first_tip_s {
        events.push((t, EventLevel::Warn, None, "first tipping (a planned stance foot off the ground)".into()));
    }
    if let Some(t) = r.first_scuff_s {
        events.push((t, EventLevel::Warn, None, "first scuffing (a planned swing foot on the ground)".into()));
    }
    if let (Some(t), Some(what)) = (r.first_disagreement_s, &r.first_disagreement) {
        events.push((t, EventLevel::Warn, Some("disagrees"), format!("first disagreement with the plan: {what}")));
    }
    if let (Some(t), Some(cause)) = (r.fall_time_s, &r.fall_cause) {
        events.push((t, EventLevel::Error, Some("fallen"), format!("FALL: {cause}")));
    }
    if let Some(t) = r.numerical_failure_time_s {
        let text = format!(
            "numerical failure, the run says nothing about the robot: {}",
            r.numerical_failure_message.as_deref().unwrap_or("")
        );
        events.push((t, EventLevel::Error, Some("blown up"), text));
    }
    for (t, level, state, text) in events {
        rec.set_time_s(t);
        if let Some(state) = state {
            rec.log_state(Lane::Verdict, state)?;
        }
        rec.mark_event(Layer::Sim, level, &format!("t = {t:.3} s: {text}"))?;
    }
    Ok(())
}
