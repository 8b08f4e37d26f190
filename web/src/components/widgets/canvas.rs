//! What every canvas of the page needs: its CSS size as it changes (a `ResizeObserver`: a
//! mode switch, the window, presentation mode), and a 2-D context sized to that box at the
//! screen's pixel density, cleared, drawing in CSS pixels.

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};
use yew::prelude::*;

/// A canvas's box as last measured: its CSS size, and the number a custom property of the
/// stylesheet gives it (1 without one), which lets the page enlarge a drawing (presentation
/// mode).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measured {
    pub size: (f64, f64),
    pub page_scale: f64,
}

/// The element's [`Measured`], with its page scale read from `scale_property`. Read when the
/// box changes, not on every render, so painting never forces a layout; (0, 0) until the
/// first measurement and while the element is hidden.
#[hook]
pub fn use_measured(node: &NodeRef, scale_property: Option<&'static str>) -> Measured {
    let measured = use_state_eq(|| Measured {
        size: (0.0, 0.0),
        page_scale: 1.0,
    });
    {
        let (node, measured) = (node.clone(), measured.clone());
        use_effect_with((), move |_| {
            let measure = {
                let node = node.clone();
                Closure::<dyn Fn()>::new(move || {
                    if let Some(el) = node.cast::<web_sys::Element>() {
                        measured.set(Measured {
                            size: (f64::from(el.client_width()), f64::from(el.client_height())),
                            page_scale: scale_property.map_or(1.0, |p| number_property(&el, p)),
                        });
                    }
                })
            };
            let observer = web_sys::ResizeObserver::new(measure.as_ref().unchecked_ref()).ok();
            if let (Some(observer), Some(el)) = (&observer, node.cast::<web_sys::Element>()) {
                observer.observe(&el);
            }
            move || {
                if let Some(observer) = observer {
                    observer.disconnect();
                }
                drop(measure);
            }
        });
    }
    *measured
}

/// The stylesheet's `property` on `el` as a positive number, 1 if it has none.
fn number_property(el: &web_sys::Element, property: &str) -> f64 {
    web_sys::window()
        .and_then(|w| w.get_computed_style(el).ok()?)
        .and_then(|style| style.get_property_value(property).ok())
        .and_then(|v| v.trim().parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .unwrap_or(1.0)
}

/// The canvas's 2-D context, if it has one.
pub fn context(canvas: &HtmlCanvasElement) -> Option<CanvasRenderingContext2d> {
    canvas.get_context("2d").ok()??.dyn_into().ok()
}

/// The canvas's context, ready to paint a box of `size` CSS px: the bitmap sized to it at
/// the screen's pixel density, cleared, its transform set so that drawing is in CSS pixels.
pub fn fresh_context(
    canvas: &HtmlCanvasElement,
    (width, height): (f64, f64),
) -> Option<CanvasRenderingContext2d> {
    let dpr = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
    let (device_w, device_h) = ((width * dpr).round() as u32, (height * dpr).round() as u32);
    if canvas.width() != device_w || canvas.height() != device_h {
        canvas.set_width(device_w);
        canvas.set_height(device_h);
    }
    let ctx = context(canvas)?;
    ctx.set_transform(dpr, 0.0, 0.0, dpr, 0.0, 0.0).ok()?;
    ctx.clear_rect(0.0, 0.0, width, height);
    Some(ctx)
}
