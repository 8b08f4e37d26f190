//! `planlab validate`: load a scenario and list every problem with it.

use std::process::ExitCode;

/// Load a scenario (env.yaml, or a map file plus an agents file) and print every problem.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario or map file (YAML).
    pub file: std::path::PathBuf,
    /// A separate agents file (actors.yaml) to combine with a map-only FILE.
    #[arg(long)]
    pub agents: Option<std::path::PathBuf>,
}

pub fn run(_args: Args) -> ExitCode {
    // Filled in by the YAML loader work (issue 2).
    todo!()
}
