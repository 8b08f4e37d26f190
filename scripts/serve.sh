#!/usr/bin/env bash
# Builds the playground and serves it on http://127.0.0.1:${PORT:-8080}/ with the course's
# final-challenge scenario loaded. Installs any missing tool first (scripts/setup.sh).
set -euo pipefail
source "$(dirname "$0")/env.sh"
"$root/scripts/setup.sh"
cd "$root"
exec trunk serve --release --offline --address 127.0.0.1 --port "${PORT:-8080}"
