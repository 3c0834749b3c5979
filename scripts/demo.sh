#!/usr/bin/env bash
# Installs dependencies if needed, builds, and runs conetrack's main job on
# its embedded default, then prints where the results are.
# Usage: scripts/demo.sh [OUT_DIR]   (default: out/demo)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
out="${1:-$here/out/demo}"
"${CONETRACK_BUILD_DIR:-$here/build}/tools/conetrack" demo --out "$out"
