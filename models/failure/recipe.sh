#!/usr/bin/env bash
# Recipe of models/failure/default.h5: the failure detector's logistic model
# (reinit/failure_training.h), fitted to tracking runs on synthetic sequences
# whose motions scripts/make_benchmark.sh does NOT use (the benchmark stays
# unseen: scripts/failure_table.sh evaluates the model on it).
#   1. `conetrack synth --mocap` of arm-heavy and whole-body motions, two
#      views each, into a temp dir.
#   2. `conetrack track --reinit detect` on each, from the true first pose,
#      at the shipped settings and RECIPE_PARTICLES particles, seeds
#      RECIPE_SEEDS: the detector's features of every chain on every frame,
#      and chains lost and kept, since nothing re-initialises them.
#   3. `conetrack train-failure` on those runs: models/failure/default.h5.
# Usage: models/failure/recipe.sh
#   CONETRACK_BUILD_DIR  build directory with tools/conetrack (default: build/)
#   CONETRACK_BIN        the conetrack binary itself (overrides CONETRACK_BUILD_DIR)
#   CONETRACK_DATA       shared data (default: ../shared/data beside the checkout)
#   RECIPE_PARTICLES     particle counts (default "500 2000")
#   RECIPE_SEEDS         seeds (default "1 2")
#   RECIPE_WORK          directory for the sequences and runs (default: a temp dir,
#                        removed at the end); given, it is kept, and a rerun resumes:
#                        sequences and finished runs already there are not redone
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
conetrack="${CONETRACK_BIN:-${CONETRACK_BUILD_DIR:-$here/build}/tools/conetrack}"
[[ -x "$conetrack" ]] || { echo "recipe: $conetrack not built (run scripts/setup.sh)" >&2; exit 1; }
mocap="$CONETRACK_DATA/mocap"
[[ -d "$mocap" ]] || { echo "recipe: shared data missing at $CONETRACK_DATA" >&2; exit 1; }
particles="${RECIPE_PARTICLES:-500 2000}"
seeds="${RECIPE_SEEDS:-1 2}"
if [[ -n "${RECIPE_WORK:-}" ]]; then
  tmp="$RECIPE_WORK"
  mkdir -p "$tmp"
else
  tmp="$(mktemp -d "${TMPDIR:-/tmp}/conetrack_failure.XXXXXX")"
  trap 'rm -rf "$tmp"' EXIT
fi
start=$(date +%s)

# name | file under mocap/ | extra synth options. None of these files is in
# scripts/make_benchmark.sh.
sequences=(
  "traffic4|cmu_bvh/directing_traffic_4.bvh|--start-time 0.5 --frames 90"
  "signal1|cmu_bvh/basketball_signal_1.bvh|--start-time 1 --frames 90"
  "signal2|cmu_bvh/basketball_signal_2.bvh|--start-time 1 --frames 90"
  "soccer2|cmu_bvh/soccer_2.bvh|--start-time 1 --frames 90"
  "basketball3|cmu_bvh/basketball_3.bvh|--start-time 1 --frames 69"
  "walk2|cmu_bvh/walking_2.bvh|--frames 75"
  "jump2|cmu_bvh/jumping_2.bvh|--frames 75"
  "walk_s07|cmu_amc/07/07_02.amc|--frames 75"
)
views="-45 -90"
# The detector that records the judgements: the hand-set one (its features
# do not depend on its weights; a shipped model is not read to train the next).
config="$tmp/detect.yaml"
printf 'reinit: {mode: detect, detector: {model: none}}\n' >"$config"
results=()
truths=()
index=0
for entry in "${sequences[@]}"; do
  IFS='|' read -r name file extra <<<"$entry"
  for azimuth in $views; do
    index=$((index + 1))
    seq="$tmp/${name}_az${azimuth#-}"
    echo "[$index] $file, azimuth $azimuth deg"
    # shellcheck disable=SC2086
    [[ -f "$seq/groundtruth.h5" ]] || "$conetrack" --log-level warn synth --mocap "$mocap/$file" $extra --fps 30 \
      --azimuth "$azimuth" --camera-height 1200 --noise 2 --motion-blur 3 \
      --clothing-photos "$CONETRACK_DATA/images/lspet" --clothing-images 2500 --seed $((200 + index)) \
      --background-frame $(( (index * 61) % 700 )) --out "$seq" >/dev/null
    for p in $particles; do
      for s in $seeds; do
        run="$seq/run_p${p}_s${s}"
        if [[ ! -f "$run/done" ]]; then
          "$conetrack" --log-level warn track "$seq/video.avi" --camera "$seq/camera.yaml" \
            --init "$seq/groundtruth.h5" --out "$run/results.h5" --particles "$p" --seed "$s" \
            --config "$config" >/dev/null
          touch "$run/done"
        fi
        results+=("$run/results.h5")
        truths+=("$seq/groundtruth.h5")
      done
    done
  done
done
echo "runs: ${#results[@]} in $(($(date +%s) - start)) s"

"$conetrack" train-failure --results "${results[@]}" --truth "${truths[@]}" \
  --out "$here/models/failure/default.h5"
[[ -n "${RECIPE_WORK:-}" ]] && echo "sequences and runs kept in $tmp"
echo "recipe: $here/models/failure/default.h5 in $(($(date +%s) - start)) s"
