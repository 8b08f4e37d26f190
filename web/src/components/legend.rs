//! The key to the grid's symbols: what solid, numbered and hollow markers mean, and walls.
//! Robots themselves are listed (with their own marker) in the robot list.

use crate::components::grid_view::{CLOSED, OPEN, WALL};
use crate::components::marker::{Marker, Role};
use crate::palette::robot_style;
use yew::prelude::*;

#[function_component]
pub fn Legend() -> Html {
    let style = robot_style(0);
    let item = |role: Role, label: &'static str, text: &'static str| {
        html! {
            <li>
                <svg class="legend-swatch" viewBox="0 0 1 1" aria-hidden="true">
                    <Marker style={style} role={role} cx={0.5} cy={0.5} label={label} />
                </svg>
                <span>{ text }</span>
            </li>
        }
    };
    html! {
        <section class="panel legend" aria-label="Legend">
            <h2>{ "Legend" }</h2>
            <ul>
                { item(Role::Start, "1", "start (robot's name)") }
                { item(Role::Fetch, "1", "fetch point, in visiting order") }
                { item(Role::Goal, "1", "goal") }
                <li>
                    <svg class="legend-swatch" viewBox="0 0 1 1" aria-hidden="true">
                        <rect x="0.1" y="0.1" width="0.8" height="0.8" fill={WALL} rx="0.05" />
                    </svg>
                    <span>{ "wall" }</span>
                </li>
                <li>
                    <svg class="legend-swatch" viewBox="0 0 1 1" aria-hidden="true">
                        <rect x="0.1" y="0.1" width="0.8" height="0.8" fill={CLOSED} rx="0.05" />
                    </svg>
                    <span>{ "searched: expanded" }</span>
                    <svg class="legend-swatch" viewBox="0 0 1 1" aria-hidden="true">
                        <rect x="0.1" y="0.1" width="0.8" height="0.8" fill={OPEN} rx="0.05" />
                    </svg>
                    <span>{ "on the open list" }</span>
                </li>
            </ul>
            <p class="note">{ "Each robot has its own colour and shape; a row of dots shows the order it must visit its cells, as the crow flies (not a path: a planned path is a solid line)." }</p>
        </section>
    }
}
