//! The cubic B-spline of the interpolation (spec section 7, eqs.
//! 3.14-3.15): an approximation over the support points as control points,
//! with time as a fourth component; [`BSpline::param_for_time`] inverts the
//! time component (beyond the thesis) so that it can be sampled in time.

use crate::error::GaitError;

/// Degree of [`BSpline`] (cubic, order 4).
pub const BSPLINE_DEGREE: usize = 3;

/// A cubic B-spline (eqs. 3.14-3.15) over control points with `D` components,
/// on the open uniform knot vector of Rogers, *An Introduction to NURBS*.
///
/// With N control points P_0..P_{N-1} the curve is
/// C(u) = sum_i N_{i,3}(u) P_i, u in [0, 1], with knots
/// 0, 0, 0, 0, 1/(N-3), 2/(N-3), ..., (N-4)/(N-3), 1, 1, 1, 1
/// (Rogers's 0..N-3 divided by N-3). The curve starts at P_0 and ends at
/// P_{N-1}, stays in the convex hull of the control points (each piece in
/// the hull of its four), and in general passes through no other control
/// point. Basis functions by the Cox-de Boor recursion (Piegl and Tiller's
/// BasisFuns); the derivative is the degree-2 B-spline over
/// Q_i = 3 (P_{i+1} - P_i) / (u_{i+4} - u_{i+1}).
///
/// **Outside [0, 1]** the curve holds its end point: `eval` clamps u, and
/// `derivative` returns zeros. A NaN parameter gives NaN components.
///
/// For the gait the control points are `[x, y, z, t]` (metres, seconds):
/// see [`BSpline::param_for_time`].
#[derive(Debug, Clone, PartialEq)]
pub struct BSpline<const D: usize> {
    control: Vec<[f64; D]>,
    knots: Vec<f64>,
}

impl<const D: usize> BSpline<D> {
    /// Builds the curve. Needs at least 4 control points (one cubic piece)
    /// with finite components.
    pub fn new(control: Vec<[f64; D]>) -> Result<Self, GaitError> {
        let count = control.len();
        if count <= BSPLINE_DEGREE {
            return Err(GaitError::TooFewPoints { what: "cubic B-spline", got: count, min: BSPLINE_DEGREE + 1 });
        }
        for (index, p) in control.iter().enumerate() {
            if let Some(&value) = p.iter().find(|v| !v.is_finite()) {
                return Err(GaitError::NonFinite { what: "B-spline control points", index, value });
            }
        }
        let segments = count - BSPLINE_DEGREE;
        let mut knots = Vec::with_capacity(count + BSPLINE_DEGREE + 1);
        knots.extend([0.0; BSPLINE_DEGREE]);
        knots.extend((0..=segments).map(|k| k as f64 / segments as f64));
        knots.extend([1.0; BSPLINE_DEGREE]);
        Ok(Self { control, knots })
    }

    /// The control points.
    pub fn control(&self) -> &[[f64; D]] {
        &self.control
    }

    /// The knot vector (N + 4 entries for N control points).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// Index s of the knot span with u_s <= u < u_{s+1}, 3 <= s <= N - 1
    /// (u = 1 belongs to the last span). `u` must be in [0, 1].
    fn span(&self, u: f64) -> usize {
        let last = self.control.len() - 1;
        let s = self.knots.partition_point(|&k| k <= u).saturating_sub(1);
        s.clamp(BSPLINE_DEGREE, last)
    }

    /// Non-zero basis functions N_{span-p+r, p}(u), r = 0..=p (p <= 3), by
    /// the Cox-de Boor recursion (Piegl and Tiller, algorithm A2.2).
    fn basis(&self, span: usize, u: f64, p: usize) -> [f64; BSPLINE_DEGREE + 1] {
        let k = &self.knots;
        let mut n = [0.0; BSPLINE_DEGREE + 1];
        let mut left = [0.0; BSPLINE_DEGREE + 1];
        let mut right = [0.0; BSPLINE_DEGREE + 1];
        n[0] = 1.0;
        for j in 1..=p {
            left[j] = u - k[span + 1 - j];
            right[j] = k[span + j] - u;
            let mut saved = 0.0;
            for r in 0..j {
                let temp = n[r] / (right[r + 1] + left[j - r]);
                n[r] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            n[j] = saved;
        }
        n
    }

    /// C(u) (3.14-3.15); u is clamped to [0, 1]; NaN gives NaN.
    pub fn eval(&self, u: f64) -> [f64; D] {
        if u.is_nan() {
            return [f64::NAN; D];
        }
        let u = u.clamp(0.0, 1.0);
        if u == 1.0 {
            return self.control[self.control.len() - 1];
        }
        let span = self.span(u);
        let n = self.basis(span, u, BSPLINE_DEGREE);
        let mut out = [0.0; D];
        for (r, &w) in n.iter().enumerate() {
            let p = &self.control[span - BSPLINE_DEGREE + r];
            for (o, &pc) in out.iter_mut().zip(p) {
                *o += w * pc;
            }
        }
        out
    }

    /// dC/du, analytic: sum_i N_{i+1,2}(u) Q_i with
    /// Q_i = 3 (P_{i+1} - P_i) / (u_{i+4} - u_{i+1}). Zero outside [0, 1];
    /// NaN gives NaN.
    pub fn derivative(&self, u: f64) -> [f64; D] {
        if u.is_nan() {
            return [f64::NAN; D];
        }
        if !(0.0..=1.0).contains(&u) {
            return [0.0; D];
        }
        let p = BSPLINE_DEGREE;
        let span = self.span(u);
        let n = self.basis(span, u, p - 1);
        let mut out = [0.0; D];
        for r in 0..p {
            let i = span - p + r;
            let scale = p as f64 / (self.knots[i + p + 1] - self.knots[i + 1]);
            let (pi, pn) = (&self.control[i], &self.control[i + 1]);
            for ((o, &a), &b) in out.iter_mut().zip(pi).zip(pn) {
                *o += n[r] * scale * (b - a);
            }
        }
        out
    }

    /// d^2C/du^2, analytic: sum_i N_{i+2,1}(u) R_i with
    /// R_i = 2 (Q_{i+1} - Q_i) / (u_{i+4} - u_{i+2}) and Q_i as in
    /// [`derivative`](Self::derivative) (the derivative of the degree-2
    /// derivative curve; Piegl and Tiller eq. 3.8). Piecewise linear in u and
    /// continuous: the interior knots are simple, so the cubic is C2. Zero
    /// outside [0, 1]; NaN gives NaN.
    pub fn second_derivative(&self, u: f64) -> [f64; D] {
        if u.is_nan() {
            return [f64::NAN; D];
        }
        if !(0.0..=1.0).contains(&u) {
            return [0.0; D];
        }
        let p = BSPLINE_DEGREE;
        let k = &self.knots;
        let span = self.span(u);
        let n = self.basis(span, u, p - 2);
        let q = |i: usize, c: usize| -> f64 {
            p as f64 * (self.control[i + 1][c] - self.control[i][c]) / (k[i + p + 1] - k[i + 1])
        };
        let mut out = [0.0; D];
        for r in 0..p - 1 {
            let i = span - p + r;
            let scale = (p - 1) as f64 / (k[i + p + 1] - k[i + 2]);
            for (c, o) in out.iter_mut().enumerate() {
                *o += n[r] * scale * (q(i + 1, c) - q(i, c));
            }
        }
        out
    }

    /// The parameter u at which component `component` of the curve equals
    /// `value`, for a component whose control values strictly increase (then
    /// the component is strictly increasing in u, its derivative being a
    /// positive combination of the control differences).
    ///
    /// Values at or below the start give u = 0, at or above the end u = 1.
    /// Inside, a safeguarded Newton iteration: Newton steps on
    /// C_k(u) - value, replaced by bisection of the current bracket whenever
    /// a step would leave it; converges to machine precision (|C_k(u) -
    /// value| within a few ulps of the component's range) in a handful of
    /// iterations.
    ///
    /// Errors: `component >= D`, a non-finite `value`, or control values of
    /// that component that do not strictly increase.
    pub fn param_for_value(&self, component: usize, value: f64) -> Result<f64, GaitError> {
        if component >= D {
            return Err(GaitError::InvalidParameter {
                name: "component",
                value: component as f64,
                expected: "a component index below the control point dimension",
            });
        }
        if !value.is_finite() {
            return Err(GaitError::InvalidParameter { name: "value", value, expected: "a finite value" });
        }
        for index in 1..self.control.len() {
            let (prev, cur) = (self.control[index - 1][component], self.control[index][component]);
            if cur <= prev {
                return Err(GaitError::NotMonotone { component, index, value: cur, previous: prev });
            }
        }
        let start = self.control[0][component];
        let end = self.control[self.control.len() - 1][component];
        if value <= start {
            return Ok(0.0);
        }
        if value >= end {
            return Ok(1.0);
        }

        // Stop when the residual is at rounding level, or when the step in u
        // falls below the resolution of u itself.
        let tol = 8.0 * f64::EPSILON * start.abs().max(end.abs()).max(end - start);
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        let mut u = (value - start) / (end - start);
        let mut best = (f64::INFINITY, u);
        for _ in 0..200 {
            let f = self.eval(u)[component] - value;
            if f.abs() < best.0 {
                best = (f.abs(), u);
            }
            if f.abs() <= tol {
                return Ok(u);
            }
            if f < 0.0 {
                lo = u;
            } else {
                hi = u;
            }
            if hi - lo <= 2.0 * f64::EPSILON {
                break;
            }
            let slope = self.derivative(u)[component];
            let newton = u - f / slope;
            let next = if slope > 0.0 && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
            if (next - u).abs() <= 2.0 * f64::EPSILON {
                best = (0.0, next);
                break;
            }
            u = next;
        }
        Ok(best.1)
    }
}

impl BSpline<4> {
    /// Index of the time component in the gait's `[x, y, z, t]` control points.
    pub const TIME: usize = 3;

    /// The parameter u with t(u) = `t_s`, for control points `[x, y, z, t]`
    /// with strictly increasing times; see [`param_for_value`](Self::param_for_value).
    ///
    /// With u, a caller re-samples the curve on a uniform time grid and gets
    /// velocities by the chain rule dx/dt = (dx/du) / (dt/du). This is a
    /// re-sampling beyond the thesis, which sampled u uniformly (giving
    /// non-uniform times and no time derivative).
    ///
    /// ```
    /// use biped_gait::BSpline;
    /// let curve = BSpline::new(vec![
    ///     [0.0, 0.0, 0.0, 0.0],
    ///     [1.0, 0.0, 0.0, 1.0],
    ///     [1.0, 1.0, 0.0, 2.0],
    ///     [0.0, 1.0, 0.0, 3.0],
    ///     [0.0, 2.0, 0.0, 4.0],
    /// ])?;
    /// let u = curve.param_for_time(1.7)?;
    /// assert!((curve.eval(u)[BSpline::TIME] - 1.7).abs() < 1e-12);
    /// # Ok::<(), biped_gait::GaitError>(())
    /// ```
    pub fn param_for_time(&self, t_s: f64) -> Result<f64, GaitError> {
        self.param_for_value(Self::TIME, t_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interp::test_util::{Z0, thesis_curves};
    use crate::polygon::{convex_hull, static_stability};
    use approx::assert_abs_diff_eq;
    use nalgebra::Point2;

    #[test]
    fn knot_vector_is_open_uniform() {
        let (_, curve, _) = thesis_curves();
        let k = curve.knots();
        assert_eq!(k.len(), 17 + 4);
        assert_eq!(&k[..4], &[0.0; 4]);
        assert_eq!(&k[17..], &[1.0; 4]);
        for i in 4..17 {
            assert_abs_diff_eq!(k[i], (i - 3) as f64 / 14.0, epsilon = 1e-15);
        }
    }

    #[test]
    fn bspline_starts_and_ends_at_the_end_control_points() {
        let (_, l, r) = thesis_curves();
        for curve in [&l, &r] {
            let c = curve.control();
            assert_eq!(curve.eval(0.0), c[0]);
            assert_eq!(curve.eval(1.0), c[c.len() - 1]);
            // Clamped outside [0, 1].
            assert_eq!(curve.eval(-0.5), c[0]);
            assert_eq!(curve.eval(1.5), c[c.len() - 1]);
            assert_eq!(curve.derivative(1.5), [0.0; 4]);
            assert!(curve.eval(f64::NAN).iter().all(|v| v.is_nan()));
        }
    }

    /// Four control points: the curve is the cubic Bezier curve, so
    /// C(0.5) = (P0 + 3 P1 + 3 P2 + P3) / 8, C'(0) = 3 (P1 - P0) and
    /// C'(0.5) = 3/4 (P3 + P2 - P1 - P0).
    #[test]
    fn four_control_points_give_the_bezier_curve() {
        let p = [[0.0, 0.0], [1.0, 2.0], [3.0, 2.0], [4.0, 0.0]];
        let curve = BSpline::new(p.to_vec()).unwrap();
        assert_eq!(curve.knots(), &[0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0]);
        let mid = curve.eval(0.5);
        assert_abs_diff_eq!(mid[0], (0.0 + 3.0 + 9.0 + 4.0) / 8.0, epsilon = 1e-15);
        assert_abs_diff_eq!(mid[1], (0.0 + 6.0 + 6.0 + 0.0) / 8.0, epsilon = 1e-15);
        let d0 = curve.derivative(0.0);
        assert_abs_diff_eq!(d0[0], 3.0, epsilon = 1e-15);
        assert_abs_diff_eq!(d0[1], 6.0, epsilon = 1e-15);
        let dm = curve.derivative(0.5);
        assert_abs_diff_eq!(dm[0], 0.75 * (4.0 + 3.0 - 1.0 - 0.0), epsilon = 1e-15);
        assert_abs_diff_eq!(dm[1], 0.0, epsilon = 1e-15);
    }

    /// Convex hull property (3.14-3.15): per component inside the range of all
    /// control points and of the four control points of the current span;
    /// in the (x, y), (x, z), (y, z) planes inside the 2D hull of the
    /// control points.
    #[test]
    fn bspline_stays_in_the_convex_hull_of_its_control_points() {
        let (_, l, r) = thesis_curves();
        for (name, curve) in [("left", &l), ("right", &r)] {
            let c = curve.control();
            let planes = [(0, 1), (0, 2), (1, 2)];
            let hulls: Vec<Vec<Point2<f64>>> = planes
                .iter()
                .map(|&(a, b)| convex_hull(&c.iter().map(|p| Point2::new(p[a], p[b])).collect::<Vec<_>>()))
                .collect();
            for k in 0..=2000 {
                let u = k as f64 / 2000.0;
                let q = curve.eval(u);
                let span = curve.span(u);
                for comp in 0..4 {
                    let all = c.iter().map(|p| p[comp]);
                    let local = c[span - 3..=span].iter().map(|p| p[comp]);
                    for (which, mut values) in
                        [("all", all.collect::<Vec<_>>()), ("span", local.collect())].map(|(w, v)| (w, v.into_iter()))
                    {
                        let (lo, hi) = values
                            .by_ref()
                            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
                        assert!(
                            q[comp] >= lo - 1e-15 && q[comp] <= hi + 1e-15,
                            "{name}: component {comp} at u = {u} leaves the {which} range [{lo}, {hi}]: {}",
                            q[comp]
                        );
                    }
                }
                for ((a, b), hull) in planes.iter().zip(&hulls) {
                    let s = static_stability(hull, Point2::new(q[*a], q[*b]));
                    assert!(s.margin_m >= -1e-12, "{name}: u = {u} outside the hull in plane ({a}, {b}): {s:?}");
                }
            }
        }
    }

    /// An approximation, not an interpolation: at its own time the curve
    /// misses every interior support point where the control polygon bends
    /// (by 6.8 to 10.6 mm for the thesis set). Where a control point is the
    /// midpoint of its neighbours in (x, y, z, t) and the knots are uniform,
    /// (P_{i-1} + 4 P_i + P_{i+1}) / 6 = P_i and the curve does pass through it.
    #[test]
    fn bspline_misses_the_bent_support_points() {
        let (sp, l, r) = thesis_curves();
        let mut missed = 0;
        for (name, curve) in [("left", &l), ("right", &r)] {
            let c = curve.control();
            for i in 1..c.len() - 1 {
                let u = curve.param_for_time(sp.t_s[i]).unwrap();
                let q = curve.eval(u);
                let miss = ((q[0] - c[i][0]).powi(2) + (q[1] - c[i][1]).powi(2) + (q[2] - c[i][2]).powi(2)).sqrt();
                let is_midpoint = (0..4).all(|k| (c[i - 1][k] + c[i + 1][k] - 2.0 * c[i][k]).abs() < 1e-12);
                let uniform = (3..=13).contains(&i);
                if !is_midpoint {
                    assert!(miss > 0.005, "{name}: support point {i} is only {miss} m from the curve");
                    missed += 1;
                } else if uniform {
                    assert!(miss < 1e-12, "{name}: midpoint {i} missed by {miss} m");
                }
            }
        }
        assert_eq!(missed, 2 * 10, "bent interior support points (10 per foot)");
    }

    /// The swing foot's apex in a middle step: only control point 6 of the
    /// left foot's z is off the ground (by h), and N_{6,3} is the uniform
    /// cubic B-spline on [3/14, 7/14] with its maximum 2/3 at 5/14. So the
    /// B-spline lifts the foot by 2h/3 = 13.33 mm, not h, at t = t_6 = 3 s.
    #[test]
    fn bspline_swing_apex_is_two_thirds_of_the_step_height() {
        let (_, l, _) = thesis_curves();
        let u = 5.0 / 14.0;
        let q = l.eval(u);
        assert_abs_diff_eq!(q[2] - Z0, 2.0 / 3.0 * 0.020, epsilon = 1e-15);
        assert_abs_diff_eq!(l.derivative(u)[2], 0.0, epsilon = 1e-14);
        // t(5/14) = (2.5 + 4 * 3 + 3.5) / 6 = 3 s.
        assert_abs_diff_eq!(q[BSpline::TIME], 3.0, epsilon = 1e-14);
    }

    /// Central differences with a step of 1e-6 in u; truncation and rounding
    /// stay below 1e-8, the tolerance is 1e-7 (units of the component per u).
    #[test]
    fn bspline_derivative_matches_central_differences() {
        let (_, l, r) = thesis_curves();
        let step = 1e-6;
        for curve in [&l, &r] {
            for k in 1..1000 {
                let u = k as f64 / 1000.0 + 3.7e-5;
                let (a, b, d) = (curve.eval(u - step), curve.eval(u + step), curve.derivative(u));
                for comp in 0..4 {
                    let fd = (b[comp] - a[comp]) / (2.0 * step);
                    assert!((d[comp] - fd).abs() < 1e-7, "component {comp} at u = {u}: {} vs {fd}", d[comp]);
                }
            }
        }
    }

    #[test]
    fn param_for_time_inverts_the_time_component() {
        let (_, l, _) = thesis_curves();
        for k in 0..=1000 {
            let u = k as f64 / 1000.0;
            let t = l.eval(u)[BSpline::TIME];
            let back = l.param_for_time(t).unwrap();
            assert!((back - u).abs() < 1e-12, "u = {u}: t = {t}, inverted to {back}");
        }
        assert_eq!(l.param_for_time(-1.0), Ok(0.0));
        assert_eq!(l.param_for_time(8.0), Ok(1.0));
        assert_eq!(l.param_for_time(100.0), Ok(1.0));
        assert!(matches!(l.param_for_time(f64::NAN), Err(GaitError::InvalidParameter { name: "value", .. })));
        assert!(matches!(l.param_for_value(4, 1.0), Err(GaitError::InvalidParameter { name: "component", .. })));
        // x of the left foot does not increase.
        assert!(matches!(l.param_for_value(0, -0.01), Err(GaitError::NotMonotone { component: 0, .. })));
    }

    #[test]
    fn bspline_rejects_bad_input() {
        assert!(matches!(BSpline::new(vec![[0.0; 4]; 3]), Err(GaitError::TooFewPoints { got: 3, min: 4, .. })));
        assert!(matches!(
            BSpline::new(vec![[0.0, 1.0], [1.0, 2.0], [2.0, f64::NAN], [3.0, 1.0]]),
            Err(GaitError::NonFinite { index: 2, .. })
        ));
    }

    /// The second derivative in the curve parameter against central
    /// differences of the first (step 1e-6, relative tolerance 1e-5).
    #[test]
    fn bspline_second_derivative_matches_central_differences() {
        let (_, l, r) = thesis_curves();
        let step = 1e-6;
        for curve in [&l, &r] {
            for k in 1..1000 {
                let u = k as f64 / 1000.0 + 3.7e-5;
                let (a, b, d2) = (curve.derivative(u - step), curve.derivative(u + step), curve.second_derivative(u));
                for comp in 0..4 {
                    let fd = (b[comp] - a[comp]) / (2.0 * step);
                    // C'' is O(1e2) here; the difference's rounding is ~1e-16 * 1e2 / 1e-6.
                    assert!(
                        (d2[comp] - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                        "component {comp} at u = {u}: {} vs {fd}",
                        d2[comp]
                    );
                }
            }
        }
    }
}
