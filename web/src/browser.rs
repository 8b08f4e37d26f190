//! The few browser services the playground uses (files, downloads, localStorage, the URL),
//! each wrapped once so components deal in Rust strings and results, not JS values.

use wasm_bindgen::JsCast;
use web_sys::{Blob, BlobPropertyBag, HtmlAnchorElement, Url};

/// A file the user gave us, read as text.
#[derive(Clone, Debug, PartialEq)]
pub struct TextFile {
    pub name: String,
    pub text: String,
}

/// Reads every file of a picker or a drop as UTF-8 text; the error names the file that
/// could not be read or is not text, with the core's position of the first bad byte.
pub async fn read_files(files: web_sys::FileList) -> Result<Vec<TextFile>, String> {
    let mut read = Vec::new();
    for i in 0..files.length() {
        let Some(file) = files.get(i) else { continue };
        let file = gloo_file::File::from(file);
        let name = file.name();
        // The core's size cap, checked before the file is read into memory.
        let size = usize::try_from(file.size()).unwrap_or(usize::MAX);
        planlab::io::guard::check_size(size).map_err(|e| format!("{name}: {e}"))?;
        let bytes = gloo_file::futures::read_as_bytes(&file)
            .await
            .map_err(|e| format!("{name}: could not be read ({e})"))?;
        let text = planlab::io::decode(&bytes)
            .map_err(|e| format!("{name}: {e}"))?
            .to_owned();
        read.push(TextFile { name, text });
    }
    Ok(read)
}

/// Offers `text` as a download named `file_name`.
pub fn download(file_name: &str, mime: &str, text: &str) -> Result<(), String> {
    let fail = |what: &str| format!("could not download {file_name}: {what}");
    let parts = js_sys::Array::of1(&text.into());
    let options = BlobPropertyBag::new();
    options.set_type(mime);
    let blob =
        Blob::new_with_str_sequence_and_options(&parts, &options).map_err(|_| fail("no Blob"))?;
    let url = Url::create_object_url_with_blob(&blob).map_err(|_| fail("no object URL"))?;
    let document = document().ok_or_else(|| fail("no document"))?;
    let anchor: HtmlAnchorElement = document
        .create_element("a")
        .map_err(|_| fail("no link"))?
        .dyn_into()
        .map_err(|_| fail("no link"))?;
    anchor.set_href(&url);
    anchor.set_download(file_name);
    anchor.click();
    // The click has started the download; the URL is no longer needed.
    let _ = Url::revoke_object_url(&url);
    Ok(())
}

fn document() -> Option<web_sys::Document> {
    web_sys::window()?.document()
}

fn local_storage() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok()?
}

pub fn load_stored(key: &str) -> Option<String> {
    local_storage()?.get_item(key).ok()?
}

/// Saves `value`; a full or disabled storage is not an error worth showing (the scenario is
/// still on screen), so it is ignored.
pub fn store(key: &str, value: &str) {
    if let Some(storage) = local_storage() {
        let _ = storage.set_item(key, value);
    }
}

/// The URL fragment after `#`, decoded.
pub fn hash_parameter(name: &str) -> Option<String> {
    let hash = web_sys::window()?.location().hash().ok()?;
    let query = hash.strip_prefix('#')?;
    query.split('&').find_map(|pair| {
        let (key, value) = pair.split_once('=')?;
        (key == name)
            .then(|| js_sys::decode_uri_component(value).ok())
            .flatten()
            .map(String::from)
    })
}

/// The page's address with `#name=value` as fragment, value encoded.
pub fn url_with_hash(name: &str, value: &str) -> Option<String> {
    let location = web_sys::window()?.location();
    let base = format!(
        "{}{}{}",
        location.origin().ok()?,
        location.pathname().ok()?,
        location.search().ok()?
    );
    let encoded: String = js_sys::encode_uri_component(value).into();
    Some(format!("{base}#{name}={encoded}"))
}

/// The address's query string, `?` included ("" when there is none).
pub fn location_search() -> String {
    web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default()
}

/// The page's address with `query` (starting with `?`) in place of its query string, the
/// fragment kept (a shared scenario stays in it).
pub fn url_with_query(query: &str) -> Option<String> {
    let location = web_sys::window()?.location();
    Some(format!(
        "{}{}{query}{}",
        location.origin().ok()?,
        location.pathname().ok()?,
        location.hash().ok()?
    ))
}

/// Replaces the address bar's URL without reloading or adding a history entry.
pub fn replace_url(url: &str) {
    if let Some(history) = web_sys::window().and_then(|w| w.history().ok()) {
        let _ = history.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(url));
    }
}

/// Puts `text` on the clipboard, where the browser allows it (it may not, e.g. headless).
pub fn copy_to_clipboard(text: &str) {
    if let Some(window) = web_sys::window() {
        let _ = window.navigator().clipboard().write_text(text);
    }
}

/// Scrolls the page just enough that `element` is in view (a message that appears far from
/// where the user is looking, e.g. above the files panel they pasted into).
pub fn bring_into_view(element: &web_sys::Element) {
    let options = web_sys::ScrollIntoViewOptions::new();
    options.set_block(web_sys::ScrollLogicalPosition::Nearest);
    element.scroll_into_view_with_scroll_into_view_options(&options);
}

/// Milliseconds since the page (or the planner's worker) started, for time budgets and
/// timings.
pub fn now_ms() -> f64 {
    // `performance` is read off the global object, so the clock also runs in the planner's
    // worker, which has no `window`.
    js_sys::Reflect::get(&js_sys::global(), &"performance".into())
        .ok()
        .and_then(|p| p.dyn_into::<web_sys::Performance>().ok())
        .map_or(0.0, |p| p.now())
}
