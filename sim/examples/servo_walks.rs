//! Exploration: the thesis walk under servo settings given on the command line,
//! `cargo run -p biped-sim --example servo_walks -- SLOPE SUPPLY_V BACKLASH_DEG [MARGIN] [PUNCH] [STEP_S]`.
use biped_gait::{GaitParams, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::{ControlTable, Dx117, ServoModel, SimConfig, simulate};

fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|x| x.parse().unwrap()).collect();
    let robot = Robot::thesis();
    let step = a.get(5).copied().unwrap_or(2.0);
    let mut cfg =
        PlanConfig { params: GaitParams { step_duration_s: step, ..GaitParams::thesis() }, ..PlanConfig::thesis() };
    if std::env::var("STILL").is_ok() {
        cfg.params =
            GaitParams { step_height_m: 0.0, step_length_m: 0.0, lateral_shift_m: 0.0, steps: 1, ..cfg.params };
    }
    let p = plan(&robot, &cfg).unwrap();
    let servo = if a.first().copied() == Some(0.0) {
        ServoModel::ideal()
    } else {
        let slope = a.first().copied().unwrap_or(32.0) as u8;
        let d = Dx117 {
            supply_v: a.get(1).copied().unwrap_or(14.8),
            backlash_rad: a.get(2).copied().unwrap_or(0.33).to_radians(),
            control: ControlTable {
                cw_slope: slope,
                ccw_slope: slope,
                cw_margin: a.get(3).copied().unwrap_or(1.0) as u8,
                ccw_margin: a.get(3).copied().unwrap_or(1.0) as u8,
                punch: a.get(4).copied().unwrap_or(32.0) as u16,
                ..ControlTable::FACTORY
            },
            ..Dx117::default()
        };
        let env = |k: &str| std::env::var(k).ok().map(|v| v.parse::<f64>().unwrap());
        let d = Dx117 {
            armature_kg_m2: env("ARM").unwrap_or(d.armature_kg_m2),
            coulomb_friction_nm: env("FRIC").unwrap_or(d.coulomb_friction_nm),
            viscous_friction_nm_s_per_rad: env("VISC").unwrap_or(d.viscous_friction_nm_s_per_rad),
            resolution_rad: env("RES").unwrap_or(d.resolution_rad.to_degrees()).to_radians(),
            ..d
        };
        ServoModel::Dx117 { servos: Box::new([d; 12]), command_period_s: None, latency_s: 0.0 }
    };
    let dt_s = std::env::var("DT_MS").ok().map_or(1e-3, |v| v.parse::<f64>().unwrap() * 1e-3);
    let pgs = std::env::var("PGS").ok().map_or(4, |v| v.parse::<usize>().unwrap());
    let run = simulate(
        &robot,
        &p,
        &SimConfig {
            solver: biped_sim::SolverOptions { dt_s, pgs_iterations: pgs, ..Default::default() },
            physical: biped_sim::PhysicalSetup { servo, ..SimConfig::default().physical },
            ..SimConfig::default()
        },
    )
    .unwrap();
    let r = &run.report;
    let mut worst: f64 = 0.0;
    for smp in run.samples.iter().filter(|s| s.phase != biped_sim::Phase::Settle) {
        if let Some(c) = smp.cop_in_world {
            worst = worst.max((c.xy() - smp.cog_in_world).norm());
        }
    }
    println!("max |CoP - COG| after the settle: {:.3} mm; settle {:?}", worst * 1e3, r.settle);
    println!(
        "fell {} at {:?} ({:?}) | dist {:.1} mm | tilt {:.2} deg | rms err {:.3} deg max {:.2} | max tau {:.2} sat {:.4} | {:.2} s wall, {:.0} steps/s | held {} first {:?}",
        r.fell,
        r.fall_time_s,
        r.fall_cause,
        r.distance_mm,
        r.max_tilt_deg,
        r.rms_tracking_error_deg,
        r.max_tracking_error_deg,
        r.max_torque_nm,
        r.torque_saturation_ratio,
        r.wall_time_s,
        r.steps_per_wall_s,
        r.prediction_held,
        r.first_disagreement
    );
}
