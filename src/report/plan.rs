//! What `biped plan` writes: `plan.csv`, `plan.json`, the plots and the servo export.
//! Millimetres and degrees appear here only, in column and key names that say so.

use crate::scenario::Scenario;
use anyhow::{Context, Result, bail};
use biped_gait::{Plan, Support, Violation, ViolationKind, ZmpSample, static_stability, zmp_stable};
use biped_model::{Robot, Side};
use serde_json::{Value, json};
use std::path::Path;

const MM: f64 = 1e3;

fn opt(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

fn b01(b: bool) -> &'static str {
    if b { "1" } else { "0" }
}

/// The column names of `plan.csv`, in order.
pub fn csv_header() -> Vec<String> {
    let mut h: Vec<String> = vec!["t_s".into(), "support".into()];
    for p in ["l", "r"] {
        for a in ["x", "y", "z"] {
            h.push(format!("{p}_{a}_mm"));
        }
    }
    for p in ["l", "r"] {
        for k in 1..=6 {
            h.push(format!("{p}_q{k}_rad"));
        }
    }
    for p in ["l", "r"] {
        for k in 1..=6 {
            h.push(format!("{p}_qd{k}_rad_s"));
        }
    }
    for c in [
        "cog_x_mm",
        "cog_y_mm",
        "stable",
        "stable_x",
        "stable_y",
        "margin_mm",
        "ik_ok_l",
        "ik_ok_r",
        "limits_ok_l",
        "limits_ok_r",
        "com_z_mm",
        "ik_iter_l",
        "ik_iter_r",
        "zmp_x_mm",
        "zmp_y_mm",
        "zmp_margin_mm",
        "cart_table_x_mm",
        "cart_table_y_mm",
        "cart_table_margin_mm",
        "zmp_cog_gap_mm",
    ] {
        h.push(c.into());
    }
    h
}

/// Writes `plan.csv`: one row per sample. Foot targets are each in their own BBKS,
/// the COG, the planned ZMP and its cart-table estimate in UKKS; empty cells where
/// a value does not exist (stable_x when the axis line misses the polygon,
/// velocities and the ZMP without interpolation).
pub fn write_csv(plan: &Plan, zmp: Option<&[ZmpSample]>, path: &Path) -> Result<()> {
    let mut w = csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    w.write_record(csv_header())?;
    let mm = |v: f64| if v.is_finite() { (v * MM).to_string() } else { String::new() };
    for (i, s) in plan.samples.iter().enumerate() {
        let mut r: Vec<String> = vec![s.t_s.to_string(), s.support.to_string()];
        for l in &s.legs {
            r.extend(l.target_in_bbks.iter().map(|v| (v * MM).to_string()));
        }
        for l in &s.legs {
            r.extend(l.q.iter().map(|v| v.to_string()));
        }
        for l in &s.legs {
            match l.qd {
                Some(qd) => r.extend(qd.iter().map(|v| v.to_string())),
                None => r.extend(std::iter::repeat_n(String::new(), 6)),
            }
        }
        let cog = s.cog_in_ukks();
        r.push((cog.x * MM).to_string());
        r.push((cog.y * MM).to_string());
        r.push(b01(s.stability.stable).into());
        r.push(opt(s.stability.stable_x));
        r.push(opt(s.stability.stable_y));
        r.push((s.stability.margin_m * MM).to_string());
        r.push(b01(s.legs[0].ik_ok).into());
        r.push(b01(s.legs[1].ik_ok).into());
        r.push(b01(s.legs[0].limits_ok).into());
        r.push(b01(s.legs[1].limits_ok).into());
        r.push((s.com_in_ukks.z * MM).to_string());
        r.push(s.legs[0].ik_iterations.to_string());
        r.push(s.legs[1].ik_iterations.to_string());
        match zmp.and_then(|z| z.get(i)) {
            Some(z) => {
                for v in [
                    z.zmp_in_ukks.x,
                    z.zmp_in_ukks.y,
                    z.margin_m,
                    z.cart_table_in_ukks.x,
                    z.cart_table_in_ukks.y,
                    static_stability(&s.polygon_in_ukks, z.cart_table_in_ukks).margin_m,
                    z.gap_m,
                ] {
                    r.push(mm(v));
                }
            }
            None => r.extend(std::iter::repeat_n(String::new(), 7)),
        }
        w.write_record(&r)?;
    }
    w.flush()?;
    Ok(())
}

/// Consecutive samples with the same violation, merged: what a person reads.
#[derive(Debug, Clone)]
pub struct ViolationInterval {
    /// `ik`, `joint_range` or `statically_unstable`.
    pub kind: &'static str,
    /// The leg, if any.
    pub leg: Option<Side>,
    /// The joint, for range violations.
    pub joint: Option<String>,
    /// First and last sample time, s.
    pub t_start_s: f64,
    /// Last sample time, s.
    pub t_end_s: f64,
    /// Number of samples.
    pub samples: usize,
    /// The worst value: deg past the range for joints, the most negative margin in mm.
    pub worst: Option<f64>,
    /// Detail (the IK reason, the joint range).
    pub detail: String,
    last_index: usize,
}

fn kind_key(v: &Violation) -> (&'static str, Option<String>) {
    match &v.kind {
        ViolationKind::Ik { .. } => ("ik", None),
        ViolationKind::JointRange { joint, .. } => ("joint_range", Some(joint.clone())),
        ViolationKind::StaticallyUnstable { .. } => ("statically_unstable", None),
    }
}

/// Merges per-sample violations into intervals of consecutive samples.
pub fn violation_intervals(plan: &Plan) -> Vec<ViolationInterval> {
    let mut out: Vec<ViolationInterval> = Vec::new();
    for v in &plan.violations {
        let idx = plan.samples.partition_point(|s| s.t_s < v.t_s);
        let (kind, joint) = kind_key(v);
        let (worst, detail) = match &v.kind {
            ViolationKind::Ik { reason } => (None, reason.clone()),
            ViolationKind::JointRange { value_rad, lower_rad, upper_rad, .. } => {
                let past = if value_rad > upper_rad { value_rad - upper_rad } else { lower_rad - value_rad };
                (
                    Some(past.to_degrees()),
                    format!("range [{:.1}, {:.1}] deg", lower_rad.to_degrees(), upper_rad.to_degrees()),
                )
            }
            ViolationKind::StaticallyUnstable { margin_m } => {
                (Some(margin_m * MM), "COG outside the support polygon".to_string())
            }
        };
        let open = out
            .iter_mut()
            .rev()
            .find(|iv| iv.kind == kind && iv.leg == v.leg && iv.joint == joint && iv.last_index + 1 == idx);
        match open {
            Some(iv) => {
                iv.t_end_s = v.t_s;
                iv.samples += 1;
                iv.last_index = idx;
                iv.worst = match (iv.worst, worst) {
                    (Some(a), Some(b)) if kind == "statically_unstable" => Some(a.min(b)),
                    (Some(a), Some(b)) => Some(a.max(b)),
                    (a, b) => a.or(b),
                };
            }
            None => out.push(ViolationInterval {
                kind,
                leg: v.leg,
                joint,
                t_start_s: v.t_s,
                t_end_s: v.t_s,
                samples: 1,
                worst,
                detail,
                last_index: idx,
            }),
        }
    }
    out.sort_by(|a, b| a.t_start_s.total_cmp(&b.t_start_s));
    out
}

/// The cart-table estimate's signed distance to the planned polygon, m.
fn cart_table_margin_m(s: &biped_gait::Sample, z: &ZmpSample) -> f64 {
    static_stability(&s.polygon_in_ukks, z.cart_table_in_ukks).margin_m
}

/// Min and max of `f` over the ZMP samples of one support kind, in mm; NaN
/// (no ZMP: the plan would leave the ground) counts as minus infinity, which
/// JSON cannot hold, so such a phase reports `null` and the verdict is false.
fn zmp_range(
    plan: &Plan,
    zmp: &[ZmpSample],
    support: Support,
    f: impl Fn(&biped_gait::Sample, &ZmpSample) -> f64,
) -> Option<Value> {
    let vals: Vec<f64> =
        plan.samples.iter().zip(zmp).filter(|(s, _)| s.support == support).map(|(s, z)| f(s, z)).collect();
    if vals.is_empty() || vals.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let min = vals.iter().copied().fold(f64::INFINITY, f64::min);
    let max = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some(json!({"min": min * MM, "max": max * MM}))
}

/// The content of `plan.json`; `zmp` is [`biped_gait::planned_zmp`]'s result.
pub fn summary_json(plan: &Plan, zmp: Option<&[ZmpSample]>, scenario: &Scenario) -> Value {
    let p = &plan.config.params;
    let phases: Vec<Value> = plan
        .phase_stats()
        .iter()
        .map(|st| {
            let pair = |r: Option<(f64, f64)>, scale: f64| r.map(|(a, b)| json!({"min": a * scale, "max": b * scale}));
            json!({
                "support": st.support.to_string(),
                "samples": st.samples,
                "stable_x": pair(st.stable_x, 1.0),
                "stable_y": pair(st.stable_y, 1.0),
                "margin_mm": pair(st.margin_m, MM),
                "zmp_margin_mm": zmp.and_then(|z| zmp_range(plan, z, st.support, |_, z| z.margin_m)),
                "cart_table_margin_mm": zmp.and_then(|z| zmp_range(plan, z, st.support, cart_table_margin_m)),
                "zmp_cog_gap_mm": zmp.and_then(|z| zmp_range(plan, z, st.support, |_, z| z.gap_m)),
            })
        })
        .collect();
    let finite_or_null = |v: f64| if v.is_finite() { json!(v * MM) } else { Value::Null };
    let dynamics = zmp.map(|z| {
        let min_margin = biped_gait::zmp::min_zmp_margin_m(z);
        let min_cart = plan.samples.iter().zip(z).map(|(s, z)| cart_table_margin_m(s, z)).fold(f64::INFINITY, f64::min);
        let max_gap = z.iter().map(|z| z.gap_m).fold(0.0, f64::max);
        json!({
            "note": "planned multi-body ZMP on flat ground (URDF masses and inertias, analytic accelerations, \
                     torso carried by the planted feet; beyond the thesis) and the cart-table estimate \
                     c - (c_z / g) c''; margins > 0 inside the planned support polygon",
            "min_zmp_margin_mm": finite_or_null(min_margin),
            "min_cart_table_margin_mm": finite_or_null(min_cart),
            "max_zmp_cog_gap_mm": finite_or_null(max_gap),
        })
    });
    let intervals: Vec<Value> = violation_intervals(plan)
        .iter()
        .map(|iv| {
            json!({
                "kind": iv.kind,
                "leg": iv.leg.map(|s| s.name()),
                "joint": iv.joint,
                "t_start_s": iv.t_start_s,
                "t_end_s": iv.t_end_s,
                "samples": iv.samples,
                "worst": iv.worst,
                "worst_unit": match iv.kind { "joint_range" => Some("deg past the limit"), "statically_unstable" => Some("margin mm"), _ => None },
                "detail": iv.detail,
            })
        })
        .collect();
    let single = plan.samples.iter().filter(|s| s.support != Support::Both).count();
    json!({
        "scenario": {"name": scenario.name, "source": scenario.source, "description": scenario.description},
        "parameters": {
            "step_height_mm": p.step_height_m * MM,
            "step_length_mm": p.step_length_m * MM,
            "lateral_shift_mm": p.lateral_shift_m * MM,
            "lowering_mm": p.lowering_m * MM,
            "step_duration_s": p.step_duration_s,
            "steps": p.steps,
            "interp": plan.config.interp.to_string(),
            "dt_ms": plan.config.dt_s * 1e3,
            "knee": plan.config.knee.to_string(),
            "phase_times_s": plan.support_points.t_s,
        },
        "sampling": {
            "note": plan.sampling_note,
            "time_uniform": plan.time_uniform,
            "joint_velocities": plan.has_velocities(),
        },
        "counts": {
            "samples": plan.samples.len(),
            "support_points": plan.support_points.t_s.len(),
            "single_support_samples": single,
            "double_support_samples": plan.samples.len() - single,
            "violations": plan.violations.len(),
        },
        "phases": phases,
        "statically_stable": plan.statically_stable(),
        "ik_ok": plan.ik_ok(),
        "limits_ok": plan.limits_ok(),
        "feasible": plan.feasible(),
        "min_margin_mm": plan.min_margin_m() * MM,
        "zmp_stable": zmp.map(zmp_stable),
        "dynamics": dynamics,
        "violations": intervals,
    })
}

/// Writes the servo replay CSV: the command stream a host sends to replay the
/// plan, [`biped_sim::ServoStream::from_plan`] — at each plan sample, per servo,
/// the goal position of the *next* sample in the servo's own units (`units`:
/// a DX-117's 0..1023 over 0..300 deg, the zero pose at 512, 5.1.4; an MX's or
/// X's 0..4095 over a turn, the zero pose at 2048) and the moving speed that
/// reaches it in one sample period (a DX-117's 0.111 rpm, an MX's 0.114, an
/// X's 0.229; at least 1 because 0 means "no speed control"). `biped
/// simulate` sends the simulated servos exactly this stream, and `biped
/// simulate --servo-stream FILE` replays such a file. `ids` are the servo
/// IDs of l_hip_roll..l_ankle_roll, r_hip_roll..r_ankle_roll.
pub fn write_servo_csv(
    plan: &Plan,
    robot: &Robot,
    ids: &[u8; 12],
    units: &[biped_sim::ServoUnits; 12],
    path: &Path,
) -> Result<()> {
    if !plan.limits_ok() {
        bail!("servo export refused: the plan has joint-range violations (see plan.json); a servo cannot replay it");
    }
    let stream =
        biped_sim::ServoStream::from_plan(plan, None, units).map_err(|e| anyhow::anyhow!("servo export: {e}"))?;
    stream.write_csv(robot, ids, path)?;
    Ok(())
}

/// The gait in one line, in the thesis's units: `h 20 mm, l 30 mm, s 50 mm, d 40 mm, t 2 s, 4 steps, cubic`.
pub fn gait_line(plan: &Plan) -> String {
    let p = &plan.config.params;
    format!(
        "h {} mm, l {} mm, s {} mm, d {} mm, t {} s, {} steps, {}",
        p.step_height_m * 1e3,
        p.step_length_m * 1e3,
        p.lateral_shift_m * 1e3,
        p.lowering_m * 1e3,
        p.step_duration_s,
        p.steps,
        plan.config.interp
    )
}
