//! Sweep pictures: a class map over two axes with the predicted static boundary,
//! and the static margin against the simulated outcome.

use crate::plots::{pe, register_font};
use crate::sweep::{Class, Grid, column};
use anyhow::{Result, bail};
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// Per map cell: the count of each class, how many variants the plan called stable, and all variants.
type Cell = (BTreeMap<Class, usize>, usize, usize);

const FONT: &str = "sans-serif";

fn rgb(c: Class) -> RGBColor {
    let (r, g, b) = c.rgb();
    RGBColor(r, g, b)
}

fn value_index(values: &[f64], v: f64) -> usize {
    values.iter().position(|x| (x - v).abs() <= 1e-9 * x.abs().max(1.0)).expect("row value is on the axis")
}

/// A map over axes `x_key` and `y_key` coloured by class (cells where other axes vary
/// show the most frequent class, the count in the cell), with the predicted static
/// boundary (between cells predicted stable and unstable) drawn as thick black edges.
pub fn class_map(grid: &Grid, rows: &[Vec<String>], x_key: &str, y_key: &str, path: &Path) -> Result<()> {
    register_font();
    let find = |k: &str| grid.axes.iter().position(|a| a.key == k);
    let (Some(xa), Some(ya)) = (find(x_key), find(y_key)) else {
        bail!(
            "--map {x_key},{y_key}: both must be grid axes ({})",
            grid.axes.iter().map(|a| a.key.as_str()).collect::<Vec<_>>().join(", ")
        );
    };
    if xa == ya {
        bail!("--map needs two different axes");
    }
    let (xs, ys) = (&grid.axes[xa].values, &grid.axes[ya].values);
    let (ci, pi) = (column(grid, "class"), column(grid, "predicted_statically_stable"));
    // Per cell: class counts and predicted-stable counts.
    let mut cells: BTreeMap<(usize, usize), Cell> = BTreeMap::new();
    for r in rows {
        let x: f64 = r[1 + xa].parse()?;
        let y: f64 = r[1 + ya].parse()?;
        let key = (value_index(xs, x), value_index(ys, y));
        let e = cells.entry(key).or_default();
        let class =
            Class::from_name(&r[ci]).ok_or_else(|| anyhow::anyhow!("unknown class `{}` in a sweep row", &r[ci]))?;
        *e.0.entry(class).or_default() += 1;
        e.1 += usize::from(&r[pi] == "1");
        e.2 += 1;
    }
    let root = BitMapBackend::new(path, (1100, 850)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let (nx, ny) = (xs.len() as f64, ys.len() as f64);
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("Prediction vs physics over {x_key} x {y_key}"), (FONT, 24))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5f64..nx - 0.5, -0.5f64..ny - 0.5)
        .map_err(pe)?;
    let xl = xs.clone();
    let yl = ys.clone();
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_key)
        .y_desc(y_key)
        .x_labels(xs.len().min(20))
        .y_labels(ys.len().min(20))
        .x_label_formatter(&move |v| xl.get(v.round().max(0.0) as usize).map_or(String::new(), |x| format!("{x}")))
        .y_label_formatter(&move |v| yl.get(v.round().max(0.0) as usize).map_or(String::new(), |y| format!("{y}")))
        .label_style((FONT, 15))
        .draw()
        .map_err(pe)?;
    let mut predicted_stable = BTreeMap::new();
    for (&(i, j), (counts, stable, total)) in &cells {
        let (class, _) = counts.iter().max_by_key(|(c, n)| (**n, std::cmp::Reverse(**c))).expect("non-empty cell");
        let (x, y) = (i as f64, j as f64);
        chart
            .draw_series([Rectangle::new([(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)], rgb(*class).mix(0.85).filled())])
            .map_err(pe)?;
        predicted_stable.insert((i, j), *stable * 2 >= *total);
    }
    // The predicted static boundary: edges between cells predicted stable and unstable.
    let mut edges = Vec::new();
    for (&(i, j), &s) in &predicted_stable {
        if let Some(&t) = predicted_stable.get(&(i + 1, j))
            && s != t
        {
            edges.push(vec![(i as f64 + 0.5, j as f64 - 0.5), (i as f64 + 0.5, j as f64 + 0.5)]);
        }
        if let Some(&t) = predicted_stable.get(&(i, j + 1))
            && s != t
        {
            edges.push(vec![(i as f64 - 0.5, j as f64 + 0.5), (i as f64 + 0.5, j as f64 + 0.5)]);
        }
    }
    let mut first = true;
    for e in edges {
        let s = chart.draw_series(LineSeries::new(e, BLACK.stroke_width(4))).map_err(pe)?;
        if first {
            s.label("static check: stable | unstable boundary")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.stroke_width(4)));
            first = false;
        }
    }
    for c in Class::ALL {
        if cells.values().any(|(counts, _, _)| counts.contains_key(&c)) {
            chart
                .draw_series([Rectangle::new([(-10.0, -10.0), (-9.0, -9.0)], rgb(c).filled())])
                .map_err(pe)?
                .label(c.name().replace('_', " "))
                .legend(move |(x, y)| Rectangle::new([(x, y - 7), (x + 18, y + 7)], rgb(c).filled()));
        }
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

/// The plan's smallest static margin (x) against the simulated largest torso tilt (y),
/// one point per simulated variant, coloured by class.
pub fn margin_vs_outcome(grid: &Grid, rows: &[Vec<String>], path: &Path) -> Result<()> {
    register_font();
    let (mi, ti, ci) = (column(grid, "predicted_min_margin_mm"), column(grid, "max_tilt_deg"), column(grid, "class"));
    let pts: Vec<(f64, f64, Class)> = rows
        .iter()
        .filter_map(|r| {
            let class = Class::from_name(&r[ci])?;
            Some((r[mi].parse().ok()?, r[ti].parse().ok()?, class))
        })
        .filter(|(m, t, _): &(f64, f64, Class)| m.is_finite() && t.is_finite())
        .collect();
    let root = BitMapBackend::new(path, (1100, 750)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let (mut x0, mut x1) = pts.iter().fold((0.0f64, 0.0f64), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let pad = ((x1 - x0) * 0.05).max(1.0);
    x0 -= pad;
    x1 += pad;
    let y1 = pts.iter().fold(10.0f64, |a, p| a.max(p.1)) * 1.05;
    let mut chart = ChartBuilder::on(&root)
        .caption("Static margin of the plan vs what physics did", (FONT, 24))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, 0f64..y1)
        .map_err(pe)?;
    chart
        .configure_mesh()
        .x_desc("predicted minimum static margin [mm] (< 0: the static check says unstable)")
        .y_desc("simulated maximum torso tilt [deg]")
        .label_style((FONT, 15))
        .draw()
        .map_err(pe)?;
    chart.draw_series(LineSeries::new([(0.0, 0.0), (0.0, y1)], BLACK.mix(0.6).stroke_width(2))).map_err(pe)?;
    for c in Class::ALL {
        let cp: Vec<_> = pts.iter().filter(|p| p.2 == c).map(|p| Circle::new((p.0, p.1), 6, rgb(c).filled())).collect();
        if cp.is_empty() {
            continue;
        }
        chart
            .draw_series(cp)
            .map_err(pe)?
            .label(c.name().replace('_', " "))
            .legend(move |(x, y)| Circle::new((x + 9, y), 6, rgb(c).filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.5))
        .label_font((FONT, 15))
        .draw()
        .map_err(pe)?;
    root.present().map_err(pe)?;
    Ok(())
}
