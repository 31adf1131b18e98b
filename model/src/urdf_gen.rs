//! Generates `assets/fellmann_biped.urdf` from the thesis tables in [`crate::thesis`].
//!
//! The committed URDF is this function's output (`cargo run urdf >
//! assets/fellmann_biped.urdf`); a test fails when the two differ.
//!
//! # How the DH chain becomes URDF joints
//!
//! Table 5.2's transform (eq. 5.1) is `T(n-1 -> n) = RotX(theta_n) * C_n` with
//! `C_n = Trans(d_n, a_n, 0) * RotY(alpha_n)` and `theta_n = delta_n + o_n`. A URDF
//! joint applies its rotation *after* its fixed origin, so the chain
//! `RotX(theta_1) C_1 RotX(theta_2) C_2 ... RotX(theta_6) C_6 C_7` is regrouped as
//! joint 1 origin `ukks_from_bbks * RotX(o_1)`, joint k origin
//! `C_(k-1) * RotX(o_k)`, every axis x, and the fixed sole joint `C_6 * RotX(pi/2)`.
//! The URDF link frame of joint k is therefore DH frame k-1 turned by the joint,
//! and a centre of mass `s_k` given in DH frame k (Table 5.3) is `C_k * s_k` in it.
//!
//! # Inertia tensors
//!
//! The thesis gives none. Each link is modelled as a solid box of its mass
//! centred at its centre of mass, long side along the link's "bone" (from its
//! joint to the next one), with the cross-section in [`LINK_BOX_WIDTH`]; the foot
//! as a 127 x 54 x 45 mm box aligned with the sole; the upper body as a
//! 100 x 160 x 220 mm box. A solid box of mass m and sides a, b, c has principal
//! moments `m (b^2 + c^2) / 12` etc.; the tensor is rotated into the link frame.

use crate::thesis::{self, DhRow, MM};
use crate::{JOINT_NAMES, SOLE_JOINT, Side, TORSO_LINK};
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use std::f64::consts::PI;
use std::fmt::Write;

/// URDF link names of the links moved by joints 1..6, and the sole frame, per leg
/// (without the `l_`/`r_` prefix).
pub const LINK_NAMES: [&str; 7] = ["hip_roll_link", "hip_yaw_link", "thigh", "shin", "ankle_link", "foot", "sole"];

/// Cross-section (m) of the inertia box of links 1..5 (see the module docs).
pub const LINK_BOX_WIDTH: [f64; 5] = [40.0 * MM, 30.0 * MM, 35.0 * MM, 35.0 * MM, 30.0 * MM];
/// Foot inertia box, sole-aligned, m.
pub const FOOT_BOX: [f64; 3] = [127.0 * MM, 54.0 * MM, 45.0 * MM];
/// Upper-body inertia box, m.
pub const TORSO_BOX: [f64; 3] = [100.0 * MM, 160.0 * MM, 220.0 * MM];
/// Sole plate (visual and collision) thickness, m.
pub const SOLE_THICKNESS: f64 = 8.0 * MM;
/// Joint velocity limit written into the URDF, rad/s. Not from the thesis:
/// about a DX-117's no-load speed at the robot's 14.8 V supply (the datasheet's
/// 85 rpm = 8.90 rad/s at 18.5 V, proportional to the voltage: 7.12 rad/s; the
/// servo model of the sim crate uses those figures). The planner does not use it.
pub const VELOCITY_LIMIT: f64 = 7.0;

fn rot_x(a: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), a)
}

fn dh_constant(row: &DhRow) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(row.d, row.a, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), row.alpha),
    )
}

/// Joint origins (parent link frame from joint frame at q = 0) of one leg:
/// six revolute joints and the fixed sole joint, per the regrouping in the module docs.
pub fn joint_origins(side: Side) -> [Isometry3<f64>; 7] {
    let dh = thesis::dh_table(side);
    let ukks_from_bbks = Isometry3::translation(0.0, side.sign() * thesis::HIP_HALF_DISTANCE, 0.0);
    let mut out = [Isometry3::identity(); 7];
    out[0] = ukks_from_bbks * rot_x(dh[0].theta_offset);
    for k in 1..6 {
        out[k] = dh_constant(&dh[k - 1]) * rot_x(dh[k].theta_offset);
    }
    out[6] = dh_constant(&dh[5]) * rot_x(dh[6].theta_offset);
    out
}

fn fmt_f(x: f64) -> String {
    // Shortest representation that round-trips; no "-0".
    if x == 0.0 { "0".to_string() } else { format!("{x}") }
}

fn fmt3(v: [f64; 3]) -> String {
    format!("{} {} {}", fmt_f(v[0]), fmt_f(v[1]), fmt_f(v[2]))
}

fn rpy(q: &UnitQuaternion<f64>) -> [f64; 3] {
    let (r, p, y) = q.euler_angles();
    [r, p, y]
}

fn origin_tag(iso: &Isometry3<f64>) -> String {
    let t = iso.translation.vector;
    format!(r#"<origin xyz="{}" rpy="{}"/>"#, fmt3([t.x, t.y, t.z]), fmt3(rpy(&iso.rotation)))
}

/// Inertia about the centre of a solid box of mass `m` and sides `s`, in the box's axes.
fn box_inertia(m: f64, s: [f64; 3]) -> Matrix3<f64> {
    let [a, b, c] = s;
    Matrix3::from_diagonal(&Vector3::new(
        m * (b * b + c * c) / 12.0,
        m * (a * a + c * c) / 12.0,
        m * (a * a + b * b) / 12.0,
    ))
}

/// Rotation taking the box's local z axis onto `dir` (any rotation if `dir` is zero).
fn rotation_onto(dir: &Vector3<f64>) -> UnitQuaternion<f64> {
    if dir.norm() < 1e-12 {
        return UnitQuaternion::identity();
    }
    UnitQuaternion::rotation_between(&Vector3::z(), dir)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI))
}

fn inertial_tag(out: &mut String, mass: f64, com: Point3<f64>, inertia: &Matrix3<f64>) {
    let i = inertia;
    let _ = writeln!(out, "    <inertial>");
    let _ = writeln!(out, r#"      <origin xyz="{}" rpy="0 0 0"/>"#, fmt3([com.x, com.y, com.z]));
    let _ = writeln!(out, r#"      <mass value="{}"/>"#, fmt_f(mass));
    let _ = writeln!(
        out,
        r#"      <inertia ixx="{}" ixy="{}" ixz="{}" iyy="{}" iyz="{}" izz="{}"/>"#,
        fmt_f(i[(0, 0)]),
        fmt_f(i[(0, 1)]),
        fmt_f(i[(0, 2)]),
        fmt_f(i[(1, 1)]),
        fmt_f(i[(1, 2)]),
        fmt_f(i[(2, 2)])
    );
    let _ = writeln!(out, "    </inertial>");
}

fn box_geom(out: &mut String, tag: &str, name: &str, pose: &Isometry3<f64>, size: [f64; 3], material: Option<&str>) {
    let _ = writeln!(out, r#"    <{tag} name="{name}">"#);
    let _ = writeln!(out, "      {}", origin_tag(pose));
    let _ = writeln!(out, r#"      <geometry><box size="{}"/></geometry>"#, fmt3(size));
    if let Some(m) = material {
        let _ = writeln!(out, r#"      <material name="{m}"/>"#);
    }
    let _ = writeln!(out, "    </{tag}>");
}

fn cylinder_x(out: &mut String, name: &str, radius: f64, length: f64, material: &str) {
    let _ = writeln!(out, r#"    <visual name="{name}">"#);
    let _ = writeln!(out, r#"      <origin xyz="0 0 0" rpy="0 {} 0"/>"#, fmt_f(PI / 2.0));
    let _ = writeln!(
        out,
        r#"      <geometry><cylinder radius="{}" length="{}"/></geometry>"#,
        fmt_f(radius),
        fmt_f(length)
    );
    let _ = writeln!(out, r#"      <material name="{material}"/>"#);
    let _ = writeln!(out, "    </visual>");
}

/// A "bone" box from the link origin to `end` (link frame), `width` square.
fn bone_pose(end: &Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(end * 0.5), rotation_onto(end))
}

fn write_leg(out: &mut String, side: Side) {
    let p = side.prefix();
    let origins = joint_origins(side);
    let dh = thesis::dh_table(side);
    let masses = thesis::link_masses(side);
    let torso_link = TORSO_LINK.to_string();
    let link_name = |k: usize| format!("{p}_{}", LINK_NAMES[k]);
    let sole_from_link6 = origins[6].inverse();

    for k in 0..6 {
        let name = link_name(k);
        let c_k = dh_constant(&dh[k]);
        // Table 5.3 gives s_k in DH frame k; the URDF link frame k is DH frame k * C_k^-1.
        let com = c_k * Point3::from(masses[k].com);
        let bone = c_k.translation.vector;
        let inertia = if k < 5 {
            let w = LINK_BOX_WIDTH[k];
            let len = bone.norm().max(w);
            let r = rotation_onto(&bone).to_rotation_matrix();
            r.matrix() * box_inertia(masses[k].mass, [w, w, len]) * r.matrix().transpose()
        } else {
            let r = sole_from_link6.rotation.inverse().to_rotation_matrix();
            r.matrix() * box_inertia(masses[k].mass, FOOT_BOX) * r.matrix().transpose()
        };
        let _ = writeln!(out, r#"  <link name="{name}">"#);
        inertial_tag(out, masses[k].mass, com, &inertia);
        cylinder_x(out, &format!("{name}_motor"), 12.0 * MM, 32.0 * MM, "servo");
        if bone.norm() > 1e-9 {
            let (w, material) = if k == 2 || k == 3 { (24.0 * MM, "limb") } else { (16.0 * MM, "bracket") };
            let pose = bone_pose(&bone);
            let size = [w, w, bone.norm()];
            box_geom(out, "visual", &format!("{name}_bone"), &pose, size, Some(material));
            // Thigh and shin also collide (with the ground only), so a fall shows
            // as a knee or thigh touching it.
            if k == 2 || k == 3 {
                box_geom(out, "collision", &format!("{name}_bone"), &pose, size, None);
            }
        }
        let _ = writeln!(out, "  </link>");
    }
    // The sole frame: massless, carries the contact box whose bottom face is the
    // Table 5.4 rectangle at z = 0 of the foot frame.
    let [c0, _, c2, _] = thesis::FOOT_CORNERS;
    let (len, wid) = (c0[0] - c2[0], c2[1] - c0[1]);
    let centre = Isometry3::translation((c0[0] + c2[0]) / 2.0, (c0[1] + c2[1]) / 2.0, SOLE_THICKNESS / 2.0);
    let _ = writeln!(out, r#"  <link name="{}">"#, link_name(6));
    box_geom(out, "visual", &format!("{p}_sole_plate"), &centre, [len, wid, SOLE_THICKNESS], Some("sole"));
    box_geom(out, "collision", &format!("{p}_sole_plate"), &centre, [len, wid, SOLE_THICKNESS], None);
    let _ = writeln!(out, "  </link>");

    for k in 0..6 {
        let parent = if k == 0 { torso_link.clone() } else { link_name(k - 1) };
        let (lo, hi) = thesis::joint_range(side, k);
        let _ = writeln!(out, r#"  <joint name="{p}_{}" type="revolute">"#, JOINT_NAMES[k]);
        let _ = writeln!(out, r#"    <parent link="{parent}"/>"#);
        let _ = writeln!(out, r#"    <child link="{}"/>"#, link_name(k));
        let _ = writeln!(out, "    {}", origin_tag(&origins[k]));
        let _ = writeln!(out, r#"    <axis xyz="1 0 0"/>"#);
        let _ = writeln!(
            out,
            r#"    <limit lower="{}" upper="{}" effort="{}" velocity="{}"/>"#,
            fmt_f(lo),
            fmt_f(hi),
            fmt_f(thesis::DX117_STALL_TORQUE_NM),
            fmt_f(VELOCITY_LIMIT)
        );
        let _ = writeln!(out, "  </joint>");
    }
    let _ = writeln!(out, r#"  <joint name="{p}_{SOLE_JOINT}" type="fixed">"#);
    let _ = writeln!(out, r#"    <parent link="{}"/>"#, link_name(5));
    let _ = writeln!(out, r#"    <child link="{}"/>"#, link_name(6));
    let _ = writeln!(out, "    {}", origin_tag(&origins[6]));
    let _ = writeln!(out, "  </joint>");
}

/// The URDF text of the thesis robot.
pub fn thesis_urdf() -> String {
    let mut out = String::new();
    out.push_str(
        r#"<?xml version="1.0"?>
<!--
  The 12-DOF kid-size biped of the 2007 Mannheim thesis (see shared/spec/thesis-method.md).
  GENERATED by biped-model's urdf_gen from the thesis tables: do not edit by hand;
  regenerate with `cargo run urdf > assets/fellmann_biped.urdf` (a test checks it is current).

  Units SI (m, kg, rad). The torso link frame is UKKS (x forward, z up, origin midway
  between the hips). Per leg (prefix l_ / r_) six revolute joints in thesis order:
  hip_roll, hip_yaw, hip_pitch, knee, ankle_pitch, ankle_roll; then the fixed
  sole_joint to the sole frame (origin at the force-sensor point, BBKS orientation at
  the zero pose). Joint k's origin is DH C_(k-1) * RotX(theta offset) of Table 5.2, so
  joint angle 0 is the thesis's zero pose (delta = 0). Limits: Table 4.1 under the
  project's reading (model/src/thesis.rs). Effort: DX-117 stall torque 3.6 N m.
  Masses and centres of mass: Table 5.3, moved from DH frame k into the link frame.
  Inertia: the thesis gives none; each link is a solid box of its mass centred at its
  centre of mass (links 1-5: along the bone to the next joint, square cross-section;
  foot: 127 x 54 x 45 mm along the sole; upper body: 100 x 160 x 220 mm).
  Collisions: sole plates (127 x 54 mm, Table 5.4), thighs, shins and the upper body.
-->
<robot name="fellmann_biped">
  <material name="body"><color rgba="0.25 0.35 0.6 1"/></material>
  <material name="limb"><color rgba="0.8 0.8 0.82 1"/></material>
  <material name="bracket"><color rgba="0.6 0.6 0.62 1"/></material>
  <material name="servo"><color rgba="0.12 0.12 0.12 1"/></material>
  <material name="sole"><color rgba="0.85 0.45 0.1 1"/></material>
"#,
    );
    let top = Point3::from(thesis::UPPER_BODY_COM);
    let _ = writeln!(out, r#"  <link name="{TORSO_LINK}">"#);
    inertial_tag(&mut out, thesis::UPPER_BODY_MASS, top, &box_inertia(thesis::UPPER_BODY_MASS, TORSO_BOX));
    let pelvis = Isometry3::translation(0.0, 0.0, 0.0);
    box_geom(
        &mut out,
        "visual",
        "pelvis",
        &pelvis,
        [40.0 * MM, 2.0 * thesis::HIP_HALF_DISTANCE + 30.0 * MM, 24.0 * MM],
        Some("body"),
    );
    let chest = Isometry3::translation(top.x, 0.0, 0.12);
    box_geom(&mut out, "visual", "upper_body", &chest, [90.0 * MM, 150.0 * MM, 180.0 * MM], Some("body"));
    box_geom(&mut out, "collision", "upper_body", &chest, [90.0 * MM, 150.0 * MM, 180.0 * MM], None);
    let head = Isometry3::translation(top.x, 0.0, 0.25);
    box_geom(&mut out, "visual", "head", &head, [60.0 * MM, 60.0 * MM, 60.0 * MM], Some("limb"));
    let _ = writeln!(out, "  </link>");
    for side in Side::BOTH {
        write_leg(&mut out, side);
    }
    out.push_str("</robot>\n");
    out
}
