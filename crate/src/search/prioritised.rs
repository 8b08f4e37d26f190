//! Prioritised planning, the fast suboptimal mode: robots are planned one at a time by
//! space-time A*, each avoiding the robots planned before it (their cells, their moves and
//! their goals once they park). If a robot finds no path, the search starts over with the
//! robots in another order, drawn from a seeded generator, so the same input gives the same
//! plan. Not optimal and not complete, but it handles a hundred robots in moments.

use super::constraints::Constraint;
use super::distance::SearchInstance;
use super::outcome::{Outcome, Solution, Statistics};
use super::space_time_astar::SpaceTimeSearch;
use crate::grid::Cell;
use crate::stepper::{Step, Stepper};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::rc::Rc;

/// How prioritised planning retries when a robot finds no path.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct PrioritisedOptions {
    /// How many other orders to try after the first fails.
    pub max_restarts: u32,
    /// Seed for the orders tried after the first (robots in scenario order).
    pub seed: u64,
}

impl Default for PrioritisedOptions {
    fn default() -> Self {
        PrioritisedOptions {
            max_restarts: 200,
            seed: 1,
        }
    }
}

/// One step of prioritised planning, for the views.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PrioritisedEvent {
    /// Robot `agent` (scenario index) planned, with this path, as number `rank` in the order.
    Planned {
        /// The robot, as an index in the scenario's robot list (0-based).
        agent: usize,
        /// Its place in the current order, from 0.
        rank: usize,
        /// Its path, one cell per time step, ending where it stays.
        path: Vec<Cell>,
    },
    /// Robot `agent` found no path around the ones before it: trying order number `attempt`.
    Restart {
        /// The robot that was stuck (scenario index, 0-based).
        agent: usize,
        /// The number of the order now tried (the first order is 0).
        attempt: u32,
    },
}

/// Prioritised planning as a stepper: one step plans one robot (or starts a new order).
pub struct Prioritised {
    instance: Rc<SearchInstance>,
    options: PrioritisedOptions,
    rng: ChaCha8Rng,
    order: Vec<usize>,
    attempt: u32,
    /// Paths so far, by scenario index.
    paths: Vec<Option<Vec<u32>>>,
    /// Bans from the robots planned so far.
    constraints: Vec<Constraint>,
    low: SpaceTimeSearch,
    statistics: Statistics,
    outcome: Option<Outcome>,
}

impl Prioritised {
    /// A run over `instance` with the robots first in the scenario's order.
    pub fn new(instance: Rc<SearchInstance>, options: PrioritisedOptions) -> Self {
        let n = instance.tasks.len();
        Prioritised {
            instance,
            options,
            rng: ChaCha8Rng::seed_from_u64(options.seed),
            order: (0..n).collect(),
            attempt: 0,
            paths: vec![None; n],
            constraints: Vec::new(),
            low: SpaceTimeSearch::default(),
            statistics: Statistics::default(),
            outcome: None,
        }
    }

    fn planned(&self) -> usize {
        self.paths.iter().filter(|p| p.is_some()).count()
    }

    /// Bans every later robot from where `path` goes: its cells, the reverse of its moves,
    /// and its goal from its arrival on.
    fn reserve(&mut self, path: &[u32]) {
        let last = path.len() - 1;
        for t in 0..last {
            self.constraints.push(Constraint::Vertex {
                cell: path[t],
                t: t as u32,
            });
            self.constraints.push(Constraint::Edge {
                from: path[t + 1],
                to: path[t],
                t: t as u32 + 1,
            });
        }
        self.constraints.push(Constraint::From {
            cell: path[last],
            t: last as u32,
        });
    }
}

impl Stepper for Prioritised {
    type Event = PrioritisedEvent;
    type Outcome = Outcome;

    fn step(&mut self) -> Step<PrioritisedEvent, Outcome> {
        if let Some(o) = &self.outcome {
            return Step::Finished(o.clone());
        }
        let rank = self.planned();
        if rank == self.order.len() {
            let paths: Vec<Vec<u32>> = self
                .paths
                .iter()
                .map(|p| p.clone().expect("all planned"))
                .collect();
            let outcome = Outcome::Solved(Solution::new(
                &self.instance,
                &paths,
                self.statistics.clone(),
            ));
            self.outcome = Some(outcome.clone());
            return Step::Finished(outcome);
        }
        let agent = self.order[rank];
        let inst = Rc::clone(&self.instance);
        let found = self.low.plan(
            &inst.grid,
            &inst.tasks[agent],
            &self.constraints,
            std::iter::empty(),
        );
        self.statistics.low_level_expanded += self.low.expanded();
        self.statistics.high_level_expanded += 1;
        let found = match found {
            Ok(found) => found,
            Err(too_big) => {
                let outcome = Outcome::BudgetExhausted {
                    message: format!("planning robot {}: {too_big}", inst.names[agent]),
                    lower_bound: inst.lower_bound(),
                };
                self.outcome = Some(outcome.clone());
                return Step::Finished(outcome);
            }
        };
        match found {
            Some(path) => {
                self.reserve(&path);
                let cells = inst.cells(&path);
                self.paths[agent] = Some(path);
                Step::Working(PrioritisedEvent::Planned {
                    agent,
                    rank,
                    path: cells,
                })
            }
            None if self.attempt < self.options.max_restarts => {
                self.attempt += 1;
                // The robot that failed goes first next time; the rest are shuffled.
                self.order.retain(|&a| a != agent);
                self.order.shuffle(&mut self.rng);
                self.order.insert(0, agent);
                self.paths.iter_mut().for_each(|p| *p = None);
                self.constraints.clear();
                Step::Working(PrioritisedEvent::Restart {
                    agent,
                    attempt: self.attempt,
                })
            }
            None => {
                let tries = self.attempt + 1;
                let outcome = Outcome::BudgetExhausted {
                    message: format!(
                        "no solution within {tries} robot orders (robot {} was last to find no path)",
                        inst.names[agent]
                    ),
                    lower_bound: inst.lower_bound(),
                };
                self.outcome = Some(outcome.clone());
                Step::Finished(outcome)
            }
        }
    }
}
