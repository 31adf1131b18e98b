//! Interpolation of the support points over time (spec section 7, eqs. 3.6-3.15).
//!
//! Three methods, chosen by [`Interpolation`]:
//!
//! * **none**: the support points themselves, at their own times;
//! * **natural cubic spline** ([`NaturalCubicSpline`], eqs. 3.6-3.13): one
//!   spline per Cartesian component with time as the parameter; it passes
//!   through every support point and gives analytic velocities (3.13);
//! * **cubic B-spline** ([`BSpline`], eqs. 3.14-3.15): an approximation over
//!   the support points as control points, with time as a fourth component;
//!   it stays in their convex hull and does not pass through them.
//!
//! [`sample`] evaluates a method for both feet on a uniform time grid.
//!
//! **Beyond the thesis:** the thesis sampled its B-spline uniformly in the
//! curve parameter u, which gives samples that are not equally spaced in
//! time and no time derivative. Here the time component t(u) (strictly
//! increasing because the control times are) is inverted with
//! [`BSpline::param_for_time`], so B-spline samples lie on the same uniform
//! time grid as the cubic spline's, and velocities follow by the chain rule
//! dx/dt = (dx/du) / (dt/du).

use std::fmt;
use std::str::FromStr;

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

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

// ---------------------------------------------------------------------------
// Natural cubic spline
// ---------------------------------------------------------------------------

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
        const WHAT: &str = "natural cubic spline";
        if t.len() != y.len() {
            return Err(GaitError::LengthMismatch {
                what: WHAT,
                left_name: "t",
                left_len: t.len(),
                right_name: "y",
                right_len: y.len(),
            });
        }
        if t.len() < 2 {
            return Err(GaitError::TooFewPoints { what: WHAT, got: t.len(), min: 2 });
        }
        check_times("spline knots", t)?;
        check_finite("spline values", y)?;

        let n = t.len() - 1;
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let a = y.to_vec();
        let mut c = vec![0.0; n + 1];

        // Thomas algorithm on the tridiagonal system for c_1..c_{n-1} (3.6-3.13).
        if n >= 2 {
            let m = n - 1;
            let mut sup_prime = vec![0.0; m];
            let mut rhs_prime = vec![0.0; m];
            for k in 0..m {
                let i = k + 1;
                let sub = h[i - 1];
                let diag = 2.0 * (h[i - 1] + h[i]);
                let sup = h[i];
                let rhs = 3.0 / h[i] * (a[i + 1] - a[i]) - 3.0 / h[i - 1] * (a[i] - a[i - 1]);
                if k == 0 {
                    sup_prime[k] = sup / diag;
                    rhs_prime[k] = rhs / diag;
                } else {
                    let denom = diag - sub * sup_prime[k - 1];
                    sup_prime[k] = sup / denom;
                    rhs_prime[k] = (rhs - sub * rhs_prime[k - 1]) / denom;
                }
            }
            c[m] = rhs_prime[m - 1];
            for k in (0..m - 1).rev() {
                c[k + 1] = rhs_prime[k] - sup_prime[k] * c[k + 2];
            }
        }

        // b_i and d_i from the c_i (3.6-3.13).
        let b: Vec<f64> = (0..n).map(|i| (a[i + 1] - a[i]) / h[i] - h[i] * (c[i + 1] + 2.0 * c[i]) / 3.0).collect();
        let d: Vec<f64> = (0..n).map(|i| (c[i + 1] - c[i]) / (3.0 * h[i])).collect();

        // Knot spacings near the limits of f64 can overflow 3/h.
        check_finite("spline coefficients b", &b)?;
        check_finite("spline coefficients c", &c)?;
        check_finite("spline coefficients d", &d)?;

        Ok(Self { t: t.to_vec(), a, b, c, d })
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
        const WHAT: &str = "clamped cubic spline";
        if t.len() != y.len() {
            return Err(GaitError::LengthMismatch {
                what: WHAT,
                left_name: "t",
                left_len: t.len(),
                right_name: "y",
                right_len: y.len(),
            });
        }
        if t.len() < 2 {
            return Err(GaitError::TooFewPoints { what: WHAT, got: t.len(), min: 2 });
        }
        check_times("spline knots", t)?;
        check_finite("spline values", y)?;
        check_finite("spline end slopes", &[v0, vn])?;

        let n = t.len() - 1;
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let a = y.to_vec();
        // Rows 0..=n of the tridiagonal system: sub, diag, sup, rhs.
        let row = |i: usize| -> (f64, f64, f64, f64) {
            if i == 0 {
                (0.0, 2.0 * h[0], h[0], 3.0 * (a[1] - a[0]) / h[0] - 3.0 * v0)
            } else if i == n {
                (h[n - 1], 2.0 * h[n - 1], 0.0, 3.0 * vn - 3.0 * (a[n] - a[n - 1]) / h[n - 1])
            } else {
                let rhs = 3.0 / h[i] * (a[i + 1] - a[i]) - 3.0 / h[i - 1] * (a[i] - a[i - 1]);
                (h[i - 1], 2.0 * (h[i - 1] + h[i]), h[i], rhs)
            }
        };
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

fn check_finite(what: &'static str, values: &[f64]) -> Result<(), GaitError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(GaitError::NonFinite { what, index, value: values[index] }),
        None => Ok(()),
    }
}

// ---------------------------------------------------------------------------
// Cubic B-spline
// ---------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------
// Sampling
// ---------------------------------------------------------------------------

/// Interpolation method for [`sample`].
///
/// Serialised, displayed and parsed as `none`, `cubic`, `cubic-clamped`, `bspline`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Interpolation {
    /// The support points themselves, at their own times.
    None,
    /// Natural cubic spline per component, time as the parameter (3.6-3.13).
    Cubic,
    /// Clamped cubic spline per component (zero velocity at the first and the
    /// last support point; [`NaturalCubicSpline::clamped`]), beyond the thesis.
    #[serde(rename = "cubic-clamped")]
    CubicClamped,
    /// Cubic B-spline approximation with time as a component (3.14-3.15),
    /// re-sampled on a uniform time grid.
    BSpline,
}

impl Interpolation {
    /// The lower-case name used by `Display`, `FromStr` and serde.
    pub fn as_str(self) -> &'static str {
        match self {
            Interpolation::None => "none",
            Interpolation::Cubic => "cubic",
            Interpolation::CubicClamped => "cubic-clamped",
            Interpolation::BSpline => "bspline",
        }
    }
}

impl fmt::Display for Interpolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Interpolation {
    type Err = GaitError;

    /// Parses `none`, `cubic`, `cubic-clamped` or `bspline` (ASCII case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "none" => Ok(Interpolation::None),
            "cubic" => Ok(Interpolation::Cubic),
            "cubic-clamped" => Ok(Interpolation::CubicClamped),
            "bspline" => Ok(Interpolation::BSpline),
            _ => Err(GaitError::UnknownName {
                what: "interpolation",
                value: s.to_owned(),
                expected: "none, cubic, cubic-clamped, bspline",
            }),
        }
    }
}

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
fn timed_control(t_s: &[f64], points: &[Point3<f64>]) -> Vec<[f64; 4]> {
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
    use crate::polygon::{convex_hull, static_stability};
    use crate::{GaitParams, support_points};
    use approx::assert_abs_diff_eq;
    use nalgebra::Point2;

    /// Lowered ground height of the thesis set in BBKS, metres (-266.5 + 40 mm).
    const Z0: f64 = -0.2265;

    fn thesis_support() -> SupportPoints {
        support_points(&GaitParams::thesis(), None).unwrap()
    }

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

    // --- natural cubic spline ------------------------------------------------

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

    // --- B-spline ------------------------------------------------------------

    fn thesis_curves() -> (SupportPoints, BSpline<4>, BSpline<4>) {
        let sp = thesis_support();
        let l = BSpline::new(timed_control(&sp.t_s, &sp.left)).unwrap();
        let r = BSpline::new(timed_control(&sp.t_s, &sp.right)).unwrap();
        (sp, l, r)
    }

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

    // --- sampling ------------------------------------------------------------

    #[test]
    fn interpolation_names_round_trip() {
        for (m, name) in [
            (Interpolation::None, "none"),
            (Interpolation::Cubic, "cubic"),
            (Interpolation::CubicClamped, "cubic-clamped"),
            (Interpolation::BSpline, "bspline"),
        ] {
            assert_eq!(m.to_string(), name);
            assert_eq!(name.parse::<Interpolation>(), Ok(m));
            assert_eq!(serde_json::to_string(&m).unwrap(), format!("\"{name}\""));
            assert_eq!(serde_json::from_str::<Interpolation>(&format!("\"{name}\"")).unwrap(), m);
        }
        assert_eq!("BSpline".parse::<Interpolation>(), Ok(Interpolation::BSpline));
        assert!(matches!("linear".parse::<Interpolation>(), Err(GaitError::UnknownName { what: "interpolation", .. })));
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

    /// Chain rule: at the ends dx/dt = (P_1 - P_0) / (t_1 - t_0), by hand
    /// (0, -50 mm / 0.5 s, 0) for both feet at the start and the end; inside
    /// against central differences of the re-sampled curve in time (step
    /// 1e-5 s, tolerance 1e-8 m/s).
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
