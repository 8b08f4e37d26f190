//! In the browser, every lab fixture parses exactly as it does natively: the digest of the
//! embedded fixtures must equal the golden file that the native `lab_fixtures` test checks.
//!
//! Run with (see docs/formats.md):
//! CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
//! CHROMEDRIVER=/usr/bin/chromedriver \
//! cargo test -p planlab --target wasm32-unknown-unknown --no-default-features --test wasm_fixtures

#![cfg(target_arch = "wasm32")]

mod common;

use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

const GOLDEN: &str = include_str!("golden/lab_fixtures.digest");

#[wasm_bindgen_test]
fn lab_fixtures_parse_in_the_browser_as_they_do_natively() {
    assert!(common::fixture_list::LAB_FIXTURES.len() > 50);
    let digest = common::digest_all();
    if let Some(diff) = common::first_difference(GOLDEN, &digest) {
        panic!("the browser parses the lab fixtures differently: {diff}");
    }
}
