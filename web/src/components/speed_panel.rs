//! "Speed in this browser": times optimal CBS (every improvement on, as `planlab plan --algo
//! cbs`) on one instance of the benchmark set — 32 × 32 with 20 % walls and 40 robots,
//! `map_32by32_obst204_agents40_ex10.yaml`, compiled in — through the same front door the
//! planner panel uses, in frame-sized slices so the page keeps drawing. It runs the instance
//! [`RUNS`] times back to back and shows each run and the fastest: the first also pays for
//! the browser's warm-up of the code (it was the slowest by 3–32 % in docs/planners.md's
//! session 8), as criterion warms up before it times. A run's time is the sum of its slices
//! (planning only, not the frames between), so it compares with what `planlab bench --filter
//! agents40_ex10` prints natively; the nodes expanded must be the native run's exactly (the
//! e2e test checks both, docs/planners.md has the figures).

use crate::browser::now_ms;
use crate::frame_budget::{run_slice, Flow, FRAME_BUDGET_MS};
use crate::frame_loop::FrameLoop;
use planlab::io::read_scenario;
use planlab::scenario::Scenario;
use planlab::search::cbs::CbsOptions;
use planlab::search::outcome::Outcome;
use planlab::search::planner::{planner, Algorithm, PlannerOptions};
use planlab::stepper::{Step, Stepper};
use yew::prelude::*;

/// The instance timed, as the benchmark set has it.
const INSTANCE: &str = include_str!(
    "../../../tests/fixtures/benchmark/32x32_obst204/map_32by32_obst204_agents40_ex10.yaml"
);
const INSTANCE_NAME: &str = "32x32_obst204 / agents40_ex10";

/// Runs of the instance per timing.
const RUNS: usize = 3;

/// A timing in progress or done.
#[derive(Clone, PartialEq)]
enum Timing {
    /// The run under way (1 to [`RUNS`]), its steps (CBS nodes, the root included) and its
    /// planning time so far.
    Running {
        run: usize,
        steps: u64,
        ms: f64,
    },
    /// Every run's planning time in ms, and what each found (the same every run).
    Done {
        runs: Vec<f64>,
        nodes: u64,
        sum_of_costs: u64,
    },
    Failed(String),
}

/// The run under way, with its steps and planning time so far, and the runs done.
struct Job {
    scenario: Scenario,
    search: planlab::search::planner::Planner,
    steps: u64,
    ms: f64,
    done: Vec<f64>,
}

impl Job {
    /// A fresh search of the instance, as `planlab bench --algo cbs` runs it (so the node
    /// counts can be compared); its time so far is what setting it up took (bench times
    /// that too).
    fn start(scenario: Scenario, done: Vec<f64>) -> Result<Job, String> {
        let began = now_ms();
        let options = PlannerOptions {
            cbs: CbsOptions::all_improvements(),
            ..PlannerOptions::default()
        };
        let search = planner(&scenario, Algorithm::Cbs, options).map_err(|problems| {
            let text: Vec<String> = problems.iter().map(ToString::to_string).collect();
            text.join("; ")
        })?;
        Ok(Job {
            ms: now_ms() - began,
            scenario,
            search,
            steps: 0,
            done,
        })
    }

    fn progress(&self) -> Timing {
        Timing::Running {
            run: self.done.len() + 1,
            steps: self.steps,
            ms: self.ms,
        }
    }
}

#[function_component]
pub fn SpeedPanel() -> Html {
    let timing = use_state(|| None::<Timing>);
    let job = use_mut_ref(|| None::<Job>);
    let running = matches!(*timing, Some(Timing::Running { .. }));
    // While timing, each frame gives the search one budget's slice.
    {
        let (timing, job) = (timing.clone(), job.clone());
        use_effect_with(running, move |&running| {
            let frames = running.then(|| {
                FrameLoop::start(move |_| {
                    let mut held = job.borrow_mut();
                    let Some(j) = held.as_mut() else { return };
                    let mut finished = None;
                    let slice = run_slice(u64::MAX, FRAME_BUDGET_MS, &mut now_ms, || {
                        match j.search.step() {
                            Step::Working(_) => Flow::More,
                            Step::Finished(outcome) => {
                                finished = Some(outcome);
                                Flow::Stop
                            }
                        }
                    });
                    j.steps += slice.units;
                    j.ms += slice.elapsed_ms;
                    let next = match finished {
                        None => j.progress(),
                        Some(Outcome::Solved(solution)) => {
                            j.done.push(j.ms);
                            if j.done.len() < RUNS {
                                let done = std::mem::take(&mut j.done);
                                match Job::start(j.scenario.clone(), done) {
                                    Ok(again) => {
                                        *j = again;
                                        j.progress()
                                    }
                                    Err(why) => Timing::Failed(why),
                                }
                            } else {
                                Timing::Done {
                                    runs: j.done.clone(),
                                    nodes: solution.statistics.high_level_expanded,
                                    sum_of_costs: solution.statistics.sum_of_costs,
                                }
                            }
                        }
                        Some(other) => Timing::Failed(other.describe()),
                    };
                    timing.set(Some(next));
                })
            });
            move || drop(frames)
        });
    }
    let on_time = {
        let (timing, job) = (timing.clone(), job.clone());
        Callback::from(move |_: MouseEvent| {
            let scenario = match read_scenario(INSTANCE) {
                Ok(s) => s,
                Err(e) => return timing.set(Some(Timing::Failed(e.to_string()))),
            };
            match Job::start(scenario, Vec::new()) {
                Ok(started) => {
                    timing.set(Some(started.progress()));
                    *job.borrow_mut() = Some(started);
                }
                Err(why) => timing.set(Some(Timing::Failed(why))),
            }
        })
    };
    html! {
        <section class="panel speed" aria-label="Speed in this browser">
            <div class="panel-head">
                <h2>{ "Speed in this browser" }</h2>
                <button class="small" data-cmd="time-benchmark" onclick={on_time} disabled={running}>
                    { "Time CBS on a benchmark" }</button>
            </div>
            <p class="note">{ format!("Optimal CBS (every improvement) on {INSTANCE_NAME}: 32 × 32, 40 robots, \
                                      {RUNS} runs; compare with planlab bench natively (docs/planners.md).") }</p>
            { match &*timing {
                None => html! {},
                Some(Timing::Running { run, steps, ms }) => html! {
                    <p class="progress" role="status">{ format!("run {run} of {RUNS}: {steps} steps, {ms:.0} ms so far") }</p>
                },
                Some(Timing::Done { runs, nodes, sum_of_costs }) => {
                    let fastest = runs.iter().copied().fold(f64::INFINITY, f64::min);
                    let each: Vec<String> = runs.iter().map(|ms| format!("{ms:.0}")).collect();
                    html! {
                        <p class="speed-result" data-ms={format!("{fastest:.1}")} data-first-ms={format!("{:.1}", runs[0])}
                           data-nodes={nodes.to_string()} data-sum-of-costs={sum_of_costs.to_string()}>
                            { format!("{nodes} nodes expanded, sum of costs {sum_of_costs}; {} ms in this browser \
                                       (fastest {fastest:.0} ms; the first run also warms the browser up)", each.join(", ")) }
                        </p>
                    }
                }
                Some(Timing::Failed(why)) => html! { <p class="outcome bad">{ why }</p> },
            } }
        </section>
    }
}
