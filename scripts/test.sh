#!/usr/bin/env bash
# Runs every test: native (unit, integration, property, reference costs), in-browser
# (wasm-bindgen-test in headless Chromium) and end-to-end (headless Chromium clicking through
# the built site). Installs any missing tool first (scripts/setup.sh). Exits non-zero on the
# first failing stage.
set -euo pipefail
source "$(dirname "$0")/env.sh"
"$root/scripts/setup.sh"
cd "$root"

stage() {
  local name="$1"; shift
  printf '\n\033[1;34m==> %s\033[0m\n' "$name"
  local started=$SECONDS
  "$@"
  printf '\033[1;34m<== %s: %ss\033[0m\n' "$name" "$((SECONDS - started))"
}

export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner
export CHROMEDRIVER=/usr/bin/chromedriver
# wasm-bindgen-test-runner gives a whole test binary 20 s by default; on a busy machine the
# browser tests take longer than that without anything being wrong. A guard against a hang,
# not a speed check.
export WASM_BINDGEN_TEST_TIMEOUT="${WASM_BINDGEN_TEST_TIMEOUT:-900}"

stage "native tests" cargo test --workspace --exclude planlab-web
stage "reference costs, continuous CBS against brute force, big maps and README commands (release)" \
  cargo test --release -p planlab --test reference_costs --test ccbs_brute_force --test big_maps \
    --test readme_commands
stage "nmpc on the course maps (release)" cargo test --release -p planlab --test nmpc
# Every core test file that runs in the browser declares it (wasm_bindgen_test_configure!).
wasm_tests=()
for f in crate/tests/*.rs; do
  if grep -q 'wasm_bindgen_test_configure!' "$f"; then
    wasm_tests+=(--test "$(basename "$f" .rs)")
  fi
done
stage "core in the browser" \
  cargo test -p planlab --target wasm32-unknown-unknown --no-default-features "${wasm_tests[@]}"
stage "front end in the browser" cargo test -p planlab-web --target wasm32-unknown-unknown
stage "end to end" tests/e2e/run.sh
