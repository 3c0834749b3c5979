#!/usr/bin/env bash
# The cue-combination experiment of the learned-likelihood issue (after the
# cue-combination comparison of Sidenbladh & Black, IJCV 2003, Sec. 7): on
# synthetic benchmark sequences (walking, jogging, arm motion), tracked from
# the true first pose, root-relative MPJPE and 2D error for
#   placeholder edge | learned edge | edge + ridge | edge + ridge + flow
# at several particle counts and seeds. Writes OUT/runs/<run>/{results.h5,
# eval.json}, OUT/results.json (every run), OUT/table.md (means over seeds,
# the tables of docs/results/cue_combination.md) and OUT/cue_table.png.
# Usage: scripts/cue_table.sh [OUT_DIR]   (default: out/cue_table)
#   CONETRACK_BUILD_DIR / CONETRACK_BIN  as scripts/make_benchmark.sh
#   CUE_TABLE_SEQUENCES  benchmark sequences (default "walk_s35 jog_s35 traffic")
#   CUE_TABLE_VIEW       azimuth in degrees (default -60)
#   CUE_TABLE_PARTICLES  particle counts (default "500 2000")
#   CUE_TABLE_SEEDS      seeds (default "1 2 3")
#   CUE_TABLE_MODEL      learned model (default: the shipped one)
#   CUE_TABLE_PRIOR      motion prior of `track --prior` (default constant-velocity;
#                        walking and example use the shipped priors/*.h5)
#   CUE_TABLE_CONFIGS    configurations to run (default: all four, by name:
#                        "placeholder_edge learned_edge edge_ridge edge_ridge_flow")
#   CUE_TABLE_CONFIG     a tracking configuration (track --config: a .yaml or a results
#                        file) for every run; the table's own flags override its keys.
#                        Runs are kept by name: a new config, a new OUT_DIR. The 3D
#                        test's setting (docs/results/cue_combination.md): body: ground-truth,
#                        partition_passes: 3, islands: 5, with CUE_TABLE_PRIOR=example.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
conetrack="${CONETRACK_BIN:-${CONETRACK_BUILD_DIR:-$here/build}/tools/conetrack}"
export CONETRACK_BIN="$conetrack"
out="${1:-$here/out/cue_table}"
sequences="${CUE_TABLE_SEQUENCES:-walk_s35 jog_s35 traffic}"
view="${CUE_TABLE_VIEW:--60}"
particles="${CUE_TABLE_PARTICLES:-500 2000}"
seeds="${CUE_TABLE_SEEDS:-1 2 3}"
model="${CUE_TABLE_MODEL:-default}"
prior="${CUE_TABLE_PRIOR:-constant-velocity}"
track_config="${CUE_TABLE_CONFIG:-}"
config_args=()
[[ -n "$track_config" ]] && config_args=(--config "$track_config")
[[ -x "$conetrack" ]] || { echo "cue_table: $conetrack not built" >&2; exit 1; }

# name | --cues | --likelihood-model
all_configs=(
  "placeholder_edge|edge|placeholder"
  "learned_edge|edge|$model"
  "edge_ridge|edge,ridge|$model"
  "edge_ridge_flow|edge,ridge,flow|$model"
)
wanted="${CUE_TABLE_CONFIGS:-placeholder_edge learned_edge edge_ridge edge_ridge_flow}"
configs=()
for c in "${all_configs[@]}"; do
  [[ " $wanted " == *" ${c%%|*} "* ]] && configs+=("$c")
done
(( ${#configs[@]} > 0 )) || { echo "cue_table: no configuration matches CUE_TABLE_CONFIGS=$wanted" >&2; exit 1; }

# shellcheck source=lib/experiment.sh
source "$here/scripts/lib/experiment.sh"
mkdir -p "$out/sequences" "$out/runs"
start=$(date +%s)
for name in $sequences; do experiment_sequence "$name" "$view" "$out" >/dev/null; done

runs_tsv="$out/runs.tsv"
: >"$runs_tsv"
total=0
for name in $sequences; do for c in "${configs[@]}"; do for p in $particles; do for s in $seeds; do
  total=$((total + 1)); done; done; done; done
index=0
for name in $sequences; do
  seq="$(experiment_sequence "$name" "$view" "$out")"
  for c in "${configs[@]}"; do
    IFS='|' read -r config cues cue_model <<<"$c"
    for p in $particles; do
      for s in $seeds; do
        index=$((index + 1))
        run="$out/runs/${name}_${config}_p${p}_s${s}"
        experiment_run "$seq" "$run" --particles "$p" --seed "$s" --cues "$cues" \
          --likelihood-model "$cue_model" --prior "$prior" "${config_args[@]}"
        printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$config" "$p" "$s" "$run" >>"$runs_tsv"
        echo "[$index/$total] $name $config $p particles seed $s: $(cat "$run/seconds.txt") s" >&2
      done
    done
  done
done
/usr/bin/python3 "$here/scripts/plot_experiment.py" cue "$runs_tsv" "$out"
echo "cue table ($prior prior): $total runs in $(($(date +%s) - start)) s; $out/table.md, $out/cue_table.png"
