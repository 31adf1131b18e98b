//! The run against the plan's static prediction: the settle, the travel, and
//! the simulated centre of gravity and stability against the planned ones.

use biped_gait::{Plan, Stability, planned_ukks_origins, static_stability, support_polygon};
use biped_model::{Robot, rpy_from_rotation};
use nalgebra::{Isometry3, Point2, Point3};

use super::span::{Span, feet_of, tilt_of};
use crate::report::{FootState, SettleReport};

/// The plan carried into the world from where the walk started: UKKS's
/// planned origin per sample (world, m), anchored at the torso after the
/// settle; `None` before the walk (the plan's own frame).
pub struct Anchored<'a> {
    plan: &'a Plan,
    origins: Option<Vec<Point3<f64>>>,
}

impl<'a> Anchored<'a> {
    /// The plan anchored at the span's walk start, if the run reaches it.
    pub fn new(robot: &Robot, plan: &'a Plan, span: &Span) -> Self {
        let origins = span.settle_end().map(|n| {
            let p = span.trace.steps[n].torso.translation.vector;
            planned_ukks_origins(robot, plan, Point3::from(p))
        });
        Anchored { plan, origins }
    }

    /// The plan with no anchor (before the walk: the plan's own frame).
    pub fn unanchored(plan: &'a Plan) -> Self {
        Anchored { plan, origins: None }
    }

    /// The planned COG on the ground (world) and the plan's static test at a
    /// plan sample, or at the sample at or before `t_s` (the last one after the end).
    pub fn predicted(&self, t_s: f64, index: Option<usize>) -> (Point2<f64>, Stability) {
        let plan = self.plan;
        let i = index.unwrap_or_else(|| plan.samples.partition_point(|s| s.t_s <= t_s).max(1) - 1);
        let s = &plan.samples[i];
        let origin = self.origins.as_ref().map_or(Point3::origin(), |o| o[i]);
        (Point2::new(origin.x + s.com_in_ukks.x, origin.y + s.com_in_ukks.y), s.stability)
    }
}

/// The support polygon of the feet in contact: their sole corners projected on the ground.
pub fn polygon_of(feet: &[FootState; 2]) -> Vec<Point2<f64>> {
    let corners = |f: &FootState| f.sole_corners_in_world.map(|c| Point2::new(c.x, c.y));
    let left = feet[0].contact.then(|| corners(&feet[0]));
    let right = feet[1].contact.then(|| corners(&feet[1]));
    support_polygon(left.as_ref(), right.as_ref())
}

/// The settle: how the robot came to rest before the walk (zeros when the run
/// does not reach the walk's start).
pub fn settle(robot: &Robot, span: &Span) -> SettleReport {
    let meta = &span.trace.meta;
    let mut r = SettleReport {
        settle_s: meta.settle_steps as f64 * meta.dt_s,
        sink_mm: 0.0,
        tilt_deg: 0.0,
        penetration_mm: 0.0,
        both_feet_down: false,
        max_tracking_error_deg: super::tracking::settle_max_error_rad(span).to_degrees(),
        drift_mm: 0.0,
    };
    let Some(n) = span.settle_end() else { return r };
    let start = span.trace.steps[0].torso.translation.vector;
    let snap = &span.trace.steps[n];
    let p = snap.torso.translation.vector;
    let feet = feet_of(robot, snap, span.criteria);
    r.sink_mm = (start.z - p.z) * 1e3;
    r.tilt_deg = tilt_of(&snap.torso).to_degrees();
    let lowest = feet.iter().flat_map(|f| f.sole_corners_in_world.iter()).map(|c| c.z).fold(f64::INFINITY, f64::min);
    r.penetration_mm = -lowest * 1e3;
    r.both_feet_down = feet.iter().all(|f| f.contact);
    r.drift_mm = (p - start).xy().norm() * 1e3;
    r
}

/// How far the torso travelled over the walk (from the settle's end to the
/// plan's end, or to the fall): forward and sideways (world x, y, m) and its
/// yaw (rad, wrapped to [-pi, pi)); zeros after a blow-up or when the run does
/// not reach the walk.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Travel {
    /// Along world x (m).
    pub forward_m: f64,
    /// Along world y (m).
    pub lateral_m: f64,
    /// Yaw change (rad).
    pub yaw_rad: f64,
}

/// The travel of a span ([`Travel`]).
pub fn travel(span: &Span) -> Travel {
    let meta = &span.trace.meta;
    let end_n = (meta.settle_steps + meta.walk_steps) as usize;
    let walk_end: Option<Isometry3<f64>> = if span.reaches(end_n) {
        Some(span.trace.steps[end_n].torso)
    } else {
        span.fall.as_ref().map(|f| span.trace.steps[f.step].torso)
    };
    match (span.settle_end(), walk_end, span.failure()) {
        (Some(a), Some(b), None) => {
            let a = span.trace.steps[a].torso;
            let d = b.translation.vector - a.translation.vector;
            let yaw = |iso: &Isometry3<f64>| rpy_from_rotation(&iso.rotation.to_rotation_matrix()).2;
            let dyaw = yaw(&b) - yaw(&a);
            let dyaw = (dyaw + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
            Travel { forward_m: d.x, lateral_m: d.y, yaw_rad: dyaw }
        }
        _ => Travel::default(),
    }
}

/// The simulated walk against the static prediction, over the walk (the
/// margins, COG and CoP until the plan's last sample; tilts in the hold too).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Prediction {
    /// Largest torso tilt (rad).
    pub max_tilt_rad: f64,
    /// Largest tilt of each planned stance foot (rad; left, right).
    pub max_stance_tilt_rad: [f64; 2],
    /// Smallest static margin of the simulated COG over the feet in contact (m).
    pub min_margin_m: Option<f64>,
    /// Largest distance of the simulated COG from the planned one (m, ground plane).
    pub max_cog_error_m: f64,
    /// Largest distance of the centre of pressure from the planned COG (m).
    pub max_cop_offset_m: f64,
}

/// The prediction verdict of a span (none with a fixed torso).
pub fn prediction(robot: &Robot, plan: &Plan, span: &Span) -> Prediction {
    let mut out = Prediction::default();
    if span.trace.meta.fixed_torso {
        return out;
    }
    let anchored = Anchored::new(robot, plan, span);
    for step in span.steps().filter(|s| s.in_walk) {
        let now = step.now;
        let feet = feet_of(robot, now, span.criteria);
        let support = plan.support_points.support_at(step.t_s);
        let planned = [support.left_down(), support.right_down()];
        out.max_tilt_rad = out.max_tilt_rad.max(tilt_of(&now.torso));
        for s in 0..2 {
            if planned[s] {
                out.max_stance_tilt_rad[s] = out.max_stance_tilt_rad[s].max(feet[s].tilt_rad);
            }
        }
        if step.in_plan {
            // The static test of the simulated COG over the feet in contact (world ground plane).
            let polygon = polygon_of(&feet);
            if !polygon.is_empty() {
                let m = static_stability(&polygon, now.com_in_world.xy()).margin_m;
                out.min_margin_m = Some(out.min_margin_m.map_or(m, |old: f64| old.min(m)));
            }
            let (cog_pred, _) = anchored.predicted(step.t_s, None);
            out.max_cog_error_m = out.max_cog_error_m.max((now.com_in_world.xy() - cog_pred).norm());
            if let Some(cop) = now.cop_in_world {
                out.max_cop_offset_m = out.max_cop_offset_m.max((cop.xy() - cog_pred).norm());
            }
        }
    }
    out
}
