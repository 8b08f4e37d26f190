//! The example scenarios offered in the toolbar. Their files live in static/scenarios/ (also
//! served with the site, so they can be downloaded and used with the CLI) and are compiled in,
//! so loading one needs no request and the default scenario is drawn on the first frame.

pub struct Example {
    pub title: &'static str,
    /// File name, used as the scenario's source label and for format detection.
    pub file: &'static str,
    pub yaml: &'static str,
}

pub const EXAMPLES: [Example; 4] = [
    Example {
        title: "Final challenge (lab)",
        file: "final_challenge.yaml",
        yaml: include_str!("../../static/scenarios/final_challenge.yaml"),
    },
    Example {
        title: "Corridor swap",
        file: "corridor_swap.yaml",
        yaml: include_str!("../../static/scenarios/corridor_swap.yaml"),
    },
    Example {
        title: "Room with four robots",
        file: "room_four_robots.yaml",
        yaml: include_str!("../../static/scenarios/room_four_robots.yaml"),
    },
    Example {
        title: "Two rooms, one door",
        file: "two_rooms_one_door.yaml",
        yaml: include_str!("../../static/scenarios/two_rooms_one_door.yaml"),
    },
];

/// The scenario shown to a first-time visitor: the course's final challenge.
pub const DEFAULT_EXAMPLE: usize = 0;
