#!/usr/bin/env bash
# Builds conetrack's synthetic benchmark suite from the shared CMU motion
# capture: each motion retargeted onto the cone body (`conetrack synth
# --mocap`), dressed in clothing cut from an LSPET photograph, rendered over a
# frame of the shared street video from several viewpoints, with its ground
# truth. Writes OUT/<sequence>/{video.avi,groundtruth.h5,camera.yaml,
# preview.png,synth.yaml} and OUT/manifest.json (format in docs/file_formats.md).
# Usage: scripts/make_benchmark.sh [OUT_DIR]   (default: out/benchmark)
#   CONETRACK_BUILD_DIR  build directory with tools/conetrack (default: build/)
#   CONETRACK_BIN        the conetrack binary itself (overrides CONETRACK_BUILD_DIR)
#   BENCHMARK_VIEWS      azimuths in degrees, e.g. "-60 0" (default: "-60 -90 0")
#   BENCHMARK_ONLY       build only sequences whose name contains this text
#   BENCHMARK_EXTRA      more synth options for every sequence, e.g. an induced
#                        loss: "--occluder-start 30" or "--drop-start 30"
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
conetrack="${CONETRACK_BIN:-${CONETRACK_BUILD_DIR:-$here/build}/tools/conetrack}"
out="${1:-$here/out/benchmark}"
views="${BENCHMARK_VIEWS:--60 -90 0}"
only="${BENCHMARK_ONLY:-}"
extra_all="${BENCHMARK_EXTRA:-}"
[[ -x "$conetrack" ]] || { echo "make_benchmark: $conetrack not built (run scripts/setup.sh)" >&2; exit 1; }
mocap="$CONETRACK_DATA/mocap"
[[ -d "$mocap" ]] || { echo "make_benchmark: no motion capture at $mocap (set CONETRACK_DATA)" >&2; exit 1; }

# name | motion type | file under mocap/ | extra synth options (frame rate of
# AMC, window). 30 fps output; windows chosen to hold the motion's action and
# no capture glitch: directing_traffic_1 starts at 0.5 s because from 4 s to
# 9 s its root turns by up to 69-96 degrees between 30 Hz frames (2,000+
# degrees/s, marker errors; `synth` warns of such turns and records the
# largest in synth.yaml), which no tracker can or should follow.
sequences=(
  "walk_s07|walking|cmu_amc/07/07_01.amc|--frames 75"
  "walk_s35|walking|cmu_amc/35/35_01.amc|--frames 85"
  "jog_s35|jogging|cmu_amc/35/jog30_16.amc|--amc-fps 30 --frames 0"
  "run|running|cmu_bvh/running_2.bvh|--frames 45"
  "jump|jumping|cmu_bvh/jumping_1.bvh|--frames 90"
  "traffic|directing_traffic|cmu_bvh/directing_traffic_1.bvh|--start-time 0.5 --frames 90"
  "basketball|basketball|cmu_bvh/basketball_1.bvh|--start-time 1 --frames 90"
)

mkdir -p "$out"
rm -f "$out/.sequences.tsv.part"
start=$(date +%s)
index=0
for entry in "${sequences[@]}"; do
  IFS='|' read -r name type file extra <<<"$entry"
  for azimuth in $views; do
    seq="${name}_az${azimuth#-}"
    [[ "$azimuth" == -* ]] && seq="${name}_azm${azimuth#-}"
    [[ -n "$only" && "$seq" != *"$only"* ]] && continue
    index=$((index + 1))
    echo "[$index] $seq: $file, azimuth $azimuth deg"
    # shellcheck disable=SC2086
    "$conetrack" --log-level warn synth --mocap "$mocap/$file" $extra --fps 30 \
      --azimuth "$azimuth" --camera-height 1200 --noise 2 --motion-blur 3 \
      --clothing-photos "$CONETRACK_DATA/images/lspet" --clothing-images 2500 --seed "$index" \
      --background-frame $(( (index * 37) % 700 )) $extra_all --out "$out/$seq" >/dev/null
    printf '%s\t%s\t%s\t%s\n' "$seq" "$type" "$file" "$azimuth" >>"$out/.sequences.tsv.part"
  done
done
(( index > 0 )) || { echo "make_benchmark: no sequence matches BENCHMARK_ONLY=$only" >&2; exit 1; }
mv "$out/.sequences.tsv.part" "$out/sequences.tsv"
/usr/bin/python3 "$here/scripts/benchmark_manifest.py" "$out" "$out/sequences.tsv" >"$out/manifest.json"
rm "$out/sequences.tsv"
echo "benchmark: $index sequences in $out ($(($(date +%s) - start)) s); manifest: $out/manifest.json"
