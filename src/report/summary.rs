//! The human-readable summaries of a plan and of a simulated walk, from one source.
//!
//! Each result is a list of [`Section`]s of labelled rows ([`plan_sections`],
//! [`sim_sections`]), rendered two ways:
//!
//! * [`text`]: what `biped plan` and `biped simulate` print on the terminal;
//! * [`markdown`]: the recordings' `info/scenario` document (`crate::record`).
//!
//! So a figure added to a summary appears in both, with the same label, units and
//! digits. The machine-readable forms are the same structs serialised: `plan.json`
//! ([`super::plan::summary_json`]) and `report.json` ([`super::sim::report_json`], the
//! sim crate's `SimReport` with the scenario and the expectations), and the
//! per-sample `plan.csv` and `sim.csv`.
//!
//! Units: millimetres and degrees, as the labels say; times in seconds.

use super::plan::{ViolationInterval, violation_intervals};
use crate::scenario::expect::Check;
use biped_gait::{Plan, ZmpSample};
use biped_sim::{ServoModel, SimReport};
use std::fmt::Write as _;

/// One labelled value.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// What it is, with its unit where the value has none.
    pub label: &'static str,
    /// The value, formatted.
    pub value: String,
    /// A verdict: bold in markdown.
    pub verdict: bool,
    /// A machine timing (wall time): on the terminal only, so that the same run
    /// gives the same recording.
    pub timing: bool,
}

/// A part of a summary.
#[derive(Debug, Clone, PartialEq)]
pub enum Section {
    /// Label-value rows.
    Fields {
        /// The heading.
        heading: &'static str,
        /// The rows.
        rows: Vec<Field>,
    },
    /// A table.
    Table {
        /// The heading.
        heading: &'static str,
        /// Column names.
        columns: Vec<&'static str>,
        /// Rows, one cell per column.
        rows: Vec<Vec<String>>,
    },
    /// A list (the violations).
    List {
        /// The heading.
        heading: String,
        /// The items.
        items: Vec<String>,
        /// What to say when there are none.
        empty: &'static str,
        /// At most this many items on the terminal, then where the rest are.
        text_limit: usize,
        /// Where the whole list is (`plan.json`).
        whole_in: &'static str,
    },
}

fn field(label: &'static str, value: impl Into<String>) -> Field {
    Field { label, value: value.into(), verdict: false, timing: false }
}

fn verdict(label: &'static str, value: impl Into<String>) -> Field {
    Field { label, value: value.into(), verdict: true, timing: false }
}

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

fn opt_s(t: Option<f64>) -> String {
    t.map_or("-".to_string(), |t| format!("{t:.3} s"))
}

fn range(r: Option<(f64, f64)>, scale: f64, digits: usize) -> String {
    r.map_or("-".to_string(), |(a, b)| format!("{:.digits$} .. {:.digits$}", a * scale, b * scale))
}

/// One violation interval as a line: "0.20..0.40 s: joint_range, left leg, l_knee (11 samples, worst 3.1) ...".
pub fn violation_line(iv: &ViolationInterval) -> String {
    format!(
        "{:.2}..{:.2} s: {}{}{} ({} samples, worst {}) {}",
        iv.t_start_s,
        iv.t_end_s,
        iv.kind,
        iv.leg.map(|s| format!(", {s} leg")).unwrap_or_default(),
        iv.joint.as_ref().map(|j| format!(", {j}")).unwrap_or_default(),
        iv.samples,
        iv.worst.map_or("-".to_string(), |w| format!("{w:.1}")),
        iv.detail
    )
}

/// The plan's verdicts, its stability per support phase and its violations.
/// `zmp`: the planned ZMP, when the plan has accelerations (an interpolated plan).
pub fn plan_sections(plan: &Plan, zmp: Option<&[ZmpSample]>) -> Vec<Section> {
    let t_end = plan.samples.last().map_or(0.0, |s| s.t_s);
    let mut rows = vec![
        field("samples", format!("{} over {t_end:.3} s; {}", plan.samples.len(), plan.sampling_note)),
        verdict("IK solved everywhere", yes(plan.ik_ok())),
        verdict("joints inside their range", yes(plan.limits_ok())),
        verdict(
            "statically stable",
            format!("{} (min margin {:.2} mm)", yes(plan.statically_stable()), plan.min_margin_m() * 1e3),
        ),
    ];
    rows.push(match zmp {
        Some(z) => verdict(
            "planned ZMP in the polygon",
            format!(
                "{} (min margin {:.2} mm, |zmp - cog| up to {:.2} mm)",
                yes(biped_gait::zmp_stable(z)),
                biped_gait::zmp::min_zmp_margin_m(z) * 1e3,
                z.iter().map(|z| z.gap_m).fold(0.0, f64::max) * 1e3
            ),
        ),
        None => field("planned ZMP in the polygon", "- (no interpolation, no accelerations)"),
    });
    let phases = plan
        .phase_stats()
        .into_iter()
        .map(|st| {
            vec![
                st.support.to_string(),
                st.samples.to_string(),
                range(st.stable_x, 1.0, 3),
                range(st.stable_y, 1.0, 3),
                range(st.margin_m, 1e3, 2),
            ]
        })
        .collect();
    let intervals = violation_intervals(plan);
    vec![
        Section::Fields { heading: "Plan", rows },
        Section::Table {
            heading: "Stability by support phase",
            columns: vec!["support", "samples", "stable_x min..max", "stable_y min..max", "margin [mm] min..max"],
            rows: phases,
        },
        Section::List {
            heading: format!("Violations ({} samples, {} intervals)", plan.violations.len(), intervals.len()),
            items: intervals.iter().map(violation_line).collect(),
            empty: "none",
            text_limit: 12,
            whole_in: "plan.json",
        },
    ]
}

/// The actuator configuration in one line.
pub fn servo_line(model: &ServoModel) -> String {
    match model {
        ServoModel::Ideal(g) => format!(
            "ideal PD: {} N m/rad, {} N m s/rad on the tracking error, velocity fed forward",
            g.kp_nm_per_rad, g.kd_nm_s_per_rad
        ),
        ServoModel::Dx117 { servos, command_period_s, latency_s } => {
            let s = &servos[0];
            let tail = format!(
                "goals every {}, latency {} ms",
                command_period_s.map_or("plan sample".to_string(), |p| format!("{} ms", p * 1e3)),
                latency_s * 1e3
            );
            if servos.iter().all(|x| x == s) {
                return format!("{}; {tail}", one_servo(s, " x12"));
            }
            // Per joint group (hips 0-2, knee 3, ankles 4-5 of each leg, both
            // legs alike), groups with the same servo named together.
            let mut groups: Vec<(Vec<&str>, &biped_sim::servo::Dx117)> = Vec::new();
            for (name, k) in [("hips", 0), ("knees", 3), ("ankles", 4)] {
                match groups.iter_mut().find(|(_, s)| **s == servos[k]) {
                    Some((names, _)) => names.push(name),
                    None => groups.push((vec![name], &servos[k])),
                }
            }
            let text: Vec<String> =
                groups.iter().map(|(names, s)| format!("{}: {}", names.join(", "), one_servo(s, ""))).collect();
            // A group whose joints differ (a perturbed robot's servos are
            // drawn one by one) is shown by its left leg's first joint: say so.
            let members: [&[usize]; 3] = [&[0, 1, 2, 6, 7, 8], &[3, 9], &[4, 5, 10, 11]];
            let mixed: Vec<&str> = ["hips", "knees", "ankles"]
                .into_iter()
                .zip(members)
                .filter(|(_, m)| m.iter().any(|&j| servos[j] != servos[m[0]]))
                .map(|(name, _)| name)
                .collect();
            let note = if mixed.is_empty() {
                String::new()
            } else {
                format!(" (the {} differ joint to joint: each group's left-leg first joint shown)", mixed.join(", "))
            };
            format!("{}{note}; {tail}", text.join("; "))
        }
    }
}

/// One servo's type, supply, position loop, limit and mechanics; `count` after the type.
fn one_servo(s: &biped_sim::servo::Dx117, count: &str) -> String {
    use biped_sim::servo::ServoSeries;
    let c = &s.control;
    let mechanics = format!(
        "backlash {:.2} deg, armature {} kg m^2, friction {} N m",
        s.backlash_rad.to_degrees(),
        (s.armature_kg_m2 * 1e4).round() / 1e4,
        (s.coulomb_friction_nm * 1e4).round() / 1e4,
    );
    let label = s.kind.label();
    match (s.kind.series(), s.p_gain) {
        (ServoSeries::X, Some(p)) => format!(
            "{label}{count} at {} V: P gain {p}, PWM limit {}, {mechanics}",
            s.supply_v,
            s.pwm_limit.unwrap_or(biped_sim::servo::X_PWM_FULL)
        ),
        (_, Some(p)) => {
            format!("{label}{count} at {} V: P gain {p}, limit {}, {mechanics}", s.supply_v, c.torque_limit)
        }
        (_, None) => {
            // The firmware uses the slope register in bins (2, 4, ..., 128): say so
            // where the register is not a bin's own value.
            let slope = |r: u8| {
                let bin = biped_sim::servo::slope_bin(r);
                if bin == r { r.to_string() } else { format!("{r} (acts as {bin})") }
            };
            format!(
                "{label}{count} at {} V: slope {}/{}, margin {}/{}, punch {}, limit {}, {mechanics}",
                s.supply_v,
                slope(c.cw_slope),
                slope(c.ccw_slope),
                c.cw_margin,
                c.ccw_margin,
                c.punch,
                c.torque_limit,
            )
        }
    }
}

/// The simulation's verdicts and measurements, and the scenario's expectations
/// (`checks`; no section when there are none).
pub fn sim_sections(r: &SimReport, checks: &[Check]) -> Vec<Section> {
    let rows = vec![
        verdict(
            "statically stable (plan)",
            format!("{} (min margin {:.1} mm)", yes(r.predicted_statically_stable), r.predicted_min_margin_mm),
        ),
        verdict("prediction held", yes(r.prediction_held)),
        field("support as planned", held_share_line(r.prediction_held_share.as_ref())),
        verdict("fell", format!("{}{}", yes(r.fell), r.fall_time_s.map_or(String::new(), |t| format!(" at {t:.3} s")))),
        field("fall cause", r.fall_cause.clone().unwrap_or_else(|| "-".into())),
        verdict(
            "numerical failure",
            format!(
                "{}{}",
                yes(r.numerical_failure),
                r.numerical_failure_message.as_ref().map_or(String::new(), |m| format!(" ({m})"))
            ),
        ),
        field(
            "first disagreement",
            format!(
                "{}{}",
                opt_s(r.first_disagreement_s),
                r.first_disagreement.as_ref().map_or(String::new(), |d| format!(" ({d})"))
            ),
        ),
        field("first tipping / scuffing", format!("{} / {}", opt_s(r.first_tip_s), opt_s(r.first_scuff_s))),
        field("tipping / scuffing time", format!("{:.2} s / {:.2} s", r.tip_time_s, r.scuff_time_s)),
        field("distance walked", format!("{:.1} mm (planned {:.1} mm)", r.distance_mm, r.predicted_distance_mm)),
        field("lateral drift / yaw drift", format!("{:.1} mm / {:.2} deg", r.lateral_drift_mm, r.yaw_drift_deg)),
        field("max torso tilt", format!("{:.2} deg", r.max_tilt_deg)),
        field("max slip left / right", format!("{:.2} / {:.2} mm", r.max_slip_mm.left, r.max_slip_mm.right)),
        field(
            "min margin planned / simulated",
            format!(
                "{:.1} mm / {}",
                r.predicted_min_margin_mm,
                r.simulated_min_margin_mm.map_or("-".into(), |m| format!("{m:.1} mm"))
            ),
        ),
        field("max COG error / CoP offset", format!("{:.1} mm / {:.1} mm", r.max_cog_error_mm, r.max_cop_offset_mm)),
        field("servo", servo_line(&r.servo)),
        field(
            "tracking error max / rms",
            format!("{:.2} / {:.2} deg", r.max_tracking_error_deg, r.rms_tracking_error_deg),
        ),
        field(
            "torque saturation",
            format!("{:.1} % of joint-steps (max {:.2} N m)", r.torque_saturation_ratio * 100.0, r.max_torque_nm),
        ),
        field(
            "settle",
            format!(
                "{:.2} s: sank {:.2} mm, tilt {:.2} deg, both feet down: {}",
                r.settle.settle_s,
                r.settle.sink_mm,
                r.settle.tilt_deg,
                yes(r.settle.both_feet_down)
            ),
        ),
        field(
            "physics",
            format!(
                "dt {} ms, {} solver iterations, {} steps, {:.3} s simulated",
                r.dt_s * 1e3,
                r.solver_iterations,
                r.steps,
                r.sim_time_s
            ),
        ),
        field("mass simulated / planned", format!("{:.3} kg / {:.3} kg", r.mass_kg, r.plan_mass_kg)),
        Field {
            timing: true,
            ..field("speed", format!("{:.2} s wall ({:.1}x real time)", r.wall_time_s, r.realtime_factor))
        },
    ];
    let mut out = vec![Section::Fields { heading: "Simulation", rows }];
    if !checks.is_empty() {
        out.push(Section::Table {
            heading: "Expectations",
            columns: vec!["", "key", "expected", "got"],
            rows: checks
                .iter()
                .map(|c| {
                    let mark = match c.ok {
                        Some(true) => "ok",
                        Some(false) => "FAIL",
                        None => "--",
                    };
                    vec![mark.to_string(), c.key.to_string(), c.expected.clone(), c.actual.clone()]
                })
                .collect(),
        });
    }
    out
}

/// The sections as terminal text: each heading, then its rows indented.
pub fn text(sections: &[Section]) -> String {
    let mut s = String::new();
    for sec in sections {
        match sec {
            Section::Fields { heading, rows } => {
                let _ = writeln!(s, "\n  {}:", heading.to_lowercase());
                let w = rows.iter().map(|f| f.label.chars().count()).max().unwrap_or(0);
                for f in rows {
                    let _ = writeln!(s, "    {:<w$}  {}", f.label, f.value);
                }
            }
            Section::Table { heading, columns, rows } => {
                let _ = writeln!(s, "\n  {}:", heading.to_lowercase());
                let widths: Vec<usize> = (0..columns.len())
                    .map(|k| {
                        rows.iter().map(|r| r[k].chars().count()).chain([columns[k].chars().count()]).max().unwrap_or(0)
                    })
                    .collect();
                let line = |cells: &[&str]| {
                    let mut l = String::from("  ");
                    for (c, w) in cells.iter().zip(&widths) {
                        let _ = write!(l, "  {c:<w$}");
                    }
                    l.trim_end().to_string()
                };
                let _ = writeln!(s, "{}", line(columns));
                for r in rows {
                    let _ = writeln!(s, "{}", line(&r.iter().map(String::as_str).collect::<Vec<_>>()));
                }
            }
            Section::List { heading, items, empty, text_limit, whole_in } => {
                let _ = write!(s, "\n  {}:", heading.to_lowercase());
                if items.is_empty() {
                    let _ = writeln!(s, " {empty}");
                    continue;
                }
                s.push('\n');
                for item in items.iter().take(*text_limit) {
                    let _ = writeln!(s, "    {item}");
                }
                if items.len() > *text_limit {
                    let _ = writeln!(s, "    ... {} more in {whole_in}", items.len() - text_limit);
                }
            }
        }
    }
    s
}

/// A markdown table cell: `|` escaped, newlines as spaces.
fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// The sections as markdown: a `##` heading each; fields and tables as tables
/// (verdicts bold, no machine timings), lists as bullets (all items).
pub fn markdown(sections: &[Section]) -> String {
    let mut md = String::new();
    for sec in sections {
        match sec {
            Section::Fields { heading, rows } => {
                let _ = writeln!(md, "\n## {heading}\n\n| | |\n|---|---|");
                for f in rows.iter().filter(|f| !f.timing) {
                    let v = cell(&f.value);
                    let v = if f.verdict { format!("**{v}**") } else { v };
                    let _ = writeln!(md, "| {} | {v} |", cell(f.label));
                }
            }
            Section::Table { heading, columns, rows } => {
                let _ = writeln!(md, "\n## {heading}\n");
                let _ = writeln!(md, "| {} |", columns.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | "));
                let _ = writeln!(md, "|{}", "---|".repeat(columns.len()));
                for r in rows {
                    let _ = writeln!(md, "| {} |", r.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | "));
                }
            }
            Section::List { heading, items, empty, .. } => {
                let _ = writeln!(md, "\n## {heading}\n");
                if items.is_empty() {
                    let mut e = empty.to_string();
                    if let Some(first) = e.get_mut(..1) {
                        first.make_ascii_uppercase();
                    }
                    let _ = writeln!(md, "{e}.");
                }
                for item in items {
                    let _ = writeln!(md, "* {item}");
                }
            }
        }
    }
    md
}

/// The share of the walk the static prediction held, and per phase:
/// "62 % of the walk: double support 80 %, left 41 %, right 45 %".
fn held_share_line(share: Option<&biped_sim::HeldShare>) -> String {
    let Some(h) = share else { return "- (no ground: fixed torso)".into() };
    let pct = |p: &biped_sim::PhaseHeld| {
        if p.planned_s > 0.0 { format!("{:.0} %", 100.0 * p.held_s / p.planned_s) } else { "-".into() }
    };
    format!(
        "{:.0} % of the walk: double support {}, left {}, right {}",
        100.0 * h.fraction,
        pct(&h.double_support),
        pct(&h.left_support),
        pct(&h.right_support)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<Section> {
        vec![
            Section::Fields {
                heading: "Plan",
                rows: vec![
                    field("samples", "3 over 0.040 s"),
                    verdict("IK solved everywhere", "yes"),
                    Field { timing: true, ..field("speed", "0.5 s wall") },
                ],
            },
            Section::Table {
                heading: "Stability by support phase",
                columns: vec!["support", "margin [mm] min..max"],
                rows: vec![vec!["double".into(), "1.00 .. 2.00".into()], vec!["left".into(), "a|b".into()]],
            },
            Section::List {
                heading: "Violations (0 samples, 0 intervals)".into(),
                items: vec![],
                empty: "none",
                text_limit: 12,
                whole_in: "plan.json",
            },
        ]
    }

    #[test]
    fn text_and_markdown_carry_the_same_rows() {
        let (t, md) = (text(&sample()), markdown(&sample()));
        for want in ["samples", "3 over 0.040 s", "IK solved everywhere", "double", "1.00 .. 2.00", "support"] {
            assert!(t.contains(want) && md.contains(want), "`{want}` missing:\n{t}\n{md}");
        }
        assert!(md.contains("| IK solved everywhere | **yes** |"), "{md}");
        assert!(t.contains("0.5 s wall") && !md.contains("wall"), "timings on the terminal only: {md}");
        assert!(md.contains("a\\|b"), "a cell's | is escaped: {md}");
        assert!(t.contains("violations (0 samples, 0 intervals): none"), "{t}");
        assert!(md.contains("## Violations (0 samples, 0 intervals)\n\nNone."), "{md}");
    }

    #[test]
    fn a_long_list_is_cut_on_the_terminal_only() {
        let s = vec![Section::List {
            heading: "Violations".into(),
            items: (0..15).map(|i| format!("item {i}")).collect(),
            empty: "none",
            text_limit: 12,
            whole_in: "plan.json",
        }];
        let t = text(&s);
        assert!(t.contains("item 11") && !t.contains("item 12") && t.contains("... 3 more in plan.json"), "{t}");
        assert!(markdown(&s).contains("* item 14"));
    }

    #[test]
    fn table_columns_line_up_on_the_terminal() {
        let t = text(&sample());
        let lines: Vec<&str> = t
            .lines()
            .filter(|l| l.trim_start().starts_with("support") || l.trim_start().starts_with("double"))
            .collect();
        assert_eq!(lines.len(), 2, "{t}");
        assert_eq!(lines[0].find("margin"), lines[1].find("1.00"), "{t}");
    }

    #[test]
    fn a_slope_register_between_bins_says_which_bin_acts() {
        use biped_sim::{ControlTable, Dx117, ServoModel};
        let servo = |slope| {
            let d = Dx117 {
                control: ControlTable { cw_slope: slope, ccw_slope: slope, ..ControlTable::FACTORY },
                ..Dx117::default()
            };
            ServoModel::Dx117 { servos: Box::new([d; 12]), command_period_s: None, latency_s: 0.0 }
        };
        // The firmware: 4-7 act as 4 (sim/src/servo, slope_bin).
        assert!(servo_line(&servo(5)).contains("slope 5 (acts as 4)/5 (acts as 4)"), "{}", servo_line(&servo(5)));
        assert!(servo_line(&servo(4)).contains("slope 4/4,"), "{}", servo_line(&servo(4)));
        // Per group, the groups with the same servo together.
        use biped_sim::servo::ServoKind;
        let mut servos = [ServoKind::Mx106.servo(); 12];
        servos[3] = ServoKind::Xh540W270.servo();
        servos[9] = ServoKind::Xh540W270.servo();
        let line = servo_line(&ServoModel::Dx117 { servos: Box::new(servos), command_period_s: None, latency_s: 0.0 });
        assert!(
            line.starts_with("hips, ankles: MX-106 at 12 V: P gain 32")
                && line.contains("; knees: XH540-W270 at 12 V: P gain 800, PWM limit 885"),
            "{line}"
        );
        assert!(!line.contains("differ"), "{line}");
        // A group whose joints differ says so.
        servos[7].supply_v = 11.0;
        let line = servo_line(&ServoModel::Dx117 { servos: Box::new(servos), command_period_s: None, latency_s: 0.0 });
        assert!(line.contains("(the hips differ joint to joint"), "{line}");
    }
}
