//! The editing tools and commands, each a button with its key in the tooltip: the five grid
//! tools, undo / redo, clear, resize and the example scenarios.

use crate::editor::{Action, Tool};
use crate::examples::EXAMPLES;
use planlab::grid::MAX_SIDE;
use web_sys::HtmlInputElement;
use yew::prelude::*;

#[derive(Properties, PartialEq)]
pub struct ToolbarProps {
    pub tool: Tool,
    pub can_undo: bool,
    pub can_redo: bool,
    pub width: u32,
    pub height: u32,
    pub dispatch: Callback<Action>,
    /// Loads the example with this index in [`EXAMPLES`].
    pub on_example: Callback<usize>,
}

#[function_component]
pub fn Toolbar(props: &ToolbarProps) -> Html {
    let dispatch = &props.dispatch;
    let width_ref = use_node_ref();
    let height_ref = use_node_ref();
    let resize = {
        let (dispatch, width_ref, height_ref) =
            (dispatch.clone(), width_ref.clone(), height_ref.clone());
        Callback::from(move |e: SubmitEvent| {
            e.prevent_default();
            let value = |r: &NodeRef| {
                r.cast::<HtmlInputElement>()
                    .and_then(|i| i.value().trim().parse::<u32>().ok())
            };
            if let (Some(width), Some(height)) = (value(&width_ref), value(&height_ref)) {
                dispatch.emit(Action::Resize { width, height });
            }
        })
    };
    let example = {
        let on_example = props.on_example.clone();
        Callback::from(move |e: Event| {
            let Some(select) = e.target_dyn_into::<web_sys::HtmlSelectElement>() else {
                return;
            };
            if let Ok(i) = select.value().parse::<usize>() {
                on_example.emit(i);
            }
            // Back to the prompt, so picking the same example again reloads it.
            select.set_value("");
        })
    };
    html! {
        <nav class="toolbar" aria-label="Editing tools">
            <div class="tool-group" role="group" aria-label="Grid tools">
            { for Tool::ALL.into_iter().map(|tool| {
                let active = tool == props.tool;
                html! {
                    <button class={classes!("tool", active.then_some("active"))}
                            data-tool={tool.label().to_lowercase()}
                            aria-pressed={active.to_string()}
                            aria-label={tool.label()} aria-keyshortcuts={tool.key().to_string()}
                            title={format!("{} — {} ({})", tool.label(), tool.hint(), tool.key())}
                            onclick={dispatch.reform(move |_: MouseEvent| Action::SetTool(tool))}>
                        { tool.label() }<kbd>{ tool.key() }</kbd>
                    </button>
                }
            }) }
            </div>
            <div class="tool-group" role="group" aria-label="History">
                <button data-cmd="undo" disabled={!props.can_undo} title="Undo (Ctrl+Z)"
                        onclick={dispatch.reform(|_: MouseEvent| Action::Undo)}>{ "↶ Undo" }</button>
                <button data-cmd="redo" disabled={!props.can_redo} title="Redo (Ctrl+Shift+Z)"
                        onclick={dispatch.reform(|_: MouseEvent| Action::Redo)}>{ "↷ Redo" }</button>
                <button data-cmd="clear" title="Remove every wall (c)"
                        onclick={dispatch.reform(|_: MouseEvent| Action::ClearWalls)}>{ "Clear walls" }</button>
            </div>
            <form class="tool-group resize" onsubmit={resize} aria-label="Grid size">
                <label>{ "W" }<input ref={width_ref} type="number" min="1" max={MAX_SIDE.to_string()}
                    value={props.width.to_string()} aria-label="Grid width" name="width" /></label>
                <label>{ "H" }<input ref={height_ref} type="number" min="1" max={MAX_SIDE.to_string()}
                    value={props.height.to_string()} aria-label="Grid height" name="height" /></label>
                <button type="submit" title="Resize the grid, keeping walls and robots">{ "Resize" }</button>
            </form>
            <label class="tool-group examples">
                <span class="visually-hidden">{ "Example scenarios" }</span>
                <select onchange={example} aria-label="Load an example scenario">
                    <option value="" selected=true>{ "Examples…" }</option>
                    { for EXAMPLES.iter().enumerate().map(|(i, ex)| html! {
                        <option value={i.to_string()}>{ ex.title }</option>
                    }) }
                </select>
            </label>
        </nav>
    }
}
