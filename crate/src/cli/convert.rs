//! `planlab convert`: other scenario formats into one env.yaml, and a plan into the
//! per-stage files the robot scripts load.

use super::files::{located, read_text, report_problems, write_files, write_text};
use super::numbers::whole;
use super::validate::checked;
use clap::ArgGroup;
use planlab::io;
use planlab::robot::export::StageNames;
use planlab::scenario::MAX_AGENTS;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Convert files into the formats the lab scripts and planlab read.
///
/// Exactly one source:
///
///   --stages STAGE1 STAGE2     a fetch task the lab planned as two env files (stage 1's
///                              goals are the fetch points, stage 2 starts at them) -> one
///                              env.yaml whose agents have `fetch` points.
///
///   --map F.map --scen F.scen --agents K
///                              a MovingAI benchmark map and the first K tasks of its
///                              scenario list -> env.yaml (rows flipped so y points up).
///
///   --split PLAN --scenario ENV
///                              a schedule (cbs_output.yaml) for a scenario with fetch
///                              points -> one schedule per stage, OUT_fetch_1.yaml,
///                              OUT_fetch_2.yaml, ..., each restarting at t = 0, for robot
///                              scripts that drive one file after the other.
///
/// The scenario is validated before anything is written; with problems nothing is written
/// and the exit code is 1.
#[derive(clap::Args)]
#[command(
    verbatim_doc_comment,
    group(ArgGroup::new("source").required(true).args(["stages", "map", "split"])),
    after_help = "Examples (from the repository's folder; the lab's two-stage pair is in \
        tests/fixtures/lab/student/turtlebot_simulation_pybullet/final_challenge):\n  \
        planlab convert --stages tests/fixtures/lab/student/turtlebot_simulation_pybullet/final_challenge/env_2.yaml \
        tests/fixtures/lab/student/turtlebot_simulation_pybullet/final_challenge/env_2_stage.yaml -o challenge.yaml\n  \
        planlab convert --map tests/fixtures/movingai/random-32-32-20.map \
        --scen tests/fixtures/movingai/random-32-32-20-random-1.scen --agents 10 -o random.yaml\n  \
        planlab plan challenge.yaml -o cbs_output.yaml\n  \
        planlab convert --split cbs_output.yaml --scenario challenge.yaml -o cbs_output.yaml"
)]
pub struct Args {
    /// Stage 1 and stage 2 env files of a two-stage fetch task. Stage 2 may be agents-only.
    #[arg(long, num_args = 2, value_names = ["STAGE1", "STAGE2"])]
    pub stages: Option<Vec<PathBuf>>,
    /// A MovingAI .map file (needs --scen and --agents).
    #[arg(long, value_name = "FILE.map", requires_all = ["scen", "agents"])]
    pub map: Option<PathBuf>,
    /// The MovingAI .scen file of the map.
    #[arg(long, value_name = "FILE.scen", requires = "map")]
    pub scen: Option<PathBuf>,
    /// How many agents to take from the .scen (its first K tasks), 1..=1000.
    #[arg(long, value_name = "K", requires = "map", value_parser = whole(1..=MAX_AGENTS))]
    pub agents: Option<usize>,
    /// A schedule (cbs_output.yaml) to cut into one file per stage (needs --scenario).
    #[arg(long, value_name = "PLAN", requires = "scenario")]
    pub split: Option<PathBuf>,
    /// The scenario (with fetch points) the schedule to --split was planned for.
    #[arg(long, value_name = "ENV", requires = "split")]
    pub scenario: Option<PathBuf>,
    /// Where to write: a file, or `-` for standard output. With --split, the stage files are
    /// named after it: `-o cbs_output.yaml` writes cbs_output_fetch_1.yaml, ...
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// With --split: `planlab` (OUT_fetch_k.yaml) or `lab-ros` (cbs_output_1_fetch.yaml and
    /// cbs_output_rrt_2.yaml beside OUT, the names the student's ROS script opens).
    #[arg(long, value_parser = super::stage_names_parser(), default_value = "planlab", requires = "split")]
    pub stage_names: StageNames,
}

pub fn run(args: Args) -> ExitCode {
    let outcome = if let (Some(plan), Some(scenario)) = (&args.split, &args.scenario) {
        split(plan, scenario, &args.output, args.stage_names)
    } else {
        convert(&args)
    };
    match outcome {
        Ok(message) => {
            eprintln!("{message}");
            ExitCode::SUCCESS
        }
        Err(problems) => report_problems(&problems),
    }
}

fn convert(args: &Args) -> Result<String, Vec<String>> {
    let one = |e: String| vec![e];
    let (scenario, source) = match (&args.stages, &args.map, &args.scen, args.agents) {
        (Some(stages), ..) => {
            let (s1, s2) = (&stages[0], &stages[1]);
            let scenario =
                io::read_two_stage(&read_text(s1).map_err(one)?, &read_text(s2).map_err(one)?)
                    .map_err(|e| one(format!("{} + {}: {e}", s1.display(), s2.display())))?;
            (scenario, s2.clone())
        }
        (None, Some(map), Some(scen), Some(k)) => {
            let grid = io::read_movingai_map(&read_text(map).map_err(one)?)
                .map_err(|e| one(located(map, e)))?;
            let tasks = io::read_movingai_scen(&read_text(scen).map_err(one)?)
                .map_err(|e| one(located(scen, e)))?;
            let agents =
                io::movingai_agents(&grid, &tasks, k).map_err(|e| one(located(scen, e)))?;
            (io::combine(grid, agents), scen.clone())
        }
        // clap's argument groups make every other combination impossible.
        _ => {
            return Err(one(
                "give --stages, or --map with --scen and --agents".to_owned()
            ))
        }
    };
    let summary = checked(&scenario, &source)?;
    write_text(&args.output, &io::write_scenario(&scenario)).map_err(one)?;
    let target = if args.output == Path::new("-") {
        "standard output".to_owned()
    } else {
        args.output.display().to_string()
    };
    Ok(format!("wrote {target} ({summary})"))
}

fn split(
    plan_file: &Path,
    scenario_file: &Path,
    output: &Path,
    names: StageNames,
) -> Result<String, Vec<String>> {
    let one = |e: String| vec![e];
    if output == Path::new("-") {
        return Err(one(
            "--split writes one file per stage; give -o a file name to name them after".to_owned(),
        ));
    }
    let scenario = io::read_scenario(&read_text(scenario_file).map_err(one)?)
        .map_err(|e| one(located(scenario_file, e)))?;
    checked(&scenario, scenario_file)?;
    let plan = io::read_plan(&read_text(plan_file).map_err(one)?)
        .map_err(|e| one(located(plan_file, e)))?;
    io::check_plan_on_map(&plan, &scenario.grid).map_err(|e| one(located(plan_file, e)))?;
    let stages = io::split_stages(&scenario, &plan).map_err(|e| {
        one(format!(
            "{}: {e} (is it the plan for {}?)",
            plan_file.display(),
            scenario_file.display()
        ))
    })?;
    let stem = output
        .file_stem()
        .map_or_else(|| "cbs_output".into(), |s| s.to_string_lossy().into_owned());
    let files: Vec<(PathBuf, String)> = stages
        .iter()
        .enumerate()
        .map(|(k, stage)| {
            let name = names.file_name(&stem, k + 1, stages.len())?;
            Ok((output.with_file_name(name), io::write_plan(stage, &[])))
        })
        .collect::<Result<_, String>>()
        .map_err(one)?;
    // All stage files or none: a refused run leaves the old ones as they were.
    write_files(&files).map_err(one)?;
    let written: Vec<String> = files.iter().map(|(p, _)| p.display().to_string()).collect();
    Ok(format!("wrote {}", written.join(", ")))
}
