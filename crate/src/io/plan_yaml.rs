//! The lab's schedule files (`cbs_output.yaml`): `cost` and
//! `schedule: {name: [{t, x, y}, ...]}`. CBS writes integer coordinates, the RRT variants
//! floats (sometimes an integer start followed by floats); any float makes the plan
//! continuous. `cost` and other keys (`statistics`, ...) are not read: the cost is
//! recomputed from the schedule when written.

use super::{emit, node, LoadError};
use crate::grid::{Grid, MAX_SIDE};
use crate::plan::{AgentPlan, Coords, Plan, Waypoint};
use crate::scenario::{Scenario, MAX_AGENTS};
use crate::search::outcome::Statistics;
use serde_yaml::{Mapping, Value};
use std::fmt::Write as _;

/// Reads a schedule file's text (`cbs_output.yaml`) into a plan; any float coordinate makes it
/// continuous.
pub fn read_plan(text: &str) -> Result<Plan, LoadError> {
    plan_from(&node::parse(text)?)
}

pub(crate) fn plan_from(root: &Value) -> Result<Plan, LoadError> {
    let top = node::mapping(root, "", "a mapping with `schedule`")?;
    let schedule = node::required(top, "schedule", "")?;
    let entries = node::mapping(
        schedule,
        "schedule",
        "a mapping from agent name to a list of {t, x, y}",
    )?;
    if entries.is_empty() {
        return Err(LoadError::shape("schedule", "there are no robots"));
    }
    if entries.len() > MAX_AGENTS {
        return Err(LoadError::shape(
            "schedule",
            format!(
                "{} robots is more than the {MAX_AGENTS} allowed",
                entries.len()
            ),
        ));
    }
    let mut any_float = false;
    let mut agents = Vec::with_capacity(entries.len());
    for (key, list) in entries {
        let name = node::agent_name(key, "schedule")?;
        let at = format!("schedule.{name}");
        let items = node::sequence(list, &at, "a list of {t, x, y}")?;
        if items.is_empty() {
            return Err(LoadError::shape(at, "no waypoints"));
        }
        let mut waypoints = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let at = format!("{at}[{i}]");
            let w = node::mapping(item, &at, "a waypoint {t, x, y}")?;
            let t = time(node::required(w, "t", &at)?, &node::join(&at, "t"))?;
            if let Some(prev) = waypoints.last().map(|p: &Waypoint| p.t) {
                if t <= prev {
                    return Err(LoadError::shape(
                        node::join(&at, "t"),
                        format!("t = {t} does not come after the previous t = {prev}"),
                    ));
                }
            }
            let x = coordinate(w, "x", &at, &mut any_float)?;
            let y = coordinate(w, "y", &at, &mut any_float)?;
            waypoints.push(Waypoint { t, x, y });
        }
        agents.push(AgentPlan { name, waypoints });
    }
    let coords = if any_float {
        Coords::Continuous
    } else {
        Coords::Grid
    };
    Ok(Plan { coords, agents })
}

fn time(v: &Value, at: &str) -> Result<u32, LoadError> {
    node::unsigned(v)
        .and_then(|t| u32::try_from(t).ok())
        .ok_or_else(|| {
            LoadError::shape(
                at,
                format!(
                    "expected a time step (a whole number up to {}), found {}",
                    u32::MAX,
                    node::describe(v)
                ),
            )
        })
}

fn coordinate(w: &Mapping, key: &str, at: &str, any_float: &mut bool) -> Result<f64, LoadError> {
    let v = node::required(w, key, at)?;
    let at = node::join(at, key);
    let Value::Number(n) = v else {
        return Err(LoadError::shape(
            at,
            format!("expected a number, found {}", node::describe(v)),
        ));
    };
    if n.is_f64() {
        *any_float = true;
    }
    match n.as_f64() {
        Some(f) if (-0.5..=MAX_SIDE as f64 - 0.5).contains(&f) => Ok(f),
        Some(f) if f.is_finite() => Err(LoadError::shape(
            at,
            format!(
                "{key} = {n} is outside every map (maps span -0.5 to {} at most)",
                MAX_SIDE as f64 - 0.5
            ),
        )),
        _ => Err(LoadError::shape(
            at,
            format!("expected a finite number, found {n}"),
        )),
    }
}

/// Refuses the first waypoint of `plan` that lies outside `grid` (cells are unit squares
/// centred on whole coordinates, so a map of width w spans -0.5 to w - 0.5), naming its
/// place as the loader would: `schedule.2[7]`.
pub fn check_plan_on_map(plan: &Plan, grid: &Grid) -> Result<(), LoadError> {
    let (w, h) = (grid.width() as f64 - 0.5, grid.height() as f64 - 0.5);
    for agent in &plan.agents {
        for (i, p) in agent.waypoints.iter().enumerate() {
            if !((-0.5..=w).contains(&p.x) && (-0.5..=h).contains(&p.y)) {
                return Err(LoadError::shape(
                    format!("schedule.{}[{i}]", agent.name),
                    format!(
                        "({}, {}) at t = {} is outside the {} × {} map",
                        p.x,
                        p.y,
                        p.t,
                        grid.width(),
                        grid.height()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Whether `plan` belongs to `scenario`: a schedule for exactly the scenario's robots, all
/// on its map. The message names the first robot (or waypoint) that does not fit.
pub fn check_plan_fits(plan: &Plan, scenario: &Scenario) -> Result<(), String> {
    check_plan_on_map(plan, &scenario.grid).map_err(|e| e.to_string())?;
    if let Some(a) = plan
        .agents
        .iter()
        .find(|a| scenario.agent_index(&a.name).is_none())
    {
        return Err(format!(
            "the plan has a schedule for robot {}, which this scenario does not have",
            a.name
        ));
    }
    match scenario
        .agents
        .iter()
        .find(|r| plan.agent(&r.name).is_none())
    {
        Some(robot) => Err(format!("the plan has no schedule for robot {}", robot.name)),
        None => Ok(()),
    }
}

/// The plan as the lab's `cbs_output.yaml`: `cost: <lab cost>`, then
/// `schedule: {name: [{t, x, y}]}` with integer coordinates for grid plans and floats for
/// continuous ones, then `extra` entries (such as `statistics`) in the order given. An extra
/// entry named `cost` or `schedule` is left out, so the file has one of each and the lab
/// script reads ours.
///
/// ```
/// use planlab::grid::Cell;
/// use planlab::io::{read_plan, write_plan};
/// use planlab::plan::Plan;
/// use planlab::scenario::AgentName;
///
/// // Robot 1 moves one cell to the right and stays.
/// let names = [AgentName::Int(1)];
/// let plan = Plan::from_cell_paths(&names, &[vec![Cell::new(0, 0), Cell::new(1, 0)]]);
/// let yaml = write_plan(&plan, &[]);
/// assert_eq!(
///     yaml,
///     "cost: 2\nschedule:\n  1:\n  - t: 0\n    x: 0\n    y: 0\n  - t: 1\n    x: 1\n    y: 0\n"
/// );
/// assert_eq!(read_plan(&yaml).unwrap(), plan);
/// ```
pub fn write_plan(plan: &Plan, extra: &[(&str, Value)]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "cost: {}", plan.lab_cost());
    if plan.agents.is_empty() {
        out.push_str("schedule: {}\n");
    } else {
        out.push_str("schedule:\n");
    }
    let coord = |v: f64| match plan.coords {
        Coords::Grid => emit::grid_coord(v),
        Coords::Continuous => emit::float(v),
    };
    for agent in &plan.agents {
        let name = emit::name(&agent.name);
        if agent.waypoints.is_empty() {
            let _ = writeln!(out, "  {name}: []");
            continue;
        }
        let _ = writeln!(out, "  {name}:");
        for w in &agent.waypoints {
            let _ = writeln!(out, "  - t: {}", w.t);
            let _ = writeln!(out, "    x: {}", coord(w.x));
            let _ = writeln!(out, "    y: {}", coord(w.y));
        }
    }
    let mut rest = Mapping::new();
    for (key, value) in extra {
        if *key != "cost" && *key != "schedule" {
            rest.insert(Value::String((*key).to_owned()), value.clone());
        }
    }
    if !rest.is_empty() {
        // A mapping of plain values always serialises; an empty string would only drop the
        // extras, never corrupt the schedule above.
        out.push_str(&serde_yaml::to_string(&rest).unwrap_or_default());
    }
    out
}

/// A measured time in seconds to the microsecond, so that a file reads `0.0354`, not
/// `0.035399999999441205` (the clock is not finer than that anyway).
pub fn rounded_seconds(seconds: f64) -> Value {
    ((seconds * 1e6).round() / 1e6).into()
}

/// The `statistics` entry `planlab plan` writes after a grid plan, built here so that the CLI
/// and the playground's download write the same keys in the same order. `algorithm` is the
/// command-line name (`cbs`, `cbs-staged`, ...); `runtime_s` is the caller's own measurement
/// of the planning time (the core never reads a clock).
pub fn grid_statistics(algorithm: &str, st: &Statistics, runtime_s: f64) -> (&'static str, Value) {
    let mut stats = Mapping::new();
    let mut put = |k: &str, v: Value| {
        stats.insert(Value::String(k.into()), v);
    };
    put("algorithm", Value::String(algorithm.into()));
    put("sum_of_costs", st.sum_of_costs.into());
    put("lab_cost", st.lab_cost.into());
    put("makespan", st.makespan.into());
    put("high_level_expanded", st.high_level_expanded.into());
    put("high_level_generated", st.high_level_generated.into());
    put("low_level_expanded", st.low_level_expanded.into());
    if let (Some(bound), Some(ratio)) = (st.lower_bound, st.suboptimality_ratio()) {
        put("lower_bound", bound.into());
        put("suboptimality_ratio", ratio.into());
    }
    put("runtime_s", rounded_seconds(runtime_s));
    ("statistics", Value::Mapping(stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Cell;
    use crate::scenario::Agent;

    fn two_robots() -> Scenario {
        Scenario::new(
            Grid::new(3, 3).unwrap(),
            vec![
                Agent::new(1, Cell::new(0, 0), Cell::new(2, 0)),
                Agent::new(2, Cell::new(0, 2), Cell::new(2, 2)),
            ],
        )
    }

    fn plan_for(s: &Scenario, paths: &[Vec<Cell>]) -> Plan {
        Plan::from_cell_paths(s.agents.iter().map(|a| &a.name), paths)
    }

    #[test]
    fn a_plan_fits_only_with_a_schedule_for_exactly_the_scenario_s_robots_on_its_map() {
        let s = two_robots();
        let row = |y| vec![Cell::new(0, y), Cell::new(1, y), Cell::new(2, y)];
        assert_eq!(
            check_plan_fits(&plan_for(&s, &[row(0), row(2)]), &s),
            Ok(())
        );

        let mut one = s.clone();
        one.agents.truncate(1);
        let err = check_plan_fits(&plan_for(&s, &[row(0), row(2)]), &one).unwrap_err();
        assert!(
            err.contains("robot 2, which this scenario does not have"),
            "{err}"
        );
        let err = check_plan_fits(&plan_for(&one, &[row(0)]), &s).unwrap_err();
        assert_eq!(err, "the plan has no schedule for robot 2");

        let off = vec![Cell::new(0, 0), Cell::new(3, 0)];
        let err = check_plan_fits(&plan_for(&s, &[off, row(2)]), &s).unwrap_err();
        assert!(err.contains("outside the 3 × 3 map"), "{err}");
    }
}
