//! "Speed in this browser": times optimal CBS (every improvement on, as `planlab plan --algo
//! cbs`) on one instance of the benchmark set — 32 × 32 with 20 % walls and 40 robots,
//! `map_32by32_obst204_agents40_ex15.yaml`, compiled in — through the same front door the
//! planner panel uses, in frame-sized slices so the page keeps drawing. The time shown is the
//! sum of the slices (planning only, not the frames between), so it compares with what
//! `planlab bench --filter agents40_ex15` prints natively; the nodes expanded must be the
//! native run's exactly (the e2e test checks both, docs/planners.md has the figures).

use crate::browser::now_ms;
use crate::frame_budget::{run_slice, Flow, FRAME_BUDGET_MS};
use crate::frame_loop::FrameLoop;
use planlab::io::read_scenario;
use planlab::search::cbs::CbsOptions;
use planlab::search::outcome::Outcome;
use planlab::search::planner::{planner, Algorithm, PlannerOptions};
use planlab::stepper::{Step, Stepper};
use yew::prelude::*;

/// The instance timed, as the benchmark set has it.
const INSTANCE: &str = include_str!(
    "../../../tests/fixtures/benchmark/32x32_obst204/map_32by32_obst204_agents40_ex15.yaml"
);
const INSTANCE_NAME: &str = "32x32_obst204 / agents40_ex15";

/// A timing in progress or done.
#[derive(Clone, PartialEq)]
enum Timing {
    /// Steps taken (CBS nodes, the root included) and planning time so far.
    Running {
        steps: u64,
        ms: f64,
    },
    Done {
        nodes: u64,
        ms: f64,
        sum_of_costs: u64,
    },
    Failed(String),
}

/// The search being timed, with the steps and the planning time so far.
struct Job {
    search: planlab::search::planner::Planner,
    steps: u64,
    ms: f64,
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
                    let (steps, ms) = (j.steps, j.ms);
                    timing.set(Some(match finished {
                        None => Timing::Running { steps, ms },
                        Some(Outcome::Solved(solution)) => Timing::Done {
                            nodes: solution.statistics.high_level_expanded,
                            ms,
                            sum_of_costs: solution.statistics.sum_of_costs,
                        },
                        Some(other) => Timing::Failed(other.describe()),
                    }));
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
            // As `planlab bench --algo cbs` runs it, so the node counts can be compared.
            let options = PlannerOptions {
                cbs: CbsOptions::all_improvements(),
                ..PlannerOptions::default()
            };
            match planner(&scenario, Algorithm::Cbs, options) {
                Ok(search) => {
                    *job.borrow_mut() = Some(Job {
                        search,
                        steps: 0,
                        ms: 0.0,
                    });
                    timing.set(Some(Timing::Running { steps: 0, ms: 0.0 }));
                }
                Err(problems) => {
                    let text: Vec<String> = problems.iter().map(ToString::to_string).collect();
                    timing.set(Some(Timing::Failed(text.join("; "))));
                }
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
            <p class="note">{ format!("Optimal CBS (every improvement) on {INSTANCE_NAME}: 32 × 32, 40 robots; \
                                      compare with planlab bench natively (docs/planners.md).") }</p>
            { match &*timing {
                None => html! {},
                Some(Timing::Running { steps, ms }) => html! {
                    <p class="progress" role="status">{ format!("running: {steps} steps, {ms:.0} ms so far") }</p>
                },
                Some(Timing::Done { nodes, ms, sum_of_costs }) => html! {
                    <p class="speed-result" data-ms={format!("{ms:.1}")} data-nodes={nodes.to_string()}
                       data-sum-of-costs={sum_of_costs.to_string()}>
                        { format!("{nodes} nodes expanded, sum of costs {sum_of_costs}, {ms:.0} ms in this browser") }
                    </p>
                },
                Some(Timing::Failed(why)) => html! { <p class="outcome bad">{ why }</p> },
            } }
        </section>
    }
}
