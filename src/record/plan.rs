//! [`record_plan`]: the kinematic robot following the planned joints, placed in
//! the world by the plan's planted feet (the sim crate's rule, see the module
//! docs of [`super`]).

use super::blueprint::{Camera, default_blueprint};
use super::paths::{self, Lane};
use super::robot::{Look, link_poses_in_world};
use super::scene::feet_states;
use super::{EventLevel, Ground, JOINT_COLOURS, Layer, RecordError, Recorder, doc};
use crate::scenario::Scenario;
use biped_gait::{Plan, Sample, Support};
use biped_model::{Robot, Side};
use nalgebra::{Isometry3, Point3, Translation3};
use std::path::{Path, PathBuf};

/// What [`record_plan`] or [`super::record_sim`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingSummary {
    /// The file.
    pub path: PathBuf,
    /// Number of samples recorded (plan samples, or simulation samples).
    pub samples: usize,
    /// First and last `sim_time`, s.
    pub time_range_s: (f64, f64),
    /// File size, bytes.
    pub bytes: u64,
}

/// The kinematic robot's torso pose in the world per plan sample: the UKKS
/// origins of [`biped_gait::planned_ukks_origins`] (planted feet stay
/// put, the torso stays upright), starting above the world origin at the height
/// that puts the lowest sole the plan has down at t = 0 on z = 0.
pub fn plan_world_from_ukks(robot: &Robot, plan: &Plan) -> Vec<Isometry3<f64>> {
    let Some(first) = plan.samples.first() else { return Vec::new() };
    let sole_bottom_z = |side: Side| {
        let leg = robot.leg(side);
        (leg.ukks_from_bbks * leg.bbks_from_foot(&first.leg(side).q) * Point3::new(0.0, 0.0, leg.sole_z)).z
    };
    let down: Vec<Side> = Side::BOTH
        .into_iter()
        .filter(|&s| match s {
            Side::Left => first.support.left_down(),
            Side::Right => first.support.right_down(),
        })
        .collect();
    let lowest = if down.is_empty() { Side::BOTH.to_vec() } else { down }
        .into_iter()
        .map(sole_bottom_z)
        .fold(f64::INFINITY, f64::min);
    biped_gait::planned_ukks_origins(robot, plan, Point3::new(0.0, 0.0, -lowest))
        .into_iter()
        .map(|o| Isometry3::from(Translation3::from(o.coords)))
        .collect()
}

/// The static test's picture of a plan sample in the world, for the torso
/// (UKKS origin) at `origin`, upright: the COG (the COM's UKKS x, y on the
/// ground), the COM in 3D and the support polygon on the ground.
pub(super) fn predicted_picture(origin: Point3<f64>, s: &Sample) -> (Point3<f64>, Point3<f64>, Vec<Point3<f64>>) {
    let on_ground = |x: f64, y: f64| Point3::new(origin.x + x, origin.y + y, 0.0);
    let cog = on_ground(s.com_in_ukks.x, s.com_in_ukks.y);
    let polygon = s.polygon_in_ukks.iter().map(|p| on_ground(p.x, p.y)).collect();
    (cog, origin + s.com_in_ukks.coords, polygon)
}

/// Each foot's target path in the world (foot frame origins) for the torso poses `world_from_ukks`.
pub(super) fn planned_foot_paths(
    robot: &Robot,
    plan: &Plan,
    world_from_ukks: &[Isometry3<f64>],
) -> [Vec<Point3<f64>>; 2] {
    Side::BOTH.map(|side| {
        let leg = robot.leg(side);
        plan.samples
            .iter()
            .zip(world_from_ukks)
            .map(|(s, w)| w * leg.ukks_from_bbks * s.leg(side).target_in_bbks)
            .collect()
    })
}

/// The side-front camera on a walk with these torso poses.
pub(super) fn camera_on(torsos: impl IntoIterator<Item = Point3<f64>>) -> Camera {
    let (mut x0, mut x1, mut y, mut z, mut n) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0.0, 0.0);
    for p in torsos {
        if p.iter().all(|v| v.is_finite()) {
            x0 = x0.min(p.x);
            x1 = x1.max(p.x);
            y += p.y;
            z += p.z;
            n += 1.0;
        }
    }
    if n == 0.0 {
        return Camera::side_front((0.0, 0.0), 0.0, 0.25);
    }
    Camera::side_front((x0, x1), y / n, z / n)
}

/// "t = 0.00 s: double support" and the like: the event of a support change.
pub(super) fn support_event(t_s: f64, support: Support) -> String {
    let text = match support {
        Support::Both => "double support",
        Support::Left => "single support on the left foot (right foot swings)",
        Support::Right => "single support on the right foot (left foot swings)",
    };
    format!("t = {t_s:.2} s: {text}")
}

/// Writes the recording of a plan to `path`: the kinematic robot following the
/// planned joints on the `sim_time` timeline, with the ground, the planned foot
/// paths, the COG and support polygon, the stability and joint series, the
/// support schedule, the violations and the scenario (see [`paths`]).
pub fn record_plan(
    robot: &Robot,
    plan: &Plan,
    scenario: &Scenario,
    path: &Path,
) -> Result<RecordingSummary, RecordError> {
    if plan.samples.is_empty() {
        return Err(RecordError::EmptyPlan);
    }
    let layer = Layer::Plan;
    let world_from_ukks = plan_world_from_ukks(robot, plan);
    let foot_paths = planned_foot_paths(robot, plan, &world_from_ukks);
    let camera = camera_on(world_from_ukks.iter().map(|w| Point3::from(w.translation.vector)));

    let rec = Recorder::create(path, &format!("plan: {}", scenario.name), &default_blueprint(&camera))?;
    let zmp = biped_gait::planned_zmp(robot, plan).ok().flatten();
    rec.log_markdown(paths::SCENARIO_DOC, &doc::plan_markdown(plan, zmp.as_deref(), scenario))?;
    rec.log_static_scene(&Ground::around(foot_paths.iter().flatten().copied(), 0.15))?;
    rec.log_robot_geometry(layer, robot, Look::Urdf(1.0), true)?;
    rec.log_foot_paths(layer, &foot_paths[0], &foot_paths[1])?;

    // Series styles (legend names and colours).
    let colour = layer.colour();
    for axis in ["stable_x", "stable_y"] {
        rec.style_series(paths::stability(layer, axis), &format!("{axis} {}", layer.label()), colour)?;
    }
    rec.style_series(paths::margin_mm(layer), &format!("margin {}", layer.label()), colour)?;
    for leg in robot.legs() {
        for (k, j) in leg.joints.iter().enumerate() {
            rec.style_series(paths::joint_deg(layer, leg.side, &j.name), &doc::joint_words(&j.name), JOINT_COLOURS[k])?;
        }
    }
    rec.style_lane(Lane::PlannedSupport, &feet_states(false))?;
    rec.style_lane(Lane::PlannedStability, &[("stable", [67, 160, 71, 255]), ("unstable", [229, 57, 53, 255])])?;
    let t_end = plan.samples[plan.samples.len() - 1].t_s;
    rec.log_stability_edges(plan.samples[0].t_s, t_end)?;

    let intervals = crate::report::plan::violation_intervals(plan);
    let mut next_interval = 0;
    let mut last_support: Option<Support> = None;
    let mut last_stable: Option<bool> = None;
    for (i, s) in plan.samples.iter().enumerate() {
        rec.set_time_s(s.t_s);
        let w = &world_from_ukks[i];
        rec.log_robot_pose(layer, link_poses_in_world(robot, w, [&s.legs[0].q, &s.legs[1].q]))?;
        let (cog, com, polygon) = predicted_picture(Point3::from(w.translation.vector), s);
        rec.log_cog(layer, cog, Some(com))?;
        rec.log_polygon(layer, &polygon)?;

        rec.log_scalar(paths::stability(layer, "stable_x"), s.stability.stable_x.unwrap_or(f64::NAN))?;
        rec.log_scalar(paths::stability(layer, "stable_y"), s.stability.stable_y.unwrap_or(f64::NAN))?;
        rec.log_scalar(paths::margin_mm(layer), s.stability.margin_m * 1e3)?;
        for (leg, ls) in robot.legs().iter().zip(&s.legs) {
            for (k, j) in leg.joints.iter().enumerate() {
                rec.log_scalar(paths::joint_deg(layer, leg.side, &j.name), ls.q[k].to_degrees())?;
            }
        }

        if last_support != Some(s.support) {
            rec.log_state(Lane::PlannedSupport, s.support.as_str())?;
            rec.mark_event(layer, EventLevel::Info, &support_event(s.t_s, s.support))?;
            last_support = Some(s.support);
        }
        if last_stable != Some(s.stability.stable) {
            rec.log_state(Lane::PlannedStability, if s.stability.stable { "stable" } else { "unstable" })?;
            last_stable = Some(s.stability.stable);
        }
        while next_interval < intervals.len() && intervals[next_interval].t_start_s <= s.t_s {
            rec.mark_event(
                layer,
                EventLevel::Warn,
                &format!("t = {}", crate::report::summary::violation_line(&intervals[next_interval])),
            )?;
            next_interval += 1;
        }
    }
    let bytes = rec.finish()?;
    Ok(RecordingSummary {
        path: path.to_path_buf(),
        samples: plan.samples.len(),
        time_range_s: (plan.samples[0].t_s, t_end),
        bytes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use biped_gait::PlanConfig;

    fn one_step() -> (Robot, Plan) {
        let robot = Robot::thesis();
        let mut cfg = PlanConfig::thesis();
        cfg.params.steps = 2;
        let plan = biped_gait::plan(&robot, &cfg).unwrap();
        (robot, plan)
    }

    #[test]
    fn the_stance_foot_stays_put_with_its_sole_on_the_ground() {
        let (robot, plan) = one_step();
        let w = plan_world_from_ukks(&robot, &plan);
        assert_eq!(w.len(), plan.samples.len());
        assert!(w[0].translation.x.abs() < 1e-12 && w[0].translation.y.abs() < 1e-12);
        for side in Side::BOTH {
            let leg = robot.leg(side);
            let mut fixed: Option<Point3<f64>> = None;
            for (i, s) in plan.samples.iter().enumerate() {
                let stance = match s.support {
                    Support::Left => Side::Left,
                    Support::Right => Side::Right,
                    Support::Both => {
                        fixed = None;
                        continue;
                    }
                };
                if stance != side {
                    continue;
                }
                let sole =
                    w[i] * leg.ukks_from_bbks * leg.bbks_from_foot(&s.leg(side).q) * Point3::new(0.0, 0.0, leg.sole_z);
                assert!(sole.z.abs() < 1e-3, "{side} stance sole {:.4} m off the ground at t = {}", sole.z, s.t_s);
                let f = *fixed.get_or_insert(sole);
                assert!((sole - f).norm() < 1e-9, "{side} stance foot slid at t = {}", s.t_s);
            }
        }
    }

    #[test]
    fn torso_advances_with_the_feet() {
        let (robot, plan) = one_step();
        let w = plan_world_from_ukks(&robot, &plan);
        let dx = w.last().unwrap().translation.x - w[0].translation.x;
        // Two steps (half, half) of l = 30 mm: the body ends 30 mm ahead.
        assert!((dx - plan.config.params.step_length_m).abs() < 2e-3, "torso moved {dx} m");
        let poses = link_poses_in_world(&robot, &w[0], [&plan.samples[0].legs[0].q, &plan.samples[0].legs[1].q]);
        assert_eq!(poses.len(), super::super::robot_links(&robot).len());
    }

    #[test]
    fn in_double_support_no_planted_foot_moves_more_than_half_the_feet_part() {
        // Independent of how the origins are computed (by the model's FK from the
        // recording's torso poses): where both feet are planted, each moves in the
        // world by at most half of how much the plan moves them relative to each
        // other (the plan's feet are not exactly rigid in double support), and the
        // first sample's planted soles stand on z = 0. Single support is
        // `the_stance_foot_stays_put_with_its_sole_on_the_ground`. (This test
        // compared the function with its own re-export before: issue 23.)
        let (robot, plan) = one_step();
        let w = plan_world_from_ukks(&robot, &plan);
        let sole_in = |i: usize, side: Side, world: bool| {
            let leg = robot.leg(side);
            let q = &plan.samples[i].leg(side).q;
            let in_ukks = leg.ukks_from_bbks * leg.bbks_from_foot(q) * Point3::new(0.0, 0.0, leg.sole_z);
            if world { w[i] * in_ukks } else { in_ukks }
        };
        let both_down = |i: usize| plan.samples[i].support == Support::Both;
        let (mut checked, mut largest_part) = (0, 0.0f64);
        for i in 1..plan.samples.len() {
            if !(both_down(i - 1) && both_down(i)) {
                continue;
            }
            let apart = |j: usize| sole_in(j, Side::Left, false) - sole_in(j, Side::Right, false);
            let part = (apart(i) - apart(i - 1)).norm();
            largest_part = largest_part.max(part);
            for side in Side::BOTH {
                let d = (sole_in(i, side, true) - sole_in(i - 1, side, true)).norm();
                assert!(
                    d <= 0.5 * part + 1e-9,
                    "sample {i}: the planted {side:?} sole moved {d} m, the feet parted {part} m"
                );
            }
            checked += 1;
        }
        assert!(checked > 10, "only {checked} double-support steps checked");
        println!("the plan's feet part by up to {:.3} mm per sample in double support", largest_part * 1e3);
        let first = Side::BOTH.into_iter().map(|s| sole_in(0, s, true).z).fold(f64::INFINITY, f64::min);
        assert!(first.abs() < 1e-12, "the first sample's lowest sole is at z = {first} m");
    }

    #[test]
    fn ground_covers_the_points_with_a_margin() {
        let g = Ground::around([Point3::new(0.5, -0.1, 0.0), Point3::new(-0.1, 0.2, 0.0)], 0.1);
        assert!(g.x_range_m.0 <= -0.2 && g.x_range_m.1 >= 0.6);
        assert!(g.y_range_m.0 <= -0.2 && g.y_range_m.1 >= 0.3);
    }
}
