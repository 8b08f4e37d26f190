//! Rollouts of the loaded plan in every mode, stepped a slice at a time within a time budget
//! (the browser calls [`RolloutBatch::work_for`] once per animation frame), and what they
//! leave for the views: each mode's report and per-tick trace.

use super::settings::{ModeChoice, RolloutSettings};
use crate::frame_budget::{run_slice, Flow};
use planlab::plan::Plan;
use planlab::robot::collision::World;
use planlab::robot::rollout::{Hold, Rollout, RolloutReport, Sample};
use planlab::scenario::Scenario;
use planlab::stepper::Stepper;
use std::rc::Rc;

/// Control ticks between two looks at the clock (a tick of two robots is microseconds).
const TICKS_PER_CLOCK_READ: u64 = 200;

/// One mode's finished rollout.
#[derive(Clone, Debug)]
pub struct ModeRun {
    pub mode: ModeChoice,
    pub report: RolloutReport,
    /// Per robot, one sample per tick.
    pub trace: Vec<Vec<Sample>>,
    pub dt: f64,
    /// Wall-clock milliseconds the browser spent stepping it.
    pub compute_ms: f64,
}

impl ModeRun {
    /// The sample of robot `robot` at simulated time `t` (the last one once it stopped).
    pub fn sample_at(&self, robot: usize, t: f64) -> Option<&Sample> {
        let samples = self.trace.get(robot)?;
        let k = ((t / self.dt).floor().max(0.0) as usize).min(samples.len().checked_sub(1)?);
        samples.get(k)
    }
}

/// The finished runs of one batch; compared by batch number, so views can cheaply tell
/// whether they are looking at the same results.
#[derive(Debug)]
pub struct RunSet {
    pub id: u64,
    pub runs: Vec<ModeRun>,
    /// Where the robots drove: the views map the trace's metres back to cells through it.
    pub world: World,
    pub radius_m: f64,
}

impl PartialEq for RunSet {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}

impl RunSet {
    pub fn run(&self, mode: ModeChoice) -> Option<&ModeRun> {
        self.runs.iter().find(|r| r.mode == mode)
    }
}

/// The world the robots drive in: the scenario's walls at the chosen cell size, or mapped
/// onto the real arena through its markers.
pub fn world(scenario: &Scenario, settings: &RolloutSettings) -> Result<World, String> {
    match &settings.arena {
        Some(arena) => Ok(World::on_arena(scenario.grid.clone(), arena.clone())),
        None => World::new(scenario.grid.clone(), settings.cell_size_m),
    }
}

pub struct RolloutBatch {
    id: u64,
    todo: Vec<(ModeChoice, Rollout)>,
    done: Vec<ModeRun>,
    spent_ms: f64,
    world: World,
    radius_m: f64,
}

impl RolloutBatch {
    /// Sets up one rollout per mode; the error names the mode and what is wrong.
    pub fn new(
        id: u64,
        scenario: &Scenario,
        plan: &Plan,
        settings: &RolloutSettings,
        holds: &[Hold],
    ) -> Result<RolloutBatch, String> {
        let world = world(scenario, settings)?;
        let mut todo = Vec::new();
        for mode in ModeChoice::ALL {
            let config = settings.config(mode, holds);
            let rollout = Rollout::new(world.clone(), plan, config)
                .map_err(|e| format!("{} rollout: {e}", mode.name()))?;
            todo.push((mode, rollout));
        }
        todo.reverse();
        Ok(RolloutBatch {
            id,
            todo,
            done: Vec::new(),
            spent_ms: 0.0,
            world,
            radius_m: settings.config(ModeChoice::Async, holds).robot.radius_m,
        })
    }

    /// Steps until every mode is done (returns the results) or `budget_ms` of `now()` time
    /// is spent.
    pub fn work_for(&mut self, budget_ms: f64, now: &dyn Fn() -> f64) -> Option<Rc<RunSet>> {
        run_slice(u64::MAX, budget_ms, &mut || now(), || {
            let Some((mode, rollout)) = self.todo.last_mut() else {
                return Flow::Stop;
            };
            let t0 = now();
            let finished = rollout.run_steps(TICKS_PER_CLOCK_READ);
            self.spent_ms += now() - t0;
            if let Some(report) = finished {
                self.done.push(ModeRun {
                    mode: *mode,
                    report,
                    trace: rollout.trace().to_vec(),
                    dt: rollout.config().dt,
                    compute_ms: self.spent_ms,
                });
                self.spent_ms = 0.0;
                self.todo.pop();
            }
            if self.todo.is_empty() {
                Flow::Stop
            } else {
                Flow::More
            }
        });
        self.todo.is_empty().then(|| {
            Rc::new(RunSet {
                id: self.id,
                runs: std::mem::take(&mut self.done),
                world: self.world.clone(),
                radius_m: self.radius_m,
            })
        })
    }

    /// How far the batch is, for the progress line: modes done and the current one's time.
    pub fn progress(&self) -> String {
        match self.todo.last() {
            Some((mode, rollout)) => format!(
                "rolling out {} … {:.0} s simulated",
                mode.name(),
                rollout.time_s()
            ),
            None => "done".into(),
        }
    }
}
