//! The worst sample ([`worst`]: a fall before no fall, the earliest fall, else
//! the smallest simulated margin) and `worst.toml`, that sample as a plain
//! scenario `biped simulate` replays ([`worst_scenario`]).

use super::rows::outcome;
use super::sample::perturbation_of;
use super::setup::Setup;
use crate::scenario::ExpectToml;

/// The worst sample: among those with a verdict, a fall before no fall, the
/// earliest fall first; among upright ones the smallest simulated margin. `None`
/// when no sample has a verdict.
pub fn worst(setup: &Setup, rows: &[Vec<String>]) -> Option<usize> {
    let u = &setup.scenario.uncertainty;
    let key = |r: &Vec<String>| {
        let o = outcome(u, r);
        (!o.fell, if o.fell { o.fall_time_s.unwrap_or(0.0) } else { o.margin_mm.unwrap_or(f64::NEG_INFINITY) })
    };
    (0..rows.len()).filter(|&i| outcome(u, &rows[i]).verdict).min_by(|&a, &b| {
        let (ka, kb) = (key(&rows[a]), key(&rows[b]));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1)).then(a.cmp(&b))
    })
}

/// The worst sample as a plain scenario: the run's scenario with that sample's
/// `[perturbation]` and an `[expect]` of its outcome, so `biped simulate
/// worst.toml` replays it and checks that it came out the same (exit 0).
pub fn worst_scenario(setup: &Setup, i: usize, row: &[String]) -> anyhow::Result<String> {
    let u = &setup.scenario.uncertainty;
    let o = outcome(u, row);
    let mut t = setup.toml.clone();
    t.uncertainty = None;
    t.perturbation = Some(perturbation_of(setup, i));
    t.name = Some(format!("{}-sample-{i}", setup.scenario.name));
    t.description = Some(format!(
        "Sample {i} of the robustness run of {} (seed {}, {} samples): its worst sample",
        setup.spec.scenario_source, setup.spec.seed, setup.spec.samples
    ));
    // A relative URDF path was relative to the scenario's folder, not to this file's.
    t.absolute_robot_paths(setup.spec.scenario_dir.as_deref());
    let d = o.distance_mm.unwrap_or(0.0);
    t.expect = ExpectToml {
        fell: Some(o.fell),
        numerical_failure: Some(false),
        prediction_held: Some(o.prediction_held),
        // The row's distance is rounded to 1 um; the replay is the same run.
        distance_mm_at_least: Some(d - 0.001),
        distance_mm_at_most: Some(d + 0.001),
        ..Default::default()
    };
    let body = toml::to_string(&t)?;
    Ok(format!(
        "# The worst sample ({}) of `biped robustness {} --samples {} --seed {}`.\n\
         # Replay: biped simulate THIS_FILE (add --rrd FILE to watch it); [expect] is the sample's outcome.\n\
         # [perturbation] holds the sampled values (units in the key names; per joint/link arrays\n\
         # are left leg then right in thesis order, com_offset_mm and inertia_scale start with the torso).\n\n{body}",
        if o.fell { format!("fell at {:.3} s", o.fall_time_s.unwrap_or(0.0)) } else { "upright".into() },
        setup.spec.scenario_source,
        setup.spec.samples,
        setup.spec.seed
    ))
}
