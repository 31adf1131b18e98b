//! Sampling of both feet's interpolated trajectories on a uniform time grid
//! ([`sample`], spec section 7): the support points themselves, the cubic
//! spline (eqs. 3.6-3.13) or the B-spline re-sampled in time (eqs. 3.14-3.15,
//! beyond the thesis), with analytic velocities and accelerations.

use nalgebra::{Point3, Vector3};

use super::{BSpline, Interpolation, NaturalCubicSpline};
use crate::error::GaitError;
use crate::support::{SupportPoints, check_times};

/// Largest number of samples [`sample`] produces (about 100 MB of samples
/// with velocities). At 1 ms this is 1000 s of gait; for denser use evaluate
/// the curves directly.
pub const MAX_SAMPLES: usize = 1_000_000;

/// Snap distance of the sampling grid, as a fraction of `dt_s`: a grid time
/// this close to a support time becomes that support time exactly, and a
/// grid time this close to the end is dropped in favour of the end time (so
/// 8 s / 20 ms gives 401 samples even if 8 / 0.02 rounds to 400.000...01).
const GRID_SNAP: f64 = 1e-6;

/// Note on [`FootSamples`] from [`Interpolation::None`].
pub const NOTE_NONE: &str = "support points at their own times; no interpolation, no velocities";
/// Note on [`FootSamples`] from [`Interpolation::Cubic`].
pub const NOTE_CUBIC: &str = "natural cubic spline per component over time (eqs. 3.6-3.13) \
     on a uniform time grid; analytic velocities (3.13)";
/// Note on [`FootSamples`] from [`Interpolation::CubicClamped`].
pub const NOTE_CUBIC_CLAMPED: &str = "clamped cubic spline per component over time (eqs. 3.6-3.13 with \
     zero velocity at the first and the last support point, beyond the thesis) on a uniform time grid; \
     analytic velocities";
/// Note on [`FootSamples`] from [`Interpolation::BSpline`].
pub const NOTE_BSPLINE: &str = "cubic B-spline approximation with time as a fourth component \
     (eqs. 3.14-3.15), re-sampled on a uniform time grid by inverting t(u) (beyond the thesis, \
     which sampled u uniformly); velocities by the chain rule dx/dt = (dx/du)/(dt/du)";

/// Foot accelerations (m/s^2, each foot in its own BBKS) of one sampling, for
/// the dynamic prediction ([`crate::zmp`]); `None` without interpolation.
pub type FootAccelerations = Option<[Vec<Vector3<f64>>; 2]>;

/// Foot positions (and velocities) of both feet over time.
#[derive(Debug, Clone, PartialEq)]
pub struct FootSamples {
    /// Sample times, seconds, strictly increasing.
    pub t_s: Vec<f64>,
    /// Left foot point in the left BBKS, metres.
    pub left: Vec<Point3<f64>>,
    /// Right foot point in the right BBKS, metres.
    pub right: Vec<Point3<f64>>,
    /// Left foot velocity in the left BBKS, m/s (`None` without interpolation).
    pub left_vel: Option<Vec<Vector3<f64>>>,
    /// Right foot velocity in the right BBKS, m/s (`None` without interpolation).
    pub right_vel: Option<Vec<Vector3<f64>>>,
    /// Left and right foot accelerations, analytic (the splines' second
    /// derivatives; for the B-spline by the chain rule
    /// d^2x/dt^2 = (x_uu - x_t t_uu) / t_u^2); `None` without interpolation.
    pub acc: FootAccelerations,
    /// Whether `t_s` is the uniform grid t_0 + k dt_s, ending exactly at the
    /// last support time (the last interval may then be shorter than dt_s).
    /// Grid times within 1e-6 dt_s of a support time are that support time
    /// exactly, so [`SupportPoints::support_at`] sees phase boundaries
    /// without rounding.
    pub time_uniform: bool,
    /// How the samples were made ([`NOTE_NONE`], [`NOTE_CUBIC`], [`NOTE_BSPLINE`]).
    pub note: &'static str,
}

impl FootSamples {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Whether there are no samples (never for [`sample`]'s output).
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }
}

/// Samples both feet's trajectories with method `interp`.
///
/// * [`Interpolation::None`]: the support points at their own times; no
///   velocities; `dt_s` is validated but not used.
/// * [`Interpolation::Cubic`]: one [`NaturalCubicSpline`] per component and
///   foot, evaluated at t = t_0, t_0 + dt_s, ..., the last sample exactly at
///   the last support time (thesis set: 8 s every 20 ms = 401 samples);
///   grid times within 1e-6 dt_s of a support time are snapped to it;
///   analytic velocities (3.13).
/// * [`Interpolation::BSpline`]: one 4-component [`BSpline`] per foot over
///   `[x, y, z, t]`, re-sampled on the same time grid through
///   [`BSpline::param_for_time`]; velocities by the chain rule (see
///   [`NOTE_BSPLINE`]). Both feet share the time component, so one inversion
///   serves both.
///
/// Errors: `dt_s` not finite and > 0; support vectors of unequal length,
/// fewer than 2 points (4 for the B-spline), non-finite or non-increasing
/// times, non-finite points; more than [`MAX_SAMPLES`] samples.
///
/// ```
/// use biped_gait::{GaitParams, Interpolation, sample, support_points};
/// let sp = support_points(&GaitParams::thesis(), None)?;
/// let s = sample(&sp, Interpolation::Cubic, 0.020)?;
/// assert_eq!(s.len(), 401);
/// assert_eq!(*s.t_s.last().unwrap(), 8.0);
/// # Ok::<(), biped_gait::GaitError>(())
/// ```
pub fn sample(support: &SupportPoints, interp: Interpolation, dt_s: f64) -> Result<FootSamples, GaitError> {
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(GaitError::InvalidParameter { name: "dt_s", value: dt_s, expected: "a finite value > 0" });
    }
    check_support(support)?;

    match interp {
        Interpolation::None => Ok(FootSamples {
            t_s: support.t_s.clone(),
            left: support.left.clone(),
            right: support.right.clone(),
            left_vel: None,
            right_vel: None,
            acc: None,
            time_uniform: false,
            note: NOTE_NONE,
        }),
        Interpolation::Cubic => sample_cubic(support, dt_s, false),
        Interpolation::CubicClamped => sample_cubic(support, dt_s, true),
        Interpolation::BSpline => sample_bspline(support, dt_s),
    }
}

/// Checks lengths, times and finiteness of hand-built support points.
fn check_support(support: &SupportPoints) -> Result<(), GaitError> {
    let n = support.t_s.len();
    for (name, len) in [("left", support.left.len()), ("right", support.right.len())] {
        if len != n {
            return Err(GaitError::LengthMismatch {
                what: "support points",
                left_name: "t_s",
                left_len: n,
                right_name: name,
                right_len: len,
            });
        }
    }
    if n < 2 {
        return Err(GaitError::TooFewPoints { what: "support points", got: n, min: 2 });
    }
    check_times("support times", &support.t_s)?;
    for (what, points) in [("left support points", &support.left), ("right support points", &support.right)] {
        for (index, p) in points.iter().enumerate() {
            if let Some(&value) = p.coords.iter().find(|v| !v.is_finite()) {
                return Err(GaitError::NonFinite { what, index, value });
            }
        }
    }
    Ok(())
}

/// t_0, t_0 + dt, ..., then exactly t_end = the last knot. Grid times
/// within `GRID_SNAP * dt` of a knot are set to the knot; those within it
/// of t_end are dropped.
fn uniform_grid(knots: &[f64], dt: f64) -> Result<Vec<f64>, GaitError> {
    let (t0, t_end) = (knots[0], knots[knots.len() - 1]);
    let duration = t_end - t0;
    let ratio = duration / dt;
    // +1 for the end sample.
    if !(ratio.is_finite() && ratio + 1.0 <= MAX_SAMPLES as f64) {
        return Err(GaitError::TooManySamples { duration_s: duration, dt_s: dt, count: ratio + 1.0, max: MAX_SAMPLES });
    }
    let inner = ((ratio - GRID_SNAP).ceil() as usize).max(1);
    let snap = GRID_SNAP * dt;
    let mut grid = Vec::with_capacity(inner + 1);
    let mut next_knot = 0;
    for k in 0..inner {
        let mut t = t0 + k as f64 * dt;
        while next_knot < knots.len() && knots[next_knot] < t - snap {
            next_knot += 1;
        }
        if next_knot < knots.len() && (knots[next_knot] - t).abs() <= snap {
            t = knots[next_knot];
        }
        grid.push(t);
    }
    grid.push(t_end);
    // Only fails for times so large that t_0 + k dt cannot resolve dt.
    check_times("sample times", &grid)?;
    Ok(grid)
}

/// Positions, velocities and accelerations of one foot.
type FootTrack = (Vec<Point3<f64>>, Vec<Vector3<f64>>, Vec<Vector3<f64>>);

fn sample_cubic(support: &SupportPoints, dt_s: f64, clamped: bool) -> Result<FootSamples, GaitError> {
    let t = &support.t_s;
    let grid = uniform_grid(t, dt_s)?;
    let foot = |points: &[Point3<f64>]| -> Result<FootTrack, GaitError> {
        let mut splines = Vec::with_capacity(3);
        for k in 0..3 {
            let y: Vec<f64> = points.iter().map(|p| p[k]).collect();
            splines.push(if clamped {
                NaturalCubicSpline::clamped(t, &y, 0.0, 0.0)?
            } else {
                NaturalCubicSpline::new(t, &y)?
            });
        }
        let at = |f: fn(&NaturalCubicSpline, f64) -> f64, ti: f64| {
            Vector3::new(f(&splines[0], ti), f(&splines[1], ti), f(&splines[2], ti))
        };
        let pos = grid.iter().map(|&ti| Point3::from(at(NaturalCubicSpline::eval, ti))).collect();
        let vel = grid.iter().map(|&ti| at(NaturalCubicSpline::derivative, ti)).collect();
        let acc = grid.iter().map(|&ti| at(NaturalCubicSpline::second_derivative, ti)).collect();
        Ok((pos, vel, acc))
    };
    let (left, left_vel, left_acc) = foot(&support.left)?;
    let (right, right_vel, right_acc) = foot(&support.right)?;
    Ok(FootSamples {
        t_s: grid,
        left,
        right,
        left_vel: Some(left_vel),
        right_vel: Some(right_vel),
        acc: Some([left_acc, right_acc]),
        time_uniform: true,
        note: if clamped { NOTE_CUBIC_CLAMPED } else { NOTE_CUBIC },
    })
}

/// `[x, y, z, t]` control points of one foot.
pub(super) fn timed_control(t_s: &[f64], points: &[Point3<f64>]) -> Vec<[f64; 4]> {
    t_s.iter().zip(points).map(|(&t, p)| [p.x, p.y, p.z, t]).collect()
}

fn sample_bspline(support: &SupportPoints, dt_s: f64) -> Result<FootSamples, GaitError> {
    let t = &support.t_s;
    let left_curve = BSpline::new(timed_control(t, &support.left))?;
    let right_curve = BSpline::new(timed_control(t, &support.right))?;
    let grid = uniform_grid(t, dt_s)?;

    let n = grid.len();
    let mut left = Vec::with_capacity(n);
    let mut right = Vec::with_capacity(n);
    let mut left_vel = Vec::with_capacity(n);
    let mut right_vel = Vec::with_capacity(n);
    let mut left_acc = Vec::with_capacity(n);
    let mut right_acc = Vec::with_capacity(n);
    for &ti in &grid {
        // Same control times and knots: t(u) is the same for both feet.
        let u = left_curve.param_for_time(ti)?;
        for (curve, pos, vel, acc) in [
            (&left_curve, &mut left, &mut left_vel, &mut left_acc),
            (&right_curve, &mut right, &mut right_vel, &mut right_acc),
        ] {
            let p = curve.eval(u);
            let dp = curve.derivative(u);
            let ddp = curve.second_derivative(u);
            let dt_du = dp[BSpline::TIME];
            let v = Vector3::new(dp[0], dp[1], dp[2]) / dt_du;
            // d/dt (x_u / t_u) = (x_uu - (x_u / t_u) t_uu) / t_u^2.
            let a = (Vector3::new(ddp[0], ddp[1], ddp[2]) - v * ddp[BSpline::TIME]) / (dt_du * dt_du);
            pos.push(Point3::new(p[0], p[1], p[2]));
            vel.push(v);
            acc.push(a);
        }
    }
    Ok(FootSamples {
        t_s: grid,
        left,
        right,
        left_vel: Some(left_vel),
        right_vel: Some(right_vel),
        acc: Some([left_acc, right_acc]),
        time_uniform: true,
        note: NOTE_BSPLINE,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interp::test_util::{Z0, thesis_curves, thesis_support};
    use crate::{GaitParams, support_points};
    use approx::assert_abs_diff_eq;

    /// The contact schedule and the B-spline disagree: at t_5 = 2.5 s, when
    /// the schedule lifts the left foot (step 2), the B-spline has it up by
    /// h N_{6,3}(u_7) = h / 6 already; at t_4 = 2 s it is still down. (The
    /// natural spline interpolates, so the foot is exactly down at t_5.)
    #[test]
    fn bspline_swing_foot_leaves_the_ground_before_the_schedule_says() {
        let sp = thesis_support();
        let b = sample(&sp, Interpolation::BSpline, 0.5).unwrap();
        let c = sample(&sp, Interpolation::Cubic, 0.5).unwrap();
        assert_eq!(b.t_s[5], 2.5);
        assert_abs_diff_eq!(b.left[4].z - Z0, 0.0, epsilon = 1e-15);
        assert_abs_diff_eq!(b.left[5].z - Z0, 0.020 / 6.0, epsilon = 1e-12);
        assert_abs_diff_eq!(c.left[5].z - Z0, 0.0, epsilon = 1e-15);
    }

    #[test]
    fn sample_none_returns_the_support_points() {
        let sp = thesis_support();
        let s = sample(&sp, Interpolation::None, 0.02).unwrap();
        assert_eq!(s.t_s, sp.t_s);
        assert_eq!(s.left, sp.left);
        assert_eq!(s.right, sp.right);
        assert!(s.left_vel.is_none() && s.right_vel.is_none());
        assert!(!s.time_uniform);
        assert_eq!(s.note, NOTE_NONE);
    }

    #[test]
    fn sample_cubic_on_the_thesis_grid() {
        let sp = thesis_support();
        let s = sample(&sp, Interpolation::Cubic, 0.020).unwrap();
        assert_eq!(s.len(), 401);
        assert!(s.time_uniform);
        assert_eq!(s.note, NOTE_CUBIC);
        for (k, &t) in s.t_s.iter().enumerate() {
            assert_abs_diff_eq!(t, k as f64 * 0.020, epsilon = 1e-12);
        }
        assert_eq!(s.t_s[400], 8.0);
        // Every 25th sample is a support point (phases of 0.5 s).
        for i in 0..sp.len() {
            let k = 25 * i;
            assert!((s.left[k] - sp.left[i]).norm() < 1e-12, "left point {i}");
            assert!((s.right[k] - sp.right[i]).norm() < 1e-12, "right point {i}");
        }
        assert_eq!(s.left[400], sp.left[16]);
        // Velocities are the splines' derivatives.
        let (lv, rv) = (s.left_vel.unwrap(), s.right_vel.unwrap());
        let y_left: Vec<f64> = sp.left.iter().map(|p| p.y).collect();
        let z_right: Vec<f64> = sp.right.iter().map(|p| p.z).collect();
        let sy = NaturalCubicSpline::new(&sp.t_s, &y_left).unwrap();
        let sz = NaturalCubicSpline::new(&sp.t_s, &z_right).unwrap();
        for (k, &t) in s.t_s.iter().enumerate() {
            assert_eq!(lv[k].y, sy.derivative(t), "left vy at sample {k}");
            assert_eq!(rv[k].z, sz.derivative(t), "right vz at sample {k}");
        }
    }

    /// Characterisation of the thesis method, not a wish: the natural spline
    /// through the flat-flat-lift-flat-flat z values rings, so a landed foot
    /// dips below its ground height (3.3 mm for the thesis set, after the
    /// last landing) and the foot does not start at rest.
    #[test]
    fn natural_spline_dips_below_ground_height_and_starts_moving() {
        let sp = thesis_support();
        let s = sample(&sp, Interpolation::Cubic, 0.001).unwrap();
        let min_dip = s.left.iter().chain(&s.right).map(|p| p.z - Z0).fold(f64::INFINITY, f64::min);
        assert!(min_dip < -0.003 && min_dip > -0.004, "deepest dip {min_dip} m");
        let v0 = s.left_vel.as_ref().unwrap()[0];
        assert!(v0.norm() > 0.1, "left foot starts at {v0:?} m/s");
        let stance = stance_heave(&sp, &s);
        assert!(stance > 0.0001 && stance < 0.0003, "stance foot moves {stance} m vertically");
    }

    /// Largest |z - z0| of the stance foot during single support.
    fn stance_heave(sp: &SupportPoints, s: &FootSamples) -> f64 {
        let mut heave = 0.0_f64;
        for (k, &t) in s.t_s.iter().enumerate() {
            let z = match sp.support_at(t) {
                crate::Support::Left => s.left[k].z,
                crate::Support::Right => s.right[k].z,
                crate::Support::Both => continue,
            };
            heave = heave.max((z - Z0).abs());
        }
        heave
    }

    /// Characterisation of the B-spline: no dip, no stance heave, but the
    /// swing foot is off the ground while the schedule says double support.
    #[test]
    fn bspline_feet_never_dip_but_lift_during_double_support() {
        let sp = thesis_support();
        let s = sample(&sp, Interpolation::BSpline, 0.001).unwrap();
        assert!(s.left.iter().chain(&s.right).all(|p| p.z - Z0 >= -1e-15));
        assert!(stance_heave(&sp, &s) < 1e-15);
        let mut lifted_in_double_support = 0.0_f64;
        for (k, &t) in s.t_s.iter().enumerate() {
            if sp.support_at(t) == crate::Support::Both {
                lifted_in_double_support = lifted_in_double_support.max(s.left[k].z - Z0).max(s.right[k].z - Z0);
            }
        }
        assert!(
            lifted_in_double_support > 0.0035 && lifted_in_double_support < 0.004,
            "swing foot up {lifted_in_double_support} m in double support"
        );
    }

    #[test]
    fn sample_bspline_on_a_uniform_time_grid() {
        let (sp, l, _) = thesis_curves();
        let s = sample(&sp, Interpolation::BSpline, 0.020).unwrap();
        assert_eq!(s.len(), 401);
        assert!(s.time_uniform);
        assert_eq!(s.note, NOTE_BSPLINE);
        assert!(s.note.contains("beyond the thesis"));
        assert_eq!(s.t_s[400], 8.0);
        assert_eq!(s.left[0], sp.left[0]);
        assert_eq!(s.right[400], sp.right[16]);
        // Each sample's B-spline time equals its grid time.
        for (k, &t) in s.t_s.iter().enumerate() {
            let u = l.param_for_time(t).unwrap();
            assert_abs_diff_eq!(l.eval(u)[BSpline::TIME], t, epsilon = 1e-12);
            let q = l.eval(u);
            assert!((s.left[k] - Point3::new(q[0], q[1], q[2])).norm() < 1e-15, "sample {k}");
        }
        // The foot never goes below the ground and peaks at 2h/3 (at 3 s).
        let peak = s.left.iter().map(|p| p.z - Z0).fold(f64::NEG_INFINITY, f64::max);
        assert_abs_diff_eq!(peak, 0.020 * 2.0 / 3.0, epsilon = 1e-12);
        assert!(s.left.iter().chain(&s.right).all(|p| p.z - Z0 >= -1e-15));
    }

    #[test]
    fn bspline_accelerations_follow_the_chain_rule() {
        // Expectation: the analytic d^2x/dt^2 equals a central difference of
        // the chain-rule velocity along the uniform time grid's own curve.
        let (sp, l, r) = thesis_curves();
        let s = sample(&sp, Interpolation::BSpline, 0.020).unwrap();
        let [la, ra] = s.acc.clone().unwrap();
        let vel_at = |curve: &BSpline<4>, t: f64| {
            let u = curve.param_for_time(t).unwrap();
            let d = curve.derivative(u);
            Vector3::new(d[0], d[1], d[2]) / d[BSpline::TIME]
        };
        let step = 1e-5;
        for k in 1..400 {
            let t = s.t_s[k];
            for (curve, a) in [(&l, la[k]), (&r, ra[k])] {
                let fd = (vel_at(curve, t + step) - vel_at(curve, t - step)) / (2.0 * step);
                // At the knots x''' jumps, so the central difference is only
                // first order there: error ~ step * |jump| / 4 = O(1e-6).
                assert!((fd - a).norm() < 1e-5, "t = {t}: {a:?} vs {fd:?}");
            }
        }
    }

    #[test]
    fn clamped_sampling_starts_the_feet_at_rest() {
        // The natural spline starts the left foot at 0.13 m/s sideways (crate
        // docs); the clamped one must start and end every foot at rest.
        let sp = thesis_support();
        let s = sample(&sp, Interpolation::CubicClamped, 0.020).unwrap();
        assert_eq!(s.note, NOTE_CUBIC_CLAMPED);
        let (lv, rv) = (s.left_vel.unwrap(), s.right_vel.unwrap());
        let n = lv.len() - 1;
        for v in [lv[0], lv[n], rv[0], rv[n]] {
            assert!(v.norm() < 1e-12, "end velocity {v:?}");
        }
        let natural = sample(&sp, Interpolation::Cubic, 0.020).unwrap();
        assert!(natural.left_vel.unwrap()[0].norm() > 0.1);
    }

    /// Chain rule: at the ends dx/dt = (P_1 - P_0) / (t_1 - t_0), by hand
    /// (0, -50 mm / 0.5 s, 0) for both feet at the start and the end; inside
    /// against central differences of the re-sampled curve in time (step
    /// 1e-5 s, tolerance 1e-8 m/s).
    #[test]
    fn bspline_velocities_follow_the_chain_rule() {
        let (sp, l, r) = thesis_curves();
        let s = sample(&sp, Interpolation::BSpline, 0.020).unwrap();
        let (lv, rv) = (s.left_vel.unwrap(), s.right_vel.unwrap());
        for v in [lv[0], lv[400], rv[0], rv[400]] {
            assert!((v - Vector3::new(0.0, -0.1, 0.0)).norm() < 1e-12, "end velocity {v:?}");
        }
        let at = |curve: &BSpline<4>, t: f64| {
            let q = curve.eval(curve.param_for_time(t).unwrap());
            Vector3::new(q[0], q[1], q[2])
        };
        let step = 1e-5;
        for k in 1..400 {
            let t = s.t_s[k];
            for (curve, v) in [(&l, lv[k]), (&r, rv[k])] {
                let fd = (at(curve, t + step) - at(curve, t - step)) / (2.0 * step);
                assert!((fd - v).norm() < 1e-8, "t = {t}: {v:?} vs {fd:?}");
            }
        }
    }

    #[test]
    fn grid_ends_exactly_at_the_last_support_time() {
        let sp = thesis_support();
        // 8 / 0.3 = 26.67: 0, 0.3, ..., 7.8, then 8.0.
        let s = sample(&sp, Interpolation::Cubic, 0.3).unwrap();
        assert_eq!(s.len(), 28);
        assert_abs_diff_eq!(s.t_s[26], 7.8, epsilon = 1e-12);
        assert_eq!(s.t_s[27], 8.0);
        // A step longer than the gait: start and end only.
        let s = sample(&sp, Interpolation::BSpline, 100.0).unwrap();
        assert_eq!(s.t_s, vec![0.0, 8.0]);
        // A custom time vector that does not start at 0.
        let p = GaitParams { steps: 1, ..GaitParams::thesis() };
        let sp = support_points(&p, Some(&[1.0, 1.5, 2.0, 2.5, 3.0])).unwrap();
        let s = sample(&sp, Interpolation::Cubic, 0.5).unwrap();
        assert_eq!(s.t_s, vec![1.0, 1.5, 2.0, 2.5, 3.0]);
    }

    /// 3 * 0.1 = 0.30000000000000004 and 7 * 0.1 = 0.7000000000000001: the
    /// grid snaps them to the support times, so the phase boundaries and the
    /// support points are hit exactly.
    #[test]
    fn grid_snaps_to_support_times() {
        let p = GaitParams { steps: 1, ..GaitParams::thesis() };
        let sp = support_points(&p, Some(&[0.0, 0.3, 0.7, 1.1, 1.5])).unwrap();
        let s = sample(&sp, Interpolation::Cubic, 0.1).unwrap();
        assert_eq!(s.len(), 16);
        assert_eq!(s.t_s[3], 0.3);
        assert_eq!(s.t_s[7], 0.7);
        assert_eq!(s.t_s[11], 1.1);
        assert_eq!(s.left[3], sp.left[1]);
        assert_eq!(s.right[7], sp.right[2]);
        assert_eq!(sp.support_at(s.t_s[3]), crate::Support::Both);
        assert_eq!(sp.support_at(s.t_s[4]), crate::Support::Left);
        for w in s.t_s.windows(2) {
            assert!(w[1] > w[0]);
        }
    }

    #[test]
    fn sample_rejects_bad_dt() {
        let sp = thesis_support();
        for dt in [0.0, -0.02, f64::NAN, f64::INFINITY] {
            for m in [Interpolation::None, Interpolation::Cubic, Interpolation::BSpline] {
                assert!(
                    matches!(sample(&sp, m, dt), Err(GaitError::InvalidParameter { name: "dt_s", .. })),
                    "dt = {dt}, {m}"
                );
            }
        }
        assert!(matches!(
            sample(&sp, Interpolation::Cubic, 1e-9),
            Err(GaitError::TooManySamples { max: MAX_SAMPLES, .. })
        ));
    }

    #[test]
    fn sample_rejects_inconsistent_support_points() {
        let mut sp = thesis_support();
        sp.right.pop();
        assert!(matches!(
            sample(&sp, Interpolation::Cubic, 0.02),
            Err(GaitError::LengthMismatch { right_name: "right", right_len: 16, .. })
        ));
        let mut sp = thesis_support();
        sp.left[3].y = f64::NAN;
        assert!(matches!(
            sample(&sp, Interpolation::BSpline, 0.02),
            Err(GaitError::NonFinite { what: "left support points", index: 3, .. })
        ));
        let mut sp = thesis_support();
        sp.t_s[5] = sp.t_s[4];
        assert!(matches!(sample(&sp, Interpolation::None, 0.02), Err(GaitError::TimeVector { index: 5, .. })));
        let three = SupportPoints {
            t_s: vec![0.0, 1.0, 2.0],
            left: vec![Point3::origin(); 3],
            right: vec![Point3::origin(); 3],
        };
        assert!(sample(&three, Interpolation::Cubic, 0.5).is_ok());
        assert!(matches!(
            sample(&three, Interpolation::BSpline, 0.5),
            Err(GaitError::TooFewPoints { got: 3, min: 4, .. })
        ));
        let empty = SupportPoints { t_s: vec![], left: vec![], right: vec![] };
        assert!(matches!(sample(&empty, Interpolation::None, 0.5), Err(GaitError::TooFewPoints { got: 0, .. })));
    }
}
