//! A callback run once per animation frame until dropped: the page's clock. Playback
//! advances by it, and the modes that work on the page's thread (continuous CBS, the
//! rollouts, NMPC, the comparator) run a slice per frame on it, so the page keeps drawing
//! and answering between slices.

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use wasm_bindgen::closure::Closure;
use wasm_bindgen::JsCast;

type FrameClosure = Closure<dyn FnMut(f64)>;

/// Runs its callback every animation frame (with the frame's `performance.now()` time) while
/// it is alive; dropping it cancels the pending frame.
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
            // Ask for the next frame unless the loop was dropped meanwhile.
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
        // The loop is dropped by effect clean-ups, which yew runs when it renders: after the
        // frame callback has returned, never while it runs.
        self.closure.borrow_mut().take();
    }
}
