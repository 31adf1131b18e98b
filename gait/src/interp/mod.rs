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
//!
//! # Where what is
//!
//! | File | What |
//! |---|---|
//! | `mod.rs` | [`Interpolation`] (the method, its names for `Display`, `FromStr` and serde) and the re-exports |
//! | `cubic.rs` | [`NaturalCubicSpline`] (eqs. 3.6-3.13; natural and [clamped](NaturalCubicSpline::clamped) end conditions) |
//! | `bspline.rs` | [`BSpline`] and [`BSPLINE_DEGREE`] (eqs. 3.14-3.15), with [`BSpline::param_for_time`] |
//! | `sampling.rs` | [`sample`] on the uniform time grid: [`FootSamples`], [`FootAccelerations`], the notes ([`NOTE_CUBIC`], ...), [`MAX_SAMPLES`] |
//! | `test_util.rs` | the unit tests' shared helpers (thesis support points, their B-splines, ground height) |

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::GaitError;

mod bspline;
mod cubic;
mod sampling;
#[cfg(test)]
mod test_util;

pub use bspline::{BSPLINE_DEGREE, BSpline};
pub use cubic::NaturalCubicSpline;
pub use sampling::{
    FootAccelerations, FootSamples, MAX_SAMPLES, NOTE_BSPLINE, NOTE_CUBIC, NOTE_CUBIC_CLAMPED, NOTE_NONE, sample,
};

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

#[cfg(test)]
mod tests {
    use super::*;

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
}
