#!/usr/bin/env bash
# `cpack -G DEB` makes pcl-mlwave_<version>_<arch>.deb and pcl-mlwave-dev_<version>_<arch>.deb with their Debian
# dependencies (dpkg-shlibdeps); they install with apt-get, mlw_fit and mlw_info work from /usr with the data in
# /usr/share/pcl_mlwave, and the packages are purged again, also when a check fails.
# Needs root (as in CI); exits 77 (skipped) otherwise, or where pcl-mlwave is already installed.
# Usage: debian_package_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build="$1"
work="$2"
source "$(dirname "$0")/fit_checks.sh"
unset MLW_DATA_DIR LD_LIBRARY_PATH

if [ "$(id -u)" -ne 0 ]; then
  echo "install test: SKIPPED: installing a .deb into /usr needs root (CI runs as root)"
  exit 77
fi
for tool in dpkg dpkg-deb apt-get; do
  if ! command -v "$tool" > /dev/null; then
    echo "install test: SKIPPED: no $tool, not a Debian system"
    exit 77
  fi
done
command -v dpkg-shlibdeps > /dev/null || fail "dpkg-shlibdeps missing: install dpkg-dev (scripts/setup.sh does)"
for package in pcl-mlwave pcl-mlwave-dev; do
  if dpkg-query -W -f='${Status}' "$package" 2> /dev/null | grep -q "ok installed"; then
    echo "install test: SKIPPED: $package is already installed on this system; not replacing it" \
      "(dpkg --purge pcl-mlwave-dev pcl-mlwave removes it)"
    exit 77
  fi
done

version="$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$build/CPackConfig.cmake")"
[ -n "$version" ] || fail "no CPACK_PACKAGE_VERSION in $build/CPackConfig.cmake"
architecture="$(dpkg --print-architecture)"
rm -rf "$work"
mkdir -p "$work"
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/packages") > "$work/cpack.log" 2>&1 ||
  fail "cpack -G DEB failed:"$'\n'"$(tail -40 "$work/cpack.log")"
runtime="$work/packages/pcl-mlwave_${version}_${architecture}.deb"
dev="$work/packages/pcl-mlwave-dev_${version}_${architecture}.deb"
[ -f "$runtime" ] && [ -f "$dev" ] || fail "cpack made no $runtime and $dev:"$'\n'"$(ls "$work/packages")"

# Declared dependencies: the shared libraries the binaries link (PCL, libc, ...), and -dev on its runtime.
depends="$(dpkg-deb -f "$runtime" Depends)"
for needed in libc6 libpcl-common libyaml-cpp; do
  grep -q "$needed" <<<"$depends" || fail "$runtime does not depend on $needed: Depends: $depends"
done
dev_depends="$(dpkg-deb -f "$dev" Depends)"
grep -qF "pcl-mlwave (= $version)" <<<"$dev_depends" || fail "$dev does not depend on pcl-mlwave (= $version): $dev_depends"
contents="$(dpkg-deb -c "$runtime")"
for file in ./usr/bin/mlw_fit ./usr/bin/mlw_info ./usr/share/pcl_mlwave/models/default.mlw.gz \
  ./usr/share/pcl_mlwave/launch_configs/landmarks/bosphorus.yaml ./usr/share/pcl_mlwave/data/sample/bs000_E_HAPPY_0.lm3; do
  grep -qF " $file" <<<"$contents" || fail "$runtime holds no $file"
done
if grep -q "/usr/include/" <<<"$contents"; then fail "$runtime holds headers; they belong to $dev"; fi
dev_contents="$(dpkg-deb -c "$dev")"
for file in ./usr/include/pcl/mlwave/common/mesh.h pcl_mlwave/pcl_mlwaveConfig.cmake; do
  grep -qF "$file" <<<"$dev_contents" || fail "$dev holds no $file"
done

purge () {
  dpkg --purge pcl-mlwave-dev pcl-mlwave > "$work/purge.log" 2>&1 || true
}
trap purge EXIT
trap 'exit 1' INT TERM HUP
DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "$runtime" "$dev" > "$work/apt.log" 2>&1 ||
  fail "apt-get install of the packages failed:"$'\n'"$(tail -30 "$work/apt.log")"
check_installed_tools /usr/bin /usr/share/pcl_mlwave "$work"
grep -q 'pcl_mlwave_DATA_DIR' /usr/lib/cmake/pcl_mlwave/pcl_mlwaveConfig.cmake ||
  grep -q 'pcl_mlwave_DATA_DIR' /usr/lib/*/cmake/pcl_mlwave/pcl_mlwaveConfig.cmake ||
  fail "the installed package config sets no pcl_mlwave_DATA_DIR"

trap - EXIT
dpkg --purge pcl-mlwave-dev pcl-mlwave > "$work/purge.log" 2>&1 || fail "dpkg --purge failed:"$'\n'"$(cat "$work/purge.log")"
[ ! -e /usr/bin/mlw_fit ] && [ ! -e /usr/share/pcl_mlwave ] || fail "files are left in /usr after purging the packages"
echo "install test: $(basename "$runtime") and $(basename "$dev") installed, worked and were purged"
rm -rf "$work"
