//! What a run reports: its samples at the plan's times and its verdicts
//! ([`SimReport`]), as the monitors ([`crate::monitors`]) judge them from a
//! stored run ([`crate::trace::Trace`]).

use biped_gait::{Stability, Support};
use nalgebra::{Isometry3, Point2, Point3, Vector3};

use crate::actuation::JointServoReport;
use crate::servo::ServoModel;
use crate::trajectory::Joints12;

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
    pub(crate) fn from_array(a: [T; 2]) -> Self {
        Self { left: a[0], right: a[1] }
    }
}

/// One foot at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct FootState {
    /// Its ground contacts carry more than [`crate::Criteria::contact_threshold_n`].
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
    /// The controller's last period before the sample: what the sensors read,
    /// its estimate, its correction ([`crate::control`]); `None` without sensors.
    pub control: Option<std::sync::Arc<crate::control::ControlSample>>,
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

/// The planned walk's time in one support phase, and how much of it the static
/// prediction held ([`SimReport::prediction_held_share`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PhaseHeld {
    /// The plan's time in the phase (s).
    pub planned_s: f64,
    /// Of it, the time the simulated support was the plan's (s).
    pub held_s: f64,
}

/// [`SimReport::prediction_held_share`]: the whole walk and each support phase.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct HeldShare {
    /// Held time over the plan's walk time (0..=1).
    pub fraction: f64,
    /// Double support.
    pub double_support: PhaseHeld,
    /// Single support on the left foot.
    pub left_support: PhaseHeld,
    /// Single support on the right foot.
    pub right_support: PhaseHeld,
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
    /// The robot fell: torso tilt beyond [`crate::Criteria::fall_tilt_rad`], or a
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
    /// The plan's forward travel, planted feet not slipping (mm): (steps - 1) l
    /// when the plan's sample grid hits every support point's time, else off by
    /// the plan's own foot-to-foot slide in double support (91.3 mm for the
    /// thesis set at 0.5 s per step on 20 ms; docs/plan.md).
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
    /// for longer than [`crate::Criteria::support_debounce_s`]), or a fall, whichever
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
    /// How much of the planned walk the static prediction held, by support
    /// phase: the time both feet's contact was the plan's (mismatches shorter
    /// than the debounce forgiven), before any fall or blow-up, of the plan's
    /// walk time. Where `prediction_held` is the strict verdict, this says for
    /// how much and where it held. `None` with a fixed torso (no ground).
    pub prediction_held_share: Option<HeldShare>,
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
    /// The controller: who commanded the servos, what it corrected, whether it failed ([`crate::control`]).
    pub control: crate::control::ControlReport,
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
