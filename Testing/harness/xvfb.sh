#!/usr/bin/env bash
# One Xvfb for all display tests: "start STATEDIR" picks a free display, records display and
# PID in STATEDIR; "stop STATEDIR" kills exactly that PID (xvfb-run once leaked a server when
# the wrapped process crashed).
set -euo pipefail
cmd="$1"; state="$2"
mkdir -p "$state"
case "$cmd" in
  start)
    if [ -f "$state/xvfb.pid" ] && kill -0 "$(cat "$state/xvfb.pid")" 2>/dev/null; then
      exit 0
    fi
    for n in $(seq 91 140); do
      [ -e "/tmp/.X11-unix/X$n" ] || [ -e "/tmp/.X$n-lock" ] && continue
      # -noreset: by default the server resets when its last client leaves, and a test that
      # connected during that reset aborted with "bad X server connection".
      Xvfb ":$n" -screen 0 1280x1024x24 -nolisten tcp -noreset >"$state/xvfb.log" 2>&1 &
      pid=$!
      for _ in $(seq 50); do
        [ -e "/tmp/.X11-unix/X$n" ] && break
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.1
      done
      # Another Xvfb that grabbed the same display a moment earlier makes ours exit: only a
      # server still alive after a short wait owns the socket.
      sleep 0.5
      if kill -0 "$pid" 2>/dev/null && [ -e "/tmp/.X11-unix/X$n" ]; then
        echo "$pid" >"$state/xvfb.pid"
        echo ":$n" >"$state/xvfb.display"
        echo "Xvfb :$n (pid $pid)"
        exit 0
      fi
    done
    echo "could not start Xvfb (see $state/xvfb.log)" >&2
    exit 1
    ;;
  stop)
    if [ -f "$state/xvfb.pid" ]; then
      pid="$(cat "$state/xvfb.pid")"
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 30); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
      rm -f "$state/xvfb.pid" "$state/xvfb.display"
    fi
    ;;
  *) echo "usage: $0 start|stop STATEDIR" >&2; exit 2 ;;
esac
