//! Loading and validating the robot from a URDF.

use crate::kinematics::LegFrames;
use crate::{LegJoints, ModelError, SOLE_JOINT, Side, THESIS_URDF, TORSO_LINK, joint_name};
use nalgebra::{Isometry3, Matrix3, Point2, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// Geometry of a visual or collision element, SI.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A box with the given full side lengths, m.
    Box {
        /// Side lengths along the shape's x, y, z, m.
        size: Vector3<f64>,
    },
    /// A cylinder along the shape's z axis.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length, m.
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
}

/// A visual or collision element of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct Geom {
    /// The element's name in the URDF (may be empty).
    pub name: String,
    /// Pose of the shape in its link's frame.
    pub link_from_shape: Isometry3<f64>,
    /// The shape.
    pub shape: Shape,
    /// Colour (RGBA, 0..1) when the URDF gives one.
    pub rgba: Option<[f64; 4]>,
}

/// A link's mass properties and geometry, in the link's own frame.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkInertial {
    /// URDF link name.
    pub name: String,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: Point3<f64>,
    /// Inertia tensor about the centre of mass, in the link frame's axes, kg m^2.
    pub inertia: Matrix3<f64>,
    /// Visual elements.
    pub visuals: Vec<Geom>,
    /// Collision elements.
    pub collisions: Vec<Geom>,
}

/// One revolute joint of a leg.
#[derive(Debug, Clone, PartialEq)]
pub struct JointInfo {
    /// URDF joint name, e.g. `l_knee`.
    pub name: String,
    /// The joint origin: parent link frame from the joint (child link) frame at q = 0.
    pub parent_from_joint: Isometry3<f64>,
    /// Rotation axis in the joint frame (unit).
    pub axis: Unit<Vector3<f64>>,
    /// Lower limit of delta, rad.
    pub lower: f64,
    /// Upper limit of delta, rad.
    pub upper: f64,
    /// Effort (torque) limit, N m.
    pub effort: f64,
    /// Velocity limit, rad/s.
    pub velocity: f64,
}

/// One leg: the chain from the torso (UKKS) to the foot (sole) frame.
#[derive(Debug, Clone)]
pub struct Leg {
    /// Which leg.
    pub side: Side,
    /// The six revolute joints by role, in thesis order (hip roll, hip yaw, hip
    /// pitch, knee, ankle pitch, ankle roll) whatever order the chain has them in.
    pub joints: [JointInfo; 6],
    /// The links moved by the joints (`links[k]` is joint k's child, with the
    /// links fixed to it merged in), by role as `joints`.
    pub links: [LinkInertial; 6],
    /// The joints' order along the chain from the torso to the foot: `chain[i]`
    /// is the role (index into `joints`) of the i-th joint from the torso. The
    /// thesis robot's is `[0, 1, 2, 3, 4, 5]`; a hip-yaw-first robot's (Darwin-OP,
    /// Wolfgang-OP) `[1, 0, 2, 3, 4, 5]`. `joints[k].parent_from_joint` is relative
    /// to the frame of the joint before it on the chain (the torso for the first).
    pub chain: [usize; 6],
    /// The sole link (the foot frame), fixed to `links[5]`; may be massless.
    pub sole: LinkInertial,
    /// UKKS from BBKS: a pure translation to the origin of the chain's first
    /// joint (the thesis robot's hip roll).
    pub ukks_from_bbks: Isometry3<f64>,
    /// BBKS from the chain's first joint's frame at q = 0 (its origin rotation).
    pub(crate) bbks_from_joint1_origin: Isometry3<f64>,
    /// Ankle-roll link frame from the foot frame (the fixed sole joint).
    pub ankle_from_foot: Isometry3<f64>,
    /// Sole rectangle corners (x, y) in the foot frame, m, counter-clockwise
    /// from front right, taken from the bottom face of the sole's collision box.
    pub sole_corners: [Point2<f64>; 4],
    /// Height of the sole's bottom face in the foot frame, m (0 for the thesis robot).
    pub sole_z: f64,
    /// Upper bound of the distance from the BBKS origin to any reachable foot point, m.
    pub(crate) reach_bound: f64,
}

impl Leg {
    /// Joint limits as (lower, upper) in rad, thesis order.
    pub fn limits(&self) -> [(f64, f64); 6] {
        std::array::from_fn(|k| (self.joints[k].lower, self.joints[k].upper))
    }

    /// The first joint whose angle lies outside its range: (index, value, lower, upper).
    pub fn limit_violation(&self, q: &LegJoints) -> Option<(usize, f64, f64, f64)> {
        (0..6).find_map(|k| {
            let j = &self.joints[k];
            (!(j.lower..=j.upper).contains(&q[k])).then_some((k, q[k], j.lower, j.upper))
        })
    }

    /// The role index of the foot link: the last joint on the chain (ankle roll
    /// for every robot shipped); `links[foot_index()]` carries the sole.
    pub fn foot_index(&self) -> usize {
        self.chain[5]
    }

    /// Total mass of the leg's links, kg.
    pub fn mass(&self) -> f64 {
        self.links.iter().map(|l| l.mass).sum::<f64>() + self.sole.mass
    }
}

/// The robot: torso plus two legs, immutable once loaded.
#[derive(Debug, Clone)]
pub struct Robot {
    /// The URDF's robot name.
    pub name: String,
    /// The torso link (frame = UKKS): the upper body as one rigid mass.
    pub torso: LinkInertial,
    pub(crate) legs: [Leg; 2],
    /// The standing pose per leg (left, right), thesis order: the zero pose
    /// unless the robot's description names another ([`crate::RobotDescription`]).
    pub(crate) standing: [LegJoints; 2],
}

fn finite3(element: &str, field: &str, v: &[f64; 3]) -> Result<(), ModelError> {
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(ModelError::InvalidValue {
                element: element.to_string(),
                field: format!("{field}[{i}]"),
                value: *x,
                expected: "a finite number",
            });
        }
    }
    Ok(())
}

pub(crate) fn pose_of(element: &str, field: &str, p: &urdf_rs::Pose) -> Result<Isometry3<f64>, ModelError> {
    finite3(element, &format!("{field} xyz"), &p.xyz)?;
    finite3(element, &format!("{field} rpy"), &p.rpy)?;
    Ok(Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
    ))
}

fn non_negative(element: &str, field: &str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidValue {
            element: element.to_string(),
            field: field.to_string(),
            value,
            expected: "a finite number >= 0",
        })
    }
}

fn positive(element: &str, field: &str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidValue {
            element: element.to_string(),
            field: field.to_string(),
            value,
            expected: "a finite number > 0",
        })
    }
}

fn geom(
    element: &str,
    name: &Option<String>,
    origin: &urdf_rs::Pose,
    g: &urdf_rs::Geometry,
    collision: bool,
) -> Result<Option<Geom>, ModelError> {
    let label = name.clone().unwrap_or_default();
    let field = |f: &str| if label.is_empty() { f.to_string() } else { format!("{label} {f}") };
    let link_from_shape = pose_of(element, &field("origin"), origin)?;
    let shape = match g {
        urdf_rs::Geometry::Box { size } => {
            for i in 0..3 {
                positive(element, &field(&format!("box size[{i}]")), size[i])?;
            }
            Shape::Box { size: Vector3::new(size[0], size[1], size[2]) }
        }
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius: positive(element, &field("cylinder radius"), *radius)?,
            length: positive(element, &field("cylinder length"), *length)?,
        },
        urdf_rs::Geometry::Sphere { radius } => {
            Shape::Sphere { radius: positive(element, &field("sphere radius"), *radius)? }
        }
        // Meshes and capsules are not used by the thesis robot: as visuals they are
        // skipped (not drawn); as collisions they are rejected, since dropping one
        // would silently take a contact (and a link's fall detection) out of the physics.
        other if collision => {
            let kind = if matches!(other, urdf_rs::Geometry::Capsule { .. }) { "capsule" } else { "mesh" };
            return Err(ModelError::UnsupportedCollision {
                element: element.to_string(),
                name: if label.is_empty() { String::new() } else { format!("`{label}` ") },
                kind,
            });
        }
        _ => return Ok(None),
    };
    Ok(Some(Geom { name: label, link_from_shape, shape, rgba: None }))
}

/// Checks that an inertia tensor (about the centre of mass) is one a rigid body can
/// have: its principal moments (eigenvalues) are >= 0 and each is at most the sum
/// of the other two (the triangle inequality, from I_xx = integral of y^2 + z^2 dm
/// and its kin). Both up to a rounding tolerance of 1e-9 of the trace (and 1e-15
/// kg m^2), so a thin rod's or a point mass's tensor passes.
fn physical_inertia(link: &str, inertia: &Matrix3<f64>) -> Result<(), ModelError> {
    let mut m: Vec<f64> = inertia.symmetric_eigenvalues().iter().copied().collect();
    m.sort_by(f64::total_cmp);
    let moments = [m[0], m[1], m[2]];
    let tol = 1e-9 * inertia.trace().abs() + 1e-15;
    let problem = if moments.iter().any(|v| !v.is_finite()) {
        Some("expected finite moments")
    } else if moments[0] < -tol {
        Some("a negative principal moment: the tensor must be positive semi-definite")
    } else if moments[2] > moments[0] + moments[1] + tol {
        Some("the largest exceeds the sum of the other two (triangle inequality)")
    } else {
        None
    };
    match problem {
        Some(problem) => Err(ModelError::ImpossibleInertia { link: link.to_string(), moments, problem }),
        None => Ok(()),
    }
}

pub(crate) fn link_inertial(
    link: &urdf_rs::Link,
    materials: &HashMap<String, [f64; 4]>,
    inertia_scale: f64,
) -> Result<LinkInertial, ModelError> {
    let element = format!("link `{}`", link.name);
    let inertial = &link.inertial;
    let mass = non_negative(&element, "mass", inertial.mass.value)?;
    let com_pose = pose_of(&element, "inertial origin", &inertial.origin)?;
    let i = &inertial.inertia;
    for (f, v) in [("ixx", i.ixx), ("iyy", i.iyy), ("izz", i.izz)] {
        non_negative(&element, &format!("inertia {f}"), v)?;
    }
    for (f, v) in [("ixy", i.ixy), ("ixz", i.ixz), ("iyz", i.iyz)] {
        if !v.is_finite() {
            return Err(ModelError::InvalidValue {
                element,
                field: format!("inertia {f}"),
                value: v,
                expected: "a finite number",
            });
        }
    }
    let local = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
    physical_inertia(&link.name, &local)?;
    let r = com_pose.rotation.to_rotation_matrix();
    let inertia = r.matrix() * local * r.matrix().transpose() * inertia_scale;
    let mut visuals = Vec::new();
    for v in &link.visual {
        if let Some(mut g) = geom(&element, &v.name, &v.origin, &v.geometry, false)? {
            g.rgba = v
                .material
                .as_ref()
                .and_then(|m| m.color.as_ref().map(|c| *c.rgba).or_else(|| materials.get(&m.name).copied()));
            visuals.push(g);
        }
    }
    let mut collisions = Vec::new();
    for c in &link.collision {
        if let Some(g) = geom(&element, &c.name, &c.origin, &c.geometry, true)? {
            collisions.push(g);
        }
    }
    Ok(LinkInertial {
        name: link.name.clone(),
        mass,
        com: Point3::from(com_pose.translation.vector),
        inertia,
        visuals,
        collisions,
    })
}

/// A revolute joint's [`JointInfo`], its origin given (the URDF's, or composed
/// with fixed joints before it): axis, limits, effort and velocity checked.
pub(crate) fn joint_info(j: &urdf_rs::Joint, origin: Isometry3<f64>) -> Result<JointInfo, ModelError> {
    let name = &j.name;
    let element = format!("joint `{name}`");
    finite3(&element, "axis xyz", &j.axis.xyz)?;
    let axis = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
    let axis = Unit::try_new(axis, 1e-9).ok_or_else(|| ModelError::InvalidValue {
        element: element.clone(),
        field: "axis xyz norm".into(),
        value: axis.norm(),
        expected: "a non-zero axis",
    })?;
    let lim = &j.limit;
    for (f, v) in [("limit lower", lim.lower), ("limit upper", lim.upper)] {
        if !v.is_finite() {
            return Err(ModelError::InvalidValue {
                element,
                field: f.into(),
                value: v,
                expected: "a finite angle in rad",
            });
        }
    }
    if lim.lower >= lim.upper {
        return Err(ModelError::InvalidValue {
            element,
            field: "limit upper".into(),
            value: lim.upper,
            expected: "an upper limit above the lower limit",
        });
    }
    let effort = non_negative(&element, "limit effort", lim.effort)?;
    let velocity = non_negative(&element, "limit velocity", lim.velocity)?;
    Ok(JointInfo {
        name: name.clone(),
        parent_from_joint: origin,
        axis,
        lower: lim.lower,
        upper: lim.upper,
        effort,
        velocity,
    })
}

/// A URDF checked to be a tree: unique names, links that exist, one parent per
/// link, no cycles, exactly one root.
pub(crate) struct Tree<'a> {
    /// Material colours by name.
    pub materials: HashMap<String, [f64; 4]>,
    /// Links by name.
    pub links: HashMap<&'a str, &'a urdf_rs::Link>,
    /// Joints by name.
    pub joints: HashMap<&'a str, &'a urdf_rs::Joint>,
    /// The joint whose child a link is.
    pub parent_of: HashMap<&'a str, &'a urdf_rs::Joint>,
    /// The root link.
    pub root: &'a urdf_rs::Link,
}

impl<'a> Tree<'a> {
    pub(crate) fn new(urdf: &'a urdf_rs::Robot) -> Result<Tree<'a>, ModelError> {
        let materials: HashMap<String, [f64; 4]> =
            urdf.materials.iter().filter_map(|m| m.color.as_ref().map(|c| (m.name.clone(), *c.rgba))).collect();

        // Links: unique names.
        let mut links: HashMap<&str, &urdf_rs::Link> = HashMap::new();
        for l in &urdf.links {
            if links.insert(l.name.as_str(), l).is_some() {
                return Err(ModelError::DuplicateLink { link: l.name.clone() });
            }
        }
        // Joints: unique names, links exist, one parent per link.
        let mut joints: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
        let mut parent_of: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
        for j in &urdf.joints {
            if joints.insert(j.name.as_str(), j).is_some() {
                return Err(ModelError::DuplicateJoint { joint: j.name.clone() });
            }
            for l in [&j.parent.link, &j.child.link] {
                if !links.contains_key(l.as_str()) {
                    return Err(ModelError::MissingLink { joint: j.name.clone(), link: l.clone() });
                }
            }
            if let Some(first) = parent_of.insert(j.child.link.as_str(), j) {
                return Err(ModelError::TwoParents {
                    link: j.child.link.clone(),
                    first: first.name.clone(),
                    second: j.name.clone(),
                });
            }
        }
        // Cycles: walking up from any link must end at a root.
        for l in &urdf.links {
            let mut seen = HashSet::new();
            let mut cur = l.name.as_str();
            while let Some(j) = parent_of.get(cur) {
                if !seen.insert(cur) {
                    return Err(ModelError::Cycle { link: cur.to_string() });
                }
                cur = j.parent.link.as_str();
            }
        }
        // Exactly one root.
        let mut roots = urdf.links.iter().filter(|l| !parent_of.contains_key(l.name.as_str()));
        let root = roots.next().ok_or(ModelError::NoRoot)?;
        if let Some(second) = roots.next() {
            return Err(ModelError::SecondRoot { first: root.name.clone(), second: second.name.clone() });
        }
        Ok(Tree { materials, links, joints, parent_of, root })
    }
}

impl Robot {
    /// The thesis robot from the URDF compiled into the crate (`assets/fellmann_biped.urdf`).
    pub fn thesis() -> Robot {
        // The compiled-in file is checked by the tests; failing here is a bug.
        Robot::from_urdf_str(THESIS_URDF).expect("the built-in URDF is valid (checked by the tests)")
    }

    /// Loads and validates a URDF file.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Robot, ModelError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ModelError::Io { path: path.display().to_string(), message: e.to_string() })?;
        Robot::from_urdf_str(&text)
            .map_err(|e| ModelError::InFile { path: path.display().to_string(), error: Box::new(e) })
    }

    /// Loads any 12-DOF biped: URDF text with its description (`robot.toml`),
    /// the legs found by structure ([`crate::RobotDescription`], module `load`).
    pub fn from_urdf_described(text: &str, desc: &crate::RobotDescription) -> Result<Robot, ModelError> {
        let urdf = urdf_rs::read_from_string(text).map_err(|e| ModelError::Parse { message: e.to_string() })?;
        crate::load::from_urdf_generic(&urdf, desc)
    }

    /// The robot a user names: a built-in one by name ([`crate::BUILTIN_ROBOTS`]),
    /// a description file (`*.toml`, its `urdf` relative to it) or a URDF file.
    pub fn from_name_or_path(robot: &str) -> Result<Robot, ModelError> {
        if let Some(b) = crate::BUILTIN_ROBOTS.iter().find(|b| b.name == robot) {
            return b.load();
        }
        let path = Path::new(robot);
        if path.extension().is_some_and(|e| e == "toml") {
            let desc = crate::RobotDescription::from_file(path)?;
            let urdf = desc.urdf.clone().ok_or_else(|| ModelError::Description {
                file: path.display().to_string(),
                message: "`urdf` is missing: expected the URDF's path, relative to this file".into(),
            })?;
            let urdf = path.parent().map_or(urdf.clone(), |d| d.join(&urdf));
            let text = std::fs::read_to_string(&urdf)
                .map_err(|e| ModelError::Io { path: urdf.display().to_string(), message: e.to_string() })?;
            return Robot::from_urdf_described(&text, &desc)
                .map_err(|e| ModelError::InFile { path: urdf.display().to_string(), error: Box::new(e) });
        }
        if path.extension().is_none() && !path.exists() {
            let names: Vec<&str> = crate::BUILTIN_ROBOTS.iter().map(|b| b.name).collect();
            return Err(ModelError::UnknownRobot { name: robot.to_string(), known: names.join(", ") });
        }
        Robot::from_urdf_file(path)
    }

    /// Parses and validates URDF text.
    pub fn from_urdf_str(text: &str) -> Result<Robot, ModelError> {
        let urdf = urdf_rs::read_from_string(text).map_err(|e| ModelError::Parse { message: e.to_string() })?;
        Robot::from_urdf(&urdf)
    }

    fn from_urdf(urdf: &urdf_rs::Robot) -> Result<Robot, ModelError> {
        // The thesis's own joint names: the strict loader (names, order and
        // root fixed). Any other URDF: found by its structure (crate::load).
        let thesis_name = |n: &str| {
            Side::BOTH
                .iter()
                .any(|&s| (0..6).any(|k| joint_name(s, k) == n) || n == format!("{}_{SOLE_JOINT}", s.prefix()))
        };
        if !urdf.joints.iter().any(|j| thesis_name(&j.name)) {
            return crate::load::from_urdf_generic(urdf, &crate::RobotDescription::default());
        }
        let Tree { materials, links, joints, root, .. } = Tree::new(urdf)?;
        if root.name != TORSO_LINK {
            return Err(ModelError::WrongRoot { found: root.name.clone(), expected: TORSO_LINK });
        }
        // Exactly the expected joints.
        let expected: HashSet<String> = Side::BOTH
            .iter()
            .flat_map(|&s| {
                (0..6).map(move |k| joint_name(s, k)).chain(std::iter::once(format!("{}_{SOLE_JOINT}", s.prefix())))
            })
            .collect();
        for j in &urdf.joints {
            if !expected.contains(&j.name) {
                return Err(ModelError::UnexpectedJoint { name: j.name.clone() });
            }
        }
        let torso = link_inertial(root, &materials, 1.0)?;
        positive(&format!("link `{}`", torso.name), "mass", torso.mass)
            .map_err(|_| ModelError::NoMass { link: torso.name.clone(), mass: torso.mass })?;
        let legs = [Side::Left, Side::Right].map(|s| Self::build_leg(s, &joints, &links, &materials));
        let [left, right] = legs;
        Ok(Robot { name: urdf.name.clone(), torso, legs: [left?, right?], standing: [LegJoints::zeros(); 2] })
    }

    fn build_leg(
        side: Side,
        joints: &HashMap<&str, &urdf_rs::Joint>,
        links: &HashMap<&str, &urdf_rs::Link>,
        materials: &HashMap<String, [f64; 4]>,
    ) -> Result<Leg, ModelError> {
        const PATTERN: &str = "`{l,r}_{hip_roll,hip_yaw,hip_pitch,knee,ankle_pitch,ankle_roll}`";
        let mut parent = TORSO_LINK.to_string();
        let mut infos = Vec::with_capacity(6);
        let mut inertials = Vec::with_capacity(6);
        let names: Vec<String> = (0..6)
            .map(|k| joint_name(side, k))
            .chain(std::iter::once(format!("{}_{SOLE_JOINT}", side.prefix())))
            .collect();
        for (k, name) in names.iter().enumerate() {
            let j = joints
                .get(name.as_str())
                .ok_or_else(|| ModelError::MissingJoint { name: name.clone(), expected: PATTERN })?;
            let element = format!("joint `{name}`");
            let wanted = if k < 6 { urdf_rs::JointType::Revolute } else { urdf_rs::JointType::Fixed };
            if j.joint_type != wanted {
                return Err(ModelError::JointType {
                    joint: name.clone(),
                    found: format!("{:?}", j.joint_type).to_lowercase(),
                    expected: if k < 6 { "revolute" } else { "fixed" },
                });
            }
            if j.parent.link != parent {
                return Err(ModelError::BrokenChain {
                    joint: name.clone(),
                    parent: j.parent.link.clone(),
                    expected: parent,
                });
            }
            let origin = pose_of(&element, "origin", &j.origin)?;
            let link = links[j.child.link.as_str()];
            let inertial = link_inertial(link, materials, 1.0)?;
            if k < 6 {
                let info = joint_info(j, origin)?;
                if inertial.mass <= 0.0 {
                    return Err(ModelError::NoMass { link: inertial.name.clone(), mass: inertial.mass });
                }
                infos.push(info);
            } else {
                infos.push(JointInfo {
                    name: name.clone(),
                    parent_from_joint: origin,
                    axis: Vector3::x_axis(),
                    lower: 0.0,
                    upper: 0.0,
                    effort: 0.0,
                    velocity: 0.0,
                });
            }
            inertials.push(inertial);
            parent = j.child.link.clone();
        }
        let sole = inertials.pop().expect("seven links were pushed");
        let sole_joint = infos.pop().expect("seven joints were pushed");
        let (sole_corners, sole_z) = Self::sole_rectangle(&sole)?;
        let joints: [JointInfo; 6] = infos.try_into().expect("six revolute joints");
        let links: [LinkInertial; 6] = inertials.try_into().expect("six links");
        let origin1 = joints[0].parent_from_joint;
        let ukks_from_bbks = Isometry3::from_parts(origin1.translation, UnitQuaternion::identity());
        let bbks_from_joint1_origin = ukks_from_bbks.inverse() * origin1;
        let reach_bound = joints[1..].iter().map(|j| j.parent_from_joint.translation.vector.norm()).sum::<f64>()
            + sole_joint.parent_from_joint.translation.vector.norm();
        Ok(Leg {
            side,
            joints,
            links,
            chain: [0, 1, 2, 3, 4, 5],
            sole,
            ukks_from_bbks,
            bbks_from_joint1_origin,
            ankle_from_foot: sole_joint.parent_from_joint,
            sole_corners,
            sole_z,
            reach_bound,
        })
    }

    /// The sole rectangle: the bottom face of the sole link's first collision box,
    /// which must be axis-aligned with the foot frame.
    pub(crate) fn sole_rectangle(sole: &LinkInertial) -> Result<([Point2<f64>; 4], f64), ModelError> {
        let no_box = || ModelError::NoSoleBox { link: sole.name.clone() };
        let g = sole.collisions.first().ok_or_else(no_box)?;
        let Shape::Box { size } = g.shape else { return Err(no_box()) };
        if g.link_from_shape.rotation.angle() > 1e-9 {
            return Err(ModelError::InvalidValue {
                element: format!("link `{}`", sole.name),
                field: "collision origin rpy (angle)".into(),
                value: g.link_from_shape.rotation.angle(),
                expected: "0: the sole box must be aligned with the foot frame",
            });
        }
        let c = g.link_from_shape.translation.vector;
        let (hx, hy) = (size.x / 2.0, size.y / 2.0);
        let corners = [
            Point2::new(c.x + hx, c.y - hy),
            Point2::new(c.x + hx, c.y + hy),
            Point2::new(c.x - hx, c.y + hy),
            Point2::new(c.x - hx, c.y - hy),
        ];
        Ok((corners, c.z - size.z / 2.0))
    }

    /// The standing pose of a leg: where the gait's stance starts (the zero
    /// pose unless the robot's description gives `standing_deg`).
    pub fn standing(&self, side: Side) -> LegJoints {
        self.standing[side.index()]
    }

    /// One leg.
    pub fn leg(&self, side: Side) -> &Leg {
        match side {
            Side::Left => &self.legs[0],
            Side::Right => &self.legs[1],
        }
    }

    /// Both legs, left first.
    pub fn legs(&self) -> &[Leg; 2] {
        &self.legs
    }

    /// Both legs, mutable: for [`crate::perturb`], which changes mass properties only.
    pub(crate) fn legs_mut(&mut self) -> &mut [Leg; 2] {
        &mut self.legs
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.torso.mass + self.legs.iter().map(Leg::mass).sum::<f64>()
    }

    /// Whole-robot centre of mass in UKKS (eq. 5.2) for the given joint angles.
    pub fn com_in_ukks(&self, q_left: &LegJoints, q_right: &LegJoints) -> Point3<f64> {
        let fl = self.legs[0].frames(q_left);
        let fr = self.legs[1].frames(q_right);
        self.com_in_ukks_from_frames(&fl, &fr)
    }

    /// Eq. 5.2 from frames already computed (saves the forward kinematics).
    pub fn com_in_ukks_from_frames(&self, left: &LegFrames, right: &LegFrames) -> Point3<f64> {
        let mut weighted = self.torso.com.coords * self.torso.mass;
        for (leg, frames) in self.legs.iter().zip([left, right]) {
            let mut leg_sum = Vector3::zeros();
            for k in 0..6 {
                let l = &leg.links[k];
                leg_sum += (frames.bbks_from_joint[k] * l.com).coords * l.mass;
            }
            if leg.sole.mass > 0.0 {
                leg_sum += (frames.bbks_from_foot * leg.sole.com).coords * leg.sole.mass;
            }
            weighted += leg.ukks_from_bbks.translation.vector * (leg.mass()) + leg_sum;
        }
        Point3::from(weighted / self.total_mass())
    }

    /// The four sole corners of a leg in UKKS (on the sole's bottom face).
    pub fn sole_corners_in_ukks(&self, side: Side, q: &LegJoints) -> [Point3<f64>; 4] {
        let leg = self.leg(side);
        let ukks_from_foot = leg.ukks_from_bbks * leg.bbks_from_foot(q);
        leg.sole_corners.map(|c| ukks_from_foot * Point3::new(c.x, c.y, leg.sole_z))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::JOINT_NAMES;

    /// The thesis URDF with the `l_shin` inertia replaced (the first of the two
    /// shins' identical lines; the left leg comes first in the file).
    fn shin_inertia(attrs: &str) -> String {
        let from = r#"<inertia ixx="0.00003189530472385417" ixy="0" ixz="0" iyy="0.0000060967443541666675" iyz="-0.000000000000000000005728431144921831" izz="0.00003189530472385417"/>"#;
        assert!(THESIS_URDF.find(from) > THESIS_URDF.find(r#"<link name="l_shin">"#));
        THESIS_URDF.replacen(from, &format!("<inertia {attrs}/>"), 1)
    }

    #[test]
    fn an_inertia_no_body_can_have_is_rejected_with_its_link_and_moments() {
        // Triangle inequality: a body's principal moments satisfy I3 <= I1 + I2
        // (I_zz = int x^2 + y^2 dm <= int y^2 + z^2 dm + int x^2 + z^2 dm). 1, 1, 3 breaks it.
        let e = Robot::from_urdf_str(&shin_inertia(r#"ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="3e-5""#))
            .unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, ModelError::ImpossibleInertia { ref link, .. } if link == "l_shin"), "{msg}");
        assert!(msg.contains("triangle") && msg.contains("0.00003"), "{msg}");
        // Diagonal entries >= 0, but not positive semi-definite: the eigenvalues of
        // [[1, 2, 0], [2, 1, 0], [0, 0, 1]] are -1, 1, 3.
        let e = Robot::from_urdf_str(&shin_inertia(r#"ixx="1e-5" ixy="2e-5" ixz="0" iyy="1e-5" iyz="0" izz="1e-5""#))
            .unwrap_err();
        assert!(e.to_string().contains("negative principal moment"), "{e}");
        // The limit cases pass: a thin rod along z (0, I, I) and a point mass (0, 0, 0).
        Robot::from_urdf_str(&shin_inertia(r#"ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="0""#)).unwrap();
        Robot::from_urdf_str(&shin_inertia(r#"ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0""#)).unwrap();
        // Every link of the generated URDF is physical (checked at load; stated here).
        let r = Robot::thesis();
        for l in std::iter::once(&r.torso).chain(r.legs().iter().flat_map(|g| g.links.iter())) {
            physical_inertia(&l.name, &l.inertia).unwrap();
        }
    }

    #[test]
    fn a_mesh_or_capsule_collision_is_rejected_not_dropped() {
        let box_geom = r#"<geometry><box size="0.024 0.024 0.10766731165957474"/></geometry>
    </collision>"#;
        let at = THESIS_URDF.find(r#"<collision name="l_shin_bone">"#).unwrap();
        let end = at + THESIS_URDF[at..].find(box_geom).unwrap();
        let with =
            |g: &str| format!("{}{g}\n    </collision>{}", &THESIS_URDF[..end], &THESIS_URDF[end + box_geom.len()..]);
        let e = Robot::from_urdf_str(&with(r#"<geometry><mesh filename="shin.stl"/></geometry>"#)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "link `l_shin`: collision `l_shin_bone` is a mesh: expected a box, cylinder or sphere (meshes and capsules are only drawn)"
        );
        let e =
            Robot::from_urdf_str(&with(r#"<geometry><capsule radius="0.01" length="0.1"/></geometry>"#)).unwrap_err();
        assert!(e.to_string().contains("is a capsule"), "{e}");
        // As a visual, a mesh is skipped (not drawn), and the robot loads.
        let vis = r#"<visual name="l_shin_bone">
      <origin xyz="0 0.05383365582978737 0" rpy="-1.5707963267948963 0 0"/>
      <geometry><box size="0.024 0.024 0.10766731165957474"/></geometry>"#;
        let text = THESIS_URDF.replacen(
            vis,
            &vis.replace(r#"<box size="0.024 0.024 0.10766731165957474"/>"#, r#"<mesh filename="shin.stl"/>"#),
            1,
        );
        assert_ne!(text, THESIS_URDF);
        let r = Robot::from_urdf_str(&text).unwrap();
        assert_eq!(r.leg(Side::Left).links[3].collisions.len(), 1);
    }

    #[test]
    fn every_leg_joint_name_is_found() {
        let r = Robot::thesis();
        for side in Side::BOTH {
            for (k, j) in r.leg(side).joints.iter().enumerate() {
                assert_eq!(j.name, format!("{}_{}", side.prefix(), JOINT_NAMES[k]));
            }
        }
    }
}
