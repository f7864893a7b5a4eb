#!/usr/bin/env bash
# The demo's state file in the Qt client, two ways:
# 1. exactly as a user opens it: PV_PLUGIN_PATH=<plugin folder> paraview --state=STATE (no
#    script); once the view has rendered, the whole X screen is saved as SHOT.png and
#    screen_check.py compares the view area on it with the demo's own image REF.png; then
#    that paraview is stopped by its PID;
# 2. paraview --script=SCRIPT --exit, the script loading STATE with LoadState inside the Qt
#    client (paraview rejects --state together with --script) and checking the pipeline.
# Both run with a fresh settings folder whose only entry turns off ParaView's welcome dialog:
# it is modal (QDialog::exec) and stalls the state loading until someone clicks Close.
# Usage: gui_state.sh STATE REF.png SHOT.png SCRIPT   (DISPLAY set, PV_PLUGIN_PATH set)
set -uo pipefail
state="$1"; ref="$2"; shot="$3"; script="$4"
here="$(cd "$(dirname "$0")" && pwd)"
cfg="$(mktemp -d)"; log="$(mktemp)"
mkdir -p "$cfg/ParaView"
printf '[General]\nGeneralSettings.ShowWelcomeDialog=false\n' >"$cfg/ParaView/ParaView5.11.0.ini"
rc=0
XDG_CONFIG_HOME="$cfg" paraview --state="$state" >"$log" 2>&1 &
pid=$!
ok=1
for _ in $(seq 45); do
  sleep 2
  kill -0 "$pid" 2>/dev/null || { echo "FAIL: paraview --state exited early"; break; }
  /usr/bin/python3 "$here/xshot.py" "$shot" &&
    /usr/bin/python3 "$here/screen_check.py" "$shot" "$ref" --quiet && { ok=0; break; }
done
[ $ok -eq 0 ] || /usr/bin/python3 "$here/screen_check.py" "$shot" "$ref"
kill "$pid" 2>/dev/null; for _ in $(seq 20); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
kill -9 "$pid" 2>/dev/null
if [ $ok -ne 0 ]; then echo "FAIL: paraview --state=$state (screen: $shot)"; echo "--- GUI log"; cat "$log"; rc=1; fi
rm -rf "$cfg"; cfg="$(mktemp -d)"; mkdir -p "$cfg/ParaView"
printf '[General]\nGeneralSettings.ShowWelcomeDialog=false\n' >"$cfg/ParaView/ParaView5.11.0.ini"
BE_GUI=1 XDG_CONFIG_HOME="$cfg" timeout 120 paraview --script="$script" --exit >"$log" 2>&1
prc=$?
grep -E "FAIL:|check\(s\) failed|all checks passed|Traceback|GUI render" "$log"
if [ $prc -ne 0 ] || ! grep -q "all checks passed" "$log" || grep -q "FAIL:" "$log"; then
  echo "--- GUI log (--script)"; cat "$log"; rc=1
fi
rm -rf "$cfg" "$log"
[ $rc -eq 0 ] && echo "GUI screenshot: $shot"
exit $rc
