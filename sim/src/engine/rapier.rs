//! rapier3d behind [`Engine`]: the robot as a multibody ([`build_robot`]),
//! drives as rapier's implicit ForceBased motors ([`PhysicsWorld::set_drive`]),
//! the blow-up check of [`PhysicsWorld::step`], contacts from the solver's
//! impulses ([`crate::contact`]).

use biped_model::{Robot, Side};
use nalgebra::{Isometry3, Point3, Vector3};

use super::{Drive, Engine, JointState, Start};
use crate::config::SimConfig;
use crate::contact::ContactPoint;
use crate::robot::{BuildOptions, SimRobot, build_robot};
use crate::trace::{LinkTouch, TraceStep};
use crate::{PhysicsWorld, SimError};

/// A rapier world holding the robot.
pub struct RapierEngine<'a> {
    robot: &'a Robot,
    world: PhysicsWorld,
    sim: SimRobot,
    fixed: bool,
    solver_iterations: usize,
}

impl<'a> RapierEngine<'a> {
    /// The world of `cfg` with `robot` built at `start`.
    pub fn new(robot: &'a Robot, cfg: &SimConfig, start: &Start) -> Result<Self, SimError> {
        let mut world = PhysicsWorld::new(cfg.world_config())?;
        let sim = build_robot(
            &mut world,
            robot,
            &BuildOptions {
                base: start.base,
                world_from_torso: start.world_from_torso,
                q: start.q,
                motors: start.motors,
                torso_mass_scale: cfg.physical.torso_mass_scale,
                sole_friction: cfg.physical.sole_friction,
                joint_limits: cfg.physical.joint_limits,
                dynamics: start.dynamics,
                native_sole_contact: cfg.physical.contact.law().is_none(),
            },
        )?;
        Ok(Self {
            robot,
            world,
            sim,
            fixed: matches!(start.base, crate::Base::FixedInAir { .. }),
            solver_iterations: cfg.solver.solver_iterations,
        })
    }

    /// The world (for inspection after a run).
    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// The robot's handles in the world.
    pub fn sim_robot(&self) -> &SimRobot {
        &self.sim
    }
}

impl Engine for RapierEngine<'_> {
    fn name(&self) -> &'static str {
        "rapier"
    }

    fn joints(&self) -> Result<JointState, SimError> {
        let mut j = JointState::default();
        for s in 0..2 {
            for k in 0..6 {
                let i = 6 * s + k;
                let motor = self.sim.joints[s][k];
                j.q_motor_rad[i] = self.world.joint_angle_rad(motor)?;
                j.qd_motor_rad_per_s[i] = self.world.joint_velocity_rad_per_s(motor)?;
                let (q_play, qd_play) = match self.sim.play[s][k] {
                    Some(p) => (self.world.joint_angle_rad(p)?, self.world.joint_velocity_rad_per_s(p)?),
                    None => (0.0, 0.0),
                };
                j.q_link_rad[i] = j.q_motor_rad[i] + q_play;
                j.qd_link_rad_per_s[i] = j.qd_motor_rad_per_s[i] + qd_play;
            }
        }
        Ok(j)
    }

    fn set_drives(&mut self, drives: &[Drive; 12]) -> Result<(), SimError> {
        for (i, d) in drives.iter().enumerate() {
            self.world.set_drive(self.sim.joints[i / 6][i % 6], d)?;
        }
        Ok(())
    }

    fn set_torso_force(&mut self, force_in_world: &Vector3<f64>) -> Result<(), SimError> {
        if self.fixed {
            return Ok(());
        }
        self.world.set_body_force(self.sim.torso, force_in_world)
    }

    fn foot_poses(&self) -> Result<[Isometry3<f64>; 2], SimError> {
        let pose = |side: Side| -> Result<_, SimError> {
            Ok(self.world.body_pose(self.sim.foot(side))? * self.robot.leg(side).ankle_from_foot)
        };
        Ok([pose(Side::Left)?, pose(Side::Right)?])
    }

    fn set_foot_forces(&mut self, contacts: &[Vec<ContactPoint>; 2]) -> Result<(), SimError> {
        for side in Side::BOTH {
            let forces: Vec<_> =
                contacts[side.index()].iter().map(|c| (c.point_in_world, c.force_in_world())).collect();
            self.world.set_body_forces_at_points(self.sim.foot(side), &forces)?;
        }
        Ok(())
    }

    fn step(&mut self) -> Result<(), SimError> {
        self.world.step()
    }

    fn measure(&mut self, joints: &JointState, soles: Option<[Vec<ContactPoint>; 2]>) -> Result<TraceStep, SimError> {
        let world = &self.world;
        let [mut left, mut right] = match soles {
            Some(s) => s.map(Some),
            None => [None, None],
        };
        let mut foot = |side: Side| -> Result<_, SimError> {
            let body = self.sim.foot(side);
            let given = if side == Side::Left { left.take() } else { right.take() };
            let contacts = match given {
                Some(c) => c,
                None => world.ground_contacts(body)?,
            };
            Ok((world.body_pose(body)? * self.robot.leg(side).ankle_from_foot, contacts))
        };
        let feet = [foot(Side::Left)?, foot(Side::Right)?];
        let mut weighted = Vector3::zeros();
        for &(body, mass) in &self.sim.bodies {
            weighted += world.body_com_in_world(body)?.coords * mass;
        }
        // The most loaded non-sole link on the ground (the first of equals).
        let mut touching: Option<LinkTouch> = None;
        if let Some(ground) = world.ground() {
            for (name, c) in &self.sim.fall_colliders {
                let force: f64 = ground
                    .colliders
                    .iter()
                    .flat_map(|&g| world.contacts_between(*c, g))
                    .map(|p| p.normal_force_n.max(0.0))
                    .sum();
                if force > 0.0 && touching.as_ref().is_none_or(|t| force > t.normal_force_n) {
                    touching = Some(LinkTouch { link: name.clone(), normal_force_n: force });
                }
            }
        }
        let com = Point3::from(weighted / self.sim.total_mass_kg);
        Ok(TraceStep::measured(self.sim.world_from_ukks(world)?, com, feet, joints, touching))
    }

    fn total_mass_kg(&self) -> f64 {
        self.sim.total_mass_kg
    }

    fn solver_iterations(&self) -> usize {
        self.solver_iterations
    }

    fn rejudgeable(&self) -> bool {
        true
    }
}
