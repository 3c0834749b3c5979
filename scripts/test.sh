#!/usr/bin/env bash
# Installs dependencies if needed, builds, and runs the whole test suite.
# Usage: scripts/test.sh [--sanitize] [ctest args...]
#   --sanitize   build and test with AddressSanitizer + UBSan (build-sanitize/),
#                leaving out the tests labelled `experiment` (the cue and prior
#                tables: the same C++ code as the other tests, over many more
#                frames; 15 minutes under the sanitizers). They run in the
#                Release pass; CONETRACK_SANITIZE_EXPERIMENTS=1 keeps them.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sanitize=false
if [[ "${1:-}" == "--sanitize" ]]; then sanitize=true; shift; fi
setup_args=()
build_dir="${CONETRACK_BUILD_DIR:-$here/build}"
if $sanitize; then
  setup_args+=(--sanitize)
  build_dir="${CONETRACK_BUILD_DIR:-$here/build-sanitize}"
fi
"$here/scripts/setup.sh" "${setup_args[@]}"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
cd "$build_dir"
ctest_args=()
if $sanitize && [[ "${CONETRACK_SANITIZE_EXPERIMENTS:-0}" != 1 ]]; then
  ctest_args+=(--label-exclude experiment)
fi
ctest --output-on-failure -j "$(nproc)" "${ctest_args[@]}" "$@"
