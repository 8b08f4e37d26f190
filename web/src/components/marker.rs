//! One robot marker drawn in SVG: the robot's shape in its colour, solid for the start,
//! hollow for the goal, small and numbered for a fetch point. The same drawing is used on
//! the grid and in the legend, so the legend always matches what is on the grid.

use crate::palette::{RobotStyle, Shape};
use yew::prelude::*;

/// Which of a robot's markers this is; decides fill and size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Start,
    Fetch,
    Goal,
}

#[derive(Properties, PartialEq)]
pub struct MarkerProps {
    pub style: RobotStyle,
    pub role: Role,
    /// Centre in SVG user units (one unit is one cell).
    pub cx: f64,
    pub cy: f64,
    /// Written in the middle: the robot's name, or the fetch point's number.
    pub label: AttrValue,
}

#[function_component]
pub fn Marker(props: &MarkerProps) -> Html {
    let MarkerProps {
        style,
        role,
        cx,
        cy,
        ref label,
    } = *props;
    let (r, fill, stroke, stroke_width, text_fill) = match role {
        Role::Start => (0.34, style.colour, "#ffffff", 0.05, "#ffffff"),
        Role::Goal => (0.33, "#ffffff", style.colour, 0.09, style.colour),
        Role::Fetch => (0.24, style.colour, "#ffffff", 0.04, "#ffffff"),
    };
    let outline = shape(style.shape, cx, cy, r, fill, stroke, stroke_width);
    // Long names shrink so they stay inside the marker.
    let font = match label.chars().count() {
        0..=2 => r * 1.05,
        3 => r * 0.8,
        _ => r * 0.6,
    };
    let label = if label.chars().count() > 5 {
        label.chars().take(4).collect::<String>() + "…"
    } else {
        label.to_string()
    };
    html! {
        <g class={classes!("marker", role_class(role))}>
            { outline }
            <text x={fmt(cx)} y={fmt(cy)} dy="0.35em" text-anchor="middle"
                  font-size={fmt(font)} font-weight="700" fill={text_fill}
                  font-family={SVG_FONT} pointer-events="none">{ label }</text>
        </g>
    }
}

fn role_class(role: Role) -> &'static str {
    match role {
        Role::Start => "marker-start",
        Role::Fetch => "marker-fetch",
        Role::Goal => "marker-goal",
    }
}

/// The bare outline of `shape`; also used for highlight rings.
pub fn shape(
    shape: Shape,
    cx: f64,
    cy: f64,
    r: f64,
    fill: &'static str,
    stroke: &'static str,
    stroke_width: f64,
) -> Html {
    match shape.polygon(cx, cy, r) {
        None => html! {
            <circle cx={fmt(cx)} cy={fmt(cy)} r={fmt(r)} fill={fill} stroke={stroke}
                    stroke-width={fmt(stroke_width)} />
        },
        Some(points) => html! {
            <polygon points={points} fill={fill} stroke={stroke}
                     stroke-width={fmt(stroke_width)} stroke-linejoin="round" />
        },
    }
}

/// The typeface of every label drawn in SVG (markers, axes, conflict times, tree boxes),
/// the page's own (static/style.css).
pub const SVG_FONT: &str = "Inter, 'Segoe UI', system-ui, sans-serif";

/// SVG numbers with three decimals: enough for a cell-sized drawing, short in the DOM.
pub fn fmt(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}
