//! `planlab export-real`: the plan's waypoints in the real arena's camera frame, through the
//! perspective transform from the four corner markers, as cbs_output.yaml files (floats).

use super::files::{read_text as read, write_text};
use super::simulate::load;
use planlab::io;
use planlab::plan::Plan;
use planlab::robot::arena::{parse_markers, Arena};
use planlab::robot::export::{self, CornerPreset, StageNames};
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
    match export(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("planlab export-real: {message}");
            ExitCode::FAILURE
        }
    }
}

fn stage_path(out: &Path, names: StageNames, k: usize, count: usize) -> Result<PathBuf, String> {
    let stem = out
        .file_stem()
        .map_or_else(|| "cbs_output".into(), |s| s.to_string_lossy().into_owned());
    Ok(out.with_file_name(names.file_name(&stem, k, count)?))
}

fn export(args: &Args) -> Result<(), String> {
    let markers = &args.markers;
    let text = read(markers)?;
    let (real, custom) = parse_markers(&text).map_err(|e| format!("{}: {e}", markers.display()))?;
    let sim = match args.corners.as_deref() {
        Some("course") => CornerPreset::Course.sim_corners(),
        Some("student") => CornerPreset::Student.sim_corners(),
        _ => custom,
    };
    let arena = Arena::new(real, sim).map_err(|e| format!("{}: {e}", markers.display()))?;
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
            .map(|p| io::read_plan(&read(p)?).map_err(|e| format!("{}: {e}", p.display())))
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
    let paths: Vec<PathBuf> = (1..=count)
        .map(|k| stage_path(&args.output, args.stage_names, k, count))
        .collect::<Result<_, _>>()?;
    let mut written = vec![args.output.clone()];
    write_text(&args.output, &files.whole)?;
    for (path, stage) in paths.into_iter().zip(&files.stages) {
        write_text(&path, stage)?;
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
