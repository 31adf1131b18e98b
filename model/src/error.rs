use thiserror::Error;

/// Everything that can go wrong loading or validating a robot model.
///
/// Each variant names the URDF element and the offending value, so a message
/// reads like "joint `l_knee`: origin `xyz[2]` = NaN, expected a finite number".
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// Reading a URDF file failed.
    #[error("cannot read URDF file `{path}`: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// The error happened while loading the named file.
    ///
    /// The message carries the inner error; it is deliberately not also the
    /// `source()`, so that error chains (`{:#}`) do not print it twice.
    #[error("{path}: {error}")]
    InFile {
        /// The file.
        path: String,
        /// What went wrong in it.
        error: Box<ModelError>,
    },
    /// A robot name that is neither built in nor a file.
    #[error("unknown robot `{name}`: expected one of {known}, a robot.toml or a URDF file")]
    UnknownRobot {
        /// The name given.
        name: String,
        /// The built-in robots.
        known: String,
    },
    /// A robot description (`robot.toml`) that cannot be used.
    #[error("robot description `{file}`: {message}")]
    Description {
        /// The description file.
        file: String,
        /// What is wrong, naming the key.
        message: String,
    },
    /// The URDF is not a 12-DOF biped the model can read: what was found and
    /// what was expected.
    #[error("not a 12-DOF biped: {message}")]
    NotABiped {
        /// What was found, and what was expected.
        message: String,
    },
    /// The text is not a URDF urdf-rs can parse.
    #[error("not a valid URDF: {message}")]
    Parse {
        /// urdf-rs's message.
        message: String,
    },
    /// A joint the model needs is absent.
    #[error("joint `{name}` is missing (expected the six revolute joints {expected} and `{{l,r}}_sole_joint` per leg)")]
    MissingJoint {
        /// The missing joint's name.
        name: String,
        /// The joint-name pattern.
        expected: &'static str,
    },
    /// A joint the model does not know.
    #[error("joint `{name}` is not part of the model (only the 12 leg joints and the two sole joints are allowed)")]
    UnexpectedJoint {
        /// The joint's name.
        name: String,
    },
    /// A joint of the wrong type.
    #[error("joint `{joint}` is {found}, expected {expected}")]
    JointType {
        /// The joint.
        joint: String,
        /// Its type in the file.
        found: String,
        /// What the model needs.
        expected: &'static str,
    },
    /// A joint refers to a link that does not exist.
    #[error("joint `{joint}` refers to link `{link}`, which does not exist")]
    MissingLink {
        /// The joint.
        joint: String,
        /// The missing link.
        link: String,
    },
    /// Two links of the same name.
    #[error("link `{link}` is defined twice")]
    DuplicateLink {
        /// The link.
        link: String,
    },
    /// Two joints of the same name.
    #[error("joint `{joint}` is defined twice")]
    DuplicateJoint {
        /// The joint.
        joint: String,
    },
    /// A link with two parent joints: the joint graph is not a tree.
    #[error("link `{link}` is the child of both `{first}` and `{second}`: the joints must form a tree")]
    TwoParents {
        /// The link.
        link: String,
        /// Its first parent joint.
        first: String,
        /// Its second parent joint.
        second: String,
    },
    /// The joints form a cycle.
    #[error("the joints form a cycle through link `{link}`")]
    Cycle {
        /// A link on the cycle.
        link: String,
    },
    /// More than one link without a parent.
    #[error("links `{first}` and `{second}` both have no parent: a robot has exactly one root link")]
    SecondRoot {
        /// The first root.
        first: String,
        /// The second root.
        second: String,
    },
    /// No root link (every link has a parent).
    #[error("no root link: every link is some joint's child")]
    NoRoot,
    /// The root is not the torso.
    #[error("the root link is `{found}`, expected `{expected}`")]
    WrongRoot {
        /// The root in the file.
        found: String,
        /// The expected root.
        expected: &'static str,
    },
    /// A leg joint hangs off the wrong link.
    #[error("joint `{joint}` has parent link `{parent}`, expected `{expected}` (the child of the previous leg joint)")]
    BrokenChain {
        /// The joint.
        joint: String,
        /// Its parent link in the file.
        parent: String,
        /// The link it should hang off.
        expected: String,
    },
    /// A link that a joint moves has no mass.
    #[error("link `{link}` has no mass (mass {mass} kg; a missing <inertial> reads as 0): expected a mass > 0")]
    NoMass {
        /// The link.
        link: String,
        /// The mass found.
        mass: f64,
    },
    /// A number that is NaN, infinite, negative where it must not be, or out of range.
    #[error("{element}: {field} = {value}, expected {expected}")]
    InvalidValue {
        /// The element (`joint `l_knee``, `link `torso``).
        element: String,
        /// The field (`origin xyz[2]`, `mass`, `limit lower`).
        field: String,
        /// The value found.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// An inertia tensor no rigid body can have: not positive semi-definite, or its
    /// principal moments break the triangle inequality (each at most the sum of the
    /// other two).
    #[error(
        "link `{link}`: inertia has principal moments [{}, {}, {}] kg m^2: {problem}",
        moments[0], moments[1], moments[2]
    )]
    ImpossibleInertia {
        /// The link.
        link: String,
        /// The principal moments (eigenvalues of the tensor), ascending, kg m^2.
        moments: [f64; 3],
        /// Which condition fails, in words.
        problem: &'static str,
    },
    /// A geometry the model cannot use where it matters: a mesh or capsule as a
    /// collision element (the physics would lose that contact, and a link its fall
    /// detection).
    #[error(
        "{element}: collision {name}is a {kind}: expected a box, cylinder or sphere (meshes and capsules are only drawn)"
    )]
    UnsupportedCollision {
        /// The element (`link `l_shin``).
        element: String,
        /// The collision element's name and a space, or nothing.
        name: String,
        /// `mesh` or `capsule`.
        kind: &'static str,
    },
    /// The sole link has no box collision to take the contact rectangle from.
    #[error("link `{link}` has no <collision> box: the sole rectangle is taken from it")]
    NoSoleBox {
        /// The sole link.
        link: String,
    },
    /// A leg name that is neither left nor right.
    #[error("unknown leg `{value}`: expected `left` or `right`")]
    UnknownSide {
        /// What was given.
        value: String,
    },
}
