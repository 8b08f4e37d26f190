//! The "?" overlay: every key the playground answers to. Closed by Escape, "?" or its button.

use crate::editor::Tool;
use crate::view_mode::Mode;
use yew::prelude::*;

#[derive(Properties, PartialEq)]
pub struct HelpOverlayProps {
    pub on_close: Callback<()>,
}

/// The keys and what they do, in the order the overlay lists them.
pub fn key_table() -> Vec<(String, &'static str)> {
    let mut keys: Vec<(String, &'static str)> = Tool::ALL
        .into_iter()
        .map(|t| (t.key().to_string(), t.hint()))
        .collect();
    keys.extend([
        ("1 – 9".to_owned(), "select robot 1 to 9"),
        ("a".to_owned(), "add a robot"),
        ("Delete".to_owned(), "remove the selected robot"),
        ("c".to_owned(), "clear all walls"),
        ("Ctrl+Z".to_owned(), "undo"),
        ("Ctrl+Shift+Z, Ctrl+Y".to_owned(), "redo"),
        (
            "Arrow keys (grid focused)".to_owned(),
            "move the cell cursor",
        ),
        (
            "Enter, Space (grid focused)".to_owned(),
            "apply the tool at the cursor",
        ),
        (
            "Arrow keys, Home (tree focused)".to_owned(),
            "move the constraint tree's cursor: parent, first child, row; the root",
        ),
        (
            "Enter, Space, - + (tree focused)".to_owned(),
            "show the node under the cursor; fold, unfold its subtree",
        ),
        ("Space".to_owned(), "play or pause the plan"),
        ("← →".to_owned(), "step the plan back or forward"),
        ("↑ ↓".to_owned(), "play faster or slower"),
        ("r".to_owned(), "back to the plan's start"),
    ]);
    keys.extend(
        Mode::ALL
            .into_iter()
            .map(|m| (format!("Shift+{}", m.number()), m.label())),
    );
    keys.extend([
        ("p".to_owned(), "presentation mode on or off"),
        ("Tab".to_owned(), "move between controls"),
        ("?".to_owned(), "show or hide this list"),
        ("Escape".to_owned(), "close this list or an error"),
    ]);
    keys
}

#[function_component]
pub fn HelpOverlay(props: &HelpOverlayProps) -> Html {
    let close = props.on_close.reform(|_: MouseEvent| ());
    let button_ref = use_node_ref();
    {
        // Focus the close button so keyboard users land inside the dialog.
        let button_ref = button_ref.clone();
        use_effect_with((), move |_| {
            if let Some(b) = button_ref.cast::<web_sys::HtmlElement>() {
                let _ = b.focus();
            }
        });
    }
    html! {
        <div class="overlay" role="dialog" aria-modal="true" aria-labelledby="help-title">
            <div class="overlay-card">
                <div class="panel-head">
                    <h2 id="help-title">{ "Keyboard" }</h2>
                    <button ref={button_ref} class="small" onclick={close}>{ "Close (Esc)" }</button>
                </div>
                <table class="keys">
                    <tbody>
                    { for key_table().into_iter().map(|(key, what)| html! {
                        <tr><th scope="row"><kbd>{ key }</kbd></th><td>{ what }</td></tr>
                    }) }
                    </tbody>
                </table>
            </div>
        </div>
    }
}

/// Whether the overlay is open. A reducer rather than a plain state, so the window's key
/// listener (registered once) can toggle it without knowing the current value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HelpVisible(pub bool);

pub enum HelpAction {
    Open,
    Close,
    Toggle,
}

impl Reducible for HelpVisible {
    type Action = HelpAction;

    fn reduce(self: std::rc::Rc<Self>, action: HelpAction) -> std::rc::Rc<Self> {
        let open = match action {
            HelpAction::Open => true,
            HelpAction::Close => false,
            HelpAction::Toggle => !self.0,
        };
        if open == self.0 {
            self
        } else {
            std::rc::Rc::new(HelpVisible(open))
        }
    }
}
