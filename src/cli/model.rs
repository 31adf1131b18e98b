//! `biped model`, `biped fk`, `biped ik`: the kinematic model at the command line.
//! Millimetres and degrees here only; the model works in SI.

use crate::RobotArgs;
use crate::cli::exit::EXIT_INFEASIBLE;
use anyhow::{Context, Result, bail};
use biped_model::{FootPose, IkConfig, Knee, LegJoints, Robot, Side, thesis};
use nalgebra::Point3;
use serde_json::json;
use std::process::ExitCode;

const MM_PER_M: f64 = 1e3;

pub fn load_robot(args: &RobotArgs) -> Result<Robot> {
    match (&args.urdf, &args.robot) {
        (Some(path), _) => Ok(Robot::from_urdf_file(path)?),
        (None, Some(r)) => Ok(Robot::from_name_or_path(r)?),
        (None, None) => Ok(Robot::thesis()),
    }
}

/// Parses `n` comma-separated finite numbers for option `--{flag}`.
fn parse_list(flag: &str, text: &str, n: usize, unit: &str) -> Result<Vec<f64>> {
    let values: Vec<f64> = text
        .split(',')
        .map(|s| {
            let s = s.trim();
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .with_context(|| format!("--{flag}: `{s}` is not a finite number ({unit})"))
        })
        .collect::<Result<_>>()?;
    if values.len() != n {
        bail!("--{flag}: expected {n} comma-separated numbers ({unit}), got {} in `{text}`", values.len());
    }
    Ok(values)
}

fn joints_from_deg(v: &[f64]) -> LegJoints {
    LegJoints::from_iterator(v.iter().map(|d| d.to_radians()))
}

fn mm(p: &Point3<f64>) -> [f64; 3] {
    [p.x * MM_PER_M, p.y * MM_PER_M, p.z * MM_PER_M]
}

pub fn model(args: &RobotArgs) -> Result<ExitCode> {
    let robot = load_robot(args)?;
    let zero = LegJoints::zeros();
    let com = robot.com_in_ukks(&zero, &zero);
    let mut links = vec![(robot.torso.name.clone(), robot.torso.mass)];
    let mut feet = Vec::new();
    let mut ranges = Vec::new();
    for leg in robot.legs() {
        links.extend(leg.links.iter().map(|l| (l.name.clone(), l.mass)));
        let foot = leg.bbks_from_foot(&zero);
        let foot_bbks = Point3::from(foot.translation.vector);
        let foot_ukks = leg.ukks_from_bbks * foot_bbks;
        feet.push((leg.side, foot_bbks, foot_ukks));
        for (k, j) in leg.joints.iter().enumerate() {
            let chi = [thesis::motor_from_joint(leg.side, k, j.lower), thesis::motor_from_joint(leg.side, k, j.upper)];
            ranges.push((j.name.clone(), j.lower, j.upper, chi[0].min(chi[1]), chi[0].max(chi[1]), j.effort));
        }
    }
    // The leg servos its robot.toml names (hips, knees, ankles), if any.
    let servos: Option<[Option<String>; 3]> = match (&args.urdf, &args.robot) {
        (None, Some(r)) => biped_model::RobotDescription::for_name_or_path(r)?
            .and_then(|(d, _)| d.servos)
            .map(|s| s.by_group().map(|g| g.map(str::to_string))),
        _ => None,
    };
    let servo_text = match &servos {
        Some(g) => format!(
            "servos (its robot.toml): hips {}, knees {}, ankles {}",
            g[0].as_deref().unwrap_or("dx117"),
            g[1].as_deref().unwrap_or("dx117"),
            g[2].as_deref().unwrap_or("dx117")
        ),
        None => "servos: none named (a scenario without [servo] model runs DX-117s)".to_string(),
    };
    if args.json {
        let out = json!({
            "robot": robot.name,
            "servos": servos.as_ref().map(|g| json!({"hips": g[0], "knees": g[1], "ankles": g[2]})),
            "total_mass_g": robot.total_mass() * 1e3,
            "links": links.iter().map(|(n, m)| json!({"link": n, "mass_g": m * 1e3})).collect::<Vec<_>>(),
            "zero_pose_feet": feet.iter().map(|(s, b, u)| json!({
                "leg": s.name(), "bbks_mm": mm(b), "ukks_mm": mm(u)
            })).collect::<Vec<_>>(),
            "zero_pose_com_ukks_mm": mm(&com),
            "joint_ranges": ranges.iter().map(|(n, lo, hi, clo, chi, eff)| json!({
                "joint": n,
                "delta_min_deg": lo.to_degrees(), "delta_max_deg": hi.to_degrees(),
                "motor_min_deg": clo.to_degrees(), "motor_max_deg": chi.to_degrees(),
                "effort_nm": eff,
            })).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!("robot `{}`: total mass {:.4} g ({} links)", robot.name, robot.total_mass() * 1e3, links.len());
    println!("{servo_text}");
    println!("\n{:<18} {:>12}", "link", "mass [g]");
    for (n, m) in &links {
        println!("{n:<18} {:>12.4}", m * 1e3);
    }
    println!("\nzero pose (delta = 0)");
    for (s, b, u) in &feet {
        let (b, u) = (mm(b), mm(u));
        println!(
            "  {:<5} foot point  BBKS ({:8.3}, {:8.3}, {:8.3}) mm   UKKS ({:8.3}, {:8.3}, {:8.3}) mm",
            s.name(),
            b[0],
            b[1],
            b[2],
            u[0],
            u[1],
            u[2]
        );
    }
    let c = mm(&com);
    println!("  centre of mass UKKS ({:8.3}, {:8.3}, {:8.3}) mm", c[0], c[1], c[2]);
    let stance = biped_gait::Stance::of(&robot);
    let g = biped_gait::GaitParams::thesis().scaled(&biped_gait::Stance::THESIS, &stance);
    println!(
        "
standing: leg {:.1} mm, feet {:.1} mm from the middle; the thesis gait (h 20, l 30, s 50, d 40 mm) \
         scaled to it: h {:.1}, l {:.1}, s {:.1}, d {:.1} mm",
        stance.leg_length_m * MM_PER_M,
        stance.lateral_m * MM_PER_M,
        g.step_height_m * MM_PER_M,
        g.step_length_m * MM_PER_M,
        g.lateral_shift_m * MM_PER_M,
        g.lowering_m * MM_PER_M
    );
    println!("\n{:<16} {:>22} {:>22} {:>8}", "joint", "delta range [deg]", "motor chi range [deg]", "effort");
    for (n, lo, hi, clo, chi, eff) in &ranges {
        println!(
            "{n:<16} {:>10.1} .. {:>8.1} {:>10.1} .. {:>8.1} {:>6.2} Nm",
            lo.to_degrees(),
            hi.to_degrees(),
            clo.to_degrees(),
            chi.to_degrees(),
            eff
        );
    }
    Ok(ExitCode::SUCCESS)
}

pub fn fk(side: Side, deg: &str, args: &RobotArgs) -> Result<ExitCode> {
    let q = joints_from_deg(&parse_list("deg", deg, 6, "degrees")?);
    let robot = load_robot(args)?;
    let leg = robot.leg(side);
    let frames = leg.frames(&q);
    let pose = FootPose::from_isometry(&frames.bbks_from_foot);
    let p = mm(&pose.position);
    let origins: Vec<(String, [f64; 3])> = leg
        .joints
        .iter()
        .zip(frames.bbks_from_joint.iter())
        .map(|(j, t)| (j.name.clone(), mm(&Point3::from(t.translation.vector))))
        .collect();
    if args.json {
        let out = json!({
            "leg": side.name(),
            "frame": "BBKS",
            "foot": {
                "x_mm": p[0], "y_mm": p[1], "z_mm": p[2],
                "roll_deg": pose.roll.to_degrees(), "pitch_deg": pose.pitch.to_degrees(), "yaw_deg": pose.yaw.to_degrees(),
            },
            "frames": origins.iter().map(|(n, o)| json!({"joint": n, "x_mm": o[0], "y_mm": o[1], "z_mm": o[2]})).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!("{} leg, foot pose in BBKS:", side.name());
    println!(
        "  x {:9.3} mm  y {:9.3} mm  z {:9.3} mm  roll {:8.3} deg  pitch {:8.3} deg  yaw {:8.3} deg",
        p[0],
        p[1],
        p[2],
        pose.roll.to_degrees(),
        pose.pitch.to_degrees(),
        pose.yaw.to_degrees()
    );
    println!("joint frame origins in BBKS [mm]:");
    for (n, o) in &origins {
        println!("  {n:<16} {:9.3} {:9.3} {:9.3}", o[0], o[1], o[2]);
    }
    Ok(ExitCode::SUCCESS)
}

pub fn ik(side: Side, target: &str, seed_deg: Option<&str>, knee: Knee, args: &RobotArgs) -> Result<ExitCode> {
    let t = parse_list("target", target, 6, "x,y,z in mm, roll,pitch,yaw in deg")?;
    let robot = load_robot(args)?;
    let leg = robot.leg(side);
    let seed = match seed_deg {
        Some(s) => joints_from_deg(&parse_list("seed-deg", s, 6, "degrees")?),
        None if knee == Knee::Forward => leg.knee_seed(Knee::Forward),
        None => LegJoints::zeros(),
    };
    let pose = FootPose {
        position: Point3::new(t[0] / MM_PER_M, t[1] / MM_PER_M, t[2] / MM_PER_M),
        roll: t[3].to_radians(),
        pitch: t[4].to_radians(),
        yaw: t[5].to_radians(),
    };
    let result = leg.ik_knee(&pose.to_isometry(), &seed, knee, &IkConfig::default());
    match result {
        Ok(sol) => {
            let names: Vec<&str> = leg.joints.iter().map(|j| j.name.as_str()).collect();
            if args.json {
                let out = json!({
                    "leg": side.name(),
                    "solved": true,
                    "knee": leg.knee_branch(&sol.q).to_string(),
                    "iterations": sol.iterations,
                    "position_error_mm": sol.position_error_m * MM_PER_M,
                    "joints": names.iter().zip(sol.q.iter()).map(|(n, q)| json!({"joint": n, "deg": q.to_degrees()})).collect::<Vec<_>>(),
                    "deg": sol.q.iter().map(|q| q.to_degrees()).collect::<Vec<_>>(),
                });
                println!("{}", serde_json::to_string_pretty(&out)?);
            } else {
                println!(
                    "{} leg: solved in {} iterations (error {:.2e} mm), knee {}",
                    side.name(),
                    sol.iterations,
                    sol.position_error_m * MM_PER_M,
                    leg.knee_branch(&sol.q)
                );
                for (n, q) in names.iter().zip(sol.q.iter()) {
                    println!("  {n:<16} {:10.4} deg", q.to_degrees());
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Err(fail) => {
            if args.json {
                let out = json!({
                    "leg": side.name(), "solved": false, "thesis_code": fail.thesis_code(), "reason": fail.to_string(),
                });
                println!("{}", serde_json::to_string_pretty(&out)?);
            } else {
                eprintln!("{} leg: no solution (thesis code {}): {fail}", side.name(), fail.thesis_code());
            }
            Ok(ExitCode::from(EXIT_INFEASIBLE))
        }
    }
}
