//! The colour each robot is drawn in, shared by everything that draws robots (the page, the
//! comparator's SVG download), so robot 2 is the same colour everywhere.

/// Okabe–Ito colours (distinguishable with the common colour-vision deficiencies), in an
/// order where neighbours differ most; yellow is left out because it vanishes on a light
/// floor.
pub const ROBOT_COLOURS: [&str; 7] = [
    "#0072B2", // blue
    "#D55E00", // vermillion
    "#009E73", // bluish green
    "#CC79A7", // reddish purple
    "#E69F00", // orange
    "#56B4E9", // sky blue
    "#000000", // black
];

/// The colour of robot number `index` (its position in the scenario).
pub fn robot_colour(index: usize) -> &'static str {
    ROBOT_COLOURS[index % ROBOT_COLOURS.len()]
}
