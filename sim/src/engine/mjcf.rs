//! The robot as MuJoCo MJCF, generated from the same [`Robot`] the planner and
//! rapier use (no second copy of the robot by hand), and built as
//! [`crate::build_robot`] builds it in rapier:
//!
//! * the torso is a body with a **free joint** (MuJoCo's URDF import fixes a
//!   URDF root to the world), its frame UKKS, its inertial at the torso's
//!   centre of mass (mass and inertia times `torso_mass_scale`);
//! * each leg is a chain of six bodies, one per URDF link, body frame = URDF
//!   link frame, placed by the joint origin (`parent_from_joint`), with a hinge
//!   about the URDF axis: the servo's motor side, carrying its armature,
//!   implicit damping (back-EMF plus viscous gear friction) and Coulomb
//!   friction (`frictionloss`), and its limits when the scenario has joint
//!   limits;
//! * **backlash** (MuJoCo has no free-play joint): as in rapier
//!   (`insert_servo_hinge`), the motor-side hinge moves a small body
//!   ([`crate::BACKLASH_BODY_MASS_KG`], inertia 1e-9 kg m^2, named
//!   `<link>_backlash`) and a second hinge about the same axis, limited to
//!   `+-b/2`, joins it to the link;
//! * the sole link is a jointless child body of the foot at `ankle_from_foot`
//!   (its frame is the foot frame, whose pose the trace records), holding the
//!   sole box and the sole's mass if it has one;
//! * every collision element of the URDF is a geom; the robot's geoms touch
//!   the ground only (contype 1 / conaffinity 0 against the ground's 0 / 1),
//!   never each other, as in rapier. The soles touch the ground through
//!   explicit `<pair>`s whose friction is the lower of the sole's and the
//!   ground's coefficient (rapier's `Min` combine rule; MuJoCo's default
//!   takes the larger of two geoms' frictions); the other geoms get the
//!   ground's coefficient. A contact of any non-sole geom is a fall.
//! * one general actuator per motor-side hinge: the engine re-aims it every
//!   step (gain, bias, control) to realise the step's [`crate::Drive`]
//!   (`crate::engine::mujoco`).
//!
//! MuJoCo settings (explicit here, documented in docs/crosscheck.md): timestep = the
//! rapier step, `implicitfast` integrator, elliptic friction cones, condim 3
//! (no torsional or rolling friction: rapier has none), MuJoCo's default
//! solver (Newton), `solref`/`solimp` defaults for contacts; stiff joint stops
//! (see `limit_attrs`: MuJoCo's default soft limits let the backlash hinges
//! travel 20-40 times their free play).

use std::fmt::Write as _;

/// The stops of a hinge (the backlash's `+-b/2`, a joint's range): MuJoCo's
/// stiffest stable soft limit, `solreflimit` time constant `2 dt` (MuJoCo's
/// stability floor) and `solimplimit` 0.99..0.999. With MuJoCo's default limit
/// (time constant 20 ms, impedance 0.9..0.95) the thesis walk's backlash
/// hinges, free through +-0.165 deg, travelled up to 6.9 deg (the knees and
/// ankles 3-7 deg, 20-40 times the play); with these, at most 0.21 deg
/// (`tests/cli_crosscheck.rs` checks it). rapier's stops hold to 4 % of the play
/// on the servo bench (`sim/tests/servo_bench.rs`).
fn limit_attrs(dt_s: f64) -> String {
    format!(r#" solreflimit="{} 1" solimplimit="0.99 0.999 0.001 0.5 2""#, 2.0 * dt_s)
}

use biped_model::{LinkInertial, Robot, Shape, Side};
use nalgebra::{Isometry3, Matrix3, Point3};

/// The ground as pieces `(x_min, x_max, friction)` (world x), as
/// [`crate::GroundConfig::pieces`] gives them: one infinite piece = a plane.
pub type GroundPieces = Vec<(f64, f64, f64)>;

/// MuJoCo settings changed for a controlled experiment (`biped crosscheck
/// --mujoco-set KEY=VALUE`), never for a cross-check's verdict; the default is
/// the documented model (above). Written into the MJCF.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct MujocoSettings {
    /// Contact `solref` `[timeconst (s), dampratio]` of every geom and sole pair.
    pub solref: Option<[f64; 2]>,
    /// Contact `solimp` (5 values) of every geom and sole pair.
    pub solimp: Option<[f64; 5]>,
    /// Friction cone: `pyramidal` or `elliptic` (the default).
    pub cone: Option<String>,
    /// `noslip_iterations` (0 by default).
    pub noslip_iterations: Option<u32>,
    /// `impratio` (1 by default).
    pub impratio: Option<f64>,
    /// `euler`, `implicit` or `implicitfast` (the default).
    pub integrator: Option<String>,
    /// The servo spring on the present angle only, without rapier's implicit
    /// `kp h` term (`drive=explicit`).
    pub explicit_drive: bool,
    /// MuJoCo steps of `dt / k` per physics step (`None` = 1).
    pub substeps: Option<u32>,
}

impl MujocoSettings {
    /// The keys `--mujoco-set` takes.
    pub const KEYS: [&'static str; 8] =
        ["solref", "solimp", "cone", "noslip_iterations", "impratio", "integrator", "drive", "substeps"];

    /// MuJoCo steps per physics step (>= 1).
    pub fn substeps(&self) -> u32 {
        self.substeps.unwrap_or(1).max(1)
    }

    /// Parses `KEY=VALUE` items (`solref=0.002,1`, `cone=pyramidal`, ...);
    /// `Err` names the item, the key and what was expected.
    pub fn parse(items: &[String]) -> Result<Self, String> {
        let mut m = Self::default();
        for item in items {
            let (k, v) = item.split_once('=').ok_or_else(|| format!("--mujoco-set {item}: expected KEY=VALUE"))?;
            let bad = |what: &str| format!("--mujoco-set {item}: `{k}` takes {what}, not `{v}`");
            let numbers = |n: usize| -> Result<Vec<f64>, String> {
                let xs: Result<Vec<f64>, _> =
                    v.trim_matches(|c| c == '[' || c == ']').split(',').map(|x| x.trim().parse::<f64>()).collect();
                match xs {
                    Ok(xs) if xs.len() == n && xs.iter().all(|x| x.is_finite()) => Ok(xs),
                    _ => Err(bad(&format!("{n} comma-separated finite numbers"))),
                }
            };
            match k {
                "solref" => {
                    let x = numbers(2)?;
                    m.solref = Some([x[0], x[1]]);
                }
                "solimp" => {
                    let x = numbers(5)?;
                    m.solimp = Some([x[0], x[1], x[2], x[3], x[4]]);
                }
                "cone" if ["pyramidal", "elliptic"].contains(&v) => m.cone = Some(v.to_string()),
                "cone" => return Err(bad("pyramidal or elliptic")),
                "integrator" if ["euler", "implicit", "implicitfast"].contains(&v) => {
                    m.integrator = Some(v.to_string());
                }
                "integrator" => return Err(bad("euler, implicit or implicitfast")),
                "noslip_iterations" => m.noslip_iterations = Some(v.parse().map_err(|_| bad("an integer >= 0"))?),
                "impratio" => match v.parse::<f64>() {
                    Ok(x) if x.is_finite() && x > 0.0 => m.impratio = Some(x),
                    _ => return Err(bad("a number > 0")),
                },
                "drive" if v == "implicit" || v == "explicit" => m.explicit_drive = v == "explicit",
                "drive" => return Err(bad("implicit or explicit")),
                "substeps" => match v.parse::<u32>() {
                    Ok(x) if x >= 1 => m.substeps = Some(x),
                    _ => return Err(bad("an integer >= 1")),
                },
                _ => {
                    return Err(format!(
                        "--mujoco-set {item}: unknown key `{k}`, expected one of {}",
                        Self::KEYS.join(", ")
                    ));
                }
            }
        }
        Ok(m)
    }

    /// ` solref="..." solimp="..."` for a geom or pair, as set.
    fn contact_attrs(&self) -> String {
        let mut a = String::new();
        if let Some([t, d]) = self.solref {
            let _ = write!(a, r#" solref="{t} {d}""#);
        }
        if let Some(s) = self.solimp {
            let _ = write!(a, r#" solimp="{} {} {} {} {}""#, s[0], s[1], s[2], s[3], s[4]);
        }
        a
    }
}

/// Everything the MJCF depends on besides the robot.
#[derive(Clone, Debug, PartialEq)]
pub struct MjcfOptions {
    /// Time step (s).
    pub dt_s: f64,
    /// Gravity in the world (m/s^2).
    pub gravity_m_per_s2: [f64; 3],
    /// The ground's pieces.
    pub ground: GroundPieces,
    /// Friction of the left and right sole, `None` = the ground's.
    pub sole_friction: [Option<f64>; 2],
    /// Scale of the torso's mass and inertia.
    pub torso_mass_scale: f64,
    /// Joint limits as stops on the motor-side hinges.
    pub joint_limits: bool,
    /// Per joint (left leg then right, thesis order): armature (kg m^2),
    /// damping (N m s/rad), Coulomb friction (N m), backlash (rad).
    pub dynamics: [[f64; 4]; 12],
    /// A controlled experiment's settings (default: none).
    pub settings: MujocoSettings,
    /// `None`: the torso on a free joint (a walk); `Some(pose)`: the torso
    /// fixed in the world at this pose of UKKS (the legs swing in the air).
    pub fixed_torso: Option<Isometry3<f64>>,
    /// Whether the soles touch the ground through MuJoCo's own contacts (the
    /// sole-ground `<pair>`s); `false` for the stated law's forces.
    pub native_sole_contact: bool,
}

/// Names the runner needs to find things in the model.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MjcfNames {
    /// The torso body (free joint `root`).
    pub torso_body: String,
    /// Per joint: the motor-side hinge, the play hinge if any, the actuator.
    pub joints: Vec<(String, Option<String>, String)>,
    /// Per foot: the geoms whose ground contacts are the foot's (sole and foot
    /// link), the sole body (the foot frame).
    pub feet: Vec<(Vec<String>, String)>,
    /// Geoms whose ground contact is a fall, with their link's name.
    pub fall_geoms: Vec<(String, String)>,
    /// The ground's geoms.
    pub ground_geoms: Vec<String>,
    /// Bodies counted in the whole-robot centre of mass (all but the backlash bodies).
    pub com_bodies: Vec<String>,
}

fn v3(v: &[f64]) -> String {
    format!("{} {} {}", v[0], v[1], v[2])
}

/// `pos="..." quat="..."` of a pose (MuJoCo quaternions are w x y z).
fn pose_attrs(iso: &Isometry3<f64>) -> String {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    format!(r#"pos="{}" quat="{} {} {} {}""#, v3(t.as_slice()), q.w, q.i, q.j, q.k)
}

fn inertial(mass: f64, com: &Point3<f64>, inertia: &Matrix3<f64>) -> String {
    let i = inertia;
    format!(
        r#"<inertial pos="{}" mass="{mass}" fullinertia="{} {} {} {} {} {}"/>"#,
        v3(com.coords.as_slice()),
        i[(0, 0)],
        i[(1, 1)],
        i[(2, 2)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 2)]
    )
}

/// A geom element for a collision shape; `extra` is appended to its attributes.
fn geom(name: &str, shape: &Shape, link_from_shape: &Isometry3<f64>, extra: &str) -> String {
    let (kind, size) = match *shape {
        Shape::Box { size } => ("box", v3((size / 2.0).as_slice())),
        Shape::Cylinder { radius, length } => ("cylinder", format!("{radius} {}", length / 2.0)),
        Shape::Sphere { radius } => ("sphere", format!("{radius}")),
    };
    format!(r#"<geom name="{name}" type="{kind}" size="{size}" {} {extra}/>"#, pose_attrs(link_from_shape))
}

/// Geoms of a link's collision elements (`<link>_col<i>`), robot-to-ground only.
fn link_geoms(link: &LinkInertial, out: &mut String, names: &mut MjcfNames) -> Vec<String> {
    let mut own = Vec::new();
    for (i, g) in link.collisions.iter().enumerate() {
        let name = format!("{}_col{i}", link.name);
        // friction 0 on the robot side: MuJoCo takes the larger of the two, the ground's.
        out.push_str(&geom(&name, &g.shape, &g.link_from_shape, r#"contype="1" conaffinity="0" friction="0 0 0""#));
        out.push('\n');
        names.fall_geoms.push((name.clone(), link.name.clone()));
        own.push(name);
    }
    own
}

/// The MJCF of a run of `robot` with `cfg` and `settings` (dynamics from the
/// servo model, the ground, sole friction, torso scale, joint limits, dt), and
/// the names the engine looks up.
///
/// With a fixed base ([`crate::Base::FixedInAir`]) the torso is fixed at
/// `world_from_torso` (the run's start); for a floating one the free joint's
/// start is set in the data and `world_from_torso` is not used.
pub fn model_xml(
    robot: &Robot,
    cfg: &crate::SimConfig,
    settings: &MujocoSettings,
    world_from_torso: &Isometry3<f64>,
) -> (String, MjcfNames) {
    let joint = crate::actuation::joint_dynamics(&cfg.physical.servo);
    let dynamics = std::array::from_fn(|i| {
        let d = &joint[i / 6][i % 6];
        [d.armature_kg_m2, d.damping_nm_s_per_rad, d.coulomb_friction_nm, d.backlash_rad]
    });
    let world = cfg.world_config();
    let ground = world.ground.as_ref().map(|g| g.pieces()).unwrap_or_default();
    let g = world.gravity_m_per_s2;
    mjcf(
        robot,
        &MjcfOptions {
            dt_s: cfg.solver.dt_s,
            gravity_m_per_s2: [g.x, g.y, g.z],
            ground,
            sole_friction: cfg.physical.sole_friction,
            torso_mass_scale: cfg.physical.torso_mass_scale,
            joint_limits: cfg.physical.joint_limits,
            dynamics,
            settings: settings.clone(),
            fixed_torso: matches!(cfg.physical.base, crate::Base::FixedInAir { .. }).then_some(*world_from_torso),
            native_sole_contact: cfg.physical.contact.law().is_none(),
        },
    )
}

/// The MJCF of `robot` with these options, and the names the engine needs.
pub fn mjcf(robot: &Robot, o: &MjcfOptions) -> (String, MjcfNames) {
    let mut names = MjcfNames {
        torso_body: robot.torso.name.clone(),
        joints: Vec::new(),
        feet: Vec::new(),
        fall_geoms: Vec::new(),
        ground_geoms: Vec::new(),
        com_bodies: Vec::new(),
    };
    let mut x = String::new();
    let _ = writeln!(x, r#"<mujoco model="{}">"#, robot.name);
    let _ = writeln!(x, r#"  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>"#);
    let set = &o.settings;
    let mut extra = String::new();
    if let Some(n) = set.noslip_iterations {
        let _ = write!(extra, r#" noslip_iterations="{n}""#);
    }
    if let Some(r) = set.impratio {
        let _ = write!(extra, r#" impratio="{r}""#);
    }
    let _ = writeln!(
        x,
        r#"  <option timestep="{}" gravity="{}" integrator="{}" cone="{}"{extra}/>"#,
        o.dt_s / f64::from(set.substeps()),
        v3(&o.gravity_m_per_s2),
        set.integrator.as_deref().unwrap_or("implicitfast"),
        set.cone.as_deref().unwrap_or("elliptic"),
    );
    let contact = set.contact_attrs();
    let _ = writeln!(x, r#"  <default><geom condim="3"{contact}/></default>"#);
    x.push_str("  <worldbody>\n");
    // The ground: a plane, or boxes tiling |x| <= 50 m as rapier's regions do (top at z = 0).
    let infinite = o.ground.len() == 1 && o.ground[0].0.is_infinite();
    for (i, &(x0, x1, mu)) in o.ground.iter().enumerate() {
        let name = format!("ground{i}");
        if infinite {
            let _ = writeln!(
                x,
                r#"    <geom name="{name}" type="plane" size="0 0 1" contype="0" conaffinity="1" friction="{mu} {mu} 0"/>"#
            );
        } else {
            let e = crate::world::GROUND_EXTENT_M;
            let _ = writeln!(
                x,
                r#"    <geom name="{name}" type="box" pos="{} 0 -0.5" size="{} {e} 0.5" contype="0" conaffinity="1" friction="{mu} {mu} 0"/>"#,
                0.5 * (x0 + x1),
                0.5 * (x1 - x0)
            );
        }
        names.ground_geoms.push(name);
    }
    let torso = &robot.torso;
    match &o.fixed_torso {
        None => {
            let _ = writeln!(x, r#"    <body name="{}">"#, torso.name);
            x.push_str("      <freejoint name=\"root\"/>\n");
        }
        Some(pose) => {
            let _ = writeln!(x, r#"    <body name="{}" {}>"#, torso.name, pose_attrs(pose));
        }
    }
    x.push_str(&inertial(torso.mass * o.torso_mass_scale, &torso.com, &(torso.inertia * o.torso_mass_scale)));
    x.push('\n');
    link_geoms(torso, &mut x, &mut names);
    names.com_bodies.push(torso.name.clone());
    let mut actuators = String::new();
    let mut pairs = String::new();
    for side in Side::BOTH {
        let s = side.index();
        let leg = robot.leg(side);
        let mut close = 0;
        // Bodies nest along the chain (torso to foot); names.joints is by role.
        let mut leg_joints: [Option<(String, Option<String>, String)>; 6] = Default::default();
        for (c, &k) in leg.chain.iter().enumerate() {
            let i = 6 * s + k;
            let (j, link) = (&leg.joints[k], &leg.links[k]);
            let [armature, damping, friction, backlash] = o.dynamics[i];
            let axis = v3(j.axis.as_slice());
            let stops = limit_attrs(o.dt_s);
            let range =
                if o.joint_limits { format!(r#" range="{} {}"{stops}"#, j.lower, j.upper) } else { String::new() };
            let motor = format!(
                r#"<joint name="{}" type="hinge" axis="{axis}"{range} armature="{armature}" damping="{damping}" frictionloss="{friction}"/>"#,
                j.name
            );
            let mut play = None;
            if backlash > 0.0 {
                let m = crate::BACKLASH_BODY_MASS_KG;
                let _ = writeln!(x, r#"<body name="{}_backlash" {}>"#, link.name, pose_attrs(&j.parent_from_joint));
                let _ = writeln!(x, r#"<inertial pos="0 0 0" mass="{m}" diaginertia="1e-9 1e-9 1e-9"/>"#);
                x.push_str(&motor);
                x.push('\n');
                let _ = writeln!(x, r#"<body name="{}">"#, link.name);
                let name = format!("{}_play", j.name);
                let _ = writeln!(
                    x,
                    r#"<joint name="{name}" type="hinge" axis="{axis}" range="{} {}"{stops}/>"#,
                    -0.5 * backlash,
                    0.5 * backlash
                );
                play = Some(name);
                close += 2;
            } else {
                let _ = writeln!(x, r#"<body name="{}" {}>"#, link.name, pose_attrs(&j.parent_from_joint));
                x.push_str(&motor);
                x.push('\n');
                close += 1;
            }
            x.push_str(&inertial(link.mass, &link.com, &link.inertia));
            x.push('\n');
            names.com_bodies.push(link.name.clone());
            let mut own = link_geoms(link, &mut x, &mut names);
            let act = format!("{}_servo", j.name);
            let _ = writeln!(
                actuators,
                r#"    <general name="{act}" joint="{}" gaintype="fixed" biastype="affine" gainprm="0" biasprm="0 0 0"/>"#,
                j.name
            );
            leg_joints[k] = Some((j.name.clone(), play, act));
            if c == 5 {
                let sole = &leg.sole;
                let _ = writeln!(x, r#"<body name="{}" {}>"#, sole.name, pose_attrs(&leg.ankle_from_foot));
                if sole.mass > 0.0 {
                    x.push_str(&inertial(sole.mass, &sole.com, &sole.inertia));
                    x.push('\n');
                }
                names.com_bodies.push(sole.name.clone());
                let g = &sole.collisions[0];
                let sole_geom = format!("{}_sole", sole.name);
                x.push_str(&geom(&sole_geom, &g.shape, &g.link_from_shape, r#"contype="0" conaffinity="0""#));
                x.push('\n');
                x.push_str("</body>\n");
                for (gi, &(_, _, mu)) in o.ground.iter().enumerate().filter(|_| o.native_sole_contact) {
                    let mu = o.sole_friction[s].map_or(mu, |m| m.min(mu));
                    let _ = writeln!(
                        pairs,
                        r#"    <pair geom1="ground{gi}" geom2="{sole_geom}" condim="3" friction="{mu} {mu} 0 0 0"{contact}/>"#
                    );
                }
                own.insert(0, sole_geom);
                names.feet.push((own, sole.name.clone()));
            }
        }
        for _ in 0..close {
            x.push_str("</body>\n");
        }
        names.joints.extend(leg_joints.into_iter().map(|j| j.expect("every role is on the chain")));
    }
    x.push_str("    </body>\n  </worldbody>\n");
    let _ = write!(x, "  <contact>\n{pairs}  </contact>\n  <actuator>\n{actuators}  </actuator>\n</mujoco>\n");
    (x, names)
}
