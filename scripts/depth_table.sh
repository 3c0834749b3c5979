#!/usr/bin/env bash
# The depth experiment of the failure-detection issue (point 5, "the global
# chain drifts too"): the benchmark walk and jog seen obliquely (azimuth -60
# degrees), tracked from the true first pose at 1,000 particles with and
# without the ground-contact factor (tracker/ground_contact.h), at the shipped
# settings, at the best setting (sidenbladh body with hands and feet, the
# example prior, 3 partition passes, 5 islands) and at the best setting with
# the subject's own body (the ground truth's, hands and feet included: the
# scale a monocular view cannot tell from depth is then right). Writes OUT/runs/<run>/
# (results.h5, eval.json, results_errors.csv with the root depth error per
# frame), OUT/depth.png (the root's depth error over the frames, with and
# without the factor) and OUT/table.md.
# Usage: scripts/depth_table.sh [OUT_DIR]   (default: out/depth_table)
#   CONETRACK_BUILD_DIR / CONETRACK_BIN  as scripts/make_benchmark.sh
#   DEPTH_TABLE_SEQUENCES  benchmark sequences (default "walk_s35 jog_s35")
#   DEPTH_TABLE_VIEW       azimuth in degrees (default -60)
#   DEPTH_TABLE_SEEDS      seeds (default "1 2 3")
#   DEPTH_TABLE_SETTINGS   "shipped best own_body" (default) or some of them
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
conetrack="${CONETRACK_BIN:-${CONETRACK_BUILD_DIR:-$here/build}/tools/conetrack}"
out="${1:-$here/out/depth_table}"
sequences="${DEPTH_TABLE_SEQUENCES:-walk_s35 jog_s35}"
view="${DEPTH_TABLE_VIEW:--60}"
seeds="${DEPTH_TABLE_SEEDS:-1 2 3}"
settings="${DEPTH_TABLE_SETTINGS:-shipped best own_body}"
[[ -x "$conetrack" ]] || { echo "depth_table: $conetrack not built" >&2; exit 1; }
# shellcheck source=lib/experiment.sh
source "$here/scripts/lib/experiment.sh"
mkdir -p "$out/sequences" "$out/runs"
printf 'particles: 1000\n' >"$out/shipped.yaml"
printf 'body: %s\nprior: example\npartition_passes: 3\nislands: 5\n' \
  "$here/models/body/sidenbladh.yaml" >"$out/best.yaml"
printf 'body: ground-truth\nprior: example\npartition_passes: 3\nislands: 5\n' >"$out/own_body.yaml"
plot_args=()
for name in $sequences; do
  seq="$(experiment_sequence "$name" "$view" "$out")"
  for setting in $settings; do
    for ground in off on; do
      config="$out/${setting}_ground_${ground}.yaml"
      { cat "$out/$setting.yaml"
        [[ $ground == on ]] && printf 'ground: {enabled: true}\n'
        true; } >"$config"
      for s in $seeds; do
        run="$out/runs/${name}_${setting}_ground_${ground}_s${s}"
        experiment_run "$seq" "$run" --config "$config" --particles 1000 --seed "$s"
        echo "$name $setting ground $ground seed $s: $(cat "$run/seconds.txt") s" >&2
        label="$setting settings"
        [[ $setting == own_body ]] && label="best settings, the subject's body"
        plot_args+=("${name%_s35}, $label:ground $ground:$run/results_errors.csv")
      done
    done
  done
done
/usr/bin/python3 "$here/scripts/plot_depth.py" "$out/depth.png" "${plot_args[@]}"
/usr/bin/python3 - "$out" <<'PY'
import csv, glob, json, os, re, statistics, sys
out = sys.argv[1]
groups = {}
for f in sorted(glob.glob(f"{out}/runs/*/eval.json")):
    run = os.path.dirname(f)
    m = re.match(r"(.+)_(shipped|best|own_body)_ground_(on|off)_s(\d+)$", os.path.basename(run))
    if not m:
        continue
    metrics = json.load(open(f))["metrics"]
    depth = [float(r["root_depth_mm"]) for r in csv.DictReader(open(f"{run}/results_errors.csv"))]
    groups.setdefault(m.groups()[:3], []).append({
        "abs": metrics["root_depth_abs_mm"]["mean"], "max": metrics["root_depth_abs_mm"]["max"],
        "last": depth[-1], "within": sum(abs(d) <= 100 for d in depth) / len(depth),
        "rr": metrics["mpjpe_root_relative_mm"]["mean"], "abs3d": metrics["mpjpe_mm"]["mean"],
        "px": metrics["error_2d_px"]["mean"]})
lines = ["| sequence | settings | ground | seeds | mean abs depth error (mm) | max (mm) | "
         "at the last frame (mm) | frames within 100 mm | MPJPE (mm) | root-relative (mm) | "
         "2D (px) |", "|---|---|---|---|---|---|---|---|---|---|---|"]
def mean(rows, k):
    return statistics.mean(r[k] for r in rows)
for (seq, setting, ground), rows in sorted(groups.items()):
    lasts = ", ".join(f"{r['last']:+.0f}" for r in rows)
    lines.append(f"| {seq} | {setting} | {ground} | {len(rows)} | {mean(rows, 'abs'):.1f} | "
                 f"{max(r['max'] for r in rows):.0f} | {lasts} | {100 * mean(rows, 'within'):.0f}% | "
                 f"{mean(rows, 'abs3d'):.1f} | {mean(rows, 'rr'):.1f} | {mean(rows, 'px'):.1f} |")
open(f"{out}/table.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
echo "depth_table: $out/table.md, $out/depth.png"
