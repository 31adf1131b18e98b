//! The planned ZMP on the thesis's gaits: what the dynamic prediction says
//! about plans the static check accepts.
//!
//! `cargo test -p biped-gait --test zmp_thesis -- --nocapture` prints the figures.

use biped_gait::{Interpolation, PlanConfig, Support, plan, planned_zmp, zmp::min_zmp_margin_m, zmp_stable};
use biped_model::Robot;

fn figures(step_duration_s: f64, interp: Interpolation) -> (f64, f64, f64, bool, f64) {
    let robot = Robot::thesis();
    let mut cfg = PlanConfig { interp, ..PlanConfig::thesis() };
    cfg.params.step_duration_s = step_duration_s;
    let p = plan(&robot, &cfg).unwrap();
    let z = planned_zmp(&robot, &p).unwrap().unwrap();
    let max_gap = z.iter().map(|z| z.gap_m).fold(0.0, f64::max);
    let max_single_gap =
        p.samples.iter().zip(&z).filter(|(s, _)| s.support != Support::Both).map(|(_, z)| z.gap_m).fold(0.0, f64::max);
    (p.min_margin_m(), min_zmp_margin_m(&z), max_gap, zmp_stable(&z), max_single_gap)
}

/// Not a test: prints the figures the README quotes (it asserts nothing, so it
/// does not run with the tests). `cargo test -p biped-gait --test zmp_thesis --
/// --ignored --nocapture print_figures`.
#[test]
#[ignore = "prints figures, asserts nothing: run with --ignored --nocapture"]
fn print_figures() {
    for interp in [Interpolation::Cubic, Interpolation::CubicClamped, Interpolation::BSpline] {
        for t in [0.5, 1.0, 1.5, 1.8, 2.0, 3.0, 4.0] {
            let (m, zm, gap, ok, sgap) = figures(t, interp);
            println!(
                "{interp:>14} t {t:>4} s: static min {:>7.2} mm, zmp min {:>8.2} mm, max gap {:>7.2} mm (single support {:>7.2}), zmp_stable {ok}",
                m * 1e3,
                zm * 1e3,
                gap * 1e3,
                sgap * 1e3
            );
        }
    }
}

#[test]
fn the_dynamic_gap_scales_with_one_over_the_step_duration_squared() {
    // Independent reference: stretching the time axis by k scales every
    // velocity by 1/k and every acceleration (including the Jdot qdot and
    // omega^2 terms) by 1/k^2, so the ZMP's horizontal offset from the COG
    // scales by 1/k^2 (exactly, up to the g + zdd in the denominator, which
    // the vertical accelerations of a few m/s^2 at most... here below 0.1 g,
    // and the 20 ms grid landing on other phases of the step).
    for interp in [Interpolation::Cubic, Interpolation::CubicClamped, Interpolation::BSpline] {
        let (.., gap2, _, _) = figures(2.0, interp);
        let (.., gap4, _, _) = figures(4.0, interp);
        let ratio = gap2 / gap4;
        assert!((ratio - 4.0).abs() < 0.4, "{interp}: gap at 2 s / gap at 4 s = {ratio}, expected 4");
    }
}

#[test]
fn the_thesis_walk_stays_dynamically_stable_and_the_hurried_one_does_not() {
    // The thesis walk (cubic, 2 s) keeps its planned ZMP inside the polygon;
    // at 0.5 s per step (the hurried-walk scenario) the ZMP leaves it while the
    // static check still passes. The values (15.3 mm, 8.8 mm from the COG;
    // -108 mm at 0.5 s) are characterisations, pinned in the root crate's
    // tests/characterisation/plans.json.
    let (static_min, zmp_min, _, ok, _) = figures(2.0, Interpolation::Cubic);
    assert!(static_min > 0.0 && ok && zmp_min > 0.0);
    let (static_min, zmp_min, _, ok, _) = figures(0.5, Interpolation::Cubic);
    assert!(static_min > 0.0 && !ok && zmp_min < 0.0);
}
