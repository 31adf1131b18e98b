//! The crate's error type.

/// Everything that can go wrong when planning or sampling a gait.
///
/// Each variant names what was wrong and where (the parameter, the index into
/// a vector), so the message alone tells a user what to fix. The enum is
/// `#[non_exhaustive]`: later stages of the planner add variants.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GaitError {
    /// A scalar parameter is out of its allowed range (or not finite).
    #[error("{name} = {value}: expected {expected}")]
    InvalidParameter {
        /// Name of the parameter, with its unit (`step_length_m`).
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// The allowed range, in words (`a finite value >= 0`).
        expected: &'static str,
    },

    /// A gait needs at least one step.
    #[error("steps = 0: expected at least 1 step")]
    ZeroSteps,

    /// More steps than the planner accepts (guards against exhausting memory).
    #[error("steps = {steps}: expected at most {max} steps")]
    TooManySteps {
        /// The number of steps that was asked for.
        steps: u32,
        /// The largest number of steps accepted.
        max: u32,
    },

    /// A phase-time vector has the wrong number of entries.
    #[error("time vector has {len} entries: expected {expected} (4 * steps + 1)")]
    TimeVectorLength {
        /// Number of entries given.
        len: usize,
        /// Number of entries required.
        expected: usize,
    },

    /// A time vector entry is not greater than the one before it.
    #[error(
        "time vector entry {index} = {value_s} s is not greater than the entry before it, {previous_s} s: \
         expected strictly increasing times"
    )]
    TimeVector {
        /// Index of the offending entry (always >= 1).
        index: usize,
        /// The offending entry, in seconds.
        value_s: f64,
        /// The entry before it, in seconds.
        previous_s: f64,
    },

    /// A value in an input vector is NaN or infinite.
    #[error("{what}[{index}] = {value}: expected a finite value")]
    NonFinite {
        /// Which vector (`time vector`, `spline values`, `left support points`).
        what: &'static str,
        /// Index of the offending entry.
        index: usize,
        /// The offending value.
        value: f64,
    },

    /// Too few points to build a curve.
    #[error("{what} got {got} points: expected at least {min}")]
    TooFewPoints {
        /// The curve (`natural cubic spline`, `cubic B-spline`).
        what: &'static str,
        /// Number of points given.
        got: usize,
        /// Minimum number of points.
        min: usize,
    },

    /// Two vectors that must be equally long are not.
    #[error("{what}: {left_name} has {left_len} entries but {right_name} has {right_len}")]
    LengthMismatch {
        /// What was being built.
        what: &'static str,
        /// Name of the first vector.
        left_name: &'static str,
        /// Length of the first vector.
        left_len: usize,
        /// Name of the second vector.
        right_name: &'static str,
        /// Length of the second vector.
        right_len: usize,
    },

    /// A B-spline component that should act as a curve parameter (time) does
    /// not strictly increase over the control points, so it cannot be inverted.
    #[error(
        "B-spline component {component}: control point {index} has {value}, not more than {previous} \
         in the control point before it: expected strictly increasing values to invert it"
    )]
    NotMonotone {
        /// Component index (3 = time for the gait's `[x, y, z, t]` control points).
        component: usize,
        /// Index of the offending control point (always >= 1).
        index: usize,
        /// Its value.
        value: f64,
        /// The value of the control point before it.
        previous: f64,
    },

    /// Sampling would produce more samples than accepted.
    #[error("sampling {duration_s} s every {dt_s} s gives about {count} samples: expected at most {max}")]
    TooManySamples {
        /// Duration of the trajectory, in seconds.
        duration_s: f64,
        /// Requested sample interval, in seconds.
        dt_s: f64,
        /// Approximate number of samples that would result.
        count: f64,
        /// The largest number of samples accepted.
        max: usize,
    },

    /// A name (for example of an interpolation method) that is not known.
    #[error("unknown {what} {value:?}: expected one of {expected}")]
    UnknownName {
        /// What was being parsed (`interpolation`, `support`).
        what: &'static str,
        /// The text that was given.
        value: String,
        /// The accepted names.
        expected: &'static str,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_what_and_where() {
        let e = GaitError::InvalidParameter { name: "step_length_m", value: f64::NAN, expected: "a finite value >= 0" };
        assert_eq!(e.to_string(), "step_length_m = NaN: expected a finite value >= 0");

        let e = GaitError::TimeVector { index: 3, value_s: 1.0, previous_s: 1.5 };
        assert_eq!(
            e.to_string(),
            "time vector entry 3 = 1 s is not greater than the entry before it, 1.5 s: \
             expected strictly increasing times"
        );

        let e = GaitError::TimeVectorLength { len: 8, expected: 9 };
        assert_eq!(e.to_string(), "time vector has 8 entries: expected 9 (4 * steps + 1)");
    }
}
