//! `planlab export-real`: the plan's waypoints in the real arena's camera frame, through the
//! perspective transform from the four corner markers, as cbs_output.yaml files (floats).

use super::files::{finish, located, read_text as read, write_files};
use super::simulate::load;
use planlab::io;
use planlab::plan::Plan;
use planlab::robot::arena::{parse_markers, Arena};
use planlab::robot::export;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Export real-arena waypoints (metres) for the robots, whole and per stage.
#[derive(clap::Args)]
#[command(after_help = "Example (from the repository's folder):\n  \
    planlab plan static/scenarios/final_challenge.yaml -o cbs_output.yaml\n  \
    planlab export-real static/scenarios/final_challenge.yaml cbs_output.yaml \
    --markers examples/arena_markers.yaml -o real.yaml")]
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
    finish(export(&args).map_err(|e| vec![e]))
}

fn stage_path(out: &Path, k: usize) -> PathBuf {
    let stem = out
        .file_stem()
        .map_or_else(|| "cbs_output".into(), |s| s.to_string_lossy().into_owned());
    out.with_file_name(format!("{stem}_fetch_{k}.yaml"))
}

fn export(args: &Args) -> Result<(), String> {
    if args.output == Path::new("-") {
        return Err(
            "-o: export-real writes a file per stage beside the whole plan; give a \
                    file name, not -"
                .into(),
        );
    }
    let markers = &args.markers;
    let (real, sim) = parse_markers(&read(markers)?).map_err(|e| located_text(markers, &e))?;
    let arena = Arena::new(real, sim).map_err(|e| located_text(markers, &e))?;
    let (_, plan, holds) = load(&args.env, &args.plan)?;
    let given: Vec<Plan> = if args.plan.len() > 1 {
        args.plan
            .iter()
            .map(|p| io::read_plan(&read(p)?).map_err(|e| located(p, e)))
            .collect::<Result<_, _>>()?
    } else {
        Vec::new()
    };
    let scenario = io::read_scenario(&read(&args.env)?).ok();
    let stages = export::stages_of(scenario.as_ref(), &given, &plan)?;
    let files = export::real_arena_files(&arena, &plan, &stages, &holds);
    let mut outputs = vec![(args.output.clone(), files.whole)];
    for (k, stage) in files.stages.into_iter().enumerate() {
        outputs.push((stage_path(&args.output, k + 1), stage));
    }
    // All files or none: a refused run leaves the old ones as they were.
    write_files(&outputs)?;
    let written: Vec<PathBuf> = outputs.into_iter().map(|(p, _)| p).collect();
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

fn located_text(path: &Path, e: &dyn std::fmt::Display) -> String {
    format!("{}: {e}", path.display())
}
