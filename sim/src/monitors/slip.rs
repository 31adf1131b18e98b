//! Slip: how far a sole slides in one contact episode (an episode survives
//! gaps in contact up to the debounce).

use nalgebra::Vector3;

use crate::report::FootState;

/// One foot's slip in its contact episode (an episode survives gaps up to the
/// debounce).
pub struct SlipTracker {
    last_contact_s: f64,
    /// Sum of the sole centre's horizontal displacements in contact (m).
    pub net: Vector3<f64>,
    /// Sum of the horizontal displacements of the material point under the centre of pressure (m).
    pub path_m: f64,
    /// Peak sliding speed since the last recorded sample (m/s).
    pub peak_since_sample: f64,
}

impl Default for SlipTracker {
    fn default() -> Self {
        Self { last_contact_s: f64::NEG_INFINITY, net: Vector3::zeros(), path_m: 0.0, peak_since_sample: 0.0 }
    }
}

impl SlipTracker {
    /// Starts counting afresh (the walk's start).
    pub fn restart(&mut self) {
        self.net = Vector3::zeros();
        self.path_m = 0.0;
    }

    /// Updates with the foot after the step ending at `t_s` (`before`: after
    /// the previous step) and writes the episode's slip into `now`. Returns the
    /// step's sliding speed (m/s) when the step began and ended in contact:
    /// motion in the air is not slip.
    pub fn update(
        &mut self,
        t_s: f64,
        dt: f64,
        debounce_s: f64,
        before: &FootState,
        now: &mut FootState,
    ) -> Option<f64> {
        if !now.contact {
            return None;
        }
        if t_s - self.last_contact_s > debounce_s + 0.5 * dt {
            self.restart();
        }
        let was_in_contact = (t_s - self.last_contact_s - dt).abs() < 0.5 * dt;
        self.last_contact_s = t_s;
        if !was_in_contact {
            return None;
        }
        let d = now.sole_centre_in_world() - before.sole_centre_in_world();
        self.net += Vector3::new(d.x, d.y, 0.0);
        // The material point now under the centre of pressure, from the foot
        // poses (rapier's body velocities of multibody links are those of the
        // last substep's start).
        let step_m = now.cop_in_world.map_or(0.0, |cop| {
            let was = before.world_from_foot * (now.world_from_foot.inverse() * cop);
            (cop - was).xy().norm()
        });
        self.path_m += step_m;
        self.peak_since_sample = self.peak_since_sample.max(step_m / dt);
        now.slip_m = self.net.norm();
        now.slip_path_m = self.path_m;
        Some(step_m / dt)
    }
}

/// Each sole's slide over the walk and hold (left, right): the largest net
/// slide of a contact episode (m), its largest path (m) and the peak slip
/// speed (m/s). Counted from the walk's start.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Slip {
    /// Largest net horizontal slide of one contact episode (m).
    pub max_slip_m: [f64; 2],
    /// Largest path the centre of pressure slid in one episode (m).
    pub max_path_m: [f64; 2],
    /// Peak slip speed (m/s).
    pub max_speed_m_per_s: [f64; 2],
}

/// Walks the span's feet through the slip trackers: `visit(k, feet, speeds,
/// in_walk, trackers)` for the start state (`k = 0`, no speeds) and then for
/// every state `k` after its step, its feet carrying their slip fields and
/// `speeds` each sole's slip speed in that step (m/s; `None` out of contact).
/// The trackers restart at the walk's start (the settle's last state), before
/// the step out of it.
pub(crate) fn track(
    robot: &biped_model::Robot,
    span: &super::span::Span,
    mut visit: impl FnMut(usize, &[FootState; 2], [Option<f64>; 2], bool, &mut [SlipTracker; 2]),
) {
    let (criteria, dt) = (span.criteria, span.trace.meta.dt_s);
    let settle_end = span.settle_end();
    let mut trackers = [SlipTracker::default(), SlipTracker::default()];
    let mut last = super::span::feet_of(robot, &span.trace.steps[0], criteria);
    if settle_end == Some(0) {
        trackers.iter_mut().for_each(SlipTracker::restart);
    }
    visit(0, &last, [None, None], false, &mut trackers);
    for step in span.steps() {
        let mut feet = super::span::feet_of(robot, step.now, criteria);
        let mut speeds = [None, None];
        for (s, tracker) in trackers.iter_mut().enumerate() {
            speeds[s] = tracker.update(step.t_s, dt, criteria.support_debounce_s, &last[s], &mut feet[s]);
        }
        if settle_end == Some(step.k) {
            // Slip is counted from the start of the walk.
            trackers.iter_mut().for_each(SlipTracker::restart);
        }
        visit(step.k, &feet, speeds, step.in_walk, &mut trackers);
        last = feet;
    }
}

/// The slip verdict of a span: each sole's slide in the walk and hold.
pub fn slip(robot: &biped_model::Robot, span: &super::span::Span) -> Slip {
    let mut out = Slip::default();
    track(robot, span, |_, _, speeds, in_walk, trackers| {
        for s in 0..2 {
            if let (true, Some(speed)) = (in_walk, speeds[s]) {
                out.max_speed_m_per_s[s] = out.max_speed_m_per_s[s].max(speed);
                out.max_slip_m[s] = out.max_slip_m[s].max(trackers[s].net.norm());
                out.max_path_m[s] = out.max_path_m[s].max(trackers[s].path_m);
            }
        }
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::{Isometry3, Point3};

    /// A foot at `x_m` along world x, in contact or not.
    fn foot(x_m: f64, contact: bool) -> FootState {
        let pose = Isometry3::translation(x_m, 0.0, 0.0);
        FootState {
            contact,
            contact_points_in_world: Vec::new(),
            normal_force_n: if contact { 15.0 } else { 0.0 },
            tangential_force_n: 0.0,
            cop_in_world: contact.then(|| Point3::new(x_m, 0.0, 0.0)),
            slip_m: 0.0,
            slip_path_m: 0.0,
            slip_speed_peak_m_per_s: 0.0,
            tilt_rad: 0.0,
            sole_corners_in_world: [(-0.05, -0.03), (0.05, -0.03), (0.05, 0.03), (-0.05, 0.03)]
                .map(|(a, b)| pose * Point3::new(a, b, 0.0)),
            world_from_foot: pose,
        }
    }

    /// Runs a foot sliding 1 mm per ms-step while `contact(k)`, returns the slip at the end.
    fn run(contact: impl Fn(u32) -> bool, steps: u32) -> (f64, f64) {
        let (debounce, dt) = (0.05, 0.001);
        let mut tracker = SlipTracker::default();
        let mut before = foot(0.0, contact(0));
        let mut last = (0.0, 0.0);
        for k in 1..steps {
            let mut now = foot(f64::from(k) * 1e-3, contact(k));
            tracker.update(f64::from(k) * dt, dt, debounce, &before, &mut now);
            if now.contact {
                last = (now.slip_m, now.slip_path_m);
            }
            before = now;
        }
        last
    }

    #[test]
    fn slip_counts_in_contact_and_survives_a_short_gap() {
        // In contact from the first update (k = 1): the steps k = 2..=99 slide, 98 mm.
        let (net, path) = run(|_| true, 100);
        assert_relative_eq!(net, 0.098, epsilon = 1e-9);
        assert_relative_eq!(path, 0.098, epsilon = 1e-9);
        // A 20 ms gap (shorter than the 50 ms debounce) keeps the episode, but
        // motion in the air and the step back down are not slip: k = 2..=39
        // and 61..=99, 38 + 39 mm.
        let (net, _) = run(|k| !(40..60).contains(&k), 100);
        assert_relative_eq!(net, 0.077, epsilon = 1e-9);
        // An 80 ms gap ends it: the new episode counts from the touch-down only (k = 101..=149).
        let (net, _) = run(|k| !(20..100).contains(&k), 150);
        assert_relative_eq!(net, 0.049, epsilon = 1e-9);
    }
}
