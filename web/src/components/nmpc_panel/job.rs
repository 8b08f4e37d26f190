//! One NMPC run in the browser: planning with CBS first when the plan is to come from the
//! planner, then the controller's ticks, each timed with `performance.now()` around the
//! core's step, and what the views draw (a [`NmpcFrame`] per animation frame).

use crate::frame_budget::{run_slice, Flow};
use planlab::nmpc::controller::{NmpcController, NmpcReport, NmpcSettings};
use planlab::nmpc::reference::ReferenceMode;
use planlab::plan::Plan;
use planlab::robot::collision::{Collision, World};
use planlab::robot::model::{Pose, RobotModel};
use planlab::robot::preset::RobotPreset;
use planlab::scenario::Scenario;
use planlab::search::outcome::Outcome;
use planlab::search::planner::{planner, Algorithm, Planner, PlannerOptions};
use planlab::stepper::{Step, Stepper};
use std::rc::Rc;

/// CBS nodes expanded between two looks at the clock.
const CBS_STEPS_PER_CLOCK_READ: u64 = 16;
/// The sparkline shows this many most recent ticks.
pub const SPARK_TICKS: usize = 240;

/// Where a robot is and what it expects, in grid units (the plan's frame).
#[derive(Clone, Debug, PartialEq)]
pub struct RobotView {
    pub name: String,
    pub pose: Pose,
    pub predicted: Vec<(f64, f64)>,
    pub reference: Vec<(f64, f64)>,
    pub trail: Vec<(f64, f64)>,
    pub fetch_visited: usize,
    pub fetch_total: usize,
    pub finish_time_s: Option<f64>,
}

/// Per robot per control step, in ms of wall-clock time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveStats {
    pub mean_ms: f64,
    pub max_ms: f64,
    pub steps: usize,
}

impl SolveStats {
    pub fn of(times: &[f64]) -> SolveStats {
        if times.is_empty() {
            return SolveStats::default();
        }
        SolveStats {
            mean_ms: times.iter().sum::<f64>() / times.len() as f64,
            max_ms: times.iter().copied().fold(0.0, f64::max),
            steps: times.len(),
        }
    }
}

/// What the panel shows of a run at one moment.
#[derive(Clone, Debug, PartialEq)]
pub struct NmpcFrame {
    pub status: String,
    pub time_s: f64,
    pub robots: Vec<RobotView>,
    pub plan: Option<Rc<Plan>>,
    pub collisions: Vec<Collision>,
    pub recent_ms: Vec<f64>,
    pub stats: SolveStats,
    pub report: Option<NmpcReport>,
    /// The robots' body radius in cells (the chosen preset's body on its arena).
    pub radius_cells: f64,
}

enum Phase {
    Planning(Box<Planner>),
    /// The controller stays after the run ended (with its report), so its last state is drawn.
    Running(Box<NmpcController>, Option<NmpcReport>),
    Failed(String),
}

pub struct NmpcJob {
    scenario: Rc<Scenario>,
    settings: NmpcSettings,
    plan: Option<Rc<Plan>>,
    phase: Phase,
    trails: Vec<Vec<(f64, f64)>>,
    solve_ms: Vec<f64>,
    cell_size_m: f64,
    /// The robots' body and limits, from the chosen preset.
    robot: RobotModel,
}

impl NmpcJob {
    /// A run following `plan`, or (plan reference without a plan) a CBS plan made first, with
    /// the robot, its limits and the arena's cell size of `preset` (as `planlab nmpc --preset`).
    pub fn new(
        scenario: Rc<Scenario>,
        plan: Option<Rc<Plan>>,
        settings: NmpcSettings,
        preset: RobotPreset,
    ) -> NmpcJob {
        let parameters = preset.parameters();
        let (cell_size_m, robot) = (parameters.cell_size_m, parameters.robot);
        let phase = match (&plan, settings.reference) {
            (None, ReferenceMode::Plan) => {
                match planner(&scenario, Algorithm::Cbs, PlannerOptions::default()) {
                    Ok(cbs) => Phase::Planning(Box::new(cbs)),
                    Err(problems) => Phase::Failed(format!(
                        "planning with CBS: {}",
                        problems
                            .first()
                            .map(ToString::to_string)
                            .unwrap_or_default()
                    )),
                }
            }
            _ => start(&scenario, plan.as_deref(), settings, cell_size_m, robot),
        };
        NmpcJob {
            scenario,
            settings,
            plan,
            phase,
            trails: Vec::new(),
            solve_ms: Vec::new(),
            cell_size_m,
            robot,
        }
    }

    /// Works until `max_ticks` control ticks are done, the run ends or `budget_ms` of
    /// `now()` time is spent. Returns whether the run is over.
    pub fn work(&mut self, max_ticks: usize, budget_ms: f64, now: &dyn Fn() -> f64) -> bool {
        let mut ticks = 0;
        run_slice(u64::MAX, budget_ms, &mut || now(), || {
            match &mut self.phase {
                Phase::Planning(cbs) => {
                    match cbs.run_steps(CBS_STEPS_PER_CLOCK_READ) {
                        Some(Outcome::Solved(solution)) => {
                            let plan = Rc::new(solution.plan);
                            self.phase = start(
                                &self.scenario,
                                Some(&plan),
                                self.settings,
                                self.cell_size_m,
                                self.robot,
                            );
                            self.plan = Some(plan);
                        }
                        Some(other) => {
                            self.phase =
                                Phase::Failed(format!("planning with CBS: {}", other.describe()))
                        }
                        None => {}
                    }
                    Flow::More
                }
                Phase::Running(_, Some(_)) | Phase::Failed(_) => Flow::Stop,
                Phase::Running(controller, report) => {
                    if ticks >= max_ticks {
                        return Flow::Stop;
                    }
                    let robots = controller.robots().len().max(1) as f64;
                    let t0 = now();
                    let step = controller.step();
                    self.solve_ms.push((now() - t0) / robots);
                    ticks += 1;
                    let scale = 1.0 / self.cell_size_m;
                    self.trails.resize(controller.robots().len(), Vec::new());
                    for (trail, r) in self.trails.iter_mut().zip(controller.robots()) {
                        trail.push((r.pose().x * scale, r.pose().y * scale));
                    }
                    if let Step::Finished(done) = step {
                        *report = Some(done);
                    }
                    Flow::More
                }
            }
        });
        self.is_over()
    }

    pub fn is_over(&self) -> bool {
        matches!(self.phase, Phase::Running(_, Some(_)) | Phase::Failed(_))
    }

    pub fn stats(&self) -> SolveStats {
        SolveStats::of(&self.solve_ms)
    }

    pub fn failure(&self) -> Option<&str> {
        match &self.phase {
            Phase::Failed(e) => Some(e),
            _ => None,
        }
    }

    pub fn frame(&self) -> NmpcFrame {
        let recent = &self.solve_ms[self.solve_ms.len().saturating_sub(SPARK_TICKS)..];
        let mut frame = NmpcFrame {
            status: String::new(),
            time_s: 0.0,
            robots: Vec::new(),
            plan: self.plan.clone(),
            collisions: Vec::new(),
            recent_ms: recent.to_vec(),
            stats: self.stats(),
            report: None,
            radius_cells: self.robot.radius_m / self.cell_size_m,
        };
        match &self.phase {
            Phase::Planning(cbs) => {
                frame.status = format!("planning with CBS … {} nodes", cbs.tree_len())
            }
            Phase::Failed(e) => frame.status = e.clone(),
            Phase::Running(controller, report) => {
                let scale = 1.0 / self.cell_size_m;
                frame.status = if report.is_some() { "done" } else { "running" }.into();
                frame.report = report.clone();
                frame.time_s = controller.time_s();
                frame.collisions = controller.collisions().to_vec();
                frame.robots = controller
                    .robots()
                    .iter()
                    .enumerate()
                    .map(|(i, r)| RobotView {
                        name: r.name().to_string(),
                        pose: r.pose(),
                        predicted: r
                            .predicted()
                            .iter()
                            .map(|p| (p.x * scale, p.y * scale))
                            .collect(),
                        reference: r
                            .reference()
                            .iter()
                            .map(|p| (p.x * scale, p.y * scale))
                            .collect(),
                        trail: self.trails.get(i).cloned().unwrap_or_default(),
                        fetch_visited: r.fetch_visited(),
                        fetch_total: r.fetch_total(),
                        finish_time_s: r.finish_time_s(),
                    })
                    .collect();
            }
        }
        frame
    }
}

fn start(
    scenario: &Scenario,
    plan: Option<&Plan>,
    settings: NmpcSettings,
    cell_size_m: f64,
    robot: RobotModel,
) -> Phase {
    let world = match World::new(scenario.grid.clone(), cell_size_m) {
        Ok(w) => w,
        Err(e) => return Phase::Failed(e),
    };
    let plan = plan.filter(|_| settings.reference == ReferenceMode::Plan);
    match NmpcController::new(scenario, world, plan, robot, settings) {
        Ok(c) => Phase::Running(Box::new(c), None),
        Err(e) => Phase::Failed(format!("NMPC: {e}")),
    }
}
