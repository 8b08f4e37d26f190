//! The one "work until this frame's budget is spent" driver every mode uses (grid planners,
//! RRT, continuous CBS, rollouts, NMPC): each animation frame, a mode hands it one unit of
//! work at a time, and it stops when the work is finished, a step count is reached or the
//! frame's time budget is spent. Units are kept small (a CBS node, 32 RRT samples, 200
//! rollout ticks), because the clock is looked at only between them.

use crate::browser::now_ms;

/// Time one frame may spend on a mode's work, in ms. A 60 Hz frame is 16.7 ms; the other
/// half goes to yew's render, the browser's layout and paint and answering input, so the
/// page keeps its frame rate while it works. One number for every mode, so none of them can
/// starve the others' frames.
pub const FRAME_BUDGET_MS: f64 = 8.0;

/// Whether a slice goes on after a unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    More,
    /// The work is finished, or has done what this slice was asked to.
    Stop,
}

/// What one slice did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slice {
    /// Units of work done.
    pub units: u64,
    /// The work said [`Flow::Stop`] (rather than the budget or the unit count ending it).
    pub stopped: bool,
    /// Time the slice took, by its clock.
    pub elapsed_ms: f64,
}

/// Does `unit` until it returns [`Flow::Stop`], `max_units` units are done, or
/// `budget_ms` has passed on `clock` since the slice began. The clock is read after each
/// unit, so a slice with any units to do does at least one and overruns its budget by at
/// most one unit.
pub fn run_slice(
    max_units: u64,
    budget_ms: f64,
    clock: &mut dyn FnMut() -> f64,
    mut unit: impl FnMut() -> Flow,
) -> Slice {
    let started = clock();
    let mut slice = Slice {
        units: 0,
        stopped: false,
        elapsed_ms: 0.0,
    };
    while slice.units < max_units {
        slice.units += 1;
        slice.stopped = unit() == Flow::Stop;
        slice.elapsed_ms = clock() - started;
        if slice.stopped || slice.elapsed_ms >= budget_ms {
            break;
        }
    }
    slice
}

/// One frame's slice: [`run_slice`] with [`FRAME_BUDGET_MS`] on the page's clock.
pub fn run_frame(max_units: u64, unit: impl FnMut() -> Flow) -> Slice {
    run_slice(max_units, FRAME_BUDGET_MS, &mut now_ms, unit)
}
