#!/usr/bin/env bash
# Builds the site (trunk build --release, offline) and runs the end-to-end browser tests
# against it. Needs the tools of scripts/setup.sh (trunk, wasm-bindgen, chromium) and the npm
# packages of the root package.json (installed here if missing).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
export PATH="$root/node_modules/.bin:$HOME/.cargo/bin:$PATH"
export TRUNK_SKIP_VERSION_CHECK=true

if ! npm ls --silent >/dev/null 2>&1; then
  npm ci --no-audit --no-fund --loglevel=error
fi
trunk build --release
# The CLI checks what the playground downloads (env.yaml, cbs_output.yaml).
cargo build -q -p planlab --bin planlab
export PLANLAB_CLI="$root/target/debug/planlab"
# The release binary, when a release stage built it, for timings the page is compared with.
if [ -x "$root/target/release/planlab" ]; then
  export PLANLAB_RELEASE_CLI="$root/target/release/planlab"
fi
node --test --test-concurrency=1 tests/e2e/
