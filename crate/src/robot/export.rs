//! The real-arena files, as `planlab export-real` writes them and the playground offers them
//! for download: the whole plan through the arena's perspective transform (with the holds
//! under their extra key), and one file per stage. Kept here so the CLI and the browser
//! produce byte-identical files.

use crate::io;
use crate::plan::Plan;
use crate::robot::arena::{Arena, LAB_SIM_CORNERS};
use crate::robot::collision::Point;
use crate::robot::fix;
use crate::robot::rollout::Hold;
use crate::scenario::{AgentName, Scenario};

/// How the per-stage files are named.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StageNames {
    /// `<stem>_fetch_1.yaml`, `<stem>_fetch_2.yaml`, … (planlab's default; the course's
    /// PyBullet scripts are pointed at them by hand).
    Planlab,
    /// The two names the student's ROS main() opens: `cbs_output_1_fetch.yaml` (stage 1)
    /// and `cbs_output_rrt_2.yaml` (stage 2), whatever the output's stem.
    LabRos,
}

impl StageNames {
    /// Every naming scheme, in the order the CLI's help and the page list them.
    pub const ALL: [StageNames; 2] = [StageNames::Planlab, StageNames::LabRos];

    /// The scheme's name as the CLI (`--stage-names`) and the page spell it.
    pub fn name(self) -> &'static str {
        match self {
            StageNames::Planlab => "planlab",
            StageNames::LabRos => "lab-ros",
        }
    }

    /// A one-line description of the file names the scheme makes, for help texts.
    pub fn help(self) -> &'static str {
        match self {
            StageNames::Planlab => "<stem>_fetch_1.yaml, <stem>_fetch_2.yaml, …",
            StageNames::LabRos => {
                "cbs_output_1_fetch.yaml and cbs_output_rrt_2.yaml, the files the student's \
                 ROS script (goal_pose_solution_multi.py) opens"
            }
        }
    }

    /// The scheme called `name`, or `None` if there is none.
    pub fn from_name(name: &str) -> Option<StageNames> {
        StageNames::ALL.into_iter().find(|n| n.name() == name)
    }

    /// The file name of stage `k` (from 1) of `count`, beside an output whose file stem is
    /// `stem`.
    pub fn file_name(self, stem: &str, k: usize, count: usize) -> Result<String, String> {
        match self {
            StageNames::Planlab => Ok(format!("{stem}_fetch_{k}.yaml")),
            StageNames::LabRos if count == 2 => Ok(if k == 1 {
                "cbs_output_1_fetch.yaml".to_owned()
            } else {
                "cbs_output_rrt_2.yaml".to_owned()
            }),
            StageNames::LabRos => Err(format!(
                "the lab's ROS script reads exactly two stage files; this plan has {count} stage(s)"
            )),
        }
    }
}

/// Where the corner markers sit in simulation coordinates (TL, TR, BR, BL).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CornerPreset {
    /// The course's Week_08 script: (0, 10), (10, 10), (10, 0), (0, 0).
    Course,
    /// The student's ROS scripts: (−1, 10), (10, 10), (10, −1), (−1, −1).
    Student,
}

impl CornerPreset {
    /// Every corner preset, in the order the CLI's help and the page list them.
    pub const ALL: [CornerPreset; 2] = [CornerPreset::Course, CornerPreset::Student];

    /// The preset's name as the CLI and the page spell it.
    pub fn name(self) -> &'static str {
        match self {
            CornerPreset::Course => "course",
            CornerPreset::Student => "student",
        }
    }

    /// The preset called `name`, or `None` if there is none.
    pub fn from_name(name: &str) -> Option<CornerPreset> {
        CornerPreset::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The four markers' positions in simulation coordinates, in the order TL, TR, BR,
    /// BL.
    pub fn sim_corners(self) -> [Point; 4] {
        match self {
            CornerPreset::Course => [(0.0, 10.0), (10.0, 10.0), (10.0, 0.0), (0.0, 0.0)],
            CornerPreset::Student => LAB_SIM_CORNERS,
        }
    }
}

/// The plan with its robots in name order, as the course's scripts write it (PyYAML's
/// `safe_dump` sorts mapping keys: numbers by value, then text) — the ROS script assigns
/// robots by file order.
pub fn sorted_by_name(plan: &Plan) -> Plan {
    let mut sorted = plan.clone();
    sorted.agents.sort_by(|a, b| match (&a.name, &b.name) {
        (AgentName::Int(x), AgentName::Int(y)) => x.cmp(y),
        (AgentName::Int(_), AgentName::Str(_)) => std::cmp::Ordering::Less,
        (AgentName::Str(_), AgentName::Int(_)) => std::cmp::Ordering::Greater,
        (AgentName::Str(x), AgentName::Str(y)) => x.cmp(y),
    });
    sorted
}

/// The files' texts; `stages[k]` is stage k + 1 (`<stem>_fetch_<k+1>.yaml`).
#[derive(Clone, Debug, PartialEq)]
pub struct RealArenaFiles {
    /// The whole plan in the arena's frame, with the holds under their extra key
    /// (`cbs_output.yaml`'s format).
    pub whole: String,
    /// One plan file per stage, in the arena's frame, without holds; empty when there are no
    /// stages to write (see [`stages_of`]).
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

/// The texts of the real-arena files: `joined` (with `holds`) and each of `stages` taken through
/// `arena`'s perspective transform into camera metres.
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
    fn stage_names_and_corner_presets() {
        assert_eq!(
            StageNames::Planlab.file_name("out", 2, 2).unwrap(),
            "out_fetch_2.yaml"
        );
        assert_eq!(
            StageNames::LabRos.file_name("out", 1, 2).unwrap(),
            "cbs_output_1_fetch.yaml"
        );
        assert_eq!(
            StageNames::LabRos.file_name("out", 2, 2).unwrap(),
            "cbs_output_rrt_2.yaml"
        );
        assert!(StageNames::LabRos.file_name("out", 1, 3).is_err());
        assert_eq!(CornerPreset::Student.sim_corners(), LAB_SIM_CORNERS);
        assert_eq!(CornerPreset::Course.sim_corners()[3], (0.0, 0.0));
        for n in StageNames::ALL {
            assert_eq!(StageNames::from_name(n.name()), Some(n));
        }
    }

    #[test]
    fn robots_sort_by_name_numbers_first() {
        let text = "schedule:\n  b:\n  - {t: 0, x: 0, y: 0}\n  10:\n  - {t: 0, x: 1, y: 0}\n  2:\n  - {t: 0, x: 2, y: 0}\n";
        let plan = io::read_plan(text).unwrap();
        let names: Vec<String> = sorted_by_name(&plan)
            .agents
            .iter()
            .map(|a| a.name.to_string())
            .collect();
        assert_eq!(names, ["2", "10", "b"]);
    }

    #[test]
    fn several_given_plans_are_the_stages_and_one_without_fetch_points_has_none() {
        let plan = io::read_plan(PLAN).unwrap();
        let two = [plan.clone(), plan.clone()];
        assert_eq!(stages_of(None, &two, &plan).unwrap().len(), 2);
        assert!(stages_of(None, &two[..1], &plan).unwrap().is_empty());
    }
}
