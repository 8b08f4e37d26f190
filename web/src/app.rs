//! The playground's root: holds the [`Editor`] state and hands each component the slice of it
//! that it draws plus a way to ask for a change. Everything that changes the scenario goes
//! through [`Editor::apply`]; the app only adds the browser side (keys, files, storage, URL).

use crate::browser::{self, TextFile};
use crate::components::comparator_panel::ComparatorPanel;
use crate::components::files_panel::FilesPanel;
use crate::components::grid_view::GridView;
use crate::components::help_overlay::{HelpAction, HelpOverlay, HelpVisible};
use crate::components::legend::Legend;
use crate::components::problems::Problems;
use crate::components::robot_list::RobotList;
use crate::components::rrt_panel::RrtPanel;
use crate::components::toolbar::Toolbar;
use crate::editor::{marker_position, problem_marker, Action, Editor, Tool};
use crate::examples::EXAMPLES;
use crate::scenario_files;
use gloo_events::{EventListener, EventListenerOptions};
use planlab::grid::Cell;
use planlab::scenario::Scenario;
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
        let (editor, help) = (editor.dispatcher(), help.dispatcher());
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
        let dispatch = dispatch.clone();
        Callback::from(move |files: Vec<TextFile>| {
            dispatch.emit(match scenario_files::import(&files) {
                Ok((scenario, source)) => Action::Load { scenario, source },
                Err(message) => Action::ImportFailed(message),
            })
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
                <div class="stage" {ondragover} {ondrop}>
                    if let Some(message) = &editor.import_error {
                        <div class="import-error" role="alert">
                            <strong>{ "Could not import: " }</strong>
                            <span class="message">{ message }</span>
                            <button class="small" aria-label="Dismiss"
                                    onclick={dispatch.reform(|_: MouseEvent| Action::DismissError)}>{ "×" }</button>
                        </div>
                    }
                    <GridView scenario={editor.scenario.clone()} problem_cells={problem_cells}
                              selected={editor.selected} node_ref={grid_ref}
                              on_press={dispatch.reform(Action::Press)}
                              on_hover={dispatch.reform(Action::Hover)}
                              on_release={dispatch.reform(|_: ()| Action::Release)} />
                    <p class="tool-hint">{ format!("{}: {}", editor.tool.label(), editor.tool.hint()) }</p>
                </div>
                <aside class="sidebar">
                    <Problems problems={problems} dispatch={dispatch.clone()} />
                    <RobotList scenario={editor.scenario.clone()} selected={editor.selected} dispatch={dispatch.clone()} />
                    <FilesPanel {on_files} {on_error} {on_export_env} {on_export_svg} {on_share}
                                share_url={(*share_url).clone()} />
                    <Legend />
                </aside>
            </main>
            <section class="planner-panels" aria-label="Continuous planners">
                <RrtPanel scenario={editor.scenario.clone()} />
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
    match key.as_str() {
        "?" => Some(KeyCommand::ToggleHelp),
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
