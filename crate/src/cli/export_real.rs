//! `planlab export-real`: the plan's waypoints in the real arena's camera frame, through the
//! perspective transform from the four corner markers, as cbs_output.yaml files (floats).

use super::files::{read_text as read, write_text};
use super::simulate::load;
use planlab::io;
use planlab::plan::Plan;
use planlab::robot::arena::{parse_markers, Arena};
use planlab::robot::fix;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Export real-arena waypoints (metres) for the robots, whole and per stage.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (env.yaml). Its fetch points cut a single plan into stages.
    pub env: PathBuf,
    /// Schedule file(s). Several are taken as the stages themselves.
    #[arg(required = true, num_args = 1..)]
    pub plan: Vec<PathBuf>,
    /// Corner markers: YAML (id500..id503 → [x, y], optionally `real:`/`sim:` sections) or
    /// the pasted `x:`/`y:` lines of the four markers' pose messages.
    #[arg(long)]
    pub markers: PathBuf,
    /// Output file for the whole plan; stage files are written beside it as
    /// <stem>_fetch_1.yaml, <stem>_fetch_2.yaml, …
    #[arg(short, long)]
    pub output: PathBuf,
}

pub fn run(args: Args) -> ExitCode {
    match export(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("planlab export-real: {message}");
            ExitCode::FAILURE
        }
    }
}

fn stage_path(out: &Path, k: usize) -> PathBuf {
    let stem = out
        .file_stem()
        .map_or_else(|| "cbs_output".into(), |s| s.to_string_lossy().into_owned());
    out.with_file_name(format!("{stem}_fetch_{k}.yaml"))
}

fn export(args: &Args) -> Result<(), String> {
    let markers = &args.markers;
    let (real, sim) =
        parse_markers(&read(markers)?).map_err(|e| format!("{}: {e}", markers.display()))?;
    let arena = Arena::new(real, sim).map_err(|e| format!("{}: {e}", markers.display()))?;
    let (_, plan, holds) = load(&args.env, &args.plan)?;
    let stages: Vec<Plan> = if args.plan.len() > 1 {
        args.plan
            .iter()
            .map(|p| io::read_plan(&read(p)?).map_err(|e| format!("{}: {e}", p.display())))
            .collect::<Result<_, _>>()?
    } else {
        let env = &args.env;
        match io::read_scenario(&read(env)?) {
            Ok(scenario) if scenario.agents.iter().any(|a| !a.fetch.is_empty()) => {
                io::split_stages(&scenario, &plan).map_err(|e| e.to_string())?
            }
            _ => Vec::new(),
        }
    };
    let extra: Vec<(&str, serde_yaml::Value)> = if holds.is_empty() {
        Vec::new()
    } else {
        vec![(fix::HOLDS_KEY, fix::holds_to_yaml(&holds))]
    };
    let mut written = vec![args.output.clone()];
    write_text(
        &args.output,
        &io::write_plan(&arena.plan_to_real(&plan), &extra),
    )?;
    for (k, stage) in stages.iter().enumerate() {
        let path = stage_path(&args.output, k + 1);
        write_text(&path, &io::write_plan(&arena.plan_to_real(stage), &[]))?;
        written.push(path);
    }
    let h = arena.sim_to_real_matrix();
    println!("sim → real perspective transform:");
    for r in 0..3 {
        println!(
            "  [{:>14.9} {:>14.9} {:>14.9}]",
            h[(r, 0)],
            h[(r, 1)],
            h[(r, 2)]
        );
    }
    println!("{:.4} m per cell", arena.cell_size_m());
    for p in written {
        println!("wrote {}", p.display());
    }
    Ok(())
}
