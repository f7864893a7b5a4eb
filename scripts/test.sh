#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds incrementally, then runs
#  1. ctest in build/ (unit, pvpython, render, clientserver, mpi),
#  2. the unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/),
#  3. a libFuzzer target per tractogram parser, about a minute each (build-fuzz/, clang).
# Usage: scripts/test.sh [ctest args...]     BE_FUZZ_SECONDS=60 by default.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
jobs="${BE_JOBS:-2}"
fuzz_seconds="${BE_FUZZ_SECONDS:-60}"

"$here/setup.sh" "$root/build" || { echo "setup/build failed"; exit 1; }

if [ ! -f "$root/build-asan/build.ninja" ]; then
  cmake -S "$root" -B "$root/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DBE_CORE_ONLY=ON -DBE_SANITIZE=ON >/dev/null || exit 1
fi
cmake --build "$root/build-asan" -j "$jobs" || { echo "sanitizer build failed"; exit 1; }

if [ ! -f "$root/build-fuzz/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$root/build-fuzz" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DBE_CORE_ONLY=ON -DBE_FUZZ=ON -DBE_SANITIZE=ON -DBE_FUZZ_SECONDS="$fuzz_seconds" >/dev/null || exit 1
fi
cmake --build "$root/build-fuzz" -j "$jobs" || { echo "fuzz build failed"; exit 1; }

passed=0; failed=0
run_ctest() {
  local dir="$1"; shift
  local log; log="$(mktemp)"
  echo "== ctest in $dir $*"
  ( cd "$dir" && ctest --output-on-failure "$@" ) 2>&1 | tee "$log"
  local line; line="$(grep -E 'tests passed, [0-9]+ tests failed out of [0-9]+' "$log" | tail -1)"
  if [ -z "$line" ]; then
    failed=$((failed + 1))
  else
    local total nfail
    total="$(echo "$line" | sed -E 's/.*out of ([0-9]+).*/\1/')"
    nfail="$(echo "$line" | sed -E 's/.* ([0-9]+) tests failed.*/\1/')"
    passed=$((passed + total - nfail)); failed=$((failed + nfail))
  fi
  rm -f "$log"
}
run_ctest "$root/build" -j "$jobs" "$@"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 run_ctest "$root/build-asan" -j "$jobs" -L unit
run_ctest "$root/build-fuzz" -j "$jobs" -L fuzz

echo
echo "suite: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
