//! Benchmarks of the gait maths, named after the thesis's PDA timings
//! (spec section 9: 2007 HP iPaq hx2490, no FPU).
//!
//! Run with `cargo bench -p biped-gait --bench gait_math`.

use std::hint::black_box;

use biped_gait::{GaitParams, Interpolation, convex_hull, sample, static_stability_of_feet, support_points};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Point2;

/// Table 5.4 contact rectangle (mm, foot frame) at `origin_mm` in UKKS, yawed; metres.
fn foot(origin_mm: [f64; 2], yaw_deg: f64) -> [Point2<f64>; 4] {
    let (s, c) = yaw_deg.to_radians().sin_cos();
    [(98.5, -27.0), (98.5, 27.0), (-28.5, 27.0), (-28.5, -27.0)]
        .map(|(x, y)| Point2::new((origin_mm[0] + c * x - s * y) / 1000.0, (origin_mm[1] + s * x + c * y) / 1000.0))
}

fn gait_math(c: &mut Criterion) {
    let thesis = GaitParams::thesis();
    // Thesis: "gait for two steps 0.33 ms".
    c.bench_function("support_points thesis set (4 steps, 17 points)", |b| {
        b.iter(|| support_points(black_box(&thesis), None).unwrap())
    });

    // Two steps: 9 support points per foot; 4 s / 99 gives exactly 100 samples.
    let two_steps = GaitParams { steps: 2, ..GaitParams::thesis() };
    let sp = support_points(&two_steps, None).unwrap();
    let dt_s = 4.0 / 99.0;
    assert_eq!(sample(&sp, Interpolation::Cubic, dt_s).unwrap().len(), 100);
    // Thesis: "cubic spline, 9 support points to 100 samples 17.96 ms".
    c.bench_function("cubic spline 9 points -> 100 samples, x y z both feet", |b| {
        b.iter(|| sample(black_box(&sp), Interpolation::Cubic, black_box(dt_s)).unwrap())
    });
    // Thesis: "B-spline, same 19.43 ms" (here re-sampled on the time grid).
    c.bench_function("B-spline 9 points -> 100 samples, x y z both feet", |b| {
        b.iter(|| sample(black_box(&sp), Interpolation::BSpline, black_box(dt_s)).unwrap())
    });

    // Lowered zero pose: foot origins at UKKS (-7.7, +/-40.5) mm; yawed a little
    // so that no corner order is special.
    let left = foot([-7.7, 40.5], 10.0);
    let right = foot([-7.7, -40.5], -10.0);
    let corners: Vec<Point2<f64>> = left.iter().chain(&right).copied().collect();
    // Thesis: "convex hull 1.44 ms".
    c.bench_function("convex hull of 8 foot corners", |b| b.iter(|| convex_hull(black_box(&corners))));

    let cog = Point2::new(-0.005, 0.0);
    // Thesis: "stability, two feet down 4.24 ms; one foot 3.46 ms" (hull + test).
    c.bench_function("static stability, one foot (hull + test)", |b| {
        b.iter(|| static_stability_of_feet(Some(black_box(&left)), None, black_box(cog)))
    });
    c.bench_function("static stability, two feet (hull + test)", |b| {
        b.iter(|| static_stability_of_feet(Some(black_box(&left)), Some(black_box(&right)), black_box(cog)))
    });
}

criterion_group!(benches, gait_math);
criterion_main!(benches);
