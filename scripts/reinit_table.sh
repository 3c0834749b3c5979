#!/usr/bin/env bash
# The re-initialisation experiment of the failure-detection issue: the
# benchmark's arm motion (traffic) tracked from the true first pose with the
# learned edge + ridge + flow likelihood, with `--reinit auto` and `--reinit
# off`, at 500 and 2,000 particles and 9 seeds; runs scripts/cue_table.sh
# once per mode (into OUT/auto and OUT/off) and writes OUT/table.md: both
# modes' tables and the per-seed comparison of the root-relative MPJPE.
# Usage: scripts/reinit_table.sh [OUT_DIR]   (default: out/reinit_table)
#   REINIT_TABLE_PRIOR      motion prior (default constant-velocity)
#   REINIT_TABLE_PASSES     partition passes (default: track's, 2)
#   REINIT_TABLE_SEEDS, REINIT_TABLE_PARTICLES, REINIT_TABLE_SEQUENCES
#   REINIT_TABLE_BEST=1     the best setting: models/body/sidenbladh.yaml and 5
#                           islands (with REINIT_TABLE_PRIOR=example, REINIT_TABLE_PASSES=3)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$here/out/reinit_table}"
mkdir -p "$out"
for mode in auto off; do
  config="$out/$mode.yaml"
  printf 'reinit: {mode: %s}\n' "$([[ $mode == off ]] && echo detect || echo auto)" >"$config"
  [[ -n "${REINIT_TABLE_PASSES:-}" ]] && printf 'partition_passes: %s\n' "$REINIT_TABLE_PASSES" >>"$config"
  [[ "${REINIT_TABLE_BEST:-0}" == 1 ]] &&
    printf 'body: %s\nislands: 5\n' "$here/models/body/sidenbladh.yaml" >>"$config"
  CUE_TABLE_SEQUENCES="${REINIT_TABLE_SEQUENCES:-traffic}" \
  CUE_TABLE_PARTICLES="${REINIT_TABLE_PARTICLES:-500 2000}" \
  CUE_TABLE_SEEDS="${REINIT_TABLE_SEEDS:-1 2 3 4 5 6 7 8 9}" \
  CUE_TABLE_PRIOR="${REINIT_TABLE_PRIOR:-constant-velocity}" \
  CUE_TABLE_CONFIGS=edge_ridge_flow CUE_TABLE_CONFIG="$config" \
    "$here/scripts/cue_table.sh" "$out/$mode"
done
/usr/bin/python3 - "$out" <<'PY'
import glob, json, os, sys
out = sys.argv[1]
def runs(mode):
    r = {}
    for f in glob.glob(f"{out}/{mode}/runs/*/eval.json"):
        m = json.load(open(f))["metrics"]
        r[os.path.basename(os.path.dirname(f))] = m["mpjpe_root_relative_mm"]["mean"]
    return r
auto, off = runs("auto"), runs("off")
lines = ["| run | reinit auto (mm) | reinit off (mm) | lower with auto |", "|---|---|---|---|"]
wins = 0
for k in sorted(auto):
    win = auto[k] < off[k]
    wins += win
    lines.append(f"| {k} | {auto[k]:.1f} | {off[k]:.1f} | {'yes' if win else 'no'} |")
lines.append("")
lines.append(f"Lower with re-initialisation in {wins} of {len(auto)} runs.")
with open(f"{out}/table.md", "w") as t:
    t.write("## reinit auto\n\n" + open(f"{out}/auto/table.md").read())
    t.write("\n## reinit off\n\n" + open(f"{out}/off/table.md").read())
    t.write("\n## Per run: root-relative MPJPE\n\n" + "\n".join(lines) + "\n")
print(f"reinit table: {out}/table.md ({wins} of {len(auto)} runs lower with auto)")
PY
