#!/usr/bin/env bash
# `cmake --install` into a scratch prefix, the prefix moved elsewhere, then the installed mlw_fit and mlw_info run
# from an unrelated folder: libpcl_mlwave must come from the moved prefix (RUNPATH $ORIGIN/../lib) and the model,
# launch configs and landmark tables from its share/pcl_mlwave, not from the source or build tree.
# Usage: relocated_prefix_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build="$1"
work="$2"
source "$(dirname "$0")/fit_checks.sh"
unset MLW_DATA_DIR LD_LIBRARY_PATH

rm -rf "$work"
mkdir -p "$work/moved"
cmake --install "$build" --prefix "$work/staged" > "$work/install.log" 2>&1 ||
  fail "cmake --install failed:"$'\n'"$(cat "$work/install.log")"
mv "$work/staged" "$work/moved/prefix"
prefix="$work/moved/prefix"
[ ! -e "$work/staged" ] || fail "$work/staged still exists after the move"

libraries="$(ldd "$prefix/bin/mlw_fit")"
loaded="$(awk '$1 ~ /^libpcl_mlwave\.so/ && $2 == "=>" { print $3 }' <<<"$libraries")"
[ -n "$loaded" ] && [[ "$(realpath "$loaded")" == "$prefix"/lib/* ]] ||
  fail "$prefix/bin/mlw_fit does not load libpcl_mlwave from the moved prefix:"$'\n'"$libraries"
if grep -qF "$work/staged" "$prefix/lib/cmake/pcl_mlwave/pcl_mlwaveConfig.cmake"; then
  fail "the package config names the prefix it was installed to, not a path relative to itself"
fi
grep -q 'pcl_mlwave_DATA_DIR' "$prefix/lib/cmake/pcl_mlwave/pcl_mlwaveConfig.cmake" ||
  fail "the package config does not set pcl_mlwave_DATA_DIR"

check_installed_tools "$prefix/bin" "$prefix/share/pcl_mlwave" "$work"
rm -rf "$work"
