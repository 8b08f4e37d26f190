//! Every numeric option of every subcommand is parsed here, against its range: clap reports a
//! refusal with the flag's real name (`invalid value 'inf' for '--time-limit <S>': …`), the
//! range is in the message, and no later code sees NaN, an infinity or a value so large or
//! small that a duration, an allocation or a loop count built from it overflows.

use std::ops::RangeInclusive;

/// Wall-clock limits (`--time-limit` of the planners): a millisecond to a day.
pub const WALL_SECONDS: Real = Real::above(0.0, 86_400.0);
/// Simulated time (rollout and NMPC time limits, holds): up to a day.
pub const SIMULATED_SECONDS: Real = Real::above(0.0, 86_400.0);
/// Control ticks: a millisecond to a second (a finer tick makes a rollout take millions of
/// ticks without changing what the robots do).
pub const TICK_SECONDS: Real = Real::at_least(0.001, 1.0);
/// Seconds per plan time step: the lab's robots need a few; a minute is very slow.
pub const STEP_SECONDS: Real = Real::above(0.0, 60.0);
/// Metres per grid cell: a millimetre to 10 m (the lab's cell is 0.2–1 m).
pub const CELL_METRES: Real = Real::at_least(0.001, 10.0);
/// Small distances in metres (footprint radius, waypoint tolerance).
pub const METRES: Real = Real::above(0.0, 10.0);
/// Noise and delay: zero (none) up to large but finite values.
pub const NOISE_METRES: Real = Real::zero_or_more(1.0);
pub const NOISE_RADIANS: Real = Real::zero_or_more(std::f64::consts::PI);
pub const LATENCY_SECONDS: Real = Real::zero_or_more(5.0);
/// Speed caps of the follower (m/s, rad/s).
pub const SPEED: Real = Real::above(0.0, 10.0);
/// Controller gains.
pub const GAIN: Real = Real::above(0.0, 1_000.0);
/// PID gains (an integral or derivative gain of 0 switches that term off).
pub const PID_GAIN: Real = Real::zero_or_more(1_000.0);
/// Robot radius in cells, for the continuous planners and checks: a robot fits in a cell.
pub const RADIUS_CELLS: Real = Real::between(0.0, 0.5);
/// Lengths in cells (the RRT step): up to twice the largest map side.
pub const CELLS: Real = Real::above(0.0, 1_024.0);
/// Probabilities above zero (the goal bias).
pub const PROBABILITY: Real = Real::above(0.0, 1.0);
/// RRT*'s γ.
pub const GAMMA: Real = Real::above(0.0, 10_000.0);
/// Cells per time step of a continuous plan. Below a hundredth of a cell per step, a path
/// across the map would become millions of waypoints.
pub const CELLS_PER_STEP: Real = Real::at_least(planlab::continuous::MIN_SPEED, 1.0);

/// A closed or half-open range of finite reals: `(min, max]` or `[min, max]`.
#[derive(Clone, Copy, Debug)]
pub struct Real {
    min: f64,
    min_included: bool,
    max: f64,
    max_included: bool,
}

impl Real {
    /// `(min, max]`.
    pub const fn above(min: f64, max: f64) -> Real {
        Real {
            min,
            min_included: false,
            max,
            max_included: true,
        }
    }

    /// `[min, max]`.
    pub const fn at_least(min: f64, max: f64) -> Real {
        Real {
            min,
            min_included: true,
            max,
            max_included: true,
        }
    }

    /// `(min, max)`.
    pub const fn between(min: f64, max: f64) -> Real {
        Real {
            min,
            min_included: false,
            max,
            max_included: false,
        }
    }

    /// `[0, max]`.
    pub const fn zero_or_more(max: f64) -> Real {
        Real::at_least(0.0, max)
    }

    fn contains(&self, v: f64) -> bool {
        let low = if self.min_included {
            v >= self.min
        } else {
            v > self.min
        };
        let high = if self.max_included {
            v <= self.max
        } else {
            v < self.max
        };
        low && high
    }

    /// The range as the messages write it: `(0, 86400]`.
    pub fn describe(&self) -> String {
        format!(
            "{}{}, {}{}",
            if self.min_included { '[' } else { '(' },
            self.min,
            self.max,
            if self.max_included { ']' } else { ')' },
        )
    }

    /// `text` as a number in the range, or a message that gives the range.
    pub fn parse(&self, text: &str) -> Result<f64, String> {
        match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() && self.contains(v) => Ok(v),
            _ => Err(format!(
                "expected a number in {}, got {text:?}",
                self.describe()
            )),
        }
    }

    /// A clap value parser for this range.
    pub fn parser(self) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
        move |text| self.parse(text)
    }
}

/// A clap value parser for whole numbers in `range`, the range in the message.
pub fn whole<T>(
    range: RangeInclusive<T>,
) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static
where
    T: std::str::FromStr + PartialOrd + std::fmt::Display + Copy + Send + Sync + 'static,
{
    let (lo, hi) = (*range.start(), *range.end());
    move |text| match text.trim().parse::<T>() {
        Ok(v) if lo <= v && v <= hi => Ok(v),
        _ => Err(format!(
            "expected a whole number in {lo}..={hi}, got {text:?}"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_and_out_of_range_numbers_are_refused_with_the_range() {
        let p = WALL_SECONDS.parser();
        assert_eq!(p("2.5"), Ok(2.5));
        assert_eq!(p("86400"), Ok(86_400.0));
        for bad in ["inf", "1e308", "NaN", "0", "-1", "x", ""] {
            assert_eq!(
                p(bad),
                Err(format!("expected a number in (0, 86400], got {bad:?}"))
            );
        }
        assert_eq!(TICK_SECONDS.parse("0.001"), Ok(0.001));
        assert!(TICK_SECONDS
            .parse("1e-7")
            .unwrap_err()
            .contains("[0.001, 1]"));
        assert_eq!(LATENCY_SECONDS.parse("0"), Ok(0.0));
        assert!(RADIUS_CELLS.parse("0.5").unwrap_err().contains("(0, 0.5)"));
        assert!(CELLS_PER_STEP.parse("1e-300").is_err());
    }

    #[test]
    fn whole_numbers_say_their_range() {
        let p = whole(1u32..=1_000);
        assert_eq!(p("7"), Ok(7));
        assert_eq!(
            p("0"),
            Err("expected a whole number in 1..=1000, got \"0\"".into())
        );
        assert!(p("1.5").is_err() && p("-3").is_err() && p("99999999999").is_err());
    }
}
