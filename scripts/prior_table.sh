#!/usr/bin/env bash
# The motion-prior comparison of the learned-priors issue (after Sidenbladh,
# Black & Sigal, ECCV 2002, Sec. 5, and Sidenbladh's thesis: the
# example-based prior with few particles against the smooth prior, the
# walking prior strong on walking and failing on other motion): on synthetic
# benchmark sequences tracked from the true first pose with the learned
# likelihood, root-relative MPJPE, 2D error and failure rate (root-relative
# MPJPE above 150 mm for 10 consecutive frames) for
#   constant-velocity | walking (PCA) | example (example-based)
# at several particle counts and seeds. The benchmark's motions are the
# priors' held-out trials (priors/*.trials.yaml). Writes
# OUT/runs/<run>/{results.h5,eval.json,seconds.txt}, OUT/results.json,
# OUT/table.md (means over seeds, failures counted) and OUT/prior_table.png.
# An interrupted run resumes: finished runs are kept.
# Usage: scripts/prior_table.sh [OUT_DIR]   (default: out/prior_table)
#   CONETRACK_BUILD_DIR / CONETRACK_BIN  as scripts/make_benchmark.sh
#   PRIOR_TABLE_SEQUENCES  benchmark sequences (default "walk_s35 jog_s35 traffic")
#   PRIOR_TABLE_VIEW       azimuth in degrees (default -60)
#   PRIOR_TABLE_PARTICLES  particle counts (default "100 300 1000 3000")
#   PRIOR_TABLE_SEEDS      seeds (default "1 2 3")
#   PRIOR_TABLE_PRIORS     priors (default "constant-velocity walking example")
#   PRIOR_TABLE_CUES       likelihood cues (default: track's, edge,ridge,flow)
#   PRIOR_TABLE_CONFIG     a tracking configuration (track --config: a .yaml or a
#                          results file) for every run; the table's own flags override
#                          its keys. Runs are kept by name: a new config, a new OUT_DIR.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
conetrack="${CONETRACK_BIN:-${CONETRACK_BUILD_DIR:-$here/build}/tools/conetrack}"
export CONETRACK_BIN="$conetrack"
out="${1:-$here/out/prior_table}"
sequences="${PRIOR_TABLE_SEQUENCES:-walk_s35 jog_s35 traffic}"
view="${PRIOR_TABLE_VIEW:--60}"
particles="${PRIOR_TABLE_PARTICLES:-100 300 1000 3000}"
seeds="${PRIOR_TABLE_SEEDS:-1 2 3}"
priors="${PRIOR_TABLE_PRIORS:-constant-velocity walking example}"
cues="${PRIOR_TABLE_CUES:-edge,ridge,flow}"
track_config="${PRIOR_TABLE_CONFIG:-}"
config_args=()
[[ -n "$track_config" ]] && config_args=(--config "$track_config")
[[ -x "$conetrack" ]] || { echo "prior_table: $conetrack not built" >&2; exit 1; }
for prior in $priors; do
  case "$prior" in constant-velocity | walking | example) ;;
    *) echo "prior_table: unknown prior '$prior' in PRIOR_TABLE_PRIORS" >&2; exit 1 ;;
  esac
done

# shellcheck source=lib/experiment.sh
source "$here/scripts/lib/experiment.sh"
mkdir -p "$out/sequences" "$out/runs"
start=$(date +%s)
for name in $sequences; do experiment_sequence "$name" "$view" "$out" >/dev/null; done

runs_tsv="$out/runs.tsv"
: >"$runs_tsv"
total=0
for name in $sequences; do for prior in $priors; do for p in $particles; do for s in $seeds; do
  total=$((total + 1)); done; done; done; done
index=0
for name in $sequences; do
  seq="$(experiment_sequence "$name" "$view" "$out")"
  for prior in $priors; do
    for p in $particles; do
      for s in $seeds; do
        index=$((index + 1))
        run="$out/runs/${name}_${prior}_p${p}_s${s}"
        experiment_run "$seq" "$run" --particles "$p" --seed "$s" --prior "$prior" --cues "$cues" "${config_args[@]}"
        printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$prior" "$p" "$s" "$run" >>"$runs_tsv"
        echo "[$index/$total] $name $prior $p particles seed $s: $(cat "$run/seconds.txt") s" >&2
      done
    done
  done
done
/usr/bin/python3 "$here/scripts/plot_experiment.py" prior "$runs_tsv" "$out"
echo "prior table: $total runs in $(($(date +%s) - start)) s; $out/table.md, $out/prior_table.png"
