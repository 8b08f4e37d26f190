//! Rollouts and NMPC runs are sized before they start, as the grid searches size their tables
//! ([`crate::search::budget`]): how many control ticks the run may take, how much work those
//! ticks are (every robot and every pair of robots is looked at each tick), and how much
//! memory it keeps. A run that would exceed a limit is refused at once with a message saying
//! how much and why, instead of hanging for hours or exhausting memory — a tick of a
//! millisecond over a day of simulated time, a latency of 1e308 s, a plan with a thousand
//! robots rolled out for a simulated week.

use crate::grid::Grid;
use crate::search::budget::{OverBudget, SEARCH_MEMORY_LIMIT};

/// Most control ticks in one run: a simulated day at 0.05 s per tick is 1 728 000.
pub const MAX_TICKS: f64 = 2_000_000.0;

/// Most robot and robot-pair updates in one run (ticks × (robots + pairs), times the solver
/// iterations for NMPC): a minute or so natively, and far more than the lab's arena or the
/// benchmark's plans need (20 robots for 10 000 ticks is 2 100 000).
pub const MAX_WORK: f64 = 4_000_000_000.0;

/// How big a run would be. Counts are floats so that absurd inputs (1e308 s) are measured
/// without overflowing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSize {
    /// Simulated time the run may last (s).
    pub time_limit_s: f64,
    /// Its control tick (s).
    pub dt: f64,
    /// Work units per tick (a robot, a pair of robots, a solver iteration).
    pub work_per_tick: f64,
    /// Memory the run keeps, in bytes, including what grows with the ticks.
    pub bytes: f64,
}

impl RunSize {
    /// Ticks the run may take.
    pub fn ticks(&self) -> f64 {
        (self.time_limit_s / self.dt).ceil()
    }
}

/// `Ok` if the run `what` ("the async rollout") fits every limit; otherwise why not, in the
/// words of [`OverBudget`] for memory.
pub fn check_run(what: &str, grid: &Grid, size: &RunSize) -> Result<(), String> {
    let ticks = size.ticks();
    if ticks.is_nan() || ticks > MAX_TICKS {
        return Err(format!(
            "{what} could take {} control ticks ({} s of simulated time at {} s per \
             tick); the limit is {} ticks: give a shorter time limit or a longer tick",
            round(ticks),
            round(size.time_limit_s),
            size.dt,
            round(MAX_TICKS)
        ));
    }
    let work = ticks * size.work_per_tick;
    if work.is_nan() || work > MAX_WORK {
        return Err(format!(
            "{what} could need {} robot and robot-pair updates ({} ticks × {} per \
             tick); the limit is {}: give a shorter time limit, a longer tick or fewer robots",
            round(work),
            round(ticks),
            round(size.work_per_tick),
            round(MAX_WORK)
        ));
    }
    memory(what, grid, size.bytes, ticks)
}

/// `Ok` if `bytes` fit [`SEARCH_MEMORY_LIMIT`], else the searches' message.
pub fn memory(what: &str, grid: &Grid, bytes: f64, ticks: f64) -> Result<(), String> {
    if bytes <= SEARCH_MEMORY_LIMIT as f64 {
        return Ok(());
    }
    Err(OverBudget {
        what: what.to_owned(),
        bytes: if bytes < u64::MAX as f64 {
            bytes as u64
        } else {
            u64::MAX
        },
        width: grid.width(),
        height: grid.height(),
        steps: (ticks <= u32::MAX as f64).then_some(ticks as u32),
    }
    .to_string())
}

/// Whole numbers as messages show them; huge ones in scientific notation.
fn round(v: f64) -> String {
    if v.is_infinite() {
        "over 1e308".to_owned()
    } else if v < 1e15 {
        format!("{}", v.round() as u64)
    } else {
        format!("{v:.1e}")
    }
}

/// Robots and robot pairs looked at in one tick.
pub fn robots_and_pairs(robots: usize) -> f64 {
    let n = robots as f64;
    n + n * (n - 1.0) / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Grid {
        Grid::new(10, 10).unwrap()
    }

    fn size(time_limit_s: f64, dt: f64, work_per_tick: f64, bytes: f64) -> RunSize {
        RunSize {
            time_limit_s,
            dt,
            work_per_tick,
            bytes,
        }
    }

    #[test]
    fn the_lab_run_fits() {
        assert!(check_run("the rollout", &grid(), &size(300.0, 0.05, 3.0, 1e4)).is_ok());
    }

    #[test]
    fn too_many_ticks_too_much_work_and_too_much_memory_are_each_refused() {
        let e = check_run("the rollout", &grid(), &size(100.0, 1e-7, 3.0, 0.0)).unwrap_err();
        assert_eq!(
            e,
            "the rollout could take 1000000000 control ticks (100 s of simulated time \
             at 0.0000001 s per tick); the limit is 2000000 ticks: give a shorter time limit \
             or a longer tick"
        );
        let e = check_run("the rollout", &grid(), &size(1e308, 0.05, 3.0, 0.0)).unwrap_err();
        assert!(
            e.starts_with("the rollout could take over 1e308 control ticks (1.0e308 s"),
            "{e}"
        );
        let e = check_run("the rollout", &grid(), &size(1e5, 0.05, 500_500.0, 0.0)).unwrap_err();
        assert!(
            e.starts_with("the rollout could need 1001000000000 robot"),
            "{e}"
        );
        let e = check_run("the rollout", &grid(), &size(10.0, 0.05, 3.0, 1e12)).unwrap_err();
        assert_eq!(
            e,
            "the rollout would need 953675 MB for a 10 × 10 map over 200 steps; the limit is \
             512 MB"
        );
    }

    #[test]
    fn pairs_are_counted_once() {
        assert_eq!(robots_and_pairs(1), 1.0);
        assert_eq!(robots_and_pairs(20), 210.0);
    }
}
