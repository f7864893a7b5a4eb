#!/usr/bin/env bash
# Runs a script in the Qt GUI (paraview --script=SCRIPT, no --exit), waits until the script has
# printed its verdict and the GUI had time to paint its panels, saves the whole X screen as
# OUT.png (xshot.py), then stops that paraview by its PID.
# Usage: gui_shot.sh SCRIPT OUT.png   (DISPLAY must be set)
# Lines the script prints starting with "report: " are shown with the verdict.
set -uo pipefail
script="$1"; out="$2"
here="$(cd "$(dirname "$0")" && pwd)"
log="$(mktemp)"
# A fresh settings folder: no welcome dialog, the display properties in their own panel (so
# the representation's groups are on screen, not below the filter's).
cfg="$(mktemp -d)"
mkdir -p "$cfg/ParaView"
# (ParaView 5.11 reads ParaView5.11.0.ini, key GeneralSettings.ShowWelcomeDialog in [General].)
printf '[General]\nGeneralSettings.ShowWelcomeDialog=false\n' >"$cfg/ParaView/ParaView5.11.0.ini"
printf '{ "settings" : { "GeneralSettings" : { "PropertiesPanelMode" : 1 } } }\n' \
  >"$cfg/ParaView/ParaView-UserSettings.json"
BE_GUI=1 XDG_CONFIG_HOME="$cfg" paraview --script="$script" >"$log" 2>&1 &
pid=$!
for _ in $(seq 240); do
  grep -qE "all checks passed|check\(s\) failed|Traceback" "$log" && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.5
done
sleep 4 # the event loop paints the panels after the script returns
# close the welcome dialog (its Close button), open the Display tab, search its properties;
# BE_GUI_NOCLICK=1 keeps the screen as the script left it (the tests that drive the GUI
# themselves)
if [ -z "${BE_GUI_NOCLICK:-}" ]; then
  /usr/bin/python3 "$here/xclick.py" 892 576 126 370 133 423 --type "${BE_GUI_SEARCH:-}"
  sleep 3
fi
/usr/bin/python3 "$here/xshot.py" "$out"
shot=$?
kill "$pid" 2>/dev/null; sleep 1; kill -9 "$pid" 2>/dev/null
rm -rf "$cfg"
grep -E "FAIL:|check\(s\) failed|all checks passed|Traceback|^report: " "$log"
if [ $shot -eq 0 ] && grep -q "all checks passed" "$log" && ! grep -q "FAIL:" "$log" &&
   /usr/bin/python3 -c "
import sys
from PIL import Image, ImageStat
s = ImageStat.Stat(Image.open(sys.argv[1]).convert('L'))
sys.exit(0 if s.stddev[0] > 10 else 'the GUI screenshot is blank')" "$out"; then
  rm -f "$log"; echo "GUI screenshot: $out"; exit 0
fi
echo "--- GUI log"; cat "$log"; rm -f "$log"; exit 1
