//! The discrete check of a grid plan, written apart from every planner so that a planner's
//! bug cannot hide itself: it reads only the scenario and the plan's waypoints.
//!
//! Rules (the lab's CBS semantics): one waypoint per time step from t = 0, each a free cell,
//! each move to a 4-neighbour or a wait; the first waypoint is the start, the fetch points are
//! visited in order, the last waypoint is the goal, and after its last waypoint a robot stays
//! on its goal forever. No two robots in one cell at one time (vertex conflict) and no two
//! robots swapping cells between two time steps (edge conflict).

use super::Violation;
use crate::grid::Cell;
use crate::plan::{Coords, Plan};
use crate::scenario::Scenario;
use std::collections::HashMap;

/// Every violation in the plan, in a stable order (per robot, then conflicts by time).
///
/// ```
/// use planlab::check::check_grid_plan;
/// use planlab::io::{read_plan, read_scenario};
///
/// let scenario = read_scenario(
///     "agents:
/// - {name: 1, start: [0, 0], goal: [2, 0]}
/// - {name: 2, start: [2, 0], goal: [0, 0]}
/// map: {dimensions: [3, 1], obstacles: []}",
/// )
/// .unwrap();
/// // Both robots go straight for their goals: they meet in the middle cell at t = 1.
/// let plan = read_plan(
///     "schedule:
///   1: [{t: 0, x: 0, y: 0}, {t: 1, x: 1, y: 0}, {t: 2, x: 2, y: 0}]
///   2: [{t: 0, x: 2, y: 0}, {t: 1, x: 1, y: 0}, {t: 2, x: 0, y: 0}]",
/// )
/// .unwrap();
/// let violations = check_grid_plan(&scenario, &plan);
/// assert!(!violations.is_empty());
/// assert!(violations[0].message.contains("(1, 0)"), "{violations:?}");
/// ```
pub fn check_grid_plan(scenario: &Scenario, plan: &Plan) -> Vec<Violation> {
    let mut violations = Vec::new();
    if plan.coords != Coords::Grid {
        violations.push(Violation::new(
            "",
            "the plan has continuous coordinates; check it with a robot radius instead",
        ));
        return violations;
    }
    let Some(paths) = match_agents(scenario, plan, &mut violations) else {
        return violations;
    };
    for (i, path) in paths.iter().enumerate() {
        check_one_robot(scenario, i, path, &mut violations);
    }
    // Conflicts are only meaningful between paths made of real cells.
    let cell_paths: Vec<Option<Vec<Cell>>> = paths.iter().map(|p| as_cells(p)).collect();
    if cell_paths.iter().all(Option::is_some) {
        let cell_paths: Vec<Vec<Cell>> = cell_paths.into_iter().flatten().collect();
        check_conflicts(scenario, &cell_paths, &mut violations);
    }
    violations
}

/// The plan's waypoints in scenario order, or `None` (with violations) when the robots do
/// not match.
fn match_agents<'p>(
    scenario: &Scenario,
    plan: &'p Plan,
    violations: &mut Vec<Violation>,
) -> Option<Vec<&'p [crate::plan::Waypoint]>> {
    let mut paths = Vec::with_capacity(scenario.agents.len());
    let mut ok = true;
    for agent in &scenario.agents {
        match plan.agents.iter().filter(|a| a.name == agent.name).count() {
            0 => {
                violations.push(Violation::new(
                    format!("robot {}", agent.name),
                    "has no path in the plan",
                ));
                ok = false;
            }
            1 => paths.push(plan.agent(&agent.name).map(|a| a.waypoints.as_slice())?),
            n => {
                violations.push(Violation::new(
                    format!("robot {}", agent.name),
                    format!("has {n} paths in the plan"),
                ));
                ok = false;
            }
        }
    }
    for a in &plan.agents {
        if scenario.agent_index(&a.name).is_none() {
            violations.push(Violation::new(
                format!("robot {}", a.name),
                "is in the plan but not in the scenario",
            ));
            ok = false;
        }
    }
    ok.then_some(paths)
}

/// Waypoints as cells if every coordinate is a whole number that fits a cell.
fn as_cells(path: &[crate::plan::Waypoint]) -> Option<Vec<Cell>> {
    path.iter()
        .map(|w| Some(Cell::new(whole(w.x)?, whole(w.y)?)))
        .collect()
}

fn whole(v: f64) -> Option<i32> {
    (v.fract() == 0.0 && v.abs() <= i32::MAX as f64).then_some(v as i32)
}

fn check_one_robot(
    scenario: &Scenario,
    index: usize,
    path: &[crate::plan::Waypoint],
    violations: &mut Vec<Violation>,
) {
    let agent = &scenario.agents[index];
    let who = format!("robot {}", agent.name);
    if path.is_empty() {
        violations.push(Violation::new(who, "has an empty path"));
        return;
    }
    let mut cells = Vec::with_capacity(path.len());
    for (k, w) in path.iter().enumerate() {
        if w.t as usize != k {
            violations.push(Violation::new(
                format!("{who}, waypoint {k}"),
                format!("has t = {}, expected {k} (one waypoint per time step)", w.t),
            ));
        }
        let (Some(x), Some(y)) = (whole(w.x), whole(w.y)) else {
            violations.push(Violation::new(
                format!("{who}, t = {}", w.t),
                format!("({}, {}) is not a grid cell", w.x, w.y),
            ));
            return;
        };
        let c = Cell::new(x, y);
        if !scenario.grid.in_bounds(c) {
            violations.push(Violation::new(
                format!("{who}, t = {}", w.t),
                format!("{c} is outside the grid"),
            ));
        } else if scenario.grid.is_blocked(c) {
            violations.push(Violation::new(
                format!("{who}, t = {}", w.t),
                format!("{c} is an obstacle"),
            ));
        }
        if let Some(&prev) = cells.last() {
            if c.manhattan(prev) > 1 {
                violations.push(Violation::new(
                    format!("{who}, t = {}", w.t),
                    format!("jumps from {prev} to {c}, not a single step"),
                ));
            }
        }
        cells.push(c);
    }
    if cells[0] != agent.start {
        violations.push(Violation::new(
            who.clone(),
            format!("starts at {}, not at its start {}", cells[0], agent.start),
        ));
    }
    // Fetch points in order: each one found strictly after the previous.
    let mut from = 0;
    for (k, &f) in agent.fetch.iter().enumerate() {
        match cells[from..].iter().position(|&c| c == f) {
            Some(p) => from += p,
            None => {
                violations.push(Violation::new(
                    who.clone(),
                    format!("never reaches fetch point {} {f} (in order)", k + 1),
                ));
                return;
            }
        }
    }
    let last = *cells.last().expect("path is not empty");
    if last != agent.goal {
        violations.push(Violation::new(
            who,
            format!("ends at {last}, not at its goal {}", agent.goal),
        ));
    }
}

/// Where two robots meet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConflictPlace {
    /// Both in this cell at `time`.
    Vertex(Cell),
    /// The first robot goes from the first cell to the second between `time - 1` and `time`
    /// while the second robot goes the other way.
    Swap(Cell, Cell),
}

/// One robot-robot conflict of a grid plan, by robot index in the scenario's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GridConflict {
    /// The two robots, as indices in the scenario's robot list (0-based).
    pub robots: (usize, usize),
    /// The time step it happens at (for a swap, the step the robots arrive at).
    pub time: usize,
    /// Where they meet: a cell, or the pair of cells they swap.
    pub place: ConflictPlace,
}

/// Every vertex and swap conflict between the robots' cell paths (one cell per time step, in
/// the scenario's order; a robot stays on its last cell after its path ends), by time.
pub fn grid_conflicts(paths: &[Vec<Cell>]) -> Vec<GridConflict> {
    let mut conflicts = Vec::new();
    // Robots stay on their last cell after their path ends.
    let at = |i: usize, t: usize| paths[i].get(t).or(paths[i].last()).copied();
    let horizon = paths.iter().map(Vec::len).max().unwrap_or(0);
    for t in 0..horizon {
        let mut occupied: HashMap<Cell, usize> = HashMap::new();
        for i in 0..paths.len() {
            let Some(c) = at(i, t) else { continue };
            if let Some(&j) = occupied.get(&c) {
                conflicts.push(GridConflict {
                    robots: (j, i),
                    time: t,
                    place: ConflictPlace::Vertex(c),
                });
            } else {
                occupied.insert(c, i);
            }
        }
        if t == 0 {
            continue;
        }
        // A swap: i goes a -> b while some j goes b -> a.
        let mut moves: HashMap<(Cell, Cell), usize> = HashMap::new();
        for i in 0..paths.len() {
            let (Some(a), Some(b)) = (at(i, t - 1), at(i, t)) else {
                continue;
            };
            if a == b {
                continue;
            }
            if let Some(&j) = moves.get(&(b, a)) {
                conflicts.push(GridConflict {
                    robots: (j, i),
                    time: t,
                    place: ConflictPlace::Swap(b, a),
                });
            }
            moves.insert((a, b), i);
        }
    }
    conflicts
}

/// The conflicts of a plan on a scenario's robots, or `None` when the plan's waypoints are
/// not one grid cell per robot (see [`check_grid_plan`] for why).
pub fn plan_conflicts(scenario: &Scenario, plan: &Plan) -> Option<Vec<GridConflict>> {
    let paths = scenario
        .agents
        .iter()
        .map(|a| as_cells(&plan.agent(&a.name)?.waypoints))
        .collect::<Option<Vec<_>>>()?;
    Some(grid_conflicts(&paths))
}

fn check_conflicts(scenario: &Scenario, paths: &[Vec<Cell>], violations: &mut Vec<Violation>) {
    let name = |i: usize| &scenario.agents[i].name;
    for c in grid_conflicts(paths) {
        let (j, i) = c.robots;
        violations.push(match c.place {
            ConflictPlace::Vertex(cell) => Violation::new(
                format!("t = {}", c.time),
                format!("robots {} and {} are both at {cell}", name(j), name(i)),
            ),
            ConflictPlace::Swap(b, a) => Violation::new(
                format!("t = {} → {}", c.time - 1, c.time),
                format!("robots {} and {} swap cells {b} and {a}", name(j), name(i)),
            ),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::scenario::{Agent, AgentName};

    fn corridor() -> Scenario {
        let mut g = Grid::new(4, 2).unwrap();
        for x in [0, 2, 3] {
            g.set_blocked(Cell::new(x, 1), true);
        }
        Scenario::new(
            g,
            vec![
                Agent::new(1, Cell::new(0, 0), Cell::new(3, 0)),
                Agent::new(2, Cell::new(3, 0), Cell::new(0, 0)),
            ],
        )
    }

    fn plan(s: &Scenario, paths: &[&[(i32, i32)]]) -> Plan {
        let names: Vec<AgentName> = s.agents.iter().map(|a| a.name.clone()).collect();
        let cells: Vec<Vec<Cell>> = paths
            .iter()
            .map(|p| p.iter().map(|&(x, y)| Cell::new(x, y)).collect())
            .collect();
        Plan::from_cell_paths(&names, &cells)
    }

    fn messages(v: &[Violation]) -> Vec<String> {
        v.iter().map(|v| v.to_string()).collect()
    }

    #[test]
    fn a_correct_plan_using_the_pocket_passes() {
        let s = corridor();
        let p = plan(
            &s,
            &[
                &[(0, 0), (1, 0), (1, 1), (1, 1), (1, 0), (2, 0), (3, 0)],
                &[(3, 0), (2, 0), (2, 0), (1, 0), (0, 0)],
            ],
        );
        assert_eq!(messages(&check_grid_plan(&s, &p)), Vec::<String>::new());
    }

    #[test]
    fn swaps_and_vertex_conflicts_are_found() {
        let s = corridor();
        let p = plan(
            &s,
            &[
                &[(0, 0), (1, 0), (2, 0), (3, 0)],
                &[(3, 0), (2, 0), (1, 0), (0, 0)],
            ],
        );
        assert_eq!(
            messages(&check_grid_plan(&s, &p)),
            vec!["t = 1 → 2: robots 1 and 2 swap cells (1, 0) and (2, 0)"]
        );
        let p = plan(
            &s,
            &[
                &[(0, 0), (1, 0), (2, 0), (3, 0)],
                &[(3, 0), (2, 0), (2, 0), (1, 0), (0, 0)],
            ],
        );
        assert!(messages(&check_grid_plan(&s, &p))
            .contains(&"t = 2: robots 1 and 2 are both at (2, 0)".to_string()));
    }

    #[test]
    fn the_structured_conflicts_name_robots_time_and_place() {
        let s = corridor();
        // 1 and 2 swap (1, 0) and (2, 0) arriving at t = 2, then meet at (1, 0) at t = 3,
        // where 1 has stopped.
        let p = plan(
            &s,
            &[
                &[(0, 0), (1, 0), (2, 0), (1, 0)],
                &[(3, 0), (2, 0), (1, 0), (1, 0)],
            ],
        );
        assert_eq!(
            plan_conflicts(&s, &p),
            Some(vec![
                GridConflict {
                    robots: (0, 1),
                    time: 2,
                    place: ConflictPlace::Swap(Cell::new(1, 0), Cell::new(2, 0)),
                },
                GridConflict {
                    robots: (0, 1),
                    time: 3,
                    place: ConflictPlace::Vertex(Cell::new(1, 0)),
                },
            ])
        );
    }

    #[test]
    fn finished_robots_stay_on_their_goal() {
        let s = Scenario::new(
            Grid::new(3, 1).unwrap(),
            vec![
                Agent::new(1, Cell::new(0, 0), Cell::new(1, 0)),
                Agent::new(2, Cell::new(2, 0), Cell::new(0, 0)),
            ],
        );
        // Robot 1 arrives at t = 1 and stays; robot 2 drives through it at t = 2.
        let p = plan(&s, &[&[(0, 0), (1, 0)], &[(2, 0), (2, 0), (1, 0), (0, 0)]]);
        let m = messages(&check_grid_plan(&s, &p));
        assert!(
            m.contains(&"t = 2: robots 1 and 2 are both at (1, 0)".to_string()),
            "{m:?}"
        );
    }

    #[test]
    fn illegal_moves_wrong_ends_and_skipped_fetch_points_are_named() {
        let mut s = corridor();
        s.agents[0].fetch = vec![Cell::new(1, 1)];
        let p = plan(
            &s,
            &[
                &[(0, 0), (2, 0), (2, 1)],
                &[(3, 0), (3, 0), (2, 0), (1, 0), (0, 0)],
            ],
        );
        let m = messages(&check_grid_plan(&s, &p));
        assert_eq!(
            m,
            vec![
                "robot 1, t = 1: jumps from (0, 0) to (2, 0), not a single step",
                "robot 1, t = 2: (2, 1) is an obstacle",
                "robot 1: never reaches fetch point 1 (1, 1) (in order)",
            ]
        );
    }

    #[test]
    fn missing_and_unknown_robots_are_named() {
        let s = corridor();
        let mut p = plan(&s, &[&[(0, 0)], &[(3, 0)]]);
        p.agents[1].name = AgentName::Int(7);
        assert_eq!(
            messages(&check_grid_plan(&s, &p)),
            vec![
                "robot 2: has no path in the plan",
                "robot 7: is in the plan but not in the scenario"
            ]
        );
    }
}
