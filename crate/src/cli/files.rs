//! Reading and writing files for the subcommands, with messages that name the file.

use planlab::io::guard::MAX_INPUT_BYTES;
use planlab::io::{self, LoadError};
use planlab::scenario::Scenario;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// The file's text (`-` reads standard input); the error names the file and says what went
/// wrong. At most [`MAX_INPUT_BYTES`] are read, so `/dev/zero` or a huge file is refused at
/// the limit instead of filling memory.
pub fn read_text(path: &Path) -> Result<String, String> {
    let cannot = |e: std::io::Error| format!("{}: cannot read: {e}", path.display());
    let source: Box<dyn Read> = if path == Path::new("-") {
        Box::new(std::io::stdin())
    } else {
        Box::new(std::fs::File::open(path).map_err(cannot)?)
    };
    let mut bytes = Vec::new();
    source
        .take(MAX_INPUT_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    io::decode(&bytes)
        .map(str::to_owned)
        .map_err(|e| located(path, e))
}

/// A load error prefixed with the file it is about.
pub fn located(path: &Path, e: LoadError) -> String {
    format!("{}: {e}", path.display())
}

/// Writes `text` to `path`, or to standard output when the path is `-`; see
/// [`write_files`].
pub fn write_text(path: &Path, text: &str) -> Result<(), String> {
    if path == Path::new("-") {
        print!("{text}");
        return Ok(());
    }
    write_files(&[(path.to_path_buf(), text.to_owned())])
}

/// Writes every file or none: each text goes to a temporary file in its target's folder,
/// and only when all are written are they renamed into place. A refused run (a folder in
/// the way, a full disk, a read-only folder) leaves every target as it was, never created,
/// truncated or half-written. A target that is a device, a pipe or a socket (`-o
/// /dev/null`, a FIFO) is written in place: renaming a file over it would replace the device
/// itself (as root, `/dev/null` became a regular file, and every program reading it then
/// read what others had thrown away).
pub fn write_files(files: &[(PathBuf, String)]) -> Result<(), String> {
    let cannot =
        |path: &Path, e: &dyn std::fmt::Display| format!("{}: cannot write: {e}", path.display());
    for (path, _) in files {
        if path.is_dir() {
            return Err(cannot(path, &"a folder is in the way"));
        }
    }
    let mut written: Vec<(PathBuf, &Path)> = Vec::new();
    let mut outcome = Ok(());
    for (path, text) in files {
        if is_special(path) {
            let result = std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .and_then(|mut f| f.write_all(text.as_bytes()));
            if let Err(e) = result {
                outcome = Err(cannot(path, &e));
                break;
            }
            continue;
        }
        let temp = temporary_beside(path);
        let result = std::fs::File::create_new(&temp)
            .and_then(|mut f| f.write_all(text.as_bytes()).and_then(|()| f.sync_all()));
        // Listed before checking, so a half-written temporary file is removed too.
        written.push((temp, path));
        if let Err(e) = result {
            outcome = Err(cannot(path, &e));
            break;
        }
    }
    if outcome.is_ok() {
        for (temp, path) in &written {
            if let Err(e) = std::fs::rename(temp, path) {
                outcome = Err(cannot(path, &e));
                break;
            }
        }
    }
    // After a failure, whatever was not renamed is removed; after success nothing is left.
    for (temp, _) in &written {
        let _ = std::fs::remove_file(temp);
    }
    outcome
}

/// Whether `path` is there and is neither a regular file nor a folder (a device, a pipe, a
/// socket), following symbolic links.
fn is_special(path: &Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// A name in `path`'s folder that no other run uses: `.NAME.planlab-PID-N.tmp`.
fn temporary_beside(path: &Path) -> PathBuf {
    use std::sync::atomic::{AtomicU32, Ordering};
    static NEXT: AtomicU32 = AtomicU32::new(0);
    let name = path
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.planlab-{}-{n}.tmp", std::process::id()))
}

/// A scenario to plan for: ENV alone (agents + map), or ENV's map with an agents file. Every
/// problem comes back, prefixed with the file it is about, so the user can fix them at once.
pub fn load_scenario(env: &Path, agents: Option<&Path>) -> Result<Scenario, Vec<String>> {
    let env_text = read_text(env).map_err(|e| vec![e])?;
    let (scenario, blame) = match agents {
        Some(agents_file) => {
            let agents_text = read_text(agents_file).map_err(|e| vec![e])?;
            let grid = io::read_map(&env_text).map_err(|e| vec![located(env, e)])?;
            let agents =
                io::read_agents(&agents_text).map_err(|e| vec![located(agents_file, e)])?;
            (io::combine(grid, agents), agents_file)
        }
        None => (
            io::read_scenario(&env_text).map_err(|e| vec![located(env, e)])?,
            env,
        ),
    };
    let problems = scenario.validate();
    if problems.is_empty() {
        Ok(scenario)
    } else {
        Err(problems
            .iter()
            .map(|p| format!("{}: {p}", blame.display()))
            .collect())
    }
}

/// The exit code of a subcommand's result: 0, or its problems reported as
/// [`report_problems`] does.
pub fn finish(result: Result<(), Vec<String>>) -> std::process::ExitCode {
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(problems) => report_problems(&problems),
    }
}

/// Prints each problem to stderr with a count, and gives the failing exit code. Every
/// subcommand reports this way: `FILE: place: what` lines, then `N problem(s)`.
pub fn report_problems(problems: &[String]) -> std::process::ExitCode {
    for p in problems {
        eprintln!("{p}");
    }
    let n = problems.len();
    eprintln!("{n} problem{}", if n == 1 { "" } else { "s" });
    std::process::ExitCode::FAILURE
}
