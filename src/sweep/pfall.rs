//! The probability-of-fall map of a sweep with `--samples`: per cell of two
//! grid axes the fraction of perturbed robots that fell (pooled over the other
//! axes), with every predictor's boundary (static, planned ZMP, ...) drawn over
//! it by [`crate::sweep::plots::draw_predictor_boundaries`], as on the class map.

use crate::report::plots::{pe, register_font};
use crate::robustness::stats::Proportion;
use crate::sweep::{SweepSpec, header_for};
use anyhow::{Result, bail};
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

const FONT: &str = "sans-serif";

/// Green (0) through yellow (0.5) to red (1).
pub fn pfall_colour(p: f64) -> RGBColor {
    let p = p.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64, t: f64| (a + (b - a) * t).round() as u8;
    let (g, y, r) = ((46.0, 160.0, 67.0), (240.0, 200.0, 40.0), (214.0, 39.0, 40.0));
    let (a, b, t) = if p < 0.5 { (g, y, p * 2.0) } else { (y, r, p * 2.0 - 1.0) };
    RGBColor(lerp(a.0, b.0, t), lerp(a.1, b.1, t), lerp(a.2, b.2, t))
}

/// Per cell (x index, y index): (falls, verdicts).
pub type PfallCells = BTreeMap<(usize, usize), (usize, usize)>;

/// The cells of the map over `x_key`, `y_key` from a sweep's rows; `engine`
/// `Some("mujoco")` for MuJoCo's samples of an `--engine both` sweep.
pub fn cells(
    spec: &SweepSpec,
    rows: &[Vec<String>],
    x_key: &str,
    y_key: &str,
    engine: Option<&str>,
) -> Result<PfallCells> {
    let grid = &spec.grid;
    let find = |k: &str| grid.axes.iter().position(|a| a.key == k);
    let (Some(xa), Some(ya)) = (find(x_key), find(y_key)) else {
        bail!("P(fall) map {x_key},{y_key}: both must be grid axes");
    };
    let h = header_for(spec);
    let col = |name: &str| h.iter().position(|c| c == name);
    let prefix = engine.map_or(String::new(), |e| format!("{e}_"));
    let (Some(fi), Some(vi)) = (col(&format!("{prefix}sample_falls")), col(&format!("{prefix}sample_verdicts"))) else {
        bail!("P(fall) map: the sweep has no {prefix}sample columns");
    };
    let mut out = PfallCells::new();
    for r in rows {
        let v: usize = r[0].parse()?;
        let values = grid.variant(v);
        let idx = |a: usize| grid.axes[a].values.iter().position(|x| *x == values[a]).expect("on its axis");
        let e = out.entry((idx(xa), idx(ya))).or_default();
        e.0 += r[fi].parse::<usize>()?;
        e.1 += r[vi].parse::<usize>()?;
    }
    Ok(out)
}

/// Draws the P(fall) map over `x_key`, `y_key` to `path`: each cell coloured by
/// its P(fall) and labelled with it and its 95 % Wilson interval; grey where no
/// sample had a verdict; the predictors' stable/unstable boundaries as lines.
pub fn pfall_map(
    spec: &SweepSpec,
    rows: &[Vec<String>],
    x_key: &str,
    y_key: &str,
    engine: Option<&str>,
    path: &Path,
) -> Result<()> {
    register_font();
    let cells = cells(spec, rows, x_key, y_key, engine)?;
    let boundaries = crate::sweep::plots::predictor_boundaries(spec, rows, x_key, y_key)?;
    let grid = &spec.grid;
    let axis = |k: &str| grid.axes.iter().find(|a| a.key == k).expect("checked by cells()").values.clone();
    let (xs, ys) = (axis(x_key), axis(y_key));
    let root = BitMapBackend::new(path, (1100, 850)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let n = spec.samples.as_ref().map_or(0, |s| s.samples);
    let shown = engine.or((spec.engine.as_deref() == Some("both")).then_some("rapier"));
    let title = match shown {
        Some(e) => format!("P(fall) in {e} over {x_key} x {y_key}, {n} perturbed robots per variant"),
        None => format!("P(fall) over {x_key} x {y_key}, {n} perturbed robots per variant"),
    };
    let mut chart = crate::sweep::plots::cell_chart(&root, &title, &xs, &ys, x_key, y_key)?;
    let labels = xs.len() <= 12 && ys.len() <= 16;
    for (&(i, j), &(falls, verdicts)) in &cells {
        let (x, y) = (i as f64, j as f64);
        let p = Proportion::new(falls, verdicts);
        let colour = p.estimate.map_or(RGBColor(170, 170, 170), pfall_colour);
        crate::sweep::plots::draw_cell(&mut chart, x, y, colour)?;
        if labels && let (Some(e), Some(lo), Some(hi)) = (p.estimate, p.lo, p.hi) {
            let style = TextStyle::from((FONT, 14).into_font()).pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            ));
            chart
                .draw_series([
                    Text::new(format!("{:.0} %", 100.0 * e), (x, y + 0.12), style.clone()),
                    Text::new(format!("95 %: {:.0}-{:.0} %", 100.0 * lo, 100.0 * hi), (x, y - 0.15), style.clone()),
                ])
                .map_err(pe)?;
        }
    }
    crate::sweep::plots::draw_predictor_boundaries(&mut chart, &boundaries)?;
    for (p, label) in [(0.0, "P(fall) 0"), (0.5, "P(fall) 0.5"), (1.0, "P(fall) 1")] {
        let c = pfall_colour(p);
        chart
            .draw_series([Rectangle::new([(-10.0, -10.0), (-9.0, -9.0)], c.filled())])
            .map_err(pe)?
            .label(label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 7), (x + 18, y + 7)], c.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .margin(8)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.5))
        .label_font((FONT, 15))
        .draw()
        .map_err(pe)?;
    root.present().map_err(pe)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_run_green_yellow_red() {
        assert_eq!(pfall_colour(0.0), RGBColor(46, 160, 67));
        assert_eq!(pfall_colour(0.5), RGBColor(240, 200, 40));
        assert_eq!(pfall_colour(1.0), RGBColor(214, 39, 40));
    }
}
