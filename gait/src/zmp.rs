//! The dynamic prediction beside the static one (beyond the thesis, which
//! discusses the ZMP in its chapter 2 but plans statically): the planned
//! **zero-moment point** of the whole planned motion on flat ground, and the
//! cart-table estimate beside it.
//!
//! # What is computed, per plan sample
//!
//! * **Multi-body ZMP** on the ground plane, from every link's mass, centre of
//!   mass and inertia (the URDF's), each link's COM acceleration a_i and the
//!   rate of its angular momentum about its COM, Ldot_i (Kajita et al.,
//!   *Introduction to Humanoid Robotics*, eq. 3.68 with the angular term):
//!
//!   ```text
//!   x_zmp = (sum m_i (zdd_i + g) x_i - sum m_i xdd_i z_i - sum Ldot_iy) / sum m_i (zdd_i + g)
//!   y_zmp = (sum m_i (zdd_i + g) y_i - sum m_i ydd_i z_i + sum Ldot_ix) / sum m_i (zdd_i + g)
//!   ```
//!
//!   with z_i the height of link i's COM above the ground, Ldot_i =
//!   I_i alpha_i + omega_i x (I_i omega_i) (I_i the inertia about the COM in
//!   world axes). It is the point of the ground about which gravity and the
//!   inertial forces have no horizontal moment: where the feet must put the
//!   centre of pressure for the planned motion to happen. With no motion it
//!   is the COG of eq. 5.2, exactly.
//! * **Cart-table estimate** `c - (c_z / g) c''` (one point mass at the
//!   height of the COM; Kajita's cart-table model), from the COM
//!   acceleration of the same motion.
//! * The ZMP's signed distance to the planned support polygon (the one the
//!   static test uses, 5.2; > 0 inside) and the static-to-dynamic gap
//!   `|zmp - cog|`.
//!
//! # The torso in the world
//!
//! The plan gives the feet in BBKS; the world motion of the torso follows
//! from the feet the plan has planted ([`planned_ukks_origins`], which the
//! simulation's prediction uses too): a planted foot does not move in the
//! world, so UKKS moves by minus that foot's BBKS motion, and its
//! acceleration is minus the foot's BBKS acceleration (the mean over the
//! planted feet, as for the position). The torso stays upright (the plan's
//! assumption, 5.2): no torso rotation.
//!
//! # Accelerations, analytically
//!
//! From the interpolation's analytic first and second derivatives of the
//! foot targets (v, a, in BBKS; feet flat, so no foot rotation), per leg:
//!
//! * qdot = J^-1 (v, 0) (3.30-3.32; the plan's own joint velocities),
//! * qddot = J^-1 ((a, 0) - Jdot qdot), where Jdot qdot is the foot's
//!   spatial acceleration at qddot = 0: one forward recursion with qddot = 0
//!   (below) gives it without differentiating J,
//! * then a forward recursion over the chain (the velocity and acceleration
//!   pass of the recursive Newton-Euler algorithm), for joint k with axis
//!   z_k through p_k, parent k-1 (the torso for k = 1, at rest relative to UKKS):
//!
//!   ```text
//!   omega_k = omega_{k-1} + z_k qd_k
//!   alpha_k = alpha_{k-1} + z_k qdd_k + omega_{k-1} x z_k qd_k
//!   a(p_k)  = a(p_{k-1}) + alpha_{k-1} x (p_k - p_{k-1}) + omega_{k-1} x (omega_{k-1} x (p_k - p_{k-1}))
//!   a(c_k)  = a(p_k) + alpha_k x (c_k - p_k) + omega_k x (omega_k x (c_k - p_k))
//!   ```
//!
//!   plus the torso's world acceleration for every point.
//!
//! Nothing is differenced; the tests check the result against a fine
//! central difference of the plan's own positions.
//!
//! # Frames and units
//!
//! SI. Positions of the result are in the **UKKS ground plane** (x, y of the
//! UKKS at that sample, as the plan's COG and polygon), accelerations in the
//! world (whose axes are UKKS's: the torso does not rotate), heights above the
//! ground (the planted soles' bottom face).

use biped_model::{Leg, LegFrames, LegJoints, Robot, Side};
use nalgebra::{Matrix3, Point2, Point3, Vector3, Vector6};

use crate::{GaitError, LegSample, Plan, static_stability};

/// The plan carried into the world ([`crate::placement`]), re-exported here
/// where it was first defined.
pub use crate::placement::{planned_ukks_origins, planted_feet, planted_of};

/// Gravity used for the ZMP, m/s^2: the model crate's, the simulation's too.
pub use biped_model::GRAVITY_M_PER_S2;

/// The planned dynamics at one plan sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpSample {
    /// The multi-body ZMP, UKKS ground plane, m. NaN when the vertical force
    /// sum m (g + zdd) is not positive (the plan would leave the ground).
    pub zmp_in_ukks: Point2<f64>,
    /// The cart-table estimate c - (c_z / g) c'', UKKS ground plane, m.
    pub cart_table_in_ukks: Point2<f64>,
    /// Signed distance of the ZMP to the planned support polygon, m (> 0 inside).
    pub margin_m: f64,
    /// The static-to-dynamic gap |zmp - cog|, m.
    pub gap_m: f64,
    /// Whole-robot COM acceleration in the world, m/s^2.
    pub com_acc_in_world: Vector3<f64>,
    /// Torso (UKKS origin) acceleration in the world, m/s^2.
    pub torso_acc_in_world: Vector3<f64>,
    /// Height of the COM above the ground, m.
    pub com_height_m: f64,
}

/// One rigid body's contribution to the ZMP: its mass, the position of its
/// COM (x, y in the ground plane, z = height above the ground), the COM's
/// acceleration and the rate of its angular momentum about the COM.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMotion {
    /// Mass, kg.
    pub mass_kg: f64,
    /// COM position, m (z above the ground).
    pub com: Point3<f64>,
    /// COM acceleration, m/s^2.
    pub com_acc: Vector3<f64>,
    /// dL/dt about the COM, N m.
    pub angular_momentum_rate: Vector3<f64>,
}

/// The multi-body ZMP on the ground plane z = 0 (module docs), or `None`
/// when sum m (g + zdd) <= 0 (no contact force can hold the motion).
pub fn multibody_zmp(bodies: &[BodyMotion], g: f64) -> Option<Point2<f64>> {
    let mut sums = ZmpSums::default();
    bodies.iter().for_each(|b| sums.add(b, g));
    sums.zmp()
}

/// The sums of [`multibody_zmp`]'s numerators and denominator, body by body.
#[derive(Debug, Clone, Copy, Default)]
struct ZmpSums {
    den: f64,
    nx: f64,
    ny: f64,
}

impl ZmpSums {
    fn add(&mut self, b: &BodyMotion, g: f64) {
        let w = b.mass_kg * (b.com_acc.z + g);
        self.den += w;
        self.nx += w * b.com.x - b.mass_kg * b.com_acc.x * b.com.z - b.angular_momentum_rate.y;
        self.ny += w * b.com.y - b.mass_kg * b.com_acc.y * b.com.z + b.angular_momentum_rate.x;
    }

    fn zmp(&self) -> Option<Point2<f64>> {
        (self.den > 0.0).then(|| Point2::new(self.nx / self.den, self.ny / self.den))
    }
}

/// The cart-table estimate c - (c_z / g) c'' for a COM at `com` (z above the
/// ground) accelerating at `com_acc`.
pub fn cart_table_zmp(com: &Point3<f64>, com_acc: &Vector3<f64>, g: f64) -> Point2<f64> {
    Point2::new(com.x - com.z / g * com_acc.x, com.y - com.z / g * com_acc.y)
}

/// Rate of angular momentum about the COM of a body with inertia `inertia_world`
/// (about its COM, world axes), angular velocity `omega` and acceleration `alpha`.
pub fn angular_momentum_rate(inertia_world: &Matrix3<f64>, omega: &Vector3<f64>, alpha: &Vector3<f64>) -> Vector3<f64> {
    mat_vec(inertia_world, alpha) + omega.cross(&mat_vec(inertia_world, omega))
}

/// One leg at (q, qd), the part of the forward recursion (module docs) that
/// does not depend on qdd: one pass at qdd = 0, which gives every link's
/// angular velocity, the velocity-product terms of its angular acceleration
/// and of its joint origin's acceleration, and Jdot qd (the foot's
/// acceleration). What qdd adds is linear in qdd: [`LegBias::for_each_link`]
/// adds it in a second, cheaper pass (no velocity products, no frame
/// rotations). The two together are the recursion of the module docs
/// regrouped; a test checks them against it.
#[derive(Debug, Clone, Copy, Default)]
struct LegBias {
    /// Per link (the 6 joint links, then the sole): BBKS from the link frame, rotation.
    rot: [Matrix3<f64>; 7],
    /// Per link: COM in BBKS, m.
    com: [Point3<f64>; 7],
    /// Per link: COM minus the origin of the last joint that moves it, m.
    r: [Vector3<f64>; 7],
    /// Per link: angular velocity, rad/s.
    omega: [Vector3<f64>; 7],
    /// Per link: angular acceleration at qdd = 0, rad/s^2.
    alpha: [Vector3<f64>; 7],
    /// Per link: acceleration (relative to the torso, at qdd = 0) of the origin
    /// of the last joint that moves it, m/s^2.
    a_origin: [Vector3<f64>; 7],
    /// Joint axes in BBKS (unit).
    z: [Vector3<f64>; 6],
    /// Joint origins in BBKS, m.
    p: [Vector3<f64>; 6],
    /// The foot frame origin's linear and the foot's angular acceleration at qdd = 0 (Jdot qd).
    foot_acc: Vector6<f64>,
    /// The leg's chain order ([`Leg::chain`]): the arrays are by role.
    chain: [usize; 6],
}

/// m v, written out (the sums in nalgebra's order; measured with callgrind,
/// 0.4 % fewer instructions per ZMP sample than its general product).
fn mat_vec(m: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        m.m11 * v.x + m.m12 * v.y + m.m13 * v.z,
        m.m21 * v.x + m.m22 * v.y + m.m23 * v.z,
        m.m31 * v.x + m.m32 * v.y + m.m33 * v.z,
    )
}

/// m^T v, written out (see [`mat_vec`]).
fn tr_mat_vec(m: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        m.m11 * v.x + m.m21 * v.y + m.m31 * v.z,
        m.m12 * v.x + m.m22 * v.y + m.m32 * v.z,
        m.m13 * v.x + m.m23 * v.y + m.m33 * v.z,
    )
}

/// a(x) = a(o) + alpha x r + omega x (omega x r) for a point x = o + r of a rigid body.
fn point_acc(a_origin: Vector3<f64>, alpha: &Vector3<f64>, omega: &Vector3<f64>, r: Vector3<f64>) -> Vector3<f64> {
    a_origin + alpha.cross(&r) + omega.cross(&omega.cross(&r))
}

impl LegBias {
    /// The recursion at qdd = 0 (module docs).
    fn new(leg: &Leg, f: &LegFrames, qd: &LegJoints) -> LegBias {
        let mut b = LegBias::default();
        let mut omega = Vector3::zeros();
        let mut alpha = Vector3::zeros();
        let mut p_prev = f.bbks_from_joint[leg.chain[0]].translation.vector;
        let mut a_prev = Vector3::zeros();
        b.chain = leg.chain;
        // Along the chain, torso to foot; the arrays are by role (thesis order).
        for &k in &leg.chain {
            let rot = *f.bbks_from_joint[k].rotation.to_rotation_matrix().matrix();
            let p = f.bbks_from_joint[k].translation.vector;
            // p_k is fixed on the link before it on the chain (the torso for the
            // first joint, at rest relative to UKKS).
            let a_p = point_acc(a_prev, &alpha, &omega, p - p_prev);
            let axis = &leg.joints[k].axis;
            // The x axis (every joint of the thesis robot): the first column, exactly the product.
            let z = if axis.x == 1.0 { rot.column(0).into_owned() } else { mat_vec(&rot, axis) };
            let zqd = z * qd[k];
            alpha += omega.cross(&zqd);
            omega += zqd;
            let c = mat_vec(&rot, &leg.links[k].com.coords) + p;
            b.rot[k] = rot;
            b.com[k] = Point3::from(c);
            b.r[k] = c - p;
            b.omega[k] = omega;
            b.alpha[k] = alpha;
            b.a_origin[k] = a_p;
            b.z[k] = z;
            b.p[k] = p;
            p_prev = p;
            a_prev = a_p;
        }
        let rot = *f.bbks_from_foot.rotation.to_rotation_matrix().matrix();
        let p_foot = f.bbks_from_foot.translation.vector;
        let c = mat_vec(&rot, &leg.sole.com.coords) + p_foot;
        b.rot[6] = rot;
        b.com[6] = Point3::from(c);
        b.r[6] = c - p_prev;
        b.omega[6] = omega;
        b.alpha[6] = alpha;
        b.a_origin[6] = a_prev;
        let a_foot = point_acc(a_prev, &alpha, &omega, p_foot - p_prev);
        b.foot_acc = Vector6::new(a_foot.x, a_foot.y, a_foot.z, alpha.x, alpha.y, alpha.z);
        b
    }

    /// Calls `f(k, acc, alpha)` for every link k (the 6 joint links, then the
    /// sole): its COM acceleration relative to the torso and its angular
    /// acceleration (BBKS axes) at joint accelerations `qdd`, from the
    /// bias and the parts linear in qdd,
    /// alpha_q,k = alpha_q,k-1 + z_k qdd_k,
    /// a_q(p_k) = a_q(p_k-1) + alpha_q,k-1 x (p_k - p_k-1),
    /// alpha_k = bias + alpha_q,k, a(p_k) = bias + a_q(p_k),
    /// a(c_k) = a(p_k) + alpha_k x (c_k - p_k) + omega_k x (omega_k x (c_k - p_k)).
    fn for_each_link(&self, qdd: &LegJoints, mut f: impl FnMut(usize, Vector3<f64>, Vector3<f64>)) {
        let mut alpha_q = Vector3::zeros();
        let mut a_q = Vector3::zeros();
        for (i, &k) in self.chain.iter().enumerate() {
            if i > 0 {
                a_q += alpha_q.cross(&(self.p[k] - self.p[self.chain[i - 1]]));
            }
            alpha_q += self.z[k] * qdd[k];
            let alpha = self.alpha[k] + alpha_q;
            f(k, point_acc(self.a_origin[k] + a_q, &alpha, &self.omega[k], self.r[k]), alpha);
        }
        let alpha = self.alpha[6] + alpha_q;
        f(6, point_acc(self.a_origin[6] + a_q, &alpha, &self.omega[6], self.r[6]), alpha);
    }
}

/// Joint accelerations for a flat foot target accelerating at `acc` (BBKS):
/// qddot = J^-1 ((acc, 0) - Jdot qdot), `None` at a singular pose.
pub fn joint_accelerations(leg: &Leg, q: &LegJoints, qd: &LegJoints, acc: &Vector3<f64>) -> Option<LegJoints> {
    let f = leg.frames(q);
    joint_accelerations_with(&LegBias::new(leg, &f, qd), acc, &leg.jacobian_from_frames(&f).lu())
}

/// The LU factors of a leg's Jacobian (the plan keeps those of its velocity solve).
pub type JacobianLu = nalgebra::linalg::LU<f64, nalgebra::U6, nalgebra::U6>;

fn joint_accelerations_with(bias: &LegBias, acc: &Vector3<f64>, lu: &JacobianLu) -> Option<LegJoints> {
    let target = Vector6::new(acc.x, acc.y, acc.z, 0.0, 0.0, 0.0) - bias.foot_acc;
    lu.solve(&target)
}

/// The state of the whole robot at one instant of a plan: joint angles,
/// velocities and accelerations per leg (left first), the torso's world
/// acceleration, and the ground height in UKKS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotMotion {
    /// Joint angles, rad.
    pub q: [LegJoints; 2],
    /// Joint velocities, rad/s.
    pub qd: [LegJoints; 2],
    /// Joint accelerations, rad/s^2.
    pub qdd: [LegJoints; 2],
    /// Torso (UKKS) acceleration in the world, m/s^2; the torso does not rotate.
    pub torso_acc_in_world: Vector3<f64>,
    /// Height of the ground in UKKS, m (negative: below the hips).
    pub ground_z_in_ukks: f64,
}

/// Every body's motion (torso first, then the left and the right leg's links
/// and soles) for [`multibody_zmp`], positions in UKKS with z measured from
/// the ground.
pub fn body_motions(robot: &Robot, m: &RobotMotion) -> Vec<BodyMotion> {
    let frames = [robot.leg(Side::Left).frames(&m.q[0]), robot.leg(Side::Right).frames(&m.q[1])];
    let mut out = Vec::with_capacity(MAX_BODIES);
    for_each_body(robot, m, &leg_biases(robot, &frames, &m.qd), |b| out.push(b));
    out
}

/// Torso, 6 links and a sole per leg.
const MAX_BODIES: usize = 15;

fn leg_biases(robot: &Robot, frames: &[LegFrames; 2], qd: &[LegJoints; 2]) -> [LegBias; 2] {
    [LegBias::new(robot.leg(Side::Left), &frames[0], &qd[0]), LegBias::new(robot.leg(Side::Right), &frames[1], &qd[1])]
}

/// Calls `f` with every body's motion (no allocation: the plan's hot path),
/// the legs' biases at `m.q`, `m.qd`.
fn for_each_body(robot: &Robot, m: &RobotMotion, biases: &[LegBias; 2], mut f: impl FnMut(BodyMotion)) {
    let lift = |p: Point3<f64>| Point3::new(p.x, p.y, p.z - m.ground_z_in_ukks);
    f(BodyMotion {
        mass_kg: robot.torso.mass,
        com: lift(robot.torso.com),
        com_acc: m.torso_acc_in_world,
        angular_momentum_rate: Vector3::zeros(),
    });
    for (s, side) in Side::BOTH.into_iter().enumerate() {
        let leg = robot.leg(side);
        let b = &biases[s];
        // UKKS from BBKS is a translation ([`Leg::ukks_from_bbks`]); adding it
        // is exactly what the isometry does then, without its quaternion product.
        let ukks_from_bbks = &leg.ukks_from_bbks;
        let translation_only = ukks_from_bbks.rotation.imag() == Vector3::zeros();
        let to_ukks =
            |c: &Point3<f64>| if translation_only { c + ukks_from_bbks.translation.vector } else { ukks_from_bbks * c };
        b.for_each_link(&m.qdd[s], |k, acc, alpha| {
            let link = if k < 6 { &leg.links[k] } else { &leg.sole };
            if link.mass <= 0.0 {
                return;
            }
            // In the link's axes: Ldot = R (I alpha_l + omega_l x I omega_l).
            let r = &b.rot[k];
            let (omega_l, alpha_l) = (tr_mat_vec(r, &b.omega[k]), tr_mat_vec(r, &alpha));
            f(BodyMotion {
                mass_kg: link.mass,
                com: lift(to_ukks(&b.com[k])),
                com_acc: acc + m.torso_acc_in_world,
                angular_momentum_rate: mat_vec(r, &angular_momentum_rate(&link.inertia, &omega_l, &alpha_l)),
            });
        });
    }
}

/// The planned ZMP of every sample of `plan` (module docs), or `None` when
/// the plan has no velocities ([`crate::Interpolation::None`]: no motion is
/// invented, so no dynamics either).
///
/// Samples where IK failed, or where the Jacobian is singular, use the held
/// joint angles; their joint accelerations are taken as 0 (the plan marks
/// them as violations anyway).
///
/// Errors: re-sampling the plan's support points fails (only for a plan not
/// made by [`crate::plan()`]), or gives another number of samples.
pub fn planned_zmp(robot: &Robot, plan: &Plan) -> Result<Option<Vec<ZmpSample>>, GaitError> {
    if !plan.has_velocities() {
        return Ok(None);
    }
    // [`crate::plan`] computes it with the samples; a hand-made plan may lack it.
    if let Some(z) = plan.samples.iter().map(|s| s.zmp).collect::<Option<Vec<_>>>() {
        return Ok(Some(z));
    }
    let feet = crate::sample(&plan.support_points, plan.config.interp, plan.config.dt_s)?;
    let Some(acc) = &feet.acc else { return Ok(None) };
    if feet.len() != plan.samples.len() {
        return Err(GaitError::LengthMismatch {
            what: "planned ZMP",
            left_name: "plan samples",
            left_len: plan.samples.len(),
            right_name: "re-sampled feet",
            right_len: feet.len(),
        });
    }
    let out = plan
        .samples
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let frames = [robot.leg(Side::Left).frames(&s.legs[0].q), robot.leg(Side::Right).frames(&s.legs[1].q)];
            zmp_at(
                robot,
                &frames,
                [None, None],
                [&s.legs[0], &s.legs[1]],
                [acc[0][i], acc[1][i]],
                planted_feet(plan, i),
                &s.polygon_in_ukks,
                s.cog_in_ukks(),
            )
        })
        .collect();
    Ok(Some(out))
}

/// The planned ZMP of one sample: the legs' frames and samples (joint angles
/// and velocities), the foot targets' accelerations (BBKS), which feet are
/// planted, the planned polygon and COG (UKKS ground plane), and the LU
/// factors of the legs' Jacobians where the caller has them (else they are
/// computed). The plan calls this for every sample; a leg without velocities
/// (singular Jacobian) or whose acceleration cannot be solved gets zero joint
/// velocities or accelerations.
#[allow(clippy::too_many_arguments)] // reason: one sample's state, passed once from the plan loop
pub fn zmp_at(
    robot: &Robot,
    frames: &[LegFrames; 2],
    lus: [Option<&JacobianLu>; 2],
    legs: [&LegSample; 2],
    foot_acc_in_bbks: [Vector3<f64>; 2],
    planted: [bool; 2],
    polygon_in_ukks: &[Point2<f64>],
    cog_in_ukks: Point2<f64>,
) -> ZmpSample {
    let count = planted.iter().filter(|&&p| p).count().max(1) as f64;
    let mut torso_acc = Vector3::zeros();
    let mut ground = 0.0;
    let mut q = [LegJoints::zeros(); 2];
    let mut qd = [LegJoints::zeros(); 2];
    let mut qdd = [LegJoints::zeros(); 2];
    let biases = leg_biases(robot, frames, &legs.map(|l| l.qd.unwrap_or_else(LegJoints::zeros)));
    for (k, side) in Side::BOTH.into_iter().enumerate() {
        let leg = robot.leg(side);
        let f = &frames[k];
        q[k] = legs[k].q;
        qd[k] = legs[k].qd.unwrap_or_else(LegJoints::zeros);
        let solved = match lus[k] {
            Some(lu) => joint_accelerations_with(&biases[k], &foot_acc_in_bbks[k], lu),
            None => joint_accelerations_with(&biases[k], &foot_acc_in_bbks[k], &leg.jacobian_from_frames(f).lu()),
        };
        qdd[k] = solved.unwrap_or_else(LegJoints::zeros);
        if planted[k] {
            // A planted foot is still in the world: UKKS moves by minus its motion.
            torso_acc -= foot_acc_in_bbks[k] / count;
            ground +=
                (leg.ukks_from_bbks.translation.vector.z + f.bbks_from_foot.translation.vector.z + leg.sole_z) / count;
        }
    }
    if planted.iter().all(|&p| !p) {
        // Never for a plan (some foot is always down); the lower sole then.
        ground = Side::BOTH
            .iter()
            .enumerate()
            .map(|(k, &side)| {
                let leg = robot.leg(side);
                leg.ukks_from_bbks.translation.vector.z + frames[k].bbks_from_foot.translation.vector.z + leg.sole_z
            })
            .fold(f64::INFINITY, f64::min);
    }
    let motion = RobotMotion { q, qd, qdd, torso_acc_in_world: torso_acc, ground_z_in_ukks: ground };
    zmp_sample_from_biases(robot, &motion, &biases, polygon_in_ukks, cog_in_ukks, GRAVITY_M_PER_S2)
}

/// The ZMP, cart-table estimate, margins and gap of one robot state over a
/// support polygon (UKKS ground plane).
pub fn zmp_sample(
    robot: &Robot,
    motion: &RobotMotion,
    polygon_in_ukks: &[Point2<f64>],
    cog_in_ukks: Point2<f64>,
    g: f64,
) -> ZmpSample {
    let frames = [robot.leg(Side::Left).frames(&motion.q[0]), robot.leg(Side::Right).frames(&motion.q[1])];
    zmp_sample_from_biases(robot, motion, &leg_biases(robot, &frames, &motion.qd), polygon_in_ukks, cog_in_ukks, g)
}

fn zmp_sample_from_biases(
    robot: &Robot,
    motion: &RobotMotion,
    biases: &[LegBias; 2],
    polygon_in_ukks: &[Point2<f64>],
    cog_in_ukks: Point2<f64>,
    g: f64,
) -> ZmpSample {
    let mut sums = ZmpSums::default();
    let (mut mass, mut weighted_com, mut weighted_acc) = (0.0, Vector3::zeros(), Vector3::zeros());
    for_each_body(robot, motion, biases, |b| {
        sums.add(&b, g);
        mass += b.mass_kg;
        weighted_com += b.com.coords * b.mass_kg;
        weighted_acc += b.com_acc * b.mass_kg;
    });
    let com = Point3::from(weighted_com / mass);
    let com_acc = weighted_acc / mass;
    let zmp = sums.zmp().unwrap_or(Point2::new(f64::NAN, f64::NAN));
    let cart = cart_table_zmp(&com, &com_acc, g);
    ZmpSample {
        zmp_in_ukks: zmp,
        cart_table_in_ukks: cart,
        margin_m: polygon_margin_m(polygon_in_ukks, zmp),
        gap_m: (zmp - cog_in_ukks).norm(),
        com_acc_in_world: com_acc,
        torso_acc_in_world: motion.torso_acc_in_world,
        com_height_m: com.z,
    }
}

/// [`static_stability`]'s `margin_m`, the same number, without the rest of
/// its verdict (the chords of `stable_x`, `stable_y`) and without the
/// distances to the edge segments when `p` is inside: then the margin is the
/// smallest signed distance to the edge lines, computed here by the same
/// expression. Outside, or for a degenerate polygon, it is
/// [`static_stability`]'s own.
fn polygon_margin_m(hull_ccw: &[Point2<f64>], p: Point2<f64>) -> f64 {
    let n = hull_ccw.len();
    if n < 3 || !(p.x.is_finite() && p.y.is_finite()) {
        return static_stability(hull_ccw, p).margin_m;
    }
    let (mut area2, mut longest, mut inside) = (0.0, 0.0f64, f64::INFINITY);
    for i in 0..n {
        let (a, b) = (hull_ccw[i], hull_ccw[(i + 1) % n]);
        area2 += a.x * b.y - b.x * a.y;
        let e = b - a;
        let len = e.norm();
        longest = longest.max(len);
        if len > 0.0 {
            inside = inside.min((e.x * (p.y - a.y) - e.y * (p.x - a.x)) / len);
        }
    }
    let degenerate = area2.is_nan() || area2.abs() <= crate::polygon::COLLINEAR_TOLERANCE * longest * longest;
    if degenerate || area2 < 0.0 || inside < 0.0 {
        return static_stability(hull_ccw, p).margin_m;
    }
    inside
}

/// Smallest ZMP margin over `zmp`, m (NaN samples count as -infinity).
pub fn min_zmp_margin_m(zmp: &[ZmpSample]) -> f64 {
    zmp.iter().map(|z| if z.margin_m.is_nan() { f64::NEG_INFINITY } else { z.margin_m }).fold(f64::INFINITY, f64::min)
}

/// The planned ZMP stays inside (or on, within
/// [`crate::BOUNDARY_TOLERANCE_M`]) the planned support polygon at every sample.
pub fn zmp_stable(zmp: &[ZmpSample]) -> bool {
    min_zmp_margin_m(zmp) >= -crate::BOUNDARY_TOLERANCE_M
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GaitParams, Interpolation, PlanConfig, plan};
    use approx::assert_abs_diff_eq;

    fn thesis_plan(interp: Interpolation) -> Plan {
        let cfg = PlanConfig { interp, ..PlanConfig::thesis() };
        plan(&Robot::thesis(), &cfg).unwrap()
    }

    fn motion_at(p: &Plan, i: usize) -> RobotMotion {
        let robot = Robot::thesis();
        let s = &p.samples[i];
        let sole_z = robot.sole_corners_in_ukks(Side::Left, &s.legs[0].q)[0].z;
        RobotMotion {
            q: [s.legs[0].q, s.legs[1].q],
            qd: [LegJoints::zeros(); 2],
            qdd: [LegJoints::zeros(); 2],
            torso_acc_in_world: Vector3::zeros(),
            ground_z_in_ukks: sole_z,
        }
    }

    /// The planned ZMP as it was computed before the bias/linear split
    /// (gait/src/zmp.rs as of e64768a: two full recursions per leg, the
    /// axes by quaternion), kept verbatim as the reference of
    /// `the_split_recursion_equals_the_previous_two_full_passes`.
    mod previous {
        use super::super::*;

        pub struct LinkKinematics {
            pub com: Point3<f64>,
            pub acc: Vector3<f64>,
            pub omega: Vector3<f64>,
            pub alpha: Vector3<f64>,
        }

        pub fn leg_motion(
            leg: &Leg,
            f: &LegFrames,
            qd: &LegJoints,
            qdd: &LegJoints,
        ) -> (Vec<LinkKinematics>, Vector6<f64>) {
            let mut omega = Vector3::zeros();
            let mut alpha = Vector3::zeros();
            let mut p_prev = f.bbks_from_joint[leg.chain[0]].translation.vector;
            let mut a_prev = Vector3::zeros();
            let point_acc = |a_origin: Vector3<f64>, alpha: &Vector3<f64>, omega: &Vector3<f64>, r: Vector3<f64>| {
                a_origin + alpha.cross(&r) + omega.cross(&omega.cross(&r))
            };
            let mut links: Vec<Option<LinkKinematics>> = (0..6).map(|_| None).collect();
            for &k in &leg.chain {
                let p = f.bbks_from_joint[k].translation.vector;
                let a_p = point_acc(a_prev, &alpha, &omega, p - p_prev);
                let z = f.axis_in_bbks(leg, k);
                alpha += z * qdd[k] + omega.cross(&(z * qd[k]));
                omega += z * qd[k];
                let c = f.bbks_from_joint[k] * leg.links[k].com;
                links[k] =
                    Some(LinkKinematics { com: c, acc: point_acc(a_p, &alpha, &omega, c.coords - p), omega, alpha });
                p_prev = p;
                a_prev = a_p;
            }
            let mut links: Vec<LinkKinematics> =
                links.into_iter().map(|l| l.expect("every role is on the chain")).collect();
            let c = f.bbks_from_foot * leg.sole.com;
            links.push(LinkKinematics {
                com: c,
                acc: point_acc(a_prev, &alpha, &omega, c.coords - p_prev),
                omega,
                alpha,
            });
            let a_foot = point_acc(a_prev, &alpha, &omega, f.bbks_from_foot.translation.vector - p_prev);
            (links, Vector6::new(a_foot.x, a_foot.y, a_foot.z, alpha.x, alpha.y, alpha.z))
        }

        /// ZMP, cart-table point, COM acceleration and height of one plan
        /// sample, as `zmp_at` computed them.
        pub fn zmp(
            robot: &Robot,
            s: &crate::Sample,
            acc: [Vector3<f64>; 2],
            planted: [bool; 2],
        ) -> (Point2<f64>, Point2<f64>, Vector3<f64>, f64) {
            let count = planted.iter().filter(|&&p| p).count().max(1) as f64;
            let mut torso_acc = Vector3::zeros();
            let mut ground = 0.0;
            let mut bodies = vec![];
            let mut legs = vec![];
            for (k, side) in Side::BOTH.into_iter().enumerate() {
                let leg = robot.leg(side);
                let f = leg.frames(&s.legs[k].q);
                let qd = s.legs[k].qd.unwrap_or_else(LegJoints::zeros);
                let bias = leg_motion(leg, &f, &qd, &LegJoints::zeros()).1;
                let target = Vector6::new(acc[k].x, acc[k].y, acc[k].z, 0.0, 0.0, 0.0) - bias;
                let qdd = leg.jacobian_from_frames(&f).lu().solve(&target).unwrap_or_else(LegJoints::zeros);
                if planted[k] {
                    torso_acc -= acc[k] / count;
                    ground +=
                        (leg.ukks_from_bbks.translation.vector.z + f.bbks_from_foot.translation.vector.z + leg.sole_z)
                            / count;
                }
                legs.push((f, qd, qdd));
            }
            let lift = |p: Point3<f64>| Point3::new(p.x, p.y, p.z - ground);
            bodies.push(BodyMotion {
                mass_kg: robot.torso.mass,
                com: lift(robot.torso.com),
                com_acc: torso_acc,
                angular_momentum_rate: Vector3::zeros(),
            });
            for (s, side) in Side::BOTH.into_iter().enumerate() {
                let leg = robot.leg(side);
                let (fr, qd, qdd) = &legs[s];
                for (k, l) in leg_motion(leg, fr, qd, qdd).0.iter().enumerate() {
                    let (link, rot) = if k < 6 {
                        (&leg.links[k], fr.bbks_from_joint[k].rotation)
                    } else {
                        (&leg.sole, fr.bbks_from_foot.rotation)
                    };
                    if link.mass <= 0.0 {
                        continue;
                    }
                    let r = rot.to_rotation_matrix();
                    let (omega_l, alpha_l) = (r.transpose() * l.omega, r.transpose() * l.alpha);
                    bodies.push(BodyMotion {
                        mass_kg: link.mass,
                        com: lift(leg.ukks_from_bbks * l.com),
                        com_acc: l.acc + torso_acc,
                        angular_momentum_rate: r * angular_momentum_rate(&link.inertia, &omega_l, &alpha_l),
                    });
                }
            }
            let mass: f64 = bodies.iter().map(|b| b.mass_kg).sum();
            let com = Point3::from(bodies.iter().map(|b| b.com.coords * b.mass_kg).sum::<Vector3<f64>>() / mass);
            let com_acc = bodies.iter().map(|b| b.com_acc * b.mass_kg).sum::<Vector3<f64>>() / mass;
            let (den, nx, ny) = bodies.iter().fold((0.0, 0.0, 0.0), |(d, x, y), b| {
                let w = b.mass_kg * (b.com_acc.z + GRAVITY_M_PER_S2);
                (
                    d + w,
                    x + w * b.com.x - b.mass_kg * b.com_acc.x * b.com.z - b.angular_momentum_rate.y,
                    y + w * b.com.y - b.mass_kg * b.com_acc.y * b.com.z + b.angular_momentum_rate.x,
                )
            });
            (Point2::new(nx / den, ny / den), cart_table_zmp(&com, &com_acc, GRAVITY_M_PER_S2), com_acc, com.z)
        }
    }

    #[test]
    fn the_split_recursion_equals_the_previous_two_full_passes() {
        // The plan's ZMP (bias pass + linear pass) against the reference above
        // at every sample of walks from slow to hurried (the 0.5 s step has
        // accelerations of several m/s^2) on each spline: the same sums in
        // another order, so rounding only (bound: 1e-12 m, 1e-12 relative).
        let robot = Robot::thesis();
        let mut max_acc: f64 = 0.0;
        for interp in [Interpolation::Cubic, Interpolation::CubicClamped, Interpolation::BSpline] {
            for t in [0.5, 2.0] {
                let mut cfg = PlanConfig { interp, ..PlanConfig::thesis() };
                cfg.params.step_duration_s = t;
                let p = plan(&robot, &cfg).unwrap();
                let acc = crate::sample(&p.support_points, interp, cfg.dt_s).unwrap().acc.unwrap();
                for (i, s) in p.samples.iter().enumerate() {
                    let z = s.zmp.unwrap();
                    let (zmp, cart, com_acc, com_z) =
                        previous::zmp(&robot, s, [acc[0][i], acc[1][i]], planted_feet(&p, i));
                    let scale = 1.0 + com_acc.norm();
                    let errs = [
                        (z.zmp_in_ukks - zmp).norm(),
                        (z.cart_table_in_ukks - cart).norm(),
                        (z.com_acc_in_world - com_acc).norm() / scale,
                        (z.com_height_m - com_z).abs(),
                    ];
                    for e in errs {
                        assert!(e < 1e-12, "{interp}, t {t} s, sample {i}: {errs:?}");
                    }
                    max_acc = max_acc.max(com_acc.norm());
                    assert_eq!(z.margin_m, static_stability(&s.polygon_in_ukks, z.zmp_in_ukks).margin_m);
                }
            }
        }
        // The comparison covered real dynamics, not only near-static samples.
        assert!(max_acc > 1.0, "largest COM acceleration {max_acc} m/s^2");
    }

    #[test]
    fn a_motionless_robot_has_its_zmp_at_the_cog() {
        // Expectation (exact): with every acceleration and rate zero the ZMP
        // formula reduces to sum m x / sum m, the COG of eq. 5.2.
        let robot = Robot::thesis();
        let p = thesis_plan(Interpolation::Cubic);
        for i in [0, 37, 100, 250, 400] {
            let s = &p.samples[i];
            let z = zmp_sample(&robot, &motion_at(&p, i), &s.polygon_in_ukks, s.cog_in_ukks(), GRAVITY_M_PER_S2);
            assert_abs_diff_eq!(z.zmp_in_ukks.x, s.com_in_ukks.x, epsilon = 1e-9); // 1e-6 mm
            assert_abs_diff_eq!(z.zmp_in_ukks.y, s.com_in_ukks.y, epsilon = 1e-9);
            assert_abs_diff_eq!(z.cart_table_in_ukks, z.zmp_in_ukks, epsilon = 1e-9);
            assert!(z.gap_m < 1e-9);
            assert_abs_diff_eq!(z.margin_m, s.stability.margin_m, epsilon = 1e-9);
        }
    }

    #[test]
    fn a_motionless_plan_has_its_zmp_at_the_cog() {
        // With l = s = h = 0 every support point is the first (eqs. 5.3-5.5:
        // the lowering d is already in it): the whole plan stands still, so
        // its ZMP must be its COG (1e-6 mm).
        let robot = Robot::thesis();
        let cfg = PlanConfig {
            params: GaitParams { step_height_m: 0.0, step_length_m: 0.0, lateral_shift_m: 0.0, ..GaitParams::thesis() },
            ..PlanConfig::thesis()
        };
        let p = plan(&robot, &cfg).unwrap();
        let zmp = planned_zmp(&robot, &p).unwrap().unwrap();
        for (s, z) in p.samples.iter().zip(&zmp) {
            assert!((z.zmp_in_ukks - s.cog_in_ukks()).norm() < 1e-9, "t = {}: gap {} m", s.t_s, z.gap_m);
        }
    }

    #[test]
    fn constant_acceleration_of_the_whole_robot_is_the_cart_table() {
        // Every link accelerates by the same horizontal a and nothing rotates:
        // multi-body ZMP = c - (c_z / g) a exactly (< 0.1 mm asked).
        let robot = Robot::thesis();
        let p = thesis_plan(Interpolation::Cubic);
        for (i, a) in [(0, Vector3::new(1.0, 0.0, 0.0)), (120, Vector3::new(-0.4, 2.5, 0.0))] {
            let s = &p.samples[i];
            let mut m = motion_at(&p, i);
            m.torso_acc_in_world = a;
            let z = zmp_sample(&robot, &m, &s.polygon_in_ukks, s.cog_in_ukks(), GRAVITY_M_PER_S2);
            let c_z = s.com_in_ukks.z - m.ground_z_in_ukks;
            let expect = s.cog_in_ukks() - a.xy() * (c_z / GRAVITY_M_PER_S2);
            assert!((z.zmp_in_ukks - expect).norm() < 1e-4, "multi-body {:?} vs {expect:?}", z.zmp_in_ukks);
            assert!((z.cart_table_in_ukks - expect).norm() < 1e-12);
            assert_abs_diff_eq!(z.com_acc_in_world, a, epsilon = 1e-12);
            // 1 m/s^2 at a COM height of ~0.2 m moves the ZMP ~20 mm.
            assert!((z.gap_m - a.norm() * c_z / GRAVITY_M_PER_S2).abs() < 1e-9);
        }
    }

    #[test]
    fn a_symmetric_body_spun_about_its_com_moves_the_zmp_by_the_angular_term_alone() {
        // A solid sphere (I = 2/5 m r^2 on every axis) at rest at (0.1, 0.2, 0.3):
        // spun up about y at alpha, the COM does not move, so the ZMP moves by
        // -I alpha / (m g) in x and nothing in y; about x, by +I alpha / (m g) in y.
        let (m, r, alpha) = (2.0, 0.05, 30.0);
        let inertia = Matrix3::identity() * (0.4 * m * r * r);
        let com = Point3::new(0.1, 0.2, 0.3);
        let body = |omega: Vector3<f64>, alpha: Vector3<f64>| BodyMotion {
            mass_kg: m,
            com,
            com_acc: Vector3::zeros(),
            angular_momentum_rate: angular_momentum_rate(&inertia, &omega, &alpha),
        };
        let g = GRAVITY_M_PER_S2;
        let shift = 0.4 * m * r * r * alpha / (m * g);
        let zy = multibody_zmp(&[body(Vector3::zeros(), Vector3::new(0.0, alpha, 0.0))], g).unwrap();
        assert_abs_diff_eq!(zy, Point2::new(0.1 - shift, 0.2), epsilon = 1e-15);
        let zx = multibody_zmp(&[body(Vector3::zeros(), Vector3::new(alpha, 0.0, 0.0))], g).unwrap();
        assert_abs_diff_eq!(zx, Point2::new(0.1, 0.2 + shift), epsilon = 1e-15);
        // Steady spin of a symmetric body: omega x I omega = 0, the ZMP stays at the COG.
        let spin = multibody_zmp(&[body(Vector3::new(3.0, -7.0, 2.0), Vector3::zeros())], g).unwrap();
        assert_abs_diff_eq!(spin, Point2::new(0.1, 0.2), epsilon = 1e-15);
        // The cart-table model has no angular term: it stays at the COG.
        assert_abs_diff_eq!(cart_table_zmp(&com, &Vector3::zeros(), g), Point2::new(0.1, 0.2));
    }

    #[test]
    fn a_robot_falling_freely_has_no_zmp() {
        let body = BodyMotion {
            mass_kg: 1.0,
            com: Point3::new(0.0, 0.0, 0.2),
            com_acc: Vector3::new(0.0, 0.0, -GRAVITY_M_PER_S2),
            angular_momentum_rate: Vector3::zeros(),
        };
        assert_eq!(multibody_zmp(&[body], GRAVITY_M_PER_S2), None);
    }

    /// World positions of every body's COM at every sample of a plan, the
    /// torso carried by [`planned_ukks_origins`] (the only thing the test of
    /// the analytic accelerations differences).
    fn com_world_positions(robot: &Robot, p: &Plan) -> Vec<Vec<Point3<f64>>> {
        let origins = planned_ukks_origins(robot, p, Point3::origin());
        p.samples
            .iter()
            .zip(&origins)
            .map(|(s, o)| {
                let m = RobotMotion {
                    q: [s.legs[0].q, s.legs[1].q],
                    qd: [LegJoints::zeros(); 2],
                    qdd: [LegJoints::zeros(); 2],
                    torso_acc_in_world: Vector3::zeros(),
                    ground_z_in_ukks: 0.0,
                };
                body_motions(robot, &m).iter().map(|b| b.com + o.coords).collect()
            })
            .collect()
    }

    #[test]
    fn analytic_accelerations_match_a_fine_central_difference() {
        // The plan at 1 ms; every link COM's world position differenced twice
        // (step 1 ms: truncation ~ h^2 x''''/12, rounding ~ 4 eps x / h^2 =
        // 1e-10 m/s^2) against the analytic a_i at the same samples. Away from
        // the phase boundaries (where the planted feet change and the
        // origins' rule switches) and the IK's own noise (tolerance-level
        // residuals, differenced twice, would dominate: so the IK tolerance
        // is tightened).
        let robot = Robot::thesis();
        let mut cfg = PlanConfig { dt_s: 0.001, ..PlanConfig::thesis() };
        cfg.params.steps = 2;
        cfg.params.step_duration_s = 1.0;
        cfg.ik.position_tolerance_m = 1e-12;
        cfg.ik.orientation_tolerance_rad = 1e-12;
        cfg.ik.max_iterations = 50;
        let p = plan(&robot, &cfg).unwrap();
        assert!(p.ik_ok());
        let pos = com_world_positions(&robot, &p);
        let h = cfg.dt_s;
        let feet = crate::sample(&p.support_points, cfg.interp, cfg.dt_s).unwrap();
        let acc = feet.acc.unwrap();
        let knots = &p.support_points.t_s;
        let mut worst: f64 = 0.0;
        let mut checked = 0;
        for i in 1..p.samples.len() - 1 {
            let t = p.samples[i].t_s;
            if knots.iter().any(|k| (k - t).abs() < 2.5 * h) {
                continue;
            }
            let s = &p.samples[i];
            let planted = planted_feet(&p, i);
            let count = planted.iter().filter(|&&b| b).count() as f64;
            let mut torso_acc = Vector3::zeros();
            let mut q = [LegJoints::zeros(); 2];
            let mut qd = [LegJoints::zeros(); 2];
            let mut qdd = [LegJoints::zeros(); 2];
            for (k, side) in Side::BOTH.into_iter().enumerate() {
                if planted[k] {
                    torso_acc -= acc[k][i] / count;
                }
                q[k] = s.legs[k].q;
                qd[k] = s.legs[k].qd.unwrap();
                qdd[k] = joint_accelerations(robot.leg(side), &q[k], &qd[k], &acc[k][i]).unwrap();
            }
            let m = RobotMotion { q, qd, qdd, torso_acc_in_world: torso_acc, ground_z_in_ukks: 0.0 };
            for (b, body) in body_motions(&robot, &m).iter().enumerate() {
                let fd = (pos[i + 1][b].coords - 2.0 * pos[i][b].coords + pos[i - 1][b].coords) / (h * h);
                let err = (fd - body.com_acc).norm();
                worst = worst.max(err / (1.0 + body.com_acc.norm()));
                assert!(err < 2e-3 * (1.0 + body.com_acc.norm()), "t = {t}, body {b}: {:?} vs fd {fd:?}", body.com_acc);
            }
            // Joint accelerations too: qdd against the difference of the plan's qd.
            for k in 0..2 {
                let (before, after) = (p.samples[i - 1].legs[k].qd.unwrap(), p.samples[i + 1].legs[k].qd.unwrap());
                let fd = (after - before) / (2.0 * h);
                assert!((fd - qdd[k]).norm() < 1e-3 * (1.0 + fd.norm()), "t = {t}, leg {k}: {:?} vs {fd:?}", qdd[k]);
            }
            checked += 1;
        }
        assert!(checked > 1500, "checked {checked} samples");
        assert!(worst < 2e-3, "worst relative error {worst}");
    }

    #[test]
    fn the_plans_own_zmp_equals_the_one_recomputed_from_re_sampled_accelerations() {
        // Two paths to the same numbers: `plan` (accelerations of its own
        // sampling) and `planned_zmp` on a plan stripped of them.
        let robot = Robot::thesis();
        for interp in [Interpolation::Cubic, Interpolation::CubicClamped, Interpolation::BSpline] {
            let p = thesis_plan(interp);
            let own = planned_zmp(&robot, &p).unwrap().unwrap();
            let mut stripped = p.clone();
            stripped.samples.iter_mut().for_each(|s| s.zmp = None);
            let again = planned_zmp(&robot, &stripped).unwrap().unwrap();
            assert_eq!(own, again, "{interp}");
        }
    }

    #[test]
    fn planned_zmp_of_the_thesis_walk_has_a_sample_per_plan_sample() {
        let robot = Robot::thesis();
        let p = thesis_plan(Interpolation::Cubic);
        let zmp = planned_zmp(&robot, &p).unwrap().unwrap();
        assert_eq!(zmp.len(), p.samples.len());
        assert!(zmp.iter().all(|z| z.zmp_in_ukks.x.is_finite() && z.margin_m.is_finite()));
        // No velocities, no dynamics.
        assert!(planned_zmp(&robot, &thesis_plan(Interpolation::None)).unwrap().is_none());
    }
}
