//! The recordings' markdown document (`info/scenario`): the colour legend
//! first, then the scenario, its parameters and the verdicts.

use super::{FORCE_ARROW_M_PER_N, MARKING_LIFT_M};
use crate::report::summary;
use crate::scenario::Scenario;
use crate::scenario::expect;
use biped_gait::{Plan, ZmpSample};
use biped_sim::SimRun;
use std::fmt::Write as _;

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

/// The legend, the scenario, its parameters and the plan's verdicts as markdown: what the recording shows.
/// `zmp`: the planned ZMP, when the plan has one.
pub fn plan_markdown(plan: &Plan, zmp: Option<&[ZmpSample]>, scenario: &Scenario) -> String {
    let mut md = header_md(scenario, false, "The kinematic robot follows the planned joints (no physics).");
    md.push_str(&gait_table_md(plan));
    md.push_str(&summary::markdown(&summary::plan_sections(plan, zmp)));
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
/// The scenario's `[expect]` block is checked here as `biped simulate` checks it.
pub fn sim_markdown(plan: &Plan, zmp: Option<&[ZmpSample]>, run: &SimRun, scenario: &Scenario) -> String {
    let mut md = header_md(
        scenario,
        true,
        "The robot is the rapier3d simulation, posed from the measured torso pose and joint angles; \
         the blue wireframe ghost is the plan as predicted (planted feet, upright torso), from t = 0.",
    );
    md.push_str(&gait_table_md(plan));
    md.push_str(&physics_md(scenario, "Physics settings"));
    let checks = expect::check(&scenario.expect, &crate::runner::outcome(plan, Some(&run.report)));
    md.push_str(&summary::markdown(&summary::sim_sections(&run.report, &checks)));
    md.push_str(&summary::markdown(&summary::plan_sections(plan, zmp)));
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
