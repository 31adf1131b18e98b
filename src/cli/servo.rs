//! `biped servo`: the characteristic of one DX-117 configuration, without
//! physics — drive and torque against position error, torque against speed at
//! full drive — so a robot's owner can pick control-table settings before
//! flashing them.

use anyhow::Result;
use biped::report::plots::{pe, register_font};
use biped::scenario::servo::{ServoParamsToml, ServoToml};
use biped_sim::servo::{Dx117, POSITION_UNIT_RAD};
use plotters::prelude::*;
use serde_json::json;
use std::path::PathBuf;
use std::process::ExitCode;

/// Flags of `biped servo`.
#[derive(clap::Args, Debug, Clone)]
pub struct ServoCmd {
    /// Compliance slope register, both directions (1..=254; bins 2, 4, ..., 128) [factory: 32].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub slope: Option<i64>,
    /// CW compliance slope register (errors < 0).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub cw_slope: Option<i64>,
    /// CCW compliance slope register (errors > 0).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub ccw_slope: Option<i64>,
    /// Compliance margin, both directions, position units (0..=254) [factory: 1].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub margin: Option<i64>,
    /// Punch (0..=1023) [factory: 32].
    #[arg(long, value_name = "P", allow_hyphen_values = true)]
    pub punch: Option<i64>,
    /// Torque limit (0..=1023) [factory: 1023].
    #[arg(long, value_name = "L", allow_hyphen_values = true)]
    pub torque_limit: Option<i64>,
    /// Supply voltage, V [default: 14.8].
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub supply_v: Option<f64>,
    /// Evaluate one point: the position error, deg (goal minus present, as the servo sees it).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub error_deg: Option<f64>,
    /// ... at this motor speed, rad/s [default: 0].
    #[arg(long, value_name = "W", allow_hyphen_values = true)]
    pub speed_rad_s: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the curves as a PNG here.
    #[arg(long, value_name = "FILE", default_value = "out/servo.png")]
    pub png: PathBuf,
    /// Do not write the PNG.
    #[arg(long)]
    pub no_plot: bool,
}

impl ServoCmd {
    fn servo(&self) -> Result<Dx117> {
        let table = ServoToml {
            model: Some("dx117".into()),
            all: ServoParamsToml {
                supply_v: self.supply_v,
                compliance_slope: self.slope,
                cw_compliance_slope: self.cw_slope,
                ccw_compliance_slope: self.ccw_slope,
                compliance_margin: self.margin,
                punch: self.punch,
                torque_limit: self.torque_limit,
                ..Default::default()
            },
            ..Default::default()
        };
        let spec = table.resolve("command line", None)?;
        match spec.model {
            biped_sim::ServoModel::Dx117 { servos, .. } => Ok(servos[0]),
            biped_sim::ServoModel::Ideal(_) => unreachable!("model = dx117 above"),
        }
    }
}

/// `biped servo`.
pub fn servo(cmd: &ServoCmd) -> Result<ExitCode> {
    let s = cmd.servo()?;
    if let Some(e) = cmd.speed_rad_s.filter(|w| !w.is_finite()) {
        anyhow::bail!("--speed-rad-s {e}: expected a finite speed");
    }
    let speed = cmd.speed_rad_s.unwrap_or(0.0);
    let c = &s.control;
    let summary = json!({
        "supply_v": s.supply_v,
        "stall_torque_nm": s.stall_torque_nm(),
        "no_load_speed_rad_s": s.no_load_speed_rad_s(),
        "back_emf_nm_s_per_rad": s.back_emf_nm_s_per_rad(),
        "cw_slope_bin": biped_sim::servo::slope_bin(c.cw_slope),
        "ccw_slope_bin": biped_sim::servo::slope_bin(c.ccw_slope),
        "cw_margin": c.cw_margin,
        "ccw_margin": c.ccw_margin,
        "punch": c.punch,
        "torque_limit": c.torque_limit,
        // The ramp's stiffness: tau_s (L - P) / (S unit), N m/rad.
        "ccw_stiffness_nm_per_rad": s.stall_torque_nm() * (s.limit_fraction() - s.punch_fraction())
            / (f64::from(biped_sim::servo::slope_bin(c.ccw_slope)) * POSITION_UNIT_RAD),
        "full_drive_error_deg": (f64::from(c.ccw_margin) + f64::from(biped_sim::servo::slope_bin(c.ccw_slope))) * POSITION_UNIT_RAD.to_degrees(),
    });
    if let Some(e_deg) = cmd.error_deg {
        if !e_deg.is_finite() {
            anyhow::bail!("--error-deg {e_deg}: expected a finite angle");
        }
        let e_units = e_deg.to_radians() / POSITION_UNIT_RAD;
        let drive = s.drive(e_units);
        let torque = s.motor_torque_nm(drive, speed);
        let point = json!({"error_deg": e_deg, "speed_rad_s": speed, "drive": drive, "torque_nm": torque});
        if cmd.json {
            println!("{}", serde_json::to_string_pretty(&point)?);
        } else {
            println!("error {e_deg} deg at {speed} rad/s: drive {drive:.4}, torque {torque:.4} N m");
        }
    } else if cmd.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        println!(
            "DX-117 at {} V: stall torque {:.3} N m, no-load speed {:.3} rad/s, back-EMF {:.3} N m s/rad",
            s.supply_v,
            s.stall_torque_nm(),
            s.no_load_speed_rad_s(),
            s.back_emf_nm_s_per_rad()
        );
        println!(
            "  slope {} (bin {}) / {} (bin {}), margin {} / {} units, punch {}, limit {}: full drive at {:.3} deg, ramp {:.1} N m/rad",
            c.cw_slope,
            summary["cw_slope_bin"],
            c.ccw_slope,
            summary["ccw_slope_bin"],
            c.cw_margin,
            c.ccw_margin,
            c.punch,
            c.torque_limit,
            summary["full_drive_error_deg"].as_f64().unwrap_or_default(),
            summary["ccw_stiffness_nm_per_rad"].as_f64().unwrap_or_default()
        );
    }
    if !cmd.no_plot {
        if let Some(dir) = cmd.png.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("cannot create {}: {e}", dir.display()))?;
        }
        plot(&s, &cmd.png)?;
        if !cmd.json {
            println!("  curves: {}", cmd.png.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn plot(s: &Dx117, path: &std::path::Path) -> Result<()> {
    register_font();
    let root = BitMapBackend::new(path, (1200, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let (left, right) = root.split_horizontally(600);
    let max_err_deg = ((f64::from(s.control.ccw_margin.max(s.control.cw_margin))
        + f64::from(biped_sim::servo::slope_bin(s.control.ccw_slope.min(s.control.cw_slope)).max(4)) * 1.5)
        * POSITION_UNIT_RAD.to_degrees())
    .max(1.0);
    let tau_s = s.stall_torque_nm();
    let mut chart = ChartBuilder::on(&left)
        .caption(format!("torque at rest vs position error ({} V)", s.supply_v), ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(-max_err_deg..max_err_deg, -1.1 * tau_s..1.1 * tau_s)
        .map_err(pe)?;
    chart.configure_mesh().x_desc("goal - present (deg)").y_desc("torque (N m)").draw().map_err(pe)?;
    let n = 2000;
    let pts: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let e_deg = -max_err_deg + 2.0 * max_err_deg * i as f64 / n as f64;
            let units = s.sensed_units(512.0 + e_deg.to_radians() / POSITION_UNIT_RAD) - 512.0;
            (e_deg, tau_s * s.drive(units))
        })
        .collect();
    chart
        .draw_series(LineSeries::new(pts, BLUE.stroke_width(2)))
        .map_err(pe)?
        .label("quantised error (0.293 deg steps)")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLUE));
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(pe)?;
    let w_max = s.no_load_speed_rad_s() * 1.05;
    let mut chart = ChartBuilder::on(&right)
        .caption("torque vs speed at full drive", ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..w_max, 0.0..1.1 * tau_s)
        .map_err(pe)?;
    chart.configure_mesh().x_desc("motor speed (rad/s)").y_desc("torque (N m)").draw().map_err(pe)?;
    let line: Vec<(f64, f64)> = (0..=100).map(|i| w_max * i as f64 / 100.0).map(|w| (w, s.envelope_nm(w))).collect();
    chart
        .draw_series(LineSeries::new(line, RED.stroke_width(2)))
        .map_err(pe)?
        .label(format!("stall {:.2} N m, no load {:.2} rad/s (x limit)", tau_s, s.no_load_speed_rad_s()))
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED));
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(pe)?;
    root.present().map_err(pe)?;
    Ok(())
}
