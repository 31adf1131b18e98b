//! `biped plan`'s dynamic columns: the planned ZMP, its cart-table estimate
//! and the static-to-dynamic gap in plan.csv, their per-phase ranges and the
//! `zmp_stable` verdict in plan.json, and `--interp cubic-clamped`.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn biped(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_biped")).args(args).output().expect("run biped")
}

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// (header, rows) of plan.csv and plan.json after `biped plan ARGS --out DIR --no-plots`.
fn run(name: &str, args: &[&str]) -> (Vec<String>, Vec<csv::StringRecord>, Value, Option<i32>) {
    let dir = out_dir(name);
    let mut all = vec!["plan"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", dir.to_str().unwrap(), "--no-plots"]);
    let out = biped(&all);
    let mut rdr = csv::Reader::from_path(dir.join("plan.csv")).unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    let rows = rdr.records().map(|r| r.unwrap()).collect();
    let json: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("plan.json")).unwrap()).unwrap();
    (header, rows, json, out.status.code())
}

const ZMP_COLUMNS: [&str; 7] = [
    "zmp_x_mm",
    "zmp_y_mm",
    "zmp_margin_mm",
    "cart_table_x_mm",
    "cart_table_y_mm",
    "cart_table_margin_mm",
    "zmp_cog_gap_mm",
];

#[test]
fn thesis_plan_has_zmp_columns_consistent_with_the_cog() {
    let (header, rows, json, code) = run("zmp_thesis", &[]);
    assert_eq!(code, Some(0));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    let f = |r: &csv::StringRecord, name: &str| r[col(name)].parse::<f64>().unwrap();
    for r in &rows {
        // The gap column is the distance of the two points its row gives.
        let gap = (f(r, "zmp_x_mm") - f(r, "cog_x_mm")).hypot(f(r, "zmp_y_mm") - f(r, "cog_y_mm"));
        assert!((gap - f(r, "zmp_cog_gap_mm")).abs() < 1e-6, "t = {}", &r[0]);
        // A point's margin can differ from the COG's by at most their distance (1-Lipschitz).
        assert!((f(r, "zmp_margin_mm") - f(r, "margin_mm")).abs() <= gap + 1e-6, "t = {}", &r[0]);
    }
    assert_eq!(json["zmp_stable"], Value::Bool(true));
    let min = json["dynamics"]["min_zmp_margin_mm"].as_f64().unwrap();
    let by_phase = json["phases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["zmp_margin_mm"]["min"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    let by_row = rows.iter().map(|r| f(r, "zmp_margin_mm")).fold(f64::INFINITY, f64::min);
    assert!((min - by_phase).abs() < 1e-9 && (min - by_row).abs() < 1e-6, "{min} {by_phase} {by_row}");
}

#[test]
fn a_hurried_plan_is_statically_stable_but_not_dynamically() {
    let (_, _, json, code) = run("zmp_hurried", &["--step-duration-s", "0.5"]);
    assert_eq!(code, Some(0), "statically stable, no violations");
    assert_eq!(json["statically_stable"], Value::Bool(true));
    assert_eq!(json["zmp_stable"], Value::Bool(false));
    assert!(json["dynamics"]["min_zmp_margin_mm"].as_f64().unwrap() < -50.0);
}

#[test]
fn without_interpolation_there_is_no_zmp() {
    let (header, rows, json, _) = run("zmp_none", &["--interp", "none"]);
    for c in ZMP_COLUMNS {
        let i = header.iter().position(|h| h == c).unwrap();
        assert!(rows.iter().all(|r| r[i].is_empty()), "{c} must be empty without interpolation");
    }
    assert_eq!(json["zmp_stable"], Value::Null);
}

#[test]
fn cubic_clamped_starts_and_ends_at_rest() {
    let (header, rows, json, code) = run("zmp_clamped", &["--interp", "cubic-clamped"]);
    assert_eq!(code, Some(0));
    assert_eq!(json["parameters"]["interp"], "cubic-clamped");
    for k in 1..=6 {
        for p in ["l", "r"] {
            let i = header.iter().position(|h| *h == format!("{p}_qd{k}_rad_s")).unwrap();
            for r in [&rows[0], &rows[rows.len() - 1]] {
                let v: f64 = r[i].parse().unwrap();
                assert!(v.abs() < 1e-9, "{p}_qd{k} = {v} at t = {}", &r[0]);
            }
        }
    }
    // The natural spline does not: its first row moves.
    let (header, rows, _, _) = run("zmp_natural", &[]);
    let i = header.iter().position(|h| h == "l_qd1_rad_s").unwrap();
    assert!(rows[0][i].parse::<f64>().unwrap().abs() > 0.01);
}
