//! Getting scenarios in and out: open files (a scenario, a map plus an agents file, a
//! two-stage pair, a MovingAI map plus scen), paste YAML, download env.yaml or the SVG, and
//! share a link. Reading happens here; what the text means is the core's business, decided
//! by the app.

use crate::browser::{read_files, TextFile};
use web_sys::{HtmlInputElement, HtmlTextAreaElement};
use yew::platform::spawn_local;
use yew::prelude::*;

#[derive(Properties, PartialEq)]
pub struct FilesPanelProps {
    /// Files that were read, to be imported together.
    pub on_files: Callback<Vec<TextFile>>,
    /// A file could not even be read.
    pub on_error: Callback<String>,
    pub on_export_env: Callback<()>,
    pub on_export_svg: Callback<()>,
    pub on_share: Callback<()>,
    /// The last share link, shown so it can be copied by hand too.
    pub share_url: Option<AttrValue>,
}

#[function_component]
pub fn FilesPanel(props: &FilesPanelProps) -> Html {
    let paste_ref = use_node_ref();
    let onchange = {
        let (on_files, on_error) = (props.on_files.clone(), props.on_error.clone());
        Callback::from(move |e: Event| {
            let Some(input) = e.target_dyn_into::<HtmlInputElement>() else {
                return;
            };
            let Some(files) = input.files() else { return };
            let (on_files, on_error) = (on_files.clone(), on_error.clone());
            spawn_local(async move {
                match read_files(files).await {
                    Ok(read) if !read.is_empty() => on_files.emit(read),
                    Ok(_) => {}
                    Err(message) => on_error.emit(message),
                }
                // Let the same file be picked again after fixing it.
                input.set_value("");
            });
        })
    };
    let import_paste = {
        let (on_files, paste_ref) = (props.on_files.clone(), paste_ref.clone());
        Callback::from(move |_: MouseEvent| {
            if let Some(area) = paste_ref.cast::<HtmlTextAreaElement>() {
                let text = area.value();
                if !text.trim().is_empty() {
                    on_files.emit(vec![TextFile {
                        name: "pasted.yaml".into(),
                        text,
                    }]);
                }
            }
        })
    };
    html! {
        <section class="panel files" aria-label="Import and export">
            <h2>{ "Files" }</h2>
            <label class="file-pick button-like" title="Open scenario files (o)">
                { "Open files…" }
                <input id="file-input" type="file" multiple=true class="visually-hidden"
                       accept=".yaml,.yml,.map,.scen,.txt" {onchange} />
            </label>
            <p class="note">{ "or drop them on the grid. Two files: a map plus agents, a two-stage pair, or a MovingAI .map plus .scen." }</p>
            <details class="paste">
                <summary>{ "Paste YAML" }</summary>
                <textarea ref={paste_ref} rows="6" aria-label="Scenario YAML to import"
                          placeholder="agents:\n- name: 1\n  start: [0, 0]\n  goal: [9, 9]\nmap:\n  dimensions: [10, 10]\n  obstacles: []" />
                <button class="small" data-cmd="import-paste" onclick={import_paste}>{ "Import pasted text" }</button>
            </details>
            <div class="button-row">
                <button data-cmd="export-env" title="Download env.yaml (the lab's format)"
                        onclick={props.on_export_env.reform(|_: MouseEvent| ())}>{ "⇩ env.yaml" }</button>
                <button data-cmd="export-svg" title="Download the grid as SVG, for slides"
                        onclick={props.on_export_svg.reform(|_: MouseEvent| ())}>{ "⇩ SVG" }</button>
                <button data-cmd="share" title="Put the scenario into the address and copy the link"
                        onclick={props.on_share.reform(|_: MouseEvent| ())}>{ "Share link" }</button>
            </div>
            if let Some(url) = &props.share_url {
                <input class="share-url" readonly=true value={url.clone()} aria-label="Share link"
                       onfocus={Callback::from(|e: FocusEvent| {
                           if let Some(i) = e.target_dyn_into::<HtmlInputElement>() { i.select(); }
                       })} />
            }
        </section>
    }
}
