//! Regression tests for what fuzzing the command line found (issue 15), one per failure:
//! panics, aborts, hangs, silent successes, refused good input, unreadable output, destroyed
//! output and unclear messages. Each runs the binary and checks its exit code and words;
//! none measures time (limits are the commands' own).

#![cfg(all(feature = "cli", not(target_arch = "wasm32")))]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const F: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../static/scenarios/final_challenge.yaml"
);
const MARKERS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/markers.yaml");
const REPO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn planlab_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planlab"))
        .args(args)
        .current_dir(dir)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("run planlab")
}

fn planlab(args: &[&str]) -> Output {
    planlab_in(Path::new(REPO), args)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code 1 and a message containing every one of `words`, no panic.
fn refused(args: &[&str], words: &[&str]) -> String {
    let o = planlab(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for w in words {
        assert!(err.contains(w), "{args:?}: expected {w:?} in: {err}");
    }
    err
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("planlab-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The CBS plan of the final challenge, written into `dir`.
fn plan_of_f(dir: &Path) -> String {
    let out = dir.join("P.yaml");
    let o = planlab(&["plan", F, "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    out.to_str().unwrap().to_owned()
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}

#[test]
fn every_numeric_option_is_checked_against_its_range_and_names_its_flag() {
    let dir = temp_dir("numbers");
    let p = plan_of_f(&dir);
    let cases: &[(&[&str], &str)] = &[
        (&["plan", F, "--time-limit", "inf"], "'--time-limit <S>'"),
        (&["plan", F, "--time-limit", "1e308"], "(0, 86400]"),
        (&["nmpc", F, "--time-limit", "inf"], "'--time-limit <S>'"),
        (
            &["simulate", F, &p, "--latency", "1e308"],
            "'--latency <LATENCY>'",
        ),
        (
            &["plan", F, "--algo", "rrt-star", "--speed", "1e-300"],
            "[0.01, 1]",
        ),
        (&["simulate", F, &p, "--dt", "1e-7"], "'--dt <DT>'"),
        (&["nmpc", F, "--dt", "1e-300"], "[0.001, 1]"),
        (
            &["nmpc", F, "--cell-size", "1e308"],
            "'--cell-size <CELL_SIZE>'",
        ),
        (&["nmpc", F, "--seconds-per-step", "1e308"], "(0, 60]"),
        (
            &["plan", F, "--algo", "cbs-rrt", "--cbs-nodes", "0"],
            "'--cbs-nodes <N>'",
        ),
        (&["nmpc", F, "--max-time", "0"], "'--max-time <S>'"),
        (&["simulate", F, &p, "--time-limit", "NaN"], "(0, 86400]"),
        (&["check", F, &p, "--radius", "0.5"], "(0, 0.5)"),
    ];
    for (args, words) in cases {
        let err = refused(args, &[words]);
        assert!(err.contains("expected a "), "{args:?}: {err}");
    }
}

#[test]
fn bad_options_exit_1_and_help_exits_0() {
    refused(&["plan", F, "--no-such-flag"], &["--no-such-flag"]);
    refused(&["frobnicate"], &["frobnicate"]);
    let o = planlab(&["plan", "--help"]);
    assert_eq!(o.status.code(), Some(0));
}

#[test]
fn a_plan_with_10000_robots_is_refused_with_a_message() {
    let dir = temp_dir("many");
    let mut text = String::from("schedule:\n");
    for r in 0..10_000 {
        text.push_str(&format!("  {r}: [{{t: 0, x: 1, y: 1}}]\n"));
    }
    let plan = write(&dir, "many.yaml", &text);
    for cmd in ["simulate", "export-real", "check"] {
        let mut args = vec![cmd, F, &plan];
        if cmd == "export-real" {
            args.extend(["--markers", MARKERS, "-o", "/dev/null"]);
        }
        refused(
            &args,
            &["schedule: 10000 robots is more than the 1000 allowed"],
        );
    }
}

#[test]
fn waypoints_off_the_map_are_refused_by_simulate_validate_export_real_and_nmpc() {
    let dir = temp_dir("far");
    for (x, word) in [
        ("4294967297", "outside every map"),
        ("1e308", "outside every map"),
    ] {
        let plan = write(
            &dir,
            "far.yaml",
            &format!("schedule:\n  1:\n  - {{t: 0, x: 9, y: 9}}\n  - {{t: 1, x: {x}, y: 9}}\n"),
        );
        refused(&["validate", &plan], &["schedule.1[1].x:", word]);
        refused(&["simulate", F, &plan], &["schedule.1[1].x:", word]);
        let out = dir.join("real.yaml");
        let args = [
            "export-real",
            F,
            &plan,
            "--markers",
            MARKERS,
            "-o",
            out.to_str().unwrap(),
        ];
        refused(&args, &["schedule.1[1].x:", word]);
        assert!(!out.exists());
    }
    // On every map, but not on this one (10 × 10).
    let plan = write(
        &dir,
        "off.yaml",
        "schedule:\n  1:\n  - {t: 0, x: 9, y: 9}\n  - {t: 1, x: 40, y: 9}\n",
    );
    refused(
        &["simulate", F, &plan],
        &["schedule.1[1]: (40, 9) at t = 1 is outside the 10 × 10 map"],
    );
    refused(&["nmpc", F, &plan], &["schedule.1[1]: (40, 9)"]);
}

#[test]
fn rollouts_and_nmpc_runs_are_sized_before_they_start() {
    let dir = temp_dir("budget");
    let p = plan_of_f(&dir);
    // Each option is in range, but together they would take 86 400 000 ticks.
    refused(
        &["simulate", F, &p, "--dt", "0.001", "--time-limit", "86400"],
        &[
            "the async rollout could take 86400000 control ticks",
            "the limit is 2000000",
        ],
    );
    refused(
        &["nmpc", F, &p, "--dt", "0.001", "--max-time", "86400"],
        &["the NMPC run could take 86400000 control ticks"],
    );
    // A plan whose times jump by billions of steps, in timed mode.
    let plan = write(
        &dir,
        "slow.yaml",
        "schedule:\n  1:\n  - {t: 0, x: 9, y: 9}\n  - {t: 4000000000, x: 9, y: 8}\n  2:\n  - {t: 0, x: 0, y: 0}\n",
    );
    refused(
        &["simulate", F, &plan, "--mode", "timed"],
        &["the timed rollout could take"],
    );
}

#[test]
fn continuous_planners_honour_the_time_limit() {
    let dir = temp_dir("time");
    // Two robots of radius 0.3 that must swap in a 2 × 1 corridor: they cannot pass (two
    // diameters are 1.2 cells, the corridor 1), so no plan exists and CBS would run to its
    // (raised) node limit; the time limit ends it first. (With the default radius they can
    // pass, and a fast build finds that plan within the limit.)
    let swap = write(
        &dir,
        "swap.yaml",
        "agents:\n- {name: 1, start: [0, 0], goal: [1, 0]}\n- {name: 2, start: [1, 0], goal: [0, 0]}\nmap: {dimensions: [2, 1]}\n",
    );
    for algo in ["cbs-rrt-star", "hybrid"] {
        refused(
            &[
                "plan",
                &swap,
                "--algo",
                algo,
                "--cbs-nodes",
                "1000000",
                "--time-limit",
                "0.5",
                "--radius",
                "0.3",
                "-o",
                "-",
            ],
            &["no plan within the time limit"],
        );
    }
}

#[test]
fn yaml_with_a_byte_order_mark_or_a_leading_document_start_is_accepted() {
    let dir = temp_dir("bom");
    let text = std::fs::read_to_string(F).unwrap();
    for (name, variant) in [
        ("bom.yaml", format!("\u{feff}{text}")),
        ("dash.yaml", format!("---\n{text}")),
    ] {
        let file = write(&dir, name, &variant);
        let o = planlab(&["validate", &file]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
    }
}

#[test]
fn a_second_document_is_refused_with_its_line() {
    let dir = temp_dir("two");
    let text = std::fs::read_to_string(F).unwrap();
    let file = write(&dir, "two.yaml", &format!("{text}---\n{text}"));
    let line = text.lines().count() + 1;
    refused(
        &["validate", &file],
        &[&format!(
            "two.yaml: line {line}: a second YAML document starts here"
        )],
    );
}

#[test]
fn deep_nesting_is_refused_by_the_pre_scan() {
    let dir = temp_dir("deep");
    let file = write(
        &dir,
        "deep.yaml",
        &format!("agents: {}", "[".repeat(100_000)),
    );
    for cmd in [
        &["validate", &file][..],
        &["plan", &file, "-o", "-"],
        &["check", F, &file],
    ] {
        refused(
            cmd,
            &["line 1, column 72: lists and mappings nest more than 64 levels"],
        );
    }
    let markers = write(&dir, "m.yaml", &"[".repeat(100_000));
    // Not YAML the guard lets through, so read as pasted pose lines: refused at once.
    refused(
        &["export-real", F, F, "--markers", &markers, "-o", "x.yaml"],
        &["m.yaml: "],
    );
}

#[test]
fn alias_bombs_are_reported_with_a_place() {
    let dir = temp_dir("bomb");
    let mut text = String::from("a0: &a0 [x, x, x, x, x, x, x, x, x]\n");
    for i in 1..9 {
        text.push_str(&format!(
            "a{i}: &a{i} [{}]\n",
            vec![format!("*a{}", i - 1); 9].join(", ")
        ));
    }
    text.push_str("agents: *a8\n");
    let file = write(&dir, "bomb.yaml", &text);
    refused(
        &["validate", &file],
        &["bomb.yaml: line 3, column 45: more than 16 aliases"],
    );
}

#[test]
fn input_size_is_capped_for_files_and_dev_zero() {
    refused(
        &["validate", "/dev/zero"],
        &["/dev/zero: the input is larger than the 64 MB limit"],
    );
    refused(&["check", F, "/dev/zero"], &["64 MB limit"]);
}

#[test]
fn names_longer_than_the_limit_are_refused_so_every_plan_reads_back() {
    let dir = temp_dir("names");
    let text = std::fs::read_to_string(F).unwrap();
    let long = "n".repeat(1_100);
    let file = write(
        &dir,
        "long.yaml",
        &text.replacen("name: 1", &format!("name: {long}"), 1),
    );
    let err = refused(
        &["plan", &file, "-o", "-"],
        &["agents[0].name: a name of 1100 characters is longer than the 256 allowed"],
    );
    assert!(err.len() < 300, "the name is not echoed: {err}");
    // At the limit, the plan is written and reads back.
    let ok = "n".repeat(256);
    let file = write(
        &dir,
        "ok.yaml",
        &text.replacen("name: 1", &format!("name: {ok}"), 1),
    );
    let out = dir.join("out.yaml");
    let o = planlab(&["plan", &file, "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = planlab(&["check", &file, out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn check_keeps_its_messages_short_whatever_the_names() {
    let dir = temp_dir("echo");
    let name = "x".repeat(100_000);
    let plan = write(
        &dir,
        "p.yaml",
        &format!("schedule:\n  \"{name}\": [{{t: 0, x: 0, y: 0}}]\n"),
    );
    // Refused (as a key, by YAML's 1 024-character limit) without echoing the name.
    let err = refused(&["check", F, &plan], &["p.yaml: line 2, column "]);
    assert!(err.len() < 400, "{} bytes", err.len());
    let plan = write(
        &dir,
        "q.yaml",
        &format!("schedule:\n  ? \"{name}\"\n  : [{{t: 0, x: 0, y: 0}}]\n"),
    );
    let err = refused(&["check", F, &plan], &["longer than the 256 allowed"]);
    assert!(err.len() < 400, "{} bytes", err.len());
}

#[test]
fn validate_checks_a_pybullet_scenes_obstacles() {
    let dir = temp_dir("scene");
    let bad = write(
        &dir,
        "s_env.yaml",
        "agents: []\nmap:\n  dimensions: [3, 3]\n  obstacles: {horizontal: [[1, \"a\"]]}\n",
    );
    refused(
        &["validate", &bad],
        &["map.obstacles.horizontal[0]: expected an [x, y] position"],
    );
    let bad = write(
        &dir,
        "t_env.yaml",
        "agents: []\nmap:\n  obstacles: {vertical: 7}\n",
    );
    refused(
        &["validate", &bad],
        &["map.obstacles.vertical: expected a list of [x, y] positions"],
    );
}

#[test]
fn bench_exits_1_on_a_missing_folder_a_file_an_empty_folder_or_no_valid_instance() {
    let dir = temp_dir("bench");
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let invalid = dir.join("invalid");
    std::fs::create_dir_all(&invalid).unwrap();
    write(&invalid, "a.yaml", "agents: [\n");
    let missing = dir.join("missing");
    let cases = [
        (missing.to_str().unwrap(), "cannot read the folder"),
        (F, "a file, not a folder of instances"),
        (empty.to_str().unwrap(), "no instance files (*.yaml)"),
        (
            invalid.to_str().unwrap(),
            "none of its 1 *.yaml files is a valid scenario",
        ),
    ];
    for (folder, words) in cases {
        refused(&["bench", folder, "--time-limit", "1"], &[words]);
    }
}

#[test]
fn convert_split_refuses_a_plan_of_another_scenario() {
    let dir = temp_dir("split");
    let p = plan_of_f(&dir);
    let other = write(
        &dir,
        "other.yaml",
        "agents:\n- {name: 1, start: [0, 0], fetch: [[2, 0]], goal: [3, 0]}\n- {name: 2, start: [0, 1], goal: [3, 1]}\nmap: {dimensions: [10, 10]}\n",
    );
    let out = dir.join("out.yaml");
    refused(
        &[
            "convert",
            "--split",
            &p,
            "--scenario",
            &other,
            "-o",
            out.to_str().unwrap(),
        ],
        &["robot 1: starts at (9, 9) at t = 0, but the scenario puts its start at (0, 0)"],
    );
    assert!(!dir.join("out_fetch_1.yaml").exists());
}

#[test]
fn a_refused_output_run_never_touches_existing_files() {
    let dir = temp_dir("atomic");
    let p = plan_of_f(&dir);
    let out = dir.join("out.yaml");
    let stage1 = dir.join("out_fetch_1.yaml");
    std::fs::write(&stage1, "precious\n").unwrap();
    // A folder where the second stage file would go.
    std::fs::create_dir_all(dir.join("out_fetch_2.yaml")).unwrap();
    let o = out.to_str().unwrap();
    refused(
        &["convert", "--split", &p, "--scenario", F, "-o", o],
        &["a folder is in the way"],
    );
    refused(
        &["export-real", F, &p, "--markers", MARKERS, "-o", o],
        &["a folder is in the way"],
    );
    assert_eq!(std::fs::read_to_string(&stage1).unwrap(), "precious\n");
    assert!(!out.exists());
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    // With the way clear, all files are written.
    std::fs::remove_dir(dir.join("out_fetch_2.yaml")).unwrap();
    let ok = planlab(&["convert", "--split", &p, "--scenario", F, "-o", o]);
    assert!(ok.status.success(), "{}", stderr(&ok));
    assert!(std::fs::read_to_string(&stage1)
        .unwrap()
        .starts_with("cost: "));
}

#[test]
fn every_subcommand_reports_problems_the_same_way() {
    let dir = temp_dir("prefix");
    let p = plan_of_f(&dir);
    let missing = dir.join("missing.yaml");
    let m = missing.to_str().unwrap();
    let commands: [&[&str]; 7] = [
        &["validate", m],
        &["plan", m],
        &["check", F, m],
        &["simulate", F, m],
        &["export-real", F, m, "--markers", MARKERS, "-o", "x.yaml"],
        &["bench-rollout", F, m],
        &["nmpc", F, m],
    ];
    for args in commands {
        let err = refused(args, &[]);
        assert!(
            err.starts_with(&format!("{m}: cannot read: ")) && err.ends_with("\n1 problem\n"),
            "{args:?}: {err}"
        );
    }
    // A planning failure names the file it is about.
    let swap = write(
        &dir,
        "swap.yaml",
        "agents:\n- {name: 1, start: [0, 0], goal: [1, 0]}\n- {name: 2, start: [1, 0], goal: [0, 0]}\nmap: {dimensions: [2, 1]}\n",
    );
    let err = refused(&["nmpc", &swap, "--time-limit", "2"], &[]);
    assert!(
        err.starts_with(&format!("{swap}: planning the scenario: ")),
        "{err}"
    );
    let _ = p;
}

/// The `Examples` of every subcommand's `--help` run as written (from a scratch folder, with
/// the repository's files), except the two that measure for minutes by design.
#[test]
fn every_subcommand_help_has_a_working_example() {
    let dir = temp_dir("examples");
    let subcommands = [
        "validate",
        "plan",
        "bench",
        "convert",
        "check",
        "compare",
        "bench-rrt",
        "simulate",
        "export-real",
        "bench-rollout",
        "nmpc",
    ];
    for sub in subcommands {
        let help = String::from_utf8_lossy(&planlab(&[sub, "--help"]).stdout).into_owned();
        let examples: Vec<String> = help
            .split_once("Example")
            .map(|(_, rest)| {
                rest.lines()
                    .skip(1)
                    .map(str::trim)
                    .take_while(|l| l.starts_with("planlab "))
                    .map(str::to_owned)
                    .collect()
            })
            .unwrap_or_default();
        assert!(
            !examples.is_empty(),
            "planlab {sub} --help has no example:\n{help}"
        );
        if matches!(sub, "bench" | "bench-rrt") {
            continue;
        }
        for example in examples {
            let args: Vec<String> = example
                .split_whitespace()
                .skip(1)
                .map(|a| {
                    if a.starts_with("static/")
                        || a.starts_with("examples/")
                        || a.starts_with("tests/")
                    {
                        format!("{REPO}/{a}")
                    } else {
                        a.to_owned()
                    }
                })
                .collect();
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let o = planlab_in(&dir, &args);
            assert!(o.status.success(), "`{example}` failed: {}", stderr(&o));
        }
    }
}

/// `-o` naming a pipe (or a device such as /dev/null) writes into it: renaming the plan over
/// it, as ordinary outputs are written, replaced /dev/null itself with a regular file when
/// run as root.
#[cfg(unix)]
#[test]
fn an_output_that_is_a_pipe_is_written_into_not_replaced() {
    use std::io::Read;
    use std::os::unix::fs::FileTypeExt;
    let dir = temp_dir("fifo-output");
    let fifo = dir.join("plan.fifo");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut text = String::new();
            std::fs::File::open(&fifo)
                .and_then(|mut f| f.read_to_string(&mut text))
                .expect("read the pipe");
            text
        })
    };
    let o = planlab(&["plan", F, "-o", fifo.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // Checked before waiting for the reader, which a replaced pipe would leave waiting.
    let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo(), "the pipe was replaced by a {kind:?}");
    let text = reader.join().unwrap();
    assert!(text.starts_with("cost: "), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}
