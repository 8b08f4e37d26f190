//! Per-stage planner choice: each stage of each robot's task is planned by grid A* or by
//! RRT / RRT* (the seed's "A* to the fetch point, RRT* to the goal"), and the whole schedule
//! goes through continuous-time CBS (see `ccbs`): a grid stage's roadmap is the grid, a tree
//! stage's the tree with connections (see `roadmap`), so the stages are coordinated
//! jointly and checked in continuous time.

use crate::scenario::Scenario;
use serde::Serialize;

/// The planner for one stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum StagePlanner {
    /// 4-connected A* over the free cell centres.
    GridAStar,
    /// RRT: the first path its tree finds.
    Rrt,
    /// RRT*: the best path within the stage's sample budget.
    RrtStar,
}

impl StagePlanner {
    /// The planner called `name` (`astar` or `a*`, `rrt`, `rrt-star` or `rrt*`), or `None`
    /// if there is none.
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
