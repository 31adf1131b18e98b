//! PNG plots of a plan (plotters, bitmap backend, a bundled DejaVu Sans font so no
//! system font library is needed).

use anyhow::{Result, anyhow};
use biped_gait::{Plan, Support};
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Registers the bundled font with plotters (once).
pub fn register_font() {
    REGISTER.call_once(|| {
        // The bundled font is valid (a test renders every plot); failing here is a bug.
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).ok().expect("bundled font is valid");
    });
}

/// A plotters error as an anyhow error.
pub fn pe<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("plotting failed: {e}")
}

const LEFT_COLOUR: RGBColor = RGBColor(31, 119, 180);
const RIGHT_COLOUR: RGBColor = RGBColor(214, 39, 40);
const JOINT_COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Single-support intervals of the plan: (start, end, stance side).
fn single_support_intervals(plan: &Plan) -> Vec<(f64, f64, Support)> {
    let mut out: Vec<(f64, f64, Support)> = Vec::new();
    let s = &plan.samples;
    for (i, smp) in s.iter().enumerate() {
        if smp.support == Support::Both {
            continue;
        }
        // Extend half a sample either side so the shading covers the interval.
        let lo = if i > 0 { 0.5 * (s[i - 1].t_s + smp.t_s) } else { smp.t_s };
        let hi = if i + 1 < s.len() { 0.5 * (s[i + 1].t_s + smp.t_s) } else { smp.t_s };
        match out.last_mut() {
            Some(last) if last.2 == smp.support && (last.1 - lo).abs() < 1e-9 => last.1 = hi,
            _ => out.push((lo, hi, smp.support)),
        }
    }
    out
}

fn shade<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    plan: &Plan,
    y: (f64, f64),
) -> Result<()> {
    let intervals = single_support_intervals(plan);
    for (support, colour, label) in [
        (Support::Left, LEFT_COLOUR, "single support: left foot"),
        (Support::Right, RIGHT_COLOUR, "single support: right foot"),
    ] {
        let rects: Vec<_> = intervals
            .iter()
            .filter(|iv| iv.2 == support)
            .map(|&(a, b, _)| Rectangle::new([(a, y.0), (b, y.1)], colour.mix(0.10).filled()))
            .collect();
        if rects.is_empty() {
            continue;
        }
        chart
            .draw_series(rects)
            .map_err(pe)?
            .label(label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 18, y + 6)], colour.mix(0.25).filled()));
    }
    Ok(())
}

fn t_range(plan: &Plan) -> (f64, f64) {
    let t0 = plan.samples.first().map_or(0.0, |s| s.t_s);
    let t1 = plan.samples.last().map_or(1.0, |s| s.t_s);
    (t0, if t1 > t0 { t1 } else { t0 + 1.0 })
}

fn padded(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-3);
    (lo - pad, hi + pad)
}

/// stable_x, stable_y (top) and the margin (bottom) over time, single support shaded.
pub fn stability(plan: &Plan, path: &Path) -> Result<()> {
    register_font();
    let root = BitMapBackend::new(path, (1400, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let (top, bottom) = root.split_vertically(470);
    let (t0, t1) = t_range(plan);

    let mut c = ChartBuilder::on(&top)
        .caption(
            "Static stability: normalised COG position in the support polygon (0 = chord middle, ±1 = edge)",
            (FONT, 22),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(t0..t1, -1.4f64..1.4)
        .map_err(pe)?;
    c.configure_mesh().x_desc("time [s]").y_desc("stable_x / stable_y").label_style((FONT, 15)).draw().map_err(pe)?;
    shade(&mut c, plan, (-1.4, 1.4))?;
    for edge in [-1.0, 1.0] {
        c.draw_series(LineSeries::new([(t0, edge), (t1, edge)], BLACK.mix(0.5).stroke_width(1))).map_err(pe)?;
    }
    for (name, colour, f) in [
        ("stable_x (+ = ahead of the chord middle)", RGBColor(0, 90, 160), 0usize),
        ("stable_y (+ = left of the chord middle)", RGBColor(0, 150, 70), 1),
    ] {
        // Gaps where the value does not exist (the axis line misses the polygon).
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for s in &plan.samples {
            let v = if f == 0 { s.stability.stable_x } else { s.stability.stable_y };
            match v {
                Some(v) => runs.last_mut().expect("non-empty").push((s.t_s, v.clamp(-1.4, 1.4))),
                None => runs.push(Vec::new()),
            }
        }
        let mut first = true;
        for run in runs.into_iter().filter(|r| !r.is_empty()) {
            let series = c.draw_series(LineSeries::new(run, colour.stroke_width(2))).map_err(pe)?;
            if first {
                series
                    .label(name)
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2)));
                first = false;
            }
        }
    }
    c.configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font((FONT, 14))
        .draw()
        .map_err(pe)?;

    let margins_mm: Vec<(f64, f64)> = plan.samples.iter().map(|s| (s.t_s, s.stability.margin_m * 1e3)).collect();
    let (lo, hi) = padded(margins_mm.iter().map(|p| p.1).chain([0.0]));
    let mut c = ChartBuilder::on(&bottom)
        .caption("Static margin: distance of the COG to the support polygon's edge (+ inside, − outside)", (FONT, 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(t0..t1, lo..hi)
        .map_err(pe)?;
    c.configure_mesh().x_desc("time [s]").y_desc("margin [mm]").label_style((FONT, 15)).draw().map_err(pe)?;
    shade(&mut c, plan, (lo, hi))?;
    c.draw_series(LineSeries::new([(t0, 0.0), (t1, 0.0)], RED.mix(0.7).stroke_width(1))).map_err(pe)?;
    c.draw_series(LineSeries::new(margins_mm, BLACK.stroke_width(2)))
        .map_err(pe)?
        .label("margin")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BLACK.stroke_width(2)));
    c.configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font((FONT, 14))
        .draw()
        .map_err(pe)?;
    root.present().map_err(pe)?;
    Ok(())
}

/// Foot targets x, y, z over time, both legs, each in its own BBKS.
pub fn feet(plan: &Plan, path: &Path) -> Result<()> {
    register_font();
    let root = BitMapBackend::new(path, (1400, 1050)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let rows = root.split_evenly((3, 1));
    let (t0, t1) = t_range(plan);
    for (axis, area) in rows.iter().enumerate() {
        let name = ["x (forward)", "y (left)", "z (up)"][axis];
        let series: Vec<Vec<(f64, f64)>> = (0..2)
            .map(|leg| plan.samples.iter().map(|s| (s.t_s, s.legs[leg].target_in_bbks[axis] * 1e3)).collect())
            .collect();
        let (lo, hi) = padded(series.iter().flatten().map(|p| p.1));
        let mut c = ChartBuilder::on(area)
            .caption(format!("Foot target {name}, each foot in its own BBKS (hip frame)"), (FONT, 20))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(t0..t1, lo..hi)
            .map_err(pe)?;
        c.configure_mesh()
            .x_desc("time [s]")
            .y_desc(format!("{} [mm]", &name[..1]))
            .label_style((FONT, 14))
            .draw()
            .map_err(pe)?;
        shade(&mut c, plan, (lo, hi))?;
        let sp = &plan.support_points;
        for (leg, colour, label) in [(0usize, LEFT_COLOUR, "left foot"), (1, RIGHT_COLOUR, "right foot")] {
            c.draw_series(LineSeries::new(series[leg].clone(), colour.stroke_width(2)))
                .map_err(pe)?
                .label(label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2)));
            let pts = if leg == 0 { &sp.left } else { &sp.right };
            c.draw_series(sp.t_s.iter().zip(pts).map(|(t, p)| Circle::new((*t, p[axis] * 1e3), 4, colour.filled())))
                .map_err(pe)?;
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font((FONT, 13))
            .draw()
            .map_err(pe)?;
    }
    root.present().map_err(pe)?;
    Ok(())
}

/// Joint angles over time, one panel per leg, with the names the URDF uses.
pub fn joints(plan: &Plan, joint_names: &[[String; 6]; 2], path: &Path) -> Result<()> {
    register_font();
    let root = BitMapBackend::new(path, (1400, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(pe)?;
    let rows = root.split_evenly((2, 1));
    let (t0, t1) = t_range(plan);
    for (leg, area) in rows.iter().enumerate() {
        let side = ["left", "right"][leg];
        let (lo, hi) = padded(plan.samples.iter().flat_map(|s| s.legs[leg].q.iter().map(|q| q.to_degrees())));
        let mut c = ChartBuilder::on(area)
            .caption(format!("Joint angles delta, {side} leg (IK of the foot targets)"), (FONT, 20))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .right_y_label_area_size(10)
            .build_cartesian_2d(t0..t1, lo..hi)
            .map_err(pe)?;
        c.configure_mesh().x_desc("time [s]").y_desc("angle [deg]").label_style((FONT, 14)).draw().map_err(pe)?;
        shade(&mut c, plan, (lo, hi))?;
        for k in 0..6 {
            let colour = JOINT_COLOURS[k];
            let pts: Vec<(f64, f64)> = plan.samples.iter().map(|s| (s.t_s, s.legs[leg].q[k].to_degrees())).collect();
            c.draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                .map_err(pe)?
                .label(joint_names[leg][k].clone())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2)));
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font((FONT, 13))
            .draw()
            .map_err(pe)?;
    }
    root.present().map_err(pe)?;
    Ok(())
}
