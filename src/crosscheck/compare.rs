//! Two judged runs of one walk, rapier's and MuJoCo's, side by side, and the
//! agreement criteria (stated in `docs/crosscheck.md`, *Agreement, stated before the runs*,
//! before any result was looked at; they are constants here so that the bar
//! cannot move quietly).

use biped_sim::{SimReport, SimRun};

/// Fall times agree within this (s): one eighth of a thesis step (2 s); a
/// fall, from the loss of balance to the 45 deg stop, takes 0.2-0.4 s.
pub const FALL_TIME_WINDOW_S: f64 = 0.25;
/// Distances of completed walks agree within this fraction of the planned distance.
pub const DISTANCE_FRACTION: f64 = 0.10;
/// Each foot's contact agrees on at least this share of the common samples.
pub const CONTACT_SHARE: f64 = 0.90;

/// A quantity in both engines.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Pair<T> {
    /// rapier's value.
    pub rapier: T,
    /// MuJoCo's value.
    pub mujoco: T,
}

fn pair<T>(r: &SimReport, m: &SimReport, f: impl Fn(&SimReport) -> T) -> Pair<T> {
    Pair { rapier: f(r), mujoco: f(m) }
}

/// One agreement criterion, judged.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Criterion {
    /// Its name.
    pub name: &'static str,
    /// The bar, in words.
    pub bar: String,
    /// What the runs gave.
    pub actual: String,
    /// Held; `None` when it does not apply (a fall time when not both fell).
    pub ok: Option<bool>,
}

/// The comparison of two runs of one walk.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Comparison {
    /// The robot fell.
    pub fell: Pair<bool>,
    /// When (walk time, s).
    pub fall_time_s: Pair<Option<f64>>,
    /// Why.
    pub fall_cause: Pair<Option<String>>,
    /// The physics blew up.
    pub numerical_failure: Pair<bool>,
    /// Balance lost (capture point criterion), walk time (s).
    pub balance_lost_s: Pair<Option<f64>>,
    /// Forward travel (mm).
    pub distance_mm: Pair<f64>,
    /// The plan's forward travel (mm).
    pub predicted_distance_mm: f64,
    /// Sideways travel (mm).
    pub lateral_drift_mm: Pair<f64>,
    /// Largest torso tilt (deg).
    pub max_tilt_deg: Pair<f64>,
    /// Largest slip per contact episode, left and right (mm).
    pub max_slip_mm: Pair<[f64; 2]>,
    /// Smallest static margin of the simulated COG (mm).
    pub simulated_min_margin_mm: Pair<Option<f64>>,
    /// First disagreement with the plan (walk time, s).
    pub first_disagreement_s: Pair<Option<f64>>,
    /// What it was.
    pub first_disagreement: Pair<Option<String>>,
    /// The settle: how far the torso sank (mm).
    pub settle_sink_mm: Pair<f64>,
    /// The settle: the lowest sole corner's depth below the ground (mm).
    pub settle_penetration_mm: Pair<f64>,
    /// Largest servo torque (N m).
    pub max_torque_nm: Pair<f64>,
    /// RMS tracking error (deg).
    pub rms_tracking_error_deg: Pair<f64>,
    /// Samples (the plan's times, walk and hold) both runs have.
    pub samples_compared: usize,
    /// Share of those where the engines agree on the left / right foot's contact.
    pub contact_agreement: [f64; 2],
    /// RMS difference of torso roll and pitch over those samples (deg).
    pub rms_roll_pitch_diff_deg: [f64; 2],
    /// Physics steps per wall-clock second, the stepping loop with its measurements.
    pub steps_per_wall_s: Pair<f64>,
    /// The agreement criteria.
    pub criteria: Vec<Criterion>,
    /// Every applicable criterion held.
    pub agree: bool,
}

fn fmt_opt(v: Option<f64>, unit: &str) -> String {
    v.map_or("-".into(), |v| format!("{v:.3} {unit}"))
}

/// Compares two judged runs of the same plan.
pub fn compare(rapier: &SimRun, mujoco: &SimRun) -> Comparison {
    let (r, m) = (&rapier.report, &mujoco.report);
    // Samples at the same times (walk and hold), until the earlier run stops.
    let mut n = 0usize;
    let mut contact_same = [0usize; 2];
    let mut d_roll2 = 0.0;
    let mut d_pitch2 = 0.0;
    for (a, b) in rapier.samples.iter().zip(&mujoco.samples) {
        if (a.t_s - b.t_s).abs() > 1e-9 {
            break;
        }
        if a.phase == biped_sim::Phase::Settle {
            continue;
        }
        n += 1;
        for s in 0..2 {
            contact_same[s] += usize::from(a.feet[s].contact == b.feet[s].contact);
        }
        d_roll2 += (a.torso_rpy_rad[0] - b.torso_rpy_rad[0]).powi(2);
        d_pitch2 += (a.torso_rpy_rad[1] - b.torso_rpy_rad[1]).powi(2);
    }
    let share = |k: usize| if n == 0 { 0.0 } else { k as f64 / n as f64 };
    let rms = |s: f64| if n == 0 { 0.0 } else { (s / n as f64).sqrt().to_degrees() };
    let contact_agreement = [share(contact_same[0]), share(contact_same[1])];

    let mut criteria = Vec::new();
    criteria.push(Criterion {
        name: "same_fell",
        bar: "both fall or both walk, neither blows up".into(),
        actual: format!("rapier fell {}, MuJoCo fell {}", r.fell, m.fell),
        ok: Some(r.fell == m.fell && !r.numerical_failure && !m.numerical_failure),
    });
    let fall_ok = match (r.fall_time_s, m.fall_time_s) {
        (Some(a), Some(b)) => Some((a - b).abs() <= FALL_TIME_WINDOW_S),
        _ => None,
    };
    criteria.push(Criterion {
        name: "fall_time",
        bar: format!("within {FALL_TIME_WINDOW_S} s when both fall"),
        actual: format!("{} vs {}", fmt_opt(r.fall_time_s, "s"), fmt_opt(m.fall_time_s, "s")),
        ok: fall_ok,
    });
    let distance_ok = (r.completed && m.completed)
        .then(|| (r.distance_mm - m.distance_mm).abs() <= DISTANCE_FRACTION * r.predicted_distance_mm.abs());
    criteria.push(Criterion {
        name: "distance",
        bar: format!(
            "within {:.0} % of the planned {:.1} mm when both complete",
            DISTANCE_FRACTION * 100.0,
            r.predicted_distance_mm
        ),
        actual: format!("{:.1} vs {:.1} mm", r.distance_mm, m.distance_mm),
        ok: distance_ok,
    });
    criteria.push(Criterion {
        name: "contact_schedule",
        bar: format!("each foot's contact the same on >= {:.0} % of the common samples", CONTACT_SHARE * 100.0),
        actual: format!(
            "left {:.1} %, right {:.1} % of {n}",
            contact_agreement[0] * 100.0,
            contact_agreement[1] * 100.0
        ),
        ok: Some(n > 0 && contact_agreement.iter().all(|&s| s >= CONTACT_SHARE)),
    });
    let agree = criteria.iter().all(|c| c.ok != Some(false));
    Comparison {
        fell: pair(r, m, |x| x.fell),
        fall_time_s: pair(r, m, |x| x.fall_time_s),
        fall_cause: pair(r, m, |x| x.fall_cause.clone()),
        numerical_failure: pair(r, m, |x| x.numerical_failure),
        balance_lost_s: pair(r, m, |x| x.balance.balance_lost_s),
        distance_mm: pair(r, m, |x| x.distance_mm),
        predicted_distance_mm: r.predicted_distance_mm,
        lateral_drift_mm: pair(r, m, |x| x.lateral_drift_mm),
        max_tilt_deg: pair(r, m, |x| x.max_tilt_deg),
        max_slip_mm: pair(r, m, |x| [x.max_slip_mm.left, x.max_slip_mm.right]),
        simulated_min_margin_mm: pair(r, m, |x| x.simulated_min_margin_mm),
        first_disagreement_s: pair(r, m, |x| x.first_disagreement_s),
        first_disagreement: pair(r, m, |x| x.first_disagreement.clone()),
        settle_sink_mm: pair(r, m, |x| x.settle.sink_mm),
        settle_penetration_mm: pair(r, m, |x| x.settle.penetration_mm),
        max_torque_nm: pair(r, m, |x| x.max_torque_nm),
        rms_tracking_error_deg: pair(r, m, |x| x.rms_tracking_error_deg),
        samples_compared: n,
        contact_agreement,
        rms_roll_pitch_diff_deg: [rms(d_roll2), rms(d_pitch2)],
        steps_per_wall_s: pair(r, m, |x| x.steps_per_wall_s),
        criteria,
        agree,
    }
}

/// The comparison as text, the two engines side by side.
pub fn summary(c: &Comparison) -> String {
    let mut rows: Vec<(String, String, String)> = Vec::new();
    let mut row = |k: &str, a: String, b: String| rows.push((k.to_string(), a, b));
    let yes = |b: bool| if b { "yes".to_string() } else { "no".to_string() };
    let opt = |v: Option<f64>, unit: &str| v.map_or("-".to_string(), |v| format!("{v:.3} {unit}"));
    let opt1 = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.1} mm"));
    row("fell", yes(c.fell.rapier), yes(c.fell.mujoco));
    row("fall time", opt(c.fall_time_s.rapier, "s"), opt(c.fall_time_s.mujoco, "s"));
    row(
        "fall cause",
        c.fall_cause.rapier.clone().unwrap_or("-".into()),
        c.fall_cause.mujoco.clone().unwrap_or("-".into()),
    );
    row("numerical failure", yes(c.numerical_failure.rapier), yes(c.numerical_failure.mujoco));
    row("balance lost", opt(c.balance_lost_s.rapier, "s"), opt(c.balance_lost_s.mujoco, "s"));
    row(
        "distance (planned)",
        format!("{:.1} mm ({:.1})", c.distance_mm.rapier, c.predicted_distance_mm),
        format!("{:.1} mm", c.distance_mm.mujoco),
    );
    row(
        "lateral drift",
        format!("{:.1} mm", c.lateral_drift_mm.rapier),
        format!("{:.1} mm", c.lateral_drift_mm.mujoco),
    );
    row("max torso tilt", format!("{:.2} deg", c.max_tilt_deg.rapier), format!("{:.2} deg", c.max_tilt_deg.mujoco));
    let slip = |s: [f64; 2]| format!("{:.2} / {:.2} mm", s[0], s[1]);
    row("max slip left / right", slip(c.max_slip_mm.rapier), slip(c.max_slip_mm.mujoco));
    row("simulated min margin", opt1(c.simulated_min_margin_mm.rapier), opt1(c.simulated_min_margin_mm.mujoco));
    let dis = |t: Option<f64>, w: &Option<String>| {
        format!("{}{}", opt(t, "s"), w.as_ref().map_or(String::new(), |w| format!(" ({w})")))
    };
    row(
        "first disagreement",
        dis(c.first_disagreement_s.rapier, &c.first_disagreement.rapier),
        dis(c.first_disagreement_s.mujoco, &c.first_disagreement.mujoco),
    );
    row(
        "settle sink / penetration",
        format!("{:.2} / {:.2} mm", c.settle_sink_mm.rapier, c.settle_penetration_mm.rapier),
        format!("{:.2} / {:.2} mm", c.settle_sink_mm.mujoco, c.settle_penetration_mm.mujoco),
    );
    row("max servo torque", format!("{:.2} N m", c.max_torque_nm.rapier), format!("{:.2} N m", c.max_torque_nm.mujoco));
    row(
        "rms tracking error",
        format!("{:.2} deg", c.rms_tracking_error_deg.rapier),
        format!("{:.2} deg", c.rms_tracking_error_deg.mujoco),
    );
    row(
        "steps per wall second",
        format!("{:.0}", c.steps_per_wall_s.rapier),
        format!("{:.0}", c.steps_per_wall_s.mujoco),
    );
    let mut s = format!("  {:<26} {:<34} {}\n", "", "rapier", "MuJoCo");
    for (k, a, b) in &rows {
        s += &format!("  {k:<26} {a:<34} {b}\n");
    }
    s += &format!(
        "\n  over {} common samples: contact agrees left {:.1} %, right {:.1} %; torso roll / pitch differ by {:.2} / {:.2} deg RMS\n",
        c.samples_compared,
        c.contact_agreement[0] * 100.0,
        c.contact_agreement[1] * 100.0,
        c.rms_roll_pitch_diff_deg[0],
        c.rms_roll_pitch_diff_deg[1]
    );
    s += "\n  agreement (criteria stated in docs/crosscheck.md before the runs):\n";
    for k in &c.criteria {
        let mark = match k.ok {
            Some(true) => "ok  ",
            Some(false) => "FAIL",
            None => "--  ",
        };
        s += &format!("    {mark} {:<18} {:<58} {}\n", k.name, k.bar, k.actual);
    }
    s += &format!("  engines {}\n", if c.agree { "AGREE" } else { "DISAGREE" });
    s
}
