//! `planlab plan --algo eecbs` writes its proven bound and ratio and refuses a factor below 1;
//! `planlab bench --map --scen` prints one row per k as CSV or JSON.

use std::process::{Command, Output};

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures");

fn planlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planlab"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn eecbs_writes_its_bound_and_ratio_and_refuses_a_factor_below_one() {
    let env = format!("{FIXTURES}/benchmark/8x8_obst12/map_8by8_obst12_agents8_ex2.yaml");
    let o = planlab(&[
        "plan",
        &env,
        "--algo",
        "eecbs",
        "--suboptimality",
        "1.5",
        "-o",
        "-",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let value = |key: &str| -> f64 {
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{key}:")))
            .unwrap_or_else(|| panic!("no {key} in {text}"));
        line.split(':').nth(1).unwrap().trim().parse().unwrap()
    };
    // The reference optimum of this instance is 55.
    let (cost, bound, ratio) = (
        value("sum_of_costs"),
        value("lower_bound"),
        value("suboptimality_ratio"),
    );
    assert!(
        bound <= 55.0 && (55.0..=1.5 * 55.0).contains(&cost),
        "{text}"
    );
    assert!(
        ratio <= 1.5 && (ratio - cost / bound).abs() < 1e-9,
        "{text}"
    );
    for bad in ["0.9", "nan", "x"] {
        let o = planlab(&[
            "plan",
            &env,
            "--algo",
            "eecbs",
            "--suboptimality",
            bad,
            "-o",
            "-",
        ]);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("--suboptimality") && err.contains("at least 1"),
            "{err}"
        );
    }
}

#[test]
fn the_movingai_bench_prints_one_row_per_k() {
    let map = format!("{FIXTURES}/movingai/random-32-32-20.map");
    let scen = format!("{FIXTURES}/movingai/random-32-32-20-random-1.scen");
    let base = [
        "bench", "--map", &map, "--scen", &scen, "--agents", "5,10", "--algo", "eecbs",
    ];
    let o = planlab(&base);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "agents,instances,solved,median_time_s,sum_of_costs,lower_bound"
    );
    assert_eq!(lines.len(), 3, "{csv}");
    for (line, k) in lines[1..].iter().zip(["5", "10"]) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!((f[0], f[1], f[2]), (k, "1", "1"), "{line}");
        let (cost, bound): (u64, u64) = (f[4].parse().unwrap(), f[5].parse().unwrap());
        assert!(bound <= cost && cost as f64 <= 1.2 * bound as f64, "{line}");
    }
    let json = planlab(&[&base[..], &["--format", "json"]].concat());
    let rows: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(rows.as_array().unwrap().len(), 2);
    assert_eq!(rows[1]["agents"], 10);
    assert_eq!(rows[1]["solved"], 1);
    let bad = planlab(&["bench", "--map", &map, "--scen", &scen, "--agents", "10,x"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("expected robot counts"));
}
