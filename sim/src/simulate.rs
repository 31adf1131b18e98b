//! [`simulate`]: a plan executed by the physics robot, measured every step and
//! compared with the plan's static prediction.

use std::time::Instant;

use biped_gait::{Plan, Stability, Support, static_stability, support_polygon};
use biped_model::{Robot, Side, rpy_from_rotation};
use nalgebra::{Isometry3, Point2, Point3, Translation3, Vector3};

use crate::actuation::{Actuators, JointServoReport};
use crate::config::SimConfig;
use crate::robot::{Base, BuildOptions, SimRobot, build_robot, lowest_sole_corner_in_ukks, side_index};
use crate::servo::ServoModel;
use crate::servo::stream::ServoStream;
use crate::trajectory::{JointTrajectory, Joints12};
use crate::{PhysicsWorld, SimError, center_of_pressure, total_force_in_world};

/// The part of the run a sample belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// Holding the plan's first configuration on the ground (t < 0).
    Settle,
    /// Executing the plan (0 <= t <= the plan's end).
    Walk,
    /// Holding the plan's last configuration after the walk.
    Hold,
}

impl Phase {
    /// `settle`, `walk` or `hold`.
    pub fn as_str(self) -> &'static str {
        match self {
            Phase::Settle => "settle",
            Phase::Walk => "walk",
            Phase::Hold => "hold",
        }
    }
}

/// A pair of values for the left and the right foot.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PerFoot<T> {
    /// Left foot.
    pub left: T,
    /// Right foot.
    pub right: T,
}

impl FootState {
    /// The centre of the sole's bottom face (world, m).
    pub fn sole_centre_in_world(&self) -> Point3<f64> {
        let sum: Vector3<f64> = self.sole_corners_in_world.iter().map(|c| c.coords).sum();
        Point3::from(sum / 4.0)
    }
}

impl<T: Copy> PerFoot<T> {
    fn from_array(a: [T; 2]) -> Self {
        Self { left: a[0], right: a[1] }
    }
}

/// One foot at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct FootState {
    /// Its ground contacts carry more than [`SimConfig::contact_threshold_n`].
    pub contact: bool,
    /// The contact points with the ground (world, m).
    pub contact_points_in_world: Vec<Point3<f64>>,
    /// Total normal force from the ground (N).
    pub normal_force_n: f64,
    /// Magnitude of the total friction force (N).
    pub tangential_force_n: f64,
    /// Centre of pressure of its contacts (world, m), if loaded.
    pub cop_in_world: Option<Point3<f64>>,
    /// Slip in the current contact episode (m): the length of the sum of the
    /// sole centre's horizontal displacements over the steps spent in contact
    /// (how far the sole slid, back-and-forth creep netted out). 0 out of contact.
    pub slip_m: f64,
    /// Sliding path in the current contact episode (m): the sum over steps of
    /// the horizontal displacement of the sole's material point at the centre
    /// of pressure (back-and-forth creep included). 0 out of contact.
    pub slip_path_m: f64,
    /// Peak sliding speed (of the material point at the centre of pressure) since the previous sample (m/s).
    pub slip_speed_peak_m_per_s: f64,
    /// Angle between the sole's normal and the ground's (rad): tipping onset.
    pub tilt_rad: f64,
    /// The sole's bottom corners (world, m).
    pub sole_corners_in_world: [Point3<f64>; 4],
    /// The foot frame (sole link: force-sensor point on the sole) in the world.
    pub world_from_foot: Isometry3<f64>,
}

/// The robot at one plan sample time (or at the settle/hold grid, or at a fall).
#[derive(Clone, Debug, PartialEq)]
pub struct SimSample {
    /// Walk time (s): 0 = the start of the plan; negative during the settle.
    pub t_s: f64,
    /// Settle, walk or hold.
    pub phase: Phase,
    /// Which feet the plan puts down now.
    pub support_planned: Support,
    /// Left and right foot.
    pub feet: [FootState; 2],
    /// Centre of pressure of all ground contacts of the feet (world, m).
    pub cop_in_world: Option<Point3<f64>>,
    /// Torso (UKKS) origin in the world (m).
    pub torso_in_world: Point3<f64>,
    /// Torso roll, pitch, yaw (rad), `R = RotZ(yaw) RotY(pitch) RotX(roll)`.
    pub torso_rpy_rad: [f64; 3],
    /// Angle of the torso's z axis from the vertical (rad).
    pub torso_tilt_rad: f64,
    /// Ground projection of the whole robot's centre of mass, from the bodies (world x, y, m).
    pub cog_in_world: Point2<f64>,
    /// Whole-robot COM, m (world; z above the flat ground).
    pub com_in_world: Point3<f64>,
    /// COM velocity, m/s: the COM's change over the last physics step.
    pub com_vel_in_world: Vector3<f64>,
    /// Support polygon of the feet actually in contact (their sole corners projected), CCW.
    pub polygon_in_world: Vec<Point2<f64>>,
    /// The static test of `cog_in_world` over `polygon_in_world`.
    pub stability: Stability,
    /// The plan's COG, carried into the world by the planted feet (world x, y, m).
    pub predicted_cog_in_world: Point2<f64>,
    /// The plan's static test at this time.
    pub predicted_stability: Stability,
    /// The plan's joint angles (rad), left leg then right, thesis order: the
    /// tracking error is taken against these.
    pub q_target_rad: Joints12,
    /// The goal each servo holds (rad as a joint angle): the DX-117's last
    /// command received (whole units), the ideal servo's target.
    pub q_goal_rad: Joints12,
    /// Each servo's internal set point (rad as a joint angle).
    pub q_set_point_rad: Joints12,
    /// Each servo's drive at its limit in the step before the sample (on the torque-speed line).
    pub servo_saturated: [bool; 12],
    /// Joint angles (rad).
    pub q_rad: Joints12,
    /// Servo torques on the joints (N m): the DX-117's motor torque, or the
    /// ideal servo's clamped PD law (estimates from the state after the step:
    /// rapier does not report motor impulses).
    pub torque_nm: Joints12,
}

/// The settle before the walk.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SettleReport {
    /// Duration (s).
    pub settle_s: f64,
    /// How far the torso sank from its start height (mm, positive = down):
    /// the start clearance, the contact's compliance and the servos' sag.
    pub sink_mm: f64,
    /// Torso tilt at the end (deg).
    pub tilt_deg: f64,
    /// Depth of the lowest sole corner below the ground at the end (mm,
    /// positive = below): rapier's soft contact.
    pub penetration_mm: f64,
    /// Both feet in contact at the end.
    pub both_feet_down: bool,
    /// Largest servo tracking error during the settle (deg).
    pub max_tracking_error_deg: f64,
    /// Torso slide during the settle (mm, horizontal).
    pub drift_mm: f64,
}

/// The outcome of a run. Every field but `wall_time_s`, `steps_per_wall_s` and
/// `realtime_factor` is deterministic.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SimReport {
    /// `walk` (free-floating torso) or `fixed_torso` (no ground: only the
    /// tracking and torque fields mean anything).
    pub mode: &'static str,
    /// Simulated robot mass (kg), torso mass scale included.
    pub mass_kg: f64,
    /// The nominal robot's mass (kg), which the plan assumes.
    pub plan_mass_kg: f64,
    /// The run reached the end of the hold without a fall or a blow-up.
    pub completed: bool,
    /// The robot fell: torso tilt beyond [`SimConfig::fall_tilt_rad`], or a
    /// non-sole collider on the ground.
    pub fell: bool,
    /// When (walk time, s).
    pub fall_time_s: Option<f64>,
    /// Why, in words.
    pub fall_cause: Option<String>,
    /// The physics blew up (non-finite or absurd state): the run says nothing
    /// about the robot. Never reported as a fall, never as success.
    pub numerical_failure: bool,
    /// The blow-up, in words (its step and time count from the start of the
    /// settle, the physics world's clock; `numerical_failure_time_s` is walk time).
    pub numerical_failure_message: Option<String>,
    /// When (walk time, s).
    pub numerical_failure_time_s: Option<f64>,
    /// Torso forward (world x) travel from t = 0 to the end of the walk, or to
    /// the fall (mm); 0 after a numerical failure (as the drifts).
    pub distance_mm: f64,
    /// The plan's forward travel, planted feet not slipping (mm).
    pub predicted_distance_mm: f64,
    /// Torso sideways (world y) travel over the same interval (mm).
    pub lateral_drift_mm: f64,
    /// Torso yaw change over the same interval (deg).
    pub yaw_drift_deg: f64,
    /// Largest torso tilt during walk and hold (deg).
    pub max_tilt_deg: f64,
    /// Largest slip in one contact episode (net horizontal displacement of the
    /// sole centre while in contact), per foot (mm), walk and hold.
    pub max_slip_mm: PerFoot<f64>,
    /// Largest sliding path in one contact episode, per foot (mm): includes
    /// back-and-forth creep that `max_slip_mm` nets out.
    pub max_slip_path_mm: PerFoot<f64>,
    /// Largest sliding speed while in contact, per foot (mm/s).
    pub max_slip_speed_mm_per_s: PerFoot<f64>,
    /// Largest sole tilt against the ground while the plan has the foot down (deg).
    pub max_stance_foot_tilt_deg: PerFoot<f64>,
    /// The plan is statically stable at every sample.
    pub predicted_statically_stable: bool,
    /// The plan's smallest static margin (mm).
    pub predicted_min_margin_mm: f64,
    /// Smallest static margin of the simulated COG over the feet actually in
    /// contact, during the walk (mm); `None` if no foot was ever in contact.
    pub simulated_min_margin_mm: Option<f64>,
    /// The static prediction held: the plan is statically stable, the run
    /// completed, and there was no disagreement (see `first_disagreement_s`).
    pub prediction_held: bool,
    /// When physics first disagreed with the plan (walk time, s): the start of
    /// the first support mismatch (a foot's contact differing from the plan's
    /// for longer than [`SimConfig::support_debounce_s`]), or a fall, whichever
    /// came first.
    pub first_disagreement_s: Option<f64>,
    /// What that disagreement was.
    pub first_disagreement: Option<String>,
    /// Start of the first tipping episode: a planned stance foot off the ground
    /// longer than the debounce (s).
    pub first_tip_s: Option<f64>,
    /// Start of the first scuffing episode: a planned swing foot on the ground
    /// longer than the debounce (s).
    pub first_scuff_s: Option<f64>,
    /// Total duration of tipping episodes longer than the debounce (s).
    pub tip_time_s: f64,
    /// Total duration of scuffing episodes longer than the debounce (s).
    pub scuff_time_s: f64,
    /// Largest distance between the simulated and the predicted COG during the walk (mm).
    pub max_cog_error_mm: f64,
    /// Largest distance between the whole-robot centre of pressure and the
    /// predicted COG during the walk (mm): what the static model neglects.
    pub max_cop_offset_mm: f64,
    /// Largest servo tracking error (target - actual) during walk and hold (deg).
    pub max_tracking_error_deg: f64,
    /// RMS of the tracking error over every joint and step of walk and hold (deg).
    pub rms_tracking_error_deg: f64,
    /// Largest servo torque (N m).
    pub max_torque_nm: f64,
    /// Fraction of joint-steps (walk and hold) at the torque limit.
    pub torque_saturation_ratio: f64,
    /// The actuator model and its configuration, as simulated.
    pub servo: ServoModel,
    /// Per joint: peak torque against the torque-speed envelope, the fraction
    /// of steps saturated or speed-limited (walk and hold).
    pub servo_joints: Vec<JointServoReport>,
    /// The settle.
    pub settle: SettleReport,
    /// Capture point, CoP against the planned ZMP, when balance was lost ([`crate::balance`]).
    pub balance: crate::balance::BalanceReport,
    /// Physics step (s).
    pub dt_s: f64,
    /// Solver iterations (substeps) per step.
    pub solver_iterations: usize,
    /// Physics steps taken.
    pub steps: u64,
    /// Simulated time (s), settle included.
    pub sim_time_s: f64,
    /// Wall-clock time of the stepping loop (s), measurements included.
    pub wall_time_s: f64,
    /// Physics steps per wall-clock second.
    pub steps_per_wall_s: f64,
    /// Simulated seconds per wall-clock second.
    pub realtime_factor: f64,
}

/// A run: its report and its time series.
#[derive(Clone, Debug)]
pub struct SimRun {
    /// The outcome.
    pub report: SimReport,
    /// The robot at every plan sample time (walk), on the same grid before
    /// (settle, negative t) and after (hold), and at a fall.
    pub samples: Vec<SimSample>,
    /// URDF joint names in the order of the samples' joint arrays.
    pub joint_names: Vec<String>,
}

/// The world pose of UKKS the plan implies, if planted feet never slip (moved
/// to the gait crate, where the planned ZMP needs it too).
pub use biped_gait::planned_ukks_origins;

/// Everything measured after one step.
struct Snapshot {
    feet: [FootState; 2],
    cop_in_world: Option<Point3<f64>>,
    torso: Isometry3<f64>,
    torso_tilt_rad: f64,
    com_in_world: Point3<f64>,
    com_vel_in_world: Vector3<f64>,
    q: Joints12,
    qd: Joints12,
    touching: Option<String>,
}

/// Takes a [`Snapshot`] of the robot in a world.
struct Meter<'a> {
    robot: &'a Robot,
    sim: &'a SimRobot,
    contact_threshold_n: f64,
}

impl Meter<'_> {
    fn measure(&self, world: &PhysicsWorld) -> Result<Snapshot, SimError> {
        let up = Vector3::z();
        let mut feet = Vec::with_capacity(2);
        let mut all_points = Vec::new();
        for side in Side::BOTH {
            let leg = self.robot.leg(side);
            let body = self.sim.foot(side);
            let world_from_foot = world.body_pose(body)? * leg.ankle_from_foot;
            let contacts = world.ground_contacts(body)?;
            let normal_force_n: f64 = contacts.iter().map(|c| c.normal_force_n).sum();
            let total = total_force_in_world(&contacts);
            let cop = center_of_pressure(&contacts);
            let sole_corners_in_world = leg.sole_corners.map(|c| world_from_foot * Point3::new(c.x, c.y, leg.sole_z));
            all_points.extend(contacts.iter().cloned());
            feet.push(FootState {
                contact: normal_force_n > self.contact_threshold_n,
                contact_points_in_world: contacts.iter().map(|c| c.point_in_world).collect(),
                normal_force_n,
                tangential_force_n: (total - up * total.dot(&up)).norm(),
                cop_in_world: cop,
                slip_m: 0.0,
                slip_path_m: 0.0,
                slip_speed_peak_m_per_s: 0.0,
                tilt_rad: (world_from_foot.rotation * up).angle(&up),
                sole_corners_in_world,
                world_from_foot,
            });
        }
        let torso = self.sim.world_from_ukks(world)?;
        let mut weighted = Vector3::zeros();
        for &(body, mass) in &self.sim.bodies {
            weighted += world.body_com_in_world(body)?.coords * mass;
        }
        let mut q = [0.0; 12];
        let mut qd = [0.0; 12];
        for s in 0..2 {
            for k in 0..6 {
                q[6 * s + k] = self.sim.joint_angle_rad(world, Side::BOTH[s], k)?;
                qd[6 * s + k] = self.sim.joint_velocity_rad_per_s(world, Side::BOTH[s], k)?;
            }
        }
        let touching = world.ground().and_then(|ground| {
            self.sim.fall_colliders.iter().find_map(|(name, c)| {
                ground
                    .colliders
                    .iter()
                    .any(|&g| world.contacts_between(*c, g).iter().any(|p| p.normal_force_n > 0.0))
                    .then(|| name.clone())
            })
        });
        Ok(Snapshot {
            feet: feet.try_into().expect("two feet were measured"),
            cop_in_world: center_of_pressure(&all_points),
            torso,
            torso_tilt_rad: (torso.rotation * up).angle(&up),
            com_in_world: Point3::from(weighted / self.sim.total_mass_kg),
            // Set by the step loop, which has the COM before the step.
            com_vel_in_world: Vector3::zeros(),
            q,
            qd,
            touching,
        })
    }
}

/// A support mismatch episode of one foot.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Mismatch {
    start_s: f64,
    /// Planned down, actually up (tipping) or the reverse (scuffing).
    tipping: bool,
}

/// One foot's support mismatch episodes: open while its contact differs from
/// the plan's, confirmed once longer than the debounce.
#[derive(Default)]
struct MismatchTracker {
    open: Option<Mismatch>,
    confirmed: bool,
}

impl MismatchTracker {
    /// Updates with the planned and the actual contact at `t_s`. Returns the
    /// episode that just got confirmed, and the one that just ended with its
    /// duration (if it was confirmed).
    fn update(
        &mut self,
        t_s: f64,
        planned_down: bool,
        in_contact: bool,
        debounce_s: f64,
    ) -> (Option<Mismatch>, Option<(Mismatch, f64)>) {
        let now = (planned_down != in_contact).then_some(planned_down);
        match (self.open, now) {
            (Some(m), Some(tipping)) if m.tipping == tipping => {
                if !self.confirmed && t_s - m.start_s > debounce_s {
                    self.confirmed = true;
                    return (Some(m), None);
                }
                (None, None)
            }
            (old, now) => {
                let ended = old.filter(|_| self.confirmed).map(|m| (m, t_s - m.start_s));
                self.open = now.map(|tipping| Mismatch { start_s: t_s, tipping });
                self.confirmed = false;
                (None, ended)
            }
        }
    }

    /// The open episode's duration at the end of the run, if confirmed.
    fn finish(&self, t_s: f64) -> Option<(Mismatch, f64)> {
        self.open.filter(|_| self.confirmed).map(|m| (m, t_s - m.start_s))
    }
}

/// One foot's slip in its contact episode (an episode survives gaps up to the
/// debounce).
struct SlipTracker {
    last_contact_s: f64,
    /// Sum of the sole centre's horizontal displacements in contact (m).
    net: Vector3<f64>,
    /// Sum of the horizontal displacements of the material point under the centre of pressure (m).
    path_m: f64,
    /// Peak sliding speed since the last recorded sample (m/s).
    peak_since_sample: f64,
}

impl Default for SlipTracker {
    fn default() -> Self {
        Self { last_contact_s: f64::NEG_INFINITY, net: Vector3::zeros(), path_m: 0.0, peak_since_sample: 0.0 }
    }
}

impl SlipTracker {
    /// Starts counting afresh (the walk's start).
    fn restart(&mut self) {
        self.net = Vector3::zeros();
        self.path_m = 0.0;
    }

    /// Updates with the foot after the step ending at `t_s` (`before`: after
    /// the previous step) and writes the episode's slip into `now`. Returns the
    /// step's sliding speed (m/s) when the step began and ended in contact:
    /// motion in the air is not slip.
    fn update(&mut self, t_s: f64, dt: f64, debounce_s: f64, before: &FootState, now: &mut FootState) -> Option<f64> {
        if !now.contact {
            return None;
        }
        if t_s - self.last_contact_s > debounce_s + 0.5 * dt {
            self.restart();
        }
        let was_in_contact = (t_s - self.last_contact_s - dt).abs() < 0.5 * dt;
        self.last_contact_s = t_s;
        if !was_in_contact {
            return None;
        }
        let d = now.sole_centre_in_world() - before.sole_centre_in_world();
        self.net += Vector3::new(d.x, d.y, 0.0);
        // The material point now under the centre of pressure, from the foot
        // poses (rapier's body velocities of multibody links are those of the
        // last substep's start).
        let step_m = now.cop_in_world.map_or(0.0, |cop| {
            let was = before.world_from_foot * (now.world_from_foot.inverse() * cop);
            (cop - was).xy().norm()
        });
        self.path_m += step_m;
        self.peak_since_sample = self.peak_since_sample.max(step_m / dt);
        now.slip_m = self.net.norm();
        now.slip_path_m = self.path_m;
        Some(step_m / dt)
    }
}

/// Running statistics over the walk and hold.
#[derive(Default)]
struct Stats {
    max_tilt_rad: f64,
    max_slip_m: [f64; 2],
    max_slip_path_m: [f64; 2],
    max_slip_speed: [f64; 2],
    max_stance_tilt_rad: [f64; 2],
    min_margin_m: Option<f64>,
    max_cog_error_m: f64,
    max_cop_offset_m: f64,
    max_err_rad: f64,
    sum_err2: f64,
    n_err: u64,
    max_torque: f64,
    saturated: u64,
    first_disagreement: Option<(f64, String)>,
    first_tip_s: Option<f64>,
    first_scuff_s: Option<f64>,
    tip_time_s: f64,
    scuff_time_s: f64,
}

impl Stats {
    fn disagree(&mut self, t_s: f64, what: String) {
        if self.first_disagreement.as_ref().is_none_or(|(t, _)| t_s < *t) {
            self.first_disagreement = Some((t_s, what));
        }
    }

    /// Counts a confirmed mismatch episode that lasted `duration_s`.
    fn count(&mut self, m: Mismatch, duration_s: f64) {
        if m.tipping {
            self.tip_time_s += duration_s;
        } else {
            self.scuff_time_s += duration_s;
        }
    }

    /// A mismatch episode just confirmed (longer than the debounce).
    fn confirm(&mut self, side: Side, m: Mismatch) {
        let (first, what) = if m.tipping {
            (&mut self.first_tip_s, format!("planned stance foot {side} off the ground (tipping)"))
        } else {
            (&mut self.first_scuff_s, format!("planned swing foot {side} on the ground (scuffing)"))
        };
        if first.is_none() {
            *first = Some(m.start_s);
        }
        self.disagree(m.start_s, what);
    }
}

fn to_deg(rad: f64) -> f64 {
    rad.to_degrees()
}

fn to_mm(m: f64) -> f64 {
    m * 1e3
}

/// Executes `plan` with the physics robot built from `robot` and compares it
/// with the plan's prediction.
///
/// `Err` only for invalid input (configuration, plan, robot); a fall or a
/// numerical blow-up is a result, in the report.
pub fn simulate(robot: &Robot, plan: &Plan, cfg: &SimConfig) -> Result<SimRun, SimError> {
    simulate_with_stream(robot, plan, cfg, None)
}

/// [`simulate`] with the DX-117 servos commanded by `stream` (a replayed
/// `--export-servo` file, hand-edited or logged from the robot) instead of the
/// plan's own stream ([`ServoStream::from_plan`]); the plan still gives the
/// start pose and the prediction. `stream` is ignored by the ideal servo.
pub fn simulate_with_stream(
    robot: &Robot,
    plan: &Plan,
    cfg: &SimConfig,
    stream: Option<&ServoStream>,
) -> Result<SimRun, SimError> {
    cfg.validate()?;
    let trajectory = JointTrajectory::from_plan(plan)?;
    let dt = cfg.dt_s;
    let t0 = trajectory.start_s();
    let t_end = trajectory.end_s();
    let fixed = matches!(cfg.base, Base::FixedInAir { .. });

    // Start: the first configuration, soles flat, lowest corner just above the ground.
    let (q0, _) = trajectory.at(t0);
    let e = &cfg.start_pose_error_rad;
    let q_start = [
        biped_model::LegJoints::from_fn(|k, _| q0[k] + e[k]),
        biped_model::LegJoints::from_fn(|k, _| q0[6 + k] + e[6 + k]),
    ];
    let height = -lowest_sole_corner_in_ukks(robot, &q_start)
        + match cfg.base {
            Base::Floating => cfg.start_clearance_m,
            Base::FixedInAir { lift_m } => lift_m,
        };
    let world_from_torso =
        Isometry3::from_parts(Translation3::new(0.0, 0.0, height), nalgebra::UnitQuaternion::identity());
    let mut world = PhysicsWorld::new(cfg.world_config())?;
    let motors = [Side::Left, Side::Right].map(|side| {
        let leg = robot.leg(side);
        std::array::from_fn(|k| cfg.motor(leg.joints[k].effort))
    });
    let sim = build_robot(
        &mut world,
        robot,
        &BuildOptions {
            base: cfg.base,
            world_from_torso,
            q: q_start,
            motors,
            torso_mass_scale: cfg.torso_mass_scale,
            sole_friction: cfg.sole_friction,
            joint_limits: cfg.joint_limits,
            dynamics: crate::actuation::joint_dynamics(&cfg.servo),
        },
    )?;
    let stream = match (&cfg.servo, stream) {
        (ServoModel::Ideal(_), _) => None,
        (ServoModel::Dx117 { .. }, Some(s)) => Some(s.clone()),
        (ServoModel::Dx117 { command_period_s, .. }, None) => Some(ServoStream::from_plan(plan, *command_period_s)?),
    };
    let mut actuators = Actuators::new(&cfg.servo, motors, trajectory.clone(), stream)?;
    let meter = Meter { robot, sim: &sim, contact_threshold_n: cfg.contact_threshold_n };
    let joint_names: Vec<String> =
        Side::BOTH.iter().flat_map(|&s| robot.leg(s).joints.iter().map(|j| j.name.clone())).collect();

    // The step grid: n = 0 is the start of the settle; walk time t(n) = t_begin + n dt.
    let settle_steps = (cfg.settle_s / dt).round() as u64;
    let walk_steps = ((t_end - t0) / dt).round() as u64;
    let hold_steps = (cfg.hold_s / dt).round() as u64;
    let total_steps = settle_steps + walk_steps + hold_steps;
    let t_begin = t0 - settle_steps as f64 * dt;
    let time_of = |n: u64| t_begin + n as f64 * dt;

    // Where samples are recorded: the plan's sample times during the walk, the
    // plan's spacing before and after.
    let spacing = plan.config.dt_s.max(dt);
    let mut record: Vec<(u64, f64, Phase, Option<usize>)> = Vec::new();
    let grid = |from_s: f64, until_s: f64| -> Vec<f64> {
        let count = ((until_s - from_s) / spacing + 1e-9).floor() as u64;
        (0..=count).map(|k| from_s + k as f64 * spacing).collect()
    };
    for t in grid(0.0, cfg.settle_s) {
        let t = t_begin + t;
        if t < t0 - 0.5 * dt {
            record.push((((t - t_begin) / dt).round() as u64, t, Phase::Settle, None));
        }
    }
    for (i, s) in plan.samples.iter().enumerate() {
        record.push((((s.t_s - t_begin) / dt).round() as u64, s.t_s, Phase::Walk, Some(i)));
    }
    for t in grid(spacing, cfg.hold_s) {
        record.push((((t_end + t - t_begin) / dt).round() as u64, t_end + t, Phase::Hold, None));
    }
    record.sort_by_key(|r| r.0);
    let mut next_record = 0;

    let mut planned_origins: Option<Vec<Point3<f64>>> = None;
    let predicted_distance_mm = {
        let o = planned_ukks_origins(robot, plan, Point3::origin());
        to_mm(o[o.len() - 1].x - o[0].x)
    };
    // The plan's COG in the world and its static test, at a plan sample or at
    // the sample at or before `t_s` (the last one after the end).
    let predicted = |origins: &Option<Vec<Point3<f64>>>, t_s: f64, index: Option<usize>| -> (Point2<f64>, Stability) {
        let i = index.unwrap_or_else(|| plan.samples.partition_point(|s| s.t_s <= t_s).max(1) - 1);
        let s = &plan.samples[i];
        let origin = origins.as_ref().map_or(Point3::origin(), |o| o[i]);
        (Point2::new(origin.x + s.com_in_ukks.x, origin.y + s.com_in_ukks.y), s.stability)
    };

    let mut samples = Vec::with_capacity(record.len() + 1);
    let mut stats = Stats::default();
    let mut slips = [SlipTracker::default(), SlipTracker::default()];
    let mut mismatches = [MismatchTracker::default(), MismatchTracker::default()];
    let mut settle = SettleReport {
        settle_s: settle_steps as f64 * dt,
        sink_mm: 0.0,
        tilt_deg: 0.0,
        penetration_mm: 0.0,
        both_feet_down: false,
        max_tracking_error_deg: 0.0,
        drift_mm: 0.0,
    };
    let start_pose = sim.world_from_ukks(&world)?;
    let mut walk_start: Option<Isometry3<f64>> = None;
    let mut walk_end: Option<Isometry3<f64>> = None;
    let mut fall: Option<(f64, String)> = None;
    let mut failure: Option<(f64, String)> = None;
    let mut last_snapshot = meter.measure(&world)?;

    let clock = Instant::now();
    let mut n = 0u64;
    loop {
        let t = time_of(n);
        if n == settle_steps {
            // The settle is over (or there was none): its report, and the plan anchored here.
            let snap = &last_snapshot;
            let p = snap.torso.translation.vector;
            settle.sink_mm = to_mm(start_pose.translation.vector.z - p.z);
            settle.tilt_deg = to_deg(snap.torso_tilt_rad);
            let lowest = snap
                .feet
                .iter()
                .flat_map(|f| f.sole_corners_in_world.iter())
                .map(|c| c.z)
                .fold(f64::INFINITY, f64::min);
            settle.penetration_mm = to_mm(-lowest);
            settle.both_feet_down = snap.feet.iter().all(|f| f.contact);
            settle.drift_mm = to_mm((p - start_pose.translation.vector).xy().norm());
            walk_start = Some(snap.torso);
            planned_origins = Some(planned_ukks_origins(robot, plan, Point3::from(p)));
            // Slip is counted from the start of the walk.
            slips.iter_mut().for_each(SlipTracker::restart);
        }
        if n == settle_steps + walk_steps {
            walk_end.get_or_insert(last_snapshot.torso);
        }
        // Samples due now: the state after n steps.
        while next_record < record.len() && record[next_record].0 == n {
            let (_, t_s, phase, plan_index) = record[next_record];
            next_record += 1;
            let (cog_pred, stab_pred) = predicted(&planned_origins, t_s, plan_index);
            samples.push(make_sample(&last_snapshot, plan, t_s, phase, (cog_pred, stab_pred), &actuators, &mut slips));
        }
        if n == total_steps {
            break;
        }

        // Servo targets for the end of this step, disturbances during it.
        let t_next = time_of(n + 1);
        actuators.before_step(&mut world, &sim, t, dt)?;
        if !fixed {
            let force: Vector3<f64> = cfg.disturbances.iter().map(|d| d.force_during(t, dt)).sum();
            world.set_body_force(sim.torso, &force)?;
        }
        let stepped = world.step();
        n += 1;
        if let Err(err) = stepped {
            failure = Some((t_next, err.to_string()));
            break;
        }
        let mut snap = meter.measure(&world)?;
        snap.com_vel_in_world = (snap.com_in_world - last_snapshot.com_in_world) / dt;
        let in_walk = t_next > t0 + 0.5 * dt;

        // Servo tracking (against the plan) and torque.
        actuators.after_step(&world, &sim, &snap.q, &snap.qd, in_walk)?;
        let targets = actuators.targets();
        let readout = actuators.readout();
        let mut max_err: f64 = 0.0;
        for i in 0..12 {
            let err = targets.0[i] - snap.q[i];
            max_err = max_err.max(err.abs());
            if in_walk {
                stats.max_torque = stats.max_torque.max(readout.torque_nm[i].abs());
                stats.saturated += u64::from(readout.saturated[i]);
                stats.sum_err2 += err * err;
                stats.n_err += 1;
            }
        }
        if in_walk {
            stats.max_err_rad = stats.max_err_rad.max(max_err);
        } else {
            settle.max_tracking_error_deg = settle.max_tracking_error_deg.max(to_deg(max_err));
        }

        for (s, slip) in slips.iter_mut().enumerate() {
            let speed = slip.update(t_next, dt, cfg.support_debounce_s, &last_snapshot.feet[s], &mut snap.feet[s]);
            if let (true, Some(speed)) = (in_walk, speed) {
                stats.max_slip_speed[s] = stats.max_slip_speed[s].max(speed);
                stats.max_slip_m[s] = stats.max_slip_m[s].max(slip.net.norm());
                stats.max_slip_path_m[s] = stats.max_slip_path_m[s].max(slip.path_m);
            }
        }

        if in_walk && !fixed {
            let support = plan.support_points.support_at(t_next);
            let planned = [support.left_down(), support.right_down()];
            stats.max_tilt_rad = stats.max_tilt_rad.max(snap.torso_tilt_rad);
            for side in Side::BOTH {
                let s = side_index(side);
                if planned[s] {
                    stats.max_stance_tilt_rad[s] = stats.max_stance_tilt_rad[s].max(snap.feet[s].tilt_rad);
                }
                let (confirmed, ended) =
                    mismatches[s].update(t_next, planned[s], snap.feet[s].contact, cfg.support_debounce_s);
                if let Some(m) = confirmed {
                    stats.confirm(side, m);
                }
                if let Some((m, duration_s)) = ended {
                    stats.count(m, duration_s);
                }
            }
            if t_next <= t_end + 0.5 * dt {
                // The static test of the simulated COG over the feet in contact (world ground plane).
                let polygon = polygon_of(&snap.feet);
                if !polygon.is_empty() {
                    let m = static_stability(&polygon, snap.com_in_world.xy()).margin_m;
                    stats.min_margin_m = Some(stats.min_margin_m.map_or(m, |old: f64| old.min(m)));
                }
                let (cog_pred, _) = predicted(&planned_origins, t_next, None);
                stats.max_cog_error_m = stats.max_cog_error_m.max((snap.com_in_world.xy() - cog_pred).norm());
                if let Some(cop) = snap.cop_in_world {
                    stats.max_cop_offset_m = stats.max_cop_offset_m.max((cop.xy() - cog_pred).norm());
                }
            }
        }
        if !fixed {
            // Falls, in the settle too.
            let cause = if snap.torso_tilt_rad > cfg.fall_tilt_rad {
                Some(format!(
                    "torso tilt {:.1} deg beyond {:.1} deg",
                    to_deg(snap.torso_tilt_rad),
                    to_deg(cfg.fall_tilt_rad)
                ))
            } else {
                snap.touching.as_ref().map(|name| format!("{name} touched the ground"))
            };
            if let Some(cause) = cause {
                stats.disagree(t_next, format!("fall: {cause}"));
                fall = Some((t_next, cause));
            }
        }
        last_snapshot = snap;
        if fall.is_some() {
            // The fall's own sample, then stop.
            walk_end.get_or_insert(last_snapshot.torso);
            let phase = if !in_walk {
                Phase::Settle
            } else if t_next <= t_end + 0.5 * dt {
                Phase::Walk
            } else {
                Phase::Hold
            };
            let pred = predicted(&planned_origins, t_next, None);
            samples.push(make_sample(&last_snapshot, plan, t_next, phase, pred, &actuators, &mut slips));
            break;
        }
    }
    let steps_taken = n;
    let wall_time_s = clock.elapsed().as_secs_f64();
    let t_stop = time_of(steps_taken);
    for m in &mismatches {
        if let Some((m, duration_s)) = m.finish(t_stop) {
            stats.count(m, duration_s);
        }
    }

    let (distance_mm, lateral_drift_mm, yaw_drift_deg) = match (walk_start, walk_end, &failure) {
        (Some(a), Some(b), None) => {
            let d = b.translation.vector - a.translation.vector;
            let yaw = |iso: &Isometry3<f64>| rpy_from_rotation(&iso.rotation.to_rotation_matrix()).2;
            let mut dyaw = yaw(&b) - yaw(&a);
            dyaw = (dyaw + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
            (to_mm(d.x), to_mm(d.y), to_deg(dyaw))
        }
        _ => (0.0, 0.0, 0.0),
    };
    let numerical_failure = failure.is_some();
    let fell = fall.is_some() && !numerical_failure;
    let completed = !fell && !numerical_failure;
    let predicted_statically_stable = plan.statically_stable();
    let first_disagreement = if fixed || numerical_failure { None } else { stats.first_disagreement.clone() };
    let prediction_held = !fixed && predicted_statically_stable && completed && first_disagreement.is_none();
    let sim_time_s = steps_taken as f64 * dt;
    let report = SimReport {
        mode: if fixed { "fixed_torso" } else { "walk" },
        mass_kg: sim.total_mass_kg,
        plan_mass_kg: robot.total_mass(),
        completed,
        fell,
        fall_time_s: fall.as_ref().filter(|_| fell).map(|f| f.0),
        fall_cause: fall.as_ref().filter(|_| fell).map(|f| f.1.clone()),
        numerical_failure,
        numerical_failure_message: failure.as_ref().map(|f| f.1.clone()),
        numerical_failure_time_s: failure.as_ref().map(|f| f.0),
        distance_mm,
        predicted_distance_mm,
        lateral_drift_mm,
        yaw_drift_deg,
        max_tilt_deg: to_deg(stats.max_tilt_rad),
        max_slip_mm: PerFoot::from_array(stats.max_slip_m.map(to_mm)),
        max_slip_path_mm: PerFoot::from_array(stats.max_slip_path_m.map(to_mm)),
        max_slip_speed_mm_per_s: PerFoot::from_array(stats.max_slip_speed.map(to_mm)),
        max_stance_foot_tilt_deg: PerFoot::from_array(stats.max_stance_tilt_rad.map(to_deg)),
        predicted_statically_stable,
        predicted_min_margin_mm: to_mm(plan.min_margin_m()),
        simulated_min_margin_mm: stats.min_margin_m.map(to_mm),
        prediction_held,
        first_disagreement_s: first_disagreement.as_ref().map(|d| d.0),
        first_disagreement: first_disagreement.map(|d| d.1),
        first_tip_s: stats.first_tip_s,
        first_scuff_s: stats.first_scuff_s,
        tip_time_s: stats.tip_time_s,
        scuff_time_s: stats.scuff_time_s,
        max_cog_error_mm: to_mm(stats.max_cog_error_m),
        max_cop_offset_mm: to_mm(stats.max_cop_offset_m),
        max_tracking_error_deg: to_deg(stats.max_err_rad),
        rms_tracking_error_deg: if stats.n_err > 0 {
            to_deg((stats.sum_err2 / stats.n_err as f64).sqrt())
        } else {
            0.0
        },
        max_torque_nm: stats.max_torque,
        torque_saturation_ratio: if stats.n_err > 0 { stats.saturated as f64 / stats.n_err as f64 } else { 0.0 },
        servo: cfg.servo.clone(),
        servo_joints: actuators.report(&joint_names),
        settle,
        balance: crate::balance::analyse_run(
            robot,
            plan,
            &samples,
            fall.as_ref().filter(|_| fell).map(|f| f.0),
            &crate::balance::BalanceConfig::default(),
        )
        .0,
        dt_s: dt,
        solver_iterations: cfg.solver_iterations,
        steps: steps_taken,
        sim_time_s,
        wall_time_s,
        steps_per_wall_s: steps_taken as f64 / wall_time_s.max(1e-12),
        realtime_factor: sim_time_s / wall_time_s.max(1e-12),
    };
    Ok(SimRun { report, samples, joint_names })
}

/// The support polygon of the feet in contact: their sole corners projected on the ground.
fn polygon_of(feet: &[FootState; 2]) -> Vec<Point2<f64>> {
    let corners = |f: &FootState| f.sole_corners_in_world.map(|c| Point2::new(c.x, c.y));
    let left = feet[0].contact.then(|| corners(&feet[0]));
    let right = feet[1].contact.then(|| corners(&feet[1]));
    support_polygon(left.as_ref(), right.as_ref())
}

#[allow(clippy::too_many_arguments)] // reason: the loop's state, passed once per recording
fn make_sample(
    snap: &Snapshot,
    plan: &Plan,
    t_s: f64,
    phase: Phase,
    (predicted_cog_in_world, predicted_stability): (Point2<f64>, Stability),
    actuators: &Actuators,
    slips: &mut [SlipTracker; 2],
) -> SimSample {
    let mut feet = snap.feet.clone();
    for (foot, slip) in feet.iter_mut().zip(slips.iter_mut()) {
        foot.slip_speed_peak_m_per_s = slip.peak_since_sample;
        slip.peak_since_sample = 0.0;
    }
    let polygon_in_world = polygon_of(&feet);
    let cog_in_world = snap.com_in_world.xy();
    let (roll, pitch, yaw) = rpy_from_rotation(&snap.torso.rotation.to_rotation_matrix());
    let (q_target, _) = actuators.targets();
    let readout = actuators.readout();
    let support_planned = if phase == Phase::Walk { plan.support_points.support_at(t_s) } else { Support::Both };
    SimSample {
        t_s,
        phase,
        support_planned,
        stability: static_stability(&polygon_in_world, cog_in_world),
        feet,
        cop_in_world: snap.cop_in_world,
        torso_in_world: Point3::from(snap.torso.translation.vector),
        torso_rpy_rad: [roll, pitch, yaw],
        torso_tilt_rad: snap.torso_tilt_rad,
        cog_in_world,
        com_in_world: snap.com_in_world,
        com_vel_in_world: snap.com_vel_in_world,
        polygon_in_world,
        predicted_cog_in_world,
        predicted_stability,
        q_target_rad: *q_target,
        q_goal_rad: readout.goal_rad,
        q_set_point_rad: readout.set_point_rad,
        servo_saturated: readout.saturated,
        q_rad: snap.q,
        torque_nm: readout.torque_nm,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use biped_gait::PlanConfig;

    #[test]
    fn planted_feet_carry_the_thesis_plan_90_mm_forward() {
        let robot = Robot::thesis();
        let p = biped_gait::plan(&robot, &PlanConfig::thesis()).unwrap();
        let origins = planned_ukks_origins(&robot, &p, Point3::new(0.0, 0.0, 0.2));
        let last = origins[origins.len() - 1];
        // (steps - 1) l = 3 x 30 mm forward, back to the middle sideways.
        assert_relative_eq!(last.x, 0.090, epsilon = 1e-9);
        assert_relative_eq!(last.y, 0.0, epsilon = 1e-9);
        // Never backwards; sideways by the weight shift s = 50 mm, which the
        // natural cubic spline overshoots by 3.2 mm.
        assert!(origins.windows(2).all(|w| w[1].x >= w[0].x - 1e-9));
        let max_y = origins.iter().map(|o| o.y.abs()).fold(0.0, f64::max);
        assert!((0.050..0.054).contains(&max_y), "max sideways {max_y}");
    }

    #[test]
    fn mismatches_count_only_beyond_the_debounce() {
        let debounce = 0.05;
        let mut m = MismatchTracker::default();
        // Planned down, lifted for 30 ms: not confirmed, not counted.
        assert_eq!(m.update(0.00, true, false, debounce), (None, None));
        assert_eq!(m.update(0.03, true, false, debounce), (None, None));
        assert_eq!(m.update(0.031, true, true, debounce), (None, None));
        // Lifted for 80 ms: confirmed after 50 ms, counted when it ends.
        m.update(0.10, true, false, debounce);
        let (confirmed, _) = m.update(0.16, true, false, debounce);
        assert_eq!(confirmed, Some(Mismatch { start_s: 0.10, tipping: true }));
        let (_, ended) = m.update(0.18, true, true, debounce);
        let (episode, duration) = ended.unwrap();
        assert!(episode.tipping);
        assert_relative_eq!(duration, 0.08, epsilon = 1e-12);
        // A planned swing foot on the ground is scuffing, still open at the end.
        m.update(0.20, false, true, debounce);
        m.update(0.30, false, true, debounce);
        let (episode, duration) = m.finish(0.40).unwrap();
        assert!(!episode.tipping);
        assert_relative_eq!(duration, 0.20, epsilon = 1e-12);
    }
}
