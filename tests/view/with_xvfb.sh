#!/bin/sh
# Runs a command on a private Xvfb display: ctest's launcher for the viewer tests that render (tests/view/
# test_render_*). Xvfb picks a free display number itself (-displayfd), so parallel ctest jobs never race for
# one, as two `xvfb-run -a` started at the same moment can.
# Usage: with_xvfb.sh XVFB COMMAND [ARGUMENT...]
set -u
xvfb="$1"
shift
dir=$(mktemp -d "${TMPDIR:-/tmp}/mlw_xvfb.XXXXXX") || exit 1
"$xvfb" -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -noreset 3>"$dir/display" 2>"$dir/log" &
server=$!
cleanup () {
  kill "$server" 2>/dev/null
  wait "$server" 2>/dev/null
  rm -rf "$dir"
}
trap 'cleanup; exit 130' INT TERM
# Xvfb writes the display number once it accepts connections.
tries=0
until grep -q '^[0-9][0-9]*$' "$dir/display" 2>/dev/null; do
  if ! kill -0 "$server" 2>/dev/null || [ "$tries" -ge 200 ]; then
    echo "with_xvfb.sh: Xvfb did not start:" >&2
    cat "$dir/log" >&2
    cleanup
    exit 1
  fi
  tries=$((tries + 1))
  sleep 0.05
done
DISPLAY=":$(head -n 1 "$dir/display")"
export DISPLAY
"$@"
status=$?
cleanup
exit "$status"
