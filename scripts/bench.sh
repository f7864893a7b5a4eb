#!/usr/bin/env bash
# Every benchmark in one go, each against its peer in the same run (nibabel, DIPY, MRtrix,
# ParaView's own routes): installs what is missing, builds incrementally, then runs
# Testing/Benchmarks/run_all.py, which prints one table of times, memory and ratios with the date
# and machine and writes it to out/bench/benchmarks.md (logs and per-benchmark JSON beside it).
# Usage: scripts/bench.sh [--quick] [--only NAMES] [--out DIR]   (takes about 40 min on 2 cores;
# --quick: tiny sizes, about a minute, checks that it runs; its numbers are not measurements)
# Exit code 1 when a benchmark failed to run (a missed target is marked in the table, not an error).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
"$here/setup.sh" "$root/build"

state="$(mktemp -d)"
xvfb_started=0
if [ -z "${DISPLAY:-}" ]; then
  "$root/Testing/harness/xvfb.sh" start "$state" >/dev/null
  export DISPLAY="$(cat "$state/xvfb.display")"
  xvfb_started=1
fi
cleanup() { [ "$xvfb_started" = 1 ] && "$root/Testing/harness/xvfb.sh" stop "$state"; rm -rf "$state"; }
trap cleanup EXIT

/usr/bin/python3 "$root/Testing/Benchmarks/run_all.py" --build "$root/build" --out "$root/out/bench" "$@"
