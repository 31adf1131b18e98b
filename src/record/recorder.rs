//! [`Recorder`]: one `.rrd` file, its timeline, and the non-spatial entities
//! (series, state lanes, events, documents). The 3D layers are in `scene.rs`
//! and `robot.rs`, as more `impl Recorder` blocks.

use super::blueprint::Layout;
use super::paths::{self, Lane};
use super::{APPLICATION_ID, Layer, RecordError, TIMELINE};
use nalgebra::{Isometry3, Point3};
use rerun::{
    EntityPath, RecordingStream, Scalars, SeriesLines, StateChange, StateConfiguration, TextDocument, TextLog,
};
use std::path::{Path, PathBuf};

/// How important an event is (a `TextLog` level).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventLevel {
    /// Something that happens as planned (a support change).
    Info,
    /// Something that is wrong (a violation, a fall).
    Warn,
    /// A failure (the simulation blew up).
    Error,
}

impl EventLevel {
    fn as_str(self) -> &'static str {
        match self {
            EventLevel::Info => rerun::components::TextLogLevel::INFO,
            EventLevel::Warn => rerun::components::TextLogLevel::WARN,
            EventLevel::Error => rerun::components::TextLogLevel::ERROR,
        }
    }
}

/// How the SDK groups logged rows into chunks: no time-based flush (Rerun's
/// default ticks every 200 ms, which makes the chunking depend on the machine's
/// speed), one flush per 8 MiB of pending data and at [`Recorder::finish`].
/// Fewer, larger chunks: a third of the file size and half the logging time
/// of the default on a simulated walk.
const BATCHER: rerun::log::ChunkBatcherConfig = rerun::log::ChunkBatcherConfig {
    flush_tick: std::time::Duration::MAX,
    flush_num_bytes: 8 * 1024 * 1024,
    ..rerun::log::ChunkBatcherConfig::DEFAULT
};

/// Writes one `.rrd` file; the methods log this project's entities (see [`paths`]).
///
/// Create it with [`Recorder::create`], set the time with [`Recorder::set_time_s`]
/// before logging time-varying values, and end with [`Recorder::finish`], which
/// writes the file's footer (a file whose recorder was dropped without `finish`
/// is finished on drop too, but errors are then lost).
pub struct Recorder {
    rec: RecordingStream,
    path: PathBuf,
    /// Whether the COG ring's geometry is logged, per layer (plan, sim).
    pub(super) rings_drawn: std::cell::Cell<[bool; 2]>,
}

pub(super) fn f3(p: &Point3<f64>) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}

pub(super) fn quat_xyzw(iso: &Isometry3<f64>) -> rerun::Quaternion {
    let q = iso.rotation.quaternion();
    rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32])
}

impl Recorder {
    /// Creates `path` (overwriting it) and writes the header, the recording's
    /// name and the layout (e.g. [`super::default_blueprint`]). Headless: no
    /// viewer is started. Recording is forced on (the `RERUN=off` environment
    /// variable does not silently produce an empty file).
    pub fn create(path: &Path, recording_name: &str, layout: &Layout) -> Result<Recorder, RecordError> {
        let rec = rerun::RecordingStreamBuilder::new(APPLICATION_ID)
            .enabled(true)
            .recording_name(recording_name)
            .batcher_config(BATCHER)
            .save(path)
            .map_err(|e| RecordError::Create { path: path.display().to_string(), message: e.to_string() })?;
        // Wall-clock time would make every file different and says nothing about the walk.
        rec.set_log_time_enabled(false);
        layout.send(&rec)?;
        Ok(Recorder { rec, path: path.to_path_buf(), rings_drawn: std::cell::Cell::new([false; 2]) })
    }

    /// The underlying stream, for anything this type does not cover.
    pub fn stream(&self) -> &RecordingStream {
        &self.rec
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Sets the current time on the [`TIMELINE`] (`sim_time`), s; negative
    /// times (the settle before a simulated walk) included, rounded to the
    /// nanosecond. (`RecordingStream::set_duration_secs` goes through
    /// `std::time::Duration` and silently drops a negative time: the rows would
    /// land on no timeline.)
    pub fn set_time_s(&self, t_s: f64) {
        let nanos = (t_s * 1e9).round();
        // Durations beyond +-292 years do not exist here; saturate like Rerun's own columns.
        let nanos = nanos.clamp(-9.2e18, 9.2e18) as i64;
        self.rec.set_time(TIMELINE, rerun::TimeCell::from_duration_nanos(nanos));
    }

    pub(super) fn log(
        &self,
        entity: impl Into<EntityPath>,
        what: &impl rerun::AsComponents,
    ) -> Result<(), RecordError> {
        let entity = entity.into();
        self.rec
            .log(entity.clone(), what)
            .map_err(|e| RecordError::Log { entity: entity.to_string(), message: e.to_string() })
    }

    pub(super) fn log_static(
        &self,
        entity: impl Into<EntityPath>,
        what: &impl rerun::AsComponents,
    ) -> Result<(), RecordError> {
        let entity = entity.into();
        self.rec
            .log_static(entity.clone(), what)
            .map_err(|e| RecordError::Log { entity: entity.to_string(), message: e.to_string() })
    }

    /// Names and colours a series (static `SeriesLines` on its path): the legend entry.
    pub fn style_series(&self, entity: impl Into<EntityPath>, name: &str, colour: [u8; 4]) -> Result<(), RecordError> {
        self.log_static(entity, &SeriesLines::new().with_names([name]).with_colors([colour]).with_widths([1.5f32]))
    }

    /// One scalar at the current time. Non-finite values are skipped (a gap in the plot).
    pub fn log_scalar(&self, entity: impl Into<EntityPath>, value: f64) -> Result<(), RecordError> {
        if value.is_finite() { self.log(entity, &Scalars::single(value)) } else { Ok(()) }
    }

    /// The ±1 lines of the `stable_x` and `stable_y` views (the polygon's
    /// edge), from `t0_s` to `t1_s`, in [`super::EDGE_LINE`] grey.
    pub fn log_stability_edges(&self, t0_s: f64, t1_s: f64) -> Result<(), RecordError> {
        for axis in ["stable_x", "stable_y"] {
            let entity = paths::stability_edge(axis);
            self.log_static(
                entity.clone(),
                &SeriesLines::new()
                    .with_names(["polygon edge (±1)", "polygon edge (±1)"])
                    .with_colors([super::EDGE_LINE, super::EDGE_LINE])
                    .with_widths([1.0f32, 1.0]),
            )?;
            for t in [t0_s, t1_s] {
                self.set_time_s(t);
                self.log(entity.clone(), &Scalars::new([1.0, -1.0]))?;
            }
        }
        Ok(())
    }

    /// Declares a state lane's values and colours (static `StateConfiguration`).
    pub fn style_lane(&self, lane: Lane, values: &[(&str, [u8; 4])]) -> Result<(), RecordError> {
        self.log_static(
            paths::lane(lane),
            &StateConfiguration::new()
                .with_values(values.iter().map(|(v, _)| *v))
                .with_labels(values.iter().map(|(v, _)| *v))
                .with_colors(values.iter().map(|(_, c)| rerun::Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3]))),
        )
    }

    /// A state lane changes to `state` at the current time (`StateChange`).
    pub fn log_state(&self, lane: Lane, state: &str) -> Result<(), RecordError> {
        self.log(paths::lane(lane), &StateChange::single(state))
    }

    /// An event at the current time on `events/{layer}` (a `TextLog` line).
    pub fn mark_event(&self, layer: Layer, level: EventLevel, text: &str) -> Result<(), RecordError> {
        self.log(paths::events(layer), &TextLog::new(text).with_level(level.as_str()))
    }

    /// A static markdown document (e.g. the scenario) at `entity`.
    pub fn log_markdown(&self, entity: impl Into<EntityPath>, markdown: &str) -> Result<(), RecordError> {
        self.log_static(entity, &TextDocument::from_markdown(markdown))
    }

    /// Flushes everything and closes the file (writes its footer). Returns the file size in bytes.
    pub fn finish(self) -> Result<u64, RecordError> {
        let Recorder { rec, path, .. } = self;
        let err = |message: String| RecordError::Finish { path: path.display().to_string(), message };
        rec.flush_blocking().map_err(|e| err(e.to_string()))?;
        // Dropping the last handle joins the writer thread, which writes the footer.
        drop(rec);
        std::fs::metadata(&path).map(|m| m.len()).map_err(|e| err(e.to_string()))
    }
}
