//! Figures with one source (issue 23): a figure the docs quote from a run is
//! marked where it stands with the characterisation entry it comes from,
//!
//! ```text
//! falls at **0.918 s**<!-- fig scenarios thesis-walk.fall_time_s -->
//! ```
//!
//! (an HTML comment, invisible on the rendered page), and this test checks
//! every marked figure against the pinned files of `tests/characterisation/`
//! (`scenarios.json`, `crosscheck.json`, `plans.json`: what `BIPED_BLESS=1
//! cargo test --release --features mujoco --test characterisation` writes):
//! the number just before the mark, to the digits it is quoted with. So when
//! a change of the code moves a figure and the characterisation is
//! re-blessed, the doc that quotes it fails here until it is mended — it
//! cannot drift from the code again.
//!
//! The path is dotted keys into the file's JSON, numbers for array indices
//! (`crosscheck thesis-walk.max_slip_mm.rapier.0`); a third word `percent`
//! quotes a fraction as a percentage (`<!-- fig scenarios ice.prediction_held_share.fraction percent -->`).

use std::path::{Path, PathBuf};

use serde_json::Value;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// One marked figure: where, the quoted text, the entry named.
#[derive(Debug)]
struct Mark {
    at: String,
    quoted: String,
    file: String,
    path: String,
    /// The quoted number is the value times this (100 for `percent`).
    scale: f64,
}

/// The pages that may quote figures: the README and every page of `docs/`.
fn pages() -> Vec<PathBuf> {
    let mut out = vec![Path::new(ROOT).join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("docs"))
        .expect("docs/")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    out.extend(docs);
    out
}

/// The number just before `end` in `line` (skipping markdown emphasis, a
/// unit and spaces): its text, e.g. `-5.8` or `105.3`.
fn number_before(line: &str, end: usize) -> Option<String> {
    let head = line[..end].trim_end_matches(['*', '_', ' ', '`']);
    // A unit after the number (`s`, `mm`, `deg`, `%`, `N`...): skipped.
    let head = head.trim_end_matches(|c: char| c.is_alphabetic() || c == '%' || c == '°' || c == '/');
    let head = head.trim_end_matches([' ', '*']);
    let start =
        head.char_indices().rev().take_while(|(_, c)| c.is_ascii_digit() || *c == '.').last().map(|(i, _)| i)?;
    let mut start = start;
    // A minus sign, not a range's dash (`3.4-13.7`): nothing or a non-digit before it.
    if head[..start].ends_with('-') && !head[..start - 1].ends_with(|c: char| c.is_ascii_digit()) {
        start -= 1;
    }
    let text = &head[start..];
    text.parse::<f64>().is_ok().then(|| text.to_string())
}

fn marks() -> Vec<Mark> {
    let mut out = Vec::new();
    for page in pages() {
        let text = std::fs::read_to_string(&page).expect("a page");
        let name = page.strip_prefix(ROOT).unwrap_or(&page).display().to_string();
        for (n, line) in text.lines().enumerate() {
            let mut from = 0;
            while let Some(k) = line[from..].find("<!-- fig ") {
                let begin = from + k;
                let close = line[begin..]
                    .find("-->")
                    .map(|c| begin + c)
                    .unwrap_or_else(|| panic!("{name}:{}: a `<!-- fig` mark without its `-->`", n + 1));
                // A mark quoted in inline code (how to write one) is no mark.
                if line[..begin].ends_with('`') {
                    from = close;
                    continue;
                }
                let words: Vec<&str> = line[begin + "<!-- fig ".len()..close].split_whitespace().collect();
                let (file, path, scale) = match words[..] {
                    [file, path] => (file, path, 1.0),
                    [file, path, "percent"] => (file, path, 100.0),
                    _ => panic!("{name}:{}: expected `<!-- fig FILE PATH [percent] -->`, found {words:?}", n + 1),
                };
                let quoted = number_before(line, begin)
                    .unwrap_or_else(|| panic!("{name}:{}: no number before the mark `{file} {path}`", n + 1));
                out.push(Mark { at: format!("{name}:{}", n + 1), quoted, file: file.into(), path: path.into(), scale });
                from = close;
            }
        }
    }
    out
}

fn pinned(file: &str) -> Value {
    let path = Path::new(ROOT).join("tests/characterisation").join(format!("{file}.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).expect("JSON")
}

fn lookup<'a>(v: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(v, |v, key| match key.parse::<usize>() {
        Ok(i) => v.get(i),
        Err(_) => v.get(key),
    })
}

/// Whether `quoted` is `value` to the digits it shows (half a unit of its last digit).
fn agrees(quoted: &str, value: f64) -> bool {
    let decimals = quoted.split('.').nth(1).map_or(0, str::len) as i32;
    let q: f64 = quoted.parse().expect("a number");
    (q - value).abs() <= 0.5 * 10f64.powi(-decimals) * (1.0 + 1e-9)
}

#[test]
fn every_marked_figure_is_the_pinned_one_to_its_digits() {
    let marks = marks();
    // The marks this suite was written with (a page that loses its marks
    // should fail here, not pass by checking nothing).
    assert!(marks.len() >= 20, "only {} figures marked: {marks:?}", marks.len());
    let files = ["scenarios", "crosscheck", "plans"].map(|f| (f, pinned(f)));
    let mut wrong = Vec::new();
    for m in &marks {
        let Some((_, json)) = files.iter().find(|(f, _)| *f == m.file) else {
            wrong.push(format!("{}: unknown file `{}` (scenarios, crosscheck, plans)", m.at, m.file));
            continue;
        };
        match lookup(json, &m.path).and_then(Value::as_f64).map(|v| v * m.scale) {
            None => wrong.push(format!("{}: `{} {}` is no number in the file", m.at, m.file, m.path)),
            Some(v) if !agrees(&m.quoted, v) => {
                wrong.push(format!("{}: quotes {} where {} {} is {v}", m.at, m.quoted, m.file, m.path))
            }
            Some(_) => {}
        }
    }
    assert!(wrong.is_empty(), "figures that drifted from tests/characterisation:\n{}", wrong.join("\n"));
}

#[test]
fn the_reader_takes_the_number_before_the_mark_and_its_digits() {
    // The parser and the rounding rule themselves (a mark that checks the
    // wrong number would pass for the wrong reason).
    let line = "falls at **0.918 s**<!-- fig x y --> and walks -5.8 mm<!-- fig x z -->";
    assert_eq!(number_before(line, line.find("<!--").unwrap()).as_deref(), Some("0.918"));
    assert_eq!(number_before(line, line.rfind("<!--").unwrap()).as_deref(), Some("-5.8"));
    let at = |l: &str| number_before(l, l.find("<!--").unwrap());
    assert_eq!(at("| 105.3<!-- fig").as_deref(), Some("105.3"));
    assert_eq!(at("7 of 100, 3.4-13.7 %<!--").as_deref(), Some("13.7"), "a range's dash is no sign");
    assert_eq!(at("(-1.0 mm)<!--"), None, "a closing bracket: no number right before the mark");
    assert!(agrees("0.918", 0.9180000000000001) && agrees("0.92", 0.9235) && !agrees("0.92", 0.9251));
    assert!(agrees("17.6", 17.61273) && !agrees("17.5", 17.61273));
    assert!(agrees("-5.8", -5.849) && !agrees("-5.8", -5.86));
}
