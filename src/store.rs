//! Output folders that survive a kill, for every command that writes results as
//! it goes (`biped sweep`, `biped robustness`, `biped simulate`'s files):
//!
//! * [`write_atomic`]: a file written whole or not at all (a temporary file beside
//!   it, fsynced, renamed over the old one, the folder fsynced);
//! * [`RowWriter`]: an append-only CSV of rows, one write per row, flushed and
//!   fsynced, so an interrupted run resumes from its last complete row
//!   ([`read_numbered_rows`] drops a torn last line);
//! * [`lock_folder`]: one process per output folder (an exclusive `flock` on
//!   [`LOCK_FILE`], holding the holder's pid), released by the operating system
//!   however the process ends.

use std::path::{Path, PathBuf};
use thiserror::Error;

/// The lock file of an output folder (holds the pid of the process writing there).
pub const LOCK_FILE: &str = "sweep.lock";

/// What can go wrong with an output folder.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum StoreError {
    /// The operating system refused to read or write a file (permission, disk
    /// full, read-only folder): an environment failure, not bad input.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// A file whose content is not what this program writes (a foreign or
    /// damaged rows file, a spec file that is not JSON): names the file and line.
    #[error("{path}: {message}")]
    Data {
        /// The file.
        path: String,
        /// What is wrong, with the line where there is one.
        message: String,
    },
    /// Another process holds the output folder's lock.
    #[error(
        "{folder} is in use by another run ({holder}, lock file {lock}): wait for it to finish, or use another --out"
    )]
    Locked {
        /// The folder.
        folder: String,
        /// The lock file.
        lock: String,
        /// Who holds it, as far as the lock file says (`pid 1234`).
        holder: String,
    },
    /// A rows file with other columns than the run it is read for.
    #[error("{0}")]
    Mismatch(String),
}

impl StoreError {
    /// `path`: the operating system's reason `e`.
    pub fn io(path: &Path, e: impl std::fmt::Display) -> StoreError {
        StoreError::Io { path: path.display().to_string(), message: e.to_string() }
    }

    /// `path`: its content is wrong (`e` says how).
    pub fn data(path: &Path, e: impl std::fmt::Display) -> StoreError {
        StoreError::Data { path: path.display().to_string(), message: e.to_string() }
    }

    /// Whether the error is the environment's (the operating system refused a file,
    /// another run holds the folder) rather than the input's.
    pub fn is_environment(&self) -> bool {
        matches!(self, StoreError::Io { .. } | StoreError::Locked { .. })
    }
}

use StoreError as E;

/// A number in a rows file: six decimals (`inf` / `NaN` as Rust writes them), so
/// rows compare byte for byte whatever the platform's shortest representation.
pub fn fixed6(v: f64) -> String {
    if v.is_finite() { format!("{v:.6}") } else { v.to_string() }
}

/// Writes `bytes` to `path` whole or not at all: into `path` + `.tmp` beside it,
/// flushed and fsynced, then renamed over `path`, and the folder fsynced (Unix), so
/// a kill or a crash at any moment leaves the old file or the new one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), StoreError> {
    use std::io::Write as _;
    let mut tmp_name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    tmp_name.push(".tmp");
    let tmp = path.with_file_name(tmp_name);
    let mut f = std::fs::File::create(&tmp).map_err(|e| E::io(&tmp, e))?;
    f.write_all(bytes).and_then(|_| f.sync_all()).map_err(|e| E::io(&tmp, e))?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(|e| E::io(path, e))?;
    sync_folder(path.parent().unwrap_or(Path::new(".")));
    Ok(())
}

/// Makes a rename or a new file in `dir` durable (Unix; a no-op elsewhere). Best
/// effort: the file's own data is already fsynced, and a folder that cannot be
/// opened for this is no reason to fail a run.
fn sync_folder(dir: &Path) {
    #[cfg(unix)]
    {
        let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
    }
    #[cfg(not(unix))]
    let _ = dir;
}

/// The lock on an output folder, held while this value lives (released by the
/// operating system when the process ends, however it ends).
#[derive(Debug)]
pub struct FolderLock {
    _file: std::fs::File,
    folder: PathBuf,
}

impl FolderLock {
    /// The locked folder.
    pub fn folder(&self) -> &Path {
        &self.folder
    }
}

/// Takes the lock on `folder` (created if missing): `folder/sweep.lock`, locked
/// exclusively (flock on Unix), holding this process's pid. A folder another
/// process holds is [`StoreError::Locked`], naming that process's pid.
pub fn lock_folder(folder: &Path) -> Result<FolderLock, StoreError> {
    use fs4::fs_std::FileExt;
    use std::io::{Read as _, Seek as _, Write as _};
    std::fs::create_dir_all(folder).map_err(|e| E::io(folder, e))?;
    let path = folder.join(LOCK_FILE);
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| E::io(&path, e))?;
    if !FileExt::try_lock_exclusive(&file).map_err(|e| E::io(&path, e))? {
        let mut text = String::new();
        let _ = file.read_to_string(&mut text);
        return Err(locked(folder, &path, &text));
    }
    file.set_len(0)
        .and_then(|_| file.rewind())
        .and_then(|_| writeln!(file, "pid {}", std::process::id()))
        .and_then(|_| file.flush())
        .map_err(|e| E::io(&path, e))?;
    Ok(FolderLock { _file: file, folder: folder.to_path_buf() })
}

fn locked(folder: &Path, lock: &Path, text: &str) -> StoreError {
    let holder = text.trim();
    StoreError::Locked {
        folder: folder.display().to_string(),
        lock: lock.display().to_string(),
        holder: if holder.starts_with("pid ") { holder.to_string() } else { "pid unknown".to_string() },
    }
}

/// Checks that no process is writing into `folder` (a shard still running), without
/// creating anything there (it may be read-only): a folder without a lock file has
/// no running process.
pub fn check_not_locked(folder: &Path) -> Result<(), StoreError> {
    use fs4::fs_std::FileExt;
    use std::io::Read as _;
    let path = folder.join(LOCK_FILE);
    let Ok(mut file) = std::fs::File::open(&path) else { return Ok(()) };
    if !FileExt::try_lock_shared(&file).map_err(|e| E::io(&path, e))? {
        let mut text = String::new();
        let _ = file.read_to_string(&mut text);
        return Err(locked(folder, &path, &text));
    }
    Ok(())
}

/// The complete lines of a rows file: up to and including its last newline. What
/// follows it is a line torn by an interrupted write, and is dropped.
fn complete_lines(bytes: &[u8]) -> &[u8] {
    &bytes[..bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1)]
}

/// Reads a rows file whose header is `want` and whose first column numbers the
/// row below `count`: (line, number, fields). `names` is what a row is, what
/// holds `count` of them and what the file belongs to, for messages
/// (`("variant", "grid", "sweep")`, `("sample", "run", "robustness run")`). Checks
/// the text, the header and the numbers and names the line of a bad one; a
/// truncated last line (an interrupted write) is dropped, a file with no complete
/// line (killed while its header was written) has no rows. The sweep's and the
/// robustness runs' rows use it.
pub fn read_numbered_rows(
    path: &Path,
    want: &[String],
    count: usize,
    names: (&str, &str, &str),
) -> Result<Vec<(u64, usize, Vec<String>)>, StoreError> {
    let (what, whole, this) = names;
    let bytes = std::fs::read(path).map_err(|e| E::io(path, e))?;
    let complete = complete_lines(&bytes);
    if complete.is_empty() {
        return Ok(Vec::new());
    }
    if let Err(e) = std::str::from_utf8(complete) {
        let line = 1 + complete[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count();
        return Err(E::data(path, format!("line {line}: not UTF-8 text (not a row of this {this})")));
    }
    let mut rdr = csv::ReaderBuilder::new().has_headers(true).from_reader(complete);
    let got: Vec<String> =
        rdr.headers().map_err(|e| E::data(path, format!("line 1: {e}")))?.iter().map(String::from).collect();
    if got != want {
        return Err(StoreError::Mismatch(format!(
            "{}: columns {:?} do not match the {this}'s {:?}",
            path.display(),
            got,
            want
        )));
    }
    let mut out = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| E::data(path, csv_problem(&e, this)))?;
        let line = rec.position().map_or(0, |p| p.line());
        let bad = |problem: String| E::data(path, format!("line {line}: {problem} (not a row of this {this})"));
        let v: usize = rec[0].parse().map_err(|_| bad(format!("bad {what} number `{}`", &rec[0])))?;
        if v >= count {
            return Err(bad(format!("{what} {v}, but the {whole} has {count}")));
        }
        out.push((line, v, rec.iter().map(String::from).collect()));
    }
    Ok(out)
}

/// A CSV reader's error as "line N: what" (the line counted from 1, as an editor does).
fn csv_problem(e: &csv::Error, this: &str) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths { pos: Some(pos), expected_len, len } => {
            format!("line {}: {len} fields, expected {expected_len} (not a row of this {this})", pos.line())
        }
        _ => match e.position() {
            Some(pos) => format!("line {}: {e}", pos.line()),
            None => e.to_string(),
        },
    }
}

/// A rows file open for appending: one row per [`RowWriter::append`], written with
/// one write, flushed and (unless turned off) fsynced before it returns.
pub struct RowWriter {
    w: csv::Writer<std::fs::File>,
    path: PathBuf,
    fsync: bool,
}

impl RowWriter {
    /// Appends one row and makes it durable.
    pub fn append(&mut self, record: &[String]) -> Result<(), StoreError> {
        self.w.write_record(record).map_err(|e| E::io(&self.path, e))?;
        self.w.flush().map_err(|e| E::io(&self.path, e))?;
        if self.fsync {
            self.w.get_ref().sync_data().map_err(|e| E::io(&self.path, e))?;
        }
        Ok(())
    }
}

/// Opens the rows file `path`, whose CSV header is `header`, for appending. A new
/// file (or one killed before its header was complete) is created whole with its
/// header; a torn last line is dropped by writing the complete lines to a new file
/// and renaming it over the old one ([`write_atomic`]), so a kill during the repair
/// loses nothing. `fsync`: fsync every row (the default; `BIPED_SWEEP_FSYNC=0`
/// turns it off, see docs/reliability.md).
pub fn open_rows(path: &Path, header: &[String], fsync: bool) -> Result<RowWriter, StoreError> {
    let path = path.to_path_buf();
    let bytes = match std::fs::read(&path) {
        Ok(b) => Some(b),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(E::io(&path, e)),
    };
    match bytes.as_deref().map(complete_lines) {
        None | Some([]) => {
            let mut head = csv::WriterBuilder::new().has_headers(false).from_writer(Vec::new());
            head.write_record(header).map_err(|e| E::io(&path, e))?;
            let head = head.into_inner().map_err(|e| E::io(&path, e.error()))?;
            write_atomic(&path, &head)?;
        }
        Some(complete) if complete.len() < bytes.as_ref().map_or(0, Vec::len) => write_atomic(&path, complete)?,
        Some(_) => {}
    }
    let file = std::fs::OpenOptions::new().append(true).open(&path).map_err(|e| E::io(&path, e))?;
    let w = csv::WriterBuilder::new().has_headers(false).from_writer(file);
    Ok(RowWriter { w, path, fsync })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_locked_folder_names_the_holder_and_is_free_again_when_dropped() {
        let d = std::env::temp_dir().join(format!("biped-lock-test-{}", std::process::id()));
        let first = lock_folder(&d).unwrap();
        let e = lock_folder(&d).unwrap_err();
        assert!(e.is_environment());
        assert!(e.to_string().contains(&format!("pid {}", std::process::id())), "{e}");
        assert!(check_not_locked(&d).is_err());
        drop(first);
        check_not_locked(&d).unwrap();
        drop(lock_folder(&d).unwrap());
        let _ = std::fs::remove_dir_all(&d);
    }
}
