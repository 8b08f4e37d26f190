# Sourced by the scripts: puts the pinned tools first on PATH and keeps trunk offline.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="$root/node_modules/.bin:$HOME/.cargo/bin:$PATH"
# trunk must never reach for the network: no update check, no tool downloads (Trunk.toml
# also sets offline = true and the exact tool versions).
export TRUNK_SKIP_VERSION_CHECK=true
