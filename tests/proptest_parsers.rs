//! Property tests of every parser (issue 11), on stable Rust with proptest: scenario
//! TOML, sweep files, `--grid` and `--shard` strings, URDF files (mutations of
//! `assets/fellmann_biped.urdf`: deleted elements, swapped attributes, NaN, huge and
//! negative numbers, non-UTF-8 bytes), `rows.csv` on resume and merge, and hostile
//! command lines of the quick commands (`fk`, `ik`, `plan`) run as processes, and
//! `--servo-stream` files (damaged exports).
//!
//! The property, for every input: no panic, and either a value or an error whose
//! message names the file (or the argument) it is about. Where an error carries a
//! field and a value, the message shows both. For `rows.csv` there is an independent
//! reference too: a file cut at any byte resumes with exactly the rows whose whole
//! line (newline included) lies before the cut.
//!
//! `cargo test` tries `BIPED_FUZZ_CASES` inputs per property (default 128: a few
//! seconds). A long campaign (docs/reliability.md):
//!
//! ```sh
//! BIPED_FUZZ_CASES=20000 cargo test --release --test proptest_parsers -- --nocapture
//! ```
//!
//! Each property prints how many inputs it tried; a panic fails the test with the
//! smallest input proptest shrinks it to.

use biped::scenario::{Scenario, ScenarioError, ScenarioToml};
use biped::sweep::{self, Grid, Shard, SimFields, SweepFile, SweepSpec, VariantResult};
use biped_model::{ModelError, Robot, THESIS_URDF};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::path::{Path, PathBuf};

fn cases() -> u32 {
    std::env::var("BIPED_FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(128)
}

/// Runs `test` on `cases()` inputs of `strategy`; a panic or an `Err` fails with the
/// shrunk input. Prints the count.
fn campaign<S: Strategy>(name: &str, strategy: S, test: impl Fn(S::Value) -> Result<(), TestCaseError>)
where
    S::Value: std::fmt::Debug,
{
    let n = cases();
    let mut runner = TestRunner::new(Config { cases: n, failure_persistence: None, ..Config::default() });
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{name}: {e}");
    }
    println!("{name}: {n} inputs, 0 panics, every error named its file or argument");
}

/// Numbers a hostile file would hold, as TOML text.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("0".to_string()),
        Just("-0.0".to_string()),
        Just("5e-324".to_string()),
        Just("9223372036854775807".to_string()),
        Just("-9223372036854775808".to_string()),
        (-1e6f64..1e6).prop_map(|v| format!("{v:?}")),
        (-1000i64..1000).prop_map(|v| v.to_string()),
    ]
}

/// A TOML value of any kind.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => number(),
        1 => Just("true".to_string()),
        1 => "[a-z_ ]{0,12}".prop_map(|s| format!("{s:?}")),
        1 => prop::collection::vec(number(), 0..6).prop_map(|v| format!("[{}]", v.join(", "))),
        1 => Just("{ x = 1 }".to_string()),
    ]
}

const SCENARIO_KEYS: &[(&str, &[&str])] = &[
    ("", &["name", "description", "urdf", "bogus"]),
    (
        "gait",
        &[
            "step_height_mm",
            "step_length_mm",
            "lateral_shift_mm",
            "lowering_mm",
            "step_duration_s",
            "steps",
            "interp",
            "dt_ms",
            "knee",
            "phase_times_s",
            "step_lenght_mm",
        ],
    ),
    (
        "physics",
        &[
            "friction",
            "friction_left_foot",
            "friction_right_foot",
            "sim_dt_ms",
            "solver_iterations",
            "settle_s",
            "hold_s",
            "dt_ms",
            "after_s",
            "kp_nm_per_rad",
            "kd_nm_s_per_rad",
            "torso_mass_scale",
            "fall_tilt_deg",
            "link_touch_n",
        ],
    ),
    ("expect", &["fell", "statically_stable", "distance_mm_at_least", "max_tilt_deg_at_most"]),
    ("[disturbance]", &["t_s", "impulse_n_s", "force_n", "duration_s", "kind"]),
];

/// A scenario file built from known and unknown keys with hostile values.
fn scenario_text() -> impl Strategy<Value = String> {
    let entry = (0..SCENARIO_KEYS.len()).prop_flat_map(|t| {
        let keys = SCENARIO_KEYS[t].1;
        (Just(t), 0..keys.len(), value())
    });
    prop::collection::vec(entry, 0..12).prop_map(|entries| {
        let mut out = String::new();
        for t in 0..SCENARIO_KEYS.len() {
            let (table, keys) = SCENARIO_KEYS[t];
            let mine: Vec<_> = entries.iter().filter(|e| e.0 == t).collect();
            if mine.is_empty() {
                continue;
            }
            if !table.is_empty() {
                out.push_str(&format!("[{table}]\n"));
            }
            for (_, k, v) in mine {
                out.push_str(&format!("{} = {v}\n", keys[*k]));
            }
        }
        out
    })
}

/// Byte-level damage to a text: cut it, delete a span, insert junk, duplicate a line.
fn damaged(original: &'static str) -> impl Strategy<Value = Vec<u8>> {
    let n = original.len();
    prop_oneof![
        (0..=n).prop_map(move |k| original.as_bytes()[..k].to_vec()),
        (0..n, 0..64usize).prop_map(move |(at, len)| {
            let mut b = original.as_bytes().to_vec();
            b.drain(at..(at + len).min(n));
            b
        }),
        (0..=n, prop::collection::vec(any::<u8>(), 1..16)).prop_map(move |(at, junk)| {
            let mut b = original.as_bytes().to_vec();
            b.splice(at..at, junk);
            b
        }),
        (0..=n, "[\\[\\]=\"'#\\n ,.0-9a-z_-]{1,12}").prop_map(move |(at, junk)| {
            let mut b = original.as_bytes().to_vec();
            b.splice(at..at, junk.into_bytes());
            b
        }),
    ]
}

fn scenario_error_is_named(origin: &str, e: &ScenarioError) -> Result<(), TestCaseError> {
    let msg = e.to_string();
    prop_assert!(msg.contains(origin), "the error does not name {origin}: {msg}");
    if let ScenarioError::Invalid { field, value, .. } = e {
        prop_assert!(msg.contains(field.as_str()) && msg.contains(value.as_str()), "{msg}");
    }
    Ok(())
}

fn check_scenario(bytes: &[u8]) -> Result<(), TestCaseError> {
    let origin = "fuzz/scenario.toml";
    // A file that is not UTF-8 is refused by the reader (the file test below); the
    // parser sees text.
    let text = String::from_utf8_lossy(bytes);
    match ScenarioToml::parse(&text, origin) {
        Err(e) => scenario_error_is_named(origin, &e),
        Ok(toml) => match Scenario::resolve(toml, origin, None) {
            Err(e) => scenario_error_is_named(origin, &e),
            Ok(_) => Ok(()),
        },
    }
}

#[test]
fn scenario_files_built_from_hostile_keys_and_values() {
    campaign("scenario TOML (keys x values)", scenario_text(), |t| check_scenario(t.as_bytes()));
}

#[test]
fn scenario_files_damaged_byte_by_byte() {
    const FILES: [&str; 4] = [
        include_str!("../scenarios/thesis-walk.toml"),
        include_str!("../scenarios/push-single-support.toml"),
        include_str!("../scenarios/ice.toml"),
        include_str!("../scenarios/heavy-torso.toml"),
    ];
    let s = (0..FILES.len()).prop_flat_map(|i| damaged(FILES[i]));
    campaign("scenario TOML (damaged files)", s, |b| check_scenario(&b));
}

#[test]
fn a_scenario_file_of_non_utf8_bytes_names_the_file() {
    let d = scratch("scenario-bytes");
    campaign("scenario files on disk (raw bytes)", prop::collection::vec(any::<u8>(), 0..256), move |b| {
        let p = d.join("s.toml");
        std::fs::write(&p, &b).unwrap();
        match Scenario::load(&p, &Default::default()) {
            Ok(_) => Ok(()),
            Err(e) => scenario_error_is_named(&p.display().to_string(), &e),
        }
    });
}

/// `--grid` strings: known and unknown keys, ranges and lists of hostile numbers.
fn grid_spec() -> impl Strategy<Value = String> {
    let key = prop_oneof![
        4 => prop::sample::select(sweep::KEYS.iter().map(|(k, _)| k.to_string()).collect::<Vec<_>>()),
        1 => "[a-z_]{0,10}",
    ];
    let num = prop_oneof![
        3 => number(),
        1 => "[0-9.e+-]{0,8}",
        1 => Just(String::new()),
    ];
    let body = prop_oneof![
        (num.clone(), num.clone(), num.clone()).prop_map(|(a, b, c)| format!("{a}:{b}:{c}")),
        prop::collection::vec(num.clone(), 0..5).prop_map(|v| v.join(",")),
        "[0-9:,=.a-z -]{0,16}",
    ];
    (key, prop_oneof![Just("="), Just(""), Just("==")], body).prop_map(|(k, eq, b)| format!("{k}{eq}{b}"))
}

#[test]
fn grid_strings() {
    let s = prop::collection::vec(grid_spec(), 1..4);
    campaign("--grid strings", s, |specs| {
        match Grid::parse(&specs) {
            Ok(g) => {
                // A grid that parses is usable: every variant has one value per axis.
                prop_assert!(!g.is_empty() && g.len() <= sweep::MAX_VARIANTS);
                prop_assert_eq!(g.variant(g.len() - 1).len(), g.axes.len());
            }
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.starts_with("--grid"), "{msg}");
                prop_assert!(specs.iter().any(|s| msg.contains(s.as_str())), "names none of {specs:?}: {msg}");
            }
        }
        Ok(())
    });
}

#[test]
fn shard_strings() {
    campaign("--shard strings", "[0-9/ a-z-]{0,10}", |s| {
        if let Err(e) = Shard::parse(&s) {
            prop_assert!(e.to_string().contains(&format!("`{s}`")), "{e}");
        }
        Ok(())
    });
}

#[test]
fn sweep_files() {
    const FILES: [&str; 3] = [
        include_str!("../scenarios/sweeps/duration-x-length.toml"),
        include_str!("../scenarios/sweeps/friction-x-length.toml"),
        include_str!("../scenarios/sweeps/shift-x-duration.toml"),
    ];
    let built = (prop::collection::vec(grid_spec(), 0..3), prop::collection::vec("[a-z_,]{0,12}", 0..2), value())
        .prop_map(|(g, m, extra)| {
            format!("name = \"fuzz\"\ngrid = {g:?}\nmaps = {m:?}\nbase = {extra}\n").into_bytes()
        });
    let s = prop_oneof![(0..FILES.len()).prop_flat_map(|i| damaged(FILES[i])), built];
    campaign("sweep files", s, |b| {
        let origin = "fuzz/sweep.toml";
        if let Err(e) = SweepFile::parse(&String::from_utf8_lossy(&b), origin) {
            prop_assert!(e.to_string().starts_with(origin), "{e}");
        }
        Ok(())
    });
}

// ---------------------------------------------------------------- URDF

/// Mutations of the thesis URDF.
#[derive(Debug, Clone)]
enum UrdfEdit {
    /// Delete the k-th element line (`<...>` to the end of its line, or its block).
    DeleteLine(usize),
    /// Replace the k-th number with this text.
    Number(usize, String),
    /// Swap the values of the k-th and l-th attributes.
    SwapAttributes(usize, usize),
    /// Insert raw bytes at a position (as a fraction of the length).
    Bytes(f64, Vec<u8>),
}

fn urdf_edit() -> impl Strategy<Value = UrdfEdit> {
    prop_oneof![
        any::<usize>().prop_map(UrdfEdit::DeleteLine),
        (
            any::<usize>(),
            prop_oneof![number(), Just("NaN".into()), Just("1e999".into()), Just("-".into()), Just("".into())]
        )
            .prop_map(|(k, v)| UrdfEdit::Number(k, v)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| UrdfEdit::SwapAttributes(a, b)),
        (
            0.0..1.0f64,
            prop::collection::vec(prop_oneof![Just(0xFFu8), Just(0xC3), Just(0x80), Just(0), any::<u8>()], 1..8)
        )
            .prop_map(|(at, b)| UrdfEdit::Bytes(at, b)),
    ]
}

/// Spans of the numbers in the URDF's attribute values.
fn number_spans(t: &str) -> Vec<(usize, usize)> {
    let b = t.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = (b[i].is_ascii_digit() || b[i] == b'-') && i > 0 && (b[i - 1] == b'"' || b[i - 1] == b' ');
        if starts {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b".eE-+".contains(&b[i])) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// Spans of the attribute values (between the quotes).
fn attribute_spans(t: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(k) = t[from..].find("=\"") {
        let s = from + k + 2;
        let Some(e) = t[s..].find('"') else { break };
        out.push((s, s + e));
        from = s + e + 1;
    }
    out
}

fn apply(edits: &[UrdfEdit]) -> Vec<u8> {
    let mut t = THESIS_URDF.to_string();
    let mut raw: Vec<(f64, Vec<u8>)> = Vec::new();
    for e in edits {
        match e {
            UrdfEdit::DeleteLine(k) => {
                let lines: Vec<&str> = t.lines().collect();
                let k = k % lines.len();
                t = lines.iter().enumerate().filter(|(i, _)| *i != k).map(|(_, l)| *l).collect::<Vec<_>>().join("\n");
            }
            UrdfEdit::Number(k, v) => {
                let spans = number_spans(&t);
                if !spans.is_empty() {
                    let (s, e) = spans[k % spans.len()];
                    t.replace_range(s..e, v);
                }
            }
            UrdfEdit::SwapAttributes(a, b) => {
                let spans = attribute_spans(&t);
                if spans.len() >= 2 {
                    let (x, y) = (spans[a % spans.len()], spans[b % spans.len()]);
                    let (first, second) = if x.0 <= y.0 { (x, y) } else { (y, x) };
                    if first != second {
                        let (va, vb) = (t[first.0..first.1].to_string(), t[second.0..second.1].to_string());
                        t.replace_range(second.0..second.1, &va);
                        t.replace_range(first.0..first.1, &vb);
                    }
                }
            }
            UrdfEdit::Bytes(at, b) => raw.push((*at, b.clone())),
        }
    }
    let mut bytes = t.into_bytes();
    for (at, b) in raw {
        let k = ((at * bytes.len() as f64) as usize).min(bytes.len());
        bytes.splice(k..k, b);
    }
    bytes
}

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("proptest").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn urdf_mutations() {
    let d = scratch("urdf");
    campaign("URDF mutations", prop::collection::vec(urdf_edit(), 1..4), move |edits| {
        let bytes = apply(&edits);
        let p = d.join("robot.urdf");
        std::fs::write(&p, &bytes).unwrap();
        match Robot::from_urdf_file(&p) {
            Ok(r) => {
                // Accepted: then it is a robot the rest of the program can use.
                prop_assert!(r.total_mass().is_finite() && r.total_mass() > 0.0);
            }
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.contains(&p.display().to_string()), "{msg}");
                if let ModelError::InFile { error, .. } = &e
                    && let ModelError::InvalidValue { element, field, .. } = error.as_ref()
                {
                    prop_assert!(msg.contains(element.as_str()) && msg.contains(field.as_str()), "{msg}");
                }
            }
        }
        Ok(())
    });
}

// ---------------------------------------------------------------- rows.csv

fn spec() -> SweepSpec {
    let grid = Grid::parse(&["step_length_mm=10:40:10".into(), "friction=0.1,0.5,0.9".into()]).unwrap();
    SweepSpec { base_source: "fuzz".into(), base_toml: String::new(), grid, samples: None, engine: None }
}

/// A rows.csv of the spec's 12 variants, written by the program's own row formatter
/// with made-up results (no simulation), in a shuffled order as threads finish.
fn rows_file(order: &[usize]) -> String {
    let g = spec().grid;
    let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(Vec::new());
    w.write_record(sweep::header(&g)).unwrap();
    for &i in order {
        let r = VariantResult {
            predicted_statically_stable: i % 2 == 0,
            predicted_min_margin_mm: i as f64 - 3.5,
            min_stable_x: Some(0.25 * i as f64),
            min_stable_y: None,
            sim: (i % 5 != 0).then(|| SimFields {
                fell: i % 3 == 0,
                fall_time_s: (i % 3 == 0).then_some(1.5),
                distance_mm: 10.0 * i as f64,
                prediction_held: i % 4 == 0,
                ..Default::default()
            }),
            ..Default::default()
        };
        w.write_record(sweep::row(&g, i, &r)).unwrap();
    }
    String::from_utf8(w.into_inner().unwrap()).unwrap()
}

fn order() -> impl Strategy<Value = Vec<usize>> {
    Just((0..12).collect::<Vec<usize>>()).prop_shuffle()
}

/// Cut at any byte: resume keeps exactly the rows whose whole line lies before the
/// cut (the reference: count the newlines), repairs the file to those lines, and a
/// merge of it says which variants are missing.
#[test]
fn rows_cut_at_any_byte_resume_with_the_whole_lines_before_the_cut() {
    let d = scratch("rows-cut");
    let s = spec();
    campaign("rows.csv cut at any byte (resume)", (order(), any::<prop::sample::Index>()), move |(order, cut)| {
        let full = rows_file(&order);
        let k = cut.index(full.len() + 1);
        let kept = &full[..k];
        let whole_lines = kept.matches('\n').count();
        let expected: Vec<usize> = order[..whole_lines.saturating_sub(1)].to_vec();
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join(sweep::files::ROWS), kept).unwrap();
        let done = sweep::prepare(&d, &s).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let mut want = expected.clone();
        want.sort();
        prop_assert_eq!(done.into_iter().collect::<Vec<_>>(), want);
        drop(sweep::open_rows(&d, &s.grid, false).map_err(|e| TestCaseError::fail(e.to_string()))?);
        let repaired = std::fs::read_to_string(d.join(sweep::files::ROWS)).unwrap();
        let head_len = full.find('\n').unwrap() + 1;
        let want_file = if whole_lines == 0 { &full[..head_len] } else { &full[..kept.rfind('\n').unwrap() + 1] };
        prop_assert_eq!(repaired.as_str(), want_file);
        match sweep::finalize(std::slice::from_ref(&d), &d.join("merged")) {
            Ok(_) => prop_assert_eq!(expected.len(), 12),
            Err(e) => prop_assert!(e.to_string().contains("missing"), "{e}"),
        }
        Ok(())
    });
}

/// Damaged rows (bytes changed, junk lines, non-UTF-8): no panic; refused with the
/// file and the line named, or read, and a resume then keeps every row it read.
#[test]
fn damaged_rows_are_refused_with_file_and_line() {
    let d = scratch("rows-damaged");
    let s = spec();
    let edit = prop_oneof![
        (any::<prop::sample::Index>(), any::<u8>()).prop_map(|(i, b)| (0u8, i, vec![b])),
        (any::<prop::sample::Index>(), prop::collection::vec(any::<u8>(), 1..12)).prop_map(|(i, b)| (1u8, i, b)),
        (any::<prop::sample::Index>(), "[0-9a-z_,.\"-]{0,30}\n").prop_map(|(i, t)| (1u8, i, t.into_bytes())),
    ];
    campaign(
        "rows.csv damaged (resume + merge)",
        (order(), prop::collection::vec(edit, 1..3)),
        move |(order, edits)| {
            let mut bytes = rows_file(&order).into_bytes();
            for (kind, at, b) in edits {
                let k = at.index(bytes.len());
                if kind == 0 {
                    bytes[k] = b[0];
                } else {
                    bytes.splice(k..k, b);
                }
            }
            let _ = std::fs::remove_dir_all(&d);
            std::fs::create_dir_all(&d).unwrap();
            let rows = d.join(sweep::files::ROWS);
            std::fs::write(&rows, &bytes).unwrap();
            match sweep::prepare(&d, &s) {
                Err(e) => {
                    let msg = e.to_string();
                    prop_assert!(msg.contains(&rows.display().to_string()), "{msg}");
                    prop_assert!(msg.contains("line ") || msg.contains("columns"), "no line named: {msg}");
                }
                Ok(done) => {
                    drop(sweep::open_rows(&d, &s.grid, false).map_err(|e| TestCaseError::fail(e.to_string()))?);
                    let again = sweep::read_rows(&rows, &s.grid).map_err(|e| TestCaseError::fail(e.to_string()))?;
                    let again: std::collections::BTreeSet<usize> = again.into_iter().map(|r| r.0).collect();
                    prop_assert_eq!(again, done);
                    let _ = sweep::finalize(std::slice::from_ref(&d), &d.join("merged"));
                }
            }
            Ok(())
        },
    );
}

// ---------------------------------------------------------------- the command line

/// Hostile command lines for the quick commands (`fk`, `ik`, `plan --no-plots`,
/// `model`): numbers of every kind in every flag. The property: the program exits
/// with a code of docs/commands.md's exit-code table (0, 2 or 3 here), never 101 (a panic), and a
/// refusal (2) says why on stderr. Each input is a process, so this property tries
/// a quarter of `BIPED_FUZZ_CASES`.
#[test]
fn hostile_command_lines() {
    let out = scratch("cli");
    let angles = || prop::collection::vec(number(), 0..8).prop_map(|v| v.join(","));
    let gait_flag = (
        prop::sample::select(vec![
            "--step-height-mm",
            "--step-length-mm",
            "--lateral-shift-mm",
            "--lowering-mm",
            "--step-duration-s",
            "--steps",
            "--dt-ms",
            "--interp",
            "--knee",
        ]),
        prop_oneof![number(), Just("bspline".to_string()), Just("forward".to_string()), "[a-z]{0,6}"],
    );
    let line = prop_oneof![
        (prop_oneof![Just("left"), Just("right"), Just("up")], angles()).prop_map(|(leg, q)| vec![
            "fk".to_string(),
            "--leg".into(),
            leg.into(),
            "--deg".into(),
            q
        ]),
        (angles(), prop::option::of(angles()), prop_oneof![Just("backward"), Just("forward"), Just("x")]).prop_map(
            |(t, seed, knee)| {
                let mut v = vec![
                    "ik".into(),
                    "--leg".into(),
                    "left".into(),
                    "--target".into(),
                    t,
                    "--knee".into(),
                    knee.into(),
                ];
                if let Some(s) = seed {
                    v.extend(["--seed-deg".into(), s]);
                }
                v
            }
        ),
        prop::collection::vec(gait_flag, 0..4).prop_map(|flags| {
            let mut v = vec!["plan".to_string(), "--no-plots".into()];
            for (f, x) in flags {
                // Keep each plan quick: at most 20 000 samples (1 ms over 20 s).
                let x = if f == "--dt-ms" {
                    x.parse::<f64>().map_or(x.clone(), |d| d.abs().max(1.0).to_string())
                } else {
                    x
                };
                let x = if f == "--steps" || f == "--step-duration-s" {
                    x.parse::<f64>().map_or(x.clone(), |d| d.clamp(-5.0, 5.0).to_string())
                } else {
                    x
                };
                v.extend([f.to_string(), x]);
            }
            v
        }),
    ];
    let n = (cases() / 4).max(8);
    let mut runner = TestRunner::new(Config { cases: n, failure_persistence: None, ..Config::default() });
    let result = runner.run(&line, |args| {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_biped"));
        c.args(&args);
        if args[0] == "plan" {
            c.args(["--out", out.to_str().unwrap()]);
        }
        let o = c.output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        match o.status.code() {
            Some(0 | 3) => {}
            Some(2) => prop_assert!(err.contains("error"), "{args:?}: exit 2 without a reason: {err}"),
            other => prop_assert!(false, "{args:?}: exit {other:?}: {err}"),
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("command lines: {e}");
    }
    println!("command lines (fk, ik, plan): {n} inputs, 0 panics");
}

// ---------------------------------------------------------------- servo streams

/// `--servo-stream` files: the stream `--export-servo` writes for the thesis plan
/// (two steps), damaged byte by byte. The property: no panic; a refusal names the
/// file and a line.
#[test]
fn servo_streams_damaged_byte_by_byte() {
    use biped_sim::servo::stream::ServoStream;
    let d = scratch("servo-stream");
    let robot = Robot::thesis();
    let mut cfg = biped_gait::PlanConfig::thesis();
    cfg.params.steps = 2;
    let plan = biped_gait::plan(&robot, &cfg).unwrap();
    let ids: [u8; 12] = std::array::from_fn(|i| i as u8 + 1);
    let good = d.join("good.csv");
    ServoStream::from_plan(&plan, None, &[biped_sim::ServoUnits::DX; 12])
        .unwrap()
        .write_csv(&robot, &ids, &good)
        .unwrap();
    let text: &'static str = Box::leak(std::fs::read_to_string(&good).unwrap().into_boxed_str());
    ServoStream::read_csv(&good, &ids, &[biped_sim::ServoUnits::DX; 12]).expect("the exported stream reads back");
    campaign("servo streams (damaged exports)", damaged(text), move |b| {
        let p = d.join("stream.csv");
        std::fs::write(&p, &b).unwrap();
        if let Err(e) = ServoStream::read_csv(&p, &ids, &[biped_sim::ServoUnits::DX; 12]) {
            let msg = e.to_string();
            prop_assert!(msg.contains(&p.display().to_string()) && msg.contains("line"), "{msg}");
        }
        Ok(())
    });
}
