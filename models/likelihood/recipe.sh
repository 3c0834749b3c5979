#!/usr/bin/env bash
# Recipe of models/likelihood/default.h5: the learned edge, ridge and flow
# likelihoods (Sidenbladh & Black, IJCV 2003; likelihood/training.h).
#   1. Synthetic training sequences for the flow cue: `conetrack synth --mocap`
#      from CMU motions that scripts/make_benchmark.sh does NOT use (so the
#      benchmark stays unseen), two views each, short windows, into a temp dir.
#   2. `conetrack train-likelihood` on LSPET images 1..2500 (2501..3000 are
#      left for evaluate-likelihood) and those sequences, writing
#      models/likelihood/default.h5 and models/likelihood/plots/*.png.
# Usage: models/likelihood/recipe.sh
#   CONETRACK_BUILD_DIR  build directory with tools/conetrack (default: build/)
#   CONETRACK_BIN        the conetrack binary itself (overrides CONETRACK_BUILD_DIR)
#   CONETRACK_DATA       shared data (default: ../shared/data beside the checkout)
#   RECIPE_KEEP_TMP=1    keep the synthetic sequences (path printed)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
conetrack="${CONETRACK_BIN:-${CONETRACK_BUILD_DIR:-$here/build}/tools/conetrack}"
[[ -x "$conetrack" ]] || { echo "recipe: $conetrack not built (run scripts/setup.sh)" >&2; exit 1; }
mocap="$CONETRACK_DATA/mocap"
labels="$CONETRACK_DATA/images/lspet/joints.csv"
[[ -d "$mocap" && -f "$labels" ]] || { echo "recipe: shared data missing at $CONETRACK_DATA" >&2; exit 1; }
out="$here/models/likelihood"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/conetrack_likelihood.XXXXXX")"
[[ "${RECIPE_KEEP_TMP:-0}" == 1 ]] || trap 'rm -rf "$tmp"' EXIT
start=$(date +%s)

# name | file under mocap/ | extra synth options. None of these files is in
# scripts/make_benchmark.sh.
sequences=(
  "walk_s07|cmu_amc/07/07_02.amc|--frames 50"
  "walk_s35|cmu_amc/35/walk30_03.amc|--amc-fps 30 --frames 50"
  "jog_s35|cmu_amc/35/jog30_18.amc|--amc-fps 30 --frames 40"
  "soccer|cmu_bvh/soccer_1.bvh|--start-time 1 --frames 50"
  "basketball|cmu_bvh/basketball_2.bvh|--start-time 1 --frames 50"
)
views="-45 -90"
dirs=()
index=0
for entry in "${sequences[@]}"; do
  IFS='|' read -r name file extra <<<"$entry"
  for azimuth in $views; do
    index=$((index + 1))
    seq="$tmp/${name}_az${azimuth#-}"
    echo "[$index] $file, azimuth $azimuth deg"
    # shellcheck disable=SC2086
    "$conetrack" --log-level warn synth --mocap "$mocap/$file" $extra --fps 30 \
      --azimuth "$azimuth" --camera-height 1200 --noise 2 --motion-blur 3 \
      --clothing-photos "$CONETRACK_DATA/images/lspet" --clothing-images 2500 --seed $((100 + index)) \
      --background-frame $(( (index * 53) % 700 )) --out "$seq" >/dev/null
    dirs+=("$seq")
  done
done
echo "sequences: $index in $(($(date +%s) - start)) s"

"$conetrack" train-likelihood --labels "$labels" --first 1 --count 2500 \
  --sequences "${dirs[@]}" --static-video "$CONETRACK_DATA/video/vtest.avi" \
  --edge-sigmas 1,2,4 --ridge-sigmas 2,4,8 --flow-levels 2 --refine-width --seed 1 \
  --out "$out/default.h5" --plots "$out/plots"
[[ "${RECIPE_KEEP_TMP:-0}" == 1 ]] && echo "sequences kept in $tmp"
echo "recipe: $out/default.h5 in $(($(date +%s) - start)) s"
