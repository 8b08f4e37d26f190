//! The robots, each with its own marker, name and cells (start → fetch points → goal).
//! Selecting one makes it the robot the Start / Fetch / Goal tools place; fetch points and
//! robots can be removed here.

use crate::components::marker::{Marker, Role};
use crate::editor::Action;
use crate::palette::robot_style;
use planlab::scenario::Scenario;
use std::rc::Rc;
use yew::prelude::*;

#[derive(Properties, PartialEq)]
pub struct RobotListProps {
    pub scenario: Rc<Scenario>,
    pub selected: usize,
    pub dispatch: Callback<Action>,
}

#[function_component]
pub fn RobotList(props: &RobotListProps) -> Html {
    let dispatch = &props.dispatch;
    let add = dispatch.reform(|_: MouseEvent| Action::AddRobot);
    html! {
        <section class="panel robots" aria-label="Robots">
            <div class="panel-head">
                <h2>{ "Robots" }</h2>
                <button class="small" onclick={add} title="Add a robot (a)">{ "+ Add robot" }</button>
            </div>
            <ul>
            { for props.scenario.agents.iter().enumerate().map(|(i, robot)| {
                let style = robot_style(i);
                let selected = i == props.selected;
                let select = dispatch.reform(move |_: MouseEvent| Action::SelectRobot(i));
                let remove = dispatch.reform(move |_: MouseEvent| Action::RemoveRobot(i));
                let name = robot.name.to_string();
                html! {
                    <li class={classes!("robot-row", selected.then_some("selected"))}
                        data-robot={name.clone()}>
                        <button class="robot-select" onclick={select} aria-pressed={selected.to_string()}
                                title={format!("Select robot {name} ({})", i + 1)}>
                            <svg class="legend-swatch" viewBox="0 0 1 1" aria-hidden="true">
                                <Marker style={style} role={Role::Start} cx={0.5} cy={0.5} label={name.clone()} />
                            </svg>
                            <span class="robot-name">{ format!("Robot {name}") }</span>
                            <span class="robot-shape">{ style.shape.name() }</span>
                        </button>
                        <button class="small danger" onclick={remove}
                                aria-label={format!("Remove robot {name}")} title="Remove this robot">{ "Remove" }</button>
                        <div class="robot-cells">
                            <span>{ format!("start {}", robot.start) }</span>
                            { for robot.fetch.iter().enumerate().map(|(k, f)| {
                                let drop = dispatch.reform(move |_: MouseEvent| Action::RemoveFetch { agent: i, index: k });
                                html! {
                                    <span class="fetch-chip">
                                        { format!("→ fetch {} {f}", k + 1) }
                                        <button class="chip-remove" onclick={drop}
                                                aria-label={format!("Remove fetch point {} of robot {name}", k + 1)}
                                                title="Remove this fetch point">{ "×" }</button>
                                    </span>
                                }
                            }) }
                            <span>{ format!("→ goal {}", robot.goal) }</span>
                        </div>
                    </li>
                }
            }) }
            </ul>
        </section>
    }
}
