//! `--preset NAME`: the robot presets as a command-line choice, names and help taken from
//! [`RobotPreset`] itself so the list cannot drift from the core's.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use planlab::robot::preset::RobotPreset;

/// Parses a preset name; `--help` lists every preset with what it models.
pub fn parser() -> impl TypedValueParser<Value = RobotPreset> {
    PossibleValuesParser::new(RobotPreset::ALL.map(|p| PossibleValue::new(p.name()).help(p.help())))
        .map(|name| RobotPreset::from_name(&name).expect("clap accepts only the listed names"))
}
