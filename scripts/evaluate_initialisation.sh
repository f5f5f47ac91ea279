#!/usr/bin/env bash
# Fitting without landmarks against fitting with them (docs/fitting/automatic_initialisation.md):
#   scripts/evaluate_initialisation.sh [work directory, default /tmp/mlw_initialisation] [scans per set, default 6]
# Makes the unseen noisy and occluded sets (and the validation set the acceptance thresholds were tuned on) with every
# scan stored in a frame of its own (random yaw up to +/-45 degrees, pitch up to +/-30) and in cm, with the exact
# landmarks beside the noisy ones, then runs `mlw_eval init` on them.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:-/tmp/mlw_initialisation}"
count="${2:-6}"
build="${MLW_BUILD_DIR:-$root/build}"
mkdir -p "$work"
for set in validation unseen_noisy unseen_occluded; do
  [ -f "$work/$set/manifest.csv" ] || "$build/apps/mlw_synth" scans --set "$set" --count 2 --frame-yaw 45 --frame-pitch 30 \
    --unit cm --true-landmarks --out "$work/$set" -q
done
sets=(--set "$work/unseen_noisy" --set "$work/unseen_occluded")
[ "${MLW_EVAL_VALIDATION:-0}" = 1 ] && sets=(--set "$work/validation" "${sets[@]}")
"$build/apps/mlw_eval" init "${sets[@]}" --output "$work/eval" --count "$count"
echo "evaluate_initialisation: tables in $work/eval/init_summary.md"
