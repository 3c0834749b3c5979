#!/usr/bin/env bash
# Recipe for the README's picture: a frame of the default synthetic walk
# rendered by `conetrack synth` with its 15 projected ground-truth joints.
# Usage: scripts/make_readme_images.sh   (after a build)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"${CONETRACK_BUILD_DIR:-$here/build}/tools/conetrack" --log-level warn synth --out "$tmp" --frames 33 >/dev/null
cp "$tmp/preview.png" "$here/models/body/sidenbladh_preview.png"
echo "wrote models/body/sidenbladh_preview.png"
