//! A callback run once per animation frame while alive: the motion panel's clock. Rollouts
//! are stepped a slice per frame within a time budget, and playback advances by it, so the
//! page keeps drawing and answering between slices. (Same shape as the playground's
//! `frame_loop::FrameLoop` on the `web` branch; once that lands, this file gives way to it.)

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use wasm_bindgen::closure::Closure;
use wasm_bindgen::JsCast;

type FrameClosure = Closure<dyn FnMut(f64)>;

/// Calls its callback every animation frame with the frame's `performance.now()` time;
/// dropping it cancels the pending frame.
pub struct FrameLoop {
    closure: Rc<RefCell<Option<FrameClosure>>>,
    pending: Rc<Cell<Option<i32>>>,
}

impl FrameLoop {
    pub fn start(mut on_frame: impl FnMut(f64) + 'static) -> FrameLoop {
        let closure: Rc<RefCell<Option<FrameClosure>>> = Rc::new(RefCell::new(None));
        let pending = Rc::new(Cell::new(None));
        let (weak, pending_in) = (Rc::downgrade(&closure), pending.clone());
        *closure.borrow_mut() = Some(Closure::new(move |time: f64| {
            pending_in.set(None);
            on_frame(time);
            if let Some(closure) = weak.upgrade() {
                if let Some(c) = closure.borrow().as_ref() {
                    pending_in.set(request(c));
                }
            }
        }));
        if let Some(c) = closure.borrow().as_ref() {
            pending.set(request(c));
        }
        FrameLoop { closure, pending }
    }
}

fn request(closure: &FrameClosure) -> Option<i32> {
    web_sys::window()?
        .request_animation_frame(closure.as_ref().unchecked_ref())
        .ok()
}

impl Drop for FrameLoop {
    fn drop(&mut self) {
        if let (Some(id), Some(window)) = (self.pending.take(), web_sys::window()) {
            let _ = window.cancel_animation_frame(id);
        }
        // Dropped by effect clean-ups, which yew runs while rendering: never from inside the
        // frame callback itself.
        self.closure.borrow_mut().take();
    }
}
