//! The playground's root: holds the [`Editor`] state and hands each component the slice of it
//! that it draws plus a way to ask for a change. Everything that changes the scenario goes
//! through [`Editor::apply`]; the app only adds the browser side (keys, files, storage, URL).

use crate::browser::{self, TextFile};
use crate::components::comparator_panel::ComparatorPanel;
use crate::components::continuous_cbs_panel::ContinuousCbsPanel;
use crate::components::ct_tree::{grid_ct_nodes, CtTree, NodeDetails};
use crate::components::files_panel::FilesPanel;
use crate::components::grid_view::{GridView, SearchedCells};
use crate::components::help_overlay::{HelpAction, HelpOverlay, HelpVisible};
use crate::components::legend::Legend;
use crate::components::motion_panel::MotionPanel;
use crate::components::planner_panel::PlannerPanel;
use crate::components::problems::Problems;
use crate::components::robot_list::RobotList;
use crate::components::rrt_panel::RrtPanel;
use crate::components::stats::Stats;
use crate::components::timeline::Timeline;
use crate::components::toolbar::Toolbar;
use crate::editor::{marker_position, problem_marker, Action, Editor, Tool};
use crate::examples::EXAMPLES;
use crate::frame_loop::FrameLoop;
use crate::planner::{replans_live, Mode, Planner, PlannerAction, DRAWN_NODES};
use crate::playback::{Playback, PlaybackAction};
use crate::scenario_files::{self, Imported};
use gloo_events::{EventListener, EventListenerOptions};
use planlab::check::grid::{plan_conflicts, ConflictPlace};
use planlab::grid::Cell;
use planlab::scenario::Scenario;
use planlab::search::cbs::{BanView, ConflictView};
use std::rc::Rc;
use wasm_bindgen::JsCast;
use web_sys::{DragEvent, KeyboardEvent};
use yew::platform::spawn_local;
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
    let help = use_reducer(|| HelpVisible(false));
    let playback = use_reducer(Playback::default);
    let planner = use_reducer(Planner::default);
    let planner_current = planner.scenario.as_deref() == Some(&*editor.scenario);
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
    // The one at the playback time, drawn on the grid as a CBS node's conflict is.
    let conflict_now = plan_conflicts
        .iter()
        .find(|c| (c.time as f64 - playback.time).abs() < 0.5)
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
        });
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

    {
        let (editor, help, play) = (
            editor.dispatcher(),
            help.dispatcher(),
            playback.dispatcher(),
        );
        use_effect_with((), move |_| {
            // Not passive: prevent_default must stop the browser's own undo (which would
            // undo the last text typed into a field) and page scrolling on space.
            let options = EventListenerOptions::enable_prevent_default();
            let listener =
                EventListener::new_with_options(&browser_window(), "keydown", options, move |e| {
                    let Some(e) = e.dyn_ref::<KeyboardEvent>() else {
                        return;
                    };
                    let Some(command) = key_command(e) else {
                        return;
                    };
                    e.prevent_default();
                    match command {
                        KeyCommand::Edit(a) => editor.dispatch(a),
                        KeyCommand::Play(a) => play.dispatch(a),
                        KeyCommand::ToggleHelp => help.dispatch(HelpAction::Toggle),
                        KeyCommand::Escape => {
                            help.dispatch(HelpAction::Close);
                            editor.dispatch(Action::DismissError);
                        }
                    }
                });
            move || drop(listener)
        });
    }

    let on_files = {
        let (dispatch, play, current) = (
            dispatch.clone(),
            playback.dispatcher(),
            editor.scenario.clone(),
        );
        Callback::from(
            move |files: Vec<TextFile>| match scenario_files::import_any(&files) {
                Ok((Imported::Scenario(scenario), source)) => {
                    dispatch.emit(Action::Load { scenario, source })
                }
                Ok((Imported::Plan(plan), source)) => {
                    match scenario_files::plan_fits(&plan, &current) {
                        Ok(()) => play.dispatch(PlaybackAction::Show {
                            plan: Rc::new(plan),
                            source,
                            scenario: current.clone(),
                        }),
                        Err(m) => dispatch.emit(Action::ImportFailed(format!("{source}: {m}"))),
                    }
                }
                Ok((Imported::ScenarioAndPlan(scenario, plan), source)) => {
                    let for_scenario = Rc::new(scenario.clone());
                    dispatch.emit(Action::Load {
                        scenario,
                        source: source.clone(),
                    });
                    play.dispatch(PlaybackAction::Show {
                        plan: Rc::new(plan),
                        source,
                        scenario: for_scenario,
                    });
                }
                Err(message) => dispatch.emit(Action::ImportFailed(message)),
            },
        )
    };
    // While the planner works, one frame loop gives it a slice per frame.
    {
        let plan = planner.dispatcher();
        use_effect_with(planner.is_active(), move |&active| {
            let frames =
                active.then(|| FrameLoop::start(move |_| plan.dispatch(PlannerAction::Frame)));
            move || drop(frames)
        });
    }
    // While a plan is live, each edit of a small scenario replans at once, so dragging a
    // wall shows the new plan as you drag.
    {
        let plan = planner.dispatcher();
        let replan = replans_live(&planner, &editor.scenario).then(|| editor.scenario.clone());
        use_effect_with(replan, move |replan| {
            if let Some(scenario) = replan {
                plan.dispatch(PlannerAction::Start(scenario.clone(), Mode::Running));
            }
        });
    }
    // A plan found is played back on the scenario it was planned for.
    {
        let play = playback.dispatcher();
        let found = planner
            .result
            .clone()
            .and_then(Result::ok)
            .zip(planner.scenario.clone());
        use_effect_with(found, move |found| {
            if let Some((plan, scenario)) = found {
                play.dispatch(PlaybackAction::Show {
                    plan: plan.clone(),
                    source: "planned in the browser".into(),
                    scenario: scenario.clone(),
                });
            }
        });
    }
    // While playing, one frame loop advances the time; it stops when play-back pauses.
    {
        let play = playback.dispatcher();
        use_effect_with(playback.playing, move |&playing| {
            let frames = playing
                .then(|| FrameLoop::start(move |now| play.dispatch(PlaybackAction::Frame(now))));
            move || drop(frames)
        });
    }
    let on_export_stages = editor
        .scenario
        .agents
        .iter()
        .any(|a| !a.fetch.is_empty())
        .then(|| {
            let (plan, scenario, dispatch) = (
                shown_plan.clone(),
                editor.scenario.clone(),
                dispatch.clone(),
            );
            Callback::from(move |_| {
                let Some(plan) = &plan else { return };
                let result = scenario_files::to_stage_files(&scenario, plan).and_then(|files| {
                    files.iter().try_for_each(|(name, text)| {
                        browser::download(name, "application/x-yaml", text)
                    })
                });
                if let Err(m) = result {
                    dispatch.emit(Action::ImportFailed(format!("stage files: {m}")));
                }
            })
        });
    let on_export_plan = {
        let (plan, dispatch) = (shown_plan.clone(), dispatch.clone());
        // The planner's statistics belong to the plan shown only if it is the one it found.
        let found = shown_plan
            .as_ref()
            .and_then(|shown| planner.statistics_of(shown))
            .map(|(algo, st)| (algo, st.clone(), planner.elapsed_ms / 1000.0));
        Callback::from(move |_| {
            let Some(plan) = &plan else { return };
            let record = found.as_ref().map(|(algorithm, statistics, runtime_s)| {
                scenario_files::PlanningRecord {
                    algorithm,
                    statistics,
                    runtime_s: *runtime_s,
                }
            });
            if let Err(m) = browser::download(
                "cbs_output.yaml",
                "application/x-yaml",
                &scenario_files::to_cbs_output(plan, record),
            ) {
                dispatch.emit(Action::ImportFailed(m));
            }
        })
    };
    let on_error = dispatch.reform(Action::ImportFailed);
    let on_example = dispatch.reform(|i: usize| {
        let ex = &EXAMPLES[i];
        match scenario_files::import(&[TextFile {
            name: ex.file.into(),
            text: ex.yaml.into(),
        }]) {
            Ok((scenario, _)) => Action::Load {
                scenario,
                source: ex.title.into(),
            },
            Err(message) => Action::ImportFailed(format!("example {}: {message}", ex.title)),
        }
    });
    let on_export_env = {
        let (scenario, dispatch) = (editor.scenario.clone(), dispatch.clone());
        Callback::from(move |_| {
            if let Err(m) = browser::download(
                "env.yaml",
                "application/x-yaml",
                &scenario_files::to_env_yaml(&scenario),
            ) {
                dispatch.emit(Action::ImportFailed(m));
            }
        })
    };
    let on_export_svg = {
        let (grid_ref, dispatch) = (grid_ref.clone(), dispatch.clone());
        Callback::from(move |_| {
            let result = standalone_svg(&grid_ref)
                .ok_or_else(|| "could not export the SVG: the grid is not on the page".to_owned())
                .and_then(|svg| browser::download("planlab-grid.svg", "image/svg+xml", &svg));
            if let Err(m) = result {
                dispatch.emit(Action::ImportFailed(m));
            }
        })
    };
    let on_share = {
        let (scenario, share_url) = (editor.scenario.clone(), share_url.clone());
        Callback::from(move |_| {
            let yaml = scenario_files::to_env_yaml(&scenario);
            if let Some(url) = browser::url_with_hash(SHARE_PARAMETER, &yaml) {
                browser::replace_url(&url);
                browser::copy_to_clipboard(&url);
                share_url.set(Some(url.into()));
            }
        })
    };

    let ondragover = Callback::from(|e: DragEvent| e.prevent_default());
    let ondrop = {
        let (on_files, on_error) = (on_files.clone(), on_error.clone());
        Callback::from(move |e: DragEvent| {
            e.prevent_default();
            let Some(files) = e.data_transfer().and_then(|d| d.files()) else {
                return;
            };
            let (on_files, on_error) = (on_files.clone(), on_error.clone());
            spawn_local(async move {
                match browser::read_files(files).await {
                    Ok(read) if !read.is_empty() => on_files.emit(read),
                    Ok(_) => {}
                    Err(m) => on_error.emit(m),
                }
            });
        })
    };

    let help_dispatch = {
        let help = help.dispatcher();
        Callback::from(move |a: HelpAction| help.dispatch(a))
    };
    let grid = &editor.scenario.grid;
    html! {
        <div class="app">
            <header class="app-header">
                <h1>{ "planlab" }<span class="tagline">{ " multi-robot path planning playground" }</span></h1>
                <p class="source" title="Where this scenario came from">
                    { &editor.source }{ format!(" · {} × {} · {} robot{}", grid.width(), grid.height(),
                        editor.scenario.agents.len(), if editor.scenario.agents.len() == 1 { "" } else { "s" }) }
                </p>
                <button class="help-button" title="Keyboard shortcuts (?)" aria-label="Keyboard shortcuts"
                        onclick={help_dispatch.reform(|_: MouseEvent| HelpAction::Open)}>{ "?" }</button>
            </header>
            <Toolbar tool={editor.tool} can_undo={editor.can_undo()} can_redo={editor.can_redo()}
                     width={grid.width()} height={grid.height()} dispatch={dispatch.clone()}
                     {on_example} />
            <main class="workspace">
                <div class={classes!("stage", shown_plan.is_some().then_some("with-timeline"))} {ondragover} {ondrop}>
                    if let Some(message) = &editor.import_error {
                        <div class="import-error" role="alert">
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
                    if planner_current && planner.tree_len() > 0 {
                        <section class="panel ct-panel" aria-label="Constraint tree">
                            <div class="panel-head">
                                <h2>{ "Constraint tree" }</h2>
                                <span class="note">{ "click a node to see its paths and conflict" }</span>
                            </div>
                            <CtTree tree={Rc::new(grid_ct_nodes(&editor.scenario, &planner.drawn_tree))} total={planner.tree_len()}
                                    expanded={planner.expanded.filter(|&id| (id as usize) < DRAWN_NODES)} picked={planner.picked}
                                    focal={planner.focal.clone()}
                                    on_pick={{
                                        let d = planner.dispatcher();
                                        Callback::from(move |id: u32| d.dispatch(PlannerAction::Pick(id)))
                                    }} />
                            if let Some(node) = planner.shown_node() {
                                <NodeDetails constraints={planner.constraints_at(node.view.id)} {node}
                                             scenario={editor.scenario.clone()} search={planner.node_search.clone()}
                                             on_show_search={{
                                                 let d = planner.dispatcher();
                                                 Callback::from(move |id: u32| d.dispatch(PlannerAction::ShowSearch(id)))
                                             }} />
                            }
                        </section>
                    }
                    <p class="tool-hint">{ format!("{}: {}", editor.tool.label(), editor.tool.hint()) }</p>
                </div>
                <aside class="sidebar">
                    <Problems problems={problems} dispatch={dispatch.clone()} />
                    <PlannerPanel planner={(*planner).clone()} scenario={editor.scenario.clone()} dispatch={{
                        let d = planner.dispatcher();
                        Callback::from(move |a: PlannerAction| d.dispatch(a))
                    }} />
                    if let Some(plan) = &shown_plan {
                        <Stats plan={plan.clone()} source={playback.source.clone()} on_export={on_export_plan} {on_export_stages} />
                    }
                    <RobotList scenario={editor.scenario.clone()} selected={editor.selected} dispatch={dispatch.clone()} />
                    <FilesPanel {on_files} {on_error} {on_export_env} {on_export_svg} {on_share}
                                share_url={(*share_url).clone()} />
                    <Legend />
                </aside>
            </main>
            <MotionPanel scenario={editor.scenario.clone()} playground_plan={shown_plan.clone()} />
            <section class="planner-panels" aria-label="Continuous planners">
                <RrtPanel scenario={editor.scenario.clone()} />
                <ContinuousCbsPanel scenario={editor.scenario.clone()} on_plan={{
                    let play = playback.dispatcher();
                    Callback::from(move |(plan, scenario)| play.dispatch(PlaybackAction::Show {
                        plan,
                        source: "continuous CBS in the browser".into(),
                        scenario,
                    }))
                }} />
                <ComparatorPanel scenario={editor.scenario.clone()} />
            </section>
            if help.0 {
                <HelpOverlay on_close={help_dispatch.reform(|_: ()| HelpAction::Close)} />
            }
        </div>
    }
}

fn browser_window() -> web_sys::Window {
    web_sys::window().expect("the playground runs in a browser window")
}

/// What a key press asks for, outside text fields.
enum KeyCommand {
    Edit(Action),
    Play(PlaybackAction),
    ToggleHelp,
    Escape,
}

fn key_command(e: &KeyboardEvent) -> Option<KeyCommand> {
    let key = e.key();
    if key == "Escape" {
        return Some(KeyCommand::Escape);
    }
    let in_text_field = e
        .target()
        .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
        .is_some_and(|el| matches!(el.tag_name().as_str(), "INPUT" | "TEXTAREA" | "SELECT"));
    if in_text_field || e.alt_key() {
        return None;
    }
    if e.ctrl_key() || e.meta_key() {
        return match key.to_lowercase().as_str() {
            "z" if e.shift_key() => Some(KeyCommand::Edit(Action::Redo)),
            "z" => Some(KeyCommand::Edit(Action::Undo)),
            "y" => Some(KeyCommand::Edit(Action::Redo)),
            _ => None,
        };
    }
    let edit = |a| Some(KeyCommand::Edit(a));
    let play = |a| Some(KeyCommand::Play(a));
    let on_grid = e
        .target()
        .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
        .is_some_and(|el| {
            el.get_attribute("class")
                .is_some_and(|c| c.split_whitespace().any(|c| c == "grid-view"))
        });
    // Arrows, Enter and space on the focused grid move its cursor and apply the tool.
    if on_grid
        && matches!(
            key.as_str(),
            "ArrowLeft" | "ArrowRight" | "ArrowUp" | "ArrowDown" | "Enter" | " "
        )
    {
        return None;
    }
    let on_button = e
        .target()
        .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
        .is_some_and(|el| el.tag_name() == "BUTTON");
    match key.as_str() {
        "?" => Some(KeyCommand::ToggleHelp),
        // Space on a focused button presses that button, as everywhere.
        " " if !on_button => play(PlaybackAction::TogglePlay),
        "ArrowLeft" => play(PlaybackAction::Step(-1)),
        "ArrowRight" => play(PlaybackAction::Step(1)),
        "ArrowUp" => play(PlaybackAction::Faster),
        "ArrowDown" => play(PlaybackAction::Slower),
        "r" => play(PlaybackAction::Reset),
        "a" => edit(Action::AddRobot),
        "c" => edit(Action::ClearWalls),
        "Delete" => edit(Action::RemoveSelectedRobot),
        k => {
            let mut chars = k.chars();
            let (Some(c), None) = (chars.next(), chars.next()) else {
                return None;
            };
            if let Some(tool) = Tool::from_key(c) {
                return edit(Action::SetTool(tool));
            }
            let digit = c.to_digit(10).filter(|&d| d >= 1)?;
            edit(Action::SelectRobot(digit as usize - 1))
        }
    }
}

/// The grid's SVG as a file of its own: pixel size set, keyboard cursor left out.
fn standalone_svg(grid_ref: &NodeRef) -> Option<String> {
    let svg: web_sys::Element = grid_ref.cast()?;
    let copy: web_sys::Element = svg.clone_node_with_deep(true).ok()?.dyn_into().ok()?;
    let cells_wide: f64 = svg.get_attribute("data-width")?.parse().ok()?;
    let cells_high: f64 = svg.get_attribute("data-height")?.parse().ok()?;
    let scale = 48.0;
    copy.set_attribute(
        "width",
        &format!("{}", ((cells_wide + 1.0) * scale).round()),
    )
    .ok()?;
    copy.set_attribute(
        "height",
        &format!("{}", ((cells_high + 1.0) * scale).round()),
    )
    .ok()?;
    for attr in ["tabindex", "role", "aria-label", "class"] {
        let _ = copy.remove_attribute(attr);
    }
    let cursors = copy.query_selector_all(".cursor").ok()?;
    for i in 0..cursors.length() {
        if let Some(node) = cursors.item(i) {
            if let Some(parent) = node.parent_node() {
                let _ = parent.remove_child(&node);
            }
        }
    }
    Some(format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{}\n",
        copy.outer_html()
    ))
}
