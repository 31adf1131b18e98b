//! The stored run (`trace.csv`, what `--rejudge` and a second engine's run are
//! read from) against malformed input: each fault is refused as
//! `SimError::InvalidTrace` naming the file, the line and the field, never a
//! panic or a silently wrong run; and a valid trace reads back as written.

use std::sync::OnceLock;

use biped_gait::{GaitParams, PlanConfig, plan};
use biped_model::Robot;
use biped_sim::trace::{read_trace, write_trace};
use biped_sim::{Protocol, SimConfig, SimError};

/// A short real run, written as `trace.csv` text.
fn valid() -> &'static str {
    static TEXT: OnceLock<String> = OnceLock::new();
    TEXT.get_or_init(|| {
        let robot = Robot::thesis();
        let cfg = PlanConfig { params: GaitParams { steps: 1, ..GaitParams::thesis() }, ..PlanConfig::thesis() };
        let p = plan(&robot, &cfg).unwrap();
        let sim = SimConfig {
            protocol: Protocol { settle_s: 0.05, hold_s: 0.0, ..Protocol::default() },
            ..SimConfig::ideal()
        };
        let trace = biped_sim::step::step_rapier(&robot, &p, &sim, None).unwrap();
        let mut bytes = Vec::new();
        write_trace(&trace, &mut bytes, "t.csv").unwrap();
        String::from_utf8(bytes).unwrap()
    })
}

fn read(text: &str) -> Result<biped_sim::Trace, SimError> {
    read_trace(std::io::Cursor::new(text.as_bytes()), "run/trace.csv")
}

/// Refused at `line`, the message naming `what`.
fn refused(text: &str, line: u64, what: &str) {
    match read(text) {
        Err(SimError::InvalidTrace { file, line: l, reason }) => {
            assert_eq!(file, "run/trace.csv");
            assert_eq!(l, line, "{reason}");
            assert!(reason.contains(what), "line {l}: `{reason}` does not name `{what}`");
        }
        Err(e) => panic!("another error: {e}"),
        Ok(_) => panic!("a malformed trace was read (expected a refusal at line {line} naming {what})"),
    }
}

fn lines() -> Vec<String> {
    valid().lines().map(String::from).collect()
}

fn join(lines: &[String]) -> String {
    lines.join("\n") + "\n"
}

#[test]
fn a_valid_trace_reads_back_as_written() {
    let trace = read(valid()).unwrap();
    let mut again = Vec::new();
    write_trace(&trace, &mut again, "t.csv").unwrap();
    assert_eq!(String::from_utf8(again).unwrap(), valid());
}

#[test]
fn a_bad_metadata_line_is_refused_at_line_1() {
    let mut l = lines();
    l[0] = l[0].trim_start_matches("# ").to_string();
    refused(&join(&l), 1, "metadata as JSON on the first line");
    let mut l = lines();
    let half = l[0].len() / 2;
    l[0].truncate(half);
    refused(&join(&l), 1, "metadata");
    let mut l = lines();
    // A negative step, whatever the run's dt.
    l[0] = l[0].replacen("\"dt_s\":", "\"dt_s\":-", 1);
    refused(&join(&l), 1, "dt_s");
    refused("", 1, "metadata");
}

#[test]
fn a_wrong_header_is_refused_at_line_2_naming_the_column() {
    let mut l = lines();
    l[1] = l[1].replacen("torso_x", "torso_X", 1);
    refused(&join(&l), 2, "torso_x");
    let mut l = lines();
    l[1] = l[1].rsplit_once(',').unwrap().0.to_string();
    refused(&join(&l), 2, "columns");
}

#[test]
fn a_bad_cell_is_refused_at_its_line_naming_the_column() {
    let header: Vec<String> = lines()[1].split(',').map(String::from).collect();
    let col = header.iter().position(|h| h == "torso_z").unwrap();
    for (bad, what) in [("abc", "expected a number"), ("inf", "finite"), ("NaN", "finite")] {
        let mut l = lines();
        let mut cells: Vec<String> = l[4].split(',').map(String::from).collect();
        cells[col] = bad.into();
        l[4] = cells.join(",");
        refused(&join(&l), 5, what);
        refused(&join(&l), 5, "torso_z");
    }
    // A short row (a torn write).
    let mut l = lines();
    l[3] = l[3].rsplit_once(',').unwrap().0.to_string();
    assert!(matches!(read(&join(&l)), Err(SimError::InvalidTrace { line: 4, .. })), "{:?}", read(&join(&l)).err());
}

/// Sets one cell of data row `row` (0 = the start state) by column name.
fn with_cell(row: usize, column: &str, value: &str) -> String {
    let mut l = lines();
    let header: Vec<String> = l[1].split(',').map(String::from).collect();
    let col = header.iter().position(|h| h == column).unwrap_or_else(|| panic!("no column {column}"));
    let mut cells: Vec<String> = l[2 + row].split(',').map(String::from).collect();
    cells[col] = value.into();
    l[2 + row] = cells.join(",");
    join(&l)
}

#[test]
fn a_trace_of_another_format_is_refused_with_what_to_do() {
    let format = format!("\"trace_format\":{}", biped_sim::trace::TRACE_FORMAT);
    assert!(valid().lines().next().unwrap().contains(&format), "the metadata carries the format");
    let mut l = lines();
    l[0] = l[0].replacen(&format, "\"trace_format\":1", 1);
    refused(&join(&l), 1, "trace_format 1");
    refused(&join(&l), 1, "run the scenario again");
    // A format-1 file has no such key at all: the same refusal.
    let mut l = lines();
    l[0] = l[0].replacen(&format!("{format},"), "", 1);
    refused(&join(&l), 1, "trace_format 1");
}

#[test]
fn a_link_touch_reads_back_and_needs_both_its_link_and_its_force() {
    let text = with_cell(3, "touching", "left_shank");
    refused(&text, 6, "expected both");
    let both = {
        let mut l: Vec<String> = text.lines().map(String::from).collect();
        let header: Vec<String> = l[1].split(',').map(String::from).collect();
        let col = header.iter().position(|h| h == "touching_n").unwrap();
        let mut cells: Vec<String> = l[5].split(',').map(String::from).collect();
        cells[col] = "1.5".into();
        l[5] = cells.join(",");
        join(&l)
    };
    let trace = read(&both).unwrap();
    let t = trace.steps[3].touching.as_ref().expect("the touch reads back");
    assert_eq!((t.link.as_str(), t.normal_force_n), ("left_shank", 1.5));
    assert!(trace.steps[2].touching.is_none());
    refused(&both.replacen(",1.5,", ",-1.5,", 1), 6, "touching_n");
    // The servo envelope columns are checked as the others.
    refused(&with_cell(3, "vlim_0", "2"), 6, "vlim_0");
    refused(&with_cell(3, "headroom_11", "x"), 6, "headroom_11");
}
