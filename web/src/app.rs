//! The playground's root: holds the [`Editor`] state and hands each component the slice of it
//! that it draws plus a way to ask for a change. Everything that changes the scenario goes
//! through [`Editor::apply`]; the app only adds the browser side (keys, files, storage, URL).

mod driving;
mod exports;
mod files;
mod keys;
mod stage;

use crate::browser;
use crate::components::comparator_panel::ComparatorPanel;
use crate::components::continuous_cbs_panel::ContinuousCbsPanel;
use crate::components::ct_tree::grid_ct_nodes;
use crate::components::files_panel::FilesPanel;
use crate::components::grid_view::{GridView, SearchedCells};
use crate::components::help_overlay::{HelpAction, HelpOverlay, HelpVisible};
use crate::components::legend::Legend;
use crate::components::motion_panel::MotionPanel;
use crate::components::planner_panel::PlannerPanel;
use crate::components::problems::Problems;
use crate::components::robot_list::RobotList;
use crate::components::rrt_panel::RrtPanel;
use crate::components::speed_panel::SpeedPanel;
use crate::components::stats::Stats;
use crate::components::timeline::Timeline;
use crate::components::toolbar::Toolbar;
use crate::editor::{marker_position, problem_marker, Action, Editor};
use crate::planner::{Planner, PlannerAction};
use crate::playback::{Playback, PlaybackAction};
use crate::scenario_files;
use crate::view_mode::{use_page_view, ModeTabs, ViewAction};
use planlab::check::grid::plan_conflicts;
use planlab::grid::Cell;
use planlab::scenario::Scenario;
use std::rc::Rc;
use web_sys::DragEvent;
use yew::prelude::*;

/// localStorage key of the last edited scenario (env.yaml text).
pub const STORAGE_KEY: &str = "planlab.scenario";
/// URL fragment parameter of a shared scenario (`#scenario=<env.yaml, URI-encoded>`).
pub const SHARE_PARAMETER: &str = "scenario";

#[derive(Properties, PartialEq)]
pub struct AppProps {
    pub scenario: Scenario,
    /// Where it came from, shown in the header.
    pub source: AttrValue,
    /// A message to show at once (a shared link that could not be read).
    #[prop_or_default]
    pub notice: Option<AttrValue>,
}

#[function_component]
pub fn App(props: &AppProps) -> Html {
    let editor = use_reducer(|| {
        let editor = Editor::new(props.scenario.clone(), props.source.to_string());
        match &props.notice {
            Some(n) => editor
                .apply(Action::ImportFailed(n.to_string()))
                .unwrap_or(editor),
            None => editor,
        }
    });
    // An import's message appears above the grid, wherever the user was: bring it into view.
    let import_error_ref = use_node_ref();
    {
        let import_error_ref = import_error_ref.clone();
        use_effect_with(editor.import_error.clone(), move |error| {
            if let (Some(_), Some(element)) = (error, import_error_ref.cast::<web_sys::Element>()) {
                browser::bring_into_view(&element);
            }
        });
    }
    let help = use_reducer(|| HelpVisible(false));
    let view = use_page_view();
    let playback = use_reducer(Playback::default);
    let planner = use_reducer(Planner::default);
    let planner_current = planner.scenario.as_deref() == Some(&*editor.scenario);
    // The constraint tree as drawn, made again only when the worker sent nodes (not for
    // every frame of play back or every update of the search below the drawn part).
    let ct_nodes = use_memo(
        (editor.scenario.clone(), planner.drawn_tree.clone()),
        |(scenario, tree)| Rc::new(grid_ct_nodes(scenario, tree)),
    );
    // A plan belongs to the scenario it was made for: shown only while that scenario is on
    // screen (an edit hides it, undoing the edit shows it again).
    let shown_plan = playback
        .plan
        .clone()
        .filter(|_| playback.scenario.as_deref() == Some(&*editor.scenario));
    // The shown plan's robot-robot conflicts, by the core's independent checker.
    let plan_conflicts = use_memo(
        (playback.plan.clone(), playback.scenario.clone()),
        |(plan, scenario)| match (plan, scenario) {
            (Some(plan), Some(scenario)) => plan_conflicts(scenario, plan).unwrap_or_default(),
            _ => Vec::new(),
        },
    );
    let conflict_now = stage::conflict_at(&plan_conflicts, playback.time);
    let share_url = use_state(|| None::<AttrValue>);
    let grid_ref = use_node_ref();
    let dispatch = {
        let editor = editor.dispatcher();
        Callback::from(move |a: Action| editor.dispatch(a))
    };

    let problems = Rc::new(editor.scenario.validate());
    let problem_cells: Rc<Vec<Cell>> = Rc::new(
        problems
            .iter()
            .filter_map(|p| problem_marker(&p.at))
            .filter_map(|(agent, marker)| marker_position(&editor.scenario, agent, marker))
            .collect(),
    );

    // Every change of the scenario is saved, so a reload brings it back.
    use_effect_with(editor.scenario.clone(), |scenario| {
        browser::store(STORAGE_KEY, &scenario_files::to_env_yaml(scenario));
    });

    keys::use_keys(
        editor.dispatcher(),
        help.dispatcher(),
        playback.dispatcher(),
        view.dispatcher(),
    );

    let on_files = files::on_files(&dispatch, playback.dispatcher(), &editor.scenario);
    driving::use_driving(&planner, &editor.scenario, &playback);
    let exports::Exports {
        on_export_env,
        on_export_svg,
        on_export_plan,
        on_export_stages,
        on_share,
    } = exports::exports(
        &editor.scenario,
        &shown_plan,
        &planner,
        &dispatch,
        &grid_ref,
        &share_url,
    );
    let on_error = dispatch.reform(Action::ImportFailed);
    let on_example = files::on_example(&dispatch);
    let ondragover = Callback::from(|e: DragEvent| e.prevent_default());
    let ondrop = files::on_drop(&on_files, &on_error);

    let help_dispatch = {
        let help = help.dispatcher();
        Callback::from(move |a: HelpAction| help.dispatch(a))
    };
    let view_dispatch = {
        let view = view.dispatcher();
        Callback::from(move |a: ViewAction| view.dispatch(a))
    };
    let grid = &editor.scenario.grid;
    // Which panels show is the stylesheet's business ("Modes" in static/style.css): every
    // panel stays mounted, so a run in one mode goes on while another is looked at.
    html! {
        <div class={classes!("app", view.presenting.then_some("presenting"))} data-mode={view.mode.name()}>
            { stage::header(&editor, &help_dispatch) }
            <ModeTabs view={*view} dispatch={view_dispatch} />
            <Toolbar tool={editor.tool} can_undo={editor.can_undo()} can_redo={editor.can_redo()}
                     width={grid.width()} height={grid.height()} dispatch={dispatch.clone()}
                     {on_example} />
            <main class="workspace">
                <div class={classes!("stage", shown_plan.is_some().then_some("with-timeline"))} {ondragover} {ondrop}>
                    if let Some(message) = &editor.import_error {
                        <div class="import-error" role="alert" ref={import_error_ref}>
                            <strong aria-hidden="true">{ "⚠" }</strong>
                            <span class="message">{ message }</span>
                            <button class="small" aria-label="Dismiss"
                                    onclick={dispatch.reform(|_: MouseEvent| Action::DismissError)}>{ "×" }</button>
                        </div>
                    }
                    if let Some(_) = &shown_plan {
                        <Timeline playback={(*playback).clone()} conflicts={plan_conflicts.clone()} dispatch={{
                            let play = playback.dispatcher();
                            Callback::from(move |a: PlaybackAction| play.dispatch(a))
                        }} />
                    }
                    <GridView scenario={editor.scenario.clone()} problem_cells={problem_cells}
                              plan={shown_plan.clone()} time={playback.time}
                              node_paths={planner_current.then(|| planner.node_paths.clone()).flatten()
                                  .filter(|_| planner.result.is_none() || planner.picked.is_some())}
                              conflict={planner_current.then(|| planner.shown_node().and_then(|n| n.conflict)).flatten()
                                  .filter(|_| planner.result.is_none() || planner.picked.is_some())
                                  .or(shown_plan.as_ref().and(conflict_now))}
                              searched={planner_current
                                  .then(|| SearchedCells { closed: planner.closed.clone(), open: planner.open.clone() })}
                              selected={editor.selected} node_ref={grid_ref}
                              on_press={dispatch.reform(Action::Press)}
                              on_hover={dispatch.reform(Action::Hover)}
                              on_release={dispatch.reform(|_: ()| Action::Release)} />
                    <p class="tool-hint">{ format!("{}: {}", editor.tool.label(), editor.tool.hint()) }</p>
                </div>
                <aside class="sidebar">
                    <Problems problems={problems} dispatch={dispatch.clone()} />
                    <PlannerPanel planner={(*planner).clone()} scenario={editor.scenario.clone()} dispatch={{
                        let d = planner.dispatcher();
                        Callback::from(move |a: PlannerAction| d.dispatch(a))
                    }} />
                    { stage::ct_panel(&planner, &editor.scenario, planner_current.then(|| (*ct_nodes).clone())) }
                    <ContinuousCbsPanel scenario={editor.scenario.clone()} on_plan={{
                        let play = playback.dispatcher();
                        Callback::from(move |(plan, scenario)| play.dispatch(PlaybackAction::Show {
                            plan,
                            source: "continuous CBS in the browser".into(),
                            scenario,
                        }))
                    }} />
                    if let Some(plan) = &shown_plan {
                        <Stats plan={plan.clone()} source={playback.source.clone()} on_export={on_export_plan} {on_export_stages} />
                    }
                    <RobotList scenario={editor.scenario.clone()} selected={editor.selected} dispatch={dispatch.clone()} />
                    <FilesPanel {on_files} {on_error} {on_export_env} {on_export_svg} {on_share}
                                share_url={(*share_url).clone()} />
                    <Legend />
                    <SpeedPanel />
                </aside>
            </main>
            // The modes with an arena of their own.
            <div class="mode-panels">
                <MotionPanel scenario={editor.scenario.clone()} playground_plan={shown_plan.clone()} />
                <RrtPanel scenario={editor.scenario.clone()} />
                <ComparatorPanel scenario={editor.scenario.clone()} />
            </div>
            if help.0 {
                <HelpOverlay on_close={help_dispatch.reform(|_: ()| HelpAction::Close)} />
            }
        </div>
    }
}
