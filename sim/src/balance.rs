//! The measured side of the dynamic prediction: the whole-robot centre of
//! pressure against the planned ZMP, the **capture point** against the
//! polygon of the feet in contact, and **when balance is lost** — all as pure
//! functions of a recorded run ([`BalanceSample`]s, made from a
//! [`SimRun`](crate::SimRun)'s samples by [`balance_samples`]), so they can be
//! tested on hand-made sequences.
//!
//! # Quantities (world frame, ground plane z = 0, SI)
//!
//! * **CoP**: the whole-robot centre of pressure of the ground contacts (on
//!   flat ground the measured ZMP).
//! * **Planned ZMP in the world**: the plan's multi-body ZMP
//!   ([`biped_gait::planned_zmp`], UKKS ground plane) carried into the world by
//!   the planted feet from the torso's position at the start of the walk
//!   ([`biped_gait::planned_ukks_origins`]), exactly as the predicted COG is.
//! * **Capture point** (instantaneous, linear inverted pendulum):
//!   xi = c + c' / omega with omega = sqrt(g / c_z), c the COM's ground
//!   projection, c' its horizontal velocity, c_z its height above the ground
//!   (Pratt et al. 2006; Englsberger et al. 2011). If xi lies inside the
//!   polygon of the feet in contact the robot can stop over its feet without
//!   a step; if it lies outside, the CoP cannot pull the COM back.
//!
//! # When balance is lost ([`BALANCE_CRITERION`])
//!
//! Balance is lost at the first walk-or-hold sample from which on, for at
//! least [`BalanceConfig::debounce_s`], at every sample
//!
//! 1. the capture point lies outside the polygon of the feet in contact by
//!    more than [`BalanceConfig::capture_tolerance_m`] (no contact, or a
//!    degenerate contact polygon — one edge — counts as outside), **and**
//! 2. the CoP is at the polygon's edge: within [`BalanceConfig::cop_edge_m`]
//!    of it, or outside, or there is no CoP (no load).
//!
//! Both together: the COM is heading out of what the feet can hold and the
//! feet are already pushing at the limit (the robot is pivoting about a sole
//! edge). Either alone happens in walks that recover: the capture point
//! leaves the single-support polygon briefly at every weight shift, and the
//! CoP reaches an edge when a sole rocks. The default values were fixed
//! before looking at any run: capture tolerance 0, CoP within 5 mm of the
//! edge (the contact points rapier reports are the sole's corners and edges,
//! so "at the edge" is exact to about a millimetre), 100 ms (five plan
//! samples; twice the contact debounce of [`crate::SimConfig`]).

use biped_gait::{Plan, ZmpSample, planned_ukks_origins, static_stability, zmp::GRAVITY_M_PER_S2};
use biped_model::Robot;
use nalgebra::{Point2, Point3, Vector3};

use crate::simulate::{Phase, SimSample};

/// The balance-lost criterion in words, for reports.
pub const BALANCE_CRITERION: &str = "first time from which, for at least debounce_s, the capture point \
     c + c'/omega (omega = sqrt(g / c_z)) lies outside the polygon of the feet in contact by more than \
     capture_tolerance_mm and the whole-robot CoP is within cop_edge_mm of that polygon's edge (or outside \
     it, or there is no contact)";

/// Thresholds of the balance-lost criterion (module docs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BalanceConfig {
    /// How far outside the contact polygon the capture point must be, m.
    pub capture_tolerance_m: f64,
    /// How close to the polygon's edge the CoP counts as "at the edge", m.
    pub cop_edge_m: f64,
    /// How long both must hold, s.
    pub debounce_s: f64,
}

impl Default for BalanceConfig {
    fn default() -> Self {
        BalanceConfig { capture_tolerance_m: 0.0, cop_edge_m: 0.005, debounce_s: 0.100 }
    }
}

/// What the balance analysis needs of one recorded sample (world frame).
#[derive(Debug, Clone, PartialEq)]
pub struct BalanceSample {
    /// Walk time, s.
    pub t_s: f64,
    /// Part of the run.
    pub phase: Phase,
    /// Whole-robot COM, m (z above the ground plane z = 0).
    pub com_in_world: Point3<f64>,
    /// COM velocity, m/s.
    pub com_vel_in_world: Vector3<f64>,
    /// Whole-robot CoP on the ground, if any load.
    pub cop_in_world: Option<Point2<f64>>,
    /// The polygon of the feet in contact (convex, counter-clockwise).
    pub polygon_in_world: Vec<Point2<f64>>,
    /// The planned ZMP at this time, in the world, if the plan has one.
    pub planned_zmp_in_world: Option<Point2<f64>>,
}

/// The balance quantities of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalanceRow {
    /// Walk time, s.
    pub t_s: f64,
    /// Capture point on the ground, m (NaN when the COM is not above the ground).
    pub capture_point_in_world: Point2<f64>,
    /// Signed distance of the capture point to the contact polygon, m (> 0 inside).
    pub capture_margin_m: f64,
    /// Signed distance of the CoP to the contact polygon, m (`None` without CoP).
    pub cop_margin_m: Option<f64>,
    /// |CoP - planned ZMP|, m, when both exist.
    pub zmp_error_m: Option<f64>,
    /// Both conditions of the criterion hold at this sample.
    pub at_risk: bool,
}

/// The balance part of a run's report.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BalanceReport {
    /// The criterion ([`BALANCE_CRITERION`]) and its thresholds.
    pub criterion: &'static str,
    /// The thresholds, mm and s.
    pub capture_tolerance_mm: f64,
    /// CoP "at the edge" distance, mm.
    pub cop_edge_mm: f64,
    /// Debounce, s.
    pub debounce_s: f64,
    /// First time balance is lost, s (walk time); `None`: never.
    pub balance_lost_s: Option<f64>,
    /// How much earlier than the fall balance was lost, s (fall time minus
    /// `balance_lost_s`; `None` without a fall or without a loss).
    pub balance_lost_before_fall_s: Option<f64>,
    /// The plan's ZMP stays in the planned support polygon (`None`: no ZMP, no interpolation).
    pub planned_zmp_stable: Option<bool>,
    /// The plan's smallest ZMP margin, mm.
    pub planned_min_zmp_margin_mm: Option<f64>,
    /// Smallest capture-point margin over the walk, mm (negative: outside),
    /// over the samples with a contact polygon.
    pub min_capture_margin_mm: Option<f64>,
    /// Walk samples with both CoP and planned ZMP, over which the errors are taken.
    pub zmp_error_samples: usize,
    /// RMS of |CoP - planned ZMP| over the walk, mm.
    pub zmp_error_rms_mm: Option<f64>,
    /// Largest |CoP - planned ZMP| over the walk, mm.
    pub zmp_error_max_mm: Option<f64>,
    /// Time of that largest error, s.
    pub zmp_error_max_t_s: Option<f64>,
}

/// Capture point xi = c + c'/omega, omega = sqrt(g / c_z), on the ground (NaN
/// for a COM at or below the ground).
pub fn capture_point(com: &Point3<f64>, com_vel: &Vector3<f64>, g: f64) -> Point2<f64> {
    if com.z <= 0.0 {
        return Point2::new(f64::NAN, f64::NAN);
    }
    let omega = (g / com.z).sqrt();
    Point2::new(com.x + com_vel.x / omega, com.y + com_vel.y / omega)
}

/// Per-sample balance quantities.
pub fn balance_rows(samples: &[BalanceSample], cfg: &BalanceConfig) -> Vec<BalanceRow> {
    samples
        .iter()
        .map(|s| {
            let xi = capture_point(&s.com_in_world, &s.com_vel_in_world, GRAVITY_M_PER_S2);
            let capture_margin_m = static_stability(&s.polygon_in_world, xi).margin_m;
            let cop_margin_m = s.cop_in_world.map(|c| static_stability(&s.polygon_in_world, c).margin_m);
            let capture_out = capture_margin_m.is_nan() || capture_margin_m < -cfg.capture_tolerance_m;
            let cop_at_edge = cop_margin_m.is_none_or(|m| m.is_nan() || m <= cfg.cop_edge_m);
            BalanceRow {
                t_s: s.t_s,
                capture_point_in_world: xi,
                capture_margin_m,
                cop_margin_m,
                zmp_error_m: match (s.cop_in_world, s.planned_zmp_in_world) {
                    (Some(c), Some(z)) if z.x.is_finite() && z.y.is_finite() => Some((c - z).norm()),
                    _ => None,
                },
                at_risk: capture_out && cop_at_edge,
            }
        })
        .collect()
}

/// The first time balance is lost (module docs): the start of the first run
/// of at-risk walk-or-hold samples that lasts at least `debounce_s`; with
/// `ends_in_fall` (the recording stops at a fall) also the start of an
/// at-risk stretch that reaches the end of the recording, however short.
pub fn balance_lost_s(
    samples: &[BalanceSample],
    rows: &[BalanceRow],
    debounce_s: f64,
    ends_in_fall: bool,
) -> Option<f64> {
    let mut start: Option<f64> = None;
    for (s, r) in samples.iter().zip(rows) {
        if s.phase == Phase::Settle {
            continue;
        }
        if r.at_risk {
            let t0 = *start.get_or_insert(s.t_s);
            if s.t_s - t0 >= debounce_s - 1e-9 {
                return Some(t0);
            }
        } else {
            start = None;
        }
    }
    // Still at risk at the end of a recording that stopped at the fall.
    start.filter(|_| ends_in_fall)
}

/// The whole analysis: rows, the first loss of balance and the error
/// statistics; `fall_time_s`: the recording stops at a fall then.
pub fn analyse(
    samples: &[BalanceSample],
    cfg: &BalanceConfig,
    fall_time_s: Option<f64>,
) -> (BalanceReport, Vec<BalanceRow>) {
    let rows = balance_rows(samples, cfg);
    let lost = balance_lost_s(samples, &rows, cfg.debounce_s, fall_time_s.is_some());
    let walk = || samples.iter().zip(&rows).filter(|(s, _)| s.phase == Phase::Walk);
    let min_capture = walk()
        .map(|(_, r)| r.capture_margin_m)
        // Finite margins only: no contact gives minus infinity (counted as outside above).
        .filter(|m| m.is_finite())
        .fold(None, |acc: Option<f64>, m| Some(acc.map_or(m, |a| a.min(m))));
    let errors: Vec<(f64, f64)> = walk().filter_map(|(s, r)| r.zmp_error_m.map(|e| (s.t_s, e))).collect();
    let rms =
        (!errors.is_empty()).then(|| (errors.iter().map(|e| e.1 * e.1).sum::<f64>() / errors.len() as f64).sqrt());
    let max = errors.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
    let finite_mm = |v: f64| v.is_finite().then_some(v * 1e3);
    (
        BalanceReport {
            criterion: BALANCE_CRITERION,
            capture_tolerance_mm: cfg.capture_tolerance_m * 1e3,
            cop_edge_mm: cfg.cop_edge_m * 1e3,
            debounce_s: cfg.debounce_s,
            balance_lost_s: lost,
            balance_lost_before_fall_s: lost.zip(fall_time_s).map(|(l, f)| f - l),
            planned_zmp_stable: None,
            planned_min_zmp_margin_mm: None,
            min_capture_margin_mm: min_capture.and_then(finite_mm),
            zmp_error_samples: errors.len(),
            zmp_error_rms_mm: rms.map(|v| v * 1e3),
            zmp_error_max_mm: max.map(|m| m.1 * 1e3),
            zmp_error_max_t_s: max.map(|m| m.0),
        },
        rows,
    )
}

/// [`analyse`] for a simulated run of `plan`: the plan's ZMP
/// ([`biped_gait::planned_zmp`]; none if it cannot be made), the samples, the
/// report with the plan's ZMP verdict.
pub fn analyse_run(
    robot: &Robot,
    plan: &Plan,
    samples: &[SimSample],
    fall_time_s: Option<f64>,
    cfg: &BalanceConfig,
) -> (BalanceReport, Vec<BalanceRow>) {
    let zmp = biped_gait::planned_zmp(robot, plan).ok().flatten();
    let bs = balance_samples(robot, plan, zmp.as_deref(), samples);
    let (mut report, rows) = analyse(&bs, cfg, fall_time_s);
    if let Some(z) = &zmp {
        report.planned_zmp_stable = Some(biped_gait::zmp_stable(z));
        let m = biped_gait::zmp::min_zmp_margin_m(z);
        report.planned_min_zmp_margin_mm = m.is_finite().then_some(m * 1e3);
    }
    (report, rows)
}

/// The [`BalanceSample`]s of a recorded run: its samples with the plan's ZMP
/// carried into the world. The walk's first sample anchors the plan (its
/// torso position is where the simulation anchored the predicted COG).
pub fn balance_samples(
    robot: &Robot,
    plan: &Plan,
    zmp: Option<&[ZmpSample]>,
    samples: &[SimSample],
) -> Vec<BalanceSample> {
    let origins =
        samples.iter().find(|s| s.phase == Phase::Walk).map(|s| planned_ukks_origins(robot, plan, s.torso_in_world));
    samples
        .iter()
        .map(|s| {
            let planned_zmp_in_world = match (&origins, zmp, s.phase) {
                (Some(o), Some(z), Phase::Walk) => {
                    let i = plan.samples.partition_point(|p| p.t_s <= s.t_s + 1e-9).max(1) - 1;
                    z.get(i).zip(o.get(i)).map(|(z, o)| Point2::new(o.x + z.zmp_in_ukks.x, o.y + z.zmp_in_ukks.y))
                }
                _ => None,
            };
            BalanceSample {
                t_s: s.t_s,
                phase: s.phase,
                com_in_world: s.com_in_world,
                com_vel_in_world: s.com_vel_in_world,
                cop_in_world: s.cop_in_world.map(|c| c.xy()),
                polygon_in_world: s.polygon_in_world.clone(),
                planned_zmp_in_world,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// A 127 x 54 mm sole centred at the origin (the thesis's, Table 5.4).
    fn sole() -> Vec<Point2<f64>> {
        biped_gait::convex_hull(&[
            Point2::new(0.0635, 0.027),
            Point2::new(-0.0635, 0.027),
            Point2::new(-0.0635, -0.027),
            Point2::new(0.0635, -0.027),
        ])
    }

    fn sample(t_s: f64, com: Point3<f64>, vel: Vector3<f64>, cop: Option<Point2<f64>>) -> BalanceSample {
        BalanceSample {
            t_s,
            phase: Phase::Walk,
            com_in_world: com,
            com_vel_in_world: vel,
            cop_in_world: cop,
            polygon_in_world: sole(),
            planned_zmp_in_world: Some(Point2::origin()),
        }
    }

    #[test]
    fn capture_point_of_a_pendulum_at_rest_is_its_ground_projection() {
        let xi = capture_point(&Point3::new(0.01, -0.02, 0.2), &Vector3::zeros(), 9.81);
        assert_abs_diff_eq!(xi, Point2::new(0.01, -0.02));
        // Moving at v, it is v / omega ahead: at c_z = 0.2 m, omega = 7.0 1/s.
        let xi = capture_point(&Point3::new(0.0, 0.0, 0.2), &Vector3::new(0.14, 0.0, 0.0), 9.81);
        assert_abs_diff_eq!(xi.x, 0.14 / (9.81_f64 / 0.2).sqrt(), epsilon = 1e-15);
        assert!(capture_point(&Point3::new(0.0, 0.0, 0.0), &Vector3::zeros(), 9.81).x.is_nan());
    }

    #[test]
    fn a_robot_standing_still_never_loses_balance() {
        let s: Vec<_> = (0..50)
            .map(|k| sample(k as f64 * 0.02, Point3::new(0.0, 0.0, 0.2), Vector3::zeros(), Some(Point2::origin())))
            .collect();
        let (report, rows) = analyse(&s, &BalanceConfig::default(), None);
        assert_eq!(report.balance_lost_s, None);
        assert!(rows.iter().all(|r| !r.at_risk));
        assert_abs_diff_eq!(report.min_capture_margin_mm.unwrap(), 27.0, epsilon = 1e-9);
        assert_eq!(report.zmp_error_rms_mm, Some(0.0));
        assert_eq!(report.zmp_error_samples, 50);
    }

    #[test]
    fn a_tipping_robot_loses_balance_when_both_conditions_last_the_debounce() {
        // The COM drifts sideways, accelerating (a hand-made exponential
        // divergence); the CoP sits at the left edge (y = 27 mm) from 0.4 s on.
        let omega = (9.81_f64 / 0.2).sqrt();
        let s: Vec<_> = (0..60)
            .map(|k| {
                let t = k as f64 * 0.02;
                let y = 0.005 * (omega * t / 4.0).exp();
                let vy = 0.005 * omega / 4.0 * (omega * t / 4.0).exp();
                let cop = if t >= 0.4 { Point2::new(0.0, 0.027) } else { Point2::new(0.0, y.min(0.02)) };
                sample(t, Point3::new(0.0, y, 0.2), Vector3::new(0.0, vy, 0.0), Some(cop))
            })
            .collect();
        let (report, rows) = analyse(&s, &BalanceConfig::default(), Some(1.2));
        // The capture point y + vy / omega = 1.25 y leaves the sole (27 mm) when y > 21.6 mm:
        // exp(omega t / 4) > 4.32, t > 4 ln(4.32) / omega = 0.836 s, i.e. the sample at 0.84 s.
        let first_out = rows.iter().find(|r| r.capture_margin_m < 0.0).unwrap().t_s;
        assert_abs_diff_eq!(first_out, 0.84, epsilon = 1e-9);
        assert_eq!(report.balance_lost_s, Some(first_out));
    }

    #[test]
    fn a_short_excursion_is_not_a_loss_of_balance() {
        // Capture point out and CoP at the edge for 60 ms (3 samples), then back.
        let s: Vec<_> = (0..40)
            .map(|k| {
                let t = k as f64 * 0.02;
                let out = (0.5..0.55).contains(&t);
                let vel = if out { Vector3::new(0.0, 0.3, 0.0) } else { Vector3::zeros() };
                let cop = if out { Point2::new(0.0, 0.026) } else { Point2::origin() };
                sample(t, Point3::new(0.0, 0.0, 0.2), vel, Some(cop))
            })
            .collect();
        let (report, rows) = analyse(&s, &BalanceConfig::default(), None);
        assert_eq!(rows.iter().filter(|r| r.at_risk).count(), 3);
        assert_eq!(report.balance_lost_s, None);
        // The same excursion held for 120 ms is a loss.
        let long: Vec<_> = (0..40)
            .map(|k| {
                let t = k as f64 * 0.02;
                let out = (0.5..0.62).contains(&t);
                let vel = if out { Vector3::new(0.0, 0.3, 0.0) } else { Vector3::zeros() };
                let cop = if out { Point2::new(0.0, 0.026) } else { Point2::origin() };
                sample(t, Point3::new(0.0, 0.0, 0.2), vel, Some(cop))
            })
            .collect();
        assert_eq!(analyse(&long, &BalanceConfig::default(), None).0.balance_lost_s, Some(0.5));
    }

    #[test]
    fn capture_point_out_alone_or_cop_at_the_edge_alone_is_not_a_loss() {
        let cfg = BalanceConfig::default();
        let moving = Vector3::new(0.0, 0.3, 0.0);
        let only_xi: Vec<_> = (0..20)
            .map(|k| sample(k as f64 * 0.02, Point3::new(0.0, 0.0, 0.2), moving, Some(Point2::origin())))
            .collect();
        assert_eq!(analyse(&only_xi, &cfg, None).0.balance_lost_s, None);
        let only_cop: Vec<_> = (0..20)
            .map(|k| {
                sample(k as f64 * 0.02, Point3::new(0.0, 0.0, 0.2), Vector3::zeros(), Some(Point2::new(0.06, 0.0)))
            })
            .collect();
        assert_eq!(analyse(&only_cop, &cfg, None).0.balance_lost_s, None);
    }

    #[test]
    fn lifted_off_counts_as_outside_and_a_fall_recording_ends_lost() {
        // No contact for the last 40 ms before the recording stops at a fall.
        let mut s: Vec<_> = (0..10)
            .map(|k| sample(k as f64 * 0.02, Point3::new(0.0, 0.0, 0.2), Vector3::zeros(), Some(Point2::origin())))
            .collect();
        for t in [0.20, 0.22] {
            let mut x = sample(t, Point3::new(0.0, 0.0, 0.2), Vector3::zeros(), None);
            x.polygon_in_world.clear();
            s.push(x);
        }
        assert_eq!(analyse(&s, &BalanceConfig::default(), Some(1.2)).0.balance_lost_s, Some(0.20));
        assert_eq!(analyse(&s, &BalanceConfig::default(), None).0.balance_lost_s, None);
    }

    #[test]
    fn zmp_error_statistics_are_rms_and_max_over_the_walk() {
        // Errors 3, 4 mm: RMS sqrt((9 + 16) / 2) = 3.536 mm, max 4 mm at the second sample.
        let mut s = vec![
            sample(0.0, Point3::new(0.0, 0.0, 0.2), Vector3::zeros(), Some(Point2::new(0.003, 0.0))),
            sample(0.02, Point3::new(0.0, 0.0, 0.2), Vector3::zeros(), Some(Point2::new(0.0, -0.004))),
        ];
        let mut settle = s[0].clone();
        settle.phase = Phase::Settle;
        settle.cop_in_world = Some(Point2::new(0.05, 0.0));
        s.insert(0, settle);
        let (r, _) = analyse(&s, &BalanceConfig::default(), None);
        assert_eq!(r.zmp_error_samples, 2);
        assert_abs_diff_eq!(r.zmp_error_rms_mm.unwrap(), 12.5_f64.sqrt(), epsilon = 1e-9);
        assert_abs_diff_eq!(r.zmp_error_max_mm.unwrap(), 4.0, epsilon = 1e-9);
        assert_eq!(r.zmp_error_max_t_s, Some(0.02));
    }
}
