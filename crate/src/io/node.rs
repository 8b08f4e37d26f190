//! Walking a parsed YAML tree with a path, so each shape error names the node it is about.
//! serde_yaml's derive messages say "invalid type: string" without saying where in a list of
//! a hundred obstacles; walking the tree by hand lets every message carry `map.obstacles[7]`.

use super::{guard, LoadError};
use crate::grid::Cell;
use crate::scenario::AgentName;
use serde_yaml::{Mapping, Value};

/// Longest rendering of an offending value in a message; longer ones are cut with "…".
const DESCRIBE_MAX_CHARS: usize = 60;

/// The YAML tree of `text`, after the guards every reader shares (size, one document,
/// nesting depth; see [`super::guard`]).
pub(crate) fn parse(text: &str) -> Result<Value, LoadError> {
    let text = guard::prepare(text)?;
    serde_yaml::from_str::<Value>(text).map_err(|e| guard::explain(e, text))
}

/// `at` joined with a key: `agents[1]` + `start` → `agents[1].start`.
pub(crate) fn join(at: &str, key: &str) -> String {
    if at.is_empty() {
        key.to_owned()
    } else {
        format!("{at}.{key}")
    }
}

pub(crate) fn mapping<'a>(v: &'a Value, at: &str, what: &str) -> Result<&'a Mapping, LoadError> {
    match v {
        Value::Mapping(m) => Ok(m),
        other => Err(LoadError::shape(
            at,
            format!("expected {what}, found {}", describe(other)),
        )),
    }
}

pub(crate) fn sequence<'a>(v: &'a Value, at: &str, what: &str) -> Result<&'a [Value], LoadError> {
    match v {
        Value::Sequence(s) => Ok(s),
        other => Err(LoadError::shape(
            at,
            format!("expected {what}, found {}", describe(other)),
        )),
    }
}

pub(crate) fn get<'a>(m: &'a Mapping, key: &str) -> Option<&'a Value> {
    m.get(key)
}

pub(crate) fn required<'a>(m: &'a Mapping, key: &str, at: &str) -> Result<&'a Value, LoadError> {
    get(m, key).ok_or_else(|| LoadError::shape(join(at, key), "missing"))
}

/// Refuses keys outside `allowed`, so a typo such as `fetchs:` is reported instead of
/// silently dropping the fetch points.
pub(crate) fn only_keys(m: &Mapping, at: &str, allowed: &[&str]) -> Result<(), LoadError> {
    for key in m.keys() {
        let known = key.as_str().is_some_and(|k| allowed.contains(&k));
        if !known {
            return Err(LoadError::shape(
                at,
                format!(
                    "unknown key {} (expected {})",
                    describe(key),
                    allowed
                        .iter()
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// The keys of a mapping for a message: `` `a`, `b` `` or "no keys".
pub(crate) fn key_list(m: &Mapping) -> String {
    if m.is_empty() {
        return "no keys".to_owned();
    }
    let keys: Vec<String> = m.keys().map(describe).collect();
    format!("the keys {}", keys.join(", "))
}

/// A compact one-line rendering of a value for messages: `"a"`, `[1, "b"]`, `nothing`.
pub(crate) fn describe(v: &Value) -> String {
    let mut out = String::new();
    render(v, &mut out);
    if out.chars().count() > DESCRIBE_MAX_CHARS {
        let cut: String = out.chars().take(DESCRIBE_MAX_CHARS).collect();
        format!("{cut}…")
    } else {
        out
    }
}

fn render(v: &Value, out: &mut String) {
    // Stop early on huge values: only the first few dozen characters are shown.
    if out.len() > DESCRIBE_MAX_CHARS * 4 {
        return;
    }
    match v {
        Value::Null => out.push_str("nothing"),
        Value::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Value::Number(n) => out.push_str(&n.to_string()),
        Value::String(s) => {
            out.push_str(&serde_json::to_string(s).unwrap_or_else(|_| format!("{s:?}")))
        }
        Value::Sequence(items) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                render(item, out);
            }
            out.push(']');
        }
        Value::Mapping(m) => {
            out.push('{');
            for (i, (k, v)) in m.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                render(k, out);
                out.push_str(": ");
                render(v, out);
            }
            out.push('}');
        }
        Value::Tagged(t) => {
            out.push_str(&t.tag.to_string());
            out.push(' ');
            render(&t.value, out);
        }
    }
}

/// A non-negative whole number, for sizes and times.
pub(crate) fn unsigned(v: &Value) -> Option<u64> {
    match v {
        Value::Number(n) => n.as_u64(),
        _ => None,
    }
}

/// A cell written `[x, y]`, `(x, y)` as `!!python/tuple`, or as a block list.
pub(crate) fn cell(v: &Value, at: &str) -> Result<Cell, LoadError> {
    let bad = || {
        LoadError::shape(
            at,
            format!("expected [x, y] integers, found {}", describe(v)),
        )
    };
    let items = match v {
        Value::Sequence(items) if items.len() == 2 => items,
        _ => return Err(bad()),
    };
    let coord = |item: &Value, axis: &str| -> Result<i32, LoadError> {
        let Value::Number(n) = item else {
            return Err(bad());
        };
        if let Some(i) = n.as_i64() {
            i32::try_from(i).map_err(|_| {
                LoadError::shape(at, format!("{axis} = {i} does not fit a 32-bit integer"))
            })
        } else if n.is_u64() {
            Err(LoadError::shape(
                at,
                format!("{axis} = {n} does not fit a 32-bit integer"),
            ))
        } else {
            Err(bad())
        }
    };
    Ok(Cell::new(coord(&items[0], "x")?, coord(&items[1], "y")?))
}

/// An agent's name, keeping its YAML type: `1` stays an integer, `agent0` text.
pub(crate) fn agent_name(v: &Value, at: &str) -> Result<AgentName, LoadError> {
    let bad = || {
        LoadError::shape(
            at,
            format!(
                "expected a name (an integer or text), found {}",
                describe(v)
            ),
        )
    };
    match v {
        Value::Number(n) => n.as_i64().map(AgentName::Int).ok_or_else(bad),
        Value::String(s) if s.chars().count() > guard::MAX_NAME_CHARS => Err(LoadError::shape(
            at,
            format!(
                "a name of {} characters is longer than the {} allowed",
                s.chars().count(),
                guard::MAX_NAME_CHARS
            ),
        )),
        Value::String(s) if !s.is_empty() => Ok(AgentName::Str(s.clone())),
        _ => Err(bad()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(text: &str) -> Value {
        parse(text).unwrap()
    }

    #[test]
    fn cells_in_every_lab_spelling() {
        for text in [
            "[3, 4]",
            "!!python/tuple [3, 4]",
            "!!python/tuple\n- 3\n- 4",
            "- 3\n- 4",
        ] {
            assert_eq!(cell(&value(text), "c").unwrap(), Cell::new(3, 4), "{text}");
        }
    }

    #[test]
    fn bad_cells_say_what_was_found() {
        let msg = |text: &str| {
            cell(&value(text), "agents[1].start")
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            msg("a"),
            "agents[1].start: expected [x, y] integers, found \"a\""
        );
        assert_eq!(
            msg("[1, 2.5]"),
            "agents[1].start: expected [x, y] integers, found [1, 2.5]"
        );
        assert_eq!(
            msg("[1]"),
            "agents[1].start: expected [x, y] integers, found [1]"
        );
        assert_eq!(
            msg("~"),
            "agents[1].start: expected [x, y] integers, found nothing"
        );
        assert_eq!(
            msg("[3000000000, 0]"),
            "agents[1].start: x = 3000000000 does not fit a 32-bit integer"
        );
        assert_eq!(
            msg("[0, 18446744073709551615]"),
            "agents[1].start: y = 18446744073709551615 does not fit a 32-bit integer"
        );
    }

    #[test]
    fn names_keep_their_type() {
        assert_eq!(agent_name(&value("1"), "n").unwrap(), AgentName::Int(1));
        assert_eq!(
            agent_name(&value("agent0"), "n").unwrap(),
            AgentName::Str("agent0".into())
        );
        assert_eq!(
            agent_name(&value("'1'"), "n").unwrap(),
            AgentName::Str("1".into())
        );
        assert!(agent_name(&value("1.5"), "n").is_err());
        assert!(agent_name(&value("''"), "n").is_err());
        let long = "n".repeat(guard::MAX_NAME_CHARS + 1);
        assert_eq!(
            agent_name(&value(&long), "agents[0].name")
                .unwrap_err()
                .to_string(),
            "agents[0].name: a name of 257 characters is longer than the 256 allowed"
        );
        assert!(agent_name(&value(&long[1..]), "n").is_ok());
    }

    #[test]
    fn long_values_are_cut() {
        let long = format!("[{}]", vec!["1"; 200].join(", "));
        let d = describe(&value(&long));
        assert!(d.ends_with('…') && d.chars().count() == DESCRIBE_MAX_CHARS + 1);
    }
}
