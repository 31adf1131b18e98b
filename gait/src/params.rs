//! Gait parameters (spec section 6) and the support state of the feet.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::GaitError;
#[cfg(doc)]
use crate::support::LEG_LENGTH;

/// Largest number of steps [`GaitParams::validate`] accepts.
///
/// Not a limit of the method: it keeps a typo in a configuration file from
/// allocating gigabytes of support points (4 * steps + 1 per foot).
pub const MAX_STEPS: u32 = 100_000;

/// The five parameters of the thesis gait (section 5.3) plus the number of steps.
///
/// All lengths in metres, the duration in seconds. The thesis's names:
/// h = `step_height_m`, l = `step_length_m`, s = `lateral_shift_m`,
/// d = `lowering_m`, t = `step_duration_s`.
///
/// ```
/// use biped_gait::GaitParams;
/// let p = GaitParams::thesis();
/// assert!(p.validate().is_ok());
/// assert_eq!(p.steps, 4);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaitParams {
    /// h: how far the swing foot is lifted, metres.
    pub step_height_m: f64,
    /// l: distance between the feet (along x) at the end of a middle step,
    /// metres. The swing foot moves 2 l relative to the stance foot in a
    /// middle step and l in the first and the last step.
    pub step_length_m: f64,
    /// s: sideways weight shift onto the stance leg, metres.
    pub lateral_shift_m: f64,
    /// d: how far the body is lowered (knees bent) before the first step, metres.
    pub lowering_m: f64,
    /// t: duration of one step (four phases), seconds.
    pub step_duration_s: f64,
    /// Number of steps (the first step swings the right leg).
    pub steps: u32,
}

impl GaitParams {
    /// The thesis's reference set (spec section 9): h = 20 mm, l = 30 mm,
    /// s = 50 mm, d = 40 mm, t = 2 s, 4 steps.
    pub fn thesis() -> Self {
        Self {
            step_height_m: 0.020,
            step_length_m: 0.030,
            lateral_shift_m: 0.050,
            lowering_m: 0.040,
            step_duration_s: 2.0,
            steps: 4,
        }
    }

    /// Checks every parameter on its own: all finite and >= 0,
    /// `step_duration_s > 0`, `1 <= steps <= MAX_STEPS`. That `lowering_m` stays
    /// below the leg length, so that the lean factor s / (leg length - d) of
    /// section 6 stays finite, depends on the robot: [`crate::support_points_from`]
    /// checks it against the robot's [`crate::Stance`] (the thesis robot's
    /// [`LEG_LENGTH`], 266.5 mm, in [`crate::support_points`]).
    ///
    /// The first violation found is returned; its message names the
    /// parameter, the value and the allowed range.
    pub fn validate(&self) -> Result<(), GaitError> {
        let non_negative = [
            ("step_height_m", self.step_height_m),
            ("step_length_m", self.step_length_m),
            ("lateral_shift_m", self.lateral_shift_m),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(GaitError::InvalidParameter { name, value, expected: "a finite value >= 0" });
            }
        }
        if !(self.lowering_m.is_finite() && self.lowering_m >= 0.0) {
            return Err(GaitError::InvalidParameter {
                name: "lowering_m",
                value: self.lowering_m,
                expected: "a finite value >= 0 (and below the robot's leg length)",
            });
        }
        if !(self.step_duration_s.is_finite() && self.step_duration_s > 0.0) {
            return Err(GaitError::InvalidParameter {
                name: "step_duration_s",
                value: self.step_duration_s,
                expected: "a finite value > 0",
            });
        }
        if self.steps == 0 {
            return Err(GaitError::ZeroSteps);
        }
        if self.steps > MAX_STEPS {
            return Err(GaitError::TooManySteps { steps: self.steps, max: MAX_STEPS });
        }
        Ok(())
    }

    /// Number of support points per foot, 4 * steps + 1.
    pub fn support_point_count(&self) -> usize {
        4 * self.steps as usize + 1
    }
}

/// Which feet carry the robot.
///
/// Serialised in lower case (`"both"`, `"left"`, `"right"`); `Display` and
/// `FromStr` use the same words.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Support {
    /// Double support: both feet on the ground.
    Both,
    /// Single support on the left foot (the right foot swings).
    Left,
    /// Single support on the right foot (the left foot swings).
    Right,
}

impl Support {
    /// Whether the left foot is on the ground.
    pub fn left_down(self) -> bool {
        matches!(self, Support::Both | Support::Left)
    }

    /// Whether the right foot is on the ground.
    pub fn right_down(self) -> bool {
        matches!(self, Support::Both | Support::Right)
    }

    /// The lower-case name used by `Display`, `FromStr` and serde.
    pub fn as_str(self) -> &'static str {
        match self {
            Support::Both => "both",
            Support::Left => "left",
            Support::Right => "right",
        }
    }
}

impl fmt::Display for Support {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Support {
    type Err = GaitError;

    /// Parses `both`, `left` or `right` (ASCII case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "both" => Ok(Support::Both),
            "left" => Ok(Support::Left),
            "right" => Ok(Support::Right),
            _ => Err(GaitError::UnknownName { what: "support", value: s.to_owned(), expected: "both, left, right" }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_set_is_valid_and_in_si_units() {
        let p = GaitParams::thesis();
        assert_eq!(p.validate(), Ok(()));
        assert_eq!(p.step_height_m, 0.020);
        assert_eq!(p.step_length_m, 0.030);
        assert_eq!(p.lateral_shift_m, 0.050);
        assert_eq!(p.lowering_m, 0.040);
        assert_eq!(p.step_duration_s, 2.0);
        assert_eq!(p.support_point_count(), 17);
    }

    fn invalid_name(p: &GaitParams) -> &'static str {
        match p.validate() {
            Err(GaitError::InvalidParameter { name, .. }) => name,
            other => panic!("expected InvalidParameter, got {other:?}"),
        }
    }

    #[test]
    fn each_length_must_be_finite_and_non_negative() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e-9] {
            let mut p = GaitParams::thesis();
            p.step_height_m = bad;
            assert_eq!(invalid_name(&p), "step_height_m", "h = {bad}");
            let mut p = GaitParams::thesis();
            p.step_length_m = bad;
            assert_eq!(invalid_name(&p), "step_length_m", "l = {bad}");
            let mut p = GaitParams::thesis();
            p.lateral_shift_m = bad;
            assert_eq!(invalid_name(&p), "lateral_shift_m", "s = {bad}");
            let mut p = GaitParams::thesis();
            p.lowering_m = bad;
            assert_eq!(invalid_name(&p), "lowering_m", "d = {bad}");
            let mut p = GaitParams::thesis();
            p.step_duration_s = bad;
            assert_eq!(invalid_name(&p), "step_duration_s", "t = {bad}");
        }
    }

    #[test]
    fn zero_values_are_allowed_except_duration_and_steps() {
        let p = GaitParams {
            step_height_m: 0.0,
            step_length_m: 0.0,
            lateral_shift_m: 0.0,
            lowering_m: 0.0,
            step_duration_s: 1.0,
            steps: 1,
        };
        assert_eq!(p.validate(), Ok(()));

        let mut p = GaitParams::thesis();
        p.step_duration_s = 0.0;
        assert_eq!(invalid_name(&p), "step_duration_s");

        let mut p = GaitParams::thesis();
        p.steps = 0;
        assert_eq!(p.validate(), Err(GaitError::ZeroSteps));

        let mut p = GaitParams::thesis();
        p.steps = MAX_STEPS + 1;
        assert_eq!(p.validate(), Err(GaitError::TooManySteps { steps: MAX_STEPS + 1, max: MAX_STEPS }));
    }

    #[test]
    fn lowering_must_stay_below_the_robots_leg_length() {
        use crate::{Stance, support_points, support_points_from};
        // The thesis robot's leg: 266.5 mm (eq. 5.3's stance height).
        let mut p = GaitParams::thesis();
        p.lowering_m = 0.2665;
        let err = support_points(&p, None).unwrap_err();
        assert!(err.to_string().starts_with("lowering_m = 0.2665: expected below the robot's leg length"), "{err}");
        p.lowering_m = 0.2664;
        assert!(support_points(&p, None).is_ok());
        // A robot with longer legs (Wolfgang-OP's 430 mm) may lower further.
        let tall = Stance { leg_length_m: 0.430, ..Stance::THESIS };
        p.lowering_m = 0.300;
        assert_eq!(p.validate(), Ok(()));
        assert!(support_points_from(&p, None, &tall).is_ok());
        p.lowering_m = 0.430;
        assert!(support_points_from(&p, None, &tall).is_err());
    }

    #[test]
    fn error_message_names_parameter_value_and_range() {
        let mut p = GaitParams::thesis();
        p.step_length_m = f64::NAN;
        assert_eq!(p.validate().unwrap_err().to_string(), "step_length_m = NaN: expected a finite value >= 0");
    }

    #[test]
    fn serde_uses_field_names_and_lower_case_support() {
        let p = GaitParams::thesis();
        let json = serde_json::to_string(&p).unwrap();
        assert_eq!(
            json,
            r#"{"step_height_m":0.02,"step_length_m":0.03,"lateral_shift_m":0.05,"lowering_m":0.04,"step_duration_s":2.0,"steps":4}"#
        );
        assert_eq!(serde_json::from_str::<GaitParams>(&json).unwrap(), p);
        assert_eq!(serde_json::to_string(&Support::Right).unwrap(), r#""right""#);
        assert_eq!(serde_json::from_str::<Support>(r#""both""#).unwrap(), Support::Both);
    }

    #[test]
    fn support_names_round_trip() {
        for s in [Support::Both, Support::Left, Support::Right] {
            assert_eq!(s.to_string().parse::<Support>(), Ok(s));
        }
        assert_eq!(Support::Left.to_string(), "left");
        assert_eq!("BOTH".parse::<Support>(), Ok(Support::Both));
        assert!(matches!("middle".parse::<Support>(), Err(GaitError::UnknownName { what: "support", .. })));
        assert!(Support::Both.left_down() && Support::Both.right_down());
        assert!(Support::Left.left_down() && !Support::Left.right_down());
        assert!(!Support::Right.left_down() && Support::Right.right_down());
    }
}
