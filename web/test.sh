#!/usr/bin/env bash
# The shading explorer's tests: builds web/dist/, then
#   - renders every conformance scene and gallery example with the
#     WebAssembly build under Node and compares it with native glint, and
#     the WebAssembly renders with Mesa (glint_conformance_tests);
#   - drives the page in Debian's headless Chromium (puppeteer-core).
# Usage: web/test.sh [NATIVE_BUILD] (default build/, with glint and the tests).
set -euo pipefail
web=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$web")
native=$(cd "${1:-$root/build}" && pwd)
bash "$web/build.sh"
renders="$root/build/web/renders"
rm -rf "$renders"
export GLINT="$native/glint" GLINT_WEB_RENDERS="$renders" CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
# Debian's emscripten 3.1.6 glue breaks under Node 20's built-in fetch.
node --no-experimental-fetch --test "$web/test/"
"$native/tests/glint_conformance_tests" --gtest_filter='WebAssembly.*' --gtest_brief=1
