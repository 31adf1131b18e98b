//! Support mismatches: a foot whose contact differs from the plan's for longer
//! than the debounce — a planned stance foot off the ground (tipping) or a
//! planned swing foot on it (scuffing) — and, from them, how much of the
//! planned walk the static prediction held, by support phase.

/// A support mismatch episode of one foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mismatch {
    /// When it began (walk time, s).
    pub start_s: f64,
    /// Planned down, actually up (tipping) or the reverse (scuffing).
    pub tipping: bool,
}

/// One foot's support mismatch episodes: open while its contact differs from
/// the plan's, confirmed once longer than the debounce.
#[derive(Default)]
pub struct MismatchTracker {
    open: Option<Mismatch>,
    confirmed: bool,
}

impl MismatchTracker {
    /// Updates with the planned and the actual contact at `t_s`. Returns the
    /// episode that just got confirmed, and the one that just ended with its
    /// duration (if it was confirmed).
    pub fn update(
        &mut self,
        t_s: f64,
        planned_down: bool,
        in_contact: bool,
        debounce_s: f64,
    ) -> (Option<Mismatch>, Option<(Mismatch, f64)>) {
        let now = (planned_down != in_contact).then_some(planned_down);
        match (self.open, now) {
            (Some(m), Some(tipping)) if m.tipping == tipping => {
                if !self.confirmed && t_s - m.start_s > debounce_s {
                    self.confirmed = true;
                    return (Some(m), None);
                }
                (None, None)
            }
            (old, now) => {
                let ended = old.filter(|_| self.confirmed).map(|m| (m, t_s - m.start_s));
                self.open = now.map(|tipping| Mismatch { start_s: t_s, tipping });
                self.confirmed = false;
                (None, ended)
            }
        }
    }

    /// The open episode's duration at the end of the run, if confirmed.
    pub fn finish(&self, t_s: f64) -> Option<(Mismatch, f64)> {
        self.open.filter(|_| self.confirmed).map(|m| (m, t_s - m.start_s))
    }
}

/// The support verdict of a span: where the feet's contact differed from the
/// plan's for longer than the debounce, in the walk and hold.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SupportVerdict {
    /// Each confirmed episode as it was confirmed: its start (walk time, s)
    /// and what it was.
    pub episodes: Vec<(f64, String)>,
    /// The first tipping episode's start (s).
    pub first_tip_s: Option<f64>,
    /// The first scuffing episode's start (s).
    pub first_scuff_s: Option<f64>,
    /// Total time of confirmed tipping (s).
    pub tip_time_s: f64,
    /// Total time of confirmed scuffing (s).
    pub scuff_time_s: f64,
    /// The plan's time in each support phase (double, left, right; s), from
    /// the walk's start to the plan's end.
    pub phase_planned_s: [f64; 3],
    /// Of it, the time the simulated support was the plan's: no foot in a
    /// confirmed mismatch episode, and before any fall or blow-up (s).
    pub phase_held_s: [f64; 3],
}

/// Index of a support phase in [`SupportVerdict::phase_planned_s`].
fn phase_index(s: biped_gait::Support) -> usize {
    match s {
        biped_gait::Support::Both => 0,
        biped_gait::Support::Left => 1,
        biped_gait::Support::Right => 2,
    }
}

impl SupportVerdict {
    fn count(&mut self, m: Mismatch, duration_s: f64) {
        if m.tipping {
            self.tip_time_s += duration_s;
        } else {
            self.scuff_time_s += duration_s;
        }
    }
}

/// Tipping and scuffing episodes against the plan's support schedule
/// (none with a fixed torso: no ground).
pub fn support(plan: &biped_gait::Plan, span: &super::span::Span) -> SupportVerdict {
    use biped_model::Side;
    let mut out = SupportVerdict::default();
    if span.trace.meta.fixed_torso {
        return out;
    }
    let criteria = span.criteria;
    let mut trackers = [MismatchTracker::default(), MismatchTracker::default()];
    // Every confirmed episode as a time interval, for the per-phase account.
    let mut intervals: Vec<(f64, f64)> = Vec::new();
    for step in span.steps().filter(|s| s.in_walk) {
        let support = plan.support_points.support_at(step.t_s);
        let planned = [support.left_down(), support.right_down()];
        for side in Side::BOTH {
            let s = side.index();
            let contact = step.now.feet[s].normal_force_n > criteria.contact_threshold_n;
            let (confirmed, ended) = trackers[s].update(step.t_s, planned[s], contact, criteria.support_debounce_s);
            if let Some(m) = confirmed {
                let (first, what) = if m.tipping {
                    (&mut out.first_tip_s, format!("planned stance foot {side} off the ground (tipping)"))
                } else {
                    (&mut out.first_scuff_s, format!("planned swing foot {side} on the ground (scuffing)"))
                };
                first.get_or_insert(m.start_s);
                out.episodes.push((m.start_s, what));
            }
            if let Some((m, duration_s)) = ended {
                out.count(m, duration_s);
                intervals.push((m.start_s, m.start_s + duration_s));
            }
        }
    }
    let t_stop = span.trace.time_of(span.steps_taken());
    for t in &trackers {
        if let Some((m, duration_s)) = t.finish(t_stop) {
            out.count(m, duration_s);
            intervals.push((m.start_s, m.start_s + duration_s));
        }
    }
    // The planned walk on the trace's step grid: each step (t - dt, t] belongs
    // to the phase the plan has at t, and is held when the run reached it
    // (before a fall or a blow-up) with both feet as planned. The step a
    // mismatch episode began at is not held (its end state is mismatched).
    let dt = span.trace.meta.dt_s;
    let held = |t: f64| !intervals.iter().any(|&(a, b)| t >= a - 0.5 * dt && t < b - 0.5 * dt);
    let n_walk = ((span.t_end_s - span.t0_s) / dt).round() as usize;
    for j in 1..=n_walk {
        let t = span.t0_s + j as f64 * dt;
        out.phase_planned_s[phase_index(plan.support_points.support_at(t))] += dt;
    }
    for step in span.steps().filter(|s| s.in_plan && span.reaches(s.k) && held(s.t_s)) {
        out.phase_held_s[phase_index(plan.support_points.support_at(step.t_s))] += dt;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn mismatches_count_only_beyond_the_debounce() {
        let debounce = 0.05;
        let mut m = MismatchTracker::default();
        // Planned down, lifted for 30 ms: not confirmed, not counted.
        assert_eq!(m.update(0.00, true, false, debounce), (None, None));
        assert_eq!(m.update(0.03, true, false, debounce), (None, None));
        assert_eq!(m.update(0.031, true, true, debounce), (None, None));
        // Lifted for 80 ms: confirmed after 50 ms, counted when it ends.
        m.update(0.10, true, false, debounce);
        let (confirmed, _) = m.update(0.16, true, false, debounce);
        assert_eq!(confirmed, Some(Mismatch { start_s: 0.10, tipping: true }));
        let (_, ended) = m.update(0.18, true, true, debounce);
        let (episode, duration) = ended.unwrap();
        assert!(episode.tipping);
        assert_relative_eq!(duration, 0.08, epsilon = 1e-12);
        // A planned swing foot on the ground is scuffing, still open at the end.
        m.update(0.20, false, true, debounce);
        m.update(0.30, false, true, debounce);
        let (episode, duration) = m.finish(0.40).unwrap();
        assert!(!episode.tipping);
        assert_relative_eq!(duration, 0.20, epsilon = 1e-12);
    }

    #[test]
    fn a_lift_of_40_ms_is_timing_one_of_60_ms_is_tipping() {
        let (debounce, dt) = (0.05, 0.001);
        for (lift_ms, confirmed) in [(40u32, false), (60, true)] {
            let mut m = MismatchTracker::default();
            let mut got = None;
            for k in 0..200u32 {
                let t = f64::from(k) * dt;
                let lifted = (100..100 + lift_ms).contains(&k);
                if let (Some(c), _) = m.update(t, true, !lifted, debounce) {
                    got = Some(c);
                }
            }
            assert_eq!(got.is_some(), confirmed, "a {lift_ms} ms lift");
            if let Some(c) = got {
                assert_relative_eq!(c.start_s, 0.100, epsilon = 1e-12);
                assert!(c.tipping);
            }
        }
    }
}
