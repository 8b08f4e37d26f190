//! How robots are told apart: a colour from the core's Okabe–Ito palette
//! ([`planlab::palette`], distinguishable with the common colour-vision deficiencies) and a
//! marker shape, so two robots differ in shape even where colours are hard to tell apart,
//! plus the robot's name written on its markers.

use planlab::palette::robot_colour;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Circle,
    Square,
    Diamond,
    Triangle,
    Hexagon,
}

const SHAPES: [Shape; 5] = [
    Shape::Circle,
    Shape::Square,
    Shape::Diamond,
    Shape::Triangle,
    Shape::Hexagon,
];

impl Shape {
    pub fn name(self) -> &'static str {
        match self {
            Shape::Circle => "circle",
            Shape::Square => "square",
            Shape::Diamond => "diamond",
            Shape::Triangle => "triangle",
            Shape::Hexagon => "hexagon",
        }
    }

    /// Outline as polygon points around (`cx`, `cy`) with radius `r`; `None` for the circle.
    /// The polygons are scaled so every shape covers about the same area as the circle.
    pub fn polygon(self, cx: f64, cy: f64, r: f64) -> Option<String> {
        let (corners, start_deg, scale): (u32, f64, f64) = match self {
            Shape::Circle => return None,
            Shape::Square => (4, 45.0, 1.2),
            Shape::Diamond => (4, 0.0, 1.25),
            Shape::Triangle => (3, -90.0, 1.45),
            Shape::Hexagon => (6, 0.0, 1.08),
        };
        let points: Vec<String> = (0..corners)
            .map(|k| {
                let a = (start_deg + 360.0 * k as f64 / corners as f64).to_radians();
                // SVG y grows downwards; a triangle pointing up needs -90° here.
                format!(
                    "{:.3},{:.3}",
                    cx + r * scale * a.cos(),
                    cy + r * scale * a.sin()
                )
            })
            .collect();
        Some(points.join(" "))
    }
}

/// The look of robot number `index` (its position in the scenario).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RobotStyle {
    pub colour: &'static str,
    pub shape: Shape,
}

/// Colour and shape both cycle, with coprime periods (7 and 5), so the first 35 robots all
/// look different.
pub fn robot_style(index: usize) -> RobotStyle {
    RobotStyle {
        colour: robot_colour(index),
        shape: SHAPES[index % SHAPES.len()],
    }
}
