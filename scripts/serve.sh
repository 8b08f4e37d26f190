#!/usr/bin/env bash
# Builds the playground and serves it on http://127.0.0.1:${PORT:-8080}/ with the course's
# final-challenge scenario loaded. Installs any missing tool first (scripts/setup.sh).
set -euo pipefail
source "$(dirname "$0")/env.sh"
"$root/scripts/setup.sh"
cd "$root"
# No live reload: its script would sit in dist/, which lab staff may host as it is, and log a
# WebSocket error on every page there.
exec trunk serve --release --offline --no-autoreload --address 127.0.0.1 --port "${PORT:-8080}"
