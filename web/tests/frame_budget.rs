//! The one frame-budget driver every mode uses, in headless Chromium: a slice stops when its
//! work says so, at its unit count, or once its budget is spent (by an injected clock, so
//! no test depends on how fast the machine is), and the page's own clock drives a frame.

use planlab_web::frame_budget::{run_frame, run_slice, Flow, FRAME_BUDGET_MS};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

/// A clock that advances `step` ms per read.
fn ticking(step: f64) -> impl FnMut() -> f64 {
    let mut t = 0.0;
    move || {
        t += step;
        t
    }
}

#[wasm_bindgen_test]
fn a_slice_stops_when_the_work_is_finished() {
    let mut left = 3;
    let slice = run_slice(100, f64::INFINITY, &mut ticking(1.0), || {
        left -= 1;
        if left == 0 {
            Flow::Stop
        } else {
            Flow::More
        }
    });
    assert_eq!((slice.units, slice.stopped), (3, true));
    assert_eq!(slice.elapsed_ms, 3.0);
}

#[wasm_bindgen_test]
fn a_slice_stops_at_its_unit_count() {
    let mut done = 0;
    let slice = run_slice(5, f64::INFINITY, &mut ticking(1.0), || {
        done += 1;
        Flow::More
    });
    assert_eq!((slice.units, slice.stopped, done), (5, false, 5));
    let none = run_slice(0, f64::INFINITY, &mut ticking(1.0), || unreachable!());
    assert_eq!((none.units, none.stopped), (0, false));
}

#[wasm_bindgen_test]
fn a_slice_stops_once_its_budget_is_spent_and_overruns_by_one_unit_at_most() {
    // Each unit takes 3 ms by this clock (one read after it): a 10 ms budget allows 4.
    let slice = run_slice(u64::MAX, 10.0, &mut ticking(3.0), || Flow::More);
    assert_eq!((slice.units, slice.stopped), (4, false));
    assert_eq!(slice.elapsed_ms, 12.0);
    // However slow the unit, one is done.
    let slow = run_slice(u64::MAX, 10.0, &mut ticking(50.0), || Flow::More);
    assert_eq!(slow.units, 1);
}

#[wasm_bindgen_test]
fn a_frame_on_the_page_clock_ends_by_its_budget_when_the_work_does_not() {
    let slice = run_frame(u64::MAX, || Flow::More);
    assert!(!slice.stopped && slice.units > 0);
    assert!(slice.elapsed_ms >= FRAME_BUDGET_MS, "{slice:?}");
}
