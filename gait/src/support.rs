//! Support points of the gait (spec section 6, eqs. 5.3-5.25).
//!
//! A step has four phases; after each phase both feet have a new support
//! point, so a gait of `steps` steps has 4 * steps + 1 support points per
//! foot, the first being the lowered zero pose. Each foot's points are in its
//! own leg's BBKS (origin at the hip, x forward, z up), in metres.

use nalgebra::Point3;

use crate::error::GaitError;
use crate::params::{GaitParams, Support};

/// Zero-pose foot point of the left leg in the left BBKS, metres:
/// (-7.7, -9.5, -266.5) mm (eqs. 5.3-5.5 before lowering).
///
/// The model crate computes the same point by forward kinematics from the
/// URDF; an integration test cross-checks the two.
pub const ZERO_POSE_FOOT_LEFT: Point3<f64> = Point3::new(-0.0077, -0.0095, -0.2665);

/// Zero-pose foot point of the right leg in the right BBKS, metres:
/// (-7.7, +9.5, -266.5) mm (eqs. 5.3-5.5 before lowering).
pub const ZERO_POSE_FOOT_RIGHT: Point3<f64> = Point3::new(-0.0077, 0.0095, -0.2665);

/// Leg length, metres: the hip-to-foot-point height at the zero pose, 266.5 mm
/// (minus the z of eq. 5.5). The lean of the swing foot is
/// s / (`LEG_LENGTH` - d) * h.
pub const LEG_LENGTH: f64 = 0.2665;

/// Where a robot's feet stand before the gait: each foot point in its leg's
/// BBKS at the standing pose (the thesis robot's zero pose, eqs. 5.3-5.5), and
/// the leg length, the hip-to-foot-point height there (the lean factor's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stance {
    /// Left foot point in the left BBKS, m.
    pub left: Point3<f64>,
    /// Right foot point in the right BBKS, m.
    pub right: Point3<f64>,
    /// Leg length, m (> 0).
    pub leg_length_m: f64,
    /// How far the standing feet are from the hips' middle sideways (mean of
    /// the two |y| in UKKS), m: the weight shift's scale. The thesis robot's
    /// 40.5 mm (hips at +-50 mm, foot points 9.5 mm inward, eqs. 5.3-5.5).
    pub lateral_m: f64,
}

impl Stance {
    /// The thesis robot's, from the thesis's figures (eqs. 5.3-5.5).
    pub const THESIS: Stance = Stance {
        left: ZERO_POSE_FOOT_LEFT,
        right: ZERO_POSE_FOOT_RIGHT,
        leg_length_m: LEG_LENGTH,
        // 50 mm hips minus the foot points' 9.5 mm inward (eqs. 5.3-5.5).
        lateral_m: 0.0405,
    };

    /// A robot's, by forward kinematics of its standing pose ([`biped_model::Robot::standing`]):
    /// the leg length is the mean of the two legs' hip-to-foot heights.
    pub fn of(robot: &biped_model::Robot) -> Stance {
        let foot = |side| robot.leg(side).bbks_from_foot(&robot.standing(side)) * Point3::origin();
        let (left, right) = (foot(biped_model::Side::Left), foot(biped_model::Side::Right));
        let y = |side, p: Point3<f64>| (robot.leg(side).ukks_from_bbks * p).y.abs();
        let lateral_m = (y(biped_model::Side::Left, left) + y(biped_model::Side::Right, right)) / 2.0;
        let fk = Stance { left, right, leg_length_m: -(left.z + right.z) / 2.0, lateral_m };
        // The thesis robot (its URDF is generated from the tables; FK agrees with
        // eqs. 5.3-5.5 to 1e-12 m): the thesis's own figures, so that its plans
        // stay bit for bit what they were. MuJoCo's marginal walks are that
        // sensitive: FK's 1e-13 m moved thesis-walk-bspline-stiff's distance
        // there by 1.2 mm (85.5 -> 84.3 mm), rapier's by < 1e-6.
        let t = Stance::THESIS;
        let near = (fk.left - t.left).norm() < 1e-9
            && (fk.right - t.right).norm() < 1e-9
            && (fk.leg_length_m - t.leg_length_m).abs() < 1e-9
            && (fk.lateral_m - t.lateral_m).abs() < 1e-9;
        if near { t } else { fk }
    }
}

impl GaitParams {
    /// The gait scaled from one robot's stance to another's (how the thesis's
    /// millimetres carry over): the step height h, length l and lowering d by
    /// the ratio of leg lengths, the weight shift s by the ratio of the feet's
    /// lateral offsets (so it moves the hips over the stance foot as far as on
    /// the thesis robot); the duration and the number of steps unchanged.
    pub fn scaled(&self, from: &Stance, to: &Stance) -> GaitParams {
        let k = to.leg_length_m / from.leg_length_m;
        GaitParams {
            step_height_m: self.step_height_m * k,
            step_length_m: self.step_length_m * k,
            lateral_shift_m: self.lateral_shift_m * (to.lateral_m / from.lateral_m),
            lowering_m: self.lowering_m * k,
            ..*self
        }
    }
}

/// The support points of both feet with their times.
///
/// Index i = 0 is the lowered zero pose; i = 4j - 3, 4j - 2, 4j - 1, 4j are
/// the ends of phases 1 to 4 of step j (1-based). The three vectors are
/// equally long (4 * steps + 1) when built by [`support_points`].
#[derive(Debug, Clone, PartialEq)]
pub struct SupportPoints {
    /// Time of each support point, seconds, strictly increasing.
    pub t_s: Vec<f64>,
    /// Left foot point in the left leg's BBKS, metres.
    pub left: Vec<Point3<f64>>,
    /// Right foot point in the right leg's BBKS, metres.
    pub right: Vec<Point3<f64>>,
}

/// Computes the support points of eqs. 5.3-5.25 (spec section 6).
///
/// The parameters are validated first ([`GaitParams::validate`]).
/// `phase_times_s` is the time of each support point; `None` gives the
/// default t_i = i * t / 4 (the four phases share a step equally). A custom
/// vector must have 4 * steps + 1 finite, strictly increasing entries; the
/// error names the first offending index. The generated default vector is
/// checked the same way (it fails only if t is so small or so large that
/// i * t / 4 underflows or overflows).
///
/// For every step j (1-based), B1 is the stance leg and B2 the swing leg:
/// left and right for odd j, right and left for even j. With
/// lean = s / (266.5 mm - d) * h and dl = l / 2 (l / 4 in the first and the
/// last step):
///
/// | phase | index | change |
/// |---|---|---|
/// | 1 | 4j - 3 | y_B1 += (-1)^j s, y_B2 += (-1)^j s |
/// | 2 | 4j - 2 | x_B1 -= dl, x_B2 += dl, y_B2 += (-1)^j lean, z_B2 += h |
/// | 3 | 4j - 1 | x_B1 -= dl, x_B2 += dl, y_B2 += (-1)^(j+1) lean, z_B2 -= h |
/// | 4 | 4j | y_B1 += (-1)^(j+1) s, y_B2 += (-1)^(j+1) s |
///
/// For two or more steps the feet end side by side at their lowered zero
/// pose. With a single step (first and last at once, dl = l / 4) they end l
/// apart, the right foot ahead: the spec's formula, kept as written.
///
/// ```
/// use biped_gait::{GaitParams, support_points};
/// let sp = support_points(&GaitParams::thesis(), None)?;
/// assert_eq!(sp.len(), 17);
/// // After phase 1 of step 1 the weight is on the left leg: both feet moved
/// // 50 mm to the right (-y) relative to the hips.
/// assert!((sp.left[1].y - (-0.0095 - 0.050)).abs() < 1e-12);
/// # Ok::<(), biped_gait::GaitError>(())
/// ```
pub fn support_points(params: &GaitParams, phase_times_s: Option<&[f64]>) -> Result<SupportPoints, GaitError> {
    support_points_from(params, phase_times_s, &Stance::THESIS)
}

/// [`support_points`] for any robot: from its [`Stance`] (its standing foot
/// points, lowered by d, and its leg length in the lean factor
/// s / (leg length - d) * h) instead of the thesis robot's.
pub fn support_points_from(
    params: &GaitParams,
    phase_times_s: Option<&[f64]>,
    stance: &Stance,
) -> Result<SupportPoints, GaitError> {
    params.validate()?;
    if params.lowering_m >= stance.leg_length_m || stance.leg_length_m.is_nan() {
        return Err(GaitError::InvalidParameter {
            name: "lowering_m",
            value: params.lowering_m,
            expected: "below the robot's leg length (its hip-to-foot height standing)",
        });
    }
    let steps = params.steps as usize;
    let count = params.support_point_count();

    let t_s: Vec<f64> = match phase_times_s {
        Some(times) => {
            if times.len() != count {
                return Err(GaitError::TimeVectorLength { len: times.len(), expected: count });
            }
            times.to_vec()
        }
        None => {
            let phase_s = params.step_duration_s / 4.0;
            (0..count).map(|i| i as f64 * phase_s).collect()
        }
    };
    check_times("time vector", &t_s)?;

    let h = params.step_height_m;
    let l = params.step_length_m;
    let s = params.lateral_shift_m;
    let d = params.lowering_m;
    let lean = s / (stance.leg_length_m - d) * h;

    // Eqs. 5.3-5.5: the zero pose, lowered by d.
    let mut left = stance.left;
    let mut right = stance.right;
    left.z += d;
    right.z += d;

    let mut left_points = Vec::with_capacity(count);
    let mut right_points = Vec::with_capacity(count);
    left_points.push(left);
    right_points.push(right);

    for j in 1..=steps {
        let dl = if j == 1 || j == steps { l / 4.0 } else { l / 2.0 };
        // (-1)^j
        let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
        // B1 = stance, B2 = swing.
        let (stance, swing) = if j % 2 == 1 { (&mut left, &mut right) } else { (&mut right, &mut left) };

        // Phase 1 (i = 4j - 3): shift the weight onto the stance leg.
        stance.y += sign * s;
        swing.y += sign * s;
        push(&mut left_points, &mut right_points, stance, swing, j);

        // Phase 2 (i = 4j - 2): lift the swing leg, body forward.
        stance.x -= dl;
        swing.x += dl;
        swing.y += sign * lean;
        swing.z += h;
        push(&mut left_points, &mut right_points, stance, swing, j);

        // Phase 3 (i = 4j - 1): body further forward, swing leg down.
        stance.x -= dl;
        swing.x += dl;
        swing.y -= sign * lean;
        swing.z -= h;
        push(&mut left_points, &mut right_points, stance, swing, j);

        // Phase 4 (i = 4j): weight back to the middle.
        stance.y -= sign * s;
        swing.y -= sign * s;
        push(&mut left_points, &mut right_points, stance, swing, j);
    }

    Ok(SupportPoints { t_s, left: left_points, right: right_points })
}

/// Appends the current stance/swing points to the left/right vectors.
fn push(
    left_points: &mut Vec<Point3<f64>>,
    right_points: &mut Vec<Point3<f64>>,
    stance: &Point3<f64>,
    swing: &Point3<f64>,
    step: usize,
) {
    if step % 2 == 1 {
        left_points.push(*stance);
        right_points.push(*swing);
    } else {
        left_points.push(*swing);
        right_points.push(*stance);
    }
}

/// Checks that `t` is finite and strictly increasing; errors name the index.
pub(crate) fn check_times(what: &'static str, t: &[f64]) -> Result<(), GaitError> {
    for (index, &value) in t.iter().enumerate() {
        if !value.is_finite() {
            return Err(GaitError::NonFinite { what, index, value });
        }
        if index > 0 && value <= t[index - 1] {
            return Err(GaitError::TimeVector { index, value_s: value, previous_s: t[index - 1] });
        }
    }
    Ok(())
}

impl SupportPoints {
    /// Number of support points per foot (4 * steps + 1).
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Whether there are no support points (never for [`support_points`]'s output).
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// Number of complete steps, (len - 1) / 4.
    pub fn steps(&self) -> usize {
        self.len().saturating_sub(1) / 4
    }

    /// Time of the last support point, seconds (`None` if there are none).
    pub fn end_time_s(&self) -> Option<f64> {
        self.t_s.last().copied()
    }

    /// Which feet are on the ground at time `t_s`, by the phase schedule.
    ///
    /// Step j (1-based) is in single support from t_{4j-3} to t_{4j-1}
    /// (phases 2 and 3), on the left leg for odd j (the right foot swings)
    /// and on the right leg for even j; all other times are double support.
    ///
    /// **Boundaries:** the single-support interval is open,
    /// (t_{4j-3}, t_{4j-1}). Exactly at t_{4j-3} and t_{4j-1} both feet are
    /// down, because the support points there put the swing foot at ground
    /// height (its z equals the stance foot's). The mid-swing instant
    /// t_{4j-2} is single support. Comparisons are exact; [`crate::sample`]
    /// snaps its grid times to the support times, so its samples hit the
    /// boundaries exactly rather than one ulp to either side.
    ///
    /// This is the schedule of the support points. Interpolated feet follow
    /// it only approximately (see "Properties of the interpolations" in the
    /// crate docs): the B-spline lifts the swing foot before t_{4j-3}.
    ///
    /// Before the first and after the last support point, and for a NaN
    /// time, the result is [`Support::Both`] (standing).
    ///
    /// ```
    /// use biped_gait::{GaitParams, Support, support_points};
    /// let sp = support_points(&GaitParams::thesis(), None)?; // phases of 0.5 s
    /// assert_eq!(sp.support_at(0.5), Support::Both); // t_1: swing foot still down
    /// assert_eq!(sp.support_at(0.75), Support::Left); // step 1, phase 2
    /// assert_eq!(sp.support_at(1.0), Support::Left); // t_2: mid-swing
    /// assert_eq!(sp.support_at(1.5), Support::Both); // t_3: swing foot down again
    /// assert_eq!(sp.support_at(2.75), Support::Right); // step 2
    /// # Ok::<(), biped_gait::GaitError>(())
    /// ```
    pub fn support_at(&self, t_s: f64) -> Support {
        support_at(&self.t_s, t_s)
    }
}

/// [`SupportPoints::support_at`] on a bare phase-time vector
/// (4 * steps + 1 entries, strictly increasing).
///
/// Entries beyond the last complete step (if the length is not 4k + 1) are
/// treated as double support.
pub fn support_at(phase_times_s: &[f64], t_s: f64) -> Support {
    if t_s.is_nan() {
        return Support::Both;
    }
    let n = phase_times_s.len();
    let steps = n.saturating_sub(1) / 4;
    // First index with t_idx >= t_s.
    let idx = phase_times_s.partition_point(|&ti| ti < t_s);
    // `phase` is the index of the support point at or before t_s whose
    // following interval contains t_s, and `on_point` says whether t_s is
    // exactly that support point's time.
    let (phase, on_point) = if idx < n && phase_times_s[idx] == t_s {
        (idx, true)
    } else if idx == 0 || idx >= n {
        return Support::Both;
    } else {
        (idx - 1, false)
    };
    let step = phase / 4 + 1; // 1-based step whose phase this is
    if step > steps {
        return Support::Both;
    }
    let single = match phase % 4 {
        // Strictly inside phase 2 (t_{4j-3}, t_{4j-2}).
        1 => !on_point,
        // At t_{4j-2} (mid-swing) or inside phase 3 (t_{4j-2}, t_{4j-1}).
        2 => true,
        _ => false,
    };
    if !single {
        Support::Both
    } else if step % 2 == 1 {
        Support::Left
    } else {
        Support::Right
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// Tolerance on support points, metres (repeated additions of mm values).
    const TOL_M: f64 = 1e-12;

    /// lean = s / (266.5 - d) * h = 50 / 226.5 * 20 mm, worked out by hand.
    const LEAN_MM: f64 = 4.415_011_037_527_594;

    fn assert_point_mm(p: &Point3<f64>, mm: [f64; 3], what: &str) {
        let got_mm = p.coords * 1000.0;
        assert!(
            (got_mm - nalgebra::Vector3::from(mm)).abs().max() < TOL_M * 1000.0,
            "{what}: got {got_mm:?} mm, expected {mm:?} mm"
        );
    }

    #[test]
    fn lean_constant_worked_by_hand() {
        assert_abs_diff_eq!(50.0 / 226.5 * 20.0, LEAN_MM, epsilon = 1e-12);
    }

    /// The thesis set (h 20, l 30, s 50, d 40 mm) against a table worked out
    /// by hand from eqs. 5.3-5.25, in mm. z0 = -266.5 + 40 = -226.5.
    #[test]
    fn thesis_set_matches_hand_table() {
        let sp = support_points(&GaitParams::thesis(), None).unwrap();
        let lean = LEAN_MM;
        // (index, left [x, y, z], right [x, y, z]) in mm.
        let table: [(usize, [f64; 3], [f64; 3]); 17] = [
            // Eqs. 5.3-5.5: zero pose lowered by d = 40.
            (0, [-7.7, -9.5, -226.5], [-7.7, 9.5, -226.5]),
            // Step 1 (j = 1, odd: stance left, swing right, dl = l/4 = 7.5,
            // (-1)^1 = -1). Phase 1: y_L = -9.5 - 50, y_R = 9.5 - 50.
            (1, [-7.7, -59.5, -226.5], [-7.7, -40.5, -226.5]),
            // Phase 2: x_L = -7.7 - 7.5, x_R = -7.7 + 7.5, y_R = -40.5 - lean, z_R = -226.5 + 20.
            (2, [-15.2, -59.5, -226.5], [-0.2, -40.5 - lean, -206.5]),
            // Phase 3: x_L = -15.2 - 7.5, x_R = -0.2 + 7.5, y_R back, z_R down.
            (3, [-22.7, -59.5, -226.5], [7.3, -40.5, -226.5]),
            // Phase 4: both y += 50.
            (4, [-22.7, -9.5, -226.5], [7.3, 9.5, -226.5]),
            // Step 2 (j = 2, even: stance right, swing left, dl = l/2 = 15,
            // (-1)^2 = +1). Phase 1: both y += 50.
            (5, [-22.7, 40.5, -226.5], [7.3, 59.5, -226.5]),
            // Phase 2: x_R = 7.3 - 15, x_L = -22.7 + 15, y_L += lean, z_L += 20.
            (6, [-7.7, 40.5 + lean, -206.5], [-7.7, 59.5, -226.5]),
            // Phase 3: x_R = -7.7 - 15, x_L = -7.7 + 15.
            (7, [7.3, 40.5, -226.5], [-22.7, 59.5, -226.5]),
            // Phase 4: both y -= 50.
            (8, [7.3, -9.5, -226.5], [-22.7, 9.5, -226.5]),
            // Step 3 (j = 3, odd, middle step: dl = 15).
            (9, [7.3, -59.5, -226.5], [-22.7, -40.5, -226.5]),
            (10, [-7.7, -59.5, -226.5], [-7.7, -40.5 - lean, -206.5]),
            (11, [-22.7, -59.5, -226.5], [7.3, -40.5, -226.5]),
            (12, [-22.7, -9.5, -226.5], [7.3, 9.5, -226.5]),
            // Step 4 (j = 4, even, last step: dl = l/4 = 7.5).
            (13, [-22.7, 40.5, -226.5], [7.3, 59.5, -226.5]),
            (14, [-15.2, 40.5 + lean, -206.5], [-0.2, 59.5, -226.5]),
            (15, [-7.7, 40.5, -226.5], [-7.7, 59.5, -226.5]),
            // Feet side by side at the lowered zero pose.
            (16, [-7.7, -9.5, -226.5], [-7.7, 9.5, -226.5]),
        ];
        assert_eq!(sp.len(), 17);
        for (i, l_mm, r_mm) in table {
            assert_point_mm(&sp.left[i], l_mm, &format!("left point {i}"));
            assert_point_mm(&sp.right[i], r_mm, &format!("right point {i}"));
        }
    }

    #[test]
    fn default_times_share_each_step_equally() {
        let sp = support_points(&GaitParams::thesis(), None).unwrap();
        for (i, &t) in sp.t_s.iter().enumerate() {
            assert_eq!(t, i as f64 * 0.5, "t_{i}");
        }
        assert_eq!(sp.end_time_s(), Some(8.0));
        assert_eq!(sp.steps(), 4);
    }

    #[test]
    fn count_is_four_per_step_plus_one() {
        for steps in 1..=9 {
            let p = GaitParams { steps, ..GaitParams::thesis() };
            let sp = support_points(&p, None).unwrap();
            let n = 4 * steps as usize + 1;
            assert_eq!(sp.len(), n, "steps = {steps}");
            assert_eq!(sp.left.len(), n);
            assert_eq!(sp.right.len(), n);
            assert_eq!(sp.steps(), steps as usize);
        }
    }

    /// Relative x motion of the swing foot: l in the first and last step
    /// (2 phases * 2 feet * l/4), 2 l in the middle steps.
    #[test]
    fn first_and_last_step_use_quarter_length() {
        let p = GaitParams { steps: 5, ..GaitParams::thesis() };
        let l = p.step_length_m;
        let sp = support_points(&p, None).unwrap();
        for j in 1..=5usize {
            let dl = if j == 1 || j == 5 { l / 4.0 } else { l / 2.0 };
            let (a, b) = (4 * j - 3, 4 * j - 1);
            let (stance, swing) = if j % 2 == 1 { (&sp.left, &sp.right) } else { (&sp.right, &sp.left) };
            assert_abs_diff_eq!(stance[b].x - stance[a].x, -2.0 * dl, epsilon = TOL_M);
            assert_abs_diff_eq!(swing[b].x - swing[a].x, 2.0 * dl, epsilon = TOL_M);
        }
    }

    #[test]
    fn feet_end_side_by_side_for_two_or_more_steps() {
        for steps in 2..=7 {
            let p = GaitParams { steps, ..GaitParams::thesis() };
            let sp = support_points(&p, None).unwrap();
            let (l, r) = (sp.left.last().unwrap(), sp.right.last().unwrap());
            assert_abs_diff_eq!(l.x, r.x, epsilon = TOL_M);
            assert_abs_diff_eq!(l.x, -0.0077, epsilon = TOL_M);
            assert_abs_diff_eq!(l.y, -0.0095, epsilon = TOL_M);
            assert_abs_diff_eq!(r.y, 0.0095, epsilon = TOL_M);
            assert_abs_diff_eq!(l.z, -0.2265, epsilon = TOL_M);
            assert_abs_diff_eq!(r.z, -0.2265, epsilon = TOL_M);
        }
    }

    /// With one step the spec's formula leaves the right foot l ahead.
    #[test]
    fn single_step_ends_one_step_length_apart() {
        let p = GaitParams { steps: 1, ..GaitParams::thesis() };
        let sp = support_points(&p, None).unwrap();
        assert_abs_diff_eq!(sp.right[4].x - sp.left[4].x, 0.030, epsilon = TOL_M);
    }

    #[test]
    fn feet_touch_ground_height_except_mid_swing() {
        let sp = support_points(&GaitParams::thesis(), None).unwrap();
        for i in 0..sp.len() {
            let swing_lifted = i % 4 == 2;
            let (l_up, r_up) = (sp.left[i].z + 0.2265, sp.right[i].z + 0.2265);
            if swing_lifted {
                let step = i / 4 + 1;
                let (swing, stance) = if step % 2 == 1 { (r_up, l_up) } else { (l_up, r_up) };
                assert_abs_diff_eq!(swing, 0.020, epsilon = TOL_M);
                assert_abs_diff_eq!(stance, 0.0, epsilon = TOL_M);
            } else {
                assert_abs_diff_eq!(l_up, 0.0, epsilon = TOL_M);
                assert_abs_diff_eq!(r_up, 0.0, epsilon = TOL_M);
            }
        }
    }

    #[test]
    fn custom_time_vector_is_used() {
        let p = GaitParams { steps: 1, ..GaitParams::thesis() };
        let t = [0.0, 0.3, 1.0, 1.7, 2.5];
        let sp = support_points(&p, Some(&t)).unwrap();
        assert_eq!(sp.t_s, t.to_vec());
        // Points do not depend on times.
        let sp0 = support_points(&p, None).unwrap();
        assert_eq!(sp.left, sp0.left);
        assert_eq!(sp.right, sp0.right);
    }

    #[test]
    fn bad_time_vectors_name_the_index() {
        let p = GaitParams { steps: 1, ..GaitParams::thesis() };
        assert_eq!(
            support_points(&p, Some(&[0.0, 1.0, 2.0, 3.0])),
            Err(GaitError::TimeVectorLength { len: 4, expected: 5 })
        );
        assert_eq!(
            support_points(&p, Some(&[0.0, 1.0, 2.0, 2.0, 3.0])),
            Err(GaitError::TimeVector { index: 3, value_s: 2.0, previous_s: 2.0 })
        );
        assert_eq!(
            support_points(&p, Some(&[0.0, 1.0, 0.5, 2.0, 3.0])),
            Err(GaitError::TimeVector { index: 2, value_s: 0.5, previous_s: 1.0 })
        );
        assert!(matches!(
            support_points(&p, Some(&[0.0, 1.0, 2.0, f64::NAN, 3.0])),
            Err(GaitError::NonFinite { index: 3, .. })
        ));
    }

    #[test]
    fn invalid_parameters_are_rejected() {
        let mut p = GaitParams::thesis();
        p.lateral_shift_m = -0.01;
        assert!(matches!(support_points(&p, None), Err(GaitError::InvalidParameter { name: "lateral_shift_m", .. })));
        p = GaitParams::thesis();
        p.steps = 0;
        assert_eq!(support_points(&p, None), Err(GaitError::ZeroSteps));
    }

    /// A duration so small that t/4 underflows gives equal default times.
    #[test]
    fn degenerate_default_times_are_rejected() {
        let p = GaitParams { step_duration_s: f64::MIN_POSITIVE * f64::EPSILON, ..GaitParams::thesis() };
        assert!(matches!(support_points(&p, None), Err(GaitError::TimeVector { index: 1, .. })));
    }

    #[test]
    fn support_schedule_and_boundaries() {
        let sp = support_points(&GaitParams::thesis(), None).unwrap();
        // Phases of 0.5 s; step j single support in (2j - 1.5, 2j - 0.5) s.
        let cases = [
            (-1.0, Support::Both),
            (0.0, Support::Both),
            (0.25, Support::Both), // step 1, phase 1
            (0.5, Support::Both),  // t_1 boundary: swing foot still down
            (0.5000001, Support::Left),
            (1.0, Support::Left), // t_2, mid-swing
            (1.4999999, Support::Left),
            (1.5, Support::Both),  // t_3 boundary: swing foot down
            (1.75, Support::Both), // phase 4
            (2.0, Support::Both),  // t_4
            (2.25, Support::Both),
            (2.75, Support::Right), // step 2
            (4.75, Support::Left),  // step 3
            (6.5, Support::Both),   // step 4, t_13 boundary
            (7.0, Support::Right),  // step 4, t_14 mid-swing
            (7.5, Support::Both),   // t_15
            (8.0, Support::Both),
            (9.0, Support::Both),
            (f64::NAN, Support::Both),
        ];
        for (t, expected) in cases {
            assert_eq!(sp.support_at(t), expected, "t = {t} s");
        }
    }

    #[test]
    fn support_at_tolerates_short_or_empty_vectors() {
        assert_eq!(support_at(&[], 1.0), Support::Both);
        assert_eq!(support_at(&[0.0, 1.0, 2.0], 1.5), Support::Both);
    }
}

#[cfg(test)]
mod stance_tests {
    use super::*;

    #[test]
    fn the_thesis_robots_stance_by_forward_kinematics_is_the_thesis_figures() {
        // Eqs. 5.3-5.5 against FK of the URDF's zero pose (the tables' robot).
        let r = biped_model::Robot::thesis();
        let t = Stance::THESIS;
        let z = biped_model::LegJoints::zeros();
        for (side, want) in [(biped_model::Side::Left, t.left), (biped_model::Side::Right, t.right)] {
            let leg = r.leg(side);
            let p = leg.bbks_from_foot(&z) * Point3::origin();
            assert!((p - want).norm() < 1e-12, "{side}: {p:?}");
            assert!(((leg.ukks_from_bbks * p).y.abs() - t.lateral_m).abs() < 1e-12);
        }
        // ... so the thesis robot plans from the thesis's figures exactly.
        assert_eq!(Stance::of(&r), t);
    }

    #[test]
    fn scaling_keeps_the_thesis_gait_on_its_own_robot_and_scales_lengths_and_the_shift_apart() {
        let g = GaitParams::thesis();
        assert_eq!(g.scaled(&Stance::THESIS, &Stance::THESIS), g);
        let twice = Stance { leg_length_m: 2.0 * LEG_LENGTH, lateral_m: 3.0 * 0.0405, ..Stance::THESIS };
        let s = g.scaled(&Stance::THESIS, &twice);
        assert!((s.step_height_m - 0.040).abs() < 1e-15 && (s.step_length_m - 0.060).abs() < 1e-15);
        assert!((s.lowering_m - 0.080).abs() < 1e-15 && (s.lateral_shift_m - 0.150).abs() < 1e-15);
        assert_eq!((s.step_duration_s, s.steps), (g.step_duration_s, g.steps));
    }
}
