#!/usr/bin/env bash
# Checks fitting configs against the shipped one on the four validation sets, before any test set sees them:
#   scripts/validate_fit_schedule.sh [--work DIR] CONFIG.yaml [CONFIG.yaml ...]
# The sets (made once under DIR, default /tmp/mlw_validation; identities apart from every test set's):
#   noisy     mlw_synth scans --set validation --count 2                        14 scans, 1.2 mm landmark noise
#   occluded  --set unseen_occluded --seed 78 --first-identity 310000 --count 2  8 scans, unseen expressions
#   seen      --set noisy --seed 91 --first-identity 320000 --count 1           7 scans, exact landmarks, 0.3 mm depth
#   unseen    --set unseen_noisy --seed 92 --first-identity 330000 --count 1     7 scans
# The first two alone hid that converged active-set solves lose on exact-landmark scans (session 18,
# docs/ARCHITECTURE.md "Fitting speed"); a schedule is worth a test-set run only where it holds on all four.
# The shipped config is the baseline: fit_static.yaml, or fit_smooth.yaml when the first CONFIG smooths
# (smoothing_weight > 0). Writes DIR/<run>/fit_summary.md and prints one line per method and set: % of vertices under
# 1 mm (paired / detail region / every unmasked / with data) and the summed fit seconds.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${MLW_BUILD_DIR:-$root/build}"
work=/tmp/mlw_validation
if [ "${1:-}" = "--work" ]; then work="$2"; shift 2; fi
[ $# -ge 1 ] || { echo "usage: $0 [--work DIR] CONFIG.yaml [CONFIG.yaml ...]" >&2; exit 1; }
for config in "$@"; do
  [ -f "$config" ] || { echo "validate_fit_schedule: $config: no such file" >&2; exit 1; }
done

make_set () {  # make_set NAME mlw_synth-arguments...
  local name="$1"; shift
  [ -f "$work/$name/manifest.csv" ] || "$build/apps/mlw_synth" scans "$@" --out "$work/$name" --quiet
}
mkdir -p "$work"
make_set noisy --set validation --count 2
make_set occluded --set unseen_occluded --seed 78 --first-identity 310000 --count 2
make_set seen --set noisy --seed 91 --first-identity 320000 --count 1
make_set unseen --set unseen_noisy --seed 92 --first-identity 330000 --count 1

baseline="$root/launch_configs/fit_static.yaml"
if grep -Eq '^  smoothing_weight: *[1-9]' "$1"; then baseline="$root/launch_configs/fit_smooth.yaml"; fi
# mlw_eval names a method after its config's file name: copies keep the baseline and candidates apart.
run="$work/run_$(date +%Y%m%d_%H%M%S)"
mkdir -p "$run/configs"
cp "$baseline" "$run/configs/shipped.yaml"
configs=("$run/configs/shipped.yaml")
echo "shipped.yaml: $baseline" > "$run/configs/copied_from.txt"
for config in "$@"; do
  name="$(basename "$config" .yaml)"
  while [ -e "$run/configs/$name.yaml" ]; do name="${name}_"; done  # shipped, or a name given twice
  cp "$config" "$run/configs/$name.yaml"
  echo "$name.yaml: $config" >> "$run/configs/copied_from.txt"
  configs+=("$run/configs/$name.yaml")
done
methods=()
for config in "${configs[@]}"; do methods+=("mlw_$(basename "$config" .yaml)"); done
list=$(IFS=,; echo "${configs[*]}")
"$build/apps/mlw_eval" fit --set "$work/noisy" --set "$work/occluded" --set "$work/seen" --set "$work/unseen" \
  --configs "$list" --methods "${methods[@]}" --out "$run" --threads 1 --no-vertex-files --no-plots > "$run/log.txt" 2>&1 ||
  { tail -5 "$run/log.txt" >&2; sed 's/^/  copy of /' "$run/configs/copied_from.txt" >&2
    echo "validate_fit_schedule: mlw_eval failed (log: $run/log.txt)" >&2; exit 1; }

python3 - "$run/fit_summary.csv" "$run/fit_scans.csv" <<'PY'
import collections, csv, sys
seconds = collections.defaultdict(float)
for row in csv.DictReader(open(sys.argv[2])):
    seconds[(row["method"], row["set"])] += float(row["seconds"] or 0)
pct = lambda row, key: "%.1f" % (100 * float(row[key]))
for row in csv.DictReader(open(sys.argv[1])):
    print("%-24s %-9s %s / %s / %s / %s   %.0f s" % (row["method"][4:], row["set"], pct(row, "truth_below_1mm"),
          pct(row, "truth_detail_below_1mm"), pct(row, "truth_all_below_1mm"), pct(row, "truth_with_data_below_1mm"),
          seconds[(row["method"], row["set"])]))
PY
echo "validate_fit_schedule: tables in $run/fit_summary.md"
