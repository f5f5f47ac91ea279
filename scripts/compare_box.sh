#!/usr/bin/env bash
# MLW against the local wavelet PCA as the surface box widens (docs/fitting/fit_evaluation.md, "The margin over the
# local PCA and the box"): both fitted by the same engine with launch_configs/fit_static.yaml, its
# surface_box_half_width set to each lambda in turn, on the given mlw_synth sets.
#   scripts/compare_box.sh WORK SET [SET ...]
# env: MLW_BOX_LAMBDAS (default "0.5 1 2 3"), MLW_BOX_COUNT (scans per set, default all), MLW_LOCAL_PCA (a trained
# .mlwl; default: trained by the first lambda's run, into its folder, and read by the others), MLW_BUILD_DIR.
# Writes WORK/box_LAMBDA/ (mlw_eval fit's output) and WORK/box_margin.md: % of vertices under 1 mm to the ground
# truth (paired, every unmasked vertex, with data) of both methods and MLW's lead, per set and lambda.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
[ $# -ge 2 ] || { echo "usage: scripts/compare_box.sh WORK SET [SET ...]" >&2; exit 1; }
work="$1"; shift
build="${MLW_BUILD_DIR:-$root/build}"
lambdas="${MLW_BOX_LAMBDAS:-0.5 1 2 3}"
mkdir -p "$work/configs"
sets=()
for s in "$@"; do
  [ -f "$s/manifest.csv" ] || { echo "compare_box: $s: no manifest.csv (make the set with mlw_synth scans)" >&2; exit 1; }
  sets+=(--set "$s")
done
local_pca=()
[ -n "${MLW_LOCAL_PCA:-}" ] && local_pca=(--local-pca "$MLW_LOCAL_PCA")
base="$root/launch_configs/fit_static.yaml"
for lambda in $lambdas; do
  config="$work/configs/box$lambda.yaml"
  sed -E "s/^(  surface_box_half_width:)[^#]*(#.*)?$/\1 $lambda   \2/" "$base" > "$config"
  grep -q "^  surface_box_half_width: $lambda " "$config" || { echo "compare_box: surface_box_half_width not in $base" >&2; exit 1; }
  # The local PCA takes the first launch config's options, so both methods get this box.
  "$build/apps/mlw_eval" fit "${sets[@]}" --out "$work/box_$lambda" --configs "$config" \
    --methods "mlw_box$lambda" local_pca "${local_pca[@]}" --count "${MLW_BOX_COUNT:-0}" --threads 1 \
    --no-vertex-files --no-plots
  [ ${#local_pca[@]} -gt 0 ] || local_pca=(--local-pca "$work/box_$lambda/local_wavelet_pca.mlwl")
done

{
  echo "| set | lambda | MLW | local PCA | MLW's lead | MLW, all unmasked | local PCA, all unmasked | MLW, with data | local PCA, with data | MLW's lead, with data |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for s in "$@"; do
    name="$(basename "$s")"
    for lambda in $lambdas; do
      awk -F, -v set="$name" -v mlw="mlw_box$lambda" -v lambda="$lambda" '
        NR == 1 { for (i = 1; i <= NF; ++i) column[$i] = i; next }
        $column["set"] == set && ($column["method"] == mlw || $column["method"] == "local_pca") {
          key = ($column["method"] == mlw) ? "m" : "l"
          paired[key] = 100 * $column["truth_below_1mm"]; all[key] = 100 * $column["truth_all_below_1mm"]
          data[key] = 100 * $column["truth_with_data_below_1mm"]
        }
        END { printf "| %s | %s | %.1f | %.1f | %+.1f | %.1f | %.1f | %.1f | %.1f | %+.1f |\n", set, lambda,
              paired["m"], paired["l"], paired["m"] - paired["l"], all["m"], all["l"], data["m"], data["l"],
              data["m"] - data["l"] }' "$work/box_$lambda/fit_summary.csv"
    done
  done
} > "$work/box_margin.md"
cat "$work/box_margin.md"
