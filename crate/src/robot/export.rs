//! The real-arena files, as `planlab export-real` writes them and the playground offers them
//! for download: the whole plan through the arena's perspective transform (with the holds
//! under their extra key), and one file per stage. Kept here so the CLI and the browser
//! produce byte-identical files.

use crate::io;
use crate::plan::Plan;
use crate::robot::arena::Arena;
use crate::robot::fix;
use crate::robot::rollout::Hold;
use crate::scenario::Scenario;

/// The files' texts; `stages[k]` is stage k + 1 (`<stem>_fetch_<k+1>.yaml`).
#[derive(Clone, Debug, PartialEq)]
pub struct RealArenaFiles {
    pub whole: String,
    pub stages: Vec<String>,
}

/// The stages to write: the given files when the plan came as several, else the plan cut at
/// the scenario's fetch points (none when there is no scenario or it has no fetch points).
pub fn stages_of(
    scenario: Option<&Scenario>,
    given: &[Plan],
    joined: &Plan,
) -> Result<Vec<Plan>, String> {
    if given.len() > 1 {
        return Ok(given.to_vec());
    }
    match scenario {
        Some(s) if s.agents.iter().any(|a| !a.fetch.is_empty()) => {
            io::split_stages(s, joined).map_err(|e| e.to_string())
        }
        _ => Ok(Vec::new()),
    }
}

pub fn real_arena_files(
    arena: &Arena,
    joined: &Plan,
    stages: &[Plan],
    holds: &[Hold],
) -> RealArenaFiles {
    let extra: Vec<(&str, serde_yaml::Value)> = if holds.is_empty() {
        Vec::new()
    } else {
        vec![(fix::HOLDS_KEY, fix::holds_to_yaml(holds))]
    };
    RealArenaFiles {
        whole: io::write_plan(&arena.plan_to_real(joined), &extra),
        stages: stages
            .iter()
            .map(|s| io::write_plan(&arena.plan_to_real(s), &[]))
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::arena::LAB_SIM_CORNERS;

    const PLAN: &str = "schedule:\n  1:\n  - {t: 0, x: 0, y: 0}\n  - {t: 1, x: 1, y: 0}\n";

    #[test]
    fn identity_arena_keeps_the_waypoints_and_writes_the_holds() {
        let arena = Arena::new(LAB_SIM_CORNERS, LAB_SIM_CORNERS).unwrap();
        let plan = io::read_plan(PLAN).unwrap();
        let holds = vec![Hold {
            robot: plan.agents[0].name.clone(),
            waypoint: 1,
            seconds: 2.5,
        }];
        let files = real_arena_files(&arena, &plan, std::slice::from_ref(&plan), &holds);
        let back = io::read_plan(&files.whole).unwrap();
        assert_eq!(back.agents[0].waypoints[1].x, 1.0);
        assert_eq!(fix::holds_from_yaml(&files.whole).unwrap(), holds);
        assert_eq!(files.stages.len(), 1);
        assert!(fix::holds_from_yaml(&files.stages[0]).unwrap().is_empty());
    }

    #[test]
    fn several_given_plans_are_the_stages_and_one_without_fetch_points_has_none() {
        let plan = io::read_plan(PLAN).unwrap();
        let two = [plan.clone(), plan.clone()];
        assert_eq!(stages_of(None, &two, &plan).unwrap().len(), 2);
        assert!(stages_of(None, &two[..1], &plan).unwrap().is_empty());
    }
}
