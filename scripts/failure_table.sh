#!/usr/bin/env bash
# The failure detector's evaluation of the failure-detection issue: the
# shipped models/failure/default.h5 (trained by models/failure/recipe.sh on
# motions the benchmark does not use) judged on benchmark sequences it was
# not trained on. Each sequence is tracked from its true first pose with
# `--reinit detect` (the detector's judgements recorded, nothing
# re-initialised, so chains are lost and kept) at the shipped settings; then
# `conetrack evaluate-failure` over all runs, with the 3D label of the model
# (end joint > 100 mm, root-relative) and with the 2D label --lost-px 10.
# Writes OUT/runs/<run>/, OUT/evaluation.json, OUT/evaluation_2d.json,
# OUT/roc.png, OUT/roc_2d.png and OUT/table.md.
# Usage: scripts/failure_table.sh [OUT_DIR]   (default: out/failure_table)
#   CONETRACK_BUILD_DIR / CONETRACK_BIN  as scripts/make_benchmark.sh
#   FAILURE_TABLE_SEQUENCES  benchmark sequences (default "walk_s35 jog_s35 traffic basketball")
#   FAILURE_TABLE_VIEW       azimuth in degrees (default -60)
#   FAILURE_TABLE_PARTICLES  particle counts (default "500 2000")
#   FAILURE_TABLE_SEEDS      seeds (default "1 2 3")
#   FAILURE_TABLE_MODEL      the detector (default: the shipped one)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CONETRACK_DATA="${CONETRACK_DATA:-$(cd "$here/.." && pwd)/shared/data}"
conetrack="${CONETRACK_BIN:-${CONETRACK_BUILD_DIR:-$here/build}/tools/conetrack}"
out="${1:-$here/out/failure_table}"
sequences="${FAILURE_TABLE_SEQUENCES:-walk_s35 jog_s35 traffic basketball}"
view="${FAILURE_TABLE_VIEW:--60}"
particles="${FAILURE_TABLE_PARTICLES:-500 2000}"
seeds="${FAILURE_TABLE_SEEDS:-1 2 3}"
model="${FAILURE_TABLE_MODEL:-default}"
[[ -x "$conetrack" ]] || { echo "failure_table: $conetrack not built" >&2; exit 1; }
# shellcheck source=lib/experiment.sh
source "$here/scripts/lib/experiment.sh"
mkdir -p "$out/sequences" "$out/runs"
results=()
truths=()
for name in $sequences; do
  seq="$(experiment_sequence "$name" "$view" "$out")"
  for p in $particles; do
    for s in $seeds; do
      run="$out/runs/${name}_p${p}_s${s}"
      experiment_run "$seq" "$run" --particles "$p" --seed "$s" --reinit detect
      echo "$name $p particles seed $s: $(cat "$run/seconds.txt") s" >&2
      results+=("$run/results.h5")
      truths+=("$seq/groundtruth.h5")
    done
  done
done
"$conetrack" --log-level warn evaluate-failure --results "${results[@]}" --truth "${truths[@]}" \
  --model "$model" --json --roc-plot "$out/roc.png" >"$out/evaluation.json"
"$conetrack" --log-level warn evaluate-failure --results "${results[@]}" --truth "${truths[@]}" \
  --model "$model" --json --roc-plot "$out/roc_2d.png" --lost-px 10 >"$out/evaluation_2d.json"
/usr/bin/python3 - "$out" "$sequences" <<'PY'
import json, sys
out, sequences = sys.argv[1], sys.argv[2].split()
def num(v, f="{:.3f}"):
    return "n/a" if v is None else f.format(v)
lines = []
for name, label in (("evaluation", "3D: end joint > {lost_mm:g} mm, root-relative"),
                    ("evaluation_2d", "2D: end joint > {lost_px:g} px in the image")):
    e = json.load(open(f"{out}/{name}.json"))
    op, rec = e["at_threshold"], e["recorded_verdicts"]
    lines += [f"### Label {label.format(**e)}", "",
              f"{e['runs']} runs of {', '.join(sequences)}; {e['samples']} chain frames, "
              f"{e['lost']} lost." + ("" if e["lost_px"] > 0 else
              " ROC AUC of the true 2D error of the end joint as the score (about the best a "
              f"detector that sees only the image could do): {num(e['true_2d_error_auc'])}."), "",
              "| | ROC AUC | precision | recall | false-positive rate |", "|---|---|---|---|---|",
              f"| P(lost) > {op['threshold']:g} | {num(e['auc'])} | {num(op['precision'])} | "
              f"{num(op['recall'])} | {num(op['false_positive_rate'])} |",
              f"| the k-of-n verdicts recorded | | {num(rec['precision'])} | "
              f"{num(rec['recall'])} | {num(rec['false_positive_rate'])} |", "",
              "| chain | frames | lost | ROC AUC |", "|---|---|---|---|"]
    for chain, c in e["per_chain"].items():
        lines.append(f"| {chain} | {c['samples']} | {c['lost']} | {num(c['auc'])} |")
    lines.append("")
open(f"{out}/table.md", "w").write("\n".join(lines) + "\n")
print(f"failure table: {out}/table.md, ROC plots {out}/roc.png, {out}/roc_2d.png")
PY
