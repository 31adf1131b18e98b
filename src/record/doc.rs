//! The recordings' markdown document (`info/scenario`): the colour legend
//! first, then the scenario, its parameters and the verdicts.

use super::{FORCE_ARROW_M_PER_N, MARKING_LIFT_M};
use crate::report::plan::ViolationInterval;
use crate::scenario::Scenario;
use biped_gait::Plan;
use biped_sim::SimRun;
use std::fmt::Write as _;

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}")).unwrap_or_else(|| "—".into())
}

/// A joint's URDF name as words for a legend: `l_hip_roll` -> `hip roll`.
pub fn joint_words(name: &str) -> String {
    let bare = name.strip_prefix("l_").or_else(|| name.strip_prefix("r_")).unwrap_or(name);
    bare.replace('_', " ")
}

/// What the colours of a recording mean (`sim`: the simulation recording's,
/// else the plan recording's), as a markdown section.
pub fn legend_md(sim: bool) -> String {
    let lift = MARKING_LIFT_M * 1e3;
    let mut md = String::from("## Legend\n\n");
    if sim {
        md.push_str(
            "* **Blue = predicted** (the plan): the COG (ball and ring) and the support-polygon outline on \
             the ground, the COM ball, the planned foot paths, the blue wireframe ghost robot, and the \
             predicted series.\n\
             * **Red = simulated** (rapier3d): the COG (ball and ring), the polygon of the feet on the \
             ground, the simulated foot paths, and the simulated series. The solid robot is the simulation.\n\
             * **Yellow** dots: where the soles touch the ground (contact points).\n",
        );
        let _ = writeln!(
            md,
            "* **Magenta**: the centre of pressure of each loaded foot (small ball) and of both feet (larger \
             ball); the magenta arrow up from a foot's centre of pressure is its normal force \
             ({:.0} mm per N).",
            FORCE_ARROW_M_PER_N * 1e3
        );
    } else {
        md.push_str(
            "* **Blue = predicted** (the plan): the COG (ball and ring) and the support-polygon outline on \
             the ground, the COM ball, the planned foot paths, and the series. The robot is the plan, \
             posed by its joint angles (no physics).\n",
        );
    }
    let _ = writeln!(
        md,
        "* The ground picture is drawn {lift:.0} mm above the ground, on top of the 8 mm soles, so they \
         do not hide it."
    );
    md.push_str(
        "* Plots `stable_x` (forward) and `stable_y` (sideways): the COG's position on the polygon's \
         chords, inside while |v| <= 1; the grey lines at ±1 are the polygon's edge. The views open \
         at -1.6..1.6: zoom out (scroll, or double-click to fit) for larger values.\n",
    );
    if sim {
        md.push_str(
            "* **Orange**: the planned ZMP and its path; **purple**: the capture point (tab ZMP: the \
             planned |zmp - cog|, the |CoP - planned ZMP| and the capture-point margin, mm).\n\
             * Slip and foot load: **green = left** foot, **brown = right** foot; the lanes use the \
             same colours (grey = both feet, red = none).\n\
             * Joints, tracking error, torque (one tab per leg, L / R): hip roll blue, hip yaw orange, \
             hip pitch green, knee red, ankle pitch purple, ankle roll brown; in the joints tabs solid = \
             simulated, faded = planned. Hover a line for its name.\n",
        );
    } else {
        md.push_str(
            "* Lanes: **green = left** foot, **brown = right** foot, grey = both feet.\n\
             * Joints (one tab per leg, L / R): hip roll blue, hip yaw orange, hip pitch green, knee red, \
             ankle pitch purple, ankle roll brown. Hover a line for its name.\n",
        );
    }
    md.push('\n');
    md
}

/// The plan's gait parameters as a markdown table (with its heading).
fn gait_table_md(plan: &Plan) -> String {
    let p = &plan.config.params;
    let mut md = String::from("## Gait parameters\n\n| parameter | value |\n|---|---|\n");
    for (k, v) in [
        ("step height h", format!("{} mm", p.step_height_m * 1e3)),
        ("step length l", format!("{} mm", p.step_length_m * 1e3)),
        ("lateral shift s", format!("{} mm", p.lateral_shift_m * 1e3)),
        ("lowering d", format!("{} mm", p.lowering_m * 1e3)),
        ("step duration t", format!("{} s", p.step_duration_s)),
        ("steps", p.steps.to_string()),
        ("interpolation", plan.config.interp.to_string()),
        ("sample spacing", format!("{} ms", plan.config.dt_s * 1e3)),
        ("knee", plan.config.knee.to_string()),
    ] {
        let _ = writeln!(md, "| {k} | {v} |");
    }
    md
}

/// The scenario's `[physics]` table as given, as a markdown TOML block (empty if there is none).
fn physics_md(scenario: &Scenario, heading: &str) -> String {
    let physics = toml::to_string(&scenario.physics_toml).unwrap_or_default();
    if physics.trim().is_empty() { String::new() } else { format!("\n## {heading}\n\n```toml\n{physics}```\n") }
}

/// What `stable_x`, `stable_y` and `margin_mm` mean, for the documents.
const STABILITY_NOTE: &str = "`stable_x`, `stable_y`: the COG's normalised position on the polygon chords \
    (|v| <= 1 inside); `margin_mm`: signed distance of the COG to the polygon edge (positive inside).";

/// Title, the legend, description and source of the scenario, and `note` on what the robot shows.
fn header_md(scenario: &Scenario, sim: bool, note: &str) -> String {
    let mut md = format!("# {}\n\n", scenario.name);
    md.push_str(&legend_md(sim));
    md.push_str("## Scenario\n\n");
    if !scenario.description.is_empty() {
        let _ = write!(md, "{}\n\n", scenario.description);
    }
    let _ = write!(md, "Source: `{}`. {note}\n\n", scenario.source);
    md
}

/// One violation interval as a line: "0.20..0.40 s: joint range, left leg, l_knee (11 samples, worst 3.1) ...".
pub(super) fn violation_line(iv: &ViolationInterval) -> String {
    format!(
        "{:.2}..{:.2} s: {}{}{} ({} samples, worst {}) {}",
        iv.t_start_s,
        iv.t_end_s,
        iv.kind,
        iv.leg.map(|s| format!(", {s} leg")).unwrap_or_default(),
        iv.joint.as_ref().map(|j| format!(", {j}")).unwrap_or_default(),
        iv.samples,
        fmt_opt(iv.worst, 1),
        iv.detail
    )
}

/// The plan's verdicts, its per-phase stability table and its violations.
fn plan_verdicts_md(plan: &Plan) -> String {
    let mut md = String::new();
    let t_end = plan.samples.last().map_or(0.0, |s| s.t_s);
    let _ = writeln!(md, "\n## Plan\n");
    let _ = writeln!(md, "* {} samples over {t_end:.3} s; {}", plan.samples.len(), plan.sampling_note);
    let _ = writeln!(
        md,
        "* statically stable: **{}**, IK ok: **{}**, joints in range: **{}**, smallest margin {:.1} mm",
        plan.statically_stable(),
        plan.ik_ok(),
        plan.limits_ok(),
        plan.min_margin_m() * 1e3
    );
    let _ = writeln!(md, "\n| support | samples | stable_x | stable_y | margin (mm) |\n|---|---|---|---|---|");
    for st in plan.phase_stats() {
        let r = |r: Option<(f64, f64)>, s: f64, d: usize| {
            r.map(|(a, b)| format!("{} .. {}", fmt_opt(Some(a * s), d), fmt_opt(Some(b * s), d)))
                .unwrap_or_else(|| "—".into())
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            st.support,
            st.samples,
            r(st.stable_x, 1.0, 2),
            r(st.stable_y, 1.0, 2),
            r(st.margin_m, 1e3, 1)
        );
    }
    let intervals = crate::report::plan::violation_intervals(plan);
    let _ = writeln!(md, "\n## Violations\n");
    if intervals.is_empty() {
        let _ = writeln!(md, "None.");
    }
    for iv in &intervals {
        let _ = writeln!(md, "* {}", violation_line(iv));
    }
    md
}

/// The legend, the scenario, its parameters and the plan's verdicts as markdown: what the recording shows.
pub fn plan_markdown(plan: &Plan, scenario: &Scenario) -> String {
    let mut md = header_md(scenario, false, "The kinematic robot follows the planned joints (no physics).");
    md.push_str(&gait_table_md(plan));
    md.push_str(&plan_verdicts_md(plan));
    md.push_str(&physics_md(scenario, "Physics settings (for the simulation)"));
    let _ = writeln!(
        md,
        "\n## Reading the recording\n\n\
         * Timeline `sim_time` (s). World Z-up, metres, ground z = 0.\n\
         * Placement: a foot the plan has down at a sample and the one before stays where it is in \
           the world, the torso stays upright (the simulation's prediction uses the same rule).\n\
         * {STABILITY_NOTE}"
    );
    md
}

/// The legend, the scenario, its parameters, the simulation's verdicts and the plan's as markdown.
pub fn sim_markdown(plan: &Plan, run: &SimRun, scenario: &Scenario) -> String {
    let r = &run.report;
    let mut md = header_md(
        scenario,
        true,
        "The robot is the rapier3d simulation, posed from the measured torso pose and joint angles; \
         the blue wireframe ghost is the plan as predicted (planted feet, upright torso), from t = 0.",
    );
    md.push_str(&gait_table_md(plan));
    md.push_str(&physics_md(scenario, "Physics settings"));
    let yes = |b: bool| if b { "yes" } else { "no" };
    let opt_s = |t: Option<f64>| t.map_or("—".to_string(), |t| format!("{t:.3} s"));
    let _ = writeln!(md, "\n## Simulation\n\n| | |\n|---|---|");
    for (k, v) in [
        ("prediction held", format!("**{}**", yes(r.prediction_held))),
        ("fell", format!("**{}**{}", yes(r.fell), r.fall_time_s.map_or(String::new(), |t| format!(" at {t:.3} s")))),
        ("fall cause", r.fall_cause.clone().unwrap_or_else(|| "—".into())),
        (
            "numerical failure",
            format!("**{}** {}", yes(r.numerical_failure), r.numerical_failure_message.as_deref().unwrap_or("")),
        ),
        (
            "first disagreement",
            format!("{} {}", opt_s(r.first_disagreement_s), r.first_disagreement.as_deref().unwrap_or("")),
        ),
        ("first tipping / scuffing", format!("{} / {}", opt_s(r.first_tip_s), opt_s(r.first_scuff_s))),
        ("tipping / scuffing time", format!("{:.2} s / {:.2} s", r.tip_time_s, r.scuff_time_s)),
        ("distance walked", format!("{:.1} mm (predicted {:.1} mm)", r.distance_mm, r.predicted_distance_mm)),
        ("lateral / yaw drift", format!("{:.1} mm / {:.2} deg", r.lateral_drift_mm, r.yaw_drift_deg)),
        ("max torso tilt", format!("{:.2} deg", r.max_tilt_deg)),
        ("max slip left / right", format!("{:.2} / {:.2} mm", r.max_slip_mm.left, r.max_slip_mm.right)),
        (
            "min margin predicted / simulated",
            format!("{:.1} mm / {}", r.predicted_min_margin_mm, fmt_opt(r.simulated_min_margin_mm, 1) + " mm"),
        ),
        ("max COG error / CoP offset", format!("{:.1} mm / {:.1} mm", r.max_cog_error_mm, r.max_cop_offset_mm)),
        ("tracking error max / rms", format!("{:.2} / {:.2} deg", r.max_tracking_error_deg, r.rms_tracking_error_deg)),
        (
            "torque max / saturated",
            format!("{:.2} N m / {:.1} % of joint-steps", r.max_torque_nm, r.torque_saturation_ratio * 100.0),
        ),
        (
            "settle",
            format!("{:.2} s, sank {:.2} mm, tilt {:.2} deg", r.settle.settle_s, r.settle.sink_mm, r.settle.tilt_deg),
        ),
        (
            "physics",
            format!(
                "dt {} ms, {} solver iterations, {} steps, {:.3} s simulated",
                r.dt_s * 1e3,
                r.solver_iterations,
                r.steps,
                r.sim_time_s
            ),
        ),
        ("mass simulated / planned", format!("{:.3} kg / {:.3} kg", r.mass_kg, r.plan_mass_kg)),
    ] {
        let _ = writeln!(md, "| {k} | {v} |");
    }
    md.push_str(&plan_verdicts_md(plan));
    let _ = writeln!(
        md,
        "\n## Reading the recording\n\n\
         * Timeline `sim_time` (s): walk time, 0 at the plan's first sample. The simulation's samples \
           start in the settle (negative times) and end after the hold; the prediction (plan layer, \
           the ghost) covers the walk and is not drawn before t = 0.\n\
         * World Z-up, metres, ground z = 0.\n\
         * Slip: net sole displacement in the current contact episode. Tracking error: target - measured.\n\
         * {STABILITY_NOTE}"
    );
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_names_read_as_words() {
        assert_eq!(joint_words("l_hip_roll"), "hip roll");
        assert_eq!(joint_words("r_ankle_pitch"), "ankle pitch");
        assert_eq!(joint_words("knee"), "knee");
    }

    #[test]
    fn the_legends_name_every_colour_they_use() {
        let sim = legend_md(true);
        for word in [
            "Blue = predicted",
            "Red = simulated",
            "Yellow",
            "Magenta",
            "Orange",
            "purple",
            "green = left",
            "brown = right",
        ] {
            assert!(sim.contains(word), "the simulation legend lacks `{word}`:\n{sim}");
        }
        let plan = legend_md(false);
        assert!(plan.contains("Blue = predicted") && !plan.contains("Red = simulated"), "{plan}");
    }
}
