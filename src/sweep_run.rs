//! Running a sweep: variants in parallel (rayon), rows streamed as they finish,
//! progress on a terminal (indicatif) or as plain lines otherwise.

use crate::scenario::ScenarioToml;
use crate::sweep::{self, Grid, Shard, SweepError, SweepSpec, VariantResult};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::io::IsTerminal;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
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

/// Runs the variants of `shard` not yet in `out/rows.csv` on `jobs` threads; each
/// finished row is appended and flushed at once. `runner` plans and simulates one
/// variant; it must be deterministic in its input.
pub fn run<F>(
    spec: &SweepSpec,
    base: &ScenarioToml,
    shard: Shard,
    jobs: usize,
    out: &Path,
    runner: F,
) -> Result<RunStats, SweepError>
where
    F: Fn(&ScenarioToml, usize) -> VariantResult + Sync,
{
    let grid: &Grid = &spec.grid;
    let done = sweep::prepare(out, spec)?;
    let todo: Vec<usize> = (0..grid.len()).filter(|i| shard.owns(*i) && !done.contains(i)).collect();
    let owned = (0..grid.len()).filter(|i| shard.owns(*i)).count();
    let stats = RunStats { owned, skipped: owned - todo.len(), ran: todo.len() };
    let writer = Mutex::new(sweep::open_rows(out, grid)?);
    let rows_path = out.join(sweep::files::ROWS);
    let progress = Progress::new(todo.len(), stats.skipped);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| SweepError::Mismatch(format!("cannot start {jobs} threads: {e}")))?;
    let failure: Mutex<Option<SweepError>> = Mutex::new(None);
    pool.install(|| {
        todo.par_iter().for_each(|&i| {
            if failure.lock().expect("no panics while holding").is_some() {
                return;
            }
            let scenario = grid.apply(base, i);
            let result = runner(&scenario, i);
            let record = sweep::row(grid, i, &result);
            let mut w = writer.lock().expect("no panics while holding");
            let written = w.write_record(&record).and_then(|_| w.flush().map_err(csv::Error::from));
            drop(w);
            if let Err(e) = written {
                *failure.lock().expect("no panics while holding") =
                    Some(SweepError::Io { path: rows_path.display().to_string(), message: e.to_string() });
                return;
            }
            progress.tick(i, &result);
        });
    });
    progress.finish();
    if let Some(e) = failure.into_inner().expect("no panics while holding") {
        return Err(e);
    }
    Ok(stats)
}

struct Progress {
    bar: Option<ProgressBar>,
    total: usize,
    done: AtomicUsize,
    start: Instant,
    last_line: Mutex<Instant>,
}

impl Progress {
    fn new(total: usize, skipped: usize) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::new(total as u64);
            b.set_style(
                ProgressStyle::with_template(
                    "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} variants, ETA {eta} {msg}",
                )
                .expect("valid template"),
            );
            b
        });
        if skipped > 0 {
            eprintln!("sweep: resuming, {skipped} variants already done");
        }
        Progress { bar, total, done: AtomicUsize::new(0), start: Instant::now(), last_line: Mutex::new(Instant::now()) }
    }

    fn tick(&self, variant: usize, r: &VariantResult) {
        let n = self.done.fetch_add(1, Ordering::SeqCst) + 1;
        match &self.bar {
            Some(b) => {
                b.inc(1);
                b.set_message(format!("(last: #{variant} {})", r.class().name()));
            }
            None => {
                let mut last = self.last_line.lock().expect("no panics while holding");
                if n == self.total || last.elapsed().as_secs_f64() >= 2.0 {
                    *last = Instant::now();
                    let el = self.start.elapsed().as_secs_f64();
                    let eta = el / n as f64 * (self.total - n) as f64;
                    eprintln!("sweep: {n}/{} variants done, {:.0} s elapsed, ETA {:.0} s", self.total, el, eta);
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
