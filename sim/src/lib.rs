//! Physics for the biped testbed: the statically planned gait is executed in a
//! [rapier3d](https://rapier.rs) 0.36 simulation to see whether the robot
//! really walks, and where the static prediction stops holding.
//!
//! This crate is the only one in the workspace that knows rapier (and, with
//! the `mujoco` feature, MuJoCo: the second engine behind the same loop,
//! [`engine`]). Everything it exposes to the rest of the workspace is nalgebra
//! `f64` in SI units; the conversion to rapier's glam `f32` happens in
//! [`convert`] and nowhere else.
//!
//! ```
//! use biped_gait::{GaitParams, PlanConfig, plan};
//! use biped_model::Robot;
//! use biped_sim::{Protocol, SimConfig, simulate};
//!
//! let robot = Robot::thesis();
//! // One short step of 3 s, to keep the example quick (the thesis walk is
//! // PlanConfig::thesis(); at its 2 s per step it falls, even on the ideal servo).
//! let cfg = PlanConfig {
//!     params: GaitParams { steps: 1, step_duration_s: 3.0, ..GaitParams::thesis() },
//!     ..PlanConfig::thesis()
//! };
//! let plan = plan(&robot, &cfg)?;
//! // The idealised servo: the DX-117 default (`SimConfig::default()`) falls on the thesis gait.
//! let short = Protocol { settle_s: 0.3, hold_s: 0.1, ..Protocol::default() };
//! let run = simulate(&robot, &plan, &SimConfig { protocol: short, ..SimConfig::ideal() })?;
//! let report = &run.report; // serde::Serialize
//! assert!(!report.numerical_failure && !report.fell);
//! # assert!((report.distance_mm - report.predicted_distance_mm).abs() < 10.0);
//! // run.write_csv("sim.csv")?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Stepping, then judging
//!
//! A run has two halves, as MuJoCo separates its model and options from the
//! data a step produces:
//!
//! 1. **step** ([`step::step_rapier`]; `step::step_mujoco` with the feature
//!    `mujoco`): the physical robot, servos and ground ([`SimConfig`]) stepped
//!    for the protocol (settle, walk, hold, pushes) by the one loop of
//!    [`engine::run`], whatever the engine ([`engine::Engine`]: rapier, or
//!    MuJoCo 3.17 through `mujoco-rs`); after every step the measurements go
//!    into a stored run, [`Trace`] ([`trace`]: poses, contact forces, joints,
//!    servo states; `trace.csv`). The only verdict here is the stop at a
//!    fall, and the blow-up check.
//! 2. **judge** ([`monitors::judge`]): every verdict of the [`SimReport`] —
//!    fall, tipping and scuffing, slip episodes, the static margins, tracking
//!    and torque statistics, balance — as pure functions of the trace and the
//!    [`Criteria`]. A threshold changes without stepping again ([`rejudge`],
//!    `biped simulate --rejudge DIR`), and every engine's trace (`biped
//!    crosscheck`'s MuJoCo side) is judged by the same code.
//!
//! [`simulate()`] is the two in a row.
//!
//! # Frames and units
//!
//! * **World**: right-handed, **Z up**, gravity `(0, 0, -9.81)` m/s^2
//!   ([`gravity_in_world`]), declared once. x is the walking direction.
//! * **Ground**: a half-space whose surface is the `z = 0` plane of the
//!   ground frame ([`GroundConfig::world_from_ground`], identity by default,
//!   so the floor is world `z = 0`); with [`GroundRegion`]s, boxes tiling it.
//! * **Body frames**: a rapier body's pose is `world_from_body`
//!   ([`PhysicsWorld::body_pose`]). For the robot, a link body's frame is its
//!   URDF link frame, except the torso's (see [`robot`]): UKKS is
//!   [`SimRobot::world_from_ukks`].
//! * Metres, kilograms, seconds, radians, newtons, N m inside; the report and
//!   the CSV use mm and deg where their names say so (`distance_mm`).
//! * **Walk time**: `t = 0` is the plan's first sample; the settle runs at
//!   negative times, the hold after the plan's last sample.
//!
//! # The robot
//!
//! [`robot::build_robot`] builds the multibody from the same [`biped_model::Robot`]
//! the planner uses (not with `rapier3d-urdf`, which ignores effort limits,
//! resets joints to q = 0 and lets all colliders collide): torso as the
//! free-floating root, 12 revolute joints, the URDF's masses, centres of mass
//! and inertia tensors (principal axes found in `f64`), colliders of density 0.
//! Contact geometry is the two sole boxes; thigh, shin and upper-body boxes
//! touch the ground only (touching it is a fall) and nothing touches anything
//! else.
//!
//! # The sole contact
//!
//! The soles touch the ground through **one stated law** in every engine
//! ([`sole_contact`], [`PhysicalSetup::contact`]): Hunt-Crossley normal force and
//! a stick-slip spring at the four corners of each sole, with parameters a
//! user can measure (N/m per corner, s/m), computed by the loop from the foot
//! poses and applied as forces, the engines' own sole contact off (Drake
//! realises the same normal law with its point contact). It is explicit:
//! steps above its stability limit (0.64 ms for the thesis robot's defaults)
//! are refused; the default step is 0.5 ms. [`SoleContact::Native`] keeps each
//! engine's own contact, for comparison.
//!
//! # The actuators
//!
//! Two models ([`ServoModel`], [`PhysicalSetup::servo`]):
//!
//! * **DX-117** (the default, [`servo`]): the Dynamixel as its owner configures
//!   it — control table (compliance margin and slope per direction, punch,
//!   torque limit), supply voltage, torque-speed line on the motor side's
//!   absolute speed, armature, Coulomb and viscous gear friction, backlash,
//!   quantised position sensing — commanded as the robot is: a goal position
//!   and a moving speed per servo at every plan sample ([`ServoStream`], the
//!   same as `biped plan --export-servo`), after a bus latency. [`servo`] has
//!   the law, how it maps onto rapier and every default with its source. On
//!   the thesis gait at 2 s per step it falls at every compliance slope
//!   (`scenarios/sweeps/servo-slope-x-duration.toml`).
//! * **Ideal PD** ([`SimConfig::ideal`]): the servo of earlier versions,
//!   described next. It lacks what the DX-117 has (no armature, no dead band,
//!   no torque-speed line, no quantisation, targets every physics step) and
//!   has what it lacks (damping on the tracking error with the plan's velocity
//!   fed forward), and is kept for comparison.
//!
//! ## The ideal PD law
//!
//! Each joint is a rapier multibody revolute joint with a
//! [`MotorModel::ForceBased`](rapier3d::dynamics::MotorModel) position motor
//! (rapier's default, `AccelerationBased`, scales the gains by the link's
//! inertia). Per solver substep of length `h = dt_s / solver_iterations`,
//! rapier solves implicitly
//!
//! ```text
//! tau = clamp(kp * (q_target - q_next) + kd * (qdot_target - qdot_next), -tau_max, tau_max)
//! q_next = q + h * qdot_next
//! ```
//!
//! with `kp` in N m/rad, `kd` in N m s/rad and `tau_max` the joint's URDF effort
//! limit ([`DX117_STALL_TORQUE_NM`] = 3.6 N m for the thesis robot); see
//! [`PdMotor`]. The targets follow the plan at every physics step
//! ([`JointTrajectory`]): `q_target` linear between the plan's samples,
//! `qdot_target` the plan's joint velocities (linear between samples), or the
//! slope between the samples if the plan has none. Before the walk the
//! targets hold the first sample with zero velocity, after it the last.
//! Reported torques are the law evaluated with the state after each step
//! (rapier does not report multibody motor impulses); a joint-step is
//! *saturated* when the unclamped torque reaches `tau_max`.
//!
//! **Default gains** ([`MotorGains::default`]): `kp = 352 N m/rad`,
//! `kd = 0.34 N m s/rad`. A DX-117 is a P-controlled servo: its PWM duty grows
//! with the position error over the *compliance slope* and the motor then
//! gives `tau = tau_stall (duty - omega / omega_no_load)`. At the stiffest slope
//! (2 units of 0.293 deg) full duty, i.e. the stall torque 3.6 N m, is reached
//! at 0.586 deg of error: `kp = 3.6 / 0.0102 = 352 N m/rad`. The velocity term
//! is the motor's back-EMF damping, `tau_stall / omega_no_load = 3.6 N m /
//! (60 deg per 0.1 s) = 0.34 N m s/rad`. The 3.6 N m clamp is the stall torque.
//! The choice matters: on the thesis walk the measured outcome against `kp`
//! (same `kd`; `biped sweep --scenario scenarios/thesis-walk-ideal-servo.toml
//! --grid kp_nm_per_rad=22,44,88,176,352,704`, re-run in issue 9) is
//!
//! | kp (N m/rad) | DX-117 compliance slope | thesis walk (t = 2 s) |
//! |---|---|---|
//! | 22 | 32 (factory default) | falls sideways at t = 0.85 s |
//! | 44 / 88 | 16 / 8 | falls at 0.92 / 1.07 s (88 also falls at t = 3 s and 4 s per step) |
//! | 176 | 4 | falls at 3.1 s |
//! | 352 (default) / 704 | 2 / - | walks, 90.6 / 92.2 mm, max tilt 4.4 / 4.2 deg |
//!
//! A compliant servo lets the stance leg lean under the shifted weight; the
//! lean adds to the dynamic overshoot of the weight shift and the robot rolls
//! over the stance sole's outer edge.
//!
//! # What is measured
//!
//! Every physics step: each foot's ground contacts (points, normal and
//! friction force, centre of pressure); a foot is **in contact** when they
//! carry more than [`Criteria::contact_threshold_n`] (0.3 N, 1 % of the
//! weight). **Slip** per contact episode (an episode survives gaps up to the
//! debounce): `slip` is the length of the summed horizontal displacements of
//! the sole centre over the steps spent in contact, `slip_path` the summed
//! lengths of the displacements of the sole's material point under the centre
//! of pressure, and the sliding speed that displacement over `dt` (from poses,
//! see the rapier notes). **Tilt** of a sole: angle between its normal and the
//! ground's. Torso (UKKS) position and roll/pitch/yaw (`RotZ RotY RotX`, eqs.
//! 3.21-3.23). **COG**: the whole robot's centre of mass from the bodies,
//! projected. **Support polygon**: hull of the projected sole corners of the
//! feet in contact, tested with [`biped_gait::static_stability`] as the plan
//! is (world ground coordinates). Joint errors `q_target - q` and torques.
//!
//! Recorded ([`SimSample`], `sim.csv` via [`SimRun::write_csv`]): the state
//! after the step at each plan sample time (walk), on the plan's spacing
//! before (settle, `t < 0`) and after (hold), and at a fall. Per-step
//! quantities between samples go into the report's maxima, sums and RMS.
//!
//! The **prediction** in the world: the plan's COG in UKKS carried into the
//! world by its planted feet ([`simulate::planned_ukks_origins`]: a foot the
//! plan has down at a sample and the one before stays where it is), anchored
//! at the torso's position after the settle. Its forward travel is the
//! report's `predicted_distance_mm` ((steps - 1) l = 90 mm for the thesis set;
//! on a sample grid that misses the support points' times, off by the plan's
//! own foot-to-foot slide in double support: docs/plan.md).
//!
//! # Falls, disagreements, blow-ups
//!
//! * **Fall**: the torso's z axis tilts more than [`Criteria::fall_tilt_rad`]
//!   (45 deg) from the vertical, or a non-sole collider (thigh, shin, upper
//!   body) carries more than [`Criteria::link_touch_n`] (0 N) from the ground
//!   (Drake's plant has no link colliders: there only the tilt). The stepping
//!   stops at the protocol's own stop ([`Protocol::stop_tilt_rad`],
//!   [`Protocol::stop_link_touch_n`]; the same values by default), and the
//!   judged run ends at the first fall the criteria find.
//! * **Disagreement** with the plan: a foot whose contact differs from the
//!   plan's support schedule for longer than [`Criteria::support_debounce_s`]
//!   (50 ms: 2.5 plan samples; shorter mismatches are touch-down and lift-off
//!   timing), counted from its start: a planned stance foot off the ground is
//!   **tipping**, a planned swing foot on it **scuffing**; or a fall.
//!   `first_disagreement_s` is the earliest. The **prediction held** when the
//!   plan is statically stable, the run completed, and there was no
//!   disagreement.
//! * **Numerical failure**: a non-finite state (rapier's quarantine) or an
//!   absurd one ([`BlowUpLimits`]: 20 m/s, 200 rad/s, 100 m, checked on the
//!   bodies and on the multibody's own joint velocities). It stops the run
//!   and is reported as `numerical_failure`, never as a fall or a success.
//!
//! # Disturbances
//!
//! [`Disturbance`]s push the torso's centre of mass in the world frame: an
//! impulse as the force `J / dt` for one step, or a force over an interval.
//! Friction per sole ([`PhysicalSetup::sole_friction`]; a contact takes the lower
//! of the sole's and the ground's coefficient) and per ground strip
//! ([`PhysicalSetup::ground_regions`]). [`PhysicalSetup::torso_mass_scale`] simulates a
//! robot heavier or lighter than the planned one.
//!
//! # The thesis walk, measured
//!
//! On the ideal PD servo ([`SimConfig::ideal`]; the DX-117 default falls at
//! 0.89 s), friction 0.8 (`tests/thesis_walk.rs`): the robot walks
//! 90.6 mm (plan: 90 mm), 1.5 mm sideways, 0.5 deg of yaw, servos at most
//! 1.8 N m (never saturated), 0.09 deg RMS tracking error. But the static
//! prediction does not hold, for two properties of the natural cubic spline:
//!
//! * It starts the body moving sideways at 0.13 m/s from rest: the reaction
//!   moves the centre of pressure onto the right foot and the left sole lifts
//!   at t = 0.01 s (for ~0.1 s).
//! * In every weight shift (phases 1 and 4, planned double support) the spline
//!   puts the foot that is being unloaded up to 2.7-3.3 mm *below* ground
//!   height. That leg pushes its hip up: over the 81 mm between the soles the
//!   robot rolls ~2-4 deg onto the stance sole's outer edge and the other foot
//!   lifts 0.1-0.3 s before the plan lifts it (1.7 s of tipping in all).
//!
//! The simulated COG leaves the polygon of the feet in contact by up to 26 mm
//! (the plan keeps a 17.6 mm margin); the robot does not fall, and it keeps
//! rocking in the hold. It is marginal: a 1 N s sideways push in single
//! support, or a torso 15 % heavier than planned, makes it fall
//! (`scenarios/heavy-torso.toml`). The B-spline
//! plan, which never goes below ground height, rocks 1.4 deg at most and
//! walks 83.8 mm.
//!
//! # Solver settings and speed
//!
//! Defaults: the table on [`SimConfig`] (dt 0.5 ms for the stated sole
//! contact law, 1 substep, 4 PGS iterations, CCD off, `length_unit` 0.1 m);
//! whether a verdict is converged in the step is `biped crosscheck
//! --convergence`'s question (docs/crosscheck.md). Speed: `cargo bench -p
//! biped-sim --bench walk`; the measured figures are in docs/benchmarks.md
//! (*The physics step*), in one place. Where the time goes: rapier rebuilding the multibody's mass matrix
//! every substep (a `J^T M J` sum per link) and its `M^-1 J` solves, one per
//! constraint row; collision detection and this crate's measurements are a
//! few per cent. The workspace carries a patch of rapier 0.36.1
//! (`vendor/rapier3d/PATCH.md`) that does the same sums over each link's
//! non-zero Jacobian columns and one solve per constrained DOF: bit-identical
//! results, the backlash walk in 0.56x the time.
//!
//! # rapier 0.36.1 notes
//!
//! * A free-floating multibody root is integrated about its body frame's
//!   origin while its dynamics treat the root's linear velocity as its centre
//!   of mass's: a root whose centre of mass is off its frame origin drifts by
//!   `omega x r_com` (the stance foot slid at 25 mm/s). The torso body's frame
//!   is therefore put on its centre of mass (`tests/physics_closed_form.rs`
//!   guards the behaviour).
//! * After a step, the rigid-body velocities of multibody links are those of
//!   the start of the last substep (rapier updates them before each substep
//!   but not after the last); positions and the multibody's generalized
//!   velocities are current. Slip speeds are taken from poses, and the blow-up
//!   check also reads the generalized velocities.
//! * World mass properties of a new body exist only after the first step;
//!   [`robot::build_robot`] computes them at once.
//! * Friction in the biased (penetration-recovery) pass, or no relax pass,
//!   makes loaded soles creep ~2 mm/s and adds 30-40 mm to the thesis walk:
//!   rapier's defaults (friction in the relax pass only) are kept.
//! * Multibody contacts use exact Coulomb friction (plain rigid bodies do not;
//!   guarded in `tests/physics_closed_form.rs`); motor torques are not
//!   reported; the default 0.1 N m s/rad joint damping is replaced.
//!
//! # Limitations
//!
//! * Single precision: rapier3d is built for `f32`; positions are good to
//!   about 0.1 micrometre near the origin, angles to about 1e-7 rad.
//! * Contacts are soft (rapier's contact springs, 60 Hz against the fixed
//!   ground, strongly damped): the standing robot sinks ~0.6 mm and bodies
//!   never bounce (restitution 0).
//! * A loaded sole still creeps back and forth by up to ~2 mm per contact
//!   episode while the robot rocks (rapier integrates positions with the
//!   biased pass's velocities, in which friction is not solved): a slip below
//!   ~3 mm, or a `slip_path` of several mm with a small `slip`, is this creep,
//!   not sliding.
//! * The DX-117 model's stand-ins (armature, gear friction, backlash) are
//!   those of servos of the same class, not DX-117 measurements; its
//!   controller runs at the physics rate (the real loop rate is not
//!   published); the drive is a PWM duty (measured for the MX series, not
//!   documented for the DX). At standstill it hunts: with slope 2, or with
//!   backlash, the whole robot's CoP swings by up to ~34-48 mm about the COG
//!   (a limit cycle of the quantised dead-band controller; the same at
//!   dt 0.25-1 ms and 4-20 PGS iterations, so not numerical).
//! * Backlash is a second hinge per joint (24 joint DOFs instead of 12): the
//!   run costs 2.6x more (docs/benchmarks.md; without backlash the DX-117
//!   model costs the same as the ideal servo).
//! * The ideal PD servo: no backlash, no gear friction, no rotor inertia, no
//!   speed limit, no dead band, no quantisation, no latency, and a velocity
//!   feed-forward the real DX-117 does not take.
//! * The inertia tensors are the URDF's solid-box estimates (the thesis gives
//!   none); the upper body is one rigid mass.
//! * Links touch the ground only, never each other: legs may pass through each
//!   other or the torso.
//! * One flat ground (`world_from_ground` is fixed to the identity by
//!   [`SimConfig`]); friction regions are strips along x within 50 m.
//! * A push acts at the torso's centre of mass (no torque); an impulse is
//!   spread over one step.
//! * A run stops at a fall: what happens after it is not simulated.
//! * Joint limits act as rapier's multibody limit constraints (stiff, not the
//!   servo's mechanical stops).

mod actuation;
pub mod balance;
pub mod config;
pub mod contact;
pub mod control;
pub mod convert;
pub mod engine;
mod error;
pub mod joint;
pub mod monitors;
mod output;
pub mod physical;
pub mod report;
pub mod robot;
pub mod sensors;
pub mod servo;
pub mod simulate;
pub mod sole_contact;
pub mod step;
pub mod trace;
pub mod trajectory;
pub mod world;

pub use actuation::{Drive, JointServoReport, JointState, ServoAxis, ServoHinge, ServoReadout};
pub use config::{
    DEFAULT_KD_NM_S_PER_RAD, DEFAULT_KP_NM_PER_RAD, Disturbance, MotorGains, PhysicalSetup, Protocol, SimConfig,
    SolverOptions,
};
pub use contact::{ContactPoint, center_of_pressure, total_force_in_world};
pub use error::SimError;
pub use joint::{BACKLASH_BODY_MASS_KG, DX117_STALL_TORQUE_NM, JointDynamics, PdMotor, RevoluteSpec};
pub use monitors::Criteria;
pub use physical::simulate_physical;
pub use robot::{Base, BuildOptions, SimRobot, build_robot};
pub use servo::stream::{ServoCommand, ServoStream};
pub use servo::{ControlTable, Dx117, ServoModel, ServoUnits};
pub use simulate::{
    FootState, HeldShare, PerFoot, Phase, PhaseHeld, SettleReport, SimReport, SimRun, SimSample, rejudge, simulate,
    simulate_traced,
};
pub use sole_contact::{SoleContact, SoleContactLaw, SoleContactState};
pub use trace::Trace;
pub use trajectory::JointTrajectory;
pub use world::{
    BlowUpLimits, GRAVITY_M_PER_S2, Ground, GroundConfig, GroundRegion, PhysicsWorld, WorldConfig,
    gravity_for_floor_tilt, gravity_in_world,
};
