//! What a simulated walk is run with: [`SimConfig`], its servo gains and its
//! disturbances. SI units; [`SimConfig::default`] is the documented baseline.

use nalgebra::Vector3;

use crate::robot::Base;
use crate::{BlowUpLimits, DX117_STALL_TORQUE_NM, GroundRegion, SimError};

/// Default servo stiffness (N m/rad): a Dynamixel DX-117 at its stiffest
/// compliance slope (2) drives full PWM, i.e. its stall torque 3.6 N m, from 2
/// position units of error (2 x 0.293 deg = 0.586 deg = 0.0102 rad) on:
/// 3.6 N m / 0.0102 rad = 352 N m/rad. See the crate docs.
pub const DEFAULT_KP_NM_PER_RAD: f64 = 352.0;

/// Default damping of the idealised PD servo (N m s/rad): an early estimate of
/// the DX-117's back-EMF damping, 3.6 N m over "60 deg per 0.1 s" (10.5 rad/s) =
/// 0.34, kept so the ideal servo behaves as before. The DX-117 model uses the
/// datasheet's 3.7 N m and 85 rpm (8.90 rad/s) at 18.5 V: 0.416 N m s/rad
/// ([`crate::servo::Dx117::back_emf_nm_s_per_rad`]).
pub const DEFAULT_KD_NM_S_PER_RAD: f64 = 0.34;

/// Gains of the joint servos (the same for all twelve).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MotorGains {
    /// Stiffness (N m/rad).
    pub kp_nm_per_rad: f64,
    /// Damping (N m s/rad).
    pub kd_nm_s_per_rad: f64,
    /// Torque limit (N m); `None` = each joint's URDF effort limit (3.6 N m, the
    /// DX-117's stall torque, for the thesis robot).
    pub max_torque_nm: Option<f64>,
}

impl Default for MotorGains {
    /// [`DEFAULT_KP_NM_PER_RAD`], [`DEFAULT_KD_NM_S_PER_RAD`], the URDF effort.
    fn default() -> Self {
        Self { kp_nm_per_rad: DEFAULT_KP_NM_PER_RAD, kd_nm_s_per_rad: DEFAULT_KD_NM_S_PER_RAD, max_torque_nm: None }
    }
}

/// A push on the torso, in the world frame, at the torso's centre of mass.
/// Times are walk time: 0 = the start of the walk (negative = during the settle).
#[derive(Clone, Debug, PartialEq)]
pub enum Disturbance {
    /// An impulse (N s), delivered as the constant force `impulse / dt` during
    /// the one physics step whose interval `[t, t + dt)` contains `t_s`.
    Impulse {
        /// When (s).
        t_s: f64,
        /// The impulse (N s), world frame.
        impulse_n_s: Vector3<f64>,
    },
    /// A constant force (N) from `t_s` for `duration_s`; a step that covers part
    /// of the interval gets the matching fraction, so the impulse is exact.
    Force {
        /// Start (s).
        t_s: f64,
        /// Duration (s), > 0.
        duration_s: f64,
        /// The force (N), world frame.
        force_n: Vector3<f64>,
    },
}

impl Disturbance {
    /// The mean force (N) this disturbance applies during the step `[t0, t0 + dt)`.
    pub fn force_during(&self, t0_s: f64, dt_s: f64) -> Vector3<f64> {
        match *self {
            Disturbance::Impulse { t_s, impulse_n_s } => {
                if (t0_s..t0_s + dt_s).contains(&t_s) {
                    impulse_n_s / dt_s
                } else {
                    Vector3::zeros()
                }
            }
            Disturbance::Force { t_s, duration_s, force_n } => {
                let overlap = (t0_s + dt_s).min(t_s + duration_s) - t0_s.max(t_s);
                if overlap > 0.0 { force_n * (overlap / dt_s) } else { Vector3::zeros() }
            }
        }
    }
}

/// How the physics is integrated (rapier's settings, as MuJoCo's `mjOption`):
/// the one set of solver settings, for a whole walk ([`SimConfig::solver`]) and
/// for a bare [`crate::PhysicsWorld`] ([`crate::WorldConfig::solver`]), with one
/// default (the stated contact law's, [`SimConfig`]'s table says why).
#[derive(Clone, Debug, PartialEq)]
pub struct SolverOptions {
    /// Physics time step (s). Default 0.5 ms.
    pub dt_s: f64,
    /// Solver iterations per step (rapier's `num_solver_iterations`; in 0.36
    /// each one is a substep of `dt_s / solver_iterations`). Default 1.
    pub solver_iterations: usize,
    /// PGS iterations inside each solver iteration (rapier's
    /// `num_internal_pgs_iterations`): more constraint convergence without
    /// more substeps (the multibody's mass matrix is rebuilt per substep, not
    /// per PGS iteration). Default 4.
    pub pgs_iterations: usize,
    /// Whether friction also acts in the solver's biased (penetration-recovery)
    /// pass (rapier's `friction_in_bias_pass`). Default off.
    pub friction_in_bias_pass: bool,
    /// Unbiased "relax" passes per substep (rapier's
    /// `num_internal_stabilization_iterations`; 0 = none). Default 1.
    pub stabilization_iterations: usize,
    /// Continuous collision detection (rapier's `max_ccd_substeps` 1, or 0 =
    /// off for the whole world). Default off: nothing here moves fast enough
    /// to need it.
    pub ccd: bool,
    /// rapier's `length_unit` (m): the size of a typical object. It scales the
    /// contact prediction distance, the largest penetration-recovery speed and
    /// other tolerances. Default 0.1 m, the size of a foot (rapier's default,
    /// 1 m, is made for human-sized objects).
    pub length_unit_m: f64,
    /// What [`crate::PhysicsWorld::step`] reports as a blow-up.
    pub limits: BlowUpLimits,
}

impl SolverOptions {
    /// Checks every value's range; the error names the field.
    pub fn validate(&self) -> Result<(), SimError> {
        check(self.dt_s.is_finite() && self.dt_s > 0.0 && self.dt_s <= 0.01, "dt_s", self.dt_s, "0 < dt_s <= 10 ms")?;
        check(
            (1..=100).contains(&self.solver_iterations),
            "solver_iterations",
            self.solver_iterations as f64,
            "1..=100",
        )?;
        check((1..=100).contains(&self.pgs_iterations), "pgs_iterations", self.pgs_iterations as f64, "1..=100")?;
        check(
            self.length_unit_m.is_finite() && self.length_unit_m > 0.0,
            "length_unit_m",
            self.length_unit_m,
            "a positive length in metres",
        )?;
        let limits = &self.limits;
        for (field, value) in [
            ("limits.max_speed_m_per_s", limits.max_speed_m_per_s),
            ("limits.max_angular_speed_rad_per_s", limits.max_angular_speed_rad_per_s),
            ("limits.max_distance_m", limits.max_distance_m),
        ] {
            check(value > 0.0, field, value, "a positive limit")?;
        }
        Ok(())
    }
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            dt_s: 5e-4,
            solver_iterations: 1,
            pgs_iterations: 4,
            friction_in_bias_pass: false,
            stabilization_iterations: 1,
            ccd: false,
            length_unit_m: 0.1,
            limits: BlowUpLimits::default(),
        }
    }
}

/// The experiment done with the robot: how long it stands before and after the
/// walk, where it starts, and the pushes (as MuJoCo keeps the task apart from
/// the model). Walk-time seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct Protocol {
    /// How long the first configuration is held on the ground before the walk (s).
    pub settle_s: f64,
    /// How long the last configuration is held after the walk (s).
    pub hold_s: f64,
    /// Height of the lowest sole corner above the ground at the start (m).
    pub start_clearance_m: f64,
    /// Pushes on the torso.
    pub disturbances: Vec<Disturbance>,
    /// The stepping stops when the torso tilts beyond this (rad): the stop
    /// of the experiment, not a verdict; the monitors judge a run by any
    /// [`crate::Criteria::fall_tilt_rad`] up to it.
    pub stop_tilt_rad: f64,
    /// The stepping stops when a non-sole link's ground contacts carry more
    /// than this (N); the monitors judge by any
    /// [`crate::Criteria::link_touch_n`] up to it.
    pub stop_link_touch_n: f64,
}

impl Default for Protocol {
    fn default() -> Self {
        Self {
            settle_s: 1.0,
            hold_s: 0.5,
            start_clearance_m: 1e-4,
            disturbances: Vec::new(),
            stop_tilt_rad: 45f64.to_radians(),
            stop_link_touch_n: 0.0,
        }
    }
}

/// Everything a simulated walk is run with, in five parts: the solver
/// options ([`SolverOptions`]), the physical setup ([`PhysicalSetup`]: ground,
/// friction, sole contact, servos, sensors, joint limits, base, the physical
/// robot's deviations: torso mass, floor tilt, start-pose error), the
/// experiment ([`Protocol`]), the verdicts' thresholds ([`crate::Criteria`]:
/// they change on a re-judge without stepping again) and who commands the
/// servos ([`crate::control::ControllerSpec`]).
///
/// Defaults ([`SimConfig::default`]) and why:
///
/// | field | default | why |
/// |---|---|---|
/// | `solver.dt_s` | 0.5 ms | the stated sole contact law is explicit and stable to 0.64 ms on the thesis robot's 20 g corner ([`crate::sole_contact`]); 40 physics steps per 20 ms plan sample; converged on 8 of the 10 shipped scenarios (`biped crosscheck --convergence`) |
/// | `physical.contact` | the stated law ([`crate::SoleContactLaw::default`]) | Hunt-Crossley + stick spring at the sole corners, the same in every engine |
/// | `solver.solver_iterations` | 1 | each is a substep of `dt_s`; see the crate docs' speed notes |
/// | `solver.pgs_iterations` | 4 | converged: 20 change the walk by < 0.5 mm |
/// | `solver.length_unit_m` | 0.1 m | the size of a foot: 0.5 mm allowed error, 2 mm contact prediction |
/// | `physical.friction` | 0.8 | rubber-like sole on a hard floor |
/// | `physical.servo` | twelve DX-117s at their defaults ([`crate::servo`]) | the robot's actual actuator, commanded as the robot is |
/// | `protocol.settle_s` | 1 s | the contact springs and the servos come to rest in ~0.3 s |
/// | `protocol.hold_s` | 0.5 s | after the last sample, holding the last pose: does it stay up? |
/// | `protocol.start_clearance_m` | 0.1 mm | soles just above the ground at the start |
/// | `protocol.stop_tilt_rad`, `criteria.fall_tilt_rad` | 45 deg | far beyond any recoverable lean of this robot |
/// | `protocol.stop_link_touch_n`, `criteria.link_touch_n` | 0 N | any touch of a leg link or the torso with the ground is a fall: a standing robot of this build has none |
/// | `criteria.contact_threshold_n` | 0.3 N | 1 % of the robot's weight (29.6 N) |
/// | `criteria.support_debounce_s` | 50 ms | 2.5 plan samples: shorter mismatches are touch-down/lift-off timing |
#[derive(Clone, Debug, PartialEq)]
pub struct SimConfig {
    /// How the physics is integrated: step, solver iterations, tolerances, blow-up limits.
    pub solver: SolverOptions,
    /// The physical setup: the ground, the sole contact, the servos and
    /// sensors, the base, and the physical robot's deviations from the planned one.
    pub physical: PhysicalSetup,
    /// The experiment: settle, hold, start clearance, pushes, the fall stop.
    pub protocol: Protocol,
    /// What the monitors judge the run by.
    pub criteria: crate::monitors::Criteria,
    /// Who sends the servos their goals every command period ([`crate::control`]):
    /// the plan's stream unchanged (default), the built-in stabiliser, or an external program.
    pub controller: crate::control::ControllerSpec,
}

/// The physical setup of a run: what a real robot on a real floor would
/// differ in — the ground and its friction, the sole contact, the servos, the
/// sensors, the joint stops, the base, and the physical robot's deviations
/// from the planned one (torso mass, floor tilt, start-pose error). SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct PhysicalSetup {
    /// Ground friction coefficient (Coulomb, static = kinetic).
    pub friction: f64,
    /// Strips of the ground along world x with their own friction.
    pub ground_regions: Vec<GroundRegion>,
    /// How the soles touch the ground: the stated law (default, the same in
    /// every engine; [`crate::sole_contact`]) or each engine's native contact.
    pub contact: crate::SoleContact,
    /// Friction coefficient of the left and right sole, `None` = the ground's.
    /// A contact gets the lower of the sole's and the ground's coefficient.
    pub sole_friction: [Option<f64>; 2],
    /// The joint actuators: the DX-117 model (default) or the idealised PD servo.
    pub servo: crate::servo::ServoModel,
    /// Whether the URDF joint limits act as mechanical stops.
    pub joint_limits: bool,
    /// Free-floating torso (a walk) or fixed in the air (servo tracking only; no ground).
    pub base: Base,
    /// Scale of the simulated torso's mass and inertia: a mass error of the
    /// physical robot against the planned one (the plan keeps the nominal robot).
    pub torso_mass_scale: f64,
    /// Floor tilt (rad): the floor's angle from the horizontal, modelled as
    /// gravity tilted against the flat ground ([`crate::world::gravity_for_floor_tilt`]).
    pub floor_tilt_rad: f64,
    /// Direction the tilted floor falls towards (rad, yaw from world +x).
    pub floor_tilt_direction_rad: f64,
    /// Error of the start pose (rad per joint, left leg then right, thesis
    /// order): added to the plan's first configuration where the robot is
    /// built; the servos then pull the joints to the plan.
    pub start_pose_error_rad: [f64; 12],
    /// The robot's sensors ([`crate::sensors`]): read every command period by
    /// the controller (DX-117 only; the ideal servo has no command period).
    pub sensors: crate::sensors::SensorSpec,
}

impl Default for PhysicalSetup {
    fn default() -> Self {
        Self {
            friction: 0.8,
            ground_regions: Vec::new(),
            contact: crate::SoleContact::default(),
            sole_friction: [None, None],
            servo: crate::servo::ServoModel::default(),
            joint_limits: true,
            base: Base::Floating,
            torso_mass_scale: 1.0,
            floor_tilt_rad: 0.0,
            floor_tilt_direction_rad: 0.0,
            start_pose_error_rad: [0.0; 12],
            sensors: crate::sensors::SensorSpec::default(),
        }
    }
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            solver: SolverOptions::default(),
            physical: PhysicalSetup::default(),
            protocol: Protocol::default(),
            criteria: crate::monitors::Criteria {
                fall_tilt_rad: 45f64.to_radians(),
                link_touch_n: 0.0,
                contact_threshold_n: 0.3,
                support_debounce_s: 0.05,
                balance: crate::balance::BalanceConfig::default(),
            },
            controller: crate::control::ControllerSpec::default(),
        }
    }
}

/// `Ok` when `ok`, else the invalid-configuration error naming `field`, its
/// `value` and what was `expected` (the one helper of every range check in
/// this crate).
pub(crate) fn check(ok: bool, field: &'static str, value: f64, expected: &'static str) -> Result<(), SimError> {
    if ok { Ok(()) } else { Err(SimError::InvalidConfig { field, value, expected }) }
}

pub(crate) fn finite_non_negative(field: &'static str, value: f64) -> Result<(), SimError> {
    check(value.is_finite() && value >= 0.0, field, value, "a finite value >= 0")
}

impl SimConfig {
    /// The defaults with the idealised PD servo ([`crate::servo::ServoModel::Ideal`])
    /// instead of the DX-117 model: the actuator of every run before the servo
    /// model existed, kept for comparison and for the tests that characterise it.
    pub fn ideal() -> Self {
        let mut c = Self::default();
        c.physical.servo = crate::servo::ServoModel::ideal();
        c
    }

    /// The default configuration with the torso fixed in the air (servo tracking only).
    pub fn fixed_torso() -> Self {
        let mut c = Self::default();
        c.physical.base = Base::FixedInAir { lift_m: 0.1 };
        c
    }

    /// This configuration with the fall tilt `rad`, as a verdict and as the
    /// stepping's stop: what a scenario's `fall_tilt_deg` sets.
    pub fn with_fall_tilt(mut self, rad: f64) -> Self {
        self.criteria.fall_tilt_rad = rad;
        self.protocol.stop_tilt_rad = rad;
        self
    }

    /// This configuration with a link-touch threshold `n` (N), as a verdict and
    /// as the stepping's stop: what a scenario's `link_touch_n` sets.
    pub fn with_link_touch(mut self, n: f64) -> Self {
        self.criteria.link_touch_n = n;
        self.protocol.stop_link_touch_n = n;
        self
    }

    /// Checks every value's range; the error names the field.
    pub fn validate(&self) -> Result<(), SimError> {
        self.solver.validate()?;
        finite_non_negative("friction", self.physical.friction)?;
        for mu in self.physical.sole_friction.iter().flatten() {
            finite_non_negative("sole_friction", *mu)?;
        }
        if let crate::servo::ServoModel::Ideal(g) = &self.physical.servo {
            check(
                g.kp_nm_per_rad.is_finite() && g.kp_nm_per_rad > 0.0,
                "gains.kp_nm_per_rad",
                g.kp_nm_per_rad,
                "a finite stiffness > 0",
            )?;
            finite_non_negative("gains.kd_nm_s_per_rad", g.kd_nm_s_per_rad)?;
            if let Some(max) = g.max_torque_nm {
                check(max.is_finite() && max > 0.0, "gains.max_torque_nm", max, "a finite torque > 0")?;
            }
        }
        self.physical.servo.validate()?;
        self.physical.sensors.validate()?;
        self.controller.validate()?;
        if !matches!(self.controller, crate::control::ControllerSpec::OpenLoop)
            && !matches!(self.physical.servo, crate::servo::ServoModel::Dx117 { .. })
        {
            return Err(SimError::InvalidConfig {
                field: "controller.kind",
                value: 0.0,
                expected: "the open loop with the ideal servo: a controller sends goal positions and moving speeds, which only the DX-117 model (servo.model = \"dx117\") takes",
            });
        }
        if let Base::FixedInAir { lift_m } = self.physical.base {
            check(lift_m.is_finite() && lift_m > 0.0, "base.lift_m", lift_m, "a finite height > 0")?;
        }
        check(
            self.physical.floor_tilt_rad.is_finite() && self.physical.floor_tilt_rad.abs() <= 0.5,
            "floor_tilt_rad",
            self.physical.floor_tilt_rad,
            "|tilt| <= 0.5 rad (28.6 deg)",
        )?;
        check(
            self.physical.floor_tilt_direction_rad.is_finite(),
            "floor_tilt_direction_rad",
            self.physical.floor_tilt_direction_rad,
            "a finite angle",
        )?;
        for e in self.physical.start_pose_error_rad {
            check(e.is_finite() && e.abs() <= 0.5, "start_pose_error_rad", e, "|error| <= 0.5 rad per joint")?;
        }
        let p = &self.protocol;
        finite_non_negative("settle_s", p.settle_s)?;
        finite_non_negative("hold_s", p.hold_s)?;
        check(
            p.start_clearance_m.is_finite() && (0.0..=0.05).contains(&p.start_clearance_m),
            "start_clearance_m",
            p.start_clearance_m,
            "0..=50 mm",
        )?;
        let tilt = p.stop_tilt_rad;
        check(tilt.is_finite() && tilt > 0.0 && tilt <= std::f64::consts::PI, "stop_tilt_rad", tilt, "0 < tilt <= pi")?;
        finite_non_negative("stop_link_touch_n", p.stop_link_touch_n)?;
        self.criteria.validate()?;
        self.criteria
            .judgeable(p.stop_tilt_rad, p.stop_link_touch_n)
            .map_err(|(field, value, expected)| SimError::InvalidConfig { field, value, expected })?;
        check(
            self.physical.torso_mass_scale.is_finite() && self.physical.torso_mass_scale > 0.0,
            "torso_mass_scale",
            self.physical.torso_mass_scale,
            "a finite scale > 0",
        )?;
        for d in &self.protocol.disturbances {
            match d {
                Disturbance::Impulse { t_s, impulse_n_s } => {
                    check(t_s.is_finite(), "disturbances.t_s", *t_s, "a finite time")?;
                    for v in impulse_n_s.iter() {
                        check(v.is_finite(), "disturbances.impulse_n_s", *v, "a finite impulse")?;
                    }
                }
                Disturbance::Force { t_s, duration_s, force_n } => {
                    check(t_s.is_finite(), "disturbances.t_s", *t_s, "a finite time")?;
                    check(
                        duration_s.is_finite() && *duration_s > 0.0,
                        "disturbances.duration_s",
                        *duration_s,
                        "a finite duration > 0",
                    )?;
                    for v in force_n.iter() {
                        check(v.is_finite(), "disturbances.force_n", *v, "a finite force")?;
                    }
                }
            }
        }
        if let Some(law) = self.physical.contact.law() {
            law.validate()?;
        }
        self.world_config().validate()
    }

    /// The physics world these settings stand for.
    pub fn world_config(&self) -> crate::WorldConfig {
        crate::WorldConfig {
            solver: self.solver.clone(),
            contact_recycling: false,
            static_contact_hz: crate::WorldConfig::default().static_contact_hz,
            ground: match self.physical.base {
                Base::Floating => Some(crate::GroundConfig {
                    friction: self.physical.friction,
                    regions: self.physical.ground_regions.clone(),
                    world_from_ground: nalgebra::Isometry3::identity(),
                }),
                Base::FixedInAir { .. } => None,
            },
            gravity_m_per_s2: crate::world::gravity_for_floor_tilt(
                self.physical.floor_tilt_rad,
                self.physical.floor_tilt_direction_rad,
            ),
        }
    }

    /// The thresholds the monitors judge a run by ([`crate::monitors`]).
    pub fn criteria(&self) -> crate::monitors::Criteria {
        self.criteria
    }

    /// The idealised servo's gains: those of [`crate::servo::ServoModel::Ideal`],
    /// else the defaults (the DX-117 model uses them only to hold the start
    /// pose until its first step).
    pub fn gains(&self) -> MotorGains {
        match &self.physical.servo {
            crate::servo::ServoModel::Ideal(g) => *g,
            crate::servo::ServoModel::Dx117 { .. } => MotorGains::default(),
        }
    }

    /// The ideal servo of a joint with the given URDF effort limit (see [`Self::gains`]).
    pub fn motor(&self, effort_nm: f64) -> crate::PdMotor {
        let gains = self.gains();
        crate::PdMotor {
            kp_nm_per_rad: gains.kp_nm_per_rad,
            kd_nm_s_per_rad: gains.kd_nm_s_per_rad,
            max_torque_nm: gains.max_torque_nm.unwrap_or(if effort_nm > 0.0 {
                effort_nm
            } else {
                DX117_STALL_TORQUE_NM
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn defaults_are_valid() {
        SimConfig::default().validate().unwrap();
        SimConfig::fixed_torso().validate().unwrap();
    }

    #[test]
    fn errors_name_the_field() {
        let cfg = SimConfig {
            physical: crate::PhysicalSetup {
                servo: crate::servo::ServoModel::Ideal(MotorGains { kp_nm_per_rad: -1.0, ..MotorGains::default() }),
                ..SimConfig::default().physical
            },
            ..SimConfig::default()
        };
        assert!(matches!(cfg.validate(), Err(SimError::InvalidConfig { field: "gains.kp_nm_per_rad", .. })));
        let cfg = SimConfig {
            protocol: Protocol {
                disturbances: vec![Disturbance::Force { t_s: 1.0, duration_s: 0.0, force_n: Vector3::x() }],
                ..Protocol::default()
            },
            ..SimConfig::default()
        };
        assert!(matches!(cfg.validate(), Err(SimError::InvalidConfig { field: "disturbances.duration_s", .. })));
        let cfg =
            SimConfig { solver: SolverOptions { dt_s: f64::NAN, ..SolverOptions::default() }, ..SimConfig::default() };
        assert!(cfg.validate().unwrap_err().to_string().contains("dt_s"));
    }

    #[test]
    fn disturbances_deliver_their_impulse_exactly() {
        let dt = 1e-3;
        let push = Disturbance::Impulse { t_s: 0.0105, impulse_n_s: Vector3::new(0.5, 0.0, 0.0) };
        let total: Vector3<f64> = (0..100).map(|i| push.force_during(i as f64 * dt, dt) * dt).sum();
        assert_relative_eq!(total, Vector3::new(0.5, 0.0, 0.0), epsilon = 1e-12);
        let force = Disturbance::Force { t_s: 0.0102, duration_s: 0.0301, force_n: Vector3::new(0.0, 2.0, 0.0) };
        let total: Vector3<f64> = (0..100).map(|i| force.force_during(i as f64 * dt, dt) * dt).sum();
        assert_relative_eq!(total, Vector3::new(0.0, 2.0 * 0.0301, 0.0), epsilon = 1e-12);
    }
}
