//! MovingAI benchmark files (movingai.com/benchmarks): `.map` grids and `.scen` task lists.
//!
//! A `.map` is a header (`type octile`, `height H`, `width W`, `map`) and H rows of W
//! characters: `.` `G` `S` free, `@` `O` `T` `W` blocked. Row 0 is the top of the map, while
//! our y points up, so row r becomes y = H - 1 - r. A missing `type` line, CRLF line ends and
//! a missing final newline are all tolerated.
//!
//! A `.scen` is an optional `version` line, then one task per line, tab-separated:
//! bucket, map file, map width, map height, start column, start row, goal column, goal row,
//! optimal length. The first k tasks become k agents.

use super::LoadError;
use crate::grid::{Cell, Grid};
use crate::scenario::{Agent, AgentName, Scenario, MAX_AGENTS};

/// One line of a `.scen`, in MovingAI's own coordinates (column, row from the top).
#[derive(Clone, Debug, PartialEq)]
pub struct MovingAiTask {
    /// Line number in the `.scen` file, for messages.
    pub line: usize,
    /// The map file the task is for, as the `.scen` writes it.
    pub map_name: String,
    /// The map's width in cells, as the `.scen` states it.
    pub map_width: u32,
    /// The map's height in cells, as the `.scen` states it.
    pub map_height: u32,
    /// The start as (column, row) in the file's frame: row 0 is the map's top.
    pub start: (u32, u32),
    /// The goal as (column, row) in the file's frame: row 0 is the map's top.
    pub goal: (u32, u32),
    /// The benchmark's optimal path length (octile, so not a whole number in general).
    pub optimal_length: f64,
}

/// Whether the text opens like a MovingAI map (for files without a `.map` name).
pub(crate) fn looks_like_map(text: &str) -> bool {
    let first = first_word(text);
    first == "type" || first == "height" || first == "width"
}

/// Whether the text opens like a MovingAI scenario list.
pub(crate) fn looks_like_scen(text: &str) -> bool {
    first_word(text) == "version"
}

fn first_word(text: &str) -> &str {
    let line = text.lines().next().unwrap_or("");
    // `type: x` would be YAML, not MovingAI.
    match line.split_whitespace().next() {
        Some(w) if !w.ends_with(':') => w,
        _ => "",
    }
}

/// Lines numbered from 1, without their `\r`.
fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
}

/// Reads a `.map` file's text into a grid (row 0 of the file becomes the top row, y = H - 1).
pub fn read_movingai_map(text: &str) -> Result<Grid, LoadError> {
    super::guard::check_size(text.len())?;
    let mut lines = numbered_lines(text);
    let (mut height, mut width) = (None, None);
    let mut last_line = 0;
    loop {
        let Some((n, line)) = lines.next() else {
            return Err(LoadError::syntax(
                last_line.max(1),
                None,
                "the header ends without a `map` line before the rows",
            ));
        };
        last_line = n;
        let mut words = line.split_whitespace();
        match (words.next(), words.next(), words.next()) {
            (None, ..) => continue,
            (Some("map"), None, _) => break,
            (Some("type"), Some(kind), None) => {
                if kind != "octile" {
                    return Err(LoadError::syntax(
                        n,
                        None,
                        format!("map type {kind:?} is not supported (only `octile`)"),
                    ));
                }
            }
            (Some(key @ ("height" | "width")), Some(value), None) => {
                let v: u64 = value.parse().map_err(|_| {
                    LoadError::syntax(
                        n,
                        None,
                        format!("{key} must be a whole number, found {value:?}"),
                    )
                })?;
                if key == "height" {
                    height = Some(v);
                } else {
                    width = Some(v);
                }
            }
            _ => {
                return Err(LoadError::syntax(
                    n,
                    None,
                    format!(
                        "expected a header line (`type octile`, `height H`, `width W` or \
                         `map`), found {:?}",
                        truncate(line)
                    ),
                ))
            }
        }
    }
    let (Some(height), Some(width)) = (height, width) else {
        return Err(LoadError::syntax(
            last_line,
            None,
            "the header must give both `height` and `width` before `map`",
        ));
    };
    let mut grid =
        Grid::new(width, height).map_err(|e| LoadError::syntax(last_line, None, e.to_string()))?;
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    let mut row = 0;
    for (n, line) in lines {
        if row == h {
            if line.trim().is_empty() {
                continue;
            }
            return Err(LoadError::syntax(
                n,
                None,
                format!("the map has more than the {h} rows its header gives"),
            ));
        }
        let length = line.chars().count();
        if length != w {
            return Err(LoadError::syntax(
                n,
                None,
                format!(
                    "row {} has {length} characters; the header gives width {w}",
                    row + 1
                ),
            ));
        }
        let y = (h - 1 - row) as i32;
        for (x, ch) in line.chars().enumerate() {
            let blocked = match ch {
                '.' | 'G' | 'S' => false,
                '@' | 'O' | 'T' | 'W' => true,
                other => {
                    return Err(LoadError::syntax(
                        n,
                        Some(x + 1),
                        format!("{other:?} is not a map character (free: . G S, blocked: @ O T W)"),
                    ))
                }
            };
            grid.set_blocked(Cell::new(x as i32, y), blocked);
        }
        row += 1;
    }
    if row < h {
        return Err(LoadError::syntax(
            last_line + row + 1,
            None,
            format!("the map has {row} rows; its header gives height {h}"),
        ));
    }
    Ok(grid)
}

fn truncate(line: &str) -> String {
    line.chars().take(40).collect()
}

/// Reads a `.scen` file's text into its tasks, in file order.
pub fn read_movingai_scen(text: &str) -> Result<Vec<MovingAiTask>, LoadError> {
    super::guard::check_size(text.len())?;
    let mut tasks = Vec::new();
    for (n, line) in numbered_lines(text) {
        if line.trim().is_empty() || (tasks.is_empty() && line.starts_with("version")) {
            continue;
        }
        tasks.push(task(n, line)?);
    }
    Ok(tasks)
}

fn task(n: usize, line: &str) -> Result<MovingAiTask, LoadError> {
    let mut fields: Vec<&str> = line.split('\t').collect();
    if fields.len() != 9 {
        // Some copies have spaces instead of tabs; map names have no spaces.
        fields = line.split_whitespace().collect();
    }
    if fields.len() != 9 {
        return Err(LoadError::syntax(
            n,
            None,
            format!(
                "expected 9 tab-separated fields (bucket, map, width, height, start x, \
                 start y, goal x, goal y, optimal length), found {}",
                fields.len()
            ),
        ));
    }
    let number = |i: usize, what: &str| -> Result<u32, LoadError> {
        fields[i].trim().parse().map_err(|_| {
            LoadError::syntax(
                n,
                None,
                format!(
                    "{what} must be a whole number, found {:?}",
                    truncate(fields[i])
                ),
            )
        })
    };
    let optimal_length: f64 = fields[8].trim().parse().map_err(|_| {
        LoadError::syntax(
            n,
            None,
            format!(
                "optimal length must be a number, found {:?}",
                truncate(fields[8])
            ),
        )
    })?;
    Ok(MovingAiTask {
        line: n,
        map_name: fields[1].to_owned(),
        map_width: number(2, "map width")?,
        map_height: number(3, "map height")?,
        start: (number(4, "start x")?, number(5, "start y")?),
        goal: (number(6, "goal x")?, number(7, "goal y")?),
        optimal_length,
    })
}

/// The first `k` tasks as agents `agent0`, `agent1`, ... on `grid`, rows flipped to y up.
/// Refuses tasks made for a map of another size and cells outside the map.
pub fn movingai_agents(
    grid: &Grid,
    tasks: &[MovingAiTask],
    k: usize,
) -> Result<Vec<Agent>, LoadError> {
    if k == 0 || k > MAX_AGENTS {
        return Err(LoadError::mismatch(format!(
            "the number of agents must be 1..={MAX_AGENTS}, not {k}"
        )));
    }
    if tasks.len() < k {
        return Err(LoadError::mismatch(format!(
            "{k} agents asked for, but the scen file has only {} tasks",
            tasks.len()
        )));
    }
    let (w, h) = (grid.width(), grid.height());
    tasks[..k]
        .iter()
        .enumerate()
        .map(|(i, task)| {
            if (task.map_width, task.map_height) != (w, h) {
                return Err(LoadError::mismatch(format!(
                    "scen line {}: the task is for a {} × {} map, but the map is {w} × {h}",
                    task.line, task.map_width, task.map_height
                )));
            }
            let flip = |(x, row): (u32, u32), what: &str| {
                if x >= w || row >= h {
                    Err(LoadError::mismatch(format!(
                        "scen line {}: {what} ({x}, {row}) is outside the {w} × {h} map",
                        task.line
                    )))
                } else {
                    Ok(Cell::new(x as i32, (h - 1 - row) as i32))
                }
            };
            Ok(Agent::new(
                AgentName::Str(format!("agent{i}")),
                flip(task.start, "start")?,
                flip(task.goal, "goal")?,
            ))
        })
        .collect()
}

/// A MovingAI map and the first `k` tasks of its scen file as one scenario.
pub fn read_movingai(map_text: &str, scen_text: &str, k: usize) -> Result<Scenario, LoadError> {
    let grid = read_movingai_map(map_text).map_err(|e| e.in_document("map"))?;
    let tasks = read_movingai_scen(scen_text).map_err(|e| e.in_document("scen"))?;
    let agents = movingai_agents(&grid, &tasks, k)?;
    Ok(Scenario::new(grid, agents))
}
