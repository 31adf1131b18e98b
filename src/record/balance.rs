//! The dynamic prediction beside the static one ([`biped_gait::zmp`],
//! [`biped_sim::balance`]): the planned ZMP and its path, the capture point,
//! the static-to-dynamic gap, the ZMP error and the capture margin as series,
//! and the balance-lost event; one layer, logged once per simulation recording
//! after its samples ([`Recorder::log_balance`]).

use super::paths;
use super::{CAPTURE_POINT_COLOUR, EventLevel, Layer, MARKING_LIFT_M, RecordError, Recorder, SIMULATED, ZMP_COLOUR};
use biped_gait::Plan;
use biped_model::Robot;
use biped_sim::SimRun;
use rerun::{LineStrips3D, Points3D};

/// Radius of the planned ZMP and the capture point markers, m.
pub const BALANCE_MARKER_RADIUS_M: f32 = 0.006;

impl Recorder {
    /// The balance layer of a simulated run, at every sample's time: the
    /// planned ZMP (orange) and its path on the ground picture, the capture
    /// point `c + c'/omega` (purple), the series of the planned |zmp - cog|,
    /// |CoP - planned ZMP| and the capture margin, and the balance-lost event.
    /// A run without a planned ZMP (no interpolation) gets the capture point and
    /// its margin only. `zmp`: the plan's ZMP ([`biped_gait::planned_zmp`]).
    pub fn log_balance(
        &self,
        robot: &Robot,
        plan: &Plan,
        zmp: Option<&[biped_gait::ZmpSample]>,
        run: &SimRun,
    ) -> Result<(), RecordError> {
        use biped_sim::balance::{BalanceConfig, balance_rows, balance_samples};
        let samples = balance_samples(robot, plan, zmp, &run.samples);
        let rows = balance_rows(&samples, &BalanceConfig::default());
        let (gap, error, margin) = (paths::ZMP_GAP_MM, paths::ZMP_ERROR_MM, paths::CAPTURE_MARGIN_MM);
        self.style_series(gap, "|zmp - cog| planned (mm)", ZMP_COLOUR)?;
        self.style_series(error, "|CoP - planned ZMP| simulated (mm)", SIMULATED)?;
        self.style_series(margin, "capture point margin (mm)", CAPTURE_POINT_COLOUR)?;
        let lift = |p: nalgebra::Point2<f64>| [p.x as f32, p.y as f32, MARKING_LIFT_M as f32];
        let mut path = Vec::new();
        for ((s, b), r) in run.samples.iter().zip(&samples).zip(&rows) {
            self.set_time_s(s.t_s);
            if let Some(z) = b.planned_zmp_in_world {
                path.push(lift(z));
                self.log(
                    paths::ZMP,
                    &Points3D::new([lift(z)])
                        .with_colors([ZMP_COLOUR])
                        .with_radii([BALANCE_MARKER_RADIUS_M])
                        .with_labels(["planned ZMP"])
                        .with_show_labels(false),
                )?;
                let i = plan.samples.partition_point(|p| p.t_s <= s.t_s + 1e-9).max(1) - 1;
                if let Some(zs) = zmp.and_then(|z| z.get(i)) {
                    self.log_scalar(gap, zs.gap_m * 1e3)?;
                }
            }
            if r.capture_point_in_world.x.is_finite() {
                self.log(
                    paths::CAPTURE_POINT,
                    &Points3D::new([lift(r.capture_point_in_world)])
                        .with_colors([CAPTURE_POINT_COLOUR])
                        .with_radii([BALANCE_MARKER_RADIUS_M])
                        .with_labels(["capture point"])
                        .with_show_labels(false),
                )?;
            }
            if let Some(e) = r.zmp_error_m {
                self.log_scalar(error, e * 1e3)?;
            }
            self.log_scalar(margin, r.capture_margin_m * 1e3)?;
        }
        if !path.is_empty() {
            self.log_static(
                paths::ZMP_PATH,
                &LineStrips3D::new([path]).with_colors([ZMP_COLOUR]).with_radii([0.0008f32]),
            )?;
        }
        if let Some(t) = run.report.balance.balance_lost_s {
            self.set_time_s(t);
            let text = format!(
                "t = {t:.3} s: balance lost: the capture point outside the feet's polygon and the CoP at its edge for 100 ms"
            );
            self.mark_event(Layer::Sim, EventLevel::Warn, &text)?;
        }
        Ok(())
    }
}
