//! The natural cubic spline of the interpolation (spec section 7, eqs.
//! 3.6-3.13): one spline per Cartesian component with time as the parameter,
//! through every support point, with analytic first and second derivatives
//! (3.13); also with clamped end slopes (beyond the thesis).

use crate::error::GaitError;
use crate::support::check_times;

/// A natural cubic spline through (t_i, y_i), i = 0..n (eqs. 3.6-3.13), or
/// with [`clamped`](Self::clamped) end conditions (the end slopes given).
///
/// On [t_i, t_{i+1}], with u = t - t_i,
/// S_i(t) = a_i + b_i u + c_i u^2 + d_i u^3, and
///
/// * h_i = t_{i+1} - t_i,
/// * h_{i-1} c_{i-1} + 2 (h_{i-1} + h_i) c_i + h_i c_{i+1}
///   = 3/h_i (a_{i+1} - a_i) - 3/h_{i-1} (a_i - a_{i-1}) for i = 1..n-1,
///   c_0 = c_n = 0 (natural end conditions), solved by the Thomas algorithm
///   (the system is strictly diagonally dominant, so no pivoting is needed),
/// * b_i = (a_{i+1} - a_i)/h_i - h_i (c_{i+1} + 2 c_i)/3,
/// * d_i = (c_{i+1} - c_i)/(3 h_i).
///
/// Evaluation finds the piece by binary search (O(log n)).
///
/// **Outside [t_0, t_n]** the spline holds its end value: [`eval`](Self::eval)
/// returns y_0 before t_0 and y_n after t_n, and both derivatives are 0
/// there (a gait that has ended stands still). It does not extrapolate.
/// A NaN time gives NaN.
///
/// ```
/// use biped_gait::NaturalCubicSpline;
/// let s = NaturalCubicSpline::new(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0])?;
/// assert!((s.eval(0.5) - 0.6875).abs() < 1e-15);
/// assert!((s.derivative(1.0)).abs() < 1e-15);
/// # Ok::<(), biped_gait::GaitError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct NaturalCubicSpline {
    /// Knots t_0..t_n.
    t: Vec<f64>,
    /// a_0..a_n (the values; a_n is the end value).
    a: Vec<f64>,
    /// b_0..b_{n-1}.
    b: Vec<f64>,
    /// c_0..c_n (c_0 = c_n = 0).
    c: Vec<f64>,
    /// d_0..d_{n-1}.
    d: Vec<f64>,
}

impl NaturalCubicSpline {
    /// Builds the spline through (t\[i\], y\[i\]).
    ///
    /// Needs at least 2 points (two give the straight line), equally many
    /// times and values, finite values and strictly increasing finite times.
    pub fn new(t: &[f64], y: &[f64]) -> Result<Self, GaitError> {
        check_points("natural cubic spline", t, y)?;
        let n = t.len() - 1;
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        // Natural end conditions c_0 = c_n = 0 as the end rows of the system
        // (3.6-3.13), the rows between them the spline's continuity.
        Self::from_rows(t, y, &h, |i| if i == 0 || i == n { (0.0, 1.0, 0.0, 0.0) } else { interior_row(&h, y, i) })
    }

    /// The *clamped* cubic spline through (t\[i\], y\[i\]) with prescribed end
    /// slopes S'(t_0) = `v0` and S'(t_n) = `vn` (beyond the thesis, which uses
    /// natural end conditions only). Same pieces as [`new`](Self::new); the
    /// end rows of the tridiagonal system (3.6-3.13) become
    ///
    /// * 2 h_0 c_0 + h_0 c_1 = 3 (a_1 - a_0)/h_0 - 3 v0,
    /// * h_{n-1} c_{n-1} + 2 h_{n-1} c_n = 3 vn - 3 (a_n - a_{n-1})/h_{n-1},
    ///
    /// (Burden and Faires, *Numerical Analysis*, algorithm 3.5), again
    /// strictly diagonally dominant and solved by the Thomas algorithm; b_i
    /// and d_i follow from the c_i as for the natural spline. With
    /// `v0 = vn = 0` a gait starts and ends at rest.
    ///
    /// ```
    /// use biped_gait::NaturalCubicSpline;
    /// let s = NaturalCubicSpline::clamped(&[0.0, 1.0], &[0.0, 1.0], 0.0, 0.0)?;
    /// assert!(s.derivative(0.0).abs() < 1e-15 && s.derivative(1.0).abs() < 1e-15);
    /// assert!((s.eval(0.5) - 0.5).abs() < 1e-15); // the smoothstep 3u^2 - 2u^3
    /// # Ok::<(), biped_gait::GaitError>(())
    /// ```
    pub fn clamped(t: &[f64], y: &[f64], v0: f64, vn: f64) -> Result<Self, GaitError> {
        check_points("clamped cubic spline", t, y)?;
        check_finite("spline end slopes", &[v0, vn])?;
        let n = t.len() - 1;
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        Self::from_rows(t, y, &h, |i| {
            if i == 0 {
                (0.0, 2.0 * h[0], h[0], 3.0 * (y[1] - y[0]) / h[0] - 3.0 * v0)
            } else if i == n {
                (h[n - 1], 2.0 * h[n - 1], 0.0, 3.0 * vn - 3.0 * (y[n] - y[n - 1]) / h[n - 1])
            } else {
                interior_row(&h, y, i)
            }
        })
    }

    /// The spline through (t\[i\], y\[i\]) (knot spacings `h`) whose c_0..c_n solve the tridiagonal
    /// system with rows `row(i) = (sub, diag, sup, rhs)`, i = 0..=n, by the
    /// Thomas algorithm (strictly diagonally dominant: no pivoting); b_i and
    /// d_i follow from the c_i (3.6-3.13). Knot spacings near the limits of
    /// f64 can overflow 3/h: the coefficients are checked.
    fn from_rows(
        t: &[f64],
        y: &[f64],
        h: &[f64],
        row: impl Fn(usize) -> (f64, f64, f64, f64),
    ) -> Result<Self, GaitError> {
        let n = t.len() - 1;
        let a = y.to_vec();
        let mut sup_prime = vec![0.0; n + 1];
        let mut rhs_prime = vec![0.0; n + 1];
        for i in 0..=n {
            let (sub, diag, sup, rhs) = row(i);
            if i == 0 {
                sup_prime[i] = sup / diag;
                rhs_prime[i] = rhs / diag;
            } else {
                let denom = diag - sub * sup_prime[i - 1];
                sup_prime[i] = sup / denom;
                rhs_prime[i] = (rhs - sub * rhs_prime[i - 1]) / denom;
            }
        }
        let mut c = vec![0.0; n + 1];
        c[n] = rhs_prime[n];
        for i in (0..n).rev() {
            c[i] = rhs_prime[i] - sup_prime[i] * c[i + 1];
        }
        let b: Vec<f64> = (0..n).map(|i| (a[i + 1] - a[i]) / h[i] - h[i] * (c[i + 1] + 2.0 * c[i]) / 3.0).collect();
        let d: Vec<f64> = (0..n).map(|i| (c[i + 1] - c[i]) / (3.0 * h[i])).collect();
        check_finite("spline coefficients b", &b)?;
        check_finite("spline coefficients c", &c)?;
        check_finite("spline coefficients d", &d)?;
        Ok(Self { t: t.to_vec(), a, b, c, d })
    }

    /// The knots t_0..t_n.
    pub fn knots(&self) -> &[f64] {
        &self.t
    }

    /// The values y_0..y_n at the knots.
    pub fn values(&self) -> &[f64] {
        &self.a
    }

    /// The piece index for `t`, or `None` outside [t_0, t_n] (or NaN).
    fn piece(&self, t: f64) -> Option<usize> {
        let n = self.t.len() - 1;
        if !(t >= self.t[0] && t <= self.t[n]) {
            return None;
        }
        // Number of knots <= t, minus one, limited to the last piece.
        let i = self.t.partition_point(|&k| k <= t) - 1;
        Some(i.min(n - 1))
    }

    /// S(t) (3.6-3.13); holds the end values outside [t_0, t_n]; NaN for NaN.
    pub fn eval(&self, t: f64) -> f64 {
        let n = self.t.len() - 1;
        match self.piece(t) {
            Some(_) if t == self.t[n] => self.a[n],
            Some(i) => {
                let u = t - self.t[i];
                self.a[i] + u * (self.b[i] + u * (self.c[i] + u * self.d[i]))
            }
            None if t < self.t[0] => self.a[0],
            None if t > self.t[n] => self.a[n],
            None => f64::NAN,
        }
    }

    /// S'(t) = b_i + 2 c_i u + 3 d_i u^2 (3.13); 0 outside [t_0, t_n].
    pub fn derivative(&self, t: f64) -> f64 {
        match self.piece(t) {
            Some(i) => {
                let u = t - self.t[i];
                self.b[i] + u * (2.0 * self.c[i] + 3.0 * self.d[i] * u)
            }
            None if t.is_nan() => f64::NAN,
            None => 0.0,
        }
    }

    /// S''(t) = 2 c_i + 6 d_i u; 0 outside [t_0, t_n], and at both ends for
    /// natural end conditions (up to rounding at t_n).
    pub fn second_derivative(&self, t: f64) -> f64 {
        match self.piece(t) {
            Some(i) => {
                let u = t - self.t[i];
                2.0 * self.c[i] + 6.0 * self.d[i] * u
            }
            None if t.is_nan() => f64::NAN,
            None => 0.0,
        }
    }
}

/// Row i (0 < i < n) of the spline's tridiagonal system (3.6-3.13):
/// h_{i-1} c_{i-1} + 2 (h_{i-1} + h_i) c_i + h_i c_{i+1}
/// = 3/h_i (a_{i+1} - a_i) - 3/h_{i-1} (a_i - a_{i-1}).
fn interior_row(h: &[f64], a: &[f64], i: usize) -> (f64, f64, f64, f64) {
    let rhs = 3.0 / h[i] * (a[i + 1] - a[i]) - 3.0 / h[i - 1] * (a[i] - a[i - 1]);
    (h[i - 1], 2.0 * (h[i - 1] + h[i]), h[i], rhs)
}

/// The spline's input: equally many times and values, at least 2 (two give
/// the straight line), finite values and strictly increasing finite times.
fn check_points(what: &'static str, t: &[f64], y: &[f64]) -> Result<(), GaitError> {
    if t.len() != y.len() {
        return Err(GaitError::LengthMismatch {
            what,
            left_name: "t",
            left_len: t.len(),
            right_name: "y",
            right_len: y.len(),
        });
    }
    if t.len() < 2 {
        return Err(GaitError::TooFewPoints { what, got: t.len(), min: 2 });
    }
    check_times("spline knots", t)?;
    check_finite("spline values", y)
}

fn check_finite(what: &'static str, values: &[f64]) -> Result<(), GaitError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(GaitError::NonFinite { what, index, value: values[index] }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interp::test_util::thesis_support;
    use crate::support::SupportPoints;
    use approx::assert_abs_diff_eq;

    /// The six component series (left x, y, z, right x, y, z) of the support points.
    fn components(sp: &SupportPoints) -> Vec<(String, Vec<f64>)> {
        let mut out = Vec::new();
        for (foot, pts) in [("left", &sp.left), ("right", &sp.right)] {
            for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                out.push((format!("{foot} {axis}"), pts.iter().map(|p| p[k]).collect()));
            }
        }
        out
    }

    #[test]
    fn spline_passes_through_every_support_point() {
        let sp = thesis_support();
        for (name, y) in components(&sp) {
            let s = NaturalCubicSpline::new(&sp.t_s, &y).unwrap();
            for (i, (&t, &yi)) in sp.t_s.iter().zip(&y).enumerate() {
                assert_abs_diff_eq!(s.eval(t), yi, epsilon = 1e-15);
                assert!((s.eval(t) - yi).abs() <= 1e-15, "{name}: point {i}");
            }
        }
    }

    /// C2 continuity (3.6-3.13): at every interior knot the left piece,
    /// evaluated at its right end, agrees with the right piece at u = 0 in
    /// value, first and second derivative.
    #[test]
    fn spline_is_c2_at_the_knots() {
        let sp = thesis_support();
        let t_nonuniform = [0.0, 0.3, 1.0, 1.2, 2.0, 2.9, 3.0, 3.5, 4.4];
        let mut cases = components(&sp).into_iter().map(|(name, y)| (name, sp.t_s.clone(), y)).collect::<Vec<_>>();
        cases.push(("non-uniform".into(), t_nonuniform.to_vec(), vec![0.1, -0.2, 0.05, 0.3, 0.0, 0.0, 0.2, -0.1, 0.1]));
        for (name, t, y) in cases {
            let s = NaturalCubicSpline::new(&t, &y).unwrap();
            for i in 1..t.len() - 1 {
                let (j, h) = (i - 1, t[i] - t[i - 1]);
                let value = s.a[j] + h * (s.b[j] + h * (s.c[j] + h * s.d[j]));
                let slope = s.b[j] + h * (2.0 * s.c[j] + 3.0 * s.d[j] * h);
                let curvature = 2.0 * s.c[j] + 6.0 * s.d[j] * h;
                assert!((value - s.a[i]).abs() < 1e-15, "{name}: value jumps at knot {i}");
                assert!((slope - s.b[i]).abs() < 1e-14, "{name}: slope jumps at knot {i}");
                assert!(
                    (curvature - 2.0 * s.c[i]).abs() < 1e-13,
                    "{name}: curvature jumps at knot {i}: {curvature} vs {}",
                    2.0 * s.c[i]
                );
            }
        }
    }

    #[test]
    fn spline_has_zero_curvature_at_both_ends() {
        let sp = thesis_support();
        for (name, y) in components(&sp) {
            let s = NaturalCubicSpline::new(&sp.t_s, &y).unwrap();
            assert_eq!(s.second_derivative(0.0), 0.0, "{name}: S''(t_0)");
            assert!(s.second_derivative(8.0).abs() < 1e-14, "{name}: S''(t_n)");
        }
    }

    /// Analytic derivatives (3.13) against central differences with a step
    /// of 1e-6 s; truncation (~ S''' h^2 / 6) and rounding (~ eps |S| / h)
    /// are both below 1e-9, the tolerance is 1e-8.
    #[test]
    fn spline_derivatives_match_central_differences() {
        let sp = thesis_support();
        let step = 1e-6;
        for (name, y) in components(&sp) {
            let s = NaturalCubicSpline::new(&sp.t_s, &y).unwrap();
            for k in 1..800 {
                let t = k as f64 * 0.01 + 0.0013;
                let fd = (s.eval(t + step) - s.eval(t - step)) / (2.0 * step);
                let fd2 = (s.derivative(t + step) - s.derivative(t - step)) / (2.0 * step);
                assert!((s.derivative(t) - fd).abs() < 1e-8, "{name}: S' at t = {t}");
                assert!((s.second_derivative(t) - fd2).abs() < 1e-8, "{name}: S'' at t = {t}");
            }
        }
    }

    #[test]
    fn spline_through_collinear_points_is_the_line() {
        let t = [0.0, 0.3, 1.1, 2.0, 2.2];
        let y: Vec<f64> = t.iter().map(|t| 2.0 - 3.0 * t).collect();
        let s = NaturalCubicSpline::new(&t, &y).unwrap();
        for k in 0..=220 {
            let t = k as f64 * 0.01;
            assert_abs_diff_eq!(s.eval(t), 2.0 - 3.0 * t, epsilon = 1e-14);
            assert_abs_diff_eq!(s.derivative(t), -3.0, epsilon = 1e-13);
            assert_abs_diff_eq!(s.second_derivative(t), 0.0, epsilon = 1e-12);
        }
    }

    /// (0, 0), (1, 1), (2, 0) by hand: 4 c_1 = 3 (0 - 1) - 3 (1 - 0) gives
    /// c_1 = -1.5, b_0 = 1 - c_1 / 3 = 1.5, d_0 = c_1 / 3 = -0.5, so
    /// S_0(0.5) = 0.75 - 0.0625 = 0.6875.
    #[test]
    fn spline_of_three_points_by_hand() {
        let s = NaturalCubicSpline::new(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0]).unwrap();
        assert_abs_diff_eq!(s.eval(0.5), 0.6875, epsilon = 1e-15);
        assert_abs_diff_eq!(s.eval(1.5), 0.6875, epsilon = 1e-15);
        assert_abs_diff_eq!(s.derivative(0.0), 1.5, epsilon = 1e-15);
        assert_abs_diff_eq!(s.derivative(1.0), 0.0, epsilon = 1e-15);
        assert_abs_diff_eq!(s.derivative(2.0), -1.5, epsilon = 1e-15);
        assert_abs_diff_eq!(s.second_derivative(1.0), -3.0, epsilon = 1e-15);
        assert_abs_diff_eq!(s.second_derivative(0.5), -1.5, epsilon = 1e-15);
    }

    #[test]
    fn spline_of_two_points_is_linear() {
        let s = NaturalCubicSpline::new(&[1.0, 3.0], &[2.0, 6.0]).unwrap();
        assert_abs_diff_eq!(s.eval(2.5), 5.0, epsilon = 1e-15);
        assert_abs_diff_eq!(s.derivative(1.7), 2.0, epsilon = 1e-15);
    }

    #[test]
    fn spline_holds_its_end_values_outside_the_range() {
        let s = NaturalCubicSpline::new(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.5]).unwrap();
        assert_eq!(s.eval(-1.0), 0.0);
        assert_eq!(s.eval(5.0), 0.5);
        assert_eq!(s.eval(f64::INFINITY), 0.5);
        assert_eq!(s.derivative(-1.0), 0.0);
        assert_eq!(s.derivative(2.5), 0.0);
        assert_eq!(s.second_derivative(2.5), 0.0);
        assert!(s.derivative(2.0) != 0.0, "the end slope itself is kept");
        assert!(s.eval(f64::NAN).is_nan());
        assert!(s.derivative(f64::NAN).is_nan());
        assert!(s.second_derivative(f64::NAN).is_nan());
    }

    #[test]
    fn spline_rejects_bad_input() {
        assert!(matches!(NaturalCubicSpline::new(&[0.0], &[1.0]), Err(GaitError::TooFewPoints { got: 1, min: 2, .. })));
        assert!(matches!(
            NaturalCubicSpline::new(&[0.0, 1.0], &[1.0]),
            Err(GaitError::LengthMismatch { left_len: 2, right_len: 1, .. })
        ));
        assert_eq!(
            NaturalCubicSpline::new(&[0.0, 1.0, 1.0], &[1.0, 2.0, 3.0]),
            Err(GaitError::TimeVector { index: 2, value_s: 1.0, previous_s: 1.0 })
        );
        assert!(matches!(
            NaturalCubicSpline::new(&[0.0, 1.0, 2.0], &[1.0, f64::NAN, 3.0]),
            Err(GaitError::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            NaturalCubicSpline::new(&[0.0, f64::INFINITY], &[1.0, 2.0]),
            Err(GaitError::NonFinite { index: 1, .. })
        ));
    }

    #[test]
    fn clamped_spline_starts_and_ends_at_rest_and_passes_through_the_points() {
        let sp = thesis_support();
        for (name, y) in components(&sp) {
            let s = NaturalCubicSpline::clamped(&sp.t_s, &y, 0.0, 0.0).unwrap();
            assert!(s.derivative(sp.t_s[0]).abs() < 1e-12, "{name}: S'(t_0) = {}", s.derivative(sp.t_s[0]));
            let te = sp.t_s[sp.t_s.len() - 1];
            // At t_n the last piece's S' (b + 2cu + 3du^2) must vanish too.
            assert!(s.derivative(te).abs() < 1e-12, "{name}: S'(t_n) = {}", s.derivative(te));
            for (t, v) in sp.t_s.iter().zip(&y) {
                assert!((s.eval(*t) - v).abs() < 1e-12, "{name} at t = {t}");
            }
            // C2 at interior knots.
            for &t in &sp.t_s[1..sp.t_s.len() - 1] {
                let e = 1e-9;
                assert!((s.derivative(t - e) - s.derivative(t + e)).abs() < 1e-6, "{name}: S' jumps at {t}");
                assert!((s.second_derivative(t - e) - s.second_derivative(t + e)).abs() < 1e-6, "{name}: S'' at {t}");
            }
        }
    }

    #[test]
    fn clamped_spline_with_the_line_slope_is_the_line() {
        // Independent reference: a straight line satisfies every row of the
        // clamped system when the end slopes are its slope.
        let t = [0.0, 0.3, 1.0, 1.1, 2.0];
        let y: Vec<f64> = t.iter().map(|x| 2.0 - 0.5 * x).collect();
        let s = NaturalCubicSpline::clamped(&t, &y, -0.5, -0.5).unwrap();
        for k in 0..=40 {
            let x = k as f64 * 0.05;
            assert!((s.eval(x) - (2.0 - 0.5 * x)).abs() < 1e-12, "at {x}");
            assert!(s.second_derivative(x).abs() < 1e-10, "S'' at {x}");
        }
    }
}
