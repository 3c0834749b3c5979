#!/usr/bin/env bash
# Recipe for the README's pictures:
#   models/body/sidenbladh_preview.png  a frame of the default synthetic walk
#       rendered by `conetrack synth`, with its 15 projected ground-truth joints;
#   models/body/sidenbladh_tracked.png  frame 30 of `conetrack demo`'s overlay
#       video (the estimate's cone boundaries and skeleton);
#   models/body/sidenbladh_demo_errors.png  the demo's per-frame errors with
#       the learned likelihood (scripts/plot_errors.py).
# Usage: scripts/make_readme_images.sh   (after a build; needs the ffmpeg
# command-line tool to cut the video frame)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
conetrack="${CONETRACK_BUILD_DIR:-$here/build}/tools/conetrack"
command -v ffmpeg >/dev/null || { echo "make_readme_images.sh: needs ffmpeg (apt-get install ffmpeg)" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$conetrack" --log-level warn synth --out "$tmp/preview" --frames 33 >/dev/null
cp "$tmp/preview/preview.png" "$here/models/body/sidenbladh_preview.png"
"$conetrack" --log-level warn demo --out "$tmp/demo" >/dev/null
ffmpeg -loglevel error -y -i "$tmp/demo/track/overlay.mp4" -vf "select=eq(n\,30)" -vframes 1 \
  "$here/models/body/sidenbladh_tracked.png"
cp "$tmp/demo/track/errors.png" "$here/models/body/sidenbladh_demo_errors.png"
echo "wrote models/body/sidenbladh_preview.png, sidenbladh_tracked.png, sidenbladh_demo_errors.png"
