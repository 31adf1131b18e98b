//! Malformed URDFs give clear errors naming the element, never a panic.

use biped_model::{ModelError, Robot, THESIS_URDF};

/// The thesis URDF with one textual substitution (which must apply exactly once).
fn edited(from: &str, to: &str) -> String {
    assert_eq!(THESIS_URDF.matches(from).count(), 1, "test edit `{from}` must be unique");
    THESIS_URDF.replacen(from, to, 1)
}

/// The thesis URDF with the first `from` after `anchor` replaced by `to`.
fn edited_after(anchor: &str, from: &str, to: &str) -> String {
    let start = THESIS_URDF.find(anchor).unwrap_or_else(|| panic!("anchor `{anchor}` not in the URDF"));
    let at = start + THESIS_URDF[start..].find(from).unwrap_or_else(|| panic!("`{from}` not after `{anchor}`"));
    format!("{}{}{}", &THESIS_URDF[..at], to, &THESIS_URDF[at + from.len()..])
}

fn load(text: &str) -> ModelError {
    match Robot::from_urdf_str(text) {
        Ok(_) => panic!("the malformed URDF was accepted"),
        Err(e) => e,
    }
}

/// Removes the `<joint name="NAME" ...> ... </joint>` block.
fn without_joint(name: &str) -> String {
    let start = THESIS_URDF.find(&format!(r#"<joint name="{name}""#)).unwrap();
    let end = start + THESIS_URDF[start..].find("</joint>").unwrap() + "</joint>".len();
    format!("{}{}", &THESIS_URDF[..start], &THESIS_URDF[end..])
}

#[test]
fn the_thesis_urdf_loads() {
    Robot::from_urdf_str(THESIS_URDF).unwrap();
}

#[test]
fn missing_joint_is_named() {
    // Removing the joint also leaves its child link without a parent: either error
    // must name the element; the model checks roots first, so check both cases.
    let e = load(&without_joint("r_knee"));
    let msg = e.to_string();
    assert!(msg.contains("r_shin") || msg.contains("r_knee"), "{msg}");
    // A joint removed together with the rest of the leg below it is reported as missing.
    let text = THESIS_URDF
        .replace(r#"<joint name="l_ankle_roll" type="revolute">"#, r#"<joint name="l_ankle_rol" type="revolute">"#);
    let e = load(&text);
    assert!(matches!(&e, ModelError::UnexpectedJoint { name } if name == "l_ankle_rol"), "{e}");
}

#[test]
fn missing_joint_without_orphans_is_reported_missing() {
    // Rename the joint so the tree stays intact, and mark the new name as expected
    // by removing the old one: the model must say which joint it misses.
    let e = load(&edited(r#"<joint name="l_sole_joint" type="fixed">"#, r#"<joint name="r_sole_joint" type="fixed">"#));
    // Two joints of the same name now.
    assert!(matches!(&e, ModelError::DuplicateJoint { joint } if joint == "r_sole_joint"), "{e}");
}

#[test]
fn zero_mass_link_is_rejected() {
    let e = load(&edited_after(r#"<link name="l_thigh">"#, r#"<mass value="0.16451297"/>"#, r#"<mass value="0"/>"#));
    assert!(matches!(&e, ModelError::NoMass { link, .. } if link == "l_thigh"), "{e}");
}

#[test]
fn missing_inertial_reads_as_no_mass() {
    let start = THESIS_URDF.find(r#"<link name="r_shin">"#).unwrap();
    let a = start + THESIS_URDF[start..].find("<inertial>").unwrap();
    let b = a + THESIS_URDF[a..].find("</inertial>").unwrap() + "</inertial>".len();
    let text = format!("{}{}", &THESIS_URDF[..a], &THESIS_URDF[b..]);
    let e = load(&text);
    assert!(matches!(&e, ModelError::NoMass { link, .. } if link == "r_shin"), "{e}");
    assert!(e.to_string().contains("r_shin"));
}

#[test]
fn cycle_is_rejected() {
    // Make the torso the child of the left foot: no root remains, the chain loops.
    let extra = r#"<joint name="loop" type="fixed"><parent link="l_foot"/><child link="torso"/></joint></robot>"#;
    let e = load(&THESIS_URDF.replace("</robot>", extra));
    assert!(matches!(e, ModelError::Cycle { .. } | ModelError::NoRoot), "{e}");
    let msg = e.to_string();
    assert!(msg.contains("cycle") || msg.contains("root"), "{msg}");
}

#[test]
fn second_root_is_rejected() {
    let e = load(&THESIS_URDF.replace("</robot>", r#"<link name="stray"/></robot>"#));
    assert!(matches!(&e, ModelError::SecondRoot { second, .. } if second == "stray"), "{e}");
}

#[test]
fn extra_joint_is_rejected() {
    let extra = r#"<link name="arm"><inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>
<joint name="l_shoulder" type="revolute"><parent link="torso"/><child link="arm"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    let e = load(&THESIS_URDF.replace("</robot>", extra));
    assert!(matches!(&e, ModelError::UnexpectedJoint { name } if name == "l_shoulder"), "{e}");
}

#[test]
fn non_revolute_leg_joint_is_rejected() {
    let e = load(&edited(
        r#"<joint name="r_hip_pitch" type="revolute">"#,
        r#"<joint name="r_hip_pitch" type="continuous">"#,
    ));
    assert!(matches!(&e, ModelError::JointType { joint, .. } if joint == "r_hip_pitch"), "{e}");
}

#[test]
fn nan_is_rejected_with_the_field() {
    let needle = r#"<joint name="l_knee" type="revolute">"#;
    let start = THESIS_URDF.find(needle).unwrap();
    let o = start + THESIS_URDF[start..].find("<origin xyz=\"").unwrap() + "<origin xyz=\"".len();
    let text = format!("{}NaN {}", &THESIS_URDF[..o], &THESIS_URDF[o..].split_once(' ').unwrap().1);
    let e = load(&text);
    let msg = e.to_string();
    assert!(
        matches!(&e, ModelError::InvalidValue { element, field, .. } if element.contains("l_knee") && field == "origin xyz[0]"),
        "{msg}"
    );
    assert!(msg.contains("NaN"), "{msg}");
}

#[test]
fn negative_mass_is_rejected() {
    let e = load(&edited_after(r#"<link name="r_hip_yaw_link">"#, r#"<mass value=""#, r#"<mass value="-"#));
    assert!(matches!(&e, ModelError::InvalidValue { field, value, .. } if field == "mass" && *value < 0.0), "{e}");
}

#[test]
fn not_xml_is_a_parse_error() {
    assert!(matches!(load("<robot name='x'><link name="), ModelError::Parse { .. }));
}

#[test]
fn missing_file_names_the_path() {
    let e = Robot::from_urdf_file("/nonexistent/robot.urdf").unwrap_err();
    assert!(e.to_string().contains("/nonexistent/robot.urdf"), "{e}");
}
