//! The layouts written into every recording: which views, where, and how they open.
//!
//! Both layouts have the same left column: the 3D view (origin `world`) opening
//! on the feet and the torso from the side-front ([`Camera`]), the state lanes
//! below it (tall enough for every lane at 1600 x 1000), and the scenario
//! document (legend first) and the events as tabs. The right column holds the
//! time series: `stable_x` and `stable_y` in their own views, each showing the
//! range -1.6..1.6 so the ±1 band (the polygon's edge, drawn as grey lines) is
//! readable whatever an outlier does (zoom out for those), then the margin and
//! (simulation) torso, slip and foot loads as tabs, then per-leg joint tabs.
//! Legends sit in a corner of the views with few series; the per-joint views
//! (6 or 12 series) have none: the colours are in the document's legend, and
//! hovering a line names it. The time panel starts collapsed to its slider
//! and the blueprint and selection panels hidden, to give the views the room.
//!
//! The Rust SDK's builder ([`rerun::blueprint`]) has no view properties
//! (camera, axis ranges, legends): [`Layout::send`] sends the builder's
//! blueprint and logs those properties into the same blueprint store at
//! `view/{id}/{archetype}`, where the viewer reads them.

use super::{APPLICATION_ID, RecordError, TIMELINE, paths};
use rerun::blueprint::components::{Corner2D, Eye3DKind, PanelState};
use rerun::blueprint::{
    Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel, Spatial3DView,
    StateTimelineView, Tabs, TextDocumentView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::external::re_sdk_types::blueprint::archetypes::{EyeControls3D, LineGrid3D, PlotLegend, ScalarAxis};
use rerun::log::LogMsg;
use rerun::{AsComponents, EntityPath, RecordingStream, RecordingStreamBuilder, SerializedComponentBatch};

/// The y range of the `stable_x` / `stable_y` views: the ±1 band and a margin.
pub const STABILITY_RANGE: [f64; 2] = [-1.6, 1.6];

/// Where the 3D view's camera starts (world, m); an orbit camera around `look_target_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The eye, m.
    pub position_m: [f64; 3],
    /// The point looked at and orbited around, m.
    pub look_target_m: [f64; 3],
}

impl Camera {
    /// The side-front view of a walk whose torso (UKKS origin) moves over
    /// `torso_x_range_m` at lateral position `torso_y_m`, torso height
    /// `torso_z_m`: looking at the point halfway up from the feet to the torso
    /// in the middle of the walk, from the front right (+x, -y), a little above;
    /// a robot taller than the thesis's (torso at ~0.25 m) from farther away.
    pub fn side_front(torso_x_range_m: (f64, f64), torso_y_m: f64, torso_z_m: f64) -> Camera {
        let x = (torso_x_range_m.0 + torso_x_range_m.1) / 2.0;
        let k = (torso_z_m / 0.25).max(1.0);
        let target = [x, torso_y_m, 0.25 * torso_z_m * k];
        Camera {
            position_m: [target[0] + 0.28 * k * k, target[1] - 0.36 * k * k, target[2] + 0.27 * k],
            look_target_m: target,
        }
    }
}

/// A blueprint and the view properties the SDK's builder cannot set.
#[derive(Debug)]
pub struct Layout {
    blueprint: Blueprint,
    /// (blueprint entity path, the property archetype's serialized components).
    properties: Vec<(EntityPath, Vec<SerializedComponentBatch>)>,
}

impl Layout {
    /// The view `view` with the properties `props` (e.g. [`ScalarAxis`]), as a container item.
    fn view(&mut self, view: impl Into<ContainerLike>, props: &[(&str, &dyn AsComponents)]) -> ContainerLike {
        let view = view.into();
        if let ContainerLike::View(v) = &view {
            for (name, archetype) in props {
                self.properties
                    .push((v.blueprint_path().join(&EntityPath::from(*name)), archetype.as_serialized_batches()));
            }
        }
        view
    }

    /// Writes the layout into `rec`'s file: the builder's blueprint messages,
    /// the properties in the same blueprint store, then the activation (active
    /// and default blueprint).
    pub fn send(&self, rec: &RecordingStream) -> Result<(), RecordError> {
        let err =
            |e: rerun::RecordingStreamError| RecordError::Log { entity: "blueprint".into(), message: e.to_string() };
        // The builder writes into a stream; a memory stream catches its messages.
        let (scratch, storage) = RecordingStreamBuilder::new(APPLICATION_ID).enabled(true).memory().map_err(err)?;
        self.blueprint.send(&scratch, BlueprintActivation { make_active: true, make_default: true }).map_err(err)?;
        let msgs = storage.take();
        let mut activation = None;
        let mut blueprint_msgs = Vec::new();
        for msg in msgs {
            match msg {
                LogMsg::BlueprintActivationCommand(_) => activation = Some(msg),
                _ if msg.store_id().is_blueprint() => blueprint_msgs.push(msg),
                _ => {} // the scratch recording's own store info
            }
        }
        let Some(activation) = activation else {
            return Err(RecordError::Log { entity: "blueprint".into(), message: "no blueprint activation".into() });
        };
        let store = activation.store_id().clone();

        // The properties, logged as the builder logs its own (timeline `blueprint` = 0).
        let (props, prop_storage) =
            RecordingStreamBuilder::new(APPLICATION_ID).enabled(true).blueprint().memory().map_err(err)?;
        props.set_time_sequence("blueprint", 0);
        for (entity, batches) in &self.properties {
            props.log_serialized_batches(entity.clone(), false, batches.iter().cloned()).map_err(err)?;
        }
        for mut msg in prop_storage.take() {
            if let LogMsg::ArrowMsg(..) = msg {
                msg.set_store_id(store.clone());
                blueprint_msgs.push(msg);
            }
        }
        for msg in blueprint_msgs {
            rec.record_msg(msg);
        }
        rec.record_msg(activation);
        Ok(())
    }
}

fn series(title: &str, origin: impl Into<EntityPath>) -> TimeSeriesView {
    TimeSeriesView::new(title).with_origin(origin)
}

/// A legend in the top-left corner (views with a few series).
fn legend() -> PlotLegend {
    PlotLegend::new().with_corner(Corner2D::LeftTop).with_visible(true)
}

/// No legend (the per-joint views: the colours are in the document's legend).
fn no_legend() -> PlotLegend {
    PlotLegend::new().with_visible(false)
}

/// The `stable_x` and `stable_y` views, one above the other, at [`STABILITY_RANGE`].
fn stability_views(layout: &mut Layout) -> ContainerLike {
    let axis = ScalarAxis::new().with_range(STABILITY_RANGE);
    let x = layout.view(
        series("stable_x: forward (|v| <= 1 inside)", paths::STABLE_X),
        &[("ScalarAxis", &axis), ("PlotLegend", &legend())],
    );
    let y = layout.view(
        series("stable_y: sideways (|v| <= 1 inside)", paths::STABLE_Y),
        &[("ScalarAxis", &axis), ("PlotLegend", &legend())],
    );
    ContainerLike::from(Vertical::new([x, y]))
}

/// One tab per `(series root, title)` and leg: `{root}/left`, `{root}/right`, titled "L …" / "R …".
fn per_leg_tabs(layout: &mut Layout, roots: &[(&str, &str)]) -> ContainerLike {
    let mut views = Vec::new();
    for (root, title) in roots {
        for (side, letter) in [("left", "L"), ("right", "R")] {
            views.push(
                layout.view(
                    series(&format!("{letter} {title}"), format!("{root}/{side}")),
                    &[("PlotLegend", &no_legend())],
                ),
            );
        }
    }
    ContainerLike::from(Tabs::new(views))
}

/// The left column (3D view, lanes, document and events) beside `right`.
fn finish(mut layout: Layout, camera: &Camera, lanes_title: &str, lanes_share: f32, right: ContainerLike) -> Layout {
    let eye = EyeControls3D::new()
        .with_kind(Eye3DKind::Orbital)
        .with_position(camera.position_m)
        .with_look_target(camera.look_target_m)
        .with_eye_up([0.0f32, 0.0, 1.0]);
    // The ground has its own 50 mm grid; the viewer's would double it.
    let grid = LineGrid3D::new().with_visible(false);
    let view3d = layout.view(
        Spatial3DView::new("robot (world, Z up)").with_origin(paths::WORLD),
        &[("EyeControls3D", &eye), ("LineGrid3D", &grid)],
    );
    let lanes = ContainerLike::from(StateTimelineView::new(lanes_title).with_origin(paths::LANES));
    let doc = ContainerLike::from(TextDocumentView::new("legend and scenario").with_origin(paths::SCENARIO_DOC));
    let events = ContainerLike::from(TextLogView::new("events").with_origin(paths::EVENTS));
    let left = Vertical::new([view3d, lanes, ContainerLike::from(Tabs::new([doc, events]))]).with_row_shares([
        0.82 - lanes_share,
        lanes_share,
        0.18,
    ]);
    layout.blueprint =
        Blueprint::new(Horizontal::new([ContainerLike::from(left), right]).with_column_shares([0.53f32, 0.47]))
            .with_time_panel(TimePanel::new().with_timeline(TIMELINE).with_state(PanelState::Collapsed))
            .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Hidden))
            .with_selection_panel(SelectionPanel::new().with_state(PanelState::Hidden));
    layout
}

fn empty() -> Layout {
    Layout { blueprint: Blueprint::auto(), properties: Vec::new() }
}

/// The layout of a plan recording: the 3D view, the support and stability
/// lanes, `stable_x`, `stable_y`, the margin and the joints per leg.
pub fn default_blueprint(camera: &Camera) -> Layout {
    let mut layout = empty();
    let stability = stability_views(&mut layout);
    let margin = layout.view(series("margin (mm)", paths::MARGIN_MM), &[("PlotLegend", &legend())]);
    let joints = per_leg_tabs(&mut layout, &[(paths::JOINTS_DEG, "joints (deg)")]);
    let right = Vertical::new([stability, margin, joints]).with_row_shares([0.4f32, 0.22, 0.38]);
    finish(layout, camera, "planned support and stability", 0.14, ContainerLike::from(right))
}

/// The layout of a simulation recording: the 3D view (simulated robot, plan
/// ghost, contacts), the four state lanes and the events, and the
/// predicted-vs-simulated series (stability; margin, torso attitude, slip and
/// foot loads; joints, tracking errors and torques per leg).
pub fn sim_blueprint(camera: &Camera) -> Layout {
    let mut layout = empty();
    let stability = stability_views(&mut layout);
    let few = |layout: &mut Layout, title: &str, origin: &str| {
        layout.view(series(title, origin), &[("PlotLegend", &legend())])
    };
    let body = ContainerLike::from(Tabs::new([
        few(&mut layout, "margin (mm)", paths::MARGIN_MM),
        few(&mut layout, "torso (deg)", paths::TORSO_DEG),
        few(&mut layout, "slip (mm)", paths::SLIP_MM),
        few(&mut layout, "foot load (N)", paths::NORMAL_FORCE_N),
        few(&mut layout, "ZMP (mm)", paths::ZMP_PLOTS),
    ]));
    let legs = per_leg_tabs(
        &mut layout,
        &[
            (paths::JOINTS_DEG, "joints (deg)"),
            (paths::TRACKING_ERROR_DEG, "error (deg)"),
            (paths::TORQUE_NM, "torque (Nm)"),
            (paths::SERVO_DEG, "servo goal / set point / angle (deg)"),
            (paths::CORRECTION_DEG, "controller correction (deg)"),
        ],
    );
    let right = Vertical::new([stability, body, legs]).with_row_shares([0.38f32, 0.27, 0.35]);
    finish(layout, camera, "plan and simulation states", 0.22, ContainerLike::from(right))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_camera_looks_at_the_feet_and_torso_from_the_front_right_and_above() {
        // The thesis walk: the torso moves 0..90 mm forward at about 230 mm height.
        let c = Camera::side_front((0.0, 0.09), 0.0, 0.23);
        let [tx, ty, tz] = c.look_target_m;
        let [px, py, pz] = c.position_m;
        assert!((0.0..=0.09).contains(&tx) && ty.abs() < 1e-12, "look target {:?} not over the walk", c.look_target_m);
        assert!(tz > 0.0 && tz < 0.23, "look target {tz} m high: not between the feet and the torso");
        assert!(px > tx && py < ty && pz > tz, "eye {:?} is not front-right and above", c.position_m);
        let d = ((px - tx).powi(2) + (py - ty).powi(2) + (pz - tz).powi(2)).sqrt();
        assert!((0.3..=1.0).contains(&d), "eye {d:.2} m away: the feet would not read at the default zoom");
    }

    #[test]
    fn the_stability_range_shows_the_band_with_room() {
        let [lo, hi] = STABILITY_RANGE;
        assert!(lo < -1.0 && hi > 1.0 && hi - lo <= 4.0, "{lo}..{hi}");
    }
}
