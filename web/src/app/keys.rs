//! The playground's keys outside text fields: editing tools and undo, play-back, modes and
//! presentation, the help list. One window listener, installed once, turns a key into an
//! action for the reducer it belongs to.

use crate::components::help_overlay::{HelpAction, HelpVisible};
use crate::editor::{Action, Editor, Tool};
use crate::playback::{Playback, PlaybackAction};
use crate::view_mode::{Mode, PageView, ViewAction};
use gloo_events::{EventListener, EventListenerOptions};
use wasm_bindgen::JsCast;
use web_sys::KeyboardEvent;
use yew::prelude::*;

/// Listens for the playground's keys while the app is mounted.
#[hook]
pub fn use_keys(
    editor: UseReducerDispatcher<Editor>,
    help: UseReducerDispatcher<HelpVisible>,
    play: UseReducerDispatcher<Playback>,
    view: UseReducerDispatcher<PageView>,
) {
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
                    KeyCommand::View(a) => view.dispatch(a),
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

fn browser_window() -> web_sys::Window {
    web_sys::window().expect("the playground runs in a browser window")
}

/// What a key press asks for, outside text fields.
enum KeyCommand {
    Edit(Action),
    Play(PlaybackAction),
    View(ViewAction),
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
    // Shift+digit: the key's text depends on the keyboard layout ("!" or "1"), its code not.
    if e.shift_key() {
        if let Some(mode) = e
            .code()
            .strip_prefix("Digit")
            .and_then(|d| d.parse().ok())
            .and_then(Mode::from_number)
        {
            return Some(KeyCommand::View(ViewAction::Show(mode)));
        }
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
        "p" => Some(KeyCommand::View(ViewAction::TogglePresenting)),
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
