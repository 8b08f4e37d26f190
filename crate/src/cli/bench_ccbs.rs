//! `planlab bench-ccbs`: the continuous CBS measurement of issue 12.

use super::continuous_args::ContinuousArgs;
use super::files::{load_scenario, report_problems};
use super::numbers::WALL_SECONDS;
use planlab::continuous::bench_ccbs::{measure, ALGOS};
use planlab::continuous::lab_scenarios::lab_scenario;
use std::path::PathBuf;
use std::process::ExitCode;

/// Plan generated 10 × 10 lab-style scenarios (seeds 0..N) and any SCENARIO files with
/// cbs-rrt-star, cbs-rrt and hybrid: time, constraint-tree nodes, sum of costs, the
/// independent checker's verdict, and whether grid CBS solves the scenario. Build with
/// --release for meaningful times.
#[derive(clap::Args)]
#[command(after_help = "Example:\n  \
    cargo run --release -- bench-ccbs --scenarios 60 static/scenarios/*.yaml")]
pub struct Args {
    /// More scenarios to plan (env.yaml files).
    pub files: Vec<PathBuf>,
    /// Generated lab-style scenarios, seeds FROM..N.
    #[arg(long, value_name = "N", default_value_t = 60)]
    pub scenarios: u64,
    /// The first generated scenario's seed.
    #[arg(long, value_name = "FROM", default_value_t = 0)]
    pub from: u64,
    /// The planners' seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Seconds after which a planner still searching is stopped (counted as not solved),
    /// 0 < S ≤ 86400.
    #[arg(long, value_name = "S", default_value_t = 30.0, value_parser = WALL_SECONDS.parser())]
    pub time_limit: f64,
    #[command(flatten)]
    pub settings: ContinuousArgs,
}

pub fn run(args: Args) -> ExitCode {
    let params = match args.settings.checked_params() {
        Ok(p) => p,
        Err(p) => return report_problems(&p),
    };
    let mut scenarios = Vec::new();
    for seed in args.from..args.scenarios {
        scenarios.push((format!("lab-{seed}"), lab_scenario(seed)));
    }
    for f in &args.files {
        match load_scenario(f, None) {
            Ok(s) => scenarios.push((f.display().to_string(), s)),
            Err(p) => return report_problems(&p),
        }
    }
    let started = std::time::Instant::now();
    let mut clock = || started.elapsed().as_secs_f64() * 1000.0;
    print!("{:<40} {:>6} {:>5}", "scenario", "robots", "grid");
    for a in ALGOS {
        print!(" {a:>26}");
    }
    println!();
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); ALGOS.len()];
    let (mut missed, mut unsafe_plans) = (0, 0);
    for (name, scenario) in &scenarios {
        let limit_ms = args.time_limit * 1000.0;
        let row = measure(name, scenario, &params, args.seed, limit_ms, &mut clock);
        print!(
            "{:<40} {:>6} {:>5}",
            row.name,
            row.robots,
            if row.grid_cbs_solves { "yes" } else { "no" }
        );
        for (k, r) in row.runs.iter().enumerate() {
            let cell = match (&r.failure, &r.violation) {
                (Some(_), _) => format!("FAIL {:.0} ms", r.ms),
                (None, Some(_)) => format!("UNSAFE {:.0} ms", r.ms),
                (None, None) => format!(
                    "{:.0} ms {} n {} {}k",
                    r.ms,
                    r.ct_nodes,
                    r.sum_of_costs,
                    (r.samples + 500) / 1000
                ),
            };
            print!(" {cell:>26}");
            if row.grid_cbs_solves {
                times[k].push(r.ms);
                missed += usize::from(r.failure.is_some());
            }
            unsafe_plans += usize::from(r.violation.is_some());
        }
        println!();
        for r in &row.runs {
            if let Some(why) = r.failure.as_ref().or(r.violation.as_ref()) {
                println!("    {}: {why}", r.algo);
            }
        }
    }
    println!("\nover the scenarios grid CBS solves (wall-clock, other load inflates it):");
    for (k, a) in ALGOS.iter().enumerate() {
        let t = &mut times[k];
        t.sort_by(f64::total_cmp);
        let pick = |q: f64| {
            t.get(((t.len() as f64 - 1.0) * q).round() as usize)
                .copied()
        };
        let within = t.iter().filter(|&&ms| ms <= 1000.0).count();
        println!(
            "  {a:<14} median {:>7.1} ms, 90th {:>7.1} ms, worst {:>7.1} ms, {within}/{} within 1 s",
            pick(0.5).unwrap_or(0.0),
            pick(0.9).unwrap_or(0.0),
            pick(1.0).unwrap_or(0.0),
            t.len()
        );
    }
    println!("unsolved that grid CBS solves: {missed}; plans failing the checker: {unsafe_plans}");
    if missed == 0 && unsafe_plans == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
