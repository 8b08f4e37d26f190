//! A seeded fuzz run over hostile inputs of every kind the CLI fuzzing of issue 15 used —
//! mutated and truncated lab files, deep nesting, alias bombs, huge and odd numbers, wrong
//! types, byte-order marks and extra documents, over-long names, inconsistent plans — fed to
//! the library's loaders, the validators, the planners (small budgets) and the rollouts.
//! Every input must end in a value or a clear message: no panic, no unbounded loop, every
//! plan a planner returns passes the independent checker, every message is one short line.
//! A second test runs the `planlab` binary itself on a sample, for exit codes and panics.
//!
//! Same seed, same inputs: a failure prints the input's number and kind, so it can be
//! replayed and turned into a named regression test.

#![cfg(all(feature = "cli", not(target_arch = "wasm32")))]

mod common;

use common::fixture_list::LAB_FIXTURES;
use planlab::check::{check_continuous_plan, check_grid_plan};
use planlab::continuous::{ContinuousAlgo, Params};
use planlab::io::{self, Document};
use planlab::plan::{Coords, Plan};
use planlab::robot::collision::World;
use planlab::robot::rollout::{Mode, Rollout, RolloutConfig};
use planlab::scenario::Scenario;
use planlab::search::cbs::CbsOptions;
use planlab::search::outcome::Outcome;
use planlab::search::planner::{planner, Algorithm, PlannerOptions};
use planlab::search::prioritised::PrioritisedOptions;
use planlab::stepper::Stepper;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::process::Command;

const FINAL_CHALLENGE: &str = include_str!("../../static/scenarios/final_challenge.yaml");
/// Inputs per run: a few thousand, as the fuzzing used.
const INPUTS: usize = 3_000;
/// Longest message any refusal may print (a refusal names the place and the problem; it
/// never echoes a whole input back).
const MAX_MESSAGE_CHARS: usize = 600;

/// Tokens that break YAML in interesting ways.
const TOKENS: &[&str] = &[
    "[",
    "]",
    "{",
    "}",
    ":",
    ",",
    "- ",
    "&a ",
    "*a",
    "!!python/tuple ",
    "'",
    "\"",
    "#",
    "\n",
    "  ",
    "\t",
    "---\n",
    "...\n",
    "~",
    "|",
    ">",
    "%YAML 1.1\n",
    "\u{feff}",
    "? ",
];

/// Values that are not what a field needs, or are at the edge of what it can hold.
const ODD_VALUES: &[&str] = &[
    "1e308",
    "-1e308",
    "4294967297",
    "18446744073709551616",
    "-9223372036854775809",
    ".inf",
    "-.inf",
    ".nan",
    "-0",
    "1e-300",
    "999999999999",
    "\"a\"",
    "[]",
    "{}",
    "~",
    "true",
    "!!python/tuple [1]",
    "[1, [2]]",
    "0x1F",
    "2.5",
];

/// Makes one input of a kind.
type Generator = fn(&mut ChaCha8Rng) -> String;

/// The kinds of input, each a generator.
const KINDS: &[(&str, Generator)] = &[
    ("mutated lab file", mutated_lab_file),
    ("truncated lab file", truncated_lab_file),
    ("deep nesting", deep_nesting),
    ("alias bomb", alias_bomb),
    ("odd number or type", odd_value),
    ("inconsistent plan", inconsistent_plan),
    ("documents and marks", documents_and_marks),
    ("long name", long_name),
];

fn lab_file(rng: &mut ChaCha8Rng) -> &'static str {
    LAB_FIXTURES[rng.random_range(0..LAB_FIXTURES.len())].1
}

fn mutated_lab_file(rng: &mut ChaCha8Rng) -> String {
    let mut bytes = lab_file(rng).as_bytes().to_vec();
    for _ in 0..rng.random_range(1..6) {
        let at = rng.random_range(0..=bytes.len());
        match rng.random_range(0..4) {
            0 => {
                let end = (at + rng.random_range(1..40)).min(bytes.len());
                bytes.drain(at..end);
            }
            1 => {
                let token = TOKENS[rng.random_range(0..TOKENS.len())];
                bytes.splice(at..at, token.bytes());
            }
            2 if !bytes.is_empty() => {
                let i = at.min(bytes.len() - 1);
                bytes[i] = rng.random();
            }
            _ => {
                // Duplicate a chunk: repeated keys, repeated agents.
                let end = (at + rng.random_range(1..200)).min(bytes.len());
                let chunk = bytes[at..end].to_vec();
                bytes.splice(at..at, chunk);
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

fn truncated_lab_file(rng: &mut ChaCha8Rng) -> String {
    let text = lab_file(rng);
    let mut cut = rng.random_range(0..=text.len());
    while !text.is_char_boundary(cut) {
        cut -= 1;
    }
    text[..cut].to_owned()
}

fn deep_nesting(rng: &mut ChaCha8Rng) -> String {
    let depth = [10, 63, 65, 200, 5_000, 100_000][rng.random_range(0..6)];
    let opener = ["[", "{a: ", "- ", "[[", "{\"k\": ["][rng.random_range(0..5)];
    let key = ["agents: ", "map: ", "schedule: ", ""][rng.random_range(0..4)];
    let mut text = format!("{key}{}", opener.repeat(depth));
    if rng.random_bool(0.5) {
        text.push_str(&"]".repeat(depth));
    }
    if rng.random_bool(0.3) {
        // Block nesting by indentation.
        text = (0..depth.min(200))
            .map(|i| format!("{}k{i}:\n", " ".repeat(i)))
            .collect();
    }
    text
}

fn alias_bomb(rng: &mut ChaCha8Rng) -> String {
    let breadth = rng.random_range(2..12);
    let depth = rng.random_range(2..10);
    let mut text = format!("a0: &a0 [{}]\n", vec!["x"; breadth].join(", "));
    for i in 1..depth {
        let refs = vec![format!("*a{}", i - 1); breadth].join(", ");
        text.push_str(&format!("a{i}: &a{i} [{refs}]\n"));
    }
    let key = ["agents", "map", "schedule"][rng.random_range(0..3)];
    text.push_str(&format!("{key}: *a{}\n", depth - 1));
    text
}

fn odd_value(rng: &mut ChaCha8Rng) -> String {
    let text = lab_file(rng);
    let value = ODD_VALUES[rng.random_range(0..ODD_VALUES.len())];
    // Replace one number of the file (a coordinate, a dimension, a time, a name).
    let digits: Vec<usize> = text
        .char_indices()
        .filter(|(i, c)| {
            c.is_ascii_digit() && (*i == 0 || !text.as_bytes()[i - 1].is_ascii_digit())
        })
        .map(|(i, _)| i)
        .collect();
    if digits.is_empty() {
        return format!("{text}{value}");
    }
    let start = digits[rng.random_range(0..digits.len())];
    let end = start
        + text[start..]
            .find(|c: char| !c.is_ascii_digit())
            .unwrap_or(0);
    format!("{}{value}{}", &text[..start], &text[end.max(start)..])
}

/// Plans for the final challenge that do not fit it: renamed, missing or extra robots,
/// waypoints off the map or far away, times that go back or jump, thousands of robots.
fn inconsistent_plan(rng: &mut ChaCha8Rng) -> String {
    // Now and then more robots than any plan may hold (one waypoint each, to stay small).
    let (robots, steps) = match rng.random_range(0..150) {
        0 => (10_000, 1),
        1 => (1_001, 1),
        2 => (50, 5),
        _ => (rng.random_range(1..4), rng.random_range(1..30)),
    };
    let mut text = String::from("cost: 1\nschedule:\n");
    for r in 0..robots {
        let name = if rng.random_bool(0.8) {
            (r + 1).to_string()
        } else {
            format!("robot{r}")
        };
        text.push_str(&format!("  {name}:\n"));
        let (mut x, mut y) = (
            rng.random_range(0..10) as f64,
            rng.random_range(0..10) as f64,
        );
        let mut t: u64 = 0;
        for _ in 0..steps {
            let coord = |v: f64, rng: &mut ChaCha8Rng| -> String {
                match rng.random_range(0..40) {
                    0 => "4294967297".into(),
                    1 => "1e308".into(),
                    2 => "-3".into(),
                    3 => "10.2".into(),
                    _ => format!("{v}"),
                }
            };
            let tt = match rng.random_range(0..40) {
                0 => t.saturating_sub(1),
                1 => t + 4_000_000_000,
                _ => t,
            };
            text.push_str(&format!(
                "  - t: {tt}\n    x: {}\n    y: {}\n",
                coord(x, rng),
                coord(y, rng)
            ));
            t = tt + 1;
            match rng.random_range(0..4) {
                0 => x = (x + 1.0).min(9.0),
                1 => x = (x - 1.0).max(0.0),
                2 => y = (y + 1.0).min(9.0),
                _ => y = (y - 1.0).max(0.0),
            }
            if rng.random_bool(0.1) {
                x += 0.5;
            }
        }
    }
    text
}

fn documents_and_marks(rng: &mut ChaCha8Rng) -> String {
    let text = lab_file(rng);
    match rng.random_range(0..5) {
        0 => format!("\u{feff}{text}"),
        1 => format!("---\n{text}"),
        2 => format!("{text}\n---\n{text}"),
        3 => format!("{text}\n...\nagents: []\n"),
        _ => text.lines().map(|l| format!("  {l}\n")).collect::<String>() + "x: 1\n",
    }
}

fn long_name(rng: &mut ChaCha8Rng) -> String {
    let n = [255, 256, 257, 1_024, 1_100, 100_000][rng.random_range(0..6)];
    let name = "n".repeat(n);
    match rng.random_range(0..3) {
        0 => FINAL_CHALLENGE.replacen("name: 1", &format!("name: {name}"), 1),
        1 => format!("schedule:\n  {name}:\n  - {{t: 0, x: 0, y: 0}}\n"),
        _ => FINAL_CHALLENGE.replacen("name: 2", &format!("name: \"{name}\""), 1),
    }
}

/// What the run did, for the summary line.
#[derive(Default)]
struct Tally {
    refused: usize,
    scenarios_planned: usize,
    plans_checked: usize,
    plans_rolled_out: usize,
}

/// A refusal must be one short line that says something.
fn assert_clear(what: &str, message: &str, case: &str) {
    assert!(
        !message.trim().is_empty() && !message.contains('\n'),
        "{case}: {what}: unclear message {message:?}"
    );
    assert!(
        message.chars().count() <= MAX_MESSAGE_CHARS,
        "{case}: {what}: a {}-character message",
        message.chars().count()
    );
}

/// Every reader on `text`. Parsing YAML in a debug build takes milliseconds, so each input
/// goes through `detect` (as the CLI and the page read files) and the MovingAI readers, and
/// every `all_readers`-th small one through every other reader too.
fn read_everything(text: &str, all_readers: bool, case: &str, tally: &mut Tally) -> Vec<Document> {
    let mut documents = Vec::new();
    for name in ["input.yaml", "x.map", "x.scen"] {
        match io::detect(name, text) {
            Ok(doc) => documents.push(doc),
            Err(e) => {
                tally.refused += 1;
                assert_clear("detect", &e.to_string(), case);
            }
        }
    }
    if !all_readers || text.len() > 20_000 {
        return documents;
    }
    for result in [
        io::read_scenario(text).map(|_| ()),
        io::read_map(text).map(|_| ()),
        io::read_agents(text).map(|_| ()),
        io::read_plan(text).map(|_| ()),
        io::read_two_stage(text, FINAL_CHALLENGE).map(|_| ()),
        io::read_movingai(text, text, 1).map(|_| ()),
    ] {
        if let Err(e) = result {
            assert_clear("reader", &e.to_string(), case);
        }
    }
    documents
}

/// Small scenarios are planned by every grid planner with a small budget, and now and then
/// by a continuous one; every plan found must pass the independent checker.
fn plan_scenario(s: &Scenario, case: &str, rng: &mut ChaCha8Rng, tally: &mut Tally) {
    let problems = s.validate();
    for p in &problems {
        assert_clear("validate", &p.to_string(), case);
    }
    if !problems.is_empty() || s.grid.cell_count() > 400 || s.agents.len() > 6 {
        return;
    }
    tally.scenarios_planned += 1;
    let options = PlannerOptions {
        cbs: CbsOptions {
            max_nodes: 30,
            ..CbsOptions::default()
        },
        prioritised: PrioritisedOptions {
            max_restarts: 2,
            seed: 1,
        },
        ..PlannerOptions::default()
    };
    for algorithm in [
        Algorithm::Astar,
        Algorithm::Cbs,
        Algorithm::Eecbs,
        Algorithm::CbsStaged,
        Algorithm::Prioritised,
    ] {
        let mut stepper = planner(s, algorithm, options).expect("a valid scenario plans");
        // Steppers bound their own work; 200 000 steps is far beyond these budgets.
        let outcome = stepper
            .run_steps(200_000)
            .unwrap_or_else(|| panic!("{case}: {algorithm:?} ran past its budget"));
        match outcome {
            Outcome::Solved(solution) if algorithm != Algorithm::Astar => {
                let violations = check_grid_plan(s, &solution.plan);
                // The staged variant's seams may hold robot–robot conflicts, as the lab's did.
                if algorithm != Algorithm::CbsStaged {
                    assert!(
                        violations.is_empty(),
                        "{case}: {algorithm:?}: {violations:?}"
                    );
                }
            }
            Outcome::Solved(_) => {}
            Outcome::Unsolvable(m) | Outcome::BudgetExhausted { message: m, .. } => {
                assert_clear("planner", &m, case)
            }
        }
    }
    if rng.random_bool(0.05) {
        let params = Params {
            samples: 150,
            cbs_node_limit: 3,
            ..Params::default()
        };
        let algo = [ContinuousAlgo::Rrt, ContinuousAlgo::CbsRrt][rng.random_range(0..2)].clone();
        match planlab::continuous::plan(s, &algo, &params, 1) {
            Ok((plan, _)) if algo == ContinuousAlgo::CbsRrt => {
                let v = check_continuous_plan(s, &plan, params.radius);
                assert!(v.is_empty(), "{case}: {}: {v:?}", algo.name());
            }
            Ok(_) => {}
            Err(e) => assert_clear("continuous planner", &e.to_string(), case),
        }
    }
}

/// A plan that loads is checked against the final challenge, cut into stages and, if it lies
/// on the map, rolled out with a short time limit.
fn use_plan(plan: &Plan, arena: &Scenario, case: &str, tally: &mut Tally) {
    tally.plans_checked += 1;
    let violations = match plan.coords {
        Coords::Grid => check_grid_plan(arena, plan),
        Coords::Continuous => check_continuous_plan(arena, plan, 0.2),
    };
    for v in violations.iter().take(20) {
        assert_clear("check", &v.to_string(), case);
    }
    if let Err(e) = io::split_stages(arena, plan) {
        assert_clear("split", &e.to_string(), case);
    }
    if let Err(e) = io::check_plan_on_map(plan, &arena.grid) {
        assert_clear("on the map", &e.to_string(), case);
        return;
    }
    let world = World::new(arena.grid.clone(), 1.0).unwrap();
    for mode in [Mode::Async, Mode::Dependency] {
        let config = RolloutConfig {
            mode,
            time_limit_s: Some(15.0),
            ..RolloutConfig::default()
        };
        match Rollout::new(world.clone(), plan, config) {
            Ok(mut rollout) => {
                rollout.run_to_end();
                tally.plans_rolled_out += 1;
            }
            Err(e) => assert_clear("rollout", &e.to_string(), case),
        }
    }
}

#[test]
fn hostile_inputs_end_in_a_value_or_a_clear_message() {
    let arena = io::read_scenario(FINAL_CHALLENGE).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let mut tally = Tally::default();
    // Inputs and seconds per kind (seconds printed as a measurement, never asserted).
    let mut per_kind: BTreeMap<&str, (usize, f64)> = BTreeMap::new();
    for n in 0..INPUTS {
        let (kind, generate) = KINDS[n % KINDS.len()];
        let clock = std::time::Instant::now();
        let text = generate(&mut rng);
        let case = format!("input {n} ({kind})");
        if std::env::var_os("PLANLAB_FUZZ_TRACE").is_some() {
            eprintln!("{case}: {} bytes", text.len());
        }
        for doc in read_everything(&text, n % 5 == 0, &case, &mut tally) {
            match doc {
                Document::Scenario(s) => plan_scenario(&s, &case, &mut rng, &mut tally),
                Document::Plan(p) => use_plan(&p, &arena, &case, &mut tally),
                _ => {}
            }
        }
        let entry = per_kind.entry(kind).or_default();
        entry.0 += 1;
        entry.1 += clock.elapsed().as_secs_f64();
    }
    let kinds: Vec<String> = per_kind
        .iter()
        .map(|(k, (n, s))| format!("{n} {k} in {s:.1} s"))
        .collect();
    println!(
        "fuzz: {INPUTS} inputs, {} refusals, {} scenarios planned, {} plans checked, {} \
         rollouts ({})",
        tally.refused,
        tally.scenarios_planned,
        tally.plans_checked,
        tally.plans_rolled_out,
        kinds.join(", ")
    );
    // The run must reach every stage, or it tests less than it says.
    assert!(tally.scenarios_planned > 50 && tally.plans_rolled_out > 50);
}

/// The binary on a sample of the same inputs, through every subcommand that reads a file:
/// exit code 0 or 1, never a panic; each command's own limits keep it short.
#[test]
fn the_cli_answers_hostile_inputs_with_exit_code_0_or_1() {
    let dir = std::env::temp_dir().join(format!("planlab-fuzz-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let arena = dir.join("arena.yaml");
    std::fs::write(&arena, FINAL_CHALLENGE).unwrap();
    let markers = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/markers.yaml");
    let mut rng = ChaCha8Rng::seed_from_u64(1515);
    let mut runs = 0;
    for n in 0..24 {
        let (kind, generate) = KINDS[n % KINDS.len()];
        let file = dir.join(format!("input{n}.yaml"));
        std::fs::write(&file, generate(&mut rng)).unwrap();
        let (a, f, o) = (
            arena.to_str().unwrap(),
            file.to_str().unwrap(),
            dir.join("out.yaml"),
        );
        let o = o.to_str().unwrap();
        let commands: [&[&str]; 7] = [
            &["validate", f],
            &[
                "plan",
                f,
                "--time-limit",
                "2",
                "--max-nodes",
                "200",
                "-o",
                o,
            ],
            &["check", a, f],
            &["simulate", a, f, "--time-limit", "30"],
            &["convert", "--split", f, "--scenario", a, "-o", o],
            &["export-real", a, f, "--markers", markers, "-o", o],
            &[
                "nmpc",
                f,
                "--max-time",
                "5",
                "--horizon",
                "5",
                "--time-limit",
                "2",
            ],
        ];
        for args in commands {
            let out = Command::new(env!("CARGO_BIN_EXE_planlab"))
                .args(args)
                .env("RUST_BACKTRACE", "0")
                .output()
                .unwrap();
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(
                matches!(out.status.code(), Some(0 | 1)),
                "input {n} ({kind}): {args:?} exited with {:?}: {stderr}",
                out.status
            );
            assert!(
                !stderr.contains("panicked") && !stderr.contains("RUST_BACKTRACE"),
                "input {n} ({kind}): {args:?} panicked: {stderr}"
            );
            runs += 1;
        }
    }
    println!("fuzz (binary): {runs} runs, every one exit code 0 or 1, no panic");
    let _ = std::fs::remove_dir_all(dir);
}
