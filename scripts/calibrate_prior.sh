#!/usr/bin/env bash
# The prior's calibration protocol (docs/fitting/prior_calibration.md), reproducible from this one command:
#   scripts/calibrate_prior.sh [work directory, default /tmp/mlw_calibration] [scans, default 5]
# 1. Makes the validation set (launch_configs/synth/scans_validation.yaml: held-out identities of their own seed,
#    training recipes beside freshly drawn unseen kinds, annotation noise, true scale). The evaluation sets
#    (scans_unseen_*.yaml) are never touched here.
# 2. Fits it with launch_configs/fit_static.yaml changed in one parameter at a time: the surface box half-width
#    lambda, the surface-stage landmark weight rho_L, the robust loss, the scale prior and the pose refinement, and
#    with the paper's config (fit_paper.yaml).
# 3. Writes the table of % of vertices under 1 mm (every unmasked vertex, exact distance to the ground truth) and
#    the median to WORK/prior_calibration.md; copy it to docs/fitting/ when it changes a default.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:-/tmp/mlw_calibration}"
count="${2:-5}"
build="${MLW_BUILD_DIR:-$root/build}"
mkdir -p "$work/configs"

if [ ! -f "$work/validation/manifest.csv" ]; then
  "$build/apps/mlw_synth" scans --set validation --out "$work/validation"
fi

base="$root/launch_configs/fit_static.yaml"
variant () {  # variant NAME KEY VALUE: fit_static.yaml with KEY set to VALUE
  sed -E "s/^(  $2:)[^#]*(#.*)?$/\1 $3   \2/" "$base" > "$work/configs/$1.yaml"
  grep -q "^  $2: $3 " "$work/configs/$1.yaml" || { echo "calibrate_prior: $2 not in $base" >&2; exit 1; }
}
configs=("$root/launch_configs/fit_paper.yaml" "$base")
for lambda in 0.5 1 2 4; do variant "lambda_$lambda" surface_box_half_width "$lambda"; configs+=("$work/configs/lambda_$lambda.yaml"); done
for rho in 0.1 1; do variant "rho_L_$rho" surface_landmark_weight "$rho"; configs+=("$work/configs/rho_L_$rho.yaml"); done
variant "loss_cauchy" surface_loss cauchy; configs+=("$work/configs/loss_cauchy.yaml")
variant "no_scale_prior" scale_prior_sigma 0; configs+=("$work/configs/no_scale_prior.yaml")
variant "no_pose_refinement" similarity_refinement_last_level -1; configs+=("$work/configs/no_pose_refinement.yaml")

list=$(IFS=,; echo "${configs[*]}")
methods=()
for c in "${configs[@]}"; do methods+=("mlw_$(basename "$c" .yaml)"); done
"$build/apps/mlw_eval" fit --set "$work/validation" --out "$work/eval" --configs "$list" --methods "${methods[@]}" \
  --count "$count" --no-vertex-files --no-plots

# The table: one row per config, from the pooled summary.
{
  echo "# Prior calibration on the validation set ($count scans, $work/validation)"
  echo
  echo "Each row is launch_configs/fit_static.yaml with one parameter changed (fit_paper: the paper's values)."
  echo "Error: exact distance of every unmasked fitted vertex to the ground truth, pooled over the scans."
  echo
  echo "| config | % < 1 mm (with correspondence) | % < 1 mm (all unmasked) | median, all (mm) | median scale error (%) | median fit time (s) |"
  echo "|---|---|---|---|---|---|"
  python3 - "$work/eval/fit_summary.csv" <<'PY'
import csv, sys
for row in csv.DictReader(open(sys.argv[1])):
    name = row["method"][4:] if row["method"].startswith("mlw_") else row["method"]
    print("| %s | %.1f | %.1f | %.3f | %.2f | %.1f |" % (name, 100 * float(row["truth_below_1mm"]),
          100 * float(row["truth_all_below_1mm"]), float(row["truth_all_median_mm"]),
          100 * float(row["median_scale_error"]), float(row["median_seconds"])))
PY
} > "$work/prior_calibration.md"
cat "$work/prior_calibration.md"
