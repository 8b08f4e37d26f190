//! The constraint-tree canvas's input and output beyond painting: the pointer (drag to
//! pan, click to pick or fold), the wheel (pan, Ctrl to zoom), and `ctGeometry()`, what was
//! drawn, for the end-to-end tests.

use super::canvas::{self, Drawn, Hit, View};
use super::{PAN_SLOP_PX, ZOOM_RANGE};
use gloo_events::{EventListener, EventListenerOptions};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::HtmlCanvasElement;
use yew::prelude::*;

/// Puts `ctGeometry()` on the canvas: what was drawn last as JSON (every box, edge and fold
/// button in CSS px from the canvas's corner, and each constraint line's measured extent),
/// for the end-to-end tests to check the picture rather than trust the layout.
#[hook]
pub fn use_geometry_report(canvas: &NodeRef, drawn: &Rc<RefCell<Drawn>>) {
    let (canvas, drawn) = (canvas.clone(), drawn.clone());
    use_effect_with((), move |_| {
        let el = canvas.cast::<HtmlCanvasElement>();
        let report = el.clone().map(|el| {
            Closure::<dyn Fn() -> String>::new(move || geometry_json(&el, &drawn.borrow()))
        });
        if let (Some(el), Some(report)) = (&el, &report) {
            let _ = js_sys::Reflect::set(el, &"ctGeometry".into(), report.as_ref());
        }
        move || drop(report)
    });
}

/// [`Drawn`] as JSON, with `labels`: where each box's constraint line starts and ends as
/// the canvas measures it (drawn no wider than the box leaves room for).
fn geometry_json(canvas: &HtmlCanvasElement, drawn: &Drawn) -> String {
    let ctx = crate::components::widgets::canvas::context(canvas);
    if let Some(ctx) = &ctx {
        ctx.set_font(&canvas::label_font(drawn.label_px));
    }
    let labels: Vec<serde_json::Value> = drawn
        .boxes
        .iter()
        .filter(|b| b.text && !b.constraint.is_empty())
        .filter_map(|b| {
            let room = b.w - 2.0 * canvas::BOX_PADDING * drawn.scale;
            let measured = ctx.as_ref()?.measure_text(&b.constraint).ok()?.width();
            let width = measured.min(room);
            let centre = b.x + b.w / 2.0;
            Some(serde_json::json!({
                "id": b.id, "l": centre - width / 2.0, "r": centre + width / 2.0,
                "bl": b.x, "br": b.x + b.w, "squeezed": measured > room,
            }))
        })
        .collect();
    let mut json = serde_json::to_value(drawn).unwrap_or_default();
    json["labels"] = labels.into();
    json.to_string()
}

/// Wheel over the tree pans it; with Ctrl (or a pinch, which the browser reports so) it
/// zooms about the pointer. Not passive, so the page does not scroll as well.
#[hook]
pub fn use_wheel(
    canvas: &NodeRef,
    view: View,
    zoom: &UseStateHandle<f64>,
    pan_to: &Callback<(f64, f64)>,
) {
    let (canvas, zoom, pan_to) = (canvas.clone(), zoom.clone(), pan_to.clone());
    use_effect_with(view, move |&view| {
        let listener = canvas.cast::<web_sys::Element>().map(|el| {
            let options = EventListenerOptions::enable_prevent_default();
            EventListener::new_with_options(&el, "wheel", options, move |e| {
                let Some(e) = e.dyn_ref::<web_sys::WheelEvent>() else {
                    return;
                };
                e.prevent_default();
                if e.ctrl_key() {
                    let next =
                        (*zoom * (-e.delta_y() / 300.0).exp()).clamp(ZOOM_RANGE.0, ZOOM_RANGE.1);
                    let at = (f64::from(e.offset_x()), f64::from(e.offset_y()));
                    pan_to.emit(view.zoomed(view.scale * next / *zoom, at).origin);
                    zoom.set(next);
                } else {
                    let (dx, dy) = (e.delta_x() / view.scale, e.delta_y() / view.scale);
                    pan_to.emit((view.origin.0 + dx, view.origin.1 + dy));
                }
            })
        });
        move || drop(listener)
    });
}

/// The pointer handlers of the canvas: a drag pans the tree, a press that does not move
/// is a click on what is under it.
pub struct Pointer {
    pub down: Callback<PointerEvent>,
    pub moved: Callback<PointerEvent>,
    pub up: Callback<PointerEvent>,
    pub cancel: Callback<PointerEvent>,
}

/// Where a press began: the pointer, its place, the view's origin then, and whether it has
/// moved far enough to be a pan.
struct Press {
    pointer: i32,
    from: (f64, f64),
    origin: (f64, f64),
    panning: bool,
}

/// Once a press moves, the canvas captures the pointer, so the release is not taken for a
/// click on the node where the drag began.
#[hook]
pub fn use_pointer(
    canvas: &NodeRef,
    view: View,
    drawn: &Rc<RefCell<Drawn>>,
    pan_to: Callback<(f64, f64)>,
    on_hit: Callback<Hit>,
) -> Pointer {
    let press = use_mut_ref(|| None::<Press>);
    let down = {
        let press = press.clone();
        Callback::from(move |e: PointerEvent| {
            if e.button() == 0 {
                *press.borrow_mut() = Some(Press {
                    pointer: e.pointer_id(),
                    from: (f64::from(e.client_x()), f64::from(e.client_y())),
                    origin: view.origin,
                    panning: false,
                });
            }
        })
    };
    let moved = {
        let (press, canvas) = (press.clone(), canvas.clone());
        Callback::from(move |e: PointerEvent| {
            let mut press = press.borrow_mut();
            let (Some(p), Some(el)) = (press.as_mut(), canvas.cast::<web_sys::Element>()) else {
                return;
            };
            let (dx, dy) = (
                f64::from(e.client_x()) - p.from.0,
                f64::from(e.client_y()) - p.from.1,
            );
            if !p.panning && dx.abs().max(dy.abs()) > PAN_SLOP_PX {
                p.panning = true;
                let _ = el.set_pointer_capture(p.pointer);
                let _ = el.class_list().add_1("panning");
            }
            if p.panning {
                pan_to.emit((p.origin.0 - dx / view.scale, p.origin.1 - dy / view.scale));
            }
        })
    };
    let up = {
        let (press, canvas, drawn) = (press.clone(), canvas.clone(), drawn.clone());
        Callback::from(move |e: PointerEvent| {
            let Some(p) = press.borrow_mut().take() else {
                return;
            };
            let Some(el) = canvas.cast::<web_sys::Element>() else {
                return;
            };
            if p.panning {
                let _ = el.class_list().remove_1("panning");
                return;
            }
            let corner = el.get_bounding_client_rect();
            let at = (
                f64::from(e.client_x()) - corner.left(),
                f64::from(e.client_y()) - corner.top(),
            );
            if let Some(hit) = canvas::hit(&drawn.borrow(), at) {
                on_hit.emit(hit);
            }
        })
    };
    let cancel = {
        let canvas = canvas.clone();
        Callback::from(move |_: PointerEvent| {
            press.borrow_mut().take();
            if let Some(el) = canvas.cast::<web_sys::Element>() {
                let _ = el.class_list().remove_1("panning");
            }
        })
    };
    Pointer {
        down,
        moved,
        up,
        cancel,
    }
}
