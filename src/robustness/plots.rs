//! Robustness pictures: the outcome histogram, the sensitivity bars and the
//! simulated margin against the top-ranked parameter.

use super::{Finished, Sensitivity, outcome, sensitivity};
use crate::report::plots::{pe, register_font};
use anyhow::Result;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

const FONT: &str = "sans-serif";
const UPRIGHT: RGBColor = RGBColor(46, 160, 67);
const FELL: RGBColor = RGBColor(214, 39, 40);

/// File names of the pictures.
pub mod files {
    /// Simulated margin histogram, upright and fallen samples stacked.
    pub const OUTCOME: &str = "outcome_histogram.png";
    /// |rho| of the top parameters.
    pub const SENSITIVITY: &str = "sensitivity.png";
    /// The simulated margin against the top-ranked parameter.
    pub const MARGIN_VS_TOP: &str = "margin_vs_top_parameter.png";
}

/// Writes the three PNGs into `out`; returns their names.
pub fn write_all(f: &Finished, out: &Path) -> Result<Vec<String>> {
    register_font();
    let u = &f.setup.scenario.uncertainty;
    let ranking = sensitivity(u, &f.rows);
    // (margin, fell) of every sample with a verdict and a margin.
    let points: Vec<(f64, bool, usize)> = f
        .rows
        .iter()
        .enumerate()
        .filter_map(|(i, r)| {
            let o = outcome(u, r);
            (o.verdict).then_some(())?;
            o.margin_mm.map(|m| (m, o.fell, i))
        })
        .collect();
    histogram(&points, f, &out.join(files::OUTCOME))?;
    bars(&ranking, f, &out.join(files::SENSITIVITY))?;
    let mut names = vec![files::OUTCOME.to_string(), files::SENSITIVITY.to_string()];
    if let Some(top) = ranking.first() {
        scatter(&points, top, f, &out.join(files::MARGIN_VS_TOP))?;
        names.push(files::MARGIN_VS_TOP.to_string());
    }
    Ok(names)
}

fn title(f: &Finished) -> String {
    let s = &f.setup.spec;
    format!("{} ({} samples, seed {})", f.setup.scenario.name, s.samples, s.seed)
}

fn histogram(points: &[(f64, bool, usize)], f: &Finished, path: &Path) -> Result<()> {
    let root = BitMapBackend::new(path, (1000, 650)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let (lo, hi) = points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (lo, hi) = if lo.is_finite() { (lo, if hi > lo { hi } else { lo + 1.0 }) } else { (0.0, 1.0) };
    let bins = 30usize;
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![(0usize, 0usize); bins];
    for &(m, fell, _) in points {
        let b = (((m - lo) / width) as usize).min(bins - 1);
        if fell {
            counts[b].1 += 1;
        } else {
            counts[b].0 += 1;
        }
    }
    let top = counts.iter().map(|c| c.0 + c.1).max().unwrap_or(1).max(1) as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("Simulated minimum margin: {}", title(f)), (FONT, 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(lo..hi, 0f64..top * 1.1)
        .map_err(pe)?;
    chart
        .configure_mesh()
        .x_desc("simulated minimum static margin (mm; negative: COG outside the feet's polygon)")
        .y_desc("samples")
        .label_style((FONT, 15))
        .draw()
        .map_err(pe)?;
    for (b, &(up, fell)) in counts.iter().enumerate() {
        let x0 = lo + b as f64 * width;
        let x1 = x0 + width;
        if up > 0 {
            chart.draw_series([Rectangle::new([(x0, 0.0), (x1, up as f64)], UPRIGHT.filled())]).map_err(pe)?;
        }
        if fell > 0 {
            chart
                .draw_series([Rectangle::new([(x0, up as f64), (x1, (up + fell) as f64)], FELL.filled())])
                .map_err(pe)?;
        }
    }
    let n_up = points.iter().filter(|p| !p.1).count();
    let n_fell = points.len() - n_up;
    for (label, colour) in [(format!("upright ({n_up})"), UPRIGHT), (format!("fell ({n_fell})"), FELL)] {
        chart
            .draw_series([Rectangle::new([(lo - 10.0, -10.0), (lo - 9.0, -9.0)], colour.filled())])
            .map_err(pe)?
            .label(label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 7), (x + 18, y + 7)], colour.filled()));
    }
    legend(&mut chart)?;
    root.present().map_err(pe)?;
    Ok(())
}

fn legend<'a, 'b: 'a>(
    chart: &mut ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
) -> Result<()> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .margin(8)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.5))
        .label_font((FONT, 15))
        .draw()
        .map_err(|e| pe(format!("{e:?}")))?;
    Ok(())
}

fn bars(ranking: &[Sensitivity], f: &Finished, path: &Path) -> Result<()> {
    let shown: Vec<&Sensitivity> = ranking.iter().take(15).collect();
    let root = BitMapBackend::new(path, (1000, 120 + 36 * shown.len().max(1) as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let n = shown.len().max(1) as f64;
    let names: Vec<String> = shown.iter().map(|s| s.parameter.clone()).collect();
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("Sensitivity (Spearman rho with the outcome): {}", title(f)), (FONT, 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(330)
        .build_cartesian_2d(-1f64..1f64, -0.5f64..n - 0.5)
        .map_err(pe)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .x_desc("rank correlation with the outcome (fall < later fall < margin; |rho| < 2/sqrt(n) is noise)")
        .y_labels(shown.len().max(1))
        .y_label_formatter(&move |v| {
            let k = v.round();
            if (v - k).abs() > 1e-6 || k < 0.0 {
                return String::new();
            }
            // The strongest on top.
            let idx = names.len().saturating_sub(1 + k as usize);
            names.get(idx).cloned().unwrap_or_default()
        })
        .label_style((FONT, 14))
        .draw()
        .map_err(pe)?;
    for (j, s) in shown.iter().enumerate() {
        let y = n - 1.0 - j as f64;
        let rho = s.spearman_rho.unwrap_or(0.0);
        let colour = if rho >= 0.0 { RGBColor(31, 119, 180) } else { RGBColor(255, 127, 14) };
        chart.draw_series([Rectangle::new([(0.0, y - 0.35), (rho, y + 0.35)], colour.filled())]).map_err(pe)?;
    }
    let noise = 2.0 / (f.rows.len().max(1) as f64).sqrt();
    for x in [-noise, noise] {
        chart.draw_series(LineSeries::new([(x, -0.5), (x, n - 0.5)], BLACK.mix(0.5).stroke_width(1))).map_err(pe)?;
    }
    root.present().map_err(pe)?;
    Ok(())
}

fn scatter(points: &[(f64, bool, usize)], top: &Sensitivity, f: &Finished, path: &Path) -> Result<()> {
    let u = &f.setup.scenario.uncertainty;
    let col = 1 + u.columns().iter().position(|c| *c == top.parameter).expect("a parameter column");
    let x_of = |i: usize| f.rows[i][col].parse::<f64>().ok();
    let margins: Vec<(f64, f64, bool)> =
        points.iter().filter_map(|&(m, fell, i)| x_of(i).map(|x| (x, m, fell))).collect();
    // The falls' times: what the ranking orders falls by.
    let times: Vec<(f64, f64, bool)> = (0..f.rows.len())
        .filter_map(|i| {
            let o = outcome(u, &f.rows[i]);
            (o.verdict && o.fell).then_some(())?;
            Some((x_of(i)?, o.fall_time_s?, true))
        })
        .collect();
    let root = BitMapBackend::new(path, (1000, if times.is_empty() { 650 } else { 1100 })).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let rho = |r: Option<f64>| r.map_or("-".into(), |r| format!("{r:.2}"));
    let heading = format!(
        "{} (rho with the outcome {}, with the margin {}): {}",
        top.parameter,
        rho(top.spearman_rho),
        rho(top.spearman_rho_margin),
        title(f)
    );
    let areas = if times.is_empty() { vec![root.clone()] } else { root.split_evenly((2, 1)) };
    panel(&areas[0], &margins, &top.parameter, "simulated minimum margin (mm)", &heading)?;
    if let Some(a) = areas.get(1) {
        panel(a, &times, &top.parameter, "fall time (s after the walk starts)", "the falls: when")?;
    }
    root.present().map_err(pe)?;
    Ok(())
}

fn panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    xy: &[(f64, f64, bool)],
    x_desc: &str,
    y_desc: &str,
    caption: &str,
) -> Result<()> {
    let range = |v: &mut dyn Iterator<Item = f64>| {
        let (a, b) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
        if !a.is_finite() {
            (0.0, 1.0)
        } else {
            let pad = ((b - a) * 0.05).max(1e-9 + a.abs() * 1e-3);
            (a - pad, b + pad)
        }
    };
    let (x0, x1) = range(&mut xy.iter().map(|p| p.0));
    let (y0, y1) = range(&mut xy.iter().map(|p| p.1));
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 18))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(pe)?;
    chart.configure_mesh().x_desc(x_desc).y_desc(y_desc).label_style((FONT, 15)).draw().map_err(pe)?;
    for (fell, colour, label) in [(false, UPRIGHT, "upright"), (true, FELL, "fell")] {
        let pts: Vec<(f64, f64)> = xy.iter().filter(|p| p.2 == fell).map(|p| (p.0, p.1)).collect();
        let count = pts.len();
        chart
            .draw_series(pts.into_iter().map(|p| Circle::new(p, 4, colour.filled())))
            .map_err(pe)?
            .label(format!("{label} ({count})"))
            .legend(move |(x, y)| Circle::new((x + 9, y), 5, colour.filled()));
    }
    legend(&mut chart)?;
    Ok(())
}
