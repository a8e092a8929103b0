#!/usr/bin/env bash
# The gaze pipeline's accuracy over several generated sequences: for each seed, mcpl gaze eval's
# gaze errors (ours, the paper's KDE, the last fixation) and the recognition's accuracy and box
# IoU; then the means over the seeds. One JSON object on stdout.
#   bench/gaze_eval.sh [--frames N] [--channels CH] SEED... [-- EVAL_OPTIONS]   (default: seeds 101 to 105)
# Options after -- go to every mcpl gaze eval (e.g. -- --detect-scale 1).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mcpl=${MCPL:-$root/build/apps/mcpl}
frames=100
channels=128
seeds=()
extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --) shift; extra=("$@"); break ;;
    --frames) frames=$2; shift 2 ;;
    --channels) channels=$2; shift 2 ;;
    *) seeds+=("$1"); shift ;;
  esac
done
[ ${#seeds[@]} -gt 0 ] || seeds=(101 102 103 104 105)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for s in "${seeds[@]}"; do
  echo "gaze_eval: seed $s" >&2
  "$mcpl" gaze sequence --out "$tmp/$s" --seed "$s" --frames "$frames" --quiet >/dev/null
  "$mcpl" gaze eval --video "$tmp/$s/frames" --gaze "$tmp/$s/gaze.csv" --truth "$tmp/$s/truth.csv" --skip 12 \
    --channels "$channels" --threads 2 --json "${extra[@]}" > "$tmp/$s.json"
done
/usr/bin/python3 - "$tmp" "${seeds[@]}" <<'PY'
import json, sys
tmp, seeds = sys.argv[1], sys.argv[2:]
rows = []
for s in seeds:
    d = json.load(open(f"{tmp}/{s}.json"))
    g, r = d["gaze_error"], d["recognition"] or {}
    rows.append({"seed": int(s), "frames": d["frames"],
                 "ours_median_px": g["kde_with_rejection"]["median_px"], "ours_p95_px": g["kde_with_rejection"]["p95_px"],
                 "paper_median_px": g["kde_paper"]["median_px"], "paper_p95_px": g["kde_paper"]["p95_px"],
                 "last_median_px": g["last_fixation"]["median_px"], "last_p95_px": g["last_fixation"]["p95_px"],
                 "accuracy": r.get("accuracy"), "mean_iou": r.get("mean_iou"), "iou50": r.get("iou_at_least_0.5"),
                 "best_proposal_iou": r.get("best_proposal_iou")})
mean = {k: sum(x[k] for x in rows) / len(rows) for k in rows[0] if k not in ("seed",) and rows[0][k] is not None}
print(json.dumps({"seeds": rows, "mean": mean}, indent=2))
PY
