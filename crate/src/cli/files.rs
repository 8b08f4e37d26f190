//! Reading and writing files for the subcommands, with messages that name the file.

use planlab::io::{self, LoadError};
use planlab::scenario::Scenario;
use std::path::Path;

/// The file's text; the error names the file and says what went wrong.
pub fn read_text(path: &Path) -> Result<String, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    io::decode(&bytes)
        .map(str::to_owned)
        .map_err(|e| located(path, e))
}

/// A load error prefixed with the file it is about.
pub fn located(path: &Path, e: LoadError) -> String {
    format!("{}: {e}", path.display())
}

/// Writes `text` to `path`, or to standard output when the path is `-`.
pub fn write_text(path: &Path, text: &str) -> Result<(), String> {
    if path == Path::new("-") {
        print!("{text}");
        return Ok(());
    }
    std::fs::write(path, text).map_err(|e| format!("{}: cannot write: {e}", path.display()))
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

/// Prints each problem to stderr with a count, and gives the failing exit code.
pub fn report_problems(problems: &[String]) -> std::process::ExitCode {
    for p in problems {
        eprintln!("{p}");
    }
    let n = problems.len();
    eprintln!("{n} problem{}", if n == 1 { "" } else { "s" });
    std::process::ExitCode::FAILURE
}
