//! The robot in the 3D view: every link's URDF visuals, posed from joint angles
//! by the model's forward kinematics, under `world/{layer}/robot/{link}`.

use super::recorder::{f3, quat_xyzw};
use super::{DEFAULT_LINK_COLOUR, Layer, RecordError, Recorder, paths};
use biped_model::{LegJoints, Robot, Shape};
use biped_sim::SimSample;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use rerun::{Boxes3D, Cylinders3D, Ellipsoids3D, FillMode, Transform3D};

/// How a robot is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Look {
    /// In the URDF's colours, their alpha scaled by the factor (1 = as in the URDF).
    Urdf(f64),
    /// Every link as a wireframe of its edges in one colour (the plan's ghost
    /// beside the simulated robot: visible even where the two coincide).
    Wireframe([u8; 4]),
}

/// Half-width of a wireframe ghost's edges, m.
pub const WIREFRAME_RADIUS_M: f32 = 0.0012;

fn rgba_u8(rgba: Option<[f64; 4]>, look: Look) -> [u8; 4] {
    let alpha = match look {
        Look::Wireframe(c) => return c,
        Look::Urdf(alpha) => alpha.clamp(0.0, 1.0),
    };
    match rgba {
        Some(c) => {
            let u = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
            [u(c[0]), u(c[1]), u(c[2]), u(c[3] * alpha)]
        }
        None => {
            let mut c = DEFAULT_LINK_COLOUR;
            c[3] = (f64::from(c[3]) * alpha).round() as u8;
            c
        }
    }
}

impl Recorder {
    /// The robot's visual geometry under `world/{layer}/robot/{link}`: every
    /// link's URDF visuals (boxes, cylinders along their z axis, spheres) in
    /// the link frame, drawn as `look` says. `static_` logs it for all times;
    /// otherwise it is drawn from the current time on (the simulation's ghost
    /// from t = 0: before that it has no pose).
    pub fn log_robot_geometry(
        &self,
        layer: Layer,
        robot: &Robot,
        look: Look,
        static_: bool,
    ) -> Result<(), RecordError> {
        let log = |entity: rerun::EntityPath, what: &dyn rerun::AsComponents| {
            let batches = what.as_serialized_batches();
            self.stream()
                .log_serialized_batches(entity.clone(), static_, batches)
                .map_err(|e| RecordError::Log { entity: entity.to_string(), message: e.to_string() })
        };
        let (fill, line_radius) = match look {
            Look::Urdf(_) => (FillMode::Solid, None),
            Look::Wireframe(_) => (FillMode::MajorWireframe, Some(WIREFRAME_RADIUS_M)),
        };
        for link in robot_links(robot) {
            let mut boxes = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
            let mut cyl = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
            let mut spheres = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            for g in &link.visuals {
                let c = f3(&Point3::from(g.link_from_shape.translation.vector));
                let q = quat_xyzw(&g.link_from_shape);
                let colour = rgba_u8(g.rgba, look);
                match g.shape {
                    Shape::Box { size } => {
                        boxes.0.push(c);
                        boxes.1.push([size[0] as f32 / 2.0, size[1] as f32 / 2.0, size[2] as f32 / 2.0]);
                        boxes.2.push(q);
                        boxes.3.push(colour);
                        boxes.4.push(g.name.clone());
                    }
                    Shape::Cylinder { radius, length } => {
                        cyl.0.push(c);
                        cyl.1.push(length as f32);
                        cyl.2.push(radius as f32);
                        cyl.3.push(q);
                        cyl.4.push(colour);
                        cyl.5.push(g.name.clone());
                    }
                    Shape::Sphere { radius } => {
                        spheres.0.push(c);
                        spheres.1.push(radius as f32);
                        spheres.2.push(colour);
                        spheres.3.push(g.name.clone());
                    }
                }
            }
            if !boxes.0.is_empty() {
                let mut b = Boxes3D::from_centers_and_half_sizes(boxes.0, boxes.1)
                    .with_quaternions(boxes.2)
                    .with_colors(boxes.3)
                    .with_labels(boxes.4)
                    .with_show_labels(false)
                    .with_fill_mode(fill);
                if let Some(r) = line_radius {
                    b = b.with_radii([r]);
                }
                log(paths::link_visuals(layer, &link.name, "boxes"), &b)?;
            }
            if !cyl.0.is_empty() {
                let mut c = Cylinders3D::from_lengths_and_radii(cyl.1, cyl.2)
                    .with_centers(cyl.0)
                    .with_quaternions(cyl.3)
                    .with_colors(cyl.4)
                    .with_labels(cyl.5)
                    .with_show_labels(false)
                    .with_fill_mode(fill);
                if let Some(r) = line_radius {
                    c = c.with_line_radii([r]);
                }
                log(paths::link_visuals(layer, &link.name, "cylinders"), &c)?;
            }
            if !spheres.0.is_empty() {
                let mut e = Ellipsoids3D::from_centers_and_radii(spheres.0, spheres.1)
                    .with_colors(spheres.2)
                    .with_labels(spheres.3)
                    .with_show_labels(false)
                    .with_fill_mode(fill);
                if let Some(r) = line_radius {
                    e = e.with_line_radii([r]);
                }
                log(paths::link_visuals(layer, &link.name, "spheres"), &e)?;
            }
        }
        Ok(())
    }

    /// The links' world poses at the current time: one `Transform3D`
    /// (world_from_link) per `(link name, pose)` on `world/{layer}/robot/{link}`.
    pub fn log_robot_pose<'a>(
        &self,
        layer: Layer,
        world_from_links: impl IntoIterator<Item = (&'a str, Isometry3<f64>)>,
    ) -> Result<(), RecordError> {
        for (name, pose) in world_from_links {
            let t = pose.translation.vector;
            self.log(
                paths::link(layer, name),
                &Transform3D::from_translation_rotation([t.x as f32, t.y as f32, t.z as f32], quat_xyzw(&pose)),
            )?;
        }
        Ok(())
    }
}

/// Every link of the robot with its name and visuals: the torso, then each leg's
/// six joint links and its sole, left leg first.
pub fn robot_links(robot: &Robot) -> Vec<&biped_model::LinkInertial> {
    let mut out = vec![&robot.torso];
    for leg in robot.legs() {
        out.extend(leg.links.iter());
        out.push(&leg.sole);
    }
    out
}

/// World poses of every link (same order as [`robot_links`]) for the torso pose
/// `world_from_ukks` and the joint angles of both legs: link k of a leg is joint
/// frame k (`Leg::frames`), the sole link is the foot frame.
pub fn link_poses_in_world<'r>(
    robot: &'r Robot,
    world_from_ukks: &Isometry3<f64>,
    q: [&LegJoints; 2],
) -> Vec<(&'r str, Isometry3<f64>)> {
    let mut out = vec![(robot.torso.name.as_str(), *world_from_ukks)];
    for (leg, q) in robot.legs().iter().zip(q) {
        let frames = leg.frames(q);
        let world_from_bbks = world_from_ukks * leg.ukks_from_bbks;
        for k in 0..6 {
            out.push((leg.links[k].name.as_str(), world_from_bbks * frames.bbks_from_joint[k]));
        }
        out.push((leg.sole.name.as_str(), world_from_bbks * frames.bbks_from_foot));
    }
    out
}

/// World pose of UKKS from a simulated sample: the UKKS origin `torso_in_world`
/// and `R = RotZ(yaw) RotY(pitch) RotX(roll)` from `torso_rpy_rad`.
pub fn sim_world_from_ukks(s: &SimSample) -> Isometry3<f64> {
    let [roll, pitch, yaw] = s.torso_rpy_rad;
    Isometry3::from_parts(
        Translation3::from(s.torso_in_world.coords),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

/// The measured joint angles of a simulated sample as the two legs' `LegJoints`.
pub fn sim_leg_joints(s: &SimSample) -> [LegJoints; 2] {
    [LegJoints::from_fn(|k, _| s.q_rad[k]), LegJoints::from_fn(|k, _| s.q_rad[6 + k])]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_link_has_a_visual_to_draw() {
        let robot = Robot::thesis();
        let links = robot_links(&robot);
        assert_eq!(links.len(), 15, "torso + per leg 6 joint links and the sole");
        for l in links {
            assert!(!l.visuals.is_empty(), "link {} has no visual: the viewer would not show it", l.name);
        }
    }

    #[test]
    fn a_wireframe_has_one_colour_and_urdf_alpha_scales() {
        assert_eq!(rgba_u8(Some([1.0, 0.0, 0.0, 1.0]), Look::Wireframe([1, 2, 3, 4])), [1, 2, 3, 4]);
        assert_eq!(rgba_u8(Some([1.0, 0.5, 0.0, 1.0]), Look::Urdf(0.5)), [255, 128, 0, 128]);
        assert_eq!(rgba_u8(None, Look::Urdf(1.0)), DEFAULT_LINK_COLOUR);
    }
}
