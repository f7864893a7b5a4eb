#!/usr/bin/env bash
# Runs a script in the Qt GUI (paraview --script=... --exit). The GUI exits 0 even when the
# script raises, so the verdict is read from the script's own output.
set -uo pipefail
log="$(mktemp)"
BE_GUI=1 timeout 240 paraview --script="$1" --exit >"$log" 2>&1
rc=$?
grep -E "FAIL:|check\(s\) failed|all checks passed|Traceback|Error" "$log"
if [ $rc -eq 0 ] && grep -q "all checks passed" "$log" && ! grep -q "FAIL:" "$log"; then
  rm -f "$log"; exit 0
fi
echo "--- GUI log"; cat "$log"; rm -f "$log"; exit 1
