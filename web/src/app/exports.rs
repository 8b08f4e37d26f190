//! The playground's downloads (env.yaml, cbs_output.yaml with the planner's statistics, the
//! per-stage files, an SVG of the grid) and its share link, as callbacks for the panels that
//! offer them. A download that fails says so through the editor's error line.

use crate::app::SHARE_PARAMETER;
use crate::browser;
use crate::editor::Action;
use crate::planner::Planner;
use crate::scenario_files;
use planlab::plan::Plan;
use planlab::scenario::Scenario;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use yew::prelude::*;

/// The callbacks of every download and of the share link.
pub struct Exports {
    pub on_export_env: Callback<()>,
    pub on_export_svg: Callback<()>,
    pub on_export_plan: Callback<()>,
    /// Offered only when a robot has fetch points (else there are no stages).
    pub on_export_stages: Option<Callback<()>>,
    pub on_share: Callback<()>,
}

/// The exports of `scenario` and of the plan shown on it (`plan`), for the page whose grid
/// is `grid_ref`; `share_url` shows the link made.
pub fn exports(
    scenario: &Rc<Scenario>,
    plan: &Option<Rc<Plan>>,
    planner: &Planner,
    dispatch: &Callback<Action>,
    grid_ref: &NodeRef,
    share_url: &UseStateHandle<Option<AttrValue>>,
) -> Exports {
    let on_export_stages = scenario
        .agents
        .iter()
        .any(|a| !a.fetch.is_empty())
        .then(|| {
            let (plan, scenario, dispatch) = (plan.clone(), scenario.clone(), dispatch.clone());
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
        let (plan, dispatch) = (plan.clone(), dispatch.clone());
        // The planner's statistics belong to the plan shown only if it is the one it found.
        let found = plan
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
    let on_export_env = {
        let (scenario, dispatch) = (scenario.clone(), dispatch.clone());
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
        let (scenario, share_url) = (scenario.clone(), share_url.clone());
        Callback::from(move |_| {
            let yaml = scenario_files::to_env_yaml(&scenario);
            if let Some(url) = browser::url_with_hash(SHARE_PARAMETER, &yaml) {
                browser::replace_url(&url);
                browser::copy_to_clipboard(&url);
                share_url.set(Some(url.into()));
            }
        })
    };

    Exports {
        on_export_env,
        on_export_svg,
        on_export_plan,
        on_export_stages,
        on_share,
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
