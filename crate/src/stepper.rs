//! The one pattern every algorithm shares. A stepper is built from a problem; `step` does one
//! unit of visible work (one A* expansion, one CBS node, one RRT sample, one control tick)
//! and says what it did. The browser calls `step` a slice per animation frame, so the page
//! never freezes and step / play / pause / speed come for free; the CLI and tests call
//! `run_to_end`.
//!
//! Steppers never read a clock: `std::time::Instant` does not exist in the browser, and a
//! plan must not depend on how fast the machine is. Time limits are the driver's business
//! (see [`run_with_time_limit`] natively; the web front end checks `performance.now()`
//! between slices).

/// What one call to [`Stepper::step`] did.
#[derive(Clone, Debug, PartialEq)]
pub enum Step<E, O> {
    /// One unit of work done; the event says what, for the views.
    Working(E),
    /// Finished. Calling `step` again returns the same outcome.
    Finished(O),
}

/// An algorithm run one visible piece at a time; see the module page.
pub trait Stepper {
    /// What one step did (an expansion, a sample, a tick), for the views.
    type Event;
    /// The final result: a plan, or why there is none.
    type Outcome: Clone;

    /// Does one unit of work and says what it did; once finished, returns the same outcome every
    /// call.
    fn step(&mut self) -> Step<Self::Event, Self::Outcome>;

    /// Steps until finished or until `max_steps` steps have been taken; `None` if the budget
    /// ran out first (the stepper can be resumed).
    fn run_steps(&mut self, max_steps: u64) -> Option<Self::Outcome> {
        for _ in 0..max_steps {
            if let Step::Finished(outcome) = self.step() {
                return Some(outcome);
            }
        }
        None
    }

    /// Steps until finished. Steppers bound their own work (node or iteration limits), so
    /// this always returns.
    fn run_to_end(&mut self) -> Self::Outcome {
        loop {
            if let Step::Finished(outcome) = self.step() {
                return outcome;
            }
        }
    }
}

/// Runs a stepper until it finishes or `limit` passes; `None` on time-out. Native only: the
/// browser has no `Instant`, and drives steppers itself.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_with_time_limit<S: Stepper + ?Sized>(
    stepper: &mut S,
    limit: std::time::Duration,
) -> Option<S::Outcome> {
    let start = std::time::Instant::now();
    // Look at the clock every few steps only: an A* expansion is far cheaper than a clock read.
    const STEPS_PER_CLOCK_READ: u64 = 64;
    while start.elapsed() < limit {
        if let Some(outcome) = stepper.run_steps(STEPS_PER_CLOCK_READ) {
            return Some(outcome);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    struct CountTo {
        n: u32,
        limit: u32,
    }

    impl Stepper for CountTo {
        type Event = u32;
        type Outcome = u32;
        fn step(&mut self) -> Step<u32, u32> {
            if self.n == self.limit {
                return Step::Finished(self.n);
            }
            self.n += 1;
            Step::Working(self.n)
        }
    }

    #[test]
    fn run_steps_stops_at_the_budget_and_resumes() {
        let mut s = CountTo { n: 0, limit: 10 };
        assert_eq!(s.run_steps(4), None);
        assert_eq!(s.step(), Step::Working(5));
        assert_eq!(s.run_to_end(), 10);
        assert_eq!(s.step(), Step::Finished(10));
    }
}
