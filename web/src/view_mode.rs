//! What the page shows: one mode at a time (edit, grid planners, RRT/RRT*, continuous CBS,
//! robots in motion, NMPC, compare), each its arena with its controls and detail view beside
//! it, and a presentation switch for projectors. Every panel stays mounted whichever mode is
//! shown (a run in one mode goes on while another is looked at); the stylesheet shows the
//! panels of `data-mode` on the app (static/style.css, "Modes"). The address bar keeps both
//! (`?mode=rrt&present`), so a reload or a bookmark opens the same view.

use crate::browser;
use std::rc::Rc;
use yew::prelude::*;

/// One of the page's modes, in the order of the tabs and of their keys (Shift+1 …).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Edit,
    Grid,
    Rrt,
    ContinuousCbs,
    Motion,
    Nmpc,
    Compare,
}

impl Mode {
    pub const ALL: [Mode; 7] = [
        Mode::Edit,
        Mode::Grid,
        Mode::Rrt,
        Mode::ContinuousCbs,
        Mode::Motion,
        Mode::Nmpc,
        Mode::Compare,
    ];

    /// The page opens here: the example is loaded and ready to plan.
    pub const DEFAULT: Mode = Mode::Grid;

    /// Its name in the URL, in `data-mode` and in the stylesheet.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Edit => "edit",
            Mode::Grid => "grid",
            Mode::Rrt => "rrt",
            Mode::ContinuousCbs => "ccbs",
            Mode::Motion => "motion",
            Mode::Nmpc => "nmpc",
            Mode::Compare => "compare",
        }
    }

    /// The tab's text.
    pub fn label(self) -> &'static str {
        match self {
            Mode::Edit => "Edit",
            Mode::Grid => "Grid planners",
            Mode::Rrt => "RRT / RRT*",
            Mode::ContinuousCbs => "Continuous CBS",
            Mode::Motion => "Robots in motion",
            Mode::Nmpc => "NMPC",
            Mode::Compare => "Compare",
        }
    }

    /// What the mode is for, as the tab's tooltip and in the keys' list.
    pub fn hint(self) -> &'static str {
        match self {
            Mode::Edit => "walls, robots, fetch points and goals; files",
            Mode::Grid => "A*, CBS, EECBS, prioritised: step through the constraint tree",
            Mode::Rrt => "grow one robot's RRT or RRT* tree",
            Mode::ContinuousCbs => "CBS over RRT / RRT* roadmaps in continuous time",
            Mode::Motion => "roll a plan out with the robots' P+D controller, score it",
            Mode::Nmpc => "drive the robots with nonlinear model-predictive control",
            Mode::Compare => "every planner on this scenario, side by side",
        }
    }

    pub fn from_name(name: &str) -> Option<Mode> {
        Mode::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The digit that, with Shift, switches to this mode (1 for the first tab).
    pub fn number(self) -> u32 {
        Mode::ALL.iter().position(|&m| m == self).unwrap_or(0) as u32 + 1
    }

    pub fn from_number(n: u32) -> Option<Mode> {
        Mode::ALL.get((n as usize).checked_sub(1)?).copied()
    }
}

/// The mode shown and whether the page is in presentation mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PageView {
    pub mode: Mode,
    pub presenting: bool,
}

pub enum ViewAction {
    Show(Mode),
    TogglePresenting,
}

impl Reducible for PageView {
    type Action = ViewAction;

    fn reduce(self: Rc<Self>, action: ViewAction) -> Rc<Self> {
        let next = match action {
            ViewAction::Show(mode) => PageView { mode, ..*self },
            ViewAction::TogglePresenting => PageView {
                presenting: !self.presenting,
                ..*self
            },
        };
        Rc::new(next)
    }
}

impl PageView {
    /// The view the address bar asks for (`?mode=…&present`), else the default mode.
    pub fn from_query(query: &str) -> PageView {
        let mut view = PageView {
            mode: Mode::DEFAULT,
            presenting: false,
        };
        for pair in query.trim_start_matches('?').split('&') {
            match pair.split_once('=') {
                Some(("mode", name)) => view.mode = Mode::from_name(name).unwrap_or(view.mode),
                None if pair == "present" => view.presenting = true,
                _ => {}
            }
        }
        view
    }

    /// The query string that brings this view back.
    pub fn query(self) -> String {
        let present = if self.presenting { "&present" } else { "" };
        format!("?mode={}{present}", self.mode.name())
    }
}

/// The page's view, read from the address bar once and written back to it on every change
/// (replacing the entry: switching modes is not navigation worth a Back press).
#[hook]
pub fn use_page_view() -> UseReducerHandle<PageView> {
    let view = use_reducer(|| PageView::from_query(&browser::location_search()));
    use_effect_with(*view, |view| {
        if let Some(url) = browser::url_with_query(&view.query()) {
            browser::replace_url(&url);
        }
    });
    view
}

#[derive(Properties, PartialEq)]
pub struct ModeTabsProps {
    pub view: PageView,
    pub dispatch: Callback<ViewAction>,
}

/// The mode tabs and the presentation switch, in the header.
#[function_component]
pub fn ModeTabs(props: &ModeTabsProps) -> Html {
    let current = props.view.mode;
    html! {
        <nav class="mode-tabs" role="tablist" aria-label="Modes">
            { for Mode::ALL.into_iter().map(|mode| {
                let chosen = mode == current;
                html! {
                    <button role="tab" class={classes!("mode-tab", chosen.then_some("chosen"))}
                            data-mode={mode.name()} aria-selected={chosen.to_string()}
                            title={format!("{} (Shift+{})", mode.hint(), mode.number())}
                            onclick={props.dispatch.reform(move |_: MouseEvent| ViewAction::Show(mode))}>
                        { mode.label() }
                    </button>
                }
            }) }
            <button class={classes!("present-toggle", props.view.presenting.then_some("chosen"))}
                    aria-pressed={props.view.presenting.to_string()}
                    title="Presentation mode: large text and lines for a projector, editing hidden (p)"
                    onclick={props.dispatch.reform(|_: MouseEvent| ViewAction::TogglePresenting)}>
                { "Present" }
            </button>
        </nav>
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    // The front end's unit tests run in headless Chromium, as its other tests do: a plain
    // #[test] is never run on wasm32.
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_query_brings_the_view_back() {
        for mode in Mode::ALL {
            for presenting in [false, true] {
                let view = PageView { mode, presenting };
                assert_eq!(PageView::from_query(&view.query()), view);
            }
        }
    }

    #[test]
    fn an_unknown_or_missing_mode_opens_the_default() {
        assert_eq!(PageView::from_query("").mode, Mode::DEFAULT);
        assert_eq!(PageView::from_query("?mode=nope").mode, Mode::DEFAULT);
        assert!(!PageView::from_query("?mode=rrt").presenting);
        assert_eq!(PageView::from_query("?x=1&mode=nmpc").mode, Mode::Nmpc);
    }

    #[test]
    fn numbers_follow_the_tabs() {
        for (i, mode) in Mode::ALL.into_iter().enumerate() {
            assert_eq!(mode.number(), i as u32 + 1);
            assert_eq!(Mode::from_number(mode.number()), Some(mode));
        }
        assert_eq!(Mode::from_number(0), None);
        assert_eq!(Mode::from_number(8), None);
    }
}
