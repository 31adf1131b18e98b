//! Support polygon and the static stability test (spec section 5, 5.2.3).
//!
//! All points here are ground-plane coordinates (x, y) of the UKKS, metres:
//! x forward, y to the robot's left.

use nalgebra::Point2;

/// Relative tolerance for dropping nearly straight hull vertices: after the
/// exact scan, a vertex whose turn has a sine of at most this (and that lies
/// between its neighbours, not at a reversal), or that lies within this
/// fraction of the hull's size of its predecessor, is dropped. A dropped
/// vertex lies within `COLLINEAR_TOLERANCE` times the hull's size of the
/// remaining hull (sub-picometre for feet).
pub const COLLINEAR_TOLERANCE: f64 = 1e-12;

/// A COG at most this far outside the polygon (metres) still counts as on
/// the boundary, so that rounding does not decide "on the edge".
pub const BOUNDARY_TOLERANCE_M: f64 = 1e-12;

/// The convex hull of `points`, counter-clockwise.
///
/// A Graham scan in Andrew's monotone-chain form: the points are sorted by
/// (x, y) — a total order on exact coordinates, so no angle comparisons that
/// rounding could make inconsistent, and no assumption about the order of
/// foot corners (feet may be yawed by any angle) — then Graham's stack scan
/// builds the lower and the upper chain, dropping every point that does not
/// make a strict left turn. A last pass removes vertices that are straight
/// or coincident within [`COLLINEAR_TOLERANCE`] (rounded corners of yawed
/// feet that should be collinear or equal but differ in the last bits).
///
/// The result starts at the vertex with the smallest x (then smallest y) and
/// has no duplicate and no collinear vertices. Degenerate inputs: no points
/// gives an empty vector, coincident points one point, collinear points the
/// two extreme points. Non-finite points are ignored.
///
/// ```
/// use biped_gait::convex_hull;
/// use nalgebra::Point2;
/// let p = |x, y| Point2::new(x, y);
/// let hull = convex_hull(&[p(1.0, 1.0), p(0.0, 0.0), p(0.5, 0.0), p(1.0, 0.0), p(0.0, 1.0), p(0.5, 0.5)]);
/// assert_eq!(hull, vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)]);
/// ```
pub fn convex_hull(points: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut pts: Vec<Point2<f64>> = points.iter().filter(|p| p.x.is_finite() && p.y.is_finite()).copied().collect();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() <= 2 {
        return pts;
    }

    let mut hull: Vec<Point2<f64>> = Vec::with_capacity(pts.len() + 1);
    // Lower chain, left to right.
    for &p in &pts {
        while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    // Upper chain, right to left; never pop into the lower chain.
    let lower_len = hull.len() + 1;
    for &p in pts.iter().rev().skip(1) {
        while hull.len() >= lower_len && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    // The last point is the first one again.
    hull.pop();

    remove_straight_vertices(&mut hull);
    // Start at the lexicographically smallest vertex again.
    if let Some(first) =
        (0..hull.len()).min_by(|&i, &j| hull[i].x.total_cmp(&hull[j].x).then(hull[i].y.total_cmp(&hull[j].y)))
    {
        hull.rotate_left(first);
    }
    hull
}

/// (a - o) x (b - o): positive when o -> a -> b turns left.
fn cross(o: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let (oa, ob) = (a - o, b - o);
    oa.x * ob.y - oa.y * ob.x
}

/// Drops vertices of a convex CCW polygon that coincide with their
/// predecessor or continue straight on within [`COLLINEAR_TOLERANCE`]; a
/// turn of nearly 180 degrees (a thin spike) is kept. Stops at 2 vertices.
fn remove_straight_vertices(hull: &mut Vec<Point2<f64>>) {
    let (mut lo, mut hi) =
        (Point2::new(f64::INFINITY, f64::INFINITY), Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY));
    for p in hull.iter() {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let size = (hi - lo).norm();
    let mut i = 0;
    let mut unchanged = 0;
    while hull.len() > 2 && unchanged < hull.len() {
        let n = hull.len();
        let (prev, v, next) = (hull[(i + n - 1) % n], hull[i % n], hull[(i + 1) % n]);
        let (e1, e2) = (v - prev, next - v);
        let coincident = e1.norm() <= COLLINEAR_TOLERANCE * size;
        let straight = e1.x * e2.y - e1.y * e2.x <= COLLINEAR_TOLERANCE * e1.norm() * e2.norm() && e1.dot(&e2) > 0.0;
        if coincident || straight {
            hull.remove(i % n);
            unchanged = 0;
        } else {
            i += 1;
            unchanged += 1;
        }
        i %= hull.len().max(1);
    }
}

/// The support polygon of the feet on the ground (spec section 5, step 2):
/// the hull of one foot's 4 contact corners, of both feet's 8, or empty
/// when no foot is down. Corners in UKKS ground-plane coordinates, metres,
/// in any order. Counter-clockwise, as [`convex_hull`].
pub fn support_polygon(left: Option<&[Point2<f64>; 4]>, right: Option<&[Point2<f64>; 4]>) -> Vec<Point2<f64>> {
    let corners: Vec<Point2<f64>> = left.into_iter().chain(right).flat_map(|c| c.iter().copied()).collect();
    convex_hull(&corners)
}

/// Result of the extended point-in-polygon test (5.2.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stability {
    /// Whether the COG is inside the support polygon or on its boundary
    /// (within [`BOUNDARY_TOLERANCE_M`]): all four axis rays from the COG
    /// meet an edge.
    pub stable: bool,
    /// Normalised position along x on the chord through the COG:
    /// (d-x - d+x) / (d-x + d+x) inside, extended outside as
    /// (2 cog_x - a - b) / (b - a) for the chord [a, b]. 0 = middle of the
    /// chord, -1 / +1 = back / front edge, |value| > 1 = outside along x.
    /// `None` when the line through the COG parallel to x misses the
    /// polygon or touches it in a single point.
    pub stable_x: Option<f64>,
    /// As `stable_x`, along y: negative = right of the middle of the chord,
    /// -1 / +1 = right / left edge.
    pub stable_y: Option<f64>,
    /// Signed distance from the COG to the polygon boundary, metres:
    /// positive inside, negative outside, 0 on an edge. Minus infinity for
    /// an empty polygon, NaN for a non-finite COG.
    pub margin_m: f64,
}

/// The extended point-in-polygon test of 5.2.3 for a COG (UKKS ground plane,
/// metres) over a convex support polygon.
///
/// From the COG four rays are cast along +x, -x, +y, -y; d-x and d+x are the
/// distances to the boundary along the negative and the positive x ray, and
/// stable_x = (d-x - d+x) / (d-x + d+x), likewise stable_y (see
/// [`Stability`] for the signs and the extension outside the polygon). The
/// COG is stable when it is inside or on the boundary, which for a convex
/// polygon is the same as all four rays meeting an edge.
///
/// `hull_ccw` must be convex, as [`convex_hull`] returns it; clockwise
/// order is accepted too (the orientation is taken from the signed area).
/// A non-convex polygon gives meaningless, but finite, values.
///
/// Degenerate polygons have no interior and are never stable: empty gives
/// margin minus infinity; one point or a segment (or several collinear
/// vertices) gives minus the distance to it, and `None` for both ratios.
/// A non-finite COG gives `stable = false`, `None`, `None` and a NaN margin.
///
/// ```
/// use biped_gait::{convex_hull, static_stability};
/// use nalgebra::Point2;
/// let square = convex_hull(&[
///     Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(1.0, 1.0), Point2::new(0.0, 1.0),
/// ]);
/// let s = static_stability(&square, Point2::new(0.75, 0.5));
/// assert!(s.stable);
/// assert_eq!(s.stable_x, Some(0.5));
/// assert_eq!(s.stable_y, Some(0.0));
/// assert_eq!(s.margin_m, 0.25);
/// ```
pub fn static_stability(hull_ccw: &[Point2<f64>], cog: Point2<f64>) -> Stability {
    if !(cog.x.is_finite() && cog.y.is_finite()) {
        return Stability { stable: false, stable_x: None, stable_y: None, margin_m: f64::NAN };
    }
    let n = hull_ccw.len();
    if n == 0 {
        return Stability { stable: false, stable_x: None, stable_y: None, margin_m: f64::NEG_INFINITY };
    }
    let edges = || (0..n).map(move |i| (hull_ccw[i], hull_ccw[(i + 1) % n]));
    let boundary_distance = edges().map(|(p, q)| segment_distance(p, q, cog)).fold(f64::INFINITY, f64::min);

    // Orientation from the signed area; (nearly) zero area means the
    // vertices are collinear: a segment, not a polygon.
    let area2 = signed_area(hull_ccw);
    let longest_edge = edges().map(|(p, q)| (q - p).norm()).fold(0.0, f64::max);
    let degenerate = area2.is_nan() || area2.abs() <= COLLINEAR_TOLERANCE * longest_edge * longest_edge;
    let orientation = area2.signum();
    if n < 3 || degenerate {
        return Stability { stable: false, stable_x: None, stable_y: None, margin_m: -boundary_distance };
    }

    // Signed distance to each edge line, positive on the inner side.
    let min_line_distance = edges()
        .filter_map(|(p, q)| {
            let e = q - p;
            let len = e.norm();
            (len > 0.0).then(|| orientation * (e.x * (cog.y - p.y) - e.y * (cog.x - p.x)) / len)
        })
        .fold(f64::INFINITY, f64::min);
    // Inside a convex polygon the nearest boundary point lies on the nearest
    // edge line; outside, it is the nearest point of the nearest edge.
    let margin_m = if min_line_distance >= 0.0 { min_line_distance } else { -boundary_distance };
    let stable = margin_m >= -BOUNDARY_TOLERANCE_M;

    let ratio = |axis: usize| {
        chord(hull_ccw, cog, axis).map(|(a, b)| {
            let r = (2.0 * cog[axis] - a - b) / (b - a);
            if stable { r.clamp(-1.0, 1.0) } else { r }
        })
    };
    Stability { stable, stable_x: ratio(0), stable_y: ratio(1), margin_m }
}

/// [`support_polygon`] followed by [`static_stability`]: the thesis's
/// isStaticStable(left_contact, right_contact) for a given COG.
pub fn static_stability_of_feet(
    left: Option<&[Point2<f64>; 4]>,
    right: Option<&[Point2<f64>; 4]>,
    cog: Point2<f64>,
) -> Stability {
    static_stability(&support_polygon(left, right), cog)
}

/// Twice the signed area (shoelace), positive for counter-clockwise order.
fn signed_area(poly: &[Point2<f64>]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (p, q) = (poly[i], poly[(i + 1) % n]);
            p.x * q.y - q.x * p.y
        })
        .sum()
}

/// Distance from `c` to the segment [p, q].
fn segment_distance(p: Point2<f64>, q: Point2<f64>, c: Point2<f64>) -> f64 {
    let e = q - p;
    let len2 = e.norm_squared();
    let s = if len2 > 0.0 { ((c - p).dot(&e) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (c - (p + e * s)).norm()
}

/// The chord [a, b] (coordinates along `axis`) in which the line through
/// `c` parallel to `axis` meets the polygon, or `None` if it misses it or
/// only touches it in one point.
fn chord(poly: &[Point2<f64>], c: Point2<f64>, axis: usize) -> Option<(f64, f64)> {
    let other = 1 - axis;
    let level = c[other];
    let n = poly.len();
    let (mut a, mut b) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        let (pl, ql) = (p[other], q[other]);
        let crosses = (pl <= level && level <= ql) || (ql <= level && level <= pl);
        if !crosses {
            continue;
        }
        if pl == ql {
            // Edge along the line: both ends are on the chord.
            a = a.min(p[axis]).min(q[axis]);
            b = b.max(p[axis]).max(q[axis]);
        } else {
            let s = (level - pl) / (ql - pl);
            let x = p[axis] + s * (q[axis] - p[axis]);
            a = a.min(x);
            b = b.max(x);
        }
    }
    (b > a).then_some((a, b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};

    /// Tolerance for exact-by-hand values, metres (or dimensionless ratios).
    const TOL: f64 = 1e-12;

    fn p(x: f64, y: f64) -> Point2<f64> {
        Point2::new(x, y)
    }

    fn unit_square() -> Vec<Point2<f64>> {
        convex_hull(&[p(1.0, 1.0), p(0.0, 1.0), p(1.0, 0.0), p(0.0, 0.0)])
    }

    /// Foot contact rectangle of Table 5.4 (mm, foot frame), placed with its
    /// foot-frame origin at `origin_mm` in UKKS and yawed by `yaw_deg`;
    /// returned in metres.
    fn foot(origin_mm: [f64; 2], yaw_deg: f64) -> [Point2<f64>; 4] {
        let corners_mm = [(98.5, -27.0), (98.5, 27.0), (-28.5, 27.0), (-28.5, -27.0)];
        let (s, c) = yaw_deg.to_radians().sin_cos();
        corners_mm.map(|(x, y)| p((origin_mm[0] + c * x - s * y) / 1000.0, (origin_mm[1] + s * x + c * y) / 1000.0))
    }

    /// Foot-frame point (mm) of a foot at `origin_mm`, yawed, in UKKS metres.
    fn in_foot(origin_mm: [f64; 2], yaw_deg: f64, x: f64, y: f64) -> Point2<f64> {
        let (s, c) = yaw_deg.to_radians().sin_cos();
        p((origin_mm[0] + c * x - s * y) / 1000.0, (origin_mm[1] + s * x + c * y) / 1000.0)
    }

    /// Convex, strictly CCW (every turn left), no duplicates.
    fn assert_strictly_convex_ccw(hull: &[Point2<f64>], what: &str) {
        let n = hull.len();
        assert!(n >= 3, "{what}: hull has {n} vertices");
        assert!(signed_area(hull) > 0.0, "{what}: not counter-clockwise");
        for i in 0..n {
            let (a, b, c) = (hull[i], hull[(i + 1) % n], hull[(i + 2) % n]);
            assert!(
                cross(a, b, c) > 0.0,
                "{what}: turn at vertex {} is not a left turn: {a:?} {b:?} {c:?}",
                (i + 1) % n
            );
        }
    }

    fn assert_stability(s: Stability, stable: bool, x: Option<f64>, y: Option<f64>, margin: f64, what: &str) {
        assert_eq!(s.stable, stable, "{what}: stable in {s:?}");
        for (got, want, axis) in [(s.stable_x, x, "x"), (s.stable_y, y, "y")] {
            match (got, want) {
                (Some(g), Some(w)) => {
                    assert!((g - w).abs() < 1e-9, "{what}: stable_{axis} = {g}, expected {w}")
                }
                (None, None) => {}
                _ => panic!("{what}: stable_{axis} = {got:?}, expected {want:?}"),
            }
        }
        assert!((s.margin_m - margin).abs() < 1e-9, "{what}: margin {} m, expected {margin} m", s.margin_m);
    }

    #[test]
    fn unit_square_hull_is_ccw_from_lowest_left() {
        assert_eq!(unit_square(), vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)]);
    }

    #[test]
    fn unit_square_stability_values() {
        let sq = unit_square();
        let cases = [
            // (cog, stable, stable_x, stable_y, margin, what)
            (p(0.5, 0.5), true, Some(0.0), Some(0.0), 0.5, "centre"),
            (p(1.0, 0.5), true, Some(1.0), Some(0.0), 0.0, "on the front edge"),
            (p(0.0, 0.5), true, Some(-1.0), Some(0.0), 0.0, "on the back edge"),
            (p(0.5, 1.0), true, Some(0.0), Some(1.0), 0.0, "on the left edge"),
            (p(0.5, 0.0), true, Some(0.0), Some(-1.0), 0.0, "on the right edge"),
            (p(1.0, 1.0), true, Some(1.0), Some(1.0), 0.0, "at a corner"),
            (p(0.75, 0.25), true, Some(0.5), Some(-0.5), 0.25, "front right quarter"),
            // Outside: the chord along x through y = 0.5 is [0, 1] -> (3 - 1) / 1.
            (p(1.5, 0.5), false, Some(2.0), None, -0.5, "in front"),
            (p(-0.25, 0.5), false, Some(-1.5), None, -0.25, "behind"),
            (p(0.5, -1.0), false, None, Some(-3.0), -1.0, "to the right"),
            // Nearest boundary point is the corner (1, 1): distance sqrt(1 + 4).
            (p(2.0, 3.0), false, None, None, -(5.0f64).sqrt(), "diagonally outside"),
        ];
        for (cog, stable, x, y, margin, what) in cases {
            assert_stability(static_stability(&sq, cog), stable, x, y, margin, what);
        }
    }

    #[test]
    fn rectangle_off_origin() {
        let rect = convex_hull(&[p(1.0, -0.5), p(3.0, -0.5), p(3.0, 0.5), p(1.0, 0.5)]);
        // Chords [1, 3] and [-0.5, 0.5]: (5 - 4) / 2 = 0.5, (0.5 - 0) / 1 = 0.5;
        // nearest edge is the left one at y = 0.5, 0.25 away.
        let s = static_stability(&rect, p(2.5, 0.25));
        assert_stability(s, true, Some(0.5), Some(0.5), 0.25, "rectangle");
    }

    /// Triangle (0, 0), (4, 0), (0, 4); the hypotenuse is x + y = 4.
    #[test]
    fn triangle_with_hand_computed_chords() {
        let tri = convex_hull(&[p(0.0, 4.0), p(4.0, 0.0), p(0.0, 0.0)]);
        assert_eq!(tri, vec![p(0.0, 0.0), p(4.0, 0.0), p(0.0, 4.0)]);
        // COG (1, 1): chord along x is [0, 3] -> (2 - 3) / 3 = -1/3; same in y.
        // Distances: 1 to both legs, (4 - 2) / sqrt 2 to the hypotenuse.
        let s = static_stability(&tri, p(1.0, 1.0));
        assert_stability(s, true, Some(-1.0 / 3.0), Some(-1.0 / 3.0), 1.0, "inside");
        // COG (3, 2): chord along x at y = 2 is [0, 2] -> (6 - 2) / 2 = 2;
        // along y at x = 3 is [0, 1] -> (4 - 1) / 1 = 3. Nearest boundary
        // point (2.5, 1.5) on the hypotenuse: distance (5 - 4) / sqrt 2.
        let s = static_stability(&tri, p(3.0, 2.0));
        assert_stability(s, false, Some(2.0), Some(3.0), -0.5f64.sqrt(), "outside");
        // Through the apex (0, 4) the x line touches a single point.
        let s = static_stability(&tri, p(0.0, 4.0));
        assert_stability(s, true, None, Some(1.0), 0.0, "at the apex");
    }

    #[test]
    fn thesis_ratio_form_matches_chord_form() {
        // Inside: d-x = cog_x - a, d+x = b - cog_x.
        let tri = convex_hull(&[p(0.0, 0.0), p(4.0, 0.0), p(0.0, 4.0)]);
        let cog = p(0.4, 1.3);
        let (a, b) = (0.0, 4.0 - 1.3);
        let (dm, dp) = (cog.x - a, b - cog.x);
        let s = static_stability(&tri, cog);
        assert_abs_diff_eq!(s.stable_x.unwrap(), (dm - dp) / (dm + dp), epsilon = TOL);
    }

    #[test]
    fn two_feet_side_by_side() {
        // Foot origins of the lowered zero pose in UKKS: (-7.7, +/-(50 - 9.5)) mm.
        let left = foot([-7.7, 40.5], 0.0);
        let right = foot([-7.7, -40.5], 0.0);
        let hull = support_polygon(Some(&left), Some(&right));
        // x in [-36.2, 90.8] mm, y in [-67.5, 67.5] mm: the collinear front
        // and back corners of the two feet are not vertices.
        assert_eq!(hull.len(), 4, "hull {hull:?}");
        assert_strictly_convex_ccw(&hull, "two feet");
        // COG at the UKKS origin: chord x [-36.2, 90.8] mm -> (36.2 - 90.8) / 127.
        let s = static_stability(&hull, p(0.0, 0.0));
        assert_stability(s, true, Some(-54.6 / 127.0), Some(0.0), 0.0362, "two feet");
        // One foot only: the COG at the origin is 13.5 mm right of the left foot.
        let s = static_stability_of_feet(Some(&left), None, p(0.0, 0.0));
        assert_stability(s, false, None, Some(-1.5), -0.0135, "left foot only");
        // (2 * 0 - 13.5 - 67.5) / 54 = -1.5.
    }

    #[test]
    fn feet_offset_front_and_back() {
        // Left foot 30 mm ahead, right foot 30 mm behind.
        let left = foot([22.3, 40.5], 0.0);
        let right = foot([-37.7, -40.5], 0.0);
        let hull = support_polygon(Some(&left), Some(&right));
        let expected_mm = [(-66.2, -67.5), (60.8, -67.5), (120.8, 13.5), (120.8, 67.5), (-6.2, 67.5), (-66.2, -13.5)];
        assert_eq!(hull.len(), 6, "hull {hull:?}");
        for (v, (x, y)) in hull.iter().zip(expected_mm) {
            assert_abs_diff_eq!(v.x, x / 1000.0, epsilon = TOL);
            assert_abs_diff_eq!(v.y, y / 1000.0, epsilon = TOL);
        }
        // At y = 0 the slanted edges (slope 81/60) cut x = 110.8 and -56.2 mm.
        let s = static_stability(&hull, p(0.0, 0.0));
        assert!(s.stable);
        assert_abs_diff_eq!(s.stable_x.unwrap(), -54.6 / 167.0, epsilon = 1e-9);
        // Along y at x = 0 the chord is [-67.5, 67.5] mm.
        assert_abs_diff_eq!(s.stable_y.unwrap(), 0.0, epsilon = 1e-9);
    }

    #[test]
    fn single_yawed_foot_at_any_angle() {
        for yaw in [0.0, 30.0, 45.0, 90.0, 120.0, 150.0, -150.0, 180.0] {
            let origin = [12.0, -5.0];
            let corners = foot(origin, yaw);
            let hull = support_polygon(Some(&corners), None);
            let what = format!("yaw {yaw} deg");
            assert_eq!(hull.len(), 4, "{what}: {hull:?}");
            assert_strictly_convex_ccw(&hull, &what);
            for c in &corners {
                assert!(hull.contains(c), "{what}: corner {c:?} missing");
            }
            // Centre of the sole (35, 0) mm in the foot frame: half the width away.
            let s = static_stability(&hull, in_foot(origin, yaw, 35.0, 0.0));
            assert!(s.stable, "{what}");
            assert_abs_diff_eq!(s.margin_m, 0.027, epsilon = 1e-9);
            // 40 mm ahead of the centre: 63.5 - 40 = 23.5 mm to the toe.
            let s = static_stability(&hull, in_foot(origin, yaw, 75.0, 0.0));
            assert!(s.stable, "{what}");
            assert_abs_diff_eq!(s.margin_m, 0.0235, epsilon = 1e-9);
            // 10 mm beyond the toe: outside by 10 mm.
            let s = static_stability(&hull, in_foot(origin, yaw, 108.5, 0.0));
            assert!(!s.stable, "{what}");
            assert_abs_diff_eq!(s.margin_m, -0.010, epsilon = 1e-9);
        }
    }

    #[test]
    fn foot_yawed_ninety_degrees_has_hand_computed_ratios() {
        // Yaw 90 deg: the sole's length lies along UKKS y.
        let hull = support_polygon(Some(&foot([0.0, 0.0], 90.0)), None);
        // Foot-frame (75, 0) -> UKKS (0, 75) mm; chord along y is
        // [-28.5, 98.5] mm -> (150 - 70) / 127; along x [-27, 27] -> 0.
        let s = static_stability(&hull, p(0.0, 0.075));
        assert_stability(s, true, Some(0.0), Some(80.0 / 127.0), 0.0235, "yaw 90");
    }

    #[test]
    fn two_yawed_feet() {
        for yaw in [30.0, 90.0, 150.0] {
            let left = foot([-7.7, 40.5], yaw);
            let right = foot([-7.7, -40.5], -yaw);
            let hull = support_polygon(Some(&left), Some(&right));
            let what = format!("feet yawed +/-{yaw} deg");
            assert_strictly_convex_ccw(&hull, &what);
            for c in left.iter().chain(&right) {
                let s = static_stability(&hull, *c);
                assert!(s.stable && s.margin_m >= -BOUNDARY_TOLERANCE_M, "{what}: corner {c:?} {s:?}");
            }
            for v in &hull {
                assert!(left.contains(v) || right.contains(v), "{what}: {v:?}");
                let s = static_stability(&hull, *v);
                assert!(s.stable && s.margin_m.abs() < 1e-12, "{what}: vertex {v:?} {s:?}");
            }
            // Mirror-symmetric feet: a COG on the UKKS x axis inside the hull
            // sits in the middle of the y chord.
            let s = static_stability(&hull, p(0.0, 0.0));
            assert!(s.stable, "{what}: {s:?}");
            assert_abs_diff_eq!(s.stable_y.unwrap(), 0.0, epsilon = 1e-9);
        }
    }

    #[test]
    fn duplicate_and_collinear_points() {
        let sq = [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)];
        // Twice the same foot, plus edge midpoints and the centre.
        let mut pts = sq.to_vec();
        pts.extend(sq);
        pts.extend([p(0.5, 0.0), p(1.0, 0.5), p(0.5, 1.0), p(0.0, 0.5), p(0.5, 0.5)]);
        assert_eq!(convex_hull(&pts), sq.to_vec());
        // The same foot given twice through support_polygon.
        let f = foot([0.0, 0.0], 30.0);
        assert_eq!(support_polygon(Some(&f), Some(&f)).len(), 4);
        // -0.0 and 0.0 are the same point.
        assert_eq!(convex_hull(&[p(0.0, 0.0), p(-0.0, 0.0)]).len(), 1);
    }

    /// Regression: corners of feet yawed by 90 degrees put x = -34.7 mm on
    /// two floats one ulp apart, so the sorted order along the nearly
    /// vertical back edge was not monotone in y, and a tolerance inside the
    /// scan popped the extreme corner (the hull lost 50 mm of the sole).
    #[test]
    fn regression_one_ulp_column_split_keeps_the_extreme_corners() {
        let x0 = -1.0_f64;
        let x1 = f64::from_bits(x0.to_bits() - 1); // one ulp to the right of -1
        let pts = [p(x0, -0.1), p(x0, 0.1), p(x1, -1.0), p(x1, 1.0), p(1.0, -1.0), p(1.0, 1.0)];
        let hull = convex_hull(&pts);
        assert_eq!(hull, vec![p(x1, -1.0), p(1.0, -1.0), p(1.0, 1.0), p(x1, 1.0)]);
        for q in &pts {
            assert!(static_stability(&hull, *q).stable, "{q:?} outside {hull:?}");
        }
    }

    #[test]
    fn degenerate_hulls() {
        assert!(convex_hull(&[]).is_empty());
        assert_eq!(convex_hull(&[p(1.0, 2.0); 5]), vec![p(1.0, 2.0)]);
        // Collinear: the two extremes, in (x, y) order.
        let line = [p(2.0, 2.0), p(0.0, 0.0), p(1.0, 1.0), p(3.0, 3.0), p(1.0, 1.0)];
        assert_eq!(convex_hull(&line), vec![p(0.0, 0.0), p(3.0, 3.0)]);
        let vertical = [p(0.0, 1.0), p(0.0, -1.0), p(0.0, 0.0)];
        assert_eq!(convex_hull(&vertical), vec![p(0.0, -1.0), p(0.0, 1.0)]);
        // Non-finite points are ignored.
        let with_nan = [p(0.0, 0.0), p(f64::NAN, 1.0), p(1.0, 0.0), p(0.0, f64::INFINITY), p(0.0, 1.0)];
        assert_eq!(convex_hull(&with_nan), vec![p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0)]);
    }

    #[test]
    fn degenerate_polygons_are_never_stable() {
        let s = static_stability(&[], p(0.0, 0.0));
        assert!(!s.stable && s.stable_x.is_none() && s.stable_y.is_none());
        assert_eq!(s.margin_m, f64::NEG_INFINITY);
        assert!(support_polygon(None, None).is_empty());

        let s = static_stability(&[p(1.0, 1.0)], p(1.0, 4.0));
        assert_stability(s, false, None, None, -3.0, "one point");

        let seg = [p(0.0, 0.0), p(2.0, 0.0)];
        let s = static_stability(&seg, p(1.0, 0.5));
        assert_stability(s, false, None, None, -0.5, "segment, beside");
        let s = static_stability(&seg, p(1.0, 0.0));
        assert_stability(s, false, None, None, 0.0, "segment, on it");
        // Three collinear vertices passed by hand.
        let s = static_stability(&[p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0)], p(3.0, 0.0));
        assert_stability(s, false, None, None, -1.0, "collinear triple");
    }

    #[test]
    fn clockwise_input_gives_the_same_answer() {
        let mut cw = unit_square();
        cw.reverse();
        let cog = p(0.75, 0.25);
        assert_eq!(static_stability(&cw, cog), static_stability(&unit_square(), cog));
        let out = p(1.5, 0.5);
        assert_eq!(static_stability(&cw, out), static_stability(&unit_square(), out));
    }

    #[test]
    fn non_finite_cog_is_unstable() {
        let s = static_stability(&unit_square(), p(f64::NAN, 0.5));
        assert!(!s.stable && s.stable_x.is_none() && s.margin_m.is_nan());
    }

    /// Seeded property test: random clouds (continuous, and on a small
    /// integer grid for many duplicates and collinear triples).
    #[test]
    fn hull_properties_on_random_clouds() {
        let mut rng = StdRng::seed_from_u64(0x5eed_2007);
        for trial in 0..400 {
            let count = rng.random_range(1..40);
            let grid = trial % 2 == 1;
            let pts: Vec<Point2<f64>> = (0..count)
                .map(|_| {
                    if grid {
                        p(rng.random_range(-3..=3) as f64, rng.random_range(-3..=3) as f64)
                    } else {
                        p(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                    }
                })
                .collect();
            let hull = convex_hull(&pts);
            let what = format!("trial {trial} ({count} points, grid {grid})");
            for v in &hull {
                assert!(pts.contains(v), "{what}: vertex {v:?} is not an input point");
            }
            for i in 0..hull.len() {
                for j in i + 1..hull.len() {
                    assert_ne!(hull[i], hull[j], "{what}: duplicate vertex");
                }
            }
            match hull.len() {
                0 => panic!("{what}: empty hull"),
                1 => assert!(pts.iter().all(|q| *q == hull[0]), "{what}"),
                2 => {
                    for q in &pts {
                        assert!(segment_distance(hull[0], hull[1], *q) < 1e-12, "{what}: {q:?} off the segment hull");
                    }
                }
                _ => {
                    assert_strictly_convex_ccw(&hull, &what);
                    for q in &pts {
                        let s = static_stability(&hull, *q);
                        assert!(s.stable, "{what}: input point {q:?} outside the hull: {s:?}");
                        assert!(s.margin_m >= -1e-12, "{what}: {q:?} margin {}", s.margin_m);
                    }
                }
            }
        }
    }

    /// Seeded property test: the stability fields agree with each other.
    #[test]
    fn stability_fields_are_consistent() {
        let mut rng = StdRng::seed_from_u64(42);
        for trial in 0..300 {
            let pts: Vec<Point2<f64>> =
                (0..8).map(|_| p(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2))).collect();
            let hull = convex_hull(&pts);
            let cog = p(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3));
            let s = static_stability(&hull, cog);
            let what = format!("trial {trial}: {s:?}");
            assert_eq!(s.stable, s.margin_m >= -BOUNDARY_TOLERANCE_M, "{what}");
            if s.stable {
                let (x, y) = (s.stable_x.unwrap(), s.stable_y.unwrap());
                assert!(x.abs() <= 1.0 && y.abs() <= 1.0, "{what}");
            } else {
                // Outside a convex polygon: one axis line misses or is outside.
                let outside = |r: Option<f64>| r.is_none_or(|r| r.abs() > 1.0);
                assert!(outside(s.stable_x) && outside(s.stable_y), "{what}");
            }
            // |margin| is at most the distance to any vertex.
            for v in &hull {
                assert!(s.margin_m.abs() <= (cog - v).norm() + 1e-15, "{what}");
            }
        }
    }
}
