//! `planlab bench`: run a planner on every instance in a folder and summarise.

use super::files::{load_scenario, read_text};
use super::planning::PlanningArgs;
use planlab::check::check_grid_plan;
use planlab::search::outcome::Outcome;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Plan every scenario (*.yaml) under DIR (recursively) and print, per instance, whether it
/// was solved, its sum of costs, time and expansions, and per (folder, robot count) the solved
/// count and median time. Costs are compared with DIR/reference_costs.csv when present.
/// With --map and --scen instead of DIR: the MovingAI benchmark, the first k tasks of each
/// scen file per k, one row per k (solved, median time, sum of costs) as CSV or JSON.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  \
    planlab bench tests/fixtures/benchmark --algo cbs --time-limit 30\n  \
    planlab bench --map random-32-32-20.map --scen random-32-32-20-random-1.scen \\\n      \
    --agents 10,20,30 --algo eecbs --suboptimality 1.2 --time-limit 30 --format csv")]
pub struct Args {
    /// The folder of instances: every scenario (*.yaml) below it, with its
    /// reference_costs.csv if it has one (not with --map).
    #[arg(required_unless_present = "map", conflicts_with = "map")]
    pub dir: Option<PathBuf>,
    /// A MovingAI .map file (with --scen).
    #[arg(long, requires = "scen", value_name = "F.map")]
    pub map: Option<PathBuf>,
    /// MovingAI .scen files for --map (repeat for several).
    #[arg(long, requires = "map", value_name = "F.scen")]
    pub scen: Vec<PathBuf>,
    /// Robot counts k for --map (default 10, 20, … up to the scen files' tasks).
    #[arg(long, value_name = "K,K,…", value_parser = super::bench_movingai::parse_agent_counts)]
    pub agents: Option<super::bench_movingai::AgentCounts>,
    /// Row format for --map.
    #[arg(long, value_enum, default_value = "csv")]
    pub format: super::bench_movingai::Format,
    #[command(flatten)]
    pub planning: PlanningArgs,
    /// Only instances whose path contains this text.
    #[arg(long)]
    pub filter: Option<String>,
}

/// Every *.yaml below `dir`; only `dir` itself must be readable (an unreadable subfolder is
/// skipped, as a stray file is).
fn yaml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            yaml_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "yaml" || e == "yml") {
            out.push(p);
        }
    }
}

/// reference_costs.csv: file → sum of costs.
fn references(dir: &Path) -> HashMap<String, u64> {
    let Ok(text) = read_text(&dir.join("reference_costs.csv")) else {
        return HashMap::new();
    };
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some((f.first()?.to_string(), f.get(2)?.parse().ok()?))
        })
        .collect()
}

/// Instance files sort by their example number, not as text (ex10 after ex9).
fn natural_key(p: &Path) -> (String, u64, u64) {
    let s = p.to_string_lossy().to_string();
    let num = |tag: &str| -> u64 {
        s.find(tag)
            .map(|i| {
                s[i + tag.len()..]
                    .chars()
                    .take_while(|c| c.is_ascii_digit())
                    .collect::<String>()
            })
            .and_then(|d| d.parse().ok())
            .unwrap_or(0)
    };
    let stem = s.split("_agents").next().unwrap_or(&s).to_string();
    (stem, num("_agents"), num("_ex"))
}

pub fn run(args: Args) -> ExitCode {
    if let Err(problems) = args.planning.grid_algorithm() {
        return super::files::report_problems(&problems);
    }
    let dir = match (&args.dir, &args.map) {
        (_, Some(map)) => {
            return super::bench_movingai::run(
                map,
                &args.scen,
                args.agents.as_ref().map(|a| a.0.as_slice()),
                &args.planning,
                args.format,
            )
        }
        (Some(dir), None) => dir.clone(),
        (None, None) => {
            return super::files::report_problems(
                &["give a folder DIR, or --map and --scen".into()],
            )
        }
    };
    let shown = dir.display();
    if let Err(e) = std::fs::read_dir(&dir) {
        let why = if dir.is_file() {
            "a file, not a folder of instances".to_owned()
        } else {
            format!("cannot read the folder: {e}")
        };
        return super::files::report_problems(&[format!("{shown}: {why}")]);
    }
    let mut files = Vec::new();
    yaml_files(&dir, &mut files);
    files.retain(|f| {
        args.filter
            .as_ref()
            .is_none_or(|t| f.to_string_lossy().contains(t.as_str()))
    });
    if files.is_empty() {
        return super::files::report_problems(&[format!(
            "{shown}: no instance files (*.yaml){}",
            args.filter
                .as_ref()
                .map_or(String::new(), |t| format!(" whose path contains {t:?}"))
        )]);
    }
    let mut instances = 0;
    files.sort_by_key(|f| natural_key(f));
    let refs = references(&dir);
    // (folder, robots) → (solved, total, times of solved).
    let mut buckets: BTreeMap<(String, usize), (usize, usize, Vec<f64>)> = BTreeMap::new();
    let mut failures = 0;
    println!(
        "{:<55} {:>7} {:>6} {:>6} {:>9} {:>9} {:>10}",
        "instance", "result", "soc", "ref", "time_s", "hl_exp", "ll_exp"
    );
    for file in &files {
        let rel = file
            .strip_prefix(&dir)
            .unwrap_or(file)
            .to_string_lossy()
            .to_string();
        let scenario = match load_scenario(file, None) {
            Ok(s) => s,
            Err(_) => continue, // not a scenario (a plan, a README's sibling): skip it
        };
        instances += 1;
        let folder = Path::new(&rel)
            .parent()
            .map(|p| p.to_string_lossy().to_string())
            .unwrap_or_default();
        let bucket = buckets.entry((folder, scenario.agents.len())).or_default();
        bucket.1 += 1;
        let (outcome, took) = match args.planning.run(&scenario) {
            Ok(r) => r,
            Err(p) => {
                println!("{rel:<55} invalid: {}", p.join("; "));
                continue;
            }
        };
        let reference = refs.get(&rel).copied();
        let ref_text = reference.map_or("-".to_string(), |r| r.to_string());
        match &outcome {
            Outcome::Solved(sol) => {
                let st = &sol.statistics;
                let mut note = String::new();
                let violations = check_grid_plan(&scenario, &sol.plan);
                if !violations.is_empty() {
                    note = format!("  INVALID: {}", violations[0]);
                    failures += 1;
                }
                if let (Some(bound), Some(ratio)) = (st.lower_bound, st.suboptimality_ratio()) {
                    note.push_str(&format!("  lb {bound} ratio {ratio:.3}"));
                    if ratio > args.planning.suboptimality.get() + 1e-9 {
                        note.push_str("  ABOVE ITS FACTOR");
                        failures += 1;
                    }
                }
                if let Some(r) = reference {
                    if st.sum_of_costs < r {
                        note.push_str("  BELOW REFERENCE");
                        failures += 1;
                    } else if st.sum_of_costs > r {
                        note.push_str(&format!(
                            "  +{:.1}%",
                            100.0 * (st.sum_of_costs - r) as f64 / r as f64
                        ));
                    }
                }
                bucket.0 += 1;
                bucket.2.push(took.as_secs_f64());
                println!(
                    "{rel:<55} {:>7} {:>6} {:>6} {:>9.3} {:>9} {:>10}{note}",
                    "solved",
                    st.sum_of_costs,
                    ref_text,
                    took.as_secs_f64(),
                    st.high_level_expanded,
                    st.low_level_expanded
                );
            }
            other => println!(
                "{rel:<55} {:>7} {:>6} {:>6} {:>9.3}  {}",
                "failed",
                "-",
                ref_text,
                took.as_secs_f64(),
                other.describe()
            ),
        }
    }
    println!(
        "\n{:<20} {:>6} {:>8} {:>14}",
        "bucket", "robots", "solved", "median_time_s"
    );
    for ((folder, robots), (solved, total, mut times)) in buckets {
        times.sort_by(f64::total_cmp);
        let median = if times.is_empty() {
            "-".to_string()
        } else {
            format!("{:.3}", times[times.len() / 2])
        };
        println!(
            "{folder:<20} {robots:>6} {:>8} {median:>14}",
            format!("{solved}/{total}")
        );
    }
    if instances == 0 {
        return super::files::report_problems(&[format!(
            "{shown}: none of its {} *.yaml files is a valid scenario; check one with \
             `planlab validate FILE`",
            files.len()
        )]);
    }
    if failures > 0 {
        super::files::report_problems(&[format!(
            "{shown}: {failures} plans were invalid or cheaper than the reference optimum"
        )])
    } else {
        ExitCode::SUCCESS
    }
}
