#!/usr/bin/env bash
# The main job: installs what is missing, builds incrementally, then runs the demo on the
# built-in phantom and writes screenshots and a state file to out/demo.
# Usage: scripts/demo.sh [--server]   (--server: render on a pvserver on 127.0.0.1)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
"$here/setup.sh" "$root/build"
plugin="$root/build/lib/paraview-5.11/plugins/BundleExplorer/BundleExplorer.so"
out="${BE_DEMO_OUT:-$root/out/demo}"
mkdir -p "$out"

state="$(mktemp -d)"
xvfb_started=0
if [ -z "${DISPLAY:-}" ]; then
  "$root/Testing/harness/xvfb.sh" start "$state" >/dev/null
  export DISPLAY="$(cat "$state/xvfb.display")"
  xvfb_started=1
fi
cleanup() { [ "$xvfb_started" = 1 ] && "$root/Testing/harness/xvfb.sh" stop "$state"; rm -rf "$state"; }
trap cleanup EXIT

if [ "${1:-}" = "--server" ]; then
  "$root/Testing/harness/clientserver.sh" 1 "$here/demo_server.py" "$out" "$plugin"
else
  pvpython --force-offscreen-rendering "$here/demo.py" "$out" "$plugin"
fi
echo "demo output: $out"
