//! The front door for the CLI and the browser: pick an algorithm and its options, get one
//! boxed stepper with one event and one outcome type.

use super::astar::{Astar, AstarEvent};
use super::cbs::{Cbs, CbsEvent, CbsOptions};
use super::distance::SearchInstance;
use super::eecbs::{Eecbs, Suboptimality};
use super::outcome::Outcome;
use super::prioritised::{Prioritised, PrioritisedEvent, PrioritisedOptions};
use super::staged::{StagedCbs, StagedEvent};
use crate::scenario::{Problem, Scenario};
use crate::stepper::{Step, Stepper};
use std::rc::Rc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Algorithm {
    /// Each robot alone by grid A*; robots ignore each other.
    Astar,
    /// Optimal CBS, all fetch stages planned jointly.
    Cbs,
    /// Bounded-suboptimal EECBS: within a factor w of the optimum.
    Eecbs,
    /// The lab's two-stage way: CBS per stage, concatenated.
    CbsStaged,
    /// Prioritised planning: fast, suboptimal.
    Prioritised,
}

impl Algorithm {
    pub const ALL: [Algorithm; 5] = [
        Algorithm::Astar,
        Algorithm::Cbs,
        Algorithm::Eecbs,
        Algorithm::CbsStaged,
        Algorithm::Prioritised,
    ];

    /// The name used on the command line and in the page.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Astar => "astar",
            Algorithm::Cbs => "cbs",
            Algorithm::Eecbs => "eecbs",
            Algorithm::CbsStaged => "cbs-staged",
            Algorithm::Prioritised => "prioritised",
        }
    }

    pub fn from_name(name: &str) -> Option<Algorithm> {
        Algorithm::ALL.into_iter().find(|a| a.name() == name)
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlannerOptions {
    /// For `cbs`, `eecbs` and `cbs-staged`.
    pub cbs: CbsOptions,
    /// For `eecbs`: the plan costs at most this factor times the optimum.
    pub suboptimality: Suboptimality,
    pub prioritised: PrioritisedOptions,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PlanEvent {
    Astar(AstarEvent),
    Cbs(CbsEvent),
    Staged(StagedEvent),
    Prioritised(PrioritisedEvent),
}

pub type Planner = Box<dyn Stepper<Event = PlanEvent, Outcome = Outcome>>;

/// Wraps a stepper so its events become [`PlanEvent`]s.
struct Wrap<S, F> {
    inner: S,
    event: F,
}

impl<S: Stepper<Outcome = Outcome>, F: Fn(S::Event) -> PlanEvent> Stepper for Wrap<S, F> {
    type Event = PlanEvent;
    type Outcome = Outcome;

    fn step(&mut self) -> Step<PlanEvent, Outcome> {
        match self.inner.step() {
            Step::Working(e) => Step::Working((self.event)(e)),
            Step::Finished(o) => Step::Finished(o),
        }
    }
}

/// A planner that knew its outcome before doing any work (a robot cut off from a stop,
/// tables too big for the memory limit).
struct Decided(Outcome);

impl Stepper for Decided {
    type Event = PlanEvent;
    type Outcome = Outcome;

    fn step(&mut self) -> Step<PlanEvent, Outcome> {
        Step::Finished(self.0.clone())
    }
}

/// A stepper for `algorithm` on `scenario`. A scenario with problems is refused (every
/// problem listed); a robot that cannot reach a stop, or distance maps too big for memory,
/// make a planner whose first step says so.
pub fn planner(
    scenario: &Scenario,
    algorithm: Algorithm,
    options: PlannerOptions,
) -> Result<Planner, Vec<Problem>> {
    let problems = scenario.validate();
    if !problems.is_empty() {
        return Err(problems);
    }
    let instance = match SearchInstance::new(scenario) {
        Ok(i) => Rc::new(i),
        Err(e) => return Ok(Box::new(Decided(e.into()))),
    };
    Ok(match algorithm {
        Algorithm::Astar => Box::new(Wrap {
            inner: Astar::new(instance),
            event: PlanEvent::Astar,
        }),
        Algorithm::Cbs => Box::new(Wrap {
            inner: Cbs::new(instance, options.cbs),
            event: PlanEvent::Cbs,
        }),
        Algorithm::Eecbs => Box::new(Wrap {
            inner: Eecbs::new(instance, options.cbs, options.suboptimality),
            event: PlanEvent::Cbs,
        }),
        Algorithm::CbsStaged => Box::new(Wrap {
            inner: StagedCbs::new(scenario, options.cbs),
            event: PlanEvent::Staged,
        }),
        Algorithm::Prioritised => Box::new(Wrap {
            inner: Prioritised::new(instance, options.prioritised),
            event: PlanEvent::Prioritised,
        }),
    })
}
