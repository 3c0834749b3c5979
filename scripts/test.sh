#!/usr/bin/env bash
# Installs dependencies if needed, builds, and runs the whole test suite.
# Usage: scripts/test.sh [--sanitize] [ctest args...]
#   --sanitize   build and test with AddressSanitizer + UBSan (build-sanitize/)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
setup_args=()
if [[ "${1:-}" == "--sanitize" ]]; then setup_args+=(--sanitize); shift; fi
"$here/scripts/setup.sh" "${setup_args[@]}"
build_dir="${CONETRACK_BUILD_DIR:-$here/build}"
[[ " ${setup_args[*]} " == *" --sanitize "* ]] && build_dir="${CONETRACK_BUILD_DIR:-$here/build-sanitize}"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
cd "$build_dir"
ctest --output-on-failure -j "$(nproc)" "$@"
