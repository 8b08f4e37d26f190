//! "Speed in this browser": times optimal CBS (every improvement on, as `planlab plan --algo
//! cbs`) on one instance of the benchmark set — 32 × 32 with 20 % walls and 40 robots,
//! `map_32by32_obst204_agents40_ex10.yaml`, compiled in — in a Web Worker of its own, the
//! planner worker (`planner_worker`) that the planner panel uses, at Run pace. It runs the
//! instance [`RUNS`] times back to back (Stop ends it; the worker stays for the next timing)
//! and shows each run and the fastest: the first also pays for the browser's warm-up of the
//! code (it was the slowest by 3–32 % in docs/planners.md's session 8), as criterion warms up
//! before it times. A run's time is the session's planning time (setting the search up and
//! its slices, not the yields between them), so it compares with what `planlab bench
//! --filter agents40_ex10` prints natively; the nodes expanded must be the native run's
//! exactly (the e2e test checks both, docs/planners.md has the figures).
//!
//! Its own worker, not the page's thread (where it ran until session 9) nor the planner
//! panel's worker: between the page's frame-sized slices the browser drew, and the run came
//! out 1.3–1.7× native; a worker's slices run back to back, and the planner panel is not
//! held up meanwhile.

use crate::planner::Link;
use crate::planner_worker::connect;
use crate::session::{Finished, Pace, Request, Update};
use planlab::io::read_scenario;
use planlab::scenario::Scenario;
use planlab::search::cbs::CbsOptions;
use planlab::search::planner::{Algorithm, PlannerOptions};
use std::cell::RefCell;
use std::rc::{Rc, Weak};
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
    /// The run under way (1 to [`RUNS`]), its CBS nodes expanded and its planning time so
    /// far, as the worker last said.
    Running {
        run: u64,
        nodes: u64,
        ms: f64,
    },
    /// Stopped by the user during this run.
    Stopped {
        run: u64,
    },
    /// Every run's planning time in ms, and what each found (the same every run).
    Done {
        runs: Vec<f64>,
        nodes: u64,
        sum_of_costs: u64,
    },
    Failed(String),
}

/// The worker (spawned at the first timing, kept for the next), the run under way and the
/// runs done.
struct Bench {
    link: Link,
    scenario: Scenario,
    /// The worker's id of the run under way (or of the last one): ids are never used twice,
    /// so what the worker still says of a stopped timing is told apart.
    run: u64,
    /// Whether `run` is under way (not stopped, failed or done).
    listening: bool,
    done: Vec<f64>,
}

impl Bench {
    /// Asks the worker for the next run, a fresh search as `planlab bench --algo cbs` runs it
    /// (so the node counts can be compared).
    fn start_next(&mut self) -> Timing {
        self.run += 1;
        self.listening = true;
        let options = PlannerOptions {
            cbs: CbsOptions::all_improvements(),
            ..PlannerOptions::default()
        };
        self.link.send(Request::Start {
            run: self.run,
            scenario: self.scenario.clone(),
            algorithm: Algorithm::Cbs,
            options,
            pace: Pace::Run,
        });
        Timing::Running {
            run: self.ordinal(),
            nodes: 0,
            ms: 0.0,
        }
    }

    /// The run under way, counted from 1 within this timing.
    fn ordinal(&self) -> u64 {
        self.done.len() as u64 + 1
    }

    /// Tells the worker to forget the run under way; what it still says of it is not heard.
    fn stop(&mut self) -> Timing {
        self.link.send(Request::Reset);
        self.listening = false;
        Timing::Stopped {
            run: self.ordinal(),
        }
    }

    /// What the worker's `update` changes: the progress, or the next run, or the end.
    fn heard(&mut self, update: &Update) -> Option<Timing> {
        if !self.listening || update.run != self.run {
            return None;
        }
        Some(match &update.finished {
            None => Timing::Running {
                run: self.ordinal(),
                nodes: update.expansions,
                ms: update.elapsed_ms,
            },
            Some(Finished::Solved { statistics, .. }) => {
                self.done.push(update.elapsed_ms);
                if self.done.len() < RUNS {
                    self.start_next()
                } else {
                    self.listening = false;
                    Timing::Done {
                        runs: std::mem::take(&mut self.done),
                        nodes: statistics.high_level_expanded,
                        sum_of_costs: statistics.sum_of_costs,
                    }
                }
            }
            Some(Finished::Failed(why)) => {
                self.listening = false;
                Timing::Failed(why.clone())
            }
        })
    }
}

#[function_component]
pub fn SpeedPanel() -> Html {
    let timing = use_state(|| None::<Timing>);
    let bench = use_mut_ref(|| None::<Bench>);
    let running = matches!(*timing, Some(Timing::Running { .. }));
    let on_time = {
        let (timing, bench) = (timing.clone(), bench.clone());
        Callback::from(move |_: MouseEvent| {
            let scenario = match read_scenario(INSTANCE) {
                Ok(s) => s,
                Err(e) => return timing.set(Some(Timing::Failed(e.to_string()))),
            };
            let mut held = bench.borrow_mut();
            // The worker, and its run ids, carry on from the last timing.
            let (link, run) = match held.take() {
                Some(last) => (last.link, last.run),
                None => (spawn_worker(Rc::downgrade(&bench), timing.clone()), 0),
            };
            let fresh = held.insert(Bench {
                link,
                scenario,
                run,
                listening: false,
                done: Vec::new(),
            });
            timing.set(Some(fresh.start_next()));
        })
    };
    let on_stop = {
        let (timing, bench) = (timing.clone(), bench.clone());
        Callback::from(move |_: MouseEvent| {
            if let Some(b) = bench.borrow_mut().as_mut() {
                timing.set(Some(b.stop()));
            }
        })
    };
    html! {
        <section class="panel speed" aria-label="Speed in this browser">
            <div class="panel-head">
                <h2>{ "Speed in this browser" }</h2>
                if running {
                    <button class="small" data-cmd="stop-benchmark" onclick={on_stop}>{ "Stop" }</button>
                } else {
                    <button class="small" data-cmd="time-benchmark" onclick={on_time}>{ "Time CBS on a benchmark" }</button>
                }
            </div>
            <p class="note">{ format!("Optimal CBS (every improvement) on {INSTANCE_NAME}: 32 × 32, 40 robots, \
                                      {RUNS} runs in a worker; compare with planlab bench natively (docs/planners.md).") }</p>
            { match &*timing {
                None => html! {},
                Some(Timing::Running { run, nodes, ms }) => html! {
                    <p class="progress" role="status">{ format!("run {run} of {RUNS}: {nodes} nodes expanded, {ms:.0} ms so far") }</p>
                },
                Some(Timing::Stopped { run }) => html! {
                    <p class="progress" data-stopped="true">{ format!("Stopped during run {run} of {RUNS}.") }</p>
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

/// The panel's worker: what it says moves `bench` on and is shown through `timing`. The
/// worker holds `bench` weakly, since `bench` holds the worker.
fn spawn_worker(
    bench: Weak<RefCell<Option<Bench>>>,
    timing: UseStateHandle<Option<Timing>>,
) -> Link {
    connect(move |update: Update| {
        let Some(bench) = bench.upgrade() else { return };
        let next = bench.borrow_mut().as_mut().and_then(|b| b.heard(&update));
        if let Some(next) = next {
            timing.set(Some(next));
        }
    })
}
