//! `sim.csv`: the time series of a run, one row per [`SimSample`], with the
//! unit in every column name.
//!
//! Fixed decimals (mm and N m to 1e-3 or 1e-4, deg to 1e-4, N to 1e-4), so the
//! file is byte-identical for identical runs and diffs stay readable; empty
//! fields for values that do not exist (no centre of pressure without load, no
//! stable_x when the chord through the COG misses the polygon, no margin
//! without a polygon). Booleans are `0`/`1`.

use std::io::Write;
use std::path::Path;

use crate::SimError;
use crate::simulate::{SimRun, SimSample};

fn mm(v: f64) -> String {
    format!("{:.3}", v * 1e3)
}

fn deg(v: f64) -> String {
    format!("{:.4}", v.to_degrees())
}

fn num(v: f64, decimals: usize) -> String {
    if v.is_finite() { format!("{v:.decimals$}") } else { String::new() }
}

fn opt(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.filter(|x| x.is_finite()).map(f).unwrap_or_default()
}

fn flag(b: bool) -> String {
    if b { "1" } else { "0" }.to_owned()
}

impl SimRun {
    /// The CSV header: every column, in order.
    pub fn csv_header(&self) -> Vec<String> {
        let mut h: Vec<String> =
            ["t_s", "phase", "support_planned", "contact_l", "contact_r", "support_match"].map(String::from).to_vec();
        for f in ["l", "r"] {
            for c in [
                "fn_{f}_n",
                "ft_{f}_n",
                "cop_{f}_x_mm",
                "cop_{f}_y_mm",
                "points_{f}",
                "patch_{f}_x_min_mm",
                "patch_{f}_x_max_mm",
                "patch_{f}_y_min_mm",
                "patch_{f}_y_max_mm",
                "slip_{f}_mm",
                "slip_path_{f}_mm",
                "slip_speed_{f}_mm_per_s",
                "tilt_{f}_deg",
                "foot_{f}_x_mm",
                "foot_{f}_y_mm",
                "foot_{f}_z_mm",
                "foot_{f}_yaw_deg",
            ] {
                h.push(c.replace("{f}", f));
            }
        }
        for c in [
            "cop_x_mm",
            "cop_y_mm",
            "torso_x_mm",
            "torso_y_mm",
            "torso_z_mm",
            "roll_deg",
            "pitch_deg",
            "yaw_deg",
            "tilt_deg",
            "cog_x_mm",
            "cog_y_mm",
            "cog_pred_x_mm",
            "cog_pred_y_mm",
            "cog_error_mm",
            "cop_offset_mm",
            "stable",
            "stable_x",
            "stable_y",
            "margin_mm",
            "stable_pred",
            "stable_x_pred",
            "stable_y_pred",
            "margin_pred_mm",
        ] {
            h.push(c.to_owned());
        }
        for name in &self.joint_names {
            h.push(format!("target_{name}_deg"));
            h.push(format!("err_{name}_deg"));
            h.push(format!("tau_{name}_nm"));
        }
        // The servo's side of the same joints: goal received, internal set point,
        // actual angle, drive at its limit (0/1).
        for name in &self.joint_names {
            h.push(format!("goal_{name}_deg"));
            h.push(format!("setpoint_{name}_deg"));
            h.push(format!("q_{name}_deg"));
            h.push(format!("sat_{name}"));
        }
        // The controller's last period (empty without sensors): the sole force
        // sensors (foot frame), the IMU (torso frame), its tilt estimate, each
        // servo's read-back and the correction to the plan's goal.
        for f in ["l", "r"] {
            h.push(format!("sensed_fz_{f}_n"));
            h.push(format!("sensed_mx_{f}_nm"));
            h.push(format!("sensed_my_{f}_nm"));
        }
        for c in ["gyro_x_deg_s", "gyro_y_deg_s", "gyro_z_deg_s", "accel_x_m_s2", "accel_y_m_s2", "accel_z_m_s2"] {
            h.push(c.to_owned());
        }
        h.push("est_roll_deg".into());
        h.push("est_pitch_deg".into());
        for name in &self.joint_names {
            h.push(format!("present_{name}_deg"));
            h.push(format!("load_{name}_units"));
            h.push(format!("corr_{name}_deg"));
        }
        h
    }

    fn csv_row(s: &SimSample) -> Vec<String> {
        let mut r = vec![
            num(s.t_s, 4),
            s.phase.as_str().to_owned(),
            s.support_planned.as_str().to_owned(),
            flag(s.feet[0].contact),
            flag(s.feet[1].contact),
            flag(
                s.support_planned.left_down() == s.feet[0].contact
                    && s.support_planned.right_down() == s.feet[1].contact,
            ),
        ];
        for f in &s.feet {
            r.push(num(f.normal_force_n, 4));
            r.push(num(f.tangential_force_n, 4));
            r.push(opt(f.cop_in_world.map(|p| p.x), mm));
            r.push(opt(f.cop_in_world.map(|p| p.y), mm));
            r.push(f.contact_points_in_world.len().to_string());
            // The contact patch: the extent of the contact points in the foot frame
            // (x forward, y left, origin at the force-sensor point); a patch
            // shrunk to one edge is the sole tipping about it.
            let in_foot: Vec<_> =
                f.contact_points_in_world.iter().map(|p| f.world_from_foot.inverse_transform_point(p)).collect();
            let extent = |get: fn(&nalgebra::Point3<f64>) -> f64, max: bool| {
                in_foot.iter().map(get).reduce(if max { f64::max } else { f64::min })
            };
            r.push(opt(extent(|p| p.x, false), mm));
            r.push(opt(extent(|p| p.x, true), mm));
            r.push(opt(extent(|p| p.y, false), mm));
            r.push(opt(extent(|p| p.y, true), mm));
            r.push(mm(f.slip_m));
            r.push(mm(f.slip_path_m));
            r.push(mm(f.slip_speed_peak_m_per_s));
            r.push(deg(f.tilt_rad));
            let p = f.world_from_foot.translation.vector;
            r.push(mm(p.x));
            r.push(mm(p.y));
            r.push(mm(p.z));
            r.push(deg(biped_model::rpy_from_rotation(&f.world_from_foot.rotation.to_rotation_matrix()).2));
        }
        let cog_error = (s.cog_in_world - s.predicted_cog_in_world).norm();
        r.extend([
            opt(s.cop_in_world.map(|p| p.x), mm),
            opt(s.cop_in_world.map(|p| p.y), mm),
            mm(s.torso_in_world.x),
            mm(s.torso_in_world.y),
            mm(s.torso_in_world.z),
            deg(s.torso_rpy_rad[0]),
            deg(s.torso_rpy_rad[1]),
            deg(s.torso_rpy_rad[2]),
            deg(s.torso_tilt_rad),
            mm(s.cog_in_world.x),
            mm(s.cog_in_world.y),
            mm(s.predicted_cog_in_world.x),
            mm(s.predicted_cog_in_world.y),
            mm(cog_error),
            opt(s.cop_in_world.map(|p| (p.xy() - s.predicted_cog_in_world).norm()), mm),
            flag(s.stability.stable),
            opt(s.stability.stable_x, |v| num(v, 4)),
            opt(s.stability.stable_y, |v| num(v, 4)),
            opt(Some(s.stability.margin_m), mm),
            flag(s.predicted_stability.stable),
            opt(s.predicted_stability.stable_x, |v| num(v, 4)),
            opt(s.predicted_stability.stable_y, |v| num(v, 4)),
            opt(Some(s.predicted_stability.margin_m), mm),
        ]);
        for i in 0..12 {
            r.push(deg(s.q_target_rad[i]));
            r.push(deg(s.q_target_rad[i] - s.q_rad[i]));
            r.push(num(s.torque_nm[i], 4));
        }
        for i in 0..12 {
            r.push(deg(s.q_goal_rad[i]));
            r.push(deg(s.q_set_point_rad[i]));
            r.push(deg(s.q_rad[i]));
            r.push(flag(s.servo_saturated[i]));
        }
        match s.control.as_deref() {
            None => r.extend(std::iter::repeat_n(String::new(), 6 + 6 + 2 + 3 * 12)),
            Some(c) => {
                for f in &c.sensors.feet {
                    r.extend([num(f.force_n, 4), num(f.moment_x_nm, 5), num(f.moment_y_nm, 5)]);
                }
                r.extend(c.sensors.gyro_rad_per_s.map(deg));
                r.extend(c.sensors.accel_m_per_s2.map(|v| num(v, 4)));
                r.push(opt(c.estimate.tilt_roll_rad, deg));
                r.push(opt(c.estimate.tilt_pitch_rad, deg));
                for i in 0..12 {
                    let sv = &c.sensors.servos[i];
                    r.push(deg(crate::servo::stream::joint_from_units(i, f64::from(sv.position))));
                    r.push(format!("{}", crate::sensors::decode_signed(sv.load)));
                    r.push(deg(c.correction_rad[i]));
                }
            }
        }
        r
    }

    /// Writes the CSV to any writer.
    pub fn write_csv_to(&self, out: impl Write) -> Result<(), csv::Error> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(self.csv_header())?;
        for s in &self.samples {
            w.write_record(Self::csv_row(s))?;
        }
        w.flush()?;
        Ok(())
    }

    /// The CSV as bytes.
    pub fn csv_bytes(&self) -> Vec<u8> {
        let mut out = Vec::new();
        self.write_csv_to(&mut out).expect("writing to memory does not fail");
        out
    }

    /// Writes `sim.csv` (or any path).
    pub fn write_csv(&self, path: impl AsRef<Path>) -> Result<(), SimError> {
        let path = path.as_ref();
        let io = |message: String| SimError::Io { path: path.display().to_string(), message };
        let file = std::fs::File::create(path).map_err(|e| io(e.to_string()))?;
        self.write_csv_to(std::io::BufWriter::new(file)).map_err(|e| io(e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use crate::{Protocol, SimConfig, simulate};
    use biped_gait::{GaitParams, PlanConfig, plan};
    use biped_model::Robot;
    use std::collections::HashSet;

    #[test]
    fn every_row_has_every_column_and_every_name_its_unit() {
        let robot = Robot::thesis();
        let cfg = PlanConfig { params: GaitParams { steps: 1, ..GaitParams::thesis() }, ..PlanConfig::thesis() };
        let p = plan(&robot, &cfg).unwrap();
        let run = simulate(
            &robot,
            &p,
            &SimConfig {
                protocol: Protocol { settle_s: 0.1, hold_s: 0.04, ..Protocol::default() },
                ..SimConfig::ideal()
            },
        )
        .unwrap();
        let header = run.csv_header();
        assert_eq!(header.len(), header.iter().collect::<HashSet<_>>().len(), "duplicate column names");
        for name in &header {
            let unitless = ["t_s", "phase", "support_planned", "support_match", "stable", "stable_pred"];
            let ok = unitless.contains(&name.as_str())
                || name.starts_with("contact_")
                || name.starts_with("sat_")
                || name.starts_with("points_")
                || name.starts_with("stable_")
                || ["_mm", "_n", "_deg", "_nm", "_mm_per_s", "_s", "_m_s2", "_units"].iter().any(|u| name.ends_with(u));
            assert!(ok, "column {name} has no unit in its name");
        }
        let text = String::from_utf8(run.csv_bytes()).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap().split(',').count(), header.len());
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), run.samples.len());
        assert!(rows.iter().all(|r| r.split(',').count() == header.len()));
        // Settle samples first, at negative walk times.
        assert!(rows[0].starts_with("-0.1000,settle,both,"), "{}", rows[0]);
        // The ideal servo has no command period, so no sensors: the controller's columns are empty.
        let fz = header.iter().position(|h| h == "sensed_fz_l_n").unwrap();
        assert!(rows.iter().all(|r| r.split(',').nth(fz) == Some("")));
        // The DX-117 reads its sensors every period from the walk's start: filled
        // after t = 0 (the state at t = 0 is the one the first period reads).
        let dx = simulate(
            &robot,
            &p,
            &SimConfig {
                protocol: Protocol { settle_s: 0.1, hold_s: 0.04, ..Protocol::default() },
                ..SimConfig::default()
            },
        )
        .unwrap();
        let text = String::from_utf8(dx.csv_bytes()).unwrap();
        for row in text.lines().skip(1) {
            let cells: Vec<&str> = row.split(',').collect();
            let walking = cells[0].parse::<f64>().unwrap() > 0.0;
            assert_eq!(!cells[fz].is_empty(), walking, "t = {}: sensed_fz_l_n = `{}`", cells[0], cells[fz]);
        }
    }
}
