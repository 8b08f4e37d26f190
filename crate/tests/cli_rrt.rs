//! `planlab compare` and `planlab bench-rrt`: messages, tables and the SVG file.

#![cfg(all(feature = "cli", not(target_arch = "wasm32")))]

use std::process::{Command, Output};

const FINAL_CHALLENGE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../static/scenarios/final_challenge.yaml"
);

fn planlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planlab"))
        .args(args)
        .output()
        .expect("run planlab")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn compare_names_every_bad_option() {
    // Numbers are refused by the option parser, naming the flag and the range.
    for (flag, value, range) in [
        ("--radius", "0.6", "(0, 0.5)"),
        ("--goal-bias", "0", "(0, 1]"),
    ] {
        let o = planlab(&["compare", FINAL_CHALLENGE, "--algos", "rrt", flag, value]);
        assert_eq!(o.status.code(), Some(1));
        let err = text(&o.stderr);
        assert!(
            err.contains(&format!("for '{flag} <")) && err.contains(range),
            "{err}"
        );
    }
    let o = planlab(&["compare", FINAL_CHALLENGE, "--algos", "rrt,dijkstra,astar"]);
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o.stderr);
    assert!(
        err.contains("--algos: unknown planner \"dijkstra\""),
        "{err}"
    );
    assert!(err.contains("2 problems"), "{err}");
}

#[test]
fn compare_prints_a_table_and_writes_side_by_side_plots() {
    let svg = std::env::temp_dir().join(format!("planlab-compare-{}.svg", std::process::id()));
    let o = planlab(&[
        "compare",
        FINAL_CHALLENGE,
        "--algos",
        "cbs-rrt,hybrid",
        "--samples",
        "800",
        "--seed",
        "3",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    let out = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}{}", text(&o.stderr));
    let rows: Vec<&str> = out.lines().collect();
    assert_eq!(rows.len(), 3, "{out}");
    assert!(rows[0].starts_with("planner") && rows[0].contains("turning deg"));
    assert!(rows[1].starts_with("cbs-rrt ") && rows[2].starts_with("hybrid "));
    let plots = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(plots.matches("<g id=\"panel-").count(), 2);
    std::fs::remove_file(svg).ok();
}

#[test]
fn compare_reports_independent_planners_that_collide() {
    // The two robots cross after their fetch points.
    let o = planlab(&[
        "compare",
        FINAL_CHALLENGE,
        "--algos",
        "rrt-star",
        "--samples",
        "2000",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let out = text(&o.stdout);
    assert!(out.contains("use cbs-rrt-star or hybrid"), "{out}");
}

#[test]
fn bench_rrt_prints_shortest_and_mean_lengths() {
    let o = planlab(&[
        "bench-rrt",
        FINAL_CHALLENGE,
        "--seeds",
        "2",
        "--samples",
        "600",
    ]);
    // A benchmark exits 0 whatever the figures (600 samples cannot meet the length floor).
    assert_eq!(o.status.code(), Some(0));
    let out = text(&o.stdout);
    let rows: Vec<Vec<f64>> = out
        .lines()
        .filter(|l| l.starts_with("1 ") || l.starts_with("2 "))
        .map(|l| {
            l.split_whitespace()
                .skip(1)
                .map(|x| x.trim_end_matches('%').parse().unwrap())
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 2, "{out}");
    for r in rows {
        let (shortest, mean, worst) = (r[0], r[1], r[2]);
        assert!(
            shortest > 10.0 && mean >= shortest && worst >= mean,
            "{out}"
        );
    }
    assert!(out.contains("floors:"), "{out}");
}
