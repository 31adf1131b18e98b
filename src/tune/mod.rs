//! `biped tune`: the walk most likely to succeed, searched over a space of
//! gait, interpolation and servo parameters ([`space`]).
//!
//! **Objective**: the lower end of the 95 % Wilson interval of P(walk) over M
//! perturbed robots (sample j drawn from (seed, j): the same robots in every
//! trial, common random numbers), the worse engine's with `--engine both`. A
//! walk is a run that completed (no fall, no blow-up); a sample the physics
//! refuses counts as no walk. Ties: the faster gait (step length over step
//! duration), then the larger static margin. A plan the robot cannot follow
//! (IK, joint ranges) or that is not statically stable scores -1 and costs no
//! physics.
//!
//! **Search** ([`Search`]): `tpe` (the `tpe` crate: Tree-structured Parzen
//! Estimators, one per parameter, as Optuna's default independent sampler;
//! the first [`STARTUP_TRIALS`] trials are uniform random) or `random`
//! (uniform, the baseline). Trials run one after another, each trial's
//! samples in parallel; a trial stops early once the upper end of its
//! interval is below the best trial's lower end (checked every
//! [`EARLY_STOP_BATCH`] samples, a count independent of `--jobs`, so the
//! study is the same for any thread count).
//!
//! **Crash-safe**: each trial is appended to `trials.csv` and fsynced; the same
//! command resumes, replaying the sampler through the stored trials (and
//! refusing a folder of another study).
//!
//! **Before naming a winner** the best [`RECHECK_BEST`] trials are run again on
//! fresh robots (another seed) with more samples; the winner's P(fall) is that
//! re-run's.

pub mod plots;
pub mod space;
pub mod study;

pub use space::{Kind, Param, Space, SpaceError, Value};
pub use study::{Score, Status, TrialRecord, TuneSetup, TuneSpec, evaluate};

use rand_tpe::{RngExt as _, SeedableRng as _};

/// Uniform random trials before TPE takes over (Optuna's default).
pub const STARTUP_TRIALS: usize = 10;

/// Samples between two early-stop checks (fixed: the study must not depend on `--jobs`).
pub const EARLY_STOP_BATCH: usize = 4;

/// Trials re-run on fresh robots before a winner is named.
pub const RECHECK_BEST: usize = 3;

/// How the next trial's point is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sampler {
    /// Tree-structured Parzen Estimators (the `tpe` crate), after random start-up trials.
    #[default]
    Tpe,
    /// Uniform random search: the baseline.
    Random,
}

/// The sampler's state: one estimator per parameter and the random stream.
pub struct Search {
    params: Vec<Param>,
    sampler: Sampler,
    rng: rand_tpe::rngs::StdRng,
    estimators: Vec<tpe::TpeOptimizer>,
    told: usize,
}

/// A parameter's range in the sampler's coordinate: a real number (integers,
/// ordinals and categories as their index, floored).
fn sampler_range(kind: &Kind) -> (f64, f64) {
    match kind {
        Kind::Continuous { min, max } => (*min, *max),
        Kind::Integer { min, max } => (*min as f64, *max as f64 + 1.0),
        Kind::Ordinal { values } => (0.0, values.len() as f64),
        Kind::Categorical { values } => (0.0, values.len() as f64),
    }
}

/// The value at a sampler coordinate.
fn value_at(kind: &Kind, raw: f64) -> Value {
    let index = |n: usize| (raw.floor().max(0.0) as usize).min(n - 1);
    match kind {
        Kind::Continuous { min, max } => Value::Number(raw.clamp(*min, *max)),
        Kind::Integer { min, max } => Value::Number((raw.floor() as i64).clamp(*min, *max) as f64),
        Kind::Ordinal { values } => Value::Number(values[index(values.len())]),
        Kind::Categorical { values } => Value::Name(values[index(values.len())].clone()),
    }
}

impl Search {
    /// A search of `space` from `seed`.
    pub fn new(space: &Space, sampler: Sampler, seed: u64) -> Search {
        let estimators = space
            .params
            .iter()
            .map(|p| {
                let (a, b) = sampler_range(&p.kind);
                let range = if matches!(p.kind, Kind::Categorical { .. }) {
                    tpe::categorical_range(b as usize)
                } else {
                    tpe::range(a, b)
                }
                .expect("the space's ranges were checked when it was parsed");
                let builder = if matches!(p.kind, Kind::Categorical { .. }) {
                    tpe::histogram_estimator()
                } else {
                    tpe::parzen_estimator()
                };
                tpe::TpeOptimizer::new(builder, range)
            })
            .collect();
        Search {
            params: space.params.clone(),
            sampler,
            rng: rand_tpe::rngs::StdRng::seed_from_u64(seed),
            estimators,
            told: 0,
        }
    }

    /// The next point: its sampler coordinates and its values.
    pub fn ask(&mut self) -> (Vec<f64>, Vec<Value>) {
        let random = self.sampler == Sampler::Random || self.told < STARTUP_TRIALS;
        let raw: Vec<f64> = self
            .params
            .iter()
            .zip(&mut self.estimators)
            .map(|(p, e)| {
                let (a, b) = sampler_range(&p.kind);
                if random {
                    match p.kind {
                        Kind::Continuous { .. } => self.rng.random_range(a..b),
                        _ => self.rng.random_range(0..(b - a) as u64) as f64 + a,
                    }
                } else {
                    e.ask(&mut self.rng).expect("an estimator of a valid range")
                }
            })
            .collect();
        let values = self.params.iter().zip(&raw).map(|(p, r)| value_at(&p.kind, *r)).collect();
        (raw, values)
    }

    /// The objective of the point at `raw` (higher is better).
    pub fn tell(&mut self, raw: &[f64], objective: f64) {
        for (e, r) in self.estimators.iter_mut().zip(raw) {
            // TPE minimises.
            e.tell(*r, -objective).expect("a coordinate the search asked for");
        }
        self.told += 1;
    }
}

/// Runs trials `done.len()..trials` of a study: the sampler replayed through
/// the `done` trials first (each must be the point the sampler asks for
/// again: the same study), then `evaluate(trial, point, best_lower_bound)` for
/// each new one and `record` with its result. Returns every trial.
pub fn run_study(
    space: &Space,
    sampler: Sampler,
    seed: u64,
    trials: usize,
    done: Vec<TrialRecord>,
    mut evaluate: impl FnMut(usize, &[Value], Option<f64>) -> Score,
    mut record: impl FnMut(&TrialRecord) -> anyhow::Result<()>,
) -> anyhow::Result<Vec<TrialRecord>> {
    let mut search = Search::new(space, sampler, seed);
    let mut best: Option<f64> = None;
    let mut all = Vec::with_capacity(trials.max(done.len()));
    for (i, t) in done.into_iter().enumerate() {
        let (raw, _) = search.ask();
        if t.trial != i || raw.iter().zip(&t.raw).any(|(a, b)| a.to_bits() != b.to_bits()) || raw.len() != t.raw.len() {
            anyhow::bail!(
                "trials.csv: trial {i} is not the point this study asks for at that trial: the folder holds another study \
                 (space, seed or sampler); use another --out"
            );
        }
        search.tell(&raw, t.score.objective);
        best = best_of(best, &t.score);
        all.push(t);
    }
    for i in all.len()..trials {
        let (raw, point) = search.ask();
        let score = evaluate(i, &point, best);
        search.tell(&raw, score.objective);
        best = best_of(best, &score);
        let t = TrialRecord { trial: i, raw, point, score };
        record(&t)?;
        all.push(t);
    }
    Ok(all)
}

fn best_of(best: Option<f64>, s: &Score) -> Option<f64> {
    if s.status != Status::Ok || s.stopped_early {
        return best;
    }
    Some(best.map_or(s.objective, |b| b.max(s.objective)))
}

/// The trials ranked best first: objective, then speed, then margin, then the
/// earlier trial.
pub fn ranked(trials: &[TrialRecord]) -> Vec<&TrialRecord> {
    let mut v: Vec<&TrialRecord> = trials.iter().collect();
    v.sort_by(|a, b| {
        let (x, y) = (&a.score, &b.score);
        y.objective
            .total_cmp(&x.objective)
            .then(y.speed_m_per_s.total_cmp(&x.speed_m_per_s))
            .then(y.margin_m.total_cmp(&x.margin_m))
            .then(a.trial.cmp(&b.trial))
    });
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn space(text: &str) -> Space {
        Space::parse(text, "space.toml").unwrap()
    }

    const MIXED: &str = "[params.step_duration_s]\nkind = \"continuous\"\nmin = 1.0\nmax = 5.0\n\
        [params.compliance_slope]\nkind = \"ordinal\"\nvalues = [2, 4, 8, 16, 32]\n\
        [params.interp]\nkind = \"categorical\"\nvalues = [\"cubic\", \"bspline\"]\n\
        [params.steps]\nkind = \"integer\"\nmin = 2\nmax = 6\n";

    /// A synthetic objective with a known optimum: duration 3.2 s, slope 8,
    /// bspline, 4 steps (1.0 there, lower everywhere else).
    fn synthetic(point: &[Value]) -> f64 {
        let num = |i: usize| match &point[i] {
            Value::Number(x) => *x,
            Value::Name(_) => panic!("a number"),
        };
        // Keys in order: compliance_slope, interp, step_duration_s, steps.
        let slope = num(0).log2();
        let bspline = matches!(&point[1], Value::Name(n) if n == "bspline");
        1.0 - 0.05 * (slope - 3.0).powi(2)
            - if bspline { 0.0 } else { 0.2 }
            - 0.1 * (num(2) - 3.2).powi(2)
            - 0.05 * (num(3) - 4.0).abs()
    }

    fn study(sampler: Sampler, seed: u64, trials: usize) -> Vec<TrialRecord> {
        run_study(
            &space(MIXED),
            sampler,
            seed,
            trials,
            Vec::new(),
            |_, p, _| Score::synthetic(synthetic(p)),
            |_| Ok(()),
        )
        .unwrap()
    }

    #[test]
    fn every_point_is_in_the_space_and_of_its_kind() {
        for t in study(Sampler::Tpe, 1, 60) {
            let num = |i: usize| match &t.point[i] {
                Value::Number(x) => *x,
                Value::Name(n) => panic!("{n}"),
            };
            assert!([2.0, 4.0, 8.0, 16.0, 32.0].contains(&num(0)));
            assert!(matches!(&t.point[1], Value::Name(n) if n == "cubic" || n == "bspline"));
            assert!((1.0..=5.0).contains(&num(2)));
            assert!((2.0..=6.0).contains(&num(3)) && num(3).fract() == 0.0);
        }
    }

    #[test]
    fn tpe_finds_the_synthetic_optimum_and_does_at_least_as_well_as_random_search() {
        // The wiring, not the physics: the optimum is 1.0 (slope 8, bspline,
        // 3.2 s, 4 steps); 100 trials. Expected before running: TPE within 0.05
        // of it on every seed, and no worse than random search on most seeds.
        let best = |s: &[TrialRecord]| s.iter().map(|t| t.score.objective).fold(f64::NEG_INFINITY, f64::max);
        let mut tpe_wins = 0;
        for seed in 0..5 {
            let (t, r) = (best(&study(Sampler::Tpe, seed, 100)), best(&study(Sampler::Random, seed, 100)));
            println!("seed {seed}: tpe {t:.4}, random {r:.4}");
            assert!(t > 0.95, "seed {seed}: TPE's best {t}");
            if t >= r {
                tpe_wins += 1;
            }
        }
        assert!(tpe_wins >= 4, "TPE at least as good as random on {tpe_wins} of 5 seeds");
    }

    #[test]
    fn a_study_is_the_same_resumed_as_run_at_once() {
        let whole = study(Sampler::Tpe, 7, 30);
        let first = study(Sampler::Tpe, 7, 12);
        let resumed =
            run_study(&space(MIXED), Sampler::Tpe, 7, 30, first, |_, p, _| Score::synthetic(synthetic(p)), |_| Ok(()))
                .unwrap();
        assert_eq!(whole, resumed);
        // A folder of another study (another seed) is refused, not continued.
        let other = study(Sampler::Tpe, 8, 5);
        let err =
            run_study(&space(MIXED), Sampler::Tpe, 7, 10, other, |_, p, _| Score::synthetic(synthetic(p)), |_| Ok(()))
                .unwrap_err()
                .to_string();
        assert!(err.contains("another study"), "{err}");
    }

    #[test]
    fn bad_spaces_name_the_key_and_what_was_expected() {
        for (text, needle) in [
            (
                "[params.step_lenght_mm]\nkind = \"continuous\"\nmin = 1\nmax = 2\n",
                "params.step_lenght_mm: unknown key",
            ),
            ("[params.step_length_mm]\nkind = \"continuous\"\nmin = 5\nmax = 2\n", "min < max"),
            ("[params.step_length_mm]\nkind = \"continuous\"\nmin = 1\n", "needs min and max"),
            ("[params.steps]\nkind = \"continuous\"\nmin = 1\nmax = 4\n", "whole-number key"),
            ("[params.steps]\nkind = \"integer\"\nmin = 1.5\nmax = 4\n", "whole numbers"),
            ("[params.compliance_slope]\nkind = \"ordinal\"\nvalues = [8, 4]\n", "ascending"),
            ("[params.compliance_slope]\nkind = \"ordinal\"\nvalues = [8]\n", "two or more"),
            ("[params.interp]\nkind = \"categorical\"\nvalues = [\"cubic\", \"quintic\"]\n", "quintic"),
            ("[params.interp]\nkind = \"ordinal\"\nvalues = [1, 2]\n", "categorical"),
            ("[params.friction]\nkind = \"categorical\"\nvalues = [\"a\", \"b\"]\n", "ordinal"),
            ("[params.friction]\nkind = \"uniform\"\nmin = 0.1\nmax = 1\n", "expected continuous, integer"),
            ("[params.friction]\nkind = \"continuous\"\nmin = 0.1\nmax = 1\nstep = 2\n", "unknown field"),
            ("", "nothing to tune"),
        ] {
            let err = Space::parse(text, "space.toml").unwrap_err().to_string();
            assert!(err.starts_with("space.toml") && err.contains(needle), "`{text}`: {err}");
        }
    }

    #[test]
    fn a_joint_groups_control_table_and_the_stabilisers_gains_are_applied_to_the_scenario() {
        let sp = space(
            "[params.knees_compliance_slope]\nkind = \"ordinal\"\nvalues = [2, 32]\n\
             [params.tilt_ankle]\nkind = \"continuous\"\nmin = 0.0\nmax = 0.5\n",
        );
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/thesis-walk.toml")).unwrap();
        let base = crate::scenario::ScenarioToml::parse(&text, "thesis-walk.toml").unwrap();
        // Keys in order: knees_compliance_slope, tilt_ankle.
        let t = space::apply(&base, &sp.params, &[Value::Number(2.0), Value::Number(0.3)]);
        let s = crate::scenario::Scenario::resolve(t, "test", None).unwrap();
        let biped_sim::ServoModel::Dx117 { servos, .. } = &s.physics.servo.model else { panic!("DX-117") };
        // Thesis order per leg: hip roll, yaw, pitch, knee, ankle pitch, roll.
        assert_eq!(servos[3].control.cw_slope, 2, "the left knee");
        assert_eq!(servos[9].control.ccw_slope, 2, "the right knee");
        assert_eq!(servos[0].control.cw_slope, 32, "a hip keeps the factory slope");
        let biped_sim::control::ControllerSpec::Stabiliser(g) = &s.physics.controller else {
            panic!("a stabiliser gain turns the stabiliser on: {:?}", s.physics.controller)
        };
        assert_eq!(g.tilt_ankle, 0.3);
        let err = Space::parse("[params.elbows_punch]\nkind = \"integer\"\nmin = 1\nmax = 4\n", "s.toml").unwrap_err();
        assert!(err.to_string().contains("params.elbows_punch: unknown key"), "{err}");
        let err =
            Space::parse("[params.knees_punch]\nkind = \"continuous\"\nmin = 1\nmax = 4\n", "s.toml").unwrap_err();
        assert!(err.to_string().contains("whole-number key"), "{err}");
    }
}
