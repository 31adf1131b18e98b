//! Any 12-DOF biped from its URDF, found by its structure, not its names.
//!
//! * **Legs**: the two chains of six revolute joints that end in a link with
//!   no moving joint below it (arms and heads have fewer); or the feet named in
//!   the description. Left is the one at +y in the torso frame.
//! * **Torso** (UKKS): the link where the two chains meet (or the one named),
//!   its frame moved to midway between the legs' first joints; every link not
//!   in a leg (the root above it, arms, head, sensors) is merged into it, the
//!   moving joints among them frozen at their angles ([`RobotDescription`]).
//! * **Roles**: each leg joint's axis in the torso frame at q = 0 names it:
//!   about z the hip yaw, about x the hip roll and (the second one down the
//!   chain) the ankle roll, about y the hip pitch, knee and ankle pitch in
//!   chain order. Whatever order the chain has them in, the model keeps the
//!   joints in thesis order ([`crate::Leg::chain`]).
//! * **Links**: each leg link with every link fixed below it merged in.
//! * **Sole** (foot frame): a link fixed to the foot whose name contains
//!   `sole` and whose first collision is a box, as the thesis robot has; else
//!   the foot's lowest collision box: origin at the centre of its bottom face,
//!   z along the box axis nearest the torso's z (up), x along the one nearest
//!   the torso's x (forward), the box moved from the foot onto the sole.

use crate::robot::{Tree, joint_info, link_inertial, pose_of};
use crate::{Geom, JointInfo, Leg, LegJoints, LinkInertial, ModelError, Robot, RobotDescription, Shape, Side};
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::collections::{HashMap, HashSet};
use urdf_rs::JointType;

fn not_a_biped(message: impl Into<String>) -> ModelError {
    ModelError::NotABiped { message: message.into() }
}

fn moving(j: &urdf_rs::Joint) -> bool {
    matches!(j.joint_type, JointType::Revolute | JointType::Continuous | JointType::Prismatic)
}

/// The joint's motion at `value` (rad, or m for a prismatic joint).
fn motion(j: &urdf_rs::Joint, value: f64) -> Isometry3<f64> {
    let a = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
    match j.joint_type {
        JointType::Revolute | JointType::Continuous if value != 0.0 => {
            Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_scaled_axis(a.normalize() * value))
        }
        JointType::Prismatic if value != 0.0 => {
            Isometry3::from_parts(Translation3::from(a.normalize() * value), UnitQuaternion::identity())
        }
        _ => Isometry3::identity(),
    }
}

/// The composite of rigidly joined links, in the first one's frame: masses
/// summed, the centre of mass their weighted mean, the inertia tensors moved
/// to it (parallel axes), the geometry carried along. One link alone is
/// returned as it is.
fn merge(mut parts: Vec<(LinkInertial, Isometry3<f64>)>) -> LinkInertial {
    if parts.len() == 1 && parts[0].1 == Isometry3::identity() {
        return parts.pop().expect("one part").0;
    }
    let mass: f64 = parts.iter().map(|(l, _)| l.mass).sum();
    let com = if mass > 0.0 {
        Point3::from(parts.iter().map(|(l, t)| (t * l.com).coords * l.mass).sum::<Vector3<f64>>() / mass)
    } else {
        parts[0].0.com
    };
    let mut inertia = Matrix3::zeros();
    for (l, t) in &parts {
        let r = t.rotation.to_rotation_matrix();
        let d = (t * l.com) - com;
        inertia += r.matrix() * l.inertia * r.matrix().transpose()
            + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * l.mass;
    }
    let carry = |gs: &[Geom], t: &Isometry3<f64>| {
        gs.iter().map(|g| Geom { link_from_shape: t * g.link_from_shape, ..g.clone() }).collect::<Vec<_>>()
    };
    let visuals = parts.iter().flat_map(|(l, t)| carry(&l.visuals, t)).collect();
    let collisions = parts.iter().flat_map(|(l, t)| carry(&l.collisions, t)).collect();
    LinkInertial { name: parts[0].0.name.clone(), mass, com, inertia, visuals, collisions }
}

/// Which body a link belongs to: the torso, or a leg link by (side, role).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Group {
    Torso,
    Leg(usize, usize),
}

pub(crate) fn from_urdf_generic(urdf: &urdf_rs::Robot, desc: &RobotDescription) -> Result<Robot, ModelError> {
    let tree = Tree::new(urdf)?;
    let file = "robot.toml";
    let described = |message: String| ModelError::Description { file: file.to_string(), message };
    let scale = desc.inertia_scale.unwrap_or(1.0);
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    for j in &urdf.joints {
        children.entry(j.parent.link.as_str()).or_default().push(j);
        if matches!(j.joint_type, JointType::Floating | JointType::Planar | JointType::Spherical) {
            return Err(not_a_biped(format!(
                "joint `{}` is {:?}: expected revolute, continuous, prismatic or fixed joints only",
                j.name, j.joint_type
            )));
        }
    }
    for name in desc.frozen_deg.keys() {
        match tree.joints.get(name.as_str()) {
            None => return Err(described(format!("`frozen_deg.{name}`: the URDF has no joint `{name}`"))),
            Some(j) if !moving(j) => return Err(described(format!("`frozen_deg.{name}`: joint `{name}` is fixed"))),
            Some(_) => {}
        }
    }
    for name in &desc.point_masses {
        if !tree.links.contains_key(name.as_str()) {
            return Err(described(format!("`point_masses`: the URDF has no link `{name}`")));
        }
    }
    // Every link's pose in the root frame, leg joints at 0 and the others at
    // their frozen angles; breadth first, in file order.
    let mut root_from: HashMap<&str, Isometry3<f64>> = HashMap::new();
    root_from.insert(tree.root.name.as_str(), Isometry3::identity());
    let mut queue = vec![tree.root.name.as_str()];
    while let Some(l) = queue.pop() {
        for j in children.get(l).into_iter().flatten() {
            let origin = pose_of(&format!("joint `{}`", j.name), "origin", &j.origin)?;
            let value = desc.frozen_deg.get(&j.name).map_or(0.0, |d| d.to_radians());
            root_from.insert(j.child.link.as_str(), root_from[l] * origin * motion(j, value));
            queue.push(j.child.link.as_str());
        }
    }
    // The joints from the root down to a link.
    let path = |link: &str| -> Vec<&urdf_rs::Joint> {
        let mut p = Vec::new();
        let mut cur = link;
        while let Some(j) = tree.parent_of.get(cur) {
            p.push(*j);
            cur = j.parent.link.as_str();
        }
        p.reverse();
        p
    };
    let moves_below = |link: &str| -> bool {
        let mut stack = vec![link];
        while let Some(l) = stack.pop() {
            for j in children.get(l).into_iter().flatten() {
                if moving(j) {
                    return true;
                }
                stack.push(j.child.link.as_str());
            }
        }
        false
    };

    // The feet.
    let feet: [String; 2] = match &desc.feet {
        Some(f) => {
            for (key, l) in [("left", &f.left), ("right", &f.right)] {
                if !tree.links.contains_key(l.as_str()) {
                    return Err(described(format!("`feet.{key}` = \"{l}\": the URDF has no link `{l}`")));
                }
            }
            [f.left.clone(), f.right.clone()]
        }
        None => {
            let ends: Vec<&str> = urdf
                .joints
                .iter()
                .filter(|j| moving(j))
                .map(|j| j.child.link.as_str())
                .filter(|l| path(l).iter().filter(|j| moving(j)).count() == 6 && !moves_below(l))
                .collect();
            if ends.len() != 2 {
                return Err(not_a_biped(format!(
                    "found {} chain(s) of six moving joints ending in a link with none below it ({}); expected \
                     two, the legs (name the feet in robot.toml: [feet] left = \"...\", right = \"...\")",
                    ends.len(),
                    if ends.is_empty() { "none".to_string() } else { ends.join(", ") }
                )));
            }
            [ends[0].to_string(), ends[1].to_string()]
        }
    };
    let paths = [path(&feet[0]), path(&feet[1])];
    // The torso: where the two paths part (or the one named).
    let torso_name: String = match &desc.torso {
        Some(t) => {
            if !tree.links.contains_key(t.as_str()) {
                return Err(described(format!("`torso` = \"{t}\": the URDF has no link `{t}`")));
            }
            t.clone()
        }
        None => {
            let common = paths[0].iter().zip(&paths[1]).take_while(|(a, b)| a.name == b.name).count();
            if common == 0 { tree.root.name.clone() } else { paths[0][common - 1].child.link.clone() }
        }
    };
    // The torso hangs from the root through fixed joints only.
    if let Some(j) = path(&torso_name).iter().find(|j| moving(j)) {
        return Err(not_a_biped(format!(
            "the legs meet at link `{torso_name}`, below the moving joint `{}`: expected the torso to hang from \
             the root link through fixed joints only",
            j.name
        )));
    }
    let torso_from_root = root_from[torso_name.as_str()].inverse();
    // Left is +y in the torso frame.
    let y = |foot: &str| (torso_from_root * root_from[foot]).translation.vector.y;
    let feet = if y(&feet[0]) >= y(&feet[1]) {
        feet
    } else if desc.feet.is_some() {
        return Err(described(format!(
            "`feet.left` = \"{}\" is at y = {:.4} m in the torso frame, right of `feet.right` = \"{}\" at {:.4} m: \
             expected the left foot at +y (the torso frame's y points to the robot's left)",
            feet[0],
            y(&feet[0]),
            feet[1],
            y(&feet[1])
        )));
    } else {
        [feet[1].clone(), feet[0].clone()]
    };

    // Each leg: the joints below the torso, six revolute ones, their roles.
    let mut legs_joints: Vec<Vec<&urdf_rs::Joint>> = Vec::new();
    let mut roles: Vec<[usize; 6]> = Vec::new();
    for (s, foot) in feet.iter().enumerate() {
        let side = Side::BOTH[s];
        let full = path(foot);
        let below: Vec<&urdf_rs::Joint> = match full.iter().position(|j| j.parent.link == torso_name) {
            Some(i) => full[i..].to_vec(),
            None => {
                return Err(not_a_biped(format!(
                    "the {side} foot `{foot}` does not hang from the torso `{torso_name}`"
                )));
            }
        };
        let movers: Vec<&urdf_rs::Joint> = below.iter().copied().filter(|j| moving(j)).collect();
        if movers.len() != 6 {
            return Err(not_a_biped(format!(
                "the {side} leg (torso `{torso_name}` to foot `{foot}`) has {} moving joint(s) ({}): expected six",
                movers.len(),
                movers.iter().map(|j| j.name.as_str()).collect::<Vec<_>>().join(", ")
            )));
        }
        if let Some(j) = movers.iter().find(|j| j.joint_type != JointType::Revolute) {
            return Err(ModelError::JointType {
                joint: j.name.clone(),
                found: format!("{:?}", j.joint_type).to_lowercase(),
                expected: "revolute (a leg joint with limits)",
            });
        }
        for j in &movers {
            if desc.frozen_deg.contains_key(&j.name) {
                return Err(described(format!(
                    "`frozen_deg.{}`: joint `{}` is a joint of the {side} leg, which walks",
                    j.name, j.name
                )));
            }
        }
        // The axis in the torso frame at q = 0: which of x (roll), y (pitch), z (yaw).
        let mut about: [Vec<usize>; 3] = Default::default();
        let mut described_axes = Vec::new();
        for (i, j) in movers.iter().enumerate() {
            let a = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
            let n = a.norm();
            if !(n.is_finite() && n > 1e-9) {
                return Err(ModelError::InvalidValue {
                    element: format!("joint `{}`", j.name),
                    field: "axis xyz norm".into(),
                    value: n,
                    expected: "a non-zero axis",
                });
            }
            let w = (torso_from_root * root_from[j.child.link.as_str()]).rotation * (a / n);
            let c = w.iamax();
            described_axes.push(format!("`{}` ({:+.2}, {:+.2}, {:+.2})", j.name, w.x, w.y, w.z));
            if w[c].abs() < 0.8 {
                return Err(not_a_biped(format!(
                    "joint `{}` of the {side} leg turns about ({:.3}, {:.3}, {:.3}) in the torso frame: expected \
                     an axis within 37 deg of the torso's x, y or z",
                    j.name, w.x, w.y, w.z
                )));
            }
            about[c].push(i);
        }
        if about[0].len() != 2 || about[1].len() != 3 || about[2].len() != 1 {
            return Err(not_a_biped(format!(
                "the {side} leg's joint axes in the torso frame are {}: {} about x, {} about y, {} about z; \
                 expected two about x (hip roll, ankle roll), three about y (hip pitch, knee, ankle pitch) and \
                 one about z (hip yaw)",
                described_axes.join(", "),
                about[0].len(),
                about[1].len(),
                about[2].len()
            )));
        }
        // role -> chain position
        let pos = [about[0][0], about[2][0], about[1][0], about[1][1], about[1][2], about[0][1]];
        if !(pos[0] < pos[3] && pos[1] < pos[3] && pos[3] < pos[5]) {
            return Err(not_a_biped(format!(
                "the {side} leg's chain is {}: expected the hip roll and yaw above the knee and the ankle roll \
                 below it",
                movers.iter().map(|j| j.name.as_str()).collect::<Vec<_>>().join(" -> ")
            )));
        }
        let mut chain = [0usize; 6];
        for (role, &p) in pos.iter().enumerate() {
            chain[p] = role;
        }
        legs_joints.push(below);
        roles.push(chain);
    }
    let leg_joint: HashMap<&str, (usize, usize)> = (0..2)
        .flat_map(|s| {
            let movers: Vec<&&urdf_rs::Joint> = legs_joints[s].iter().filter(|j| moving(j)).collect();
            let chain = roles[s];
            (0..6).map(move |i| (movers[i].name.as_str(), (s, chain[i]))).collect::<Vec<_>>()
        })
        .collect();

    // Every link's body: walking up, the first leg joint met names it.
    let group_of = |link: &str| -> Group {
        let mut cur = link;
        while let Some(j) = tree.parent_of.get(cur) {
            if let Some(&(s, k)) = leg_joint.get(j.name.as_str()) {
                return Group::Leg(s, k);
            }
            cur = j.parent.link.as_str();
        }
        Group::Torso
    };
    let base_of = |g: Group| -> String {
        match g {
            Group::Torso => torso_name.clone(),
            Group::Leg(s, k) => legs_joints[s]
                .iter()
                .find(|j| leg_joint.get(j.name.as_str()) == Some(&(s, k)))
                .expect("a leg joint")
                .child
                .link
                .clone(),
        }
    };
    let mut parts: HashMap<Group, Vec<(LinkInertial, Isometry3<f64>)>> = HashMap::new();
    // The base link first, then the others in file order.
    let mut order: Vec<&urdf_rs::Link> = Vec::new();
    let bases: HashSet<String> = std::iter::once(Group::Torso)
        .chain((0..2).flat_map(|s| (0..6).map(move |k| Group::Leg(s, k))))
        .map(base_of)
        .collect();
    order.extend(urdf.links.iter().filter(|l| bases.contains(&l.name)));
    order.extend(urdf.links.iter().filter(|l| !bases.contains(&l.name)));
    for l in order {
        let g = group_of(&l.name);
        let base = base_of(g);
        let t = relative(&tree, &desc.frozen_deg, &base, &l.name)
            .unwrap_or_else(|| root_from[base.as_str()].inverse() * root_from[l.name.as_str()]);
        // Drawn by its collision shapes when no visual is drawable (meshes),
        // link by link (a merged body may mix both).
        let mut inertial = with_visuals(link_inertial(l, &tree.materials, scale)?);
        if desc.point_masses.contains(&l.name) {
            inertial.inertia = Matrix3::zeros();
        }
        parts.entry(g).or_default().push((inertial, t));
    }

    // UKKS: the torso frame moved to midway between the legs' first joints.
    let first_origin = |s: usize| -> Result<Isometry3<f64>, ModelError> {
        let mut acc: Option<Isometry3<f64>> = None;
        for j in &legs_joints[s] {
            let o = pose_of(&format!("joint `{}`", j.name), "origin", &j.origin)?;
            acc = Some(acc.map_or(o, |a| a * o));
            if moving(j) {
                break;
            }
        }
        Ok(acc.expect("a leg has joints"))
    };
    let (o_l, o_r) = (first_origin(0)?, first_origin(1)?);
    let mid = (o_l.translation.vector + o_r.translation.vector) / 2.0;
    let ukks_from_torso: Option<Isometry3<f64>> =
        (mid != Vector3::zeros()).then(|| Isometry3::from_parts(Translation3::from(-mid), UnitQuaternion::identity()));

    let torso = {
        let mut tp = parts.remove(&Group::Torso).expect("the torso link is in its group");
        if let Some(u) = ukks_from_torso {
            for (_, t) in tp.iter_mut() {
                *t = u * *t;
            }
        }
        with_visuals(merge(tp))
    };
    if torso.mass <= 0.0 || torso.mass.is_nan() {
        return Err(ModelError::NoMass { link: torso.name.clone(), mass: torso.mass });
    }

    let mut legs = Vec::with_capacity(2);
    for s in 0..2 {
        let side = Side::BOTH[s];
        let chain = roles[s];
        // Joint infos with the fixed joints before each composed into its origin.
        let mut infos: [Option<JointInfo>; 6] = Default::default();
        let mut acc: Option<Isometry3<f64>> = ukks_from_torso;
        let mut i = 0;
        for j in &legs_joints[s] {
            let o = pose_of(&format!("joint `{}`", j.name), "origin", &j.origin)?;
            let o = acc.map_or(o, |a| a * o);
            if moving(j) {
                infos[chain[i]] = Some(joint_info(j, o)?);
                acc = None;
                i += 1;
            } else {
                acc = Some(o);
            }
        }
        let joints: [JointInfo; 6] = infos.map(|j| j.expect("six leg joints"));
        let foot_role = chain[5];
        let mut links: [Option<LinkInertial>; 6] = Default::default();
        let mut sole_found = None;
        for k in 0..6 {
            let mut p = parts.remove(&Group::Leg(s, k)).expect("every leg link is in its group");
            if k == foot_role {
                let named = desc.soles.as_ref().map(|so| if s == 0 { so.left.as_str() } else { so.right.as_str() });
                sole_found = Some(match named {
                    Some(name) => sole_at_frame(&mut p, side, name, desc.sole_band_mm.unwrap_or(2.0) * 1e-3)?,
                    None => take_sole(
                        &mut p,
                        side,
                        &torso_from_root,
                        &root_from[base_of(Group::Leg(s, k)).as_str()],
                        &tree,
                    )?,
                });
            }
            let l = with_visuals(merge(p));
            if l.mass <= 0.0 || l.mass.is_nan() {
                return Err(ModelError::NoMass { link: l.name.clone(), mass: l.mass });
            }
            links[k] = Some(l);
        }
        let links: [LinkInertial; 6] = links.map(|l| l.expect("six links"));
        let (sole, ankle_from_foot) = sole_found.expect("the foot was visited");
        let (sole_corners, sole_z) = Robot::sole_rectangle(&sole)?;
        let origin1 = joints[chain[0]].parent_from_joint;
        let ukks_from_bbks = Isometry3::from_parts(origin1.translation, UnitQuaternion::identity());
        let bbks_from_joint1_origin = ukks_from_bbks.inverse() * origin1;
        let reach_bound =
            chain[1..].iter().map(|&k| joints[k].parent_from_joint.translation.vector.norm()).sum::<f64>()
                + ankle_from_foot.translation.vector.norm();
        legs.push(Leg {
            side,
            joints,
            links,
            chain,
            sole,
            ukks_from_bbks,
            bbks_from_joint1_origin,
            ankle_from_foot,
            sole_corners,
            sole_z,
            reach_bound,
        });
    }
    let [left, right]: [Leg; 2] = legs.try_into().expect("two legs");
    // The standing pose, by joint name.
    let mut standing = [LegJoints::zeros(); 2];
    for (name, deg) in &desc.standing_deg {
        let found = [&left, &right]
            .iter()
            .enumerate()
            .find_map(|(s, leg)| leg.joints.iter().position(|j| &j.name == name).map(|k| (s, k)));
        let Some((s, k)) = found else {
            return Err(described(format!("`standing_deg.{name}`: `{name}` is not one of the twelve leg joints")));
        };
        standing[s][k] = deg.to_radians();
    }
    // No standing pose given and q = 0 is not one (a sole tilted at q = 0, as
    // Wolfgang-OP's are by its hyperextended knees): a flat-footed stance by IK.
    if desc.standing_deg.is_empty() {
        for (s, leg) in [&left, &right].into_iter().enumerate() {
            let tilt = tilt_rad(&leg.bbks_from_foot(&LegJoints::zeros()));
            if tilt > STANDING_TILT_TOLERANCE_RAD {
                standing[s] = standing_by_ik(leg).ok_or_else(|| {
                    described(format!(
                        "the {} sole is tilted {:.2} deg at q = 0 and no knee angle within its range flattens it \
                         (IK, the hip and ankle pitch at 0): give the standing pose as [standing_deg]",
                        leg.side,
                        tilt.to_degrees()
                    ))
                })?;
            }
        }
    }
    Ok(Robot { name: desc.name.clone().unwrap_or_else(|| urdf.name.clone()), torso, legs: [left, right], standing })
}

/// A sole tilt (rad) below which q = 0 counts as a flat-footed stance (0.1 deg:
/// Darwin-OP's URDF writes pi as 3.14159, 2.7e-6 rad).
const STANDING_TILT_TOLERANCE_RAD: f64 = 0.1 * std::f64::consts::PI / 180.0;

/// How far a sole frame's z axis leans from BBKS z (rad).
fn tilt_rad(bbks_from_foot: &Isometry3<f64>) -> f64 {
    (bbks_from_foot.rotation * Vector3::z()).angle(&Vector3::z())
}

/// The standing pose of a leg whose zero pose is not one (issue 26): hip roll,
/// hip pitch and ankle pitch at their zeros, the knee where the sole is not
/// pitched (a hyperextended zero pose straightened: Wolfgang-OP's knees at
/// 15 deg, the research notes' pose), then the knee, the ankle roll and the hip
/// yaw solved together (Newton, finite-difference Jacobian of the forward
/// kinematics) for a sole flat, level and heading along BBKS x. `None` if no
/// knee angle in its range unpitches the sole, Newton does not converge, or a
/// joint leaves its range.
fn standing_by_ik(leg: &Leg) -> Option<LegJoints> {
    const KNEE: usize = 3;
    let zero = LegJoints::zeros();
    let with_knee = |knee: f64| {
        let mut q = zero;
        q[KNEE] = knee;
        q
    };
    // The sole's pitch: how far its forward axis leaves the BBKS xy plane.
    let pitch = |q: &LegJoints| (leg.bbks_from_foot(q).rotation * Vector3::x()).z;
    // The unpitching knee angle nearest 0: a 0.5 deg scan over the knee's range, then bisection.
    let (lo, hi) =
        (leg.joints[KNEE].lower.max(-std::f64::consts::PI), leg.joints[KNEE].upper.min(std::f64::consts::PI));
    let steps = (((hi - lo) / 0.5f64.to_radians()).ceil() as usize).max(2);
    let grid: Vec<f64> = (0..=steps).map(|i| lo + (hi - lo) * i as f64 / steps as f64).collect();
    let (mut a, mut b) = grid
        .windows(2)
        .filter(|w| pitch(&with_knee(w[0])).signum() != pitch(&with_knee(w[1])).signum())
        .map(|w| (w[0], w[1]))
        .min_by(|x, y| x.0.abs().min(x.1.abs()).total_cmp(&y.0.abs().min(y.1.abs())))?;
    for _ in 0..60 {
        let m = (a + b) / 2.0;
        if pitch(&with_knee(m)).signum() == pitch(&with_knee(a)).signum() { a = m } else { b = m }
    }
    let mut q = with_knee((a + b) / 2.0);
    // Flat, level, heading along x: knee, ankle roll, hip yaw (thesis order 3, 5, 1).
    let residual = |q: &LegJoints| {
        let r = leg.bbks_from_foot(q).rotation.inverse().scaled_axis();
        nalgebra::Vector3::new(r.x, r.y, r.z)
    };
    let free = [KNEE, 5, 1];
    for _ in 0..50 {
        let r = residual(&q);
        if r.norm() < 1e-13 {
            break;
        }
        let mut jac = Matrix3::zeros();
        for (c, &k) in free.iter().enumerate() {
            let mut qh = q;
            qh[k] += 1e-7;
            jac.set_column(c, &((residual(&qh) - r) / 1e-7));
        }
        let dq = jac.lu().solve(&(-r))?;
        for (c, &k) in free.iter().enumerate() {
            q[k] += dq[c].clamp(-0.2, 0.2);
        }
    }
    (residual(&q).norm() < 1e-9 && leg.limit_violation(&q).is_none()).then_some(q)
}

/// `base` from `link` when `link` hangs below `base`: the joints' origins (and
/// frozen motions) composed down the tree, identity for the link itself; `None`
/// when it does not (a link above the torso).
fn relative(
    tree: &Tree,
    frozen_deg: &std::collections::BTreeMap<String, f64>,
    base: &str,
    link: &str,
) -> Option<Isometry3<f64>> {
    let mut joints = Vec::new();
    let mut cur = link;
    while cur != base {
        let j = tree.parent_of.get(cur)?;
        joints.push(*j);
        cur = j.parent.link.as_str();
    }
    let mut acc: Option<Isometry3<f64>> = None;
    for j in joints.iter().rev() {
        let o = pose_of(&format!("joint `{}`", j.name), "origin", &j.origin).ok()?;
        let value = frozen_deg.get(&j.name).map_or(0.0, |d| d.to_radians());
        let o = if value != 0.0 { o * motion(j, value) } else { o };
        acc = Some(acc.map_or(o, |a| a * o));
    }
    Some(acc.unwrap_or_else(Isometry3::identity))
}

/// A link drawn by nothing the viewer can show (its visuals are meshes) is
/// drawn by its collision shapes.
fn with_visuals(mut l: LinkInertial) -> LinkInertial {
    if l.visuals.is_empty() {
        l.visuals = l.collisions.clone();
    }
    l
}

/// The lowest point of a shape and, when it is within `touch` of `plane_z`,
/// its contact points' (x, y), all in the frame `frame_from_shape` maps into.
fn lowest_and_contacts(g: &Geom, frame_from_link: &Isometry3<f64>) -> (f64, Vec<(f64, f64)>, f64) {
    let t = frame_from_link * g.link_from_shape;
    match g.shape {
        Shape::Box { size } => {
            let h = size / 2.0;
            let pts: Vec<Point3<f64>> = (0..8)
                .map(|c| {
                    t * Point3::new(
                        if c & 1 == 0 { -h.x } else { h.x },
                        if c & 2 == 0 { -h.y } else { h.y },
                        if c & 4 == 0 { -h.z } else { h.z },
                    )
                })
                .collect();
            let low = pts.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
            let touching = pts.iter().filter(|p| p.z < low + 1e-9).map(|p| (p.x, p.y)).collect();
            (low, touching, 0.0)
        }
        Shape::Sphere { radius } => {
            let c = t * Point3::origin();
            (c.z - radius, vec![(c.x, c.y)], 0.0)
        }
        Shape::Cylinder { radius, length } => {
            let a = t.rotation * Vector3::z();
            let c = t * Point3::origin();
            let ends = [c + a * (length / 2.0), c - a * (length / 2.0)];
            let lateral = radius * (1.0 - a.z * a.z).max(0.0).sqrt();
            let low = ends.iter().map(|p| p.z).fold(f64::INFINITY, f64::min) - lateral;
            let lowest_end = if ends[0].z <= ends[1].z { ends[0] } else { ends[1] };
            (low, vec![(lowest_end.x, lowest_end.y)], radius)
        }
    }
}

/// The sole at a named frame link fixed to the foot (module docs): the
/// rectangle around the contact points of the shapes within 1 mm of its
/// plane; every shape within `band_m` of it leaves the foot's fall colliders.
fn sole_at_frame(
    parts: &mut [(LinkInertial, Isometry3<f64>)],
    side: Side,
    name: &str,
    band_m: f64,
) -> Result<(LinkInertial, Isometry3<f64>), ModelError> {
    let foot = parts[0].0.name.clone();
    let Some(i) = parts.iter().position(|(l, _)| l.name == name) else {
        return Err(ModelError::Description {
            file: "robot.toml".into(),
            message: format!("`soles.{}` = \"{name}\": not a link fixed to the {side} foot `{foot}`", side.name()),
        });
    };
    // The plane: the frame's axes at the foot's lowest collision point (the
    // shapes physics sees; a URDF's frame may sit a little off them).
    let named_from_foot = parts[i].1.inverse();
    let lowest = parts
        .iter()
        .flat_map(|(l, t)| l.collisions.iter().map(move |g| lowest_and_contacts(g, &(named_from_foot * t)).0))
        .fold(f64::INFINITY, f64::min);
    if !lowest.is_finite() {
        return Err(not_a_biped(format!(
            "the {side} foot `{foot}` (with the links fixed to it) has no collision shape"
        )));
    }
    let foot_from_sole = parts[i].1 * Isometry3::translation(0.0, 0.0, lowest);
    let sole_from_foot = foot_from_sole.inverse();
    let mut xs = (f64::INFINITY, f64::NEG_INFINITY);
    let mut ys = (f64::INFINITY, f64::NEG_INFINITY);
    for (l, t) in parts.iter_mut() {
        let sole_from_link = sole_from_foot * *t;
        l.collisions.retain(|g| {
            let (low, contacts, r) = lowest_and_contacts(g, &sole_from_link);
            if low <= 1e-3 {
                for (x, y) in contacts {
                    xs = (xs.0.min(x - r), xs.1.max(x + r));
                    ys = (ys.0.min(y - r), ys.1.max(y + r));
                }
            }
            low > band_m
        });
    }
    if !(xs.0 < xs.1 && ys.0 < ys.1) {
        return Err(not_a_biped(format!(
            "the {side} foot `{foot}`'s lowest collision shapes (within 1 mm of its lowest point, under the sole \
             frame `{name}`) span no rectangle: expected at least two contact points apart in x and in y"
        )));
    }
    let (cx, cy) = ((xs.0 + xs.1) / 2.0, (ys.0 + ys.1) / 2.0);
    let h = band_m.max(1e-3);
    let sole = LinkInertial {
        name: format!("{name}_contact"),
        mass: 0.0,
        com: Point3::origin(),
        inertia: Matrix3::zeros(),
        visuals: vec![],
        collisions: vec![Geom {
            name: format!("{name}_contact"),
            link_from_shape: Isometry3::translation(cx, cy, h / 2.0),
            shape: Shape::Box { size: Vector3::new(xs.1 - xs.0, ys.1 - ys.0, h) },
            rgba: None,
        }],
    };
    Ok((sole, foot_from_sole))
}

/// Takes the sole out of the foot's parts: a link named `*sole*` whose first
/// collision is a box (module docs), else the lowest collision box, which
/// becomes a massless sole link of its own. Returns it with the foot link's
/// frame from the sole frame.
fn take_sole(
    parts: &mut Vec<(LinkInertial, Isometry3<f64>)>,
    side: Side,
    torso_from_root: &Isometry3<f64>,
    root_from_foot: &Isometry3<f64>,
    tree: &Tree,
) -> Result<(LinkInertial, Isometry3<f64>), ModelError> {
    let named = parts.iter().skip(1).position(|(l, _)| {
        l.name.to_lowercase().contains("sole")
            && matches!(l.collisions.first().map(|g| &g.shape), Some(Shape::Box { .. }))
    });
    if let Some(i) = named {
        let (sole, t) = parts.remove(i + 1);
        return Ok((sole, t));
    }
    // The lowest box, in the torso frame at q = 0.
    let torso_from_foot = torso_from_root * root_from_foot;
    let mut best: Option<(f64, usize, usize)> = None;
    for (pi, (l, t)) in parts.iter().enumerate() {
        for (gi, g) in l.collisions.iter().enumerate() {
            let Shape::Box { size } = g.shape else { continue };
            let h = size / 2.0;
            let low = (0..8)
                .map(|c| {
                    let corner = Point3::new(
                        if c & 1 == 0 { -h.x } else { h.x },
                        if c & 2 == 0 { -h.y } else { h.y },
                        if c & 4 == 0 { -h.z } else { h.z },
                    );
                    (torso_from_foot * t * g.link_from_shape * corner).z
                })
                .fold(f64::INFINITY, f64::min);
            if best.is_none_or(|(b, _, _)| low < b - 1e-12) {
                best = Some((low, pi, gi));
            }
        }
    }
    let foot = &parts[0].0.name;
    let Some((_, pi, gi)) = best else {
        return Err(not_a_biped(format!(
            "the {side} foot `{foot}` (with the links fixed to it) has no collision box: expected one, whose \
             bottom face is the sole"
        )));
    };
    let box_geom = parts[pi].0.collisions.remove(gi);
    let Shape::Box { size } = box_geom.shape else { unreachable!("chosen as a box") };
    let foot_from_box = parts[pi].1 * box_geom.link_from_shape;
    // The box's axes in the torso frame: z the one nearest up, x nearest forward.
    let r = (torso_from_foot * foot_from_box).rotation.to_rotation_matrix();
    let col = |i: usize| r.matrix().column(i).into_owned();
    let zi = (0..3).max_by(|&a, &b| col(a).z.abs().total_cmp(&col(b).z.abs())).expect("three axes");
    let xi = (0..3).filter(|&i| i != zi).max_by(|&a, &b| col(a).x.abs().total_cmp(&col(b).x.abs())).expect("two axes");
    let yi = 3 - zi - xi;
    let unit = |i: usize, sign: f64| {
        let mut v = Vector3::zeros();
        v[i] = sign;
        v
    };
    let ez = unit(zi, col(zi).z.signum());
    let ex = unit(xi, col(xi).x.signum());
    let ey = ez.cross(&ex);
    let box_from_sole_rot = Rotation3::from_basis_unchecked(&[ex, ey, ez]);
    let (hx, hy, hz) = (size[xi] / 2.0, size[yi] / 2.0, size[zi] / 2.0);
    let box_from_sole =
        Isometry3::from_parts(Translation3::from(-ez * hz), UnitQuaternion::from_rotation_matrix(&box_from_sole_rot));
    let foot_from_sole = foot_from_box * box_from_sole;
    let prefix = side.prefix();
    let mut name = format!("{prefix}_sole_box");
    while tree.links.contains_key(name.as_str()) {
        name.push('_');
    }
    let sole = LinkInertial {
        name,
        mass: 0.0,
        com: Point3::origin(),
        inertia: Matrix3::zeros(),
        visuals: vec![],
        collisions: vec![Geom {
            name: box_geom.name.clone(),
            link_from_shape: Isometry3::translation(0.0, 0.0, hz),
            shape: Shape::Box { size: Vector3::new(2.0 * hx, 2.0 * hy, 2.0 * hz) },
            rgba: None,
        }],
    };
    Ok((sole, foot_from_sole))
}
