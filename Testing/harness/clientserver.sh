#!/usr/bin/env bash
# Starts a real pvserver (optionally under mpiexec -np N) on a free loopback port, runs a
# pvpython client script against it, and stops the server.
# Usage: clientserver.sh NPROCS CLIENT_SCRIPT [ARGS...]   (DISPLAY must be set)
set -euo pipefail
np="$1"; shift
script="$1"; shift
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1]); s.close()')
log="$(mktemp -t pvserver.XXXXXX.log)"
if [ "$np" -gt 1 ]; then
  mpiexec --allow-run-as-root --oversubscribe -np "$np" pvserver --server-port="$port" \
    --force-offscreen-rendering >"$log" 2>&1 &
else
  pvserver --server-port="$port" --force-offscreen-rendering >"$log" 2>&1 &
fi
spid=$!
cleanup() { kill "$spid" 2>/dev/null || true; sleep 0.5; kill -9 "$spid" 2>/dev/null || true; }
trap cleanup EXIT
for _ in $(seq 300); do # up to a minute: pvserver starts slowly on a loaded machine
  grep -q "Accepting connection" "$log" 2>/dev/null && break
  kill -0 "$spid" 2>/dev/null || { cat "$log"; echo "pvserver died" >&2; exit 1; }
  sleep 0.2
done
set +e
BE_SERVER_PORT="$port" BE_SERVER_NPROCS="$np" pvpython --force-offscreen-rendering "$script" "$@"
rc=$?
set -e
if [ $rc -ne 0 ]; then echo "--- pvserver log"; cat "$log"; fi
rm -f "$log"
exit $rc
