//! Sweep pictures: a class map over two axes with every predictor's boundary
//! ([`draw_predictor_boundaries`]), where two engines disagree
//! ([`engines_map`]), and the static margin against the simulated outcome.

use crate::report::plots::{pe, register_font};
use crate::sweep::predictors::{PREDICTORS, verdicts};
use crate::sweep::{Class, Grid, SweepSpec, column};
use anyhow::{Context as _, Result, bail};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// Per map cell: the count of each class, and all variants.
type Cell = (BTreeMap<Class, usize>, usize);

/// A map cell: (index on the x axis, index on the y axis).
pub type CellIndex = (usize, usize);

/// A chart in map coordinates: cell (i, j) is the square centred on (i, j),
/// from i - 0.5 to i + 0.5 and j - 0.5 to j + 0.5 ([`class_map`]'s).
pub type MapChart<'a, 'b, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

const FONT: &str = "sans-serif";

fn rgb(c: Class) -> RGBColor {
    let (r, g, b) = c.rgb();
    RGBColor(r, g, b)
}

fn value_index(values: &[f64], v: f64) -> usize {
    values.iter().position(|x| (x - v).abs() <= 1e-9 * x.abs().max(1.0)).expect("row value is on the axis")
}

/// The two axes' indices in the grid for `--map X,Y`.
fn map_axes(grid: &Grid, x_key: &str, y_key: &str) -> Result<(usize, usize)> {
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
    Ok((xa, ya))
}

/// The map cell of a sweep row.
fn cell_of(grid: &Grid, row: &[String], xa: usize, ya: usize) -> Result<CellIndex> {
    let x: f64 = row[1 + xa].parse()?;
    let y: f64 = row[1 + ya].parse()?;
    Ok((value_index(&grid.axes[xa].values, x), value_index(&grid.axes[ya].values, y)))
}

/// One predictor's verdict per map cell, and how its boundary is drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictorBoundary {
    /// The predictor's name ([`PREDICTORS`]).
    pub predictor: &'static str,
    /// Legend text.
    pub label: String,
    /// Line colour.
    pub colour: RGBColor,
    /// Shift of the line off the cell edge, in cells (so that boundaries on
    /// the same edge are drawn side by side, not on top of each other).
    pub offset: f64,
    /// Per cell: predicted stable (the majority of the cell's variants,
    /// ties stable, where other axes vary).
    pub cells: BTreeMap<CellIndex, bool>,
}

/// Line colour, shift and legend text per predictor, in [`PREDICTORS`] order.
const PREDICTOR_STYLE: [(RGBColor, f64, &str); 4] = [
    (RGBColor(0, 0, 0), -0.18, "static check (COG margin = 0)"),
    (RGBColor(0, 110, 255), -0.06, "planned ZMP (margin = 0)"),
    (RGBColor(255, 130, 0), 0.06, "cart-table ZMP (margin = 0)"),
    (RGBColor(0, 215, 215), 0.18, "static and ZMP"),
];

/// A cell edge where a predictor's verdict changes: its two end points in
/// map coordinates, and whether it is vertical (between x neighbours).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryEdge {
    /// End points, map coordinates.
    pub from: (f64, f64),
    /// End points, map coordinates.
    pub to: (f64, f64),
    /// Between cells (i, j) and (i + 1, j) (else (i, j) and (i, j + 1)).
    pub vertical: bool,
}

/// Every edge between two neighbouring cells (sharing a side) whose verdicts
/// differ. Cells without a verdict have no edges.
pub fn boundary_edges(cells: &BTreeMap<CellIndex, bool>) -> Vec<BoundaryEdge> {
    let mut edges = Vec::new();
    for (&(i, j), &s) in cells {
        let (x, y) = (i as f64, j as f64);
        if cells.get(&(i + 1, j)).is_some_and(|&t| t != s) {
            edges.push(BoundaryEdge { from: (x + 0.5, y - 0.5), to: (x + 0.5, y + 0.5), vertical: true });
        }
        if cells.get(&(i, j + 1)).is_some_and(|&t| t != s) {
            edges.push(BoundaryEdge { from: (x - 0.5, y + 0.5), to: (x + 0.5, y + 0.5), vertical: false });
        }
    }
    edges
}

/// Every predictor's boundary on the map over `x_key`, `y_key` ([`PREDICTORS`]:
/// static from the rows, the others by planning each variant again; see
/// [`verdicts`]). Infeasible plans (IK or joint-range violations, never
/// simulated) have no verdict, nor have rows the predictors cannot judge: a
/// cell of only those has no boundary.
pub fn predictor_boundaries(
    spec: &SweepSpec,
    rows: &[Vec<String>],
    x_key: &str,
    y_key: &str,
) -> Result<Vec<PredictorBoundary>> {
    let grid = &spec.grid;
    let (xa, ya) = map_axes(grid, x_key, y_key)?;
    let ci = column(grid, "class");
    let judged = |r: &[String]| r[ci] != Class::InfeasiblePlan.name();
    let (vs, _) = verdicts(spec, rows, judged).map_err(anyhow::Error::msg)?;
    // Per cell and predictor: (stable, judged).
    let mut counts: BTreeMap<CellIndex, [(usize, usize); 4]> = BTreeMap::new();
    for v in &vs {
        let e = counts.entry(cell_of(grid, &rows[v.row], xa, ya)?).or_default();
        for (k, &ok) in v.stable.iter().enumerate() {
            e[k].0 += usize::from(ok);
            e[k].1 += 1;
        }
    }
    Ok(PREDICTORS
        .iter()
        .zip(PREDICTOR_STYLE)
        .enumerate()
        .map(|(k, (&predictor, (colour, offset, label)))| PredictorBoundary {
            predictor,
            label: label.to_string(),
            colour,
            offset,
            cells: counts.iter().map(|(&c, n)| (c, n[k].0 * 2 >= n[k].1)).collect(),
        })
        .collect())
}

/// The axes of a map in cell coordinates: cell `i` of an axis at `i`, labelled
/// with the axis value, the keys as axis titles (the class, P(fall) and MuJoCo maps).
pub fn draw_cell_axes<DB: DrawingBackend>(
    chart: &mut MapChart<'_, '_, DB>,
    xs: &[f64],
    ys: &[f64],
    x_key: &str,
    y_key: &str,
) -> Result<()> {
    let (xl, yl) = (xs.to_vec(), ys.to_vec());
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
    Ok(())
}

/// A map's chart on `area`: cell `i` of the x axis at `i` (from `i - 0.5` to
/// `i + 0.5`), the same for y, with `title` and the axes ([`draw_cell_axes`]).
pub fn cell_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    title: &str,
    xs: &[f64],
    ys: &[f64],
    x_key: &str,
    y_key: &str,
) -> Result<MapChart<'a, 'a, DB>> {
    let (nx, ny) = (xs.len() as f64, ys.len() as f64);
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 24))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5f64..nx - 0.5, -0.5f64..ny - 0.5)
        .map_err(pe)?;
    draw_cell_axes(&mut chart, xs, ys, x_key, y_key)?;
    Ok(chart)
}

/// `c` at 85 % over white: how the maps' cells were drawn (`mix(0.85)` on a
/// white chart), as an opaque colour.
fn blend(c: RGBColor) -> RGBColor {
    let m = |v: u8| (0.85 * f64::from(v) + 0.15 * 255.0).round() as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
}

/// A map's cell at (x, y), filled with `colour`, with a thin white border so
/// that neighbouring cells of one class stay apart.
pub fn draw_cell<DB: DrawingBackend>(chart: &mut MapChart<'_, '_, DB>, x: f64, y: f64, colour: RGBColor) -> Result<()> {
    let corners = [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)];
    chart.draw_series([Rectangle::new(corners, colour.filled())]).map_err(pe)?;
    chart.draw_series([Rectangle::new(corners, WHITE.stroke_width(2))]).map_err(pe)?;
    Ok(())
}

/// Draws each predictor's boundary on `chart` (map coordinates, see
/// [`MapChart`]): every cell edge where its verdict changes
/// ([`boundary_edges`]), a line in its colour over a white halo, shifted by
/// its offset so that coinciding boundaries stay visible; each with an edge on
/// this map gets a legend
/// entry (drawn by the caller's `configure_series_labels`), also when it
/// has no edge on this map ("no boundary" then).
pub fn draw_predictor_boundaries<DB: DrawingBackend>(
    chart: &mut MapChart<'_, '_, DB>,
    boundaries: &[PredictorBoundary],
) -> Result<()> {
    const WIDTH: u32 = 4;
    let shifted = |b: &PredictorBoundary, e: &BoundaryEdge| {
        let (dx, dy) = if e.vertical { (b.offset, 0.0) } else { (0.0, b.offset) };
        vec![(e.from.0 + dx, e.from.1 + dy), (e.to.0 + dx, e.to.1 + dy)]
    };
    // Every halo first, so that no halo cuts another predictor's line.
    for b in boundaries {
        for e in &boundary_edges(&b.cells) {
            chart.draw_series(LineSeries::new(shifted(b, e), WHITE.stroke_width(WIDTH + 4))).map_err(pe)?;
        }
    }
    for b in boundaries {
        let edges = boundary_edges(&b.cells);
        for e in &edges {
            chart.draw_series(LineSeries::new(shifted(b, e), b.colour.stroke_width(WIDTH))).map_err(pe)?;
        }
        if edges.is_empty() {
            continue;
        }
        let colour = b.colour;
        // An invisible element carries the legend entry.
        chart
            .draw_series(std::iter::once(PathElement::new(vec![(-10.0, -10.0), (-10.0, -10.0)], TRANSPARENT)))
            .map_err(pe)?
            .label(b.label.clone())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], colour.stroke_width(WIDTH)));
    }
    if boundaries.iter().all(|b| boundary_edges(&b.cells).is_empty()) {
        // One line instead of one per predictor saying it has none.
        chart
            .draw_series(std::iter::once(PathElement::new(vec![(-10.0, -10.0), (-10.0, -10.0)], TRANSPARENT)))
            .map_err(pe)?
            .label("no predictor changes its verdict on this map")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], TRANSPARENT));
    }
    Ok(())
}

/// A map over axes `x_key` and `y_key` coloured by class (cells where other
/// axes vary show the most frequent class), with every predictor's
/// stable/unstable boundary ([`predictor_boundaries`],
/// [`draw_predictor_boundaries`]) and a legend to the right of the cells.
pub fn class_map(spec: &SweepSpec, rows: &[Vec<String>], x_key: &str, y_key: &str, path: &Path) -> Result<()> {
    register_font();
    let grid = &spec.grid;
    let (xa, ya) = map_axes(grid, x_key, y_key)?;
    let (xs, ys) = (&grid.axes[xa].values, &grid.axes[ya].values);
    let ci = column(grid, "class");
    let ti = column(grid, "fall_time_s");
    let mut cells: BTreeMap<CellIndex, Cell> = BTreeMap::new();
    let mut fall_times: BTreeMap<CellIndex, Vec<f64>> = BTreeMap::new();
    let labels = xs.len() <= 12 && ys.len() <= 16;
    for r in rows {
        let at = cell_of(grid, r, xa, ya)?;
        if let Ok(t) = r[ti].parse::<f64>() {
            fall_times.entry(at).or_default().push(t);
        }
        let e = cells.entry(at).or_default();
        let class =
            Class::from_name(&r[ci]).ok_or_else(|| anyhow::anyhow!("unknown class `{}` in a sweep row", &r[ci]))?;
        *e.0.entry(class).or_default() += 1;
        e.1 += 1;
    }
    let boundaries = predictor_boundaries(spec, rows, x_key, y_key)?;
    let root = BitMapBackend::new(path, (1500, 850)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let (cells_area, legend_area) = root.split_horizontally(1090);
    let mut chart =
        cell_chart(&cells_area, &format!("Prediction vs physics over {x_key} x {y_key}"), xs, ys, x_key, y_key)?;
    for (&(i, j), (counts, _)) in &cells {
        let (class, _) = counts.iter().max_by_key(|(c, n)| (**n, std::cmp::Reverse(**c))).expect("non-empty cell");
        let (x, y) = (i as f64, j as f64);
        draw_cell(&mut chart, x, y, blend(rgb(*class)))?;
        // The cell's fall time (the median over its variants that fell), where it fits.
        let mut falls = fall_times.get(&(i, j)).cloned().unwrap_or_default();
        if labels && !falls.is_empty() {
            falls.sort_by(f64::total_cmp);
            let style =
                TextStyle::from((FONT, 15).into_font()).color(&WHITE).pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Center,
                ));
            let text = format!("fell {:.2} s", falls[falls.len() / 2]);
            chart.draw_series([Text::new(text, (x, y), style)]).map_err(pe)?;
        }
    }
    draw_predictor_boundaries(&mut chart, &boundaries)?;
    let classes: Vec<Class> =
        Class::ALL.into_iter().filter(|c| cells.values().any(|(counts, _)| counts.contains_key(c))).collect();
    legend(&legend_area, &classes, &boundaries)?;
    root.present().map_err(pe)?;
    Ok(())
}

/// The map's legend in its own area: the classes present, then the predictors' lines.
fn legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, classes: &[Class], b: &[PredictorBoundary]) -> Result<()> {
    let text = |s: &str, y: i32, size: u32| Text::new(s.to_string(), (44, y - 8), (FONT, size).into_font());
    let mut y = 70;
    area.draw(&Text::new("cell: class (most frequent)", (10, y - 30), (FONT, 17).into_font())).map_err(pe)?;
    for &c in classes {
        area.draw(&Rectangle::new([(10, y - 9), (34, y + 9)], rgb(c).mix(0.85).filled())).map_err(pe)?;
        area.draw(&text(&c.name().replace('_', " "), y, 16)).map_err(pe)?;
        y += 30;
    }
    y += 40;
    area.draw(&Text::new("line: where the prediction", (10, y - 38), (FONT, 17).into_font())).map_err(pe)?;
    area.draw(&Text::new("changes (stable | unstable)", (10, y - 18), (FONT, 17).into_font())).map_err(pe)?;
    y += 10;
    let drawn: Vec<&PredictorBoundary> = b.iter().filter(|p| !boundary_edges(&p.cells).is_empty()).collect();
    if drawn.is_empty() {
        area.draw(&text("none: no predictor changes", y, 16)).map_err(pe)?;
        area.draw(&text("its verdict on this map", y + 20, 16)).map_err(pe)?;
    }
    for p in drawn {
        area.draw(&PathElement::new([(8, y), (36, y)], WHITE.stroke_width(8))).map_err(pe)?;
        area.draw(&PathElement::new([(10, y), (34, y)], p.colour.stroke_width(4))).map_err(pe)?;
        area.draw(&text(&p.label, y, 16)).map_err(pe)?;
        y += 30;
    }
    Ok(())
}

/// Cell colours of [`engines_map`]: every variant agrees, some disagree, none has
/// a verdict from both engines.
const AGREE: RGBColor = RGBColor(46, 160, 67);
const DISAGREE: RGBColor = RGBColor(214, 39, 40);
const NO_VERDICT: RGBColor = RGBColor(150, 150, 150);

/// Per map cell (axes `xa`, `ya` of the grid): how many variants the engines
/// agree on, disagree on, and have no verdict from both for (the
/// `engines_agree` column: `1`, `0`, empty).
pub fn engine_cells(
    spec: &SweepSpec,
    rows: &[Vec<String>],
    xa: usize,
    ya: usize,
) -> Result<BTreeMap<CellIndex, [usize; 3]>> {
    let h = crate::sweep::header_for(spec);
    let Some(ai) = h.iter().position(|c| c == "engines_agree") else {
        bail!("an engines map needs a sweep run with --engine both");
    };
    let mut cells: BTreeMap<CellIndex, [usize; 3]> = BTreeMap::new();
    for r in rows {
        let k = match r[ai].as_str() {
            "1" => 0,
            "0" => 1,
            _ => 2,
        };
        cells.entry(cell_of(&spec.grid, r, xa, ya)?).or_default()[k] += 1;
    }
    Ok(cells)
}

/// Where the engines disagree (`--engine both`): per cell of `x_key` x `y_key`,
/// green when every variant with a verdict from both engines agrees, red when
/// any disagrees (the cell says how many of how many), grey when no variant has
/// a verdict from both (an infeasible plan, a failed run). Agreement is the
/// `engines_agree` column ([`crate::sweep::engines_agree`]).
pub fn engines_map(spec: &SweepSpec, rows: &[Vec<String>], x_key: &str, y_key: &str, path: &Path) -> Result<()> {
    let grid = &spec.grid;
    let (xa, ya) = map_axes(grid, x_key, y_key)?;
    let cells = engine_cells(spec, rows, xa, ya)?;
    let drawn = cells.iter().map(|(&c, &[agree, disagree, _])| {
        let colour = match (agree, disagree) {
            (_, d) if d > 0 => DISAGREE,
            (a, _) if a > 0 => AGREE,
            _ => NO_VERDICT,
        };
        let judged = agree + disagree;
        (c, colour, if judged == 0 { "-".to_string() } else { format!("{agree}/{judged}") })
    });
    agreement_map(
        grid,
        (xa, ya),
        &format!("rapier vs MuJoCo over {x_key} x {y_key}"),
        drawn.collect(),
        &[(AGREE, "all agree"), (DISAGREE, "some disagree"), (NO_VERDICT, "no verdict from both")],
        &[
            "number: variants that agree /",
            "variants with both verdicts",
            "agree: same fell, no blow-up,",
            "fall times within 0.25 s",
        ],
        path,
    )
}

/// Per map cell (axes `xa`, `ya`): of the convergence cells in it
/// ([`crate::sweep::convergence_summary`]: the variants that differ only in
/// the step), how many converged in both engines and agree, converged and
/// disagree, and did not converge in at least one engine.
pub fn convergence_cells(
    spec: &SweepSpec,
    rows: &[Vec<String>],
    xa: usize,
    ya: usize,
) -> Result<BTreeMap<CellIndex, [usize; 3]>> {
    let Some(c) = crate::sweep::convergence_summary(spec, rows) else {
        bail!("a convergence map needs a sweep with a {} axis of two or more steps", crate::sweep::DT_AXIS);
    };
    if spec.engine.as_deref() != Some("both") {
        bail!("a convergence map needs a sweep run with --engine both");
    }
    let g = &spec.grid;
    let index = |axis: usize, cell: &serde_json::Value| -> Result<usize> {
        let v = cell["others"][&g.axes[axis].key].as_f64().context("a cell without the axis")?;
        g.axes[axis].values.iter().position(|x| *x == v).context("a value not on the axis")
    };
    let mut cells: BTreeMap<CellIndex, [usize; 3]> = BTreeMap::new();
    for cell in c["by_cell"].as_array().into_iter().flatten() {
        let k = match cell.get("engines_agree").and_then(serde_json::Value::as_bool) {
            Some(true) => 0,
            Some(false) => 1,
            None => 2,
        };
        cells.entry((index(xa, cell)?, index(ya, cell)?)).or_default()[k] += 1;
    }
    Ok(cells)
}

/// Where the verdicts converge in the step and whether the engines agree
/// there (`--engine both` with a [`crate::sweep::DT_AXIS`] axis): per cell of
/// `x_key` x `y_key`, green when every convergence cell in it converged in
/// both engines and they agree, red when any converged one disagrees, amber
/// when any did not converge (the verdict is then not a verdict).
pub fn convergence_map(spec: &SweepSpec, rows: &[Vec<String>], x_key: &str, y_key: &str, path: &Path) -> Result<()> {
    let grid = &spec.grid;
    let (xa, ya) = map_axes(grid, x_key, y_key)?;
    let cells = convergence_cells(spec, rows, xa, ya)?;
    let drawn = cells.iter().map(|(&c, &[agree, disagree, open])| {
        let colour = if disagree > 0 {
            DISAGREE
        } else if open > 0 {
            NOT_CONVERGED
        } else {
            AGREE
        };
        let text = if open > 0 {
            format!("{agree}/{} ({open} nc)", agree + disagree)
        } else {
            format!("{agree}/{}", agree + disagree)
        };
        (c, colour, text)
    });
    agreement_map(
        grid,
        (xa, ya),
        &format!("converged in the step, and rapier vs MuJoCo, over {x_key} x {y_key}"),
        drawn.collect(),
        &[(AGREE, "converged, agree"), (DISAGREE, "converged, disagree"), (NOT_CONVERGED, "not converged (nc)")],
        &[
            "number: converged cells that agree /",
            "converged in both engines; nc: not",
            "converged in one at least (the verdict",
            "moves with the step: no verdict)",
        ],
        path,
    )
}

/// Amber: a verdict that moves with the step.
const NOT_CONVERGED: RGBColor = RGBColor(230, 150, 20);

/// Draws a map of cells, each with its colour and label, and a legend.
fn agreement_map(
    grid: &Grid,
    (xa, ya): (usize, usize),
    title: &str,
    cells: Vec<(CellIndex, RGBColor, String)>,
    legend: &[(RGBColor, &str)],
    notes: &[&str],
    path: &Path,
) -> Result<()> {
    register_font();
    let (xs, ys) = (&grid.axes[xa].values, &grid.axes[ya].values);
    let root = BitMapBackend::new(path, (1500, 850)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let (cells_area, legend_area) = root.split_horizontally(1090);
    let (x_key, y_key) = (&grid.axes[xa].key, &grid.axes[ya].key);
    let mut chart = cell_chart(&cells_area, title, xs, ys, x_key, y_key)?;
    let label_size = (28.0 - 1.2 * xs.len().max(ys.len()) as f64).clamp(11.0, 22.0) as u32;
    for ((i, j), colour, text) in cells {
        let (x, y) = (i as f64, j as f64);
        draw_cell(&mut chart, x, y, blend(colour))?;
        let style =
            TextStyle::from((FONT, label_size).into_font()).color(&WHITE).pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            ));
        chart.draw_series([Text::new(text, (x, y), style)]).map_err(pe)?;
    }
    let text = |s: &str, y: i32, size: u32| Text::new(s.to_string(), (44, y - 8), (FONT, size).into_font());
    let mut y = 70;
    legend_area.draw(&Text::new("cell: the engines' verdicts", (10, y - 30), (FONT, 17).into_font())).map_err(pe)?;
    for (c, label) in legend {
        legend_area.draw(&Rectangle::new([(10, y - 9), (34, y + 9)], c.mix(0.85).filled())).map_err(pe)?;
        legend_area.draw(&text(label, y, 16)).map_err(pe)?;
        y += 30;
    }
    y += 20;
    for line in notes {
        legend_area.draw(&Text::new(line.to_string(), (10, y), (FONT, 16).into_font())).map_err(pe)?;
        y += 22;
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn edge(from: (f64, f64), to: (f64, f64), vertical: bool) -> BoundaryEdge {
        BoundaryEdge { from, to, vertical }
    }

    fn sorted(mut e: Vec<BoundaryEdge>) -> Vec<BoundaryEdge> {
        e.sort_by(|a, b| a.from.partial_cmp(&b.from).unwrap().then(a.to.partial_cmp(&b.to).unwrap()));
        e
    }

    #[test]
    fn boundary_edges_of_a_hand_made_3x3_grid() {
        // Verdicts (x to the right, y up; T = predicted stable):
        //   y = 2:  T T F
        //   y = 1:  T F F
        //   y = 0:  T T T
        // The stable/unstable boundary, edge by edge (drawn by hand):
        // between (0,1)|(1,1) and (1,2)|(2,2) vertically; below and above
        // (1,1), below (2,1) horizontally. Equal neighbours give none.
        let rows = [[true, true, true], [true, false, false], [true, true, false]];
        let cells: BTreeMap<CellIndex, bool> = (0..3).flat_map(|j| (0..3).map(move |i| ((i, j), rows[j][i]))).collect();
        let expect = vec![
            edge((0.5, 0.5), (0.5, 1.5), true),
            edge((0.5, 0.5), (1.5, 0.5), false),
            edge((0.5, 1.5), (1.5, 1.5), false),
            edge((1.5, 0.5), (2.5, 0.5), false),
            edge((1.5, 1.5), (1.5, 2.5), true),
        ];
        assert_eq!(sorted(boundary_edges(&cells)), expect);

        // A cell without a verdict has no edges: drop (2, 2), and the edge
        // between (1, 2) and it goes; nothing else changes.
        let mut holed = cells.clone();
        holed.remove(&(2, 2));
        let without: Vec<_> = expect.iter().copied().filter(|e| e.from != (1.5, 1.5)).collect();
        assert_eq!(sorted(boundary_edges(&holed)), without);

        // One verdict everywhere: no boundary.
        let uniform: BTreeMap<CellIndex, bool> = cells.keys().map(|&c| (c, false)).collect();
        assert!(boundary_edges(&uniform).is_empty());
    }

    #[test]
    fn engine_cells_count_agreement_per_cell() {
        // A 2 x 2 grid with a third axis of two values, so each cell holds two
        // variants; agreement set by hand per variant.
        let grid =
            Grid::parse(&["friction=0.5,0.8".into(), "torso_mass_scale=1.0,1.2".into(), "steps=1,2".into()]).unwrap();
        let spec = SweepSpec {
            base_source: "test".into(),
            base_toml: String::new(),
            grid: grid.clone(),
            samples: None,
            engine: Some("both".into()),
        };
        let h = crate::sweep::header_for(&spec);
        let ai = h.iter().position(|c| c == "engines_agree").unwrap();
        // Variant order: friction slowest, steps fastest.
        let agree = ["1", "1", "1", "0", "", "", "0", ""];
        let rows: Vec<Vec<String>> = (0..grid.len())
            .map(|v| {
                let mut r = vec![String::new(); h.len()];
                r[0] = v.to_string();
                for (k, x) in grid.variant(v).iter().enumerate() {
                    r[1 + k] = x.to_string();
                }
                r[ai] = agree[v].to_string();
                r
            })
            .collect();
        let cells = engine_cells(&spec, &rows, 0, 1).unwrap();
        // Cell (friction index, torso index): [agree, disagree, no verdict].
        assert_eq!(cells[&(0, 0)], [2, 0, 0]);
        assert_eq!(cells[&(0, 1)], [1, 1, 0]);
        assert_eq!(cells[&(1, 0)], [0, 0, 2]);
        assert_eq!(cells[&(1, 1)], [0, 1, 1]);
        // Without --engine both there is nothing to map.
        let rapier = SweepSpec { engine: None, ..spec };
        assert!(engine_cells(&rapier, &rows, 0, 1).is_err());
    }

    #[test]
    fn convergence_cells_count_per_map_cell() {
        // friction x torso map, a dt axis of two steps; per variant (friction,
        // torso, dt slowest to fastest) rapier's and MuJoCo's fall times.
        let grid =
            Grid::parse(&["friction=0.5,0.8".into(), "torso_mass_scale=1.0,1.2".into(), "sim_dt_ms=0.5,0.25".into()])
                .unwrap();
        let spec = SweepSpec {
            base_source: "test".into(),
            base_toml: String::new(),
            grid: grid.clone(),
            samples: None,
            engine: Some("both".into()),
        };
        let h = crate::sweep::header_for(&spec);
        let c = |name: &str| h.iter().position(|x| x == name).unwrap();
        // (rapier fall time, MuJoCo fall time) per variant; "" = walks.
        let runs = [
            ("1.0", "1.1"),
            ("1.05", "1.1"), // 0.5 / 1.0: converged, agree
            ("1.0", "2.0"),
            ("1.0", "2.0"), // 0.5 / 1.2: converged, disagree (1 s apart)
            ("1.0", "1.0"),
            ("2.0", "1.0"), // 0.8 / 1.0: rapier not converged
            ("", ""),
            ("", ""), // 0.8 / 1.2: both walk: converged, agree
        ];
        let rows: Vec<Vec<String>> = runs
            .iter()
            .enumerate()
            .map(|(v, (rt, mt))| {
                let mut r = vec![String::new(); h.len()];
                r[0] = v.to_string();
                for (k, x) in grid.variant(v).iter().enumerate() {
                    r[1 + k] = x.to_string();
                }
                let fell = |t: &str| if t.is_empty() { "0" } else { "1" };
                r[c("fell")] = fell(rt).into();
                r[c("fall_time_s")] = rt.to_string();
                r[c("numerical_failure")] = "0".into();
                r[c("mujoco_fell")] = fell(mt).into();
                r[c("mujoco_fall_time_s")] = mt.to_string();
                r[c("mujoco_numerical_failure")] = "0".into();
                let agree = rt.is_empty() == mt.is_empty()
                    && (rt.is_empty() || (rt.parse::<f64>().unwrap() - mt.parse::<f64>().unwrap()).abs() <= 0.25);
                r[c("engines_agree")] = if agree { "1" } else { "0" }.into();
                r
            })
            .collect();
        let cells = convergence_cells(&spec, &rows, 0, 1).unwrap();
        assert_eq!(cells[&(0, 0)], [1, 0, 0]);
        assert_eq!(cells[&(0, 1)], [0, 1, 0]);
        assert_eq!(cells[&(1, 0)], [0, 0, 1]);
        assert_eq!(cells[&(1, 1)], [1, 0, 0]);
        // Without the dt axis or without both engines: refused.
        let flat = SweepSpec { grid: Grid::parse(&["friction=0.5,0.8".into()]).unwrap(), ..spec.clone() };
        assert!(convergence_cells(&flat, &rows[..2], 0, 0).is_err());
    }
}
