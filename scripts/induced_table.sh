#!/usr/bin/env bash
# The induced losses of the failure-detection issue: the benchmark walk and
# jog (azimuth -60 degrees) rendered again with an occluding bar that sweeps
# across the right wrist for 10 frames (`synth --occluder-start`), and with
# 5 frames dropped (`synth --drop-start`), tracked from the true first pose at
# 1,000 particles with `--reinit auto` and without it (`--reinit detect`,
# which tracks as off), next to the undisturbed sequence. A run has recovered
# at the first frame after the disturbance from which its root-relative
# MPJPE stays within max(25 mm, 25%) of the undisturbed run's (same seed,
# same mode, same motion frame) for 5 frames. Writes OUT/runs/<run>/,
# OUT/recovery.csv and OUT/table.md.
# Usage: scripts/induced_table.sh [OUT_DIR]   (default: out/induced_table)
#   CONETRACK_BUILD_DIR / CONETRACK_BIN  as scripts/make_benchmark.sh
#   INDUCED_TABLE_SEEDS   seeds (default "1 2 3")
#   INDUCED_TABLE_CONFIG  a tracking configuration for every run (default: the shipped settings)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
conetrack="${CONETRACK_BIN:-${CONETRACK_BUILD_DIR:-$here/build}/tools/conetrack}"
out="${1:-$here/out/induced_table}"
seeds="${INDUCED_TABLE_SEEDS:-1 2 3}"
config="${INDUCED_TABLE_CONFIG:-}"
[[ -x "$conetrack" ]] || { echo "induced_table: $conetrack not built" >&2; exit 1; }
# shellcheck source=lib/experiment.sh
source "$here/scripts/lib/experiment.sh"
mkdir -p "$out/runs"
# sequence | first disturbed frame (the walk has 85 frames, the jog 42)
entries=("walk_s35|30" "jog_s35|15")
for entry in "${entries[@]}"; do
  IFS='|' read -r name start <<<"$entry"
  for kind in clean occluder drop; do
    case $kind in
      clean) extra="" ;;
      occluder) extra="--occluder-start $start --occluder-frames 10 --occluder-joint right_wrist" ;;
      drop) extra="--drop-start $start --drop-frames 5" ;;
    esac
    seq_out="$out/sequences_$kind"
    seq="$(BENCHMARK_EXTRA="$extra" experiment_sequence "$name" -60 "$seq_out")"
    for mode in detect auto; do
      for s in $seeds; do
        run="$out/runs/${name}_${kind}_${mode}_s${s}"
        flags=(--particles 1000 --seed "$s" --reinit "$mode")
        [[ -n "$config" ]] && flags+=(--config "$config")
        experiment_run "$seq" "$run" "${flags[@]}"
        echo "$name $kind reinit $mode seed $s: $(cat "$run/seconds.txt") s" >&2
      done
    done
  done
done
/usr/bin/python3 - "$out" "$seeds" "${entries[@]}" <<'PY'
import csv, json, os, statistics, sys
out, seeds, entries = sys.argv[1], sys.argv[2].split(), sys.argv[3:]
def rr(run):
    with open(f"{out}/runs/{run}/results_errors.csv") as f:
        return [float(r["mpjpe_root_relative_mm"]) for r in csv.DictReader(f)]
def arms(run):
    j = json.load(open(f"{out}/runs/{run}/eval.json"))["per_joint"]
    return statistics.mean(j[k]["root_relative_mm"]["mean"]
                           for k in ("left_elbow", "left_wrist", "right_elbow", "right_wrist"))
rows, table = [], {}
for entry in entries:
    name, start = entry.split("|")
    start = int(start)
    for kind, end, shift in (("occluder", start + 10, 0), ("drop", start, 5)):
        for mode in ("detect", "auto"):
            for s in seeds:
                clean, hit = rr(f"{name}_clean_{mode}_s{s}"), rr(f"{name}_{kind}_{mode}_s{s}")
                # motion frame of disturbed frame k: k, or k + 5 after the drop
                motion = lambda k: k + shift if k >= start else k
                ok = [k for k in range(len(hit))
                      if motion(k) < len(clean)
                      and hit[k] <= max(clean[motion(k)] + 25, 1.25 * clean[motion(k)])]
                okset = set(ok)
                recovered = next((k - end for k in range(end, len(hit) - 4)
                                  if all(k + d in okset for d in range(5))), None)
                after = [hit[k] for k in range(end, len(hit))]
                rows.append({"sequence": name, "disturbance": kind, "reinit": mode, "seed": s,
                             "frames_to_recovery": "" if recovered is None else recovered,
                             "rr_after_mm": round(statistics.mean(after), 1),
                             "rr_clean_mm": round(statistics.mean(clean[motion(end):]), 1),
                             "arms_mm": round(arms(f"{name}_{kind}_{mode}_s{s}"), 1)})
                table.setdefault((name, kind, mode), []).append(rows[-1])
with open(f"{out}/recovery.csv", "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
lines = ["| sequence | disturbance | reinit | frames to recovery (per seed) | within 10 frames | "
         "root-relative after it (mm) | undisturbed (mm) | arms, whole run (mm) |",
         "|---|---|---|---|---|---|---|---|"]
for (name, kind, mode), rs in table.items():
    each = ", ".join("never" if r["frames_to_recovery"] == "" else str(r["frames_to_recovery"]) for r in rs)
    within = sum(r["frames_to_recovery"] != "" and r["frames_to_recovery"] <= 10 for r in rs)
    lines.append(f"| {name} | {kind} | {'auto' if mode == 'auto' else 'off (detect)'} | {each} | "
                 f"{within} of {len(rs)} | {statistics.mean(r['rr_after_mm'] for r in rs):.1f} | "
                 f"{statistics.mean(r['rr_clean_mm'] for r in rs):.1f} | "
                 f"{statistics.mean(r['arms_mm'] for r in rs):.1f} |")
open(f"{out}/table.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
echo "induced_table: $out/table.md, $out/recovery.csv"
