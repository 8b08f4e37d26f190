//! The lab's scripts read our env.yaml and cbs_output.yaml with PyYAML
//! (`yaml.load(f, Loader=yaml.FullLoader)`; `yaml.safe_load` for good measure). This test
//! writes both, loads them in python3, and compares every value and its Python type with
//! what we meant (names stay int or str, grid coordinates int, continuous ones float).
//! It needs PyYAML: `scripts/setup.sh` installs it into the project's own virtual environment
//! (`.venv/`, never the user's interpreter), which this test uses; `PLANLAB_PYTHON` names
//! another interpreter. It fails, not skips, without them.

#![cfg(not(target_arch = "wasm32"))]

use planlab::grid::{Cell, Grid};
use planlab::io;
use planlab::plan::{AgentPlan, Coords, Plan, Waypoint};
use planlab::scenario::{Agent, AgentName, Scenario};
use serde_json::{json, Value as Json};
use std::path::Path;
use std::process::Command;

/// Loads each file with both loaders and compares it with the expected value. Expected
/// mappings are written `{"__pairs__": [[key, value], ...]}` so keys can be integers, and the
/// comparison is strict about type (Python's `1 == 1.0 == True`).
const CHECKER: &str = r#"
import json, sys, yaml

def build(v):
    if isinstance(v, dict):
        return {build(k): build(x) for k, x in v["__pairs__"]}
    if isinstance(v, list):
        return [build(x) for x in v]
    return v

def strict(v):
    if isinstance(v, dict):
        return ("dict", [(strict(k), strict(x)) for k, x in v.items()])
    if isinstance(v, (list, tuple)):
        return ("list", [strict(x) for x in v])
    return (type(v).__name__, v)

failures = []
for path, expected in json.loads(sys.stdin.read()):
    want = strict(build(expected))
    for loader in ("FullLoader", "safe_load"):
        with open(path) as f:
            data = yaml.load(f, Loader=yaml.FullLoader) if loader == "FullLoader" else yaml.safe_load(f)
        if strict(data) != want:
            failures.append(f"{path} with {loader}:\n  got      {strict(data)}\n  expected {want}")
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("ok")
"#;

fn pairs(entries: Vec<(Json, Json)>) -> Json {
    json!({ "__pairs__": entries.into_iter().map(|(k, v)| json!([k, v])).collect::<Vec<_>>() })
}

fn name(n: &AgentName) -> Json {
    match n {
        AgentName::Int(i) => json!(i),
        AgentName::Str(s) => json!(s),
    }
}

fn cell(c: Cell) -> Json {
    json!([c.x, c.y])
}

fn expected_scenario(s: &Scenario) -> Json {
    let agents: Vec<Json> = s
        .agents
        .iter()
        .map(|a| {
            let mut e = vec![
                (json!("name"), name(&a.name)),
                (json!("start"), cell(a.start)),
            ];
            if !a.fetch.is_empty() {
                e.push((json!("fetch"), a.fetch.iter().map(|&c| cell(c)).collect()));
            }
            e.push((json!("goal"), cell(a.goal)));
            pairs(e)
        })
        .collect();
    let obstacles: Vec<Json> = s.grid.obstacles().map(cell).collect();
    pairs(vec![
        (json!("agents"), json!(agents)),
        (
            json!("map"),
            pairs(vec![
                (
                    json!("dimensions"),
                    json!([s.grid.width(), s.grid.height()]),
                ),
                (json!("obstacles"), json!(obstacles)),
            ]),
        ),
    ])
}

fn expected_plan(p: &Plan) -> Json {
    let coord = |v: f64| match p.coords {
        Coords::Grid => json!(v as i64),
        Coords::Continuous => json!(v),
    };
    let schedule = p
        .agents
        .iter()
        .map(|a| {
            let waypoints: Vec<Json> = a
                .waypoints
                .iter()
                .map(|w| {
                    pairs(vec![
                        (json!("t"), json!(w.t)),
                        (json!("x"), coord(w.x)),
                        (json!("y"), coord(w.y)),
                    ])
                })
                .collect();
            (name(&a.name), json!(waypoints))
        })
        .collect();
    pairs(vec![
        (json!("cost"), json!(p.lab_cost())),
        (json!("schedule"), pairs(schedule)),
        (
            json!("statistics"),
            pairs(vec![(json!("expanded"), json!(42))]),
        ),
    ])
}

#[test]
fn pyyaml_reads_our_env_and_cbs_output_with_the_same_values_and_types() {
    let mut grid = Grid::new(10, 10).unwrap();
    for c in [Cell::new(2, 2), Cell::new(3, 2), Cell::new(9, 8)] {
        grid.set_blocked(c, true);
    }
    let int_names = Scenario::new(
        grid.clone(),
        vec![
            Agent::new(1, Cell::new(9, 9), Cell::new(3, 0)).with_fetch(vec![Cell::new(9, 6)]),
            Agent::new(2, Cell::new(0, 9), Cell::new(6, 0)).with_fetch(vec![Cell::new(0, 6)]),
        ],
    );
    let text_names = Scenario::new(
        grid,
        vec![
            Agent::new("agent0", Cell::new(0, 0), Cell::new(1, 0)),
            Agent::new("1", Cell::new(0, 1), Cell::new(1, 1)),
            Agent::new("on", Cell::new(0, 2), Cell::new(1, 2)),
            Agent::new(
                "tab\tq\"\u{85}\u{2028}é\u{7f}: #x",
                Cell::new(0, 3),
                Cell::new(1, 3),
            ),
        ],
    );
    let grid_plan = Plan::from_cell_paths(
        int_names.agents.iter().map(|a| &a.name),
        &[
            vec![Cell::new(9, 9), Cell::new(9, 8), Cell::new(9, 7)],
            vec![Cell::new(0, 9), Cell::new(0, 8)],
        ],
    );
    let w = |t, x, y| Waypoint { t, x, y };
    let continuous = Plan {
        coords: Coords::Continuous,
        agents: vec![
            AgentPlan {
                name: AgentName::Str("agent0".into()),
                waypoints: vec![
                    w(0, 9.0, 9.0),
                    w(1, 8.503861061643166, 1e-7),
                    w(3, -2.5e20, 0.1),
                ],
            },
            AgentPlan {
                name: AgentName::Int(2),
                waypoints: vec![w(0, 0.0, 9.0)],
            },
        ],
    };

    let dir = std::env::temp_dir().join(format!("planlab-pyyaml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let stats = serde_yaml::from_str::<serde_yaml::Value>("expanded: 42").unwrap();
    let mut cases = Vec::new();
    let mut write = |file: &str, text: String, expected: Json| {
        let path = dir.join(file);
        std::fs::write(&path, text).unwrap();
        cases.push(json!([path.to_string_lossy(), expected]));
    };
    write(
        "env.yaml",
        io::write_scenario(&int_names),
        expected_scenario(&int_names),
    );
    write(
        "env_names.yaml",
        io::write_scenario(&text_names),
        expected_scenario(&text_names),
    );
    for (file, plan) in [
        ("cbs_output.yaml", &grid_plan),
        ("cbs_output_rrt.yaml", &continuous),
    ] {
        write(
            file,
            io::write_plan(plan, &[("statistics", stats.clone())]),
            expected_plan(plan),
        );
    }
    let out = run_python(&dir, &json!(cases).to_string());
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(out, "ok");
}

/// The interpreter with the pinned PyYAML: `PLANLAB_PYTHON`, else the project's `.venv`.
fn python() -> std::path::PathBuf {
    if let Some(p) = std::env::var_os("PLANLAB_PYTHON") {
        return p.into();
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv/bin/python")
}

fn run_python(dir: &Path, input: &str) -> String {
    use std::io::Write;
    let python = python();
    let mut child = Command::new(&python)
        .args(["-c", CHECKER])
        .current_dir(dir)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| {
            panic!(
                "{} is needed to check that the lab's PyYAML reads our files ({e}); \
                 scripts/setup.sh creates it",
                python.display()
            )
        });
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !stderr.contains("No module named 'yaml'"),
        "PyYAML is missing from {}: run scripts/setup.sh",
        python.display()
    );
    assert!(
        out.status.success(),
        "PyYAML read our files differently:\n{}{stderr}",
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8_lossy(&out.stdout).trim().to_owned()
}
