//! Natively, fixed seeds grow the trees and plans recorded in golden/rrt_digest.txt, the
//! file the browser test (rrt_same_seed_wasm.rs) compares against. After an intended change
//! to the planners, regenerate it with
//! `UPDATE_GOLDEN=1 cargo test -p planlab --test rrt_same_seed_native`.

#![cfg(not(target_arch = "wasm32"))]

mod rrt_common;

const GOLDEN: &str = "tests/golden/rrt_digest.txt";

#[test]
fn fixed_seeds_grow_the_recorded_trees_and_plans() {
    let got = rrt_common::digest();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(GOLDEN);
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, &got).unwrap();
    }
    let golden = std::fs::read_to_string(&path).unwrap();
    if let Some(diff) = rrt_common::first_difference(&golden, &got) {
        panic!("trees or plans changed ({diff}); regenerate {GOLDEN} if intended");
    }
    // Same seed, same result within one run too.
    assert_eq!(rrt_common::digest(), got);
}
