//! The fix: the smallest holds (a start delay, or a pause at a named waypoint, per robot)
//! that make the asynchronous rollout free of robot–robot collisions, found by search and
//! verified by running the rollout again.
//!
//! The search is greedy and repeats: roll out, take the first robot–robot collision, and try
//! holding either robot of it — before it starts, or at one of the last waypoints it reached
//! before the contact — for 1 s, 2 s, … until some hold makes the run have fewer robot
//! collisions with the first one later. The shortest such hold (refined to 0.1 s) is kept
//! ([`FixGoal::ShortestHolds`]), or the one after which the last robot finishes soonest
//! ([`FixGoal::EarliestFinish`]).
//! When none are left, each hold is shortened as far as the run stays collision-free. While
//! searching, robots count as touching `margin_m` before their disks meet, so the fix keeps
//! a gap a real robot's wobble will not close; the final check uses the true footprint.
//! Wall contacts are not the fix's business (holds cannot move a path off a wall).
//!
//! [`FixSearch`] runs the same search as a [`Stepper`], one new rollout per step, so the
//! page can spread it over frames and stop it. The search is deterministic, so a step
//! replays it from the start answering every rollout it ran before from its log, and stops
//! after the first rollout the log does not have: the greedy loops stay plain loops.

use crate::plan::Plan;
use crate::robot::collision::{CollisionKind, World};
use crate::robot::rollout::{
    Hold, Mode, Rollout, RolloutConfig, RolloutError, RolloutReport, Sample,
};
use crate::stepper::{Step, Stepper};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::rc::Rc;

/// What "smallest" means when several holds would do.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FixGoal {
    /// The shortest hold that removes each collision.
    ShortestHolds,
    /// Of the holds that remove each collision, the one after which the last robot reaches
    /// its goal soonest: often a longer wait for the robot that finishes first anyway.
    EarliestFinish,
}

/// The fix search's settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FixOptions {
    /// What "smallest" means when several holds would do.
    pub goal: FixGoal,
    /// Extra gap (m) kept between robots during the search.
    pub margin_m: f64,
    /// Hold lengths tried first, in this step (s).
    pub coarse_step_s: f64,
    /// Holds are refined to this (s).
    pub resolution_s: f64,
    /// Longest single hold tried (s).
    pub max_hold_s: f64,
    /// How many of the waypoints reached before a collision are tried as pause places
    /// (besides the start).
    pub waypoints_back: usize,
    /// Upper bound on rollouts for the whole search.
    pub max_rollouts: usize,
}

impl Default for FixOptions {
    fn default() -> Self {
        FixOptions {
            goal: FixGoal::ShortestHolds,
            margin_m: 0.05,
            coarse_step_s: 1.0,
            resolution_s: 0.1,
            max_hold_s: 30.0,
            waypoints_back: 3,
            max_rollouts: 3000,
        }
    }
}

/// What the fix found: the holds and the rollout that proves them.
#[derive(Clone, Debug, PartialEq)]
pub struct Fix {
    /// Holds to add (beyond any the configuration already had), one per robot and place.
    pub holds: Vec<Hold>,
    /// The asynchronous rollout with every hold, re-run with the true footprint.
    pub verified: RolloutReport,
    /// Rollouts the search ran, not counting the final verifying one.
    pub rollouts: usize,
}

/// Why the fix found no holds.
#[derive(Clone, Debug, PartialEq)]
pub enum FixError {
    /// The rollout could not be set up.
    Setup(RolloutError),
    /// No hold within the limits removed this collision.
    NotFound(String),
}

impl fmt::Display for FixError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FixError::Setup(e) => write!(f, "{e}"),
            FixError::NotFound(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for FixError {}

impl From<RolloutError> for FixError {
    fn from(e: RolloutError) -> Self {
        FixError::Setup(e)
    }
}

/// What a trial run says about robot–robot contact.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Contacts {
    count: usize,
    first_s: f64,
}

impl Contacts {
    fn of(report: &RolloutReport) -> Contacts {
        let robot = report
            .collisions
            .iter()
            .filter(|c| c.kind == CollisionKind::Robot);
        Contacts {
            count: robot.clone().count(),
            first_s: robot.map(|c| c.time_s).fold(f64::INFINITY, f64::min),
        }
    }

    fn better_than(self, other: Contacts) -> bool {
        self.count < other.count && self.first_s > other.first_s
    }
}

/// One rollout the search ran, as it asked for it.
#[derive(Debug)]
struct Trial {
    holds: Vec<Hold>,
    report: RolloutReport,
    /// Per robot, one sample per tick; only when the search asked for it.
    trace: Option<Vec<Vec<Sample>>>,
}

/// Why a pass of the search ended without an answer.
enum Halt {
    Failed(FixError),
    /// The pass ran the one new rollout it was allowed (see [`FixSearch`]).
    Paused,
}

impl From<FixError> for Halt {
    fn from(e: FixError) -> Self {
        Halt::Failed(e)
    }
}

impl From<RolloutError> for Halt {
    fn from(e: RolloutError) -> Self {
        Halt::Failed(e.into())
    }
}

struct Search<'a> {
    world: &'a World,
    plan: &'a Plan,
    /// Async, inflated footprint, no trace.
    config: RolloutConfig,
    max_rollouts: usize,
    /// Every rollout run so far, in the order the search asked for them.
    log: &'a mut Vec<Rc<Trial>>,
    /// Rollouts asked for in this pass; the first `log.len()` are answered from the log.
    asked: usize,
    /// New rollouts this pass may still run before it pauses.
    new_allowed: usize,
}

impl Search<'_> {
    fn run(&mut self, holds: &[Hold], trace: bool) -> Result<Rc<Trial>, Halt> {
        if let Some(trial) = self.log.get(self.asked) {
            // A replay asks for exactly what the first pass asked for: the search reads
            // nothing but the rollouts' answers.
            debug_assert_eq!(trial.holds, holds);
            self.asked += 1;
            return Ok(trial.clone());
        }
        if self.log.len() >= self.max_rollouts {
            return Err(FixError::NotFound(format!(
                "gave up after {} rollouts without a collision-free set of holds",
                self.log.len()
            ))
            .into());
        }
        if self.new_allowed == 0 {
            return Err(Halt::Paused);
        }
        self.new_allowed -= 1;
        let mut config = self.config.clone();
        config.holds = holds.to_vec();
        config.record_trace = trace;
        let mut rollout = Rollout::new(self.world.clone(), self.plan, config)?;
        let report = rollout.run_to_end();
        let trial = Rc::new(Trial {
            holds: holds.to_vec(),
            report,
            trace: trace.then(|| rollout.trace().to_vec()),
        });
        self.log.push(trial.clone());
        self.asked += 1;
        Ok(trial)
    }

    fn contacts(&mut self, holds: &[Hold]) -> Result<Contacts, Halt> {
        Ok(Contacts::of(&self.run(holds, false)?.report))
    }
}

fn with_hold(holds: &[Hold], extra: &Hold) -> Vec<Hold> {
    let mut out = holds.to_vec();
    match out
        .iter_mut()
        .find(|h| h.robot == extra.robot && h.waypoint == extra.waypoint)
    {
        Some(h) => h.seconds += extra.seconds,
        None => out.push(extra.clone()),
    }
    out
}

/// Finds holds that make the asynchronous rollout of `plan` free of robot–robot collisions.
/// `config` gives the robot, controller and tick; its mode is ignored (the fix is for the
/// lab's asynchronous script) and its holds are kept and built on.
pub fn find_holds(
    world: &World,
    plan: &Plan,
    config: &RolloutConfig,
    options: &FixOptions,
) -> Result<Fix, FixError> {
    match search_holds(world, plan, config, options, &mut Vec::new(), usize::MAX) {
        Ok(fix) => Ok(fix),
        Err(Halt::Failed(e)) => Err(e),
        Err(Halt::Paused) => unreachable!("a search allowed every rollout never pauses"),
    }
}

/// [`find_holds`] one rollout per step; the event is the number of rollouts run so far.
pub struct FixSearch {
    world: World,
    plan: Plan,
    config: RolloutConfig,
    options: FixOptions,
    log: Vec<Rc<Trial>>,
    outcome: Option<Result<Fix, FixError>>,
}

impl FixSearch {
    /// The search [`find_holds`] runs, not started yet.
    pub fn new(world: World, plan: Plan, config: RolloutConfig, options: FixOptions) -> Self {
        FixSearch {
            world,
            plan,
            config,
            options,
            log: Vec::new(),
            outcome: None,
        }
    }
}

impl Stepper for FixSearch {
    type Event = usize;
    type Outcome = Result<Fix, FixError>;

    fn step(&mut self) -> Step<usize, Self::Outcome> {
        if let Some(outcome) = &self.outcome {
            return Step::Finished(outcome.clone());
        }
        let pass = search_holds(
            &self.world,
            &self.plan,
            &self.config,
            &self.options,
            &mut self.log,
            1,
        );
        let outcome = match pass {
            Err(Halt::Paused) => return Step::Working(self.log.len()),
            Err(Halt::Failed(e)) => Err(e),
            Ok(fix) => Ok(fix),
        };
        self.outcome = Some(outcome.clone());
        Step::Finished(outcome)
    }
}

/// The search, answering from `log` what it ran before and running at most `new_allowed`
/// rollouts more (the final verifying rollout not counted).
fn search_holds(
    world: &World,
    plan: &Plan,
    config: &RolloutConfig,
    options: &FixOptions,
    log: &mut Vec<Rc<Trial>>,
    new_allowed: usize,
) -> Result<Fix, Halt> {
    let mut search_config = config.clone();
    search_config.mode = Mode::Async;
    search_config.detection_margin_m += options.margin_m / 2.0;
    let mut search = Search {
        world,
        plan,
        config: search_config,
        max_rollouts: options.max_rollouts,
        log,
        asked: 0,
        new_allowed,
    };
    let given = config.holds.clone();
    let mut holds = given.clone();
    loop {
        let run = search.run(&holds, true)?;
        let now = Contacts::of(&run.report);
        let trace = run.trace.as_deref().unwrap_or_default();
        let Some(first) = run
            .report
            .collisions
            .iter()
            .find(|c| c.kind == CollisionKind::Robot)
        else {
            break;
        };
        // Places to pause: the start, and the last few waypoints each robot of the pair had
        // reached before the contact.
        let mut candidates: Vec<Hold> = Vec::new();
        for &r in &first.robots {
            let heading_for = trace[r]
                .iter()
                .take_while(|s| s.time_s <= first.time_s)
                .last()
                .map_or(0, |s| s.target);
            let name = &plan.agents[r].name;
            let earliest = heading_for.saturating_sub(options.waypoints_back).max(1);
            let mut places: Vec<usize> = (earliest..heading_for).rev().collect();
            places.push(0);
            for w in places {
                candidates.push(Hold {
                    robot: name.clone(),
                    waypoint: w,
                    seconds: 0.0,
                });
            }
        }
        let chosen = match options.goal {
            FixGoal::ShortestHolds => {
                shortest_hold(&mut search, &holds, &candidates, now, options)?
            }
            FixGoal::EarliestFinish => {
                earliest_finish(&mut search, &holds, &candidates, now, options)?
            }
        };
        let Some(hold) = chosen else {
            return Err(FixError::NotFound(format!(
                "no hold of up to {} s for robot {} or {} removes their collision at {:.1} s",
                options.max_hold_s, first.who[0], first.who[1], first.time_s
            ))
            .into());
        };
        holds = with_hold(&holds, &hold);
    }
    // Shorten each hold the search added as far as the whole run stays collision-free.
    for i in given.len()..holds.len() {
        let (mut lo, mut hi) = (0.0, holds[i].seconds);
        while hi - lo > options.resolution_s {
            let mid = (lo + hi) / 2.0;
            let mut trial = holds.clone();
            trial[i].seconds = mid;
            if search.contacts(&trial)?.count == 0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        holds[i].seconds = round_up(hi, options.resolution_s);
    }
    holds.retain(|h| h.seconds > 0.0);
    // The independent check: the true footprint, the caller's configuration, async.
    let mut check = config.clone();
    check.mode = Mode::Async;
    check.holds = holds.clone();
    let verified = Rollout::new(world.clone(), plan, check)?.run_to_end();
    if Contacts::of(&verified).count > 0 {
        return Err(
            FixError::NotFound("the holds found do not survive the final check".into()).into(),
        );
    }
    let added = holds.into_iter().filter(|h| !given.contains(h)).collect();
    Ok(Fix {
        holds: added,
        verified,
        rollouts: search.log.len(),
    })
}

/// Tries every candidate at 1 s, then every one at 2 s, …: the first length that works for
/// any of them is the shortest coarse hold; then refines it.
fn shortest_hold(
    search: &mut Search,
    holds: &[Hold],
    candidates: &[Hold],
    now: Contacts,
    options: &FixOptions,
) -> Result<Option<Hold>, Halt> {
    let mut seconds = options.coarse_step_s;
    while seconds <= options.max_hold_s + 1e-9 {
        for c in candidates {
            let trial = Hold {
                seconds,
                ..c.clone()
            };
            if search.contacts(&with_hold(holds, &trial))?.better_than(now) {
                return refine(search, holds, trial, now, options).map(Some);
            }
        }
        seconds += options.coarse_step_s;
    }
    Ok(None)
}

/// For each candidate its shortest working hold; keeps the one after which the last robot
/// reaches its goal soonest (then the shorter).
fn earliest_finish(
    search: &mut Search,
    holds: &[Hold],
    candidates: &[Hold],
    now: Contacts,
    options: &FixOptions,
) -> Result<Option<Hold>, Halt> {
    let mut best: Option<(f64, Hold)> = None;
    for c in candidates {
        let mut seconds = options.coarse_step_s;
        while seconds <= options.max_hold_s + 1e-9 {
            let trial = Hold {
                seconds,
                ..c.clone()
            };
            if search.contacts(&with_hold(holds, &trial))?.better_than(now) {
                let hold = refine(search, holds, trial, now, options)?;
                let run = search.run(&with_hold(holds, &hold), false)?;
                let finish = run.report.score.finish_time_s.unwrap_or(f64::INFINITY);
                let better = best.as_ref().is_none_or(|(f, b)| {
                    finish < f - 1e-9 || (finish <= f + 1e-9 && hold.seconds < b.seconds)
                });
                if better {
                    best = Some((finish, hold));
                }
                break;
            }
            seconds += options.coarse_step_s;
        }
    }
    Ok(best.map(|(_, h)| h))
}

/// Bisects between the last coarse length that failed and the one that worked.
fn refine(
    search: &mut Search,
    holds: &[Hold],
    mut hold: Hold,
    now: Contacts,
    options: &FixOptions,
) -> Result<Hold, Halt> {
    let (mut lo, mut hi) = (
        (hold.seconds - options.coarse_step_s).max(0.0),
        hold.seconds,
    );
    while hi - lo > options.resolution_s {
        let mid = (lo + hi) / 2.0;
        let trial = Hold {
            seconds: mid,
            ..hold.clone()
        };
        if search.contacts(&with_hold(holds, &trial))?.better_than(now) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hold.seconds = round_up(hi, options.resolution_s);
    Ok(hold)
}

/// The key under which holds are written into a `cbs_output.yaml`; the lab's scripts read
/// only `schedule` and ignore it.
pub const HOLDS_KEY: &str = "holds";

/// Holds as the YAML value written under [`HOLDS_KEY`]: a list of
/// `{robot, waypoint, seconds, advice}` (the robot's name keeps its YAML type).
pub fn holds_to_yaml(holds: &[Hold]) -> serde_yaml::Value {
    let list = holds
        .iter()
        .map(|h| {
            let mut m = serde_yaml::Mapping::new();
            let robot = serde_yaml::to_value(&h.robot).unwrap_or(serde_yaml::Value::Null);
            m.insert("robot".into(), robot);
            m.insert("waypoint".into(), (h.waypoint as u64).into());
            m.insert("seconds".into(), h.seconds.into());
            m.insert("advice".into(), h.to_string().into());
            serde_yaml::Value::Mapping(m)
        })
        .collect();
    serde_yaml::Value::Sequence(list)
}

/// The holds written into a schedule file, if it has any (other keys are ignored).
pub fn holds_from_yaml(text: &str) -> Result<Vec<Hold>, String> {
    #[derive(Deserialize)]
    struct WithHolds {
        #[serde(default)]
        holds: Vec<Hold>,
    }
    serde_yaml::from_str::<WithHolds>(text)
        .map(|w| w.holds)
        .map_err(|e| format!("{HOLDS_KEY}: {e}"))
}

/// Rounds up to a multiple of `step` (so the hold printed is never shorter than found).
fn round_up(seconds: f64, step: f64) -> f64 {
    let up = ((seconds / step) - 1e-9).ceil() * step;
    // Drop the binary noise of the multiplication (2.9000000000000004) for the files.
    (up * 1e6).round() / 1e6
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Cell, Grid};
    use crate::scenario::AgentName;

    /// A junction both robots reach at the same moment when they ignore the plan's waits.
    fn crossing() -> (World, Plan) {
        let mut g = Grid::new(5, 5).unwrap();
        for (x, y) in [
            (0, 0),
            (1, 0),
            (0, 1),
            (1, 1),
            (3, 0),
            (4, 0),
            (3, 1),
            (4, 1),
        ] {
            g.set_blocked(Cell::new(x, y), true);
            g.set_blocked(Cell::new(x, y + 3), true);
        }
        let path = |p: &[(i32, i32)]| p.iter().map(|&(x, y)| Cell::new(x, y)).collect();
        let plan = Plan::from_cell_paths(
            &[AgentName::Int(1), AgentName::Int(2)],
            &[
                path(&[(0, 2), (1, 2), (2, 2), (3, 2), (4, 2)]),
                path(&[(2, 4), (2, 4), (2, 4), (2, 3), (2, 2), (2, 1), (2, 0)]),
            ],
        );
        (World::new(g, 1.0).unwrap(), plan)
    }

    #[test]
    fn holds_remove_the_collision_and_the_rerun_confirms_it() {
        let (world, plan) = crossing();
        let before = Rollout::new(world.clone(), &plan, RolloutConfig::default())
            .unwrap()
            .run_to_end();
        assert!(before.score.robot_collisions > 0);
        let fix = find_holds(
            &world,
            &plan,
            &RolloutConfig::default(),
            &FixOptions::default(),
        )
        .unwrap();
        assert!(!fix.holds.is_empty());
        assert!(fix
            .holds
            .iter()
            .all(|h| h.seconds > 0.0 && h.seconds <= 30.0));
        // Re-checked here without the fix's own machinery: a fresh rollout with the holds.
        let again = Rollout::new(
            world,
            &plan,
            RolloutConfig {
                holds: fix.holds.clone(),
                ..RolloutConfig::default()
            },
        )
        .unwrap()
        .run_to_end();
        assert_eq!(again.score.robot_collisions, 0, "{again:?}");
        assert_eq!(again, fix.verified);
        assert!(again.robots.iter().all(|r| r.finished));
    }

    #[test]
    fn stepped_search_runs_one_rollout_per_step_and_finds_the_same_fix() {
        let (world, plan) = crossing();
        let (config, options) = (RolloutConfig::default(), FixOptions::default());
        let whole = find_holds(&world, &plan, &config, &options).unwrap();
        let mut stepped = FixSearch::new(world, plan, config, options);
        let mut steps = 0;
        let outcome = loop {
            match stepped.step() {
                Step::Working(rollouts) => {
                    steps += 1;
                    assert_eq!(rollouts, steps, "one new rollout per step");
                }
                Step::Finished(outcome) => break outcome,
            }
        };
        assert_eq!(outcome, Ok(whole.clone()));
        assert_eq!(
            whole.rollouts,
            steps + 1,
            "the last step runs the last rollout"
        );
        assert_eq!(stepped.step(), Step::Finished(Ok(whole)));
    }

    /// Two robots swapping ends of a one-cell-wide corridor: no wait helps.
    fn swap_in_a_corridor() -> (World, Plan) {
        let world = World::new(Grid::new(4, 1).unwrap(), 1.0).unwrap();
        let plan = Plan::from_cell_paths(
            &[AgentName::Int(1), AgentName::Int(2)],
            &[
                vec![Cell::new(0, 0), Cell::new(3, 0)],
                vec![Cell::new(3, 0), Cell::new(0, 0)],
            ],
        );
        (world, plan)
    }

    #[test]
    fn stepped_search_reports_the_same_failure() {
        let (world, plan) = swap_in_a_corridor();
        let options = FixOptions {
            max_rollouts: 40,
            ..FixOptions::default()
        };
        let whole = find_holds(&world, &plan, &RolloutConfig::default(), &options);
        let mut stepped = FixSearch::new(world, plan, RolloutConfig::default(), options);
        assert!(whole.is_err());
        assert_eq!(stepped.run_to_end(), whole);
    }

    #[test]
    fn nothing_to_fix_gives_no_holds() {
        let world = World::new(Grid::new(3, 1).unwrap(), 1.0).unwrap();
        let plan = Plan::from_cell_paths(
            &[AgentName::Int(1)],
            &[vec![Cell::new(0, 0), Cell::new(2, 0)]],
        );
        let fix = find_holds(
            &world,
            &plan,
            &RolloutConfig::default(),
            &FixOptions::default(),
        )
        .unwrap();
        assert!(fix.holds.is_empty());
        assert_eq!(fix.rollouts, 1);
    }

    #[test]
    fn an_unavoidable_collision_is_reported_not_hidden() {
        let (world, plan) = swap_in_a_corridor();
        let options = FixOptions {
            max_hold_s: 3.0,
            ..FixOptions::default()
        };
        let err = find_holds(&world, &plan, &RolloutConfig::default(), &options).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("no hold of up to 3 s for robot 1 or 2"),
            "{err}"
        );
    }

    #[test]
    fn holds_round_trip_through_the_schedule_file() {
        let holds = vec![Hold {
            robot: AgentName::Int(2),
            waypoint: 13,
            seconds: 3.4,
        }];
        let mut doc = serde_yaml::Mapping::new();
        doc.insert("cost".into(), 3.into());
        doc.insert(HOLDS_KEY.into(), holds_to_yaml(&holds));
        let text = serde_yaml::to_string(&doc).unwrap();
        assert!(
            text.contains("advice: 'robot 2: wait 3.4 s at waypoint 13'"),
            "{text}"
        );
        assert_eq!(holds_from_yaml(&text).unwrap(), holds);
        assert_eq!(holds_from_yaml("cost: 3\n").unwrap(), vec![]);
        assert!(holds_from_yaml("holds: [{robot: 1}]")
            .unwrap_err()
            .starts_with("holds: "));
    }
}
