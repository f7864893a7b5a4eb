#!/usr/bin/env bash
# Runs a test command on the harness's Xvfb: run.sh STATEDIR COMMAND...
set -euo pipefail
state="$1"; shift
if [ ! -f "$state/xvfb.display" ]; then
  echo "no Xvfb running (the xvfb_start test fixture must run first)" >&2
  exit 1
fi
export DISPLAY="$(cat "$state/xvfb.display")"
exec "$@"
