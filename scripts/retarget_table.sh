#!/usr/bin/env bash
# Retargets every shared motion-capture file onto the default cone body and
# prints a Markdown table: frames, frame rate, residual (mean and max over the
# 15 joints and all frames, mm), the fastest turn of the root (degrees/s; over
# 720 a glitch of the capture), restarts and wall time. This is the recipe of
# the table in docs/results/retargeting.md.
# Usage: scripts/retarget_table.sh [OUT_DIR]   (default: a temporary directory)
#   CONETRACK_BIN  the conetrack binary (default: build/tools/conetrack)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
conetrack="${CONETRACK_BIN:-${CONETRACK_BUILD_DIR:-$here/build}/tools/conetrack}"
out="${1:-$(mktemp -d)}"
mkdir -p "$out"
echo "| file | frames | fps | residual mean (mm) | residual max (mm) | fastest root turn (deg/s) | restarts | wall (s) |"
echo "|---|---|---|---|---|---|---|---|"
find "$CONETRACK_DATA/mocap" \( -name '*.amc' -o -name '*.bvh' \) | sort | while read -r file; do
  rel="${file#"$CONETRACK_DATA/mocap/"}"
  extra=()
  # The 30 Hz subject-35 trials (shared/data/README.md): an AMC has no rate.
  [[ "$(basename "$file")" == walk30_* || "$(basename "$file")" == jog30_* ]] && extra=(--amc-fps 30)
  start=$EPOCHREALTIME
  "$conetrack" --log-level warn retarget "$file" "${extra[@]}" --out "$out/$(basename "$file").h5" --json \
    >"$out/$(basename "$file").json"
  end=$EPOCHREALTIME
  /usr/bin/python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
r = d["residual"]
wall = float(sys.argv[4]) - float(sys.argv[3])
print("| {} | {} | {:g} | {:.1f} | {:.1f} | {:.0f} | {} | {:.2f} |".format(
    sys.argv[2], d["frames"], d["fps"], r["mean_mm"], r["max_mm"],
    d["largest_root_turn"]["degrees_per_s"], d["restarts"], wall))
' "$out/$(basename "$file").json" "$rel" "$start" "$end"
done
