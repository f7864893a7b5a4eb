#!/usr/bin/env bash
# The demo end to end: scripts/demo.py (or, with --server, scripts/demo_server.py against a
# pvserver) writes the figures and the state file; then a fresh pvpython reopens the state
# (test_demo_state.py) and every figure the demo promises must exist.
# Usage: test_demo.sh OUTDIR [--server]   (BE_PLUGIN set, DISPLAY set)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="$1"; shift
rm -rf "$out"; mkdir -p "$out"
if [ "${1:-}" = "--server" ]; then
  "$root/Testing/harness/clientserver.sh" 1 "$root/scripts/demo_server.py" "$out" "$BE_PLUGIN"
else
  pvpython --force-offscreen-rendering "$root/scripts/demo.py" "$out" "$BE_PLUGIN"
fi
missing=0
for f in fig1_streamtubes fig2_direction fig2_ismi fig2_distance fig3_marker fig4_small \
         fig4_large fig5_fibers fig5_hull fig6_direction fig6_distance fig7_plane fig9_along \
         fig9_above overview_ismi; do
  [ -s "$out/$f.png" ] || { echo "FAIL: the demo wrote no $f.png"; missing=1; }
done
for f in bundle0.trk bundle1.tck bundleexplorer.pvsm; do
  [ -s "$out/$f" ] || { echo "FAIL: the demo wrote no $f"; missing=1; }
done
cd "$here"
pvpython --force-offscreen-rendering test_demo_state.py "$out"
exit $missing
