//! `planlab export-real`: the plan's waypoints in the real arena's camera frame, through the
//! perspective transform from the four corner markers, as cbs_output.yaml files (floats).

use super::files::{finish, located, read_text as read, write_files};
use super::simulate::load;
use planlab::io;
use planlab::plan::Plan;
use planlab::robot::arena::{parse_markers, Arena};
use planlab::robot::export::{self, CornerPreset, StageNames};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Export real-arena waypoints (metres) for the robots, whole and per stage.
#[derive(clap::Args)]
#[command(after_help = "Example (from the repository's folder):\n  \
    planlab plan static/scenarios/final_challenge.yaml -o cbs_output.yaml\n  \
    planlab export-real static/scenarios/final_challenge.yaml cbs_output.yaml \
    --markers examples/markers.yaml -o real.yaml")]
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
    /// <stem>_fetch_1.yaml, <stem>_fetch_2.yaml, … (or --stage-names lab-ros).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Where the markers sit in simulation coordinates: `course` (0, 0)…(10, 10) as the
    /// course's Week_08 script, `student` (−1, −1)…(10, 10) as the student's ROS scripts, or
    /// `custom` (the marker file's `sim:` section) [default: custom if the file has `sim:`,
    /// else student].
    #[arg(long, value_parser = ["course", "student", "custom"])]
    pub corners: Option<String>,
    /// Stage file names: `planlab` (<stem>_fetch_k.yaml) or `lab-ros` (the two files the
    /// student's ROS script opens: cbs_output_1_fetch.yaml, cbs_output_rrt_2.yaml).
    #[arg(long, value_parser = super::stage_names_parser(), default_value = "planlab")]
    pub stage_names: StageNames,
    /// Write the robots in name order, as the course's scripts' safe_dump does (the ROS
    /// script assigns robots by file order).
    #[arg(long)]
    pub sort_by_name: bool,
}

pub fn run(args: Args) -> ExitCode {
    finish(export(&args).map_err(|e| vec![e]))
}

fn stage_path(out: &Path, names: StageNames, k: usize, count: usize) -> Result<PathBuf, String> {
    let stem = out
        .file_stem()
        .map_or_else(|| "cbs_output".into(), |s| s.to_string_lossy().into_owned());
    Ok(out.with_file_name(names.file_name(&stem, k, count)?))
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
    let (real, custom) = parse_markers(&read(markers)?).map_err(|e| located_text(markers, &e))?;
    let sim = match args.corners.as_deref() {
        Some("course") => CornerPreset::Course.sim_corners(),
        Some("student") => CornerPreset::Student.sim_corners(),
        _ => custom,
    };
    let arena = Arena::new(real, sim).map_err(|e| located_text(markers, &e))?;
    let (_, plan, holds) = load(&args.env, &args.plan)?;
    let order = |p: Plan| {
        if args.sort_by_name {
            export::sorted_by_name(&p)
        } else {
            p
        }
    };
    let plan = order(plan);
    let given: Vec<Plan> = if args.plan.len() > 1 {
        args.plan
            .iter()
            .map(|p| io::read_plan(&read(p)?).map_err(|e| located(p, e)))
            .collect::<Result<_, _>>()?
    } else {
        Vec::new()
    };
    let scenario = io::read_scenario(&read(&args.env)?).ok();
    let stages: Vec<Plan> = export::stages_of(scenario.as_ref(), &given, &plan)?
        .into_iter()
        .map(order)
        .collect();
    let files = export::real_arena_files(&arena, &plan, &stages, &holds);
    let count = files.stages.len();
    let mut outputs = vec![(args.output.clone(), files.whole)];
    for (k, stage) in files.stages.into_iter().enumerate() {
        outputs.push((
            stage_path(&args.output, args.stage_names, k + 1, count)?,
            stage,
        ));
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
    println!(
        "simulation corners TL {:?}, TR {:?}, BR {:?}, BL {:?}",
        sim[0], sim[1], sim[2], sim[3]
    );
    println!("{:.4} m per cell", arena.cell_size_m());
    for p in written {
        println!("wrote {}", p.display());
    }
    Ok(())
}

fn located_text(path: &Path, e: &dyn std::fmt::Display) -> String {
    format!("{}: {e}", path.display())
}
