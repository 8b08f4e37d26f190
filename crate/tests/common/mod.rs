//! Shared by the native and the wasm fixture tests: a canonical text of what each lab file
//! parses to, so both targets can be compared with one golden file.

#![allow(dead_code)] // each test binary uses its own part of this module

use planlab::io::{self, Document};
use planlab::scenario::{Agent, AgentName, Scenario};
use std::fmt::Write as _;

pub mod fixture_list;

/// Every lab fixture's digest, in path order, as in `tests/golden/lab_fixtures.digest`.
pub fn digest_all() -> String {
    let mut out = String::new();
    for (path, text) in fixture_list::LAB_FIXTURES {
        let _ = writeln!(out, "== {path}");
        match io::detect(path, text) {
            Ok(doc) => out.push_str(&digest(&doc)),
            Err(e) => {
                let _ = writeln!(out, "error: {e}");
            }
        }
    }
    out
}

/// What a document holds, written with our own writers (floats in shortest round-trip
/// form, so any difference in parsing shows up).
pub fn digest(doc: &Document) -> String {
    let mut out = format!("kind: {}\n", doc.kind());
    match doc {
        Document::Scenario(s) => out.push_str(&io::write_scenario(s)),
        Document::Map(g) | Document::MovingAiMap(g) => {
            out.push_str(&io::write_scenario(&Scenario::new(g.clone(), vec![])))
        }
        Document::Agents(agents) | Document::SimulationScene(agents) => {
            for a in agents {
                out.push_str(&agent_line(a));
            }
        }
        Document::Plan(p) => {
            let _ = writeln!(out, "coords: {:?}", p.coords);
            out.push_str(&io::write_plan(p, &[]));
        }
        Document::MovingAiScen(tasks) => {
            for t in tasks {
                let _ = writeln!(out, "{t:?}");
            }
        }
    }
    out
}

fn agent_line(a: &Agent) -> String {
    let name = match &a.name {
        AgentName::Int(i) => format!("int {i}"),
        AgentName::Str(s) => format!("str {s:?}"),
    };
    format!("{name}: {} {:?} {}\n", a.start, a.fetch, a.goal)
}

/// The first place two digests differ, named by fixture and line, or `None` if equal.
pub fn first_difference(expected: &str, actual: &str) -> Option<String> {
    let mut fixture = "";
    let (mut e, mut a) = (expected.lines(), actual.lines());
    for n in 1.. {
        match (e.next(), a.next()) {
            (None, None) => return None,
            (want, got) => {
                if let Some(path) = want.and_then(|l| l.strip_prefix("== ")) {
                    fixture = path;
                }
                if want != got {
                    return Some(format!(
                        "line {n} (in {fixture}): expected {want:?}, got {got:?}"
                    ));
                }
            }
        }
    }
    None
}
