//! The drawing layers of the 3D view, one `Recorder` method each: the static
//! scene (ground, grid, axes), the COG, the support polygon, the simulated
//! contacts and the foot paths. Each per-sample layer logs at the current
//! time and replaces (or, given nothing, clears) what it showed before.
//!
//! The ground picture is drawn [`MARKING_LIFT_M`] above the ground, on top of
//! the soles, in the colours of [`super`]: blue = predicted, red = simulated,
//! yellow = contact points, magenta = centres of pressure and normal forces.
//! A new layer (the ZMP, the capture point) is one more method here with its
//! own path in [`paths`] and colour in [`super`].

use super::recorder::f3;
use super::{CONTACT, FOOT_COLOURS, FORCE_ARROW_M_PER_N, Layer, MARKING_LIFT_M, PRESSURE, RecordError, Recorder};
use super::{paths, with_alpha};
use biped_model::Side;
use biped_sim::SimSample;
use nalgebra::Point3;
use rerun::{Arrows3D, Boxes3D, EntityPath, FillMode, LineStrips3D, Points3D, Transform3D, ViewCoordinates};

/// Radius of a COG marker, m (readable at the default camera, ~1 m away).
pub const COG_RADIUS_M: f32 = 0.009;
/// Radius of the ring drawn around a COG on the ground, m: it shows around
/// the ankle that hides the ball over a stance foot.
pub const COG_RING_RADIUS_M: f64 = 0.025;
/// Radius of a COM marker, m.
pub const COM_RADIUS_M: f32 = 0.007;
/// Half-width of a support polygon's outline, m.
pub const POLYGON_RADIUS_M: f32 = 0.0025;
/// Radius of a contact point, m.
pub const CONTACT_RADIUS_M: f32 = 0.0045;
/// Radius of a foot's centre of pressure, m.
pub const FOOT_COP_RADIUS_M: f32 = 0.005;
/// Radius of the whole robot's centre of pressure, m.
pub const COP_RADIUS_M: f32 = 0.007;

/// The ground as drawn: a thin box whose top face is z = 0 and a grid on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    /// World x range, m.
    pub x_range_m: (f64, f64),
    /// World y range, m.
    pub y_range_m: (f64, f64),
    /// Grid spacing, m (0 = no grid).
    pub grid_m: f64,
}

impl Ground {
    /// A ground around the given world points (the feet's paths), with `margin_m`
    /// on every side, at least 0.6 m x 0.4 m, grid every 50 mm.
    pub fn around(points: impl IntoIterator<Item = Point3<f64>>, margin_m: f64) -> Ground {
        let (mut x0, mut x1, mut y0, mut y1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for p in points {
            if p.x.is_finite() && p.y.is_finite() {
                x0 = x0.min(p.x);
                x1 = x1.max(p.x);
                y0 = y0.min(p.y);
                y1 = y1.max(p.y);
            }
        }
        let widen = |a: f64, b: f64, min: f64| {
            let (a, b) = (a - margin_m, b + margin_m);
            let grow = ((min - (b - a)) / 2.0).max(0.0);
            (a - grow, b + grow)
        };
        Ground { x_range_m: widen(x0, x1, 0.6), y_range_m: widen(y0, y1, 0.4), grid_m: 0.05 }
    }
}

/// A world point of the ground picture: `(x, y)` at [`MARKING_LIFT_M`].
fn marking(x: f64, y: f64) -> [f32; 3] {
    [x as f32, y as f32, MARKING_LIFT_M as f32]
}

/// A closed circle of `radius_m` around `(x, y)` on the ground picture.
fn ring(x: f64, y: f64, radius_m: f64) -> Vec<[f32; 3]> {
    (0..=32)
        .map(|k| {
            let a = std::f64::consts::TAU * f64::from(k) / 32.0;
            marking(x + radius_m * a.cos(), y + radius_m * a.sin())
        })
        .collect()
}

/// A world point lifted by [`MARKING_LIFT_M`].
fn lifted(p: &Point3<f64>) -> [f32; 3] {
    [p.x as f32, p.y as f32, (p.z + MARKING_LIFT_M) as f32]
}

impl Recorder {
    /// The static scene: Z-up at the root, the ground (a box whose top is z = 0,
    /// and grid lines), the world axes (100 mm, x red, y green, z blue) at the
    /// ground's front-left corner (max x, max y), away from the robot.
    pub fn log_static_scene(&self, ground: &Ground) -> Result<(), RecordError> {
        self.log_static(EntityPath::root(), &ViewCoordinates::RIGHT_HAND_Z_UP())?;
        let (x0, x1) = ground.x_range_m;
        let (y0, y1) = ground.y_range_m;
        let thickness = 0.004;
        let corner = [x1 as f32, y1 as f32, 0.0f32];
        let center = Point3::new((x0 + x1) / 2.0, (y0 + y1) / 2.0, -thickness / 2.0);
        self.log_static(
            paths::GROUND,
            &Boxes3D::from_centers_and_sizes([f3(&center)], [[(x1 - x0) as f32, (y1 - y0) as f32, thickness as f32]])
                .with_colors([[120u8, 125, 120, 255]])
                .with_fill_mode(FillMode::Solid),
        )?;
        if ground.grid_m > 0.0 {
            let z = 0.0002;
            let mut strips: Vec<Vec<[f32; 3]>> = Vec::new();
            let first = |a: f64| (a / ground.grid_m).ceil() as i64;
            let last = |b: f64| (b / ground.grid_m).floor() as i64;
            for i in first(x0)..=last(x1) {
                let x = i as f64 * ground.grid_m;
                strips.push(vec![[x as f32, y0 as f32, z], [x as f32, y1 as f32, z]]);
            }
            for j in first(y0)..=last(y1) {
                let y = j as f64 * ground.grid_m;
                strips.push(vec![[x0 as f32, y as f32, z], [x1 as f32, y as f32, z]]);
            }
            self.log_static(
                paths::GROUND_GRID,
                &LineStrips3D::new(strips).with_colors([[90u8, 95, 90, 255]]).with_radii([0.0005f32]),
            )?;
        }
        self.log_static(
            paths::WORLD_AXES,
            &Arrows3D::from_vectors([[0.1f32, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]])
                .with_origins([corner; 3])
                .with_colors([[230u8, 40, 40, 255], [40, 200, 40, 255], [40, 80, 230, 255]])
                .with_radii([0.001f32]),
        )?;
        Ok(())
    }

    /// The layer's COG at the current time: a ball with a ring around it on
    /// the ground picture at `cog_in_world` (x, y; z is ignored), and
    /// optionally the COM (3D) as a smaller ball where it is.
    pub fn log_cog(
        &self,
        layer: Layer,
        cog_in_world: Point3<f64>,
        com_in_world: Option<Point3<f64>>,
    ) -> Result<(), RecordError> {
        let colour = layer.colour();
        self.log(
            paths::cog(layer),
            &Points3D::new([marking(cog_in_world.x, cog_in_world.y)])
                .with_colors([colour])
                .with_radii([COG_RADIUS_M])
                .with_labels([format!("COG ({})", layer.label())])
                .with_show_labels(false),
        )?;
        // The ring's geometry once, from the layer's first COG on (not static: the
        // simulation's plan layer starts at t = 0), then only its position.
        let slot = match layer {
            Layer::Plan => 0,
            Layer::Sim => 1,
        };
        let mut drawn = self.rings_drawn.get();
        if !drawn[slot] {
            self.log(
                paths::cog_ring(layer),
                &LineStrips3D::new([ring(0.0, 0.0, COG_RING_RADIUS_M)])
                    .with_colors([colour])
                    .with_radii([POLYGON_RADIUS_M * 0.8]),
            )?;
            drawn[slot] = true;
            self.rings_drawn.set(drawn);
        }
        self.log(
            paths::cog_ring(layer),
            &Transform3D::from_translation([cog_in_world.x as f32, cog_in_world.y as f32, 0.0]),
        )?;
        if let Some(com) = com_in_world {
            self.log(
                paths::com(layer),
                &Points3D::new([f3(&com)])
                    .with_colors([colour])
                    .with_radii([COM_RADIUS_M])
                    .with_labels([format!("COM ({})", layer.label())])
                    .with_show_labels(false),
            )?;
        }
        Ok(())
    }

    /// The layer's support polygon at the current time: a closed outline on the
    /// ground picture through the world points' (x, y). An empty polygon (no
    /// foot down) clears the previous one.
    pub fn log_polygon(&self, layer: Layer, polygon_in_world: &[Point3<f64>]) -> Result<(), RecordError> {
        let mut strip: Vec<[f32; 3]> = polygon_in_world.iter().map(|p| marking(p.x, p.y)).collect();
        if let Some(first) = strip.first().copied() {
            strip.push(first);
        }
        self.log(
            paths::polygon(layer),
            &LineStrips3D::new([strip])
                .with_colors([layer.colour()])
                .with_radii([POLYGON_RADIUS_M])
                .with_labels([format!("support polygon ({})", layer.label())])
                .with_show_labels(false),
        )
    }

    /// A simulated sample's ground contacts at the current time: per foot the
    /// contact points (yellow), the centre of pressure and the normal force as
    /// a vertical arrow from it ([`FORCE_ARROW_M_PER_N`], magenta), and the
    /// centre of pressure of both feet; a foot without load clears its entities.
    pub fn log_contacts(&self, s: &SimSample) -> Result<(), RecordError> {
        for (f, side) in Side::BOTH.into_iter().enumerate() {
            let foot = &s.feet[f];
            let points: Vec<[f32; 3]> = foot.contact_points_in_world.iter().map(lifted).collect();
            self.log(
                paths::contact(side, "points"),
                &Points3D::new(points).with_colors([CONTACT]).with_radii([CONTACT_RADIUS_M]),
            )?;
            let cop: Vec<[f32; 3]> = foot.cop_in_world.iter().map(lifted).collect();
            self.log(
                paths::contact(side, "cop"),
                &Points3D::new(cop.clone()).with_colors([PRESSURE]).with_radii([FOOT_COP_RADIUS_M]),
            )?;
            let arrow = [0.0, 0.0, (foot.normal_force_n * FORCE_ARROW_M_PER_N) as f32];
            let label = format!("{side}: N {:.1} N, T {:.1} N", foot.normal_force_n, foot.tangential_force_n);
            self.log(
                paths::contact(side, "force"),
                &Arrows3D::from_vectors(cop.iter().map(|_| arrow))
                    .with_origins(cop.clone())
                    .with_colors([with_alpha(PRESSURE, 200)])
                    .with_radii([0.002f32])
                    .with_labels(cop.iter().map(|_| label.clone()))
                    .with_show_labels(false),
            )?;
        }
        let cop: Vec<[f32; 3]> = s.cop_in_world.iter().map(lifted).collect();
        self.log(
            paths::cop(),
            &Points3D::new(cop)
                .with_colors([PRESSURE])
                .with_radii([COP_RADIUS_M])
                .with_labels(["CoP (both feet)"])
                .with_show_labels(false),
        )
    }

    /// Static foot paths (world points in time order), one line strip per
    /// foot, in the layer's colour (the right foot's a little lighter).
    pub fn log_foot_paths(&self, layer: Layer, left: &[Point3<f64>], right: &[Point3<f64>]) -> Result<(), RecordError> {
        for (side, pts) in [(Side::Left, left), (Side::Right, right)] {
            let colour = with_alpha(layer.colour(), if side == Side::Left { 230 } else { 150 });
            let strip: Vec<[f32; 3]> = pts.iter().map(f3).collect();
            self.log_static(
                paths::foot_path(layer, side),
                &LineStrips3D::new([strip])
                    .with_colors([colour])
                    .with_radii([0.001f32])
                    .with_labels([format!("{} foot path ({})", side.name(), layer.label())])
                    .with_show_labels(false),
            )?;
        }
        Ok(())
    }
}

/// The support lanes' states and colours (which feet are down), with `none`.
pub(super) fn feet_states(with_none: bool) -> Vec<(&'static str, [u8; 4])> {
    let mut v = vec![("both", [120, 120, 120, 255]), ("left", FOOT_COLOURS[0]), ("right", FOOT_COLOURS[1])];
    if with_none {
        v.push(("none", [229, 57, 53, 255]));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use biped_model::Robot;

    #[test]
    fn the_ground_picture_is_drawn_above_the_soles() {
        // The URDF's sole plates: their top face (in the foot frame, whose z = 0 is the
        // sole's bottom at the zero pose) must be below the ground picture, or they hide it.
        let robot = Robot::thesis();
        for leg in robot.legs() {
            let mut tops = Vec::new();
            for g in &leg.sole.visuals {
                if let biped_model::Shape::Box { size } = g.shape {
                    tops.push(g.link_from_shape.translation.vector.z + size[2] / 2.0 - leg.sole_z);
                }
            }
            assert!(!tops.is_empty(), "{} sole has no box visual", leg.side);
            for top in tops {
                assert!(
                    top < MARKING_LIFT_M,
                    "{} sole top {:.1} mm above its bottom, the ground picture at {:.1} mm",
                    leg.side,
                    top * 1e3,
                    MARKING_LIFT_M * 1e3
                );
            }
        }
    }

    #[test]
    fn a_ring_is_a_closed_circle_on_the_ground_picture() {
        let r = ring(0.1, -0.2, 0.025);
        assert_eq!(r.first(), r.last(), "not closed");
        for p in &r {
            let d = ((f64::from(p[0]) - 0.1).hypot(f64::from(p[1]) + 0.2) - 0.025).abs();
            assert!(d < 1e-6 && (f64::from(p[2]) - MARKING_LIFT_M).abs() < 1e-7, "{p:?}");
        }
    }
}
