//! Per-stage planner choice: each stage of each robot's task is planned by grid A* or by
//! RRT / RRT* (the seed's "A* to the fetch point, RRT* to the goal"), and the whole schedule
//! goes through continuous-time CBS (see `cbs_continuous`), so the stages are coordinated
//! jointly and checked in continuous time.

use super::geometry::Point;
use super::workspace::Workspace;
use crate::grid::Cell;
use crate::scenario::Scenario;
use serde::Serialize;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// The planner for one stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum StagePlanner {
    GridAStar,
    Rrt,
    RrtStar,
}

impl StagePlanner {
    pub fn parse(name: &str) -> Option<StagePlanner> {
        Some(match name {
            "astar" | "a*" => StagePlanner::GridAStar,
            "rrt" => StagePlanner::Rrt,
            "rrt-star" | "rrt*" => StagePlanner::RrtStar,
            _ => return None,
        })
    }
}

/// Which planner each stage uses.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum StageChoice {
    /// The same planner for every stage.
    All(StagePlanner),
    /// Grid A* to each fetch point, RRT* from the last fetch point (or the start) to the goal.
    AStarThenRrtStar,
    /// One list per robot in scenario order, one planner per stage.
    PerStage(Vec<Vec<StagePlanner>>),
}

impl StageChoice {
    /// The planner of every stage of every robot; an explanation when a per-stage list does
    /// not fit the scenario.
    pub fn resolve(&self, scenario: &Scenario) -> Result<Vec<Vec<StagePlanner>>, String> {
        let stages = |i: usize| scenario.agents[i].fetch.len() + 1;
        let n = scenario.agents.len();
        match self {
            StageChoice::All(p) => Ok((0..n).map(|i| vec![*p; stages(i)]).collect()),
            StageChoice::AStarThenRrtStar => Ok((0..n)
                .map(|i| {
                    let mut v = vec![StagePlanner::GridAStar; stages(i) - 1];
                    v.push(StagePlanner::RrtStar);
                    v
                })
                .collect()),
            StageChoice::PerStage(lists) => {
                if lists.len() != n {
                    return Err(format!(
                        "per-stage planners are given for {} robots, but the scenario has {n}",
                        lists.len()
                    ));
                }
                for (i, l) in lists.iter().enumerate() {
                    if l.len() != stages(i) {
                        return Err(format!(
                            "robot {} has {} stages, but {} planners are given for it",
                            scenario.agents[i].name,
                            stages(i),
                            l.len()
                        ));
                    }
                }
                Ok(lists.clone())
            }
        }
    }
}

/// Shortest 4-connected grid path between cell centres whose every move keeps the robot's
/// disk clear of walls and keep-out disks; the cell centres, `from` first.
pub fn grid_astar(ws: &Workspace, from: Cell, to: Cell) -> Option<Vec<Point>> {
    let g = ws.grid();
    let idx = |c: Cell| g.index(c);
    let (start, goal) = (idx(from)?, idx(to)?);
    let mut best = vec![u32::MAX; g.cell_count()];
    let mut came = vec![usize::MAX; g.cell_count()];
    let mut open = BinaryHeap::new();
    best[start] = 0;
    // (f, g, cell): ties go to the larger g (deeper) then the lower index, deterministically.
    open.push(Reverse((from.manhattan(to), Reverse(0u32), start)));
    while let Some(Reverse((_, Reverse(cost), i))) = open.pop() {
        if cost > best[i] {
            continue;
        }
        if i == goal {
            let mut path = vec![Workspace::cell_centre(g.cell_at(i))];
            let mut at = i;
            while came[at] != usize::MAX {
                at = came[at];
                path.push(Workspace::cell_centre(g.cell_at(at)));
            }
            path.reverse();
            return Some(path);
        }
        let c = g.cell_at(i);
        for n in g.free_neighbours(c) {
            let j = g.index(n)?;
            let step_ok = ws.segment_free(Workspace::cell_centre(c), Workspace::cell_centre(n));
            if step_ok && cost + 1 < best[j] {
                best[j] = cost + 1;
                came[j] = i;
                open.push(Reverse((cost + 1 + n.manhattan(to), Reverse(cost + 1), j)));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuous::workspace::Disk;
    use crate::grid::Grid;

    #[test]
    fn astar_goes_round_walls_and_keep_out_disks() {
        let mut g = Grid::new(5, 3).unwrap();
        g.set_blocked(Cell::new(2, 0), true);
        let ws = Workspace::new(&g, 0.2);
        let p = grid_astar(&ws, Cell::new(0, 0), Cell::new(4, 0)).unwrap();
        assert_eq!(p.len(), 7);
        let blocked = ws.with_disks(&[Disk {
            centre: Point::new(2.0, 1.0),
            radius: 0.4,
        }]);
        let p = grid_astar(&blocked, Cell::new(0, 0), Cell::new(4, 0)).unwrap();
        assert_eq!(p.len(), 9, "{p:?}");
        assert!(p.contains(&Point::new(2.0, 2.0)));
    }
}
