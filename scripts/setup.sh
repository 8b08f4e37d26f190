#!/usr/bin/env bash
# Installs whatever is missing to build, serve and test planlab, at the versions pinned in
# scripts/versions.env (npm packages: package-lock.json). Idempotent: a second run
# checks versions and installs nothing. Nothing here downloads a prebuilt binary from outside
# the package registries: trunk and wasm-bindgen-cli are built from crates.io, Chromium comes
# from Debian, PyYAML from PyPI (into .venv), playwright-core and binaryen (wasm-opt) from npm.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck source=versions.env
source "$root/scripts/versions.env"
export PATH="$HOME/.cargo/bin:$PATH"

log() { printf '\033[1;34m[setup]\033[0m %s\n' "$*"; }

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  log "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

if ! trunk --version 2>/dev/null | grep -q "trunk $TRUNK_VERSION\$"; then
  log "building trunk $TRUNK_VERSION from crates.io (about 15 minutes on 2 cores)"
  # trunk 0.22 declares a newer rustc than it needs; it builds and runs on 1.95.
  cargo install --locked trunk --version "$TRUNK_VERSION" --ignore-rust-version
fi

if ! wasm-bindgen --version 2>/dev/null | grep -q "wasm-bindgen $WASM_BINDGEN_VERSION\$"; then
  log "building wasm-bindgen-cli $WASM_BINDGEN_VERSION from crates.io (about 5 minutes)"
  # Not --locked: its lock file names a webpki-roots version the registry no longer has.
  cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
fi

need_apt=()
command -v chromium >/dev/null 2>&1 || need_apt+=(chromium)
command -v chromedriver >/dev/null 2>&1 || need_apt+=(chromium-driver)
if [ ${#need_apt[@]} -gt 0 ]; then
  log "installing Debian packages: ${need_apt[*]}"
  sudo_cmd=(); [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${need_apt[@]}"
fi

# PyYAML: the tests load what we write with the lab's own loader. It goes into the project's
# own virtual environment (.venv), never into the user's interpreter.
venv="$root/.venv"
if ! "$venv/bin/python" -c "import yaml; assert yaml.__version__ == '$PYYAML_VERSION'" 2>/dev/null; then
  log "installing PyYAML $PYYAML_VERSION from PyPI into $venv"
  if ! python3 -m venv --clear "$venv" >/dev/null 2>&1; then
    # Debian's python3 needs python3-venv for venv's ensurepip.
    log "installing Debian package python3-venv"
    sudo_cmd=(); [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
    "${sudo_cmd[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq python3-venv
    python3 -m venv --clear "$venv"
  fi
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "pyyaml==$PYYAML_VERSION"
fi

# playwright-core (drives /usr/bin/chromium; no browser download) and binaryen (wasm-opt),
# pinned in package-lock.json.
if [ -f "$root/package-lock.json" ]; then
  if ! (cd "$root" && npm ls --silent >/dev/null 2>&1); then
    log "installing npm packages (playwright-core, binaryen)"
    (cd "$root" && npm ci --no-audit --no-fund --loglevel=error)
  fi
fi
log "tools ready"
