//! Running a sweep: variants in parallel (rayon), rows streamed as they finish,
//! progress on a terminal (indicatif) or as plain lines otherwise.
//!
//! The output folder is locked for the run ([`crate::store::lock_folder`]); each row is
//! appended, flushed and fsynced as its variant finishes ([`crate::store::RowWriter`]);
//! a stop flag (set by Ctrl-C in the program) ends the run between rows.

use crate::scenario::ScenarioToml;
use crate::sweep::{self, Grid, Shard, SweepError, SweepSpec, VariantResult};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::io::IsTerminal;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

/// How a run went.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunStats {
    /// Variants this shard owns.
    pub owned: usize,
    /// Already done before this run (resumed).
    pub skipped: usize,
    /// Run now.
    pub ran: usize,
}

/// How to run.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions<'a> {
    /// Threads.
    pub jobs: usize,
    /// fsync every row (off only for measuring its cost, or on a file system where
    /// fsync is very slow: rows then survive a kill of the process, not of the machine).
    pub fsync: bool,
    /// Set (by a Ctrl-C handler) to stop between rows: variants running finish and
    /// are written, no new one starts, and the run returns [`SweepError::Interrupted`].
    pub stop: Option<&'a AtomicBool>,
}

/// Runs the variants of `shard` not yet in `rows.csv` of the locked output folder
/// (the lock, from [`crate::store::lock_folder`], is held by the caller for as long as it
/// writes there, so a second process on the folder gets [`StoreError::Locked`](crate::store::StoreError::Locked));
/// each finished row is appended, flushed and fsynced at once. `runner` plans and
/// simulates one variant; it must be deterministic in its input.
pub fn run<F>(
    spec: &SweepSpec,
    base: &ScenarioToml,
    shard: Shard,
    opts: RunOptions<'_>,
    out: &crate::store::FolderLock,
    runner: F,
) -> Result<RunStats, SweepError>
where
    F: Fn(&ScenarioToml, usize) -> VariantResult + Sync,
{
    let out = out.folder();
    let grid: &Grid = &spec.grid;
    let done = sweep::prepare(out, spec)?;
    let writer = crate::store::open_rows(&out.join(sweep::files::ROWS), &sweep::header_for(spec), opts.fsync)?;
    run_rows(grid.len(), &done, shard, opts, writer, &out.join(sweep::files::ROWS), "variants", |i| {
        let result = runner(&grid.apply(base, i), i);
        (sweep::row(grid, i, &result), result.class().name().to_string())
    })
}

/// The engine of [`run`], for any numbered rows (sweep variants, robustness
/// samples): rows `0..count` that `shard` owns and that are not in `done` are
/// computed by `work` (the row's fields and a word for the progress line) on
/// `opts.jobs` threads and appended to `writer` (the rows file at `rows`) as
/// they finish; `what` names them in progress lines (`variants`, `samples`).
#[allow(clippy::too_many_arguments)] // reason: one call per kind of run; a struct of them would be used once each
pub fn run_rows<W>(
    count: usize,
    done: &std::collections::BTreeSet<usize>,
    shard: Shard,
    opts: RunOptions<'_>,
    writer: crate::store::RowWriter,
    rows: &std::path::Path,
    what: &'static str,
    work: W,
) -> Result<RunStats, SweepError>
where
    W: Fn(usize) -> (Vec<String>, String) + Sync,
{
    let todo: Vec<usize> = (0..count).filter(|i| shard.owns(*i) && !done.contains(i)).collect();
    let owned = (0..count).filter(|i| shard.owns(*i)).count();
    let stats = RunStats { owned, skipped: owned - todo.len(), ran: todo.len() };
    let writer = Mutex::new(writer);
    let progress = Progress::new(todo.len(), stats.skipped, what);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .build()
        .map_err(|e| SweepError::Mismatch(format!("cannot start {} threads: {e}", opts.jobs)))?;
    let failure: Mutex<Option<SweepError>> = Mutex::new(None);
    let written = AtomicUsize::new(0);
    let stopped = || opts.stop.is_some_and(|s| s.load(Ordering::SeqCst));
    pool.install(|| {
        todo.par_iter().for_each(|&i| {
            if stopped() || failure.lock().expect("no panics while holding").is_some() {
                return;
            }
            let (record, word) = work(i);
            let appended = writer.lock().expect("no panics while holding").append(&record);
            if let Err(e) = appended {
                failure.lock().expect("no panics while holding").get_or_insert(e.into());
                return;
            }
            written.fetch_add(1, Ordering::SeqCst);
            progress.tick(i, &word);
        });
    });
    progress.finish();
    if let Some(e) = failure.into_inner().expect("no panics while holding") {
        return Err(e);
    }
    let written = written.into_inner();
    if written < todo.len() {
        return Err(SweepError::Interrupted { done: stats.skipped + written, owned, rows: rows.display().to_string() });
    }
    Ok(stats)
}

struct Progress {
    what: &'static str,
    bar: Option<ProgressBar>,
    total: usize,
    done: AtomicUsize,
    start: Instant,
    last_line: Mutex<Instant>,
}

impl Progress {
    fn new(total: usize, skipped: usize, what: &'static str) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::new(total as u64);
            b.set_style(
                ProgressStyle::with_template(&format!(
                    "{{spinner}} [{{elapsed_precise}}] {{bar:40}} {{pos}}/{{len}} {what}, ETA {{eta}} {{msg}}"
                ))
                .expect("valid template"),
            );
            b
        });
        if skipped > 0 {
            note(format_args!("resuming, {skipped} {what} already done"));
        }
        Progress {
            what,
            bar,
            total,
            done: AtomicUsize::new(0),
            start: Instant::now(),
            last_line: Mutex::new(Instant::now()),
        }
    }

    fn tick(&self, variant: usize, word: &str) {
        let n = self.done.fetch_add(1, Ordering::SeqCst) + 1;
        match &self.bar {
            Some(b) => {
                b.inc(1);
                b.set_message(format!("(last: #{variant} {word})"));
            }
            None => {
                let mut last = self.last_line.lock().expect("no panics while holding");
                if n == self.total || last.elapsed().as_secs_f64() >= 2.0 {
                    *last = Instant::now();
                    let el = self.start.elapsed().as_secs_f64();
                    let eta = el / n as f64 * (self.total - n) as f64;
                    note(format_args!("{n}/{} {} done, {:.0} s elapsed, ETA {:.0} s", self.total, self.what, el, eta));
                }
            }
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish();
        }
    }
}

/// A progress line on stderr; a closed stderr (`2>&1 | head`) must not stop a sweep,
/// so a failed write is ignored (`eprintln!` would panic).
fn note(line: std::fmt::Arguments<'_>) {
    use std::io::Write as _;
    let _ = writeln!(std::io::stderr(), "{line}");
}
