#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each for
# FUZZ_SECONDS (default 60). A crash or hang is copied into
# tests/fuzz/regressions/<target>/, which the test suite replays, and fails the run.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
seconds=${FUZZ_SECONDS:-60}
missing=()
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DGLINT_FUZZ=ON -DGLINT_TESTS=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz >/dev/null
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
status=0
for target in scene obj render explorer spectral manifest model model_reply image; do
  corpus="build-fuzz/corpus/$target"
  mkdir -p "$corpus" "build-fuzz/artifacts/$target"
  seeds=("tests/fuzz/seeds/$target" "tests/fuzz/regressions/$target")
  [ "$target" = scene ] && seeds+=(tests/conformance)
  [ "$target" = image ] && seeds+=(tests/conformance/textures)
  [ "$target" = spectral ] && seeds+=(/usr/share/colord/cmf /usr/share/colord/illuminant /usr/share/colord/ref)
  existing=()
  for d in "${seeds[@]}"; do [ -d "$d" ] && existing+=("$d"); done
  log="build-fuzz/fuzz_$target.log"
  if ! "build-fuzz/tests/fuzz/fuzz_$target" "$corpus" "${existing[@]}" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$target/" >"$log" 2>&1; then
    status=1
    # The report from its first line (what went wrong and the top of its
    # stack), then each input it was found with, so that a run elsewhere can
    # be reproduced from its log alone.
    first=$(grep -m1 -n -E '==[0-9]+==ERROR|runtime error:|terminate called|ERROR: libFuzzer' "$log" | cut -d: -f1 || true)
    if [ -n "$first" ]; then sed -n "${first},$((first + 24))p" "$log"; else tail -30 "$log"; fi
    for f in build-fuzz/artifacts/$target/*; do
      [ -f "$f" ] || continue
      cp "$f" "tests/fuzz/regressions/$target/"
      echo "fuzz_$target: found $(basename "$f"), kept in tests/fuzz/regressions/$target/; its bytes, base64:"
      base64 -w 0 "$f" | head -c 8000
      echo
    done
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)
  [ -n "$runs" ] || runs=$(grep -oE '#[0-9]+' "$log" | tail -1 | tr -d '#')
  echo "fuzz_$target: ${runs:-?} executions in ${seconds}s, corpus $(ls "$corpus" | wc -l) inputs"
done
exit $status
