//! In the browser, fixed seeds grow exactly the trees and plans they grow natively: the
//! digest must equal golden/rrt_digest.txt, which the native test checks.
//!
//! Run with:
//! CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
//! CHROMEDRIVER=/usr/bin/chromedriver \
//! cargo test -p planlab --target wasm32-unknown-unknown --no-default-features --test rrt_same_seed_wasm

#![cfg(target_arch = "wasm32")]

mod rrt_common;

use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

const GOLDEN: &str = include_str!("golden/rrt_digest.txt");

#[wasm_bindgen_test]
fn fixed_seeds_grow_the_same_trees_and_plans_in_the_browser() {
    let got = rrt_common::digest();
    if let Some(diff) = rrt_common::first_difference(GOLDEN, &got) {
        panic!("the browser grows different trees or plans: {diff}");
    }
}
