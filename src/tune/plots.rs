//! A study's pictures: the optimisation history (each trial's objective and
//! the best so far) and each parameter's importance (|Spearman rho| between
//! its value and the objective over the trials with physics).

use super::{Kind, Space, Status, TrialRecord, Value};
use crate::report::plots::{pe, register_font};
use crate::robustness::stats::spearman;
use anyhow::Result;
use plotters::prelude::*;
use std::path::Path;

const FONT: &str = "sans-serif";

/// File names of the pictures.
pub mod files {
    /// Objective per trial and the best so far.
    pub const HISTORY: &str = "history.png";
    /// |rho| of each parameter with the objective.
    pub const IMPORTANCE: &str = "importance.png";
}

/// A parameter's value as a number: itself, or its ordinal / category index.
fn as_number(kind: &Kind, v: &Value) -> f64 {
    match (kind, v) {
        (Kind::Categorical { values }, Value::Name(n)) => values.iter().position(|x| x == n).unwrap_or(0) as f64,
        (_, Value::Number(x)) => *x,
        (_, Value::Name(_)) => 0.0,
    }
}

/// Each parameter's |Spearman rho| with the objective over the trials with
/// physics that ran every sample (`None` where it cannot be told: fewer than
/// three such trials, or a constant column).
pub fn importance(space: &Space, trials: &[TrialRecord]) -> Vec<(String, Option<f64>)> {
    let full: Vec<&TrialRecord> =
        trials.iter().filter(|t| t.score.status == Status::Ok && !t.score.stopped_early).collect();
    let y: Vec<f64> = full.iter().map(|t| t.score.objective).collect();
    space
        .params
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let x: Vec<f64> = full.iter().map(|t| as_number(&p.kind, &t.point[k])).collect();
            let rho = if full.len() >= 3 { spearman(&x, &y).map(f64::abs) } else { None };
            (p.key.clone(), rho)
        })
        .collect()
}

/// Writes both PNGs into `out`.
pub fn write_all(space: &Space, trials: &[TrialRecord], title: &str, out: &Path) -> Result<()> {
    register_font();
    history(trials, title, &out.join(files::HISTORY))?;
    bars(&importance(space, trials), title, &out.join(files::IMPORTANCE))
}

fn history(trials: &[TrialRecord], title: &str, path: &Path) -> Result<()> {
    let root = BitMapBackend::new(path, (1000, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let n = trials.len().max(1) as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("Optimisation history: {title}"), (FONT, 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5..n - 0.5, -1.05f64..1.05)
        .map_err(pe)?;
    chart
        .configure_mesh()
        .x_desc("trial")
        .y_desc("objective: P(walk) lower 95 % bound (-1: no physics)")
        .label_style((FONT, 15))
        .draw()
        .map_err(pe)?;
    let point = |t: &TrialRecord| (t.trial as f64, t.score.objective);
    chart
        .draw_series(trials.iter().filter(|t| !t.score.stopped_early).map(|t| Circle::new(point(t), 5, BLUE.filled())))
        .map_err(pe)?
        .label("trial (all samples)")
        .legend(|(x, y)| Circle::new((x, y), 5, BLUE.filled()));
    chart
        .draw_series(trials.iter().filter(|t| t.score.stopped_early).map(|t| Circle::new(point(t), 5, RED)))
        .map_err(pe)?
        .label("stopped early")
        .legend(|(x, y)| Circle::new((x, y), 5, RED));
    let mut best = f64::NEG_INFINITY;
    let line: Vec<(f64, f64)> = trials
        .iter()
        .filter_map(|t| {
            if t.score.status == Status::Ok && !t.score.stopped_early {
                best = best.max(t.score.objective);
            }
            best.is_finite().then_some((t.trial as f64, best))
        })
        .collect();
    chart
        .draw_series(LineSeries::new(line, BLACK.stroke_width(2)))
        .map_err(pe)?
        .label("best so far")
        .legend(|(x, y)| PathElement::new(vec![(x - 10, y), (x + 10, y)], BLACK.stroke_width(2)));
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(pe)?;
    root.present().map_err(pe)?;
    Ok(())
}

fn bars(ranking: &[(String, Option<f64>)], title: &str, path: &Path) -> Result<()> {
    let root = BitMapBackend::new(path, (1000, 120 + 60 * ranking.len().max(1) as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let n = ranking.len().max(1);
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("Parameter importance: {title}"), (FONT, 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(200)
        .build_cartesian_2d(0f64..1.0, 0f64..n as f64)
        .map_err(pe)?;
    // One row per parameter, its name at the row's centre.
    chart
        .configure_mesh()
        .x_desc("|Spearman rho| of the value with the objective (trials with every sample)")
        .y_labels(2 * n + 1)
        .y_label_formatter(&|y| {
            let k = (y - 0.5).round();
            if (y - 0.5 - k).abs() < 1e-6 && k >= 0.0 {
                ranking.get(k as usize).map(|r| r.0.clone()).unwrap_or_default()
            } else {
                String::new()
            }
        })
        .disable_y_mesh()
        .label_style((FONT, 15))
        .draw()
        .map_err(pe)?;
    chart
        .draw_series(ranking.iter().enumerate().map(|(i, (_, rho))| {
            let v = rho.unwrap_or(0.0);
            Rectangle::new([(0.0, i as f64 + 0.15), (v, i as f64 + 0.85)], BLUE.mix(0.7).filled())
        }))
        .map_err(pe)?;
    root.present().map_err(pe)?;
    Ok(())
}
