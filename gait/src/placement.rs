//! The plan carried into the world (beyond the thesis, which plans in the
//! robot's own frames): per plan sample, where the plan's **UKKS** is in the
//! **world**, if planted feet never slip.
//!
//! * **Frames**: plan UKKS -> world. The torso stays upright (the plan's
//!   assumption, 5.2), so the world's axes are UKKS's and the map is a
//!   translation per sample: the UKKS origin in the world
//!   ([`planned_ukks_origins`]).
//! * **Planted feet stay where they are**: a foot the plan has down at this
//!   sample and the one before is planted ([`planted_feet`], [`planted_of`]);
//!   it does not move in the world, so UKKS sits where that foot's plan
//!   position (UKKS) meets its world position (the mean over the planted
//!   feet). Feet not planted follow UKKS.
//!
//! The planned ZMP ([`crate::zmp`]) takes the torso's acceleration from the
//! same planted feet; the simulation's prediction, the monitors, the
//! recording and the sweeps carry the plan into the world through
//! [`planned_ukks_origins`] (also `biped_gait::planned_ukks_origins` and
//! `biped_gait::zmp::planned_ukks_origins`). SI: metres.

use biped_model::{Robot, Side};
use nalgebra::{Point3, Vector3};

use crate::{Plan, Support};

/// Which feet are planted at plan sample `i`: down now and at the sample
/// before (the first sample: down now); if none is, those down now.
pub fn planted_feet(plan: &Plan, i: usize) -> [bool; 2] {
    planted_of(plan.samples[i].support, i.checked_sub(1).map(|j| plan.samples[j].support))
}

/// [`planted_feet`] from the support now and at the sample before (`None`: the first sample).
pub fn planted_of(now: Support, before: Option<Support>) -> [bool; 2] {
    let down = |sup: Support| [sup.left_down(), sup.right_down()];
    let now = down(now);
    let before = before.map_or(now, down);
    let both = [now[0] && before[0], now[1] && before[1]];
    if both.iter().any(|&b| b) { both } else { now }
}

/// The world pose of UKKS the plan implies, if planted feet never slip: per
/// plan sample, the UKKS origin in the world (m), starting from `start`.
///
/// A foot the plan has down at this sample and the previous one is planted
/// ([`planted_feet`]): UKKS sits where that foot's plan position (UKKS) meets
/// its world position (the mean over planted feet). Feet not planted follow
/// UKKS. The first sample plants the feet it has down.
pub fn planned_ukks_origins(robot: &Robot, plan: &Plan, start: Point3<f64>) -> Vec<Point3<f64>> {
    let feet_in_ukks = |i: usize| -> [Point3<f64>; 2] {
        Side::BOTH.map(|side| {
            let leg = robot.leg(side);
            let s = plan.samples[i].leg(side);
            leg.ukks_from_bbks * leg.bbks_from_foot(&s.q) * Point3::origin()
        })
    };
    if plan.samples.is_empty() {
        return Vec::new();
    }
    let f0 = feet_in_ukks(0);
    let mut feet_in_world = [start + f0[0].coords, start + f0[1].coords];
    let mut origins = Vec::with_capacity(plan.samples.len());
    let mut origin = start;
    for i in 0..plan.samples.len() {
        let f = feet_in_ukks(i);
        let planted = planted_feet(plan, i);
        let count = planted.iter().filter(|&&p| p).count();
        if count > 0 {
            let sum: Vector3<f64> = (0..2).filter(|&s| planted[s]).map(|s| feet_in_world[s] - f[s]).sum();
            origin = Point3::from(sum / count as f64);
        }
        for s in 0..2 {
            if !planted[s] {
                feet_in_world[s] = origin + f[s].coords;
            }
        }
        origins.push(origin);
    }
    origins
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::PlanConfig;
    use approx::assert_relative_eq;

    #[test]
    fn planted_feet_carry_the_thesis_plan_90_mm_forward() {
        let robot = Robot::thesis();
        let p = crate::plan(&robot, &PlanConfig::thesis()).unwrap();
        let origins = planned_ukks_origins(&robot, &p, Point3::new(0.0, 0.0, 0.2));
        let last = origins[origins.len() - 1];
        // (steps - 1) l = 3 x 30 mm forward, back to the middle sideways.
        assert_relative_eq!(last.x, 0.090, epsilon = 1e-9);
        assert_relative_eq!(last.y, 0.0, epsilon = 1e-9);
        // Never backwards; sideways by the weight shift s = 50 mm, which the
        // natural cubic spline overshoots by 3.2 mm.
        assert!(origins.windows(2).all(|w| w[1].x >= w[0].x - 1e-9));
        let max_y = origins.iter().map(|o| o.y.abs()).fold(0.0, f64::max);
        assert!((0.050..0.054).contains(&max_y), "max sideways {max_y}");
    }

    #[test]
    fn the_travel_is_steps_minus_1_l_on_any_grid_that_hits_the_support_points() {
        // Independent: (steps - 1) l = 90 mm, whatever the step duration, when
        // the sample grid has the support points' times (0.5 s per step on
        // 5 ms, 3 s per step on 10 ms). On a grid that misses them the plan's
        // own foot-to-foot slide in double support (1.4-2.2 mm, docs/plan.md)
        // moves the mean of the planted feet: characterisation, measured 24 Dec
        // (`biped simulate --servo ideal --step-duration-s 0.5 --json`):
        // 91.33 mm at 0.5 s per step on 20 ms, 90.47 mm at 3 s on 20 ms.
        let robot = Robot::thesis();
        let travel = |step_s: f64, dt_s: f64| {
            let cfg = PlanConfig {
                params: crate::GaitParams { step_duration_s: step_s, ..crate::GaitParams::thesis() },
                dt_s,
                ..PlanConfig::thesis()
            };
            let p = crate::plan(&robot, &cfg).unwrap();
            let o = planned_ukks_origins(&robot, &p, Point3::origin());
            o[o.len() - 1].x - o[0].x
        };
        for (step_s, dt_s) in [(0.5, 0.005), (2.0, 0.020), (2.0, 0.005), (3.0, 0.010)] {
            assert_relative_eq!(travel(step_s, dt_s), 0.090, epsilon = 1e-8);
        }
        assert_relative_eq!(travel(0.5, 0.020), 0.09133, epsilon = 1e-5);
        assert_relative_eq!(travel(3.0, 0.020), 0.09047, epsilon = 1e-5);
    }

    #[test]
    fn a_foot_is_planted_when_it_was_down_before_too() {
        use Support::{Both, Left, Right};
        // [left, right], by the rule: down now and at the sample before.
        assert_eq!(planted_of(Both, None), [true, true]);
        assert_eq!(planted_of(Both, Some(Both)), [true, true]);
        // The right foot has just touched down: not planted yet.
        assert_eq!(planted_of(Both, Some(Left)), [true, false]);
        // The left foot has just lifted: only the right is planted.
        assert_eq!(planted_of(Right, Some(Both)), [false, true]);
        // No foot down at both samples (a jump from left to right support):
        // those down now.
        assert_eq!(planted_of(Right, Some(Left)), [false, true]);
    }
}
