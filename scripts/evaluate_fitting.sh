#!/usr/bin/env bash
# The fit evaluation of docs/fitting/fit_evaluation.md, seen and unseen sets side by side:
#   scripts/evaluate_fitting.sh [work directory, default /tmp/mlw_evaluation] [identities of the unseen sets, default 2]
# Seen sets: mlw_synth's noisy and occluded sets (training expression recipes, held-out identities). Unseen sets:
# scans_unseen_noisy.yaml / scans_unseen_occluded.yaml (expressions, identities, annotation noise and poses that no
# training or tuning saw). Methods: MLW with the calibrated fit_static.yaml ($MLW_EVAL_CONFIGS: a comma-separated list,
# e.g. fit_static.yaml,fit_paper.yaml), the global multilinear and the local wavelet PCA baselines, all three given
# fit_static's pose refinement.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:-/tmp/mlw_evaluation}"
identities="${2:-2}"
build="${MLW_BUILD_DIR:-$root/build}"
mkdir -p "$work"
make_set () {  # make_set NAME SET COUNT
  [ -f "$work/$1/manifest.csv" ] || "$build/apps/mlw_synth" scans --set "$2" --out "$work/$1" --count "$3"
}
make_set seen_noisy noisy 1
make_set seen_occluded occluded 1
make_set unseen_noisy unseen_noisy "$identities"
make_set unseen_occluded unseen_occluded 1
run=(xvfb-run -a -s "-screen 0 1280x1024x24")
command -v xvfb-run > /dev/null || run=()
"${run[@]}" "$build/apps/mlw_eval" fit --set "$work/seen_noisy" --set "$work/seen_occluded" --set "$work/unseen_noisy" \
  --set "$work/unseen_occluded" --out "$work/eval" --configs "${MLW_EVAL_CONFIGS:-fit_static.yaml}"
echo "evaluate_fitting: tables in $work/eval/fit_summary.md"
