//! The core's validation messages for the current scenario, in plain words, next to the grid
//! (where the same problems are ringed in red). Clicking one selects the robot it is about.

use crate::editor::{problem_marker, Action};
use planlab::scenario::Problem;
use std::rc::Rc;
use yew::prelude::*;

#[derive(Properties, PartialEq)]
pub struct ProblemsProps {
    pub problems: Rc<Vec<Problem>>,
    pub dispatch: Callback<Action>,
}

#[function_component]
pub fn Problems(props: &ProblemsProps) -> Html {
    if props.problems.is_empty() {
        return html! {
            <section class="panel problems ok" aria-live="polite">
                <p>{ "✓ Scenario is valid" }</p>
            </section>
        };
    }
    html! {
        <section class="panel problems" aria-live="polite" aria-label="Problems">
            <h2>{ format!("{} problem{}", props.problems.len(), if props.problems.len() == 1 { "" } else { "s" }) }</h2>
            <ul>
            { for props.problems.iter().map(|p| {
                let onclick = problem_marker(&p.at).map(|(agent, _)| {
                    props.dispatch.reform(move |_: MouseEvent| Action::SelectRobot(agent))
                });
                html! {
                    <li><button class="problem" {onclick} title={p.at.clone()}>{ &p.message }</button></li>
                }
            }) }
            </ul>
        </section>
    }
}
