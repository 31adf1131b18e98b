//! Any 12-DOF biped from its URDF (the structural loader, `load.rs`): the
//! thesis URDF renamed, reordered and with a rotated joint frame loads to the
//! same kinematics; the shipped robots against computations from their URDFs'
//! own transforms (urdf-rs and nalgebra here, not the model's code); URDFs that
//! are not 12-DOF bipeds refused with what was found.

use biped_model::{BUILTIN_ROBOTS, LegJoints, ModelError, Robot, RobotDescription, Side, THESIS_URDF};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};

fn iso(p: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
    )
}

fn pose(t: &Isometry3<f64>) -> urdf_rs::Pose {
    let (r, p, y) = t.rotation.euler_angles();
    let v = t.translation.vector;
    urdf_rs::Pose { xyz: urdf_rs::Vec3([v.x, v.y, v.z]), rpy: urdf_rs::Vec3([r, p, y]) }
}

fn generic(text: &str) -> Robot {
    Robot::from_urdf_described(text, &RobotDescription::default()).unwrap()
}

fn random_q(rng: &mut impl Rng, robot: &Robot, side: Side) -> LegJoints {
    let leg = robot.leg(side);
    LegJoints::from_fn(|k, _| {
        let (lo, hi) = (leg.joints[k].lower, leg.joints[k].upper);
        lo + (hi - lo) * rng.random::<f64>()
    })
}

/// FK of both feet and every joint frame's origin, UKKS, at 20 random poses.
fn assert_same_kinematics(a: &Robot, b: &Robot, tol: f64) {
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    for _ in 0..20 {
        for side in Side::BOTH {
            let q = random_q(&mut rng, a, side);
            let (la, lb) = (a.leg(side), b.leg(side));
            let (fa, fb) = (la.frames(&q), lb.frames(&q));
            let ua = la.ukks_from_bbks * fa.bbks_from_foot;
            let ub = lb.ukks_from_bbks * fb.bbks_from_foot;
            assert!((ua.translation.vector - ub.translation.vector).norm() < tol, "{side} foot at {q:?}");
            assert!(ua.rotation.angle_to(&ub.rotation) < tol, "{side} foot rotation at {q:?}");
            for k in 0..6 {
                let (pa, pb) = (fa.bbks_from_joint[k].translation.vector, fb.bbks_from_joint[k].translation.vector);
                assert!((pa - pb).norm() < tol, "{side} joint {k}");
                let (za, zb) = (fa.axis_in_bbks(la, k), fb.axis_in_bbks(lb, k));
                assert!((za - zb).norm() < tol, "{side} joint {k} axis {za:?} vs {zb:?}");
            }
            let (ca, cb) = (a.sole_corners_in_ukks(side, &q), b.sole_corners_in_ukks(side, &q));
            for (x, y) in ca.iter().zip(&cb) {
                assert!((x - y).norm() < tol, "{side} sole corner");
            }
        }
        let (ql, qr) = (random_q(&mut rng, a, Side::Left), random_q(&mut rng, a, Side::Right));
        assert!((a.com_in_ukks(&ql, &qr) - b.com_in_ukks(&ql, &qr)).norm() < tol, "centre of mass");
    }
    assert!((a.total_mass() - b.total_mass()).abs() < 1e-12);
}

#[test]
fn the_structural_loader_reads_the_thesis_urdf_as_the_strict_one_does() {
    // Expected: the same robot, bit for bit (no link is merged, no frame moved).
    let strict = Robot::thesis();
    let found = generic(THESIS_URDF);
    assert_eq!(format!("{:?}", found.legs()), format!("{:?}", strict.legs()));
    assert_eq!(found.torso, strict.torso);
    assert_eq!(found.leg(Side::Left).chain, [0, 1, 2, 3, 4, 5]);
}

/// The thesis URDF with its joints renamed (the left leg's as `LEG_L_<i>` by
/// chain position) and listed in reverse order in the file.
fn renamed_and_reordered() -> String {
    let mut u = urdf_rs::read_from_string(THESIS_URDF).unwrap();
    for j in &mut u.joints {
        if let Some(rest) = j.name.strip_prefix("l_") {
            j.name = format!("LEG_L_{}", rest.to_uppercase());
        } else if let Some(rest) = j.name.strip_prefix("r_") {
            j.name = format!("leg.right.{rest}");
        }
    }
    u.joints.reverse();
    u.links.reverse();
    urdf_rs::write_to_string(&u).unwrap()
}

#[test]
fn joints_renamed_and_reordered_in_the_file_load_to_the_same_kinematics() {
    let text = renamed_and_reordered();
    assert!(!text.contains("l_knee"));
    let r = Robot::from_urdf_str(&text).unwrap();
    assert_eq!(r.leg(Side::Left).joints[3].name, "LEG_L_KNEE", "the knee found by its axis, not its name");
    assert_eq!(r.leg(Side::Right).joints[1].name, "leg.right.hip_yaw");
    assert_same_kinematics(&Robot::thesis(), &r, 1e-12);
}

/// The thesis URDF with the joint frame of `joint` turned by `turn`: its origin
/// composed with the turn, its axis, its child link's inertial, visual and
/// collision origins and the next joint's origin turned back, so the robot is
/// physically the same.
fn with_turned_frame(joint: &str, turn: UnitQuaternion<f64>) -> String {
    let mut u = urdf_rs::read_from_string(THESIS_URDF).unwrap();
    let turn = Isometry3::from_parts(Translation3::identity(), turn);
    let back = turn.inverse();
    let j = u.joints.iter_mut().find(|j| j.name == joint).unwrap();
    j.origin = pose(&(iso(&j.origin) * turn));
    let a = back.rotation * Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
    j.axis.xyz = urdf_rs::Vec3([a.x, a.y, a.z]);
    let child = j.child.link.clone();
    for j in u.joints.iter_mut().filter(|j| j.parent.link == child) {
        j.origin = pose(&(back * iso(&j.origin)));
    }
    let l = u.links.iter_mut().find(|l| l.name == child).unwrap();
    l.inertial.origin = pose(&(back * iso(&l.inertial.origin)));
    for v in &mut l.visual {
        v.origin = pose(&(back * iso(&v.origin)));
    }
    for c in &mut l.collision {
        c.origin = pose(&(back * iso(&c.origin)));
    }
    // Renamed, so the structural loader reads it (the strict one would too, but
    // it is the one that must not rely on local axes).
    let mut text = urdf_rs::write_to_string(&u).unwrap();
    for side in ["l", "r"] {
        for n in ["hip_roll", "hip_yaw", "hip_pitch", "knee", "ankle_pitch", "ankle_roll", "sole_joint"] {
            text = text.replace(&format!("\"{side}_{n}\""), &format!("\"{side}_{n}_x\""));
        }
    }
    text
}

#[test]
fn a_rotated_joint_frame_loads_to_the_same_kinematics() {
    // The knee frame turned so its local axis is no longer x (as Onshape
    // exports do), and a hip frame turned about an odd axis.
    for (joint, turn) in [
        ("l_knee", UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2)),
        ("r_hip_yaw", UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1)),
    ] {
        let r = Robot::from_urdf_str(&with_turned_frame(joint, turn)).unwrap();
        let leg = r.leg(if joint.starts_with('l') { Side::Left } else { Side::Right });
        assert_eq!(leg.chain, [0, 1, 2, 3, 4, 5], "{joint}: the roles from the axes in the torso frame");
        // Rounding of the rpy round trip only.
        assert_same_kinematics(&Robot::thesis(), &r, 1e-9);
    }
}

/// The angle of the leg joint named `name` in `q` (by side), 0 for any other joint.
fn leg_angle(r: &Robot, q: &[LegJoints; 2], name: &str) -> f64 {
    Side::BOTH
        .iter()
        .find_map(|&s| r.leg(s).joints.iter().position(|j| j.name == name).map(|k| q[s.index()][k]))
        .unwrap_or(0.0)
}

fn builtin(name: &str) -> (Robot, urdf_rs::Robot) {
    let b = BUILTIN_ROBOTS.iter().find(|b| b.name == name).unwrap();
    (b.load().unwrap(), urdf_rs::read_from_string(b.urdf).unwrap())
}

/// Every link's pose in the URDF's root frame at q, by composing the file's
/// joint origins and axis rotations (urdf-rs and nalgebra only).
fn urdf_poses(u: &urdf_rs::Robot, q: &dyn Fn(&str) -> f64) -> std::collections::HashMap<String, Isometry3<f64>> {
    let mut out = std::collections::HashMap::new();
    let children: Vec<&str> = u.joints.iter().map(|j| j.child.link.as_str()).collect();
    let root = u.links.iter().find(|l| !children.contains(&l.name.as_str())).unwrap();
    out.insert(root.name.clone(), Isometry3::identity());
    let mut changed = true;
    while changed {
        changed = false;
        for j in &u.joints {
            if out.contains_key(&j.child.link) {
                continue;
            }
            if let Some(p) = out.get(&j.parent.link).copied() {
                let a = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
                let turn = match j.joint_type {
                    urdf_rs::JointType::Revolute => UnitQuaternion::from_scaled_axis(a.normalize() * q(&j.name)),
                    _ => UnitQuaternion::identity(),
                };
                out.insert(
                    j.child.link.clone(),
                    p * iso(&j.origin) * Isometry3::from_parts(Translation3::identity(), turn),
                );
                changed = true;
            }
        }
    }
    out
}

#[test]
fn darwin_op_forward_kinematics_mass_and_com_match_its_urdf() {
    let (r, u) = builtin("darwin-op");
    let torso = "MP_BODY";
    assert_eq!(r.torso.name, torso);
    for side in Side::BOTH {
        // Hip yaw first on the chain (research notes: every candidate robot's order).
        assert_eq!(r.leg(side).chain, [1, 0, 2, 3, 4, 5], "{side}");
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    for _ in 0..20 {
        let q = [random_q(&mut rng, &r, Side::Left), random_q(&mut rng, &r, Side::Right)];
        let angle = |name: &str| leg_angle(&r, &q, name);
        let p = urdf_poses(&u, &angle);
        let torso_from_root = p[torso].inverse();
        // UKKS is the torso frame moved by a translation: find it from one leg's first joint.
        for side in Side::BOTH {
            let leg = r.leg(side);
            let f = leg.frames(&q[side.index()]);
            let foot_link = &leg.links[leg.foot_index()].name;
            let ukks_from_foot_link = leg.ukks_from_bbks * f.bbks_from_joint[leg.foot_index()];
            let torso_from_foot_link = torso_from_root * p[foot_link.as_str()];
            // UKKS and the torso frame differ by the same translation for every pose.
            let offset = ukks_from_foot_link.translation.vector - torso_from_foot_link.translation.vector;
            let hip_mid = {
                let o = |s: &str| (torso_from_root * p[s]).translation.vector;
                (o("MP_PELVIS_L") + o("MP_PELVIS_R")) / 2.0
            };
            assert!((offset + hip_mid).norm() < 1e-12, "{side}: UKKS is the torso frame moved to the hips' middle");
            assert!(ukks_from_foot_link.rotation.angle_to(&torso_from_foot_link.rotation) < 1e-12, "{side}");
        }
    }
    // Mass: the URDF's links summed; COM at q = 0 from the file's transforms.
    let total: f64 = u.links.iter().map(|l| l.inertial.mass.value).sum();
    assert!((r.total_mass() - total).abs() < 1e-12, "{} vs {total}", r.total_mass());
    assert!((total - 3.219).abs() < 1e-3, "3.2 kg (the issue's figure): {total}");
    let p = urdf_poses(&u, &|_| 0.0);
    let torso_from_root = p[torso].inverse();
    let com = u.links.iter().fold(Vector3::zeros(), |acc, l| {
        let c = Point3::new(l.inertial.origin.xyz[0], l.inertial.origin.xyz[1], l.inertial.origin.xyz[2]);
        acc + (torso_from_root * p[&l.name] * c).coords * l.inertial.mass.value
    }) / total;
    let z = LegJoints::zeros();
    let left = r.leg(Side::Left);
    let hips = left.ukks_from_bbks.translation.vector - (torso_from_root * p["MP_PELVIS_L"]).translation.vector;
    let model_com = r.com_in_ukks(&z, &z).coords - hips;
    assert!((model_com - com).norm() < 1e-12, "COM {model_com:?} vs the URDF's {com:?}");
}

#[test]
fn darwin_op_stands_on_level_flat_soles_at_its_zero_pose() {
    let (r, _) = builtin("darwin-op");
    let z = LegJoints::zeros();
    let corners: Vec<Point3<f64>> = Side::BOTH.iter().flat_map(|&s| r.sole_corners_in_ukks(s, &z)).collect();
    let (lo, hi) = corners.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| (a.min(c.z), b.max(c.z)));
    // The URDF writes pi as 3.14159 (2.7e-6 rad): over the 0.104 m foot, < 1 um.
    assert!(hi - lo < 1e-6, "soles level within 1 um: {lo} .. {hi}");
    for s in Side::BOTH {
        let leg = r.leg(s);
        let foot = leg.bbks_from_foot(&z);
        assert!(foot.rotation.angle() < 1e-5, "{s} sole flat: {} rad", foot.rotation.angle());
        // The foot box 0.104 x 0.066 m (research notes), x along the walking direction.
        let c = leg.sole_corners;
        assert!(((c[0].x - c[2].x) - 0.104).abs() < 1e-9 && ((c[1].y - c[0].y) - 0.066).abs() < 1e-9, "{c:?}");
        // Leg length: hip 28.65 mm + thigh 93 + shank 93 + ankle to sole 30 mm (research notes: 0.2447 m).
        assert!((foot.translation.z + 0.2447).abs() < 2e-4, "{}", foot.translation.z);
    }
}

#[test]
fn darwin_op_links_have_inertias_their_size_allows() {
    // The robot.toml's corrections (its comments): times inertia_scale = 1e-3
    // every link's radius of gyration sqrt(I_max / m) is below 0.1 m, the size
    // of Darwin's largest link (the body box, 0.10 x 0.11 x 0.11 m), except
    // the placeholders it lists as point masses: exactly those are above.
    // (A first bar, each link's own largest collision box, was wrong: the hip
    // links MP_THIGH1_* carry a 1 mm placeholder box.)
    let b = BUILTIN_ROBOTS.iter().find(|b| b.name == "darwin-op").unwrap();
    let desc = RobotDescription::from_toml_str(b.description.unwrap(), "robot.toml").unwrap();
    let scale = desc.inertia_scale.unwrap();
    let (_, u) = builtin("darwin-op");
    let mut largest_raw = 0.0f64;
    let mut above = vec![];
    for l in u.links.iter().filter(|l| l.inertial.mass.value > 1e-6) {
        let i = &l.inertial.inertia;
        let m = nalgebra::Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
        let raw = (m.symmetric_eigenvalues().max() / l.inertial.mass.value).sqrt();
        largest_raw = largest_raw.max(raw);
        if raw * scale.sqrt() >= 0.1 {
            above.push(l.name.clone());
        }
    }
    above.sort();
    let mut listed = desc.point_masses.clone();
    listed.sort();
    assert_eq!(above, listed);
    assert!(largest_raw > 1.0, "the URDF as written: {largest_raw} m");
    // In the model: the merged upper body (arms and head at q = 0) below 0.1 m too.
    let (r, _) = builtin("darwin-op");
    let rg = (r.torso.inertia.symmetric_eigenvalues().max() / r.torso.mass).sqrt();
    assert!(rg < 0.1, "upper body {rg} m");
    let unscaled = RobotDescription { inertia_scale: None, ..Default::default() };
    let text = BUILTIN_ROBOTS.iter().find(|b| b.name == "darwin-op").unwrap().urdf;
    let raw = Robot::from_urdf_described(text, &unscaled).unwrap();
    let rg = (raw.torso.inertia.symmetric_eigenvalues().max() / raw.torso.mass).sqrt();
    assert!(rg > 1.0, "the URDF as written: {rg} m");
}

fn refused(text: &str) -> String {
    match Robot::from_urdf_described(text, &RobotDescription::default()) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn urdfs_that_are_not_12_dof_bipeds_are_refused_with_what_was_found() {
    let thesis = renamed_and_reordered();
    // A leg of five joints: its knee fixed.
    let five =
        thesis.replacen(r#"<joint name="LEG_L_KNEE" type="revolute">"#, r#"<joint name="LEG_L_KNEE" type="fixed">"#, 1);
    assert_ne!(five, thesis);
    let e = refused(&five);
    assert!(e.contains("found 1 chain(s) of six moving joints") && e.contains("expected two"), "{e}");
    // Named feet, then the leg's count is the message.
    let desc = RobotDescription::from_toml_str("[feet]\nleft = \"l_foot\"\nright = \"r_foot\"\n", "robot.toml");
    let desc = desc.unwrap();
    let e = Robot::from_urdf_described(&five, &desc).unwrap_err().to_string();
    assert!(e.contains("the left leg") && e.contains("5 moving joint(s)") && e.contains("expected six"), "{e}");
    // Two joints on one axis: the left hip roll turned to pitch.
    let u = urdf_rs::read_from_string(&thesis).unwrap();
    let axis = u.joints.iter().find(|j| j.name == "LEG_L_HIP_ROLL").unwrap().axis.xyz;
    let hip_roll = thesis.find(r#"<joint name="LEG_L_HIP_ROLL""#).unwrap();
    let axis_at = hip_roll + thesis[hip_roll..].find("<axis xyz=").unwrap();
    let end = axis_at + thesis[axis_at..].find("/>").unwrap() + 2;
    let pitched = format!("{}<axis xyz=\"0 1 0\"/>{}", &thesis[..axis_at], &thesis[end..]);
    assert!((axis[0] - 1.0).abs() < 1e-12, "the thesis hip roll turns about x: {axis:?}");
    let e = refused(&pitched);
    assert!(e.contains("1 about x, 4 about y, 1 about z") && e.contains("expected two about x"), "{e}");
    // No box on the foot: the sole cannot be found.
    let text = urdf_rs::read_from_string(&thesis).unwrap();
    let mut text = text;
    for l in &mut text.links {
        if l.name.ends_with("sole") || l.name.ends_with("foot") {
            l.collision.clear();
        }
    }
    let e = refused(&urdf_rs::write_to_string(&text).unwrap());
    assert!(e.contains("has no collision box"), "{e}");
    // Feet swapped in the description.
    let swapped = RobotDescription::from_toml_str("[feet]\nleft = \"r_foot\"\nright = \"l_foot\"\n", "robot.toml");
    let e = Robot::from_urdf_described(&thesis, &swapped.unwrap()).unwrap_err().to_string();
    assert!(e.contains("expected the left foot at +y"), "{e}");
    // A frozen joint that does not exist, and a typo'd key.
    let e = RobotDescription::from_toml_str("[frozen_deg]\nLShoulder = 10\n", "robot.toml").unwrap();
    let e = Robot::from_urdf_described(&thesis, &e).unwrap_err().to_string();
    assert!(e.contains("frozen_deg.LShoulder") && e.contains("no joint"), "{e}");
    let e = RobotDescription::from_toml_str("fet = 1\n", "robot.toml").unwrap_err().to_string();
    assert!(e.contains("robot.toml") && e.contains("fet"), "{e}");
}

#[test]
fn an_unknown_robot_name_lists_the_built_in_ones() {
    let e = Robot::from_name_or_path("darwin").unwrap_err();
    assert!(matches!(e, ModelError::UnknownRobot { .. }), "{e}");
    assert!(e.to_string().contains("thesis, darwin-op"), "{e}");
    assert_eq!(Robot::from_name_or_path("thesis").unwrap().total_mass(), Robot::thesis().total_mass());
}

#[test]
fn wolfgang_op_forward_kinematics_mass_and_standing_pose_match_its_urdf() {
    let (r, u) = builtin("wolfgang-op");
    for side in Side::BOTH {
        assert_eq!(r.leg(side).chain, [1, 0, 2, 3, 4, 5], "{side}: hip yaw first");
    }
    let total: f64 = u.links.iter().map(|l| l.inertial.mass.value).sum();
    assert!((r.total_mass() - total).abs() < 1e-9, "{} vs {total}", r.total_mass());
    assert!((total - 6.117).abs() < 1e-3, "6.1 kg (the issue's figure): {total}");
    // FK of the foot link against the URDF's own transforms, at random poses:
    // relative to the chain's first joint frame, so UKKS's offset drops out.
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    for _ in 0..20 {
        let q = [random_q(&mut rng, &r, Side::Left), random_q(&mut rng, &r, Side::Right)];
        let angle = |name: &str| leg_angle(&r, &q, name);
        let p = urdf_poses(&u, &angle);
        for side in Side::BOTH {
            let leg = r.leg(side);
            let f = leg.frames(&q[side.index()]);
            let first = leg.chain[0];
            let model = f.bbks_from_joint[first].inverse() * f.bbks_from_joint[leg.foot_index()];
            let (a, b) = (&leg.links[first].name, &leg.links[leg.foot_index()].name);
            let urdf = p[a.as_str()].inverse() * p[b.as_str()];
            assert!((model.translation.vector - urdf.translation.vector).norm() < 1e-12, "{side}");
            assert!(model.rotation.angle_to(&urdf.rotation) < 1e-12, "{side}");
        }
    }
    // Standing (knees +-15 deg, robot.toml): both soles flat within 1.3 deg
    // (the URDF's right sole frame is rolled 1.29 deg against its left one,
    // research notes) and their cleat footprints ~0.184 x 0.090 m.
    for side in Side::BOTH {
        let leg = r.leg(side);
        let foot = leg.bbks_from_foot(&r.standing(side));
        let (roll, pitch, _) = foot.rotation.euler_angles();
        assert!(pitch.abs() < 1e-3, "{side} pitch {pitch}");
        assert!(roll.abs() < 1.3f64.to_radians(), "{side} roll {}", roll.to_degrees());
        let c = leg.sole_corners;
        let (lx, ly) = (c[0].x - c[2].x, c[1].y - c[0].y);
        assert!((lx - 0.184).abs() < 0.005 && (ly - 0.090).abs() < 0.005, "{side} footprint {lx} x {ly}");
        // The cleats are the sole: no fall collider of the foot reaches 10 mm.
        let foot_link = &leg.links[leg.foot_index()];
        let sole_from_foot = leg.ankle_from_foot.inverse();
        for g in &foot_link.collisions {
            let z = (sole_from_foot * g.link_from_shape).translation.z;
            assert!(z > 0.010, "{side}: `{}` at {z} m is the sole's", g.name);
        }
    }
}

#[test]
fn without_a_standing_pose_a_tilted_zero_pose_stands_by_ik_on_flat_soles() {
    // Wolfgang-OP's description without its [standing_deg] (knees +-15 deg, the
    // research notes' FK check): the loader finds the stance itself. The
    // independent reference is that note's pose: straight legs at knees +-15 deg.
    let b = BUILTIN_ROBOTS.iter().find(|b| b.name == "wolfgang-op").unwrap();
    let text = b.description.unwrap();
    let cut = text.find("[standing_deg]").unwrap();
    let rest = &text[cut..];
    let end = rest.find("\n\n").map_or(text.len(), |e| cut + e);
    let without = format!("{}{}", &text[..cut], &text[end..]);
    assert!(!without.contains("LKnee"), "{without}");
    let desc = RobotDescription::from_toml_str(&without, "robot.toml").unwrap();
    let r = Robot::from_urdf_described(b.urdf, &desc).unwrap();
    let (described, _) = builtin("wolfgang-op");
    for side in Side::BOTH {
        let q = r.standing(side);
        let want = described.standing(side);
        // The knee: where the notes put it (0.1 deg).
        assert!(
            (q[3] - want[3]).abs() < 0.1f64.to_radians(),
            "{side} knee {} vs {} deg",
            q[3].to_degrees(),
            want[3].to_degrees()
        );
        // The sole flat, level and heading along x (the described pose leaves
        // the right sole's 1.29 deg roll; the IK takes it out at the ankle).
        let foot = r.leg(side).bbks_from_foot(&q);
        assert!(foot.rotation.angle() < 1e-9, "{side}: {} rad", foot.rotation.angle());
        // Hip roll, hip pitch and ankle pitch stay at their zeros; the rest within 2 deg of the notes' pose.
        for k in [0, 2, 4] {
            assert_eq!(q[k], 0.0, "{side} joint {k}");
        }
        for k in [1, 5] {
            assert!(
                (q[k] - want[k]).abs() < 2f64.to_radians(),
                "{side} joint {k}: {} vs {} deg",
                q[k].to_degrees(),
                want[k].to_degrees()
            );
        }
    }
    // A knee range that cannot flatten the sole: refused, saying what to give.
    let stiff = b.urdf.replace(r#"lower="-0.2" upper="2.8""#, r#"lower="-0.2" upper="0.1""#);
    let err = Robot::from_urdf_described(&stiff, &desc).unwrap_err().to_string();
    assert!(err.contains("left sole is tilted") && err.contains("[standing_deg]"), "{err}");
    // A zero pose that is a stance stays the stance: Darwin's.
    let (darwin, _) = builtin("darwin-op");
    for side in Side::BOTH {
        assert_eq!(darwin.standing(side), LegJoints::zeros());
    }
}
