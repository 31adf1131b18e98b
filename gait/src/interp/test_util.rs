//! Helpers shared by the interpolation's unit tests: the thesis set's
//! support points, their ground height and both feet's B-splines.

use super::BSpline;
use super::sampling::timed_control;
use crate::support::SupportPoints;
use crate::{GaitParams, support_points};

/// Lowered ground height of the thesis set in BBKS, metres (-266.5 + 40 mm).
pub(super) const Z0: f64 = -0.2265;

pub(super) fn thesis_support() -> SupportPoints {
    support_points(&GaitParams::thesis(), None).unwrap()
}

pub(super) fn thesis_curves() -> (SupportPoints, BSpline<4>, BSpline<4>) {
    let sp = thesis_support();
    let l = BSpline::new(timed_control(&sp.t_s, &sp.left)).unwrap();
    let r = BSpline::new(timed_control(&sp.t_s, &sp.right)).unwrap();
    (sp, l, r)
}
