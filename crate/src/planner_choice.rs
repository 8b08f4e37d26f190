//! Every planner planlab offers, grid and continuous, under one name each: the one list the
//! command line's `--algo` is derived from (its values and help texts are these variants and
//! their doc comments, through clap behind the `cli` feature) and that the page and tests
//! can enumerate. Each choice says which family plans it ([`Family`]): the grid planners'
//! front door ([`crate::search::planner`]) or the continuous ones ([`crate::continuous`]).

use crate::continuous::hybrid::StageChoice;
use crate::continuous::ContinuousAlgo;
use crate::search::planner::Algorithm;

/// A planner, by the name `--algo` takes (the variant in kebab case: `cbs-rrt-star`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum PlannerChoice {
    /// Each robot alone by grid A* (robots ignore each other).
    Astar,
    /// Optimal CBS, planning all fetch stages jointly.
    Cbs,
    /// Bounded-suboptimal EECBS: cost at most --suboptimality times the optimum.
    Eecbs,
    /// The lab's old way: CBS per stage, concatenated.
    CbsStaged,
    /// Prioritised planning: fast, suboptimal.
    Prioritised,
    /// RRT per robot in the continuous workspace (refused if the robots would collide).
    Rrt,
    /// RRT* per robot in the continuous workspace (refused if the robots would collide).
    RrtStar,
    /// CBS in continuous time with RRT for every stage.
    CbsRrt,
    /// CBS in continuous time with RRT* for every stage.
    CbsRrtStar,
    /// CBS in continuous time, grid A* to the fetch points and RRT* to the goal.
    Hybrid,
}

/// Which family plans a [`PlannerChoice`]: grid plans (integer cells, one per time step) or
/// continuous plans (float waypoints, robots as disks).
#[derive(Clone, Debug, PartialEq)]
pub enum Family {
    /// A grid planner, run through [`crate::search::planner::planner`].
    Grid(Algorithm),
    /// A continuous planner, run through [`crate::continuous::plan`].
    Continuous(ContinuousAlgo),
}

impl PlannerChoice {
    /// Every planner, in the order `--help` lists them.
    pub const ALL: [PlannerChoice; 10] = [
        PlannerChoice::Astar,
        PlannerChoice::Cbs,
        PlannerChoice::Eecbs,
        PlannerChoice::CbsStaged,
        PlannerChoice::Prioritised,
        PlannerChoice::Rrt,
        PlannerChoice::RrtStar,
        PlannerChoice::CbsRrt,
        PlannerChoice::CbsRrtStar,
        PlannerChoice::Hybrid,
    ];

    /// The family and the family's own value for this planner.
    pub fn family(self) -> Family {
        match self {
            PlannerChoice::Astar => Family::Grid(Algorithm::Astar),
            PlannerChoice::Cbs => Family::Grid(Algorithm::Cbs),
            PlannerChoice::Eecbs => Family::Grid(Algorithm::Eecbs),
            PlannerChoice::CbsStaged => Family::Grid(Algorithm::CbsStaged),
            PlannerChoice::Prioritised => Family::Grid(Algorithm::Prioritised),
            PlannerChoice::Rrt => Family::Continuous(ContinuousAlgo::Rrt),
            PlannerChoice::RrtStar => Family::Continuous(ContinuousAlgo::RrtStar),
            PlannerChoice::CbsRrt => Family::Continuous(ContinuousAlgo::CbsRrt),
            PlannerChoice::CbsRrtStar => Family::Continuous(ContinuousAlgo::CbsRrtStar),
            PlannerChoice::Hybrid => {
                Family::Continuous(ContinuousAlgo::Hybrid(StageChoice::AStarThenRrtStar))
            }
        }
    }

    /// The name the command line, the plan's statistics and the page use: the family's own.
    pub fn name(self) -> &'static str {
        match self.family() {
            Family::Grid(algorithm) => algorithm.name(),
            Family::Continuous(algo) => algo.name(),
        }
    }

    /// The planner with this name.
    pub fn from_name(name: &str) -> Option<PlannerChoice> {
        PlannerChoice::ALL.into_iter().find(|c| c.name() == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_is_the_familys_own_and_reads_back() {
        for choice in PlannerChoice::ALL {
            assert_eq!(PlannerChoice::from_name(choice.name()), Some(choice));
            match choice.family() {
                Family::Grid(a) => assert_eq!(Algorithm::from_name(choice.name()), Some(a)),
                Family::Continuous(c) => {
                    assert_eq!(ContinuousAlgo::parse(choice.name()), Some(c))
                }
            }
        }
        // Every grid planner of the front door is offered.
        for a in Algorithm::ALL {
            assert!(PlannerChoice::from_name(a.name()).is_some(), "{}", a.name());
        }
    }

    /// The command line spells each value as the core names it.
    #[cfg(feature = "cli")]
    #[test]
    fn clap_values_are_the_core_names() {
        use clap::ValueEnum;
        for choice in PlannerChoice::ALL {
            let value = choice
                .to_possible_value()
                .expect("every planner is offered");
            assert_eq!(value.get_name(), choice.name());
        }
        assert_eq!(PlannerChoice::value_variants(), &PlannerChoice::ALL);
    }
}
