//! Pieces of the page that the app assembles: its header, the constraint-tree panel of the
//! grid planner, and the plan's conflict at the play-back time.

use crate::components::ct_tree::{CtNode, CtTree, NodeDetails};
use crate::components::help_overlay::HelpAction;
use crate::editor::Editor;
use crate::planner::{Planner, PlannerAction, DRAWN_NODES};
use planlab::check::grid::{ConflictPlace, GridConflict};
use planlab::scenario::Scenario;
use planlab::search::cbs::{BanView, ConflictView};
use std::rc::Rc;
use yew::prelude::*;

/// The constraint tree of the planner's search, the last step told in words and the shown
/// node's details under it; `tree` is the search's drawn tree, `None` when the search is not
/// of the scenario on screen. For CBS and EECBS the panel is there before any search (empty,
/// with its legend), so neither the click on Run nor the frame that brings the first nodes
/// has to build it.
pub fn ct_panel(
    planner: &UseReducerHandle<Planner>,
    scenario: &Rc<Scenario>,
    tree: Option<Rc<Vec<CtNode>>>,
) -> Html {
    let total = tree.as_ref().map_or(0, |_| planner.tree_len());
    if total == 0 && !planner.algorithm.grows_tree() {
        return html! {};
    }
    let dispatch = |action: fn(u32) -> PlannerAction| {
        let d = planner.dispatcher();
        Callback::from(move |id: u32| d.dispatch(action(id)))
    };
    let current = tree.is_some();
    html! {
        <section class="panel ct-panel" aria-label="Constraint tree">
            <div class="panel-head">
                <h2>{ "Constraint tree" }</h2>
                <span class="note">{ "click a node to see its paths and conflict, again to let go of it" }</span>
            </div>
            <CtTree tree={tree.unwrap_or_default()} {total}
                    expanded={planner.expanded.filter(|&id| current && (id as usize) < DRAWN_NODES)}
                    picked={planner.picked.filter(|_| current)}
                    focal={if current { planner.focal.clone() } else { Rc::default() }}
                    solution={planner.solution.filter(|_| current)} on_pick={dispatch(PlannerAction::Pick)} />
            <p class="ct-narration" aria-live="polite">
                if let Some(told) = planner.narration.as_ref().filter(|_| current) {
                    <strong>{ "Last step: " }</strong>{ told }
                } else {
                    { "Step expands the root (every robot planned alone); each later step splits a node on a conflict, \
                       and each step is told here." }
                }
            </p>
            if let Some(node) = planner.shown_node().filter(|_| current) {
                <NodeDetails constraints={planner.constraints_at(node.view.id)} {node}
                             scenario={scenario.clone()} search={planner.node_search.clone()}
                             on_show_search={dispatch(PlannerAction::ShowSearch)} />
            }
        </section>
    }
}

/// The page's header: what the scenario is and where it came from, and the keys' help.
pub fn header(editor: &Editor, help: &Callback<HelpAction>) -> Html {
    html! {
        <header class="app-header">
            <h1>{ "planlab" }<span class="tagline">{ " multi-robot path planning playground" }</span></h1>
            <p class="source" title="Where this scenario came from">
                { &editor.source }{ format!(" · {} × {} · {} robot{}", editor.scenario.grid.width(), editor.scenario.grid.height(),
                    editor.scenario.agents.len(), if editor.scenario.agents.len() == 1 { "" } else { "s" }) }
            </p>
            <button class="help-button" title="Keyboard shortcuts (?)" aria-label="Keyboard shortcuts"
                    onclick={help.reform(|_: MouseEvent| HelpAction::Open)}>{ "?" }</button>
        </header>
    }
}

/// The plan's conflict at play-back time `time`, drawn on the grid as a CBS node's is.
pub fn conflict_at(conflicts: &[GridConflict], time: f64) -> Option<ConflictView> {
    conflicts
        .iter()
        .find(|c| (c.time as f64 - time).abs() < 0.5)
        .map(|c| ConflictView {
            a: c.robots.0,
            b: c.robots.1,
            at: match c.place {
                ConflictPlace::Vertex(cell) => BanView::Vertex {
                    cell,
                    t: c.time as u32,
                },
                ConflictPlace::Swap(from, to) => BanView::Edge {
                    from,
                    to,
                    t: c.time as u32,
                },
            },
            class: None,
        })
}
