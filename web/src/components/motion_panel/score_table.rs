//! The challenge's score in every mode side by side (finish time, wall and robot–robot
//! collisions, total), and the shown mode's collisions, each a button that jumps the time
//! slider to just before it.

use super::runs::RunSet;
use super::settings::ModeChoice;
use planlab::robot::collision::CollisionKind;
use planlab::robot::score::{ROBOT_PENALTY_S, WALL_PENALTY_S};
use std::rc::Rc;
use yew::prelude::*;

/// A jump lands this long before the collision, so the approach is seen.
const LEAD_IN_S: f64 = 3.0;

#[derive(Properties, PartialEq)]
pub struct ScoreTableProps {
    pub runs: Rc<RunSet>,
    pub mode: ModeChoice,
    pub on_seek: Callback<f64>,
}

fn seconds(t: Option<f64>) -> String {
    t.map_or_else(|| "—".to_owned(), |t| format!("{t:.1} s"))
}

#[function_component]
pub fn ScoreTable(props: &ScoreTableProps) -> Html {
    let shown = props.runs.run(props.mode);
    html! {
        <section class="motion-score" aria-label="Score per mode">
            <h3>{ "Score" }</h3>
            <table class="score-table">
                <thead><tr>
                    <th scope="col">{ "mode" }</th><th scope="col">{ "all at goal" }</th>
                    <th scope="col">{ format!("wall +{WALL_PENALTY_S:.0}s") }</th>
                    <th scope="col">{ format!("robot +{ROBOT_PENALTY_S:.0}s") }</th>
                    <th scope="col">{ "score" }</th>
                </tr></thead>
                <tbody>
                { for props.runs.runs.iter().map(|run| {
                    let s = &run.report.score;
                    let deadlock = !run.report.deadlock.is_empty();
                    html! {
                        <tr data-mode={run.mode.name()} class={classes!((run.mode == props.mode).then_some("shown"))}>
                            <th scope="row">{ run.mode.name() }</th>
                            <td>{ seconds(s.finish_time_s) }</td>
                            <td class={classes!((s.wall_collisions > 0).then_some("bad"))}>{ s.wall_collisions }</td>
                            <td class={classes!((s.robot_collisions > 0).then_some("bad"))} data-cell="robot-collisions">{ s.robot_collisions }</td>
                            <td class="total" data-cell="score">
                                { if deadlock { "deadlock".to_owned() } else { seconds(s.total_s) } }
                            </td>
                        </tr>
                    }
                }) }
                </tbody>
            </table>
            if let Some(run) = shown {
                if !run.report.deadlock.is_empty() {
                    <p class="note bad">{ format!("deadlock: {}", run.report.deadlock.iter()
                        .map(|(a, b)| format!("robot {a} waits for robot {b}")).collect::<Vec<_>>().join(", ")) }</p>
                }
                if run.report.collisions.is_empty() {
                    <p class="no-collision">{ format!("{}: no collision", run.mode.name()) }</p>
                } else {
                    <ul class="collision-list">
                    { for run.report.collisions.iter().map(|c| {
                        let what = match c.kind {
                            CollisionKind::Wall => format!("robot {} hits a wall", c.who[0]),
                            CollisionKind::Robot => format!("robots {} collide",
                                c.who.iter().map(ToString::to_string).collect::<Vec<_>>().join(" and ")),
                        };
                        let at = (c.time_s - LEAD_IN_S).max(0.0);
                        html! {
                            <li>
                                <button class="link" onclick={props.on_seek.reform(move |_: MouseEvent| at)}
                                        title="Show this moment">
                                    { format!("{:.1} s  {what} at ({:.2}, {:.2})", c.time_s, c.x, c.y) }
                                </button>
                            </li>
                        }
                    }) }
                    </ul>
                }
            }
        </section>
    }
}
