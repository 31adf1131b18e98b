//! Statically stable gait for the 12-DOF biped of the 2007 thesis
//! (spec sections 5, 6 and 7): support points, their interpolation over
//! time, and the support-polygon stability test.
//!
//! No physics here: the gait's maths on the robot model that [`plan()`] takes
//! (the model crate's kinematics, inverse kinematics and centre of gravity);
//! the sim crate checks the planned gait in physics.
//!
//! # The gait
//!
//! Straight walking with the feet parallel to the ground. Before the first
//! step the body is lowered by d (knees bent). Each step has four phases of
//! (by default) equal duration t / 4:
//!
//! 1. shift the weight sideways by s onto the stance leg (double support),
//! 2. lift the swing leg by h and move the body forward (single support),
//! 3. move the body further forward and put the swing leg down (single support),
//! 4. shift the weight back to the middle (double support).
//!
//! The first step swings the right leg (stance left), the second the left,
//! and so on. The first and the last step are half as long, so the feet
//! start and end side by side. [`GaitParams`] holds h, l, s, d, t and the
//! number of steps; [`support_points`] gives 4 * steps + 1 support points
//! per foot (eqs. 5.3-5.25); [`SupportPoints::support_at`] tells which feet
//! are down at a time.
//!
//! The support points are interpolated per Cartesian component
//! ([`Interpolation`], [`sample`]): not at all, by a natural cubic spline
//! through them (eqs. 3.6-3.13, [`NaturalCubicSpline`]) or by a cubic
//! B-spline approximation with time as a fourth component (eqs. 3.14-3.15,
//! [`BSpline`]), re-sampled here on a uniform time grid.
//!
//! The dynamic prediction beside it ([`zmp`], beyond the thesis): the
//! planned multi-body zero-moment point of every sample ([`planned_zmp`])
//! from the URDF's masses and inertias and the interpolation's analytic
//! accelerations, with the cart-table estimate and the static-to-dynamic gap.
//! A fourth interpolation, the clamped cubic spline
//! ([`Interpolation::CubicClamped`]), starts and ends the feet at rest.
//!
//! Static stability (5.2.3): the centre of gravity projected onto the
//! ground must lie in the support polygon, the convex hull of the contact
//! corners of the feet on the ground ([`support_polygon`], [`convex_hull`]);
//! [`static_stability`] also gives the normalised position of the COG on the
//! chords through it and its signed distance to the boundary.
//!
//! # Properties of the interpolations
//!
//! Measured on the thesis set (h 20 mm, l 30 mm, s 50 mm, d 40 mm, 2 s per
//! step) and pinned by tests; they matter when the gait meets the ground:
//!
//! * **Natural cubic spline**: passes through every support point, so the
//!   feet are exactly at ground height at the phase boundaries, but z rings
//!   between them: a foot that should rest dips up to 3.3 mm below its
//!   ground height (after the last landing) and the stance foot moves up to
//!   0.2 mm vertically during single support. The feet do not start at
//!   rest (the left foot starts at 0.13 m/s sideways): natural end
//!   conditions fix the curvature, not the velocity.
//! * **Cubic B-spline**: never below ground height, but the swing foot
//!   rises only to 2h/3 (13.3 mm) and leaves the ground before the schedule
//!   says: at the start of phase 2 it is already h/6 (3.3 mm) up, and it is
//!   off the ground during phases 1 and 4 of its step (up to 3.7 mm). It
//!   starts and ends with the velocity of the first and last control-polygon
//!   leg, (0, -0.1, 0) m/s for both feet.
//!
//! # Frames and units
//!
//! * SI throughout: metres, seconds, radians. Names of values in other units
//!   say the unit (`step_length_mm`); names without a unit are SI.
//! * **BBKS** (leg base frame, one per leg): origin at the hip (the
//!   intersection of the hip roll and yaw axes), x forward, z up, y to the
//!   robot's left. Foot positions ([`SupportPoints`], [`FootSamples`]) are in
//!   their own leg's BBKS: left foot in the left BBKS, right foot in the
//!   right BBKS. At the zero pose the foot point is (-7.7, -/+9.5, -266.5) mm
//!   ([`ZERO_POSE_FOOT_LEFT`], [`ZERO_POSE_FOOT_RIGHT`]).
//! * **UKKS** (lower-body frame): same orientation, origin midway between
//!   the hips (the left hip at y = +50 mm, the right at -50 mm). The COG and
//!   the support polygon are in UKKS ground-plane coordinates (x, y).
//!
//! # Example
//!
//! ```
//! use biped_gait::{GaitParams, Interpolation, Support, sample, support_points};
//!
//! let params = GaitParams::thesis(); // h 20 mm, l 30 mm, s 50 mm, d 40 mm, t 2 s, 4 steps
//! let support = support_points(&params, None)?;
//! assert_eq!(support.len(), 17);
//! assert_eq!(support.support_at(0.75), Support::Left); // step 1: the right foot swings
//!
//! let samples = sample(&support, Interpolation::Cubic, 0.020)?;
//! assert_eq!(samples.len(), 401); // 8 s every 20 ms
//! assert!(samples.left_vel.is_some());
//! # Ok::<(), biped_gait::GaitError>(())
//! ```

pub mod error;
pub mod interp;
pub mod params;
pub mod placement;
pub mod plan;
pub mod polygon;
pub mod support;
pub mod zmp;

pub use error::GaitError;
pub use interp::{
    BSPLINE_DEGREE, BSpline, FootAccelerations, FootSamples, Interpolation, MAX_SAMPLES, NOTE_BSPLINE, NOTE_CUBIC,
    NOTE_CUBIC_CLAMPED, NOTE_NONE, NaturalCubicSpline, sample,
};
pub use params::{GaitParams, MAX_STEPS, Support};
pub use placement::planned_ukks_origins;
pub use plan::{LegSample, PhaseStats, Plan, PlanConfig, Sample, Violation, ViolationKind, plan};
pub use polygon::{
    BOUNDARY_TOLERANCE_M, COLLINEAR_TOLERANCE, Stability, convex_hull, static_stability, static_stability_of_feet,
    support_polygon,
};
pub use support::{
    LEG_LENGTH, Stance, SupportPoints, ZERO_POSE_FOOT_LEFT, ZERO_POSE_FOOT_RIGHT, support_at, support_points,
    support_points_from,
};
pub use zmp::{ZmpSample, planned_zmp, zmp_stable};
