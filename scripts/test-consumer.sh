#!/usr/bin/env bash
# Installs a glint build into a fresh prefix, builds examples/consumer against
# it with CMake (find_package) and with pkg-config, and checks that both
# render a scene exactly as the glint CLI does (and so does the installed
# Python module, where the build has one).
# Usage: scripts/test-consumer.sh [BUILD_DIR]   (default: build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build=${1:-build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
[ -f "$prefix/lib/cmake/glint/glintConfig.cmake" ] || { echo "test-consumer: no CMake package installed"; exit 1; }
[ -x "$prefix/bin/glint" ] || { echo "test-consumer: the CLI was not installed"; exit 1; }
thumbnailer="$prefix/share/thumbnailers/glint.thumbnailer"
grep -qx 'Exec=glint thumbnail --size %s %i %o' "$thumbnailer" 2>/dev/null ||
  { echo "test-consumer: no thumbnailer entry installed at $thumbnailer"; exit 1; }

cmake -S examples/consumer -B "$work/cmake" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$work/cmake" >/dev/null
PKG_CONFIG_PATH="$prefix/lib/pkgconfig" bash -c \
  "c++ -std=c++20 examples/consumer/render_scene.cpp \$(pkg-config --cflags --libs --static glint) -o '$work/pkgconfig'"

scene=examples/teapot.json
"$prefix/bin/glint" render "$scene" -o "$work/cli.png" --width 160 --height 120
status=0
for consumer in "$work/cmake/render_scene" "$work/pkgconfig"; do
  "$consumer" "$scene" "$work/out.png" 160 120 >/dev/null
  if cmp -s "$work/cli.png" "$work/out.png"; then
    echo "consumer: $(basename "$consumer") built against the installed glint renders $scene as the CLI does"
  else
    echo "consumer: $(basename "$consumer") renders $scene differently from the CLI"
    status=1
  fi
done
# Other model formats: the installed CLI reads them through the installed
# glint-assimp.so, found from where the CLI lies (not the build tree's).
if [ -f "$prefix/lib/glint/glint-assimp.so" ]; then
  tail -c +2 tests/fuzz/seeds/model/cube-binary.stl > "$work/cube.stl"
  # Run as installed, and through a link elsewhere (as /usr/bin/glint -> /opt/glint/bin/glint).
  mkdir "$work/links" && ln -s "$prefix/bin/glint" "$work/links/glint"
  for cli in "$prefix/bin/glint" "$work/links/glint"; do
    rm -f "$work/cube.png"
    LD_DEBUG=files "$cli" render "$work/cube.stl" -o "$work/cube.png" --width 64 --height 64 2> "$work/ld.log"
    if [ -s "$work/cube.png" ] && grep -q "file=$prefix/lib/glint/glint-assimp.so .*generating link map" "$work/ld.log"; then
      echo "consumer: the installed CLI ($cli) reads an STL model through $prefix/lib/glint/glint-assimp.so"
    else
      echo "consumer: the installed CLI ($cli) did not read an STL model through the installed glint-assimp.so"
      grep "glint-assimp" "$work/ld.log" | head -3
      status=1
    fi
  done
fi
# The Python module, where the build has it: installed into the prefix's
# site-packages, it imports from there and renders as the CLI does.
if grep -q '^GLINT_PYTHON:BOOL=ON' "$build/CMakeCache.txt"; then
  site=$(sed -n 's/^GLINT_PYTHON_INSTALL_DIR:STRING=//p' "$build/CMakeCache.txt")
  [ -f "$prefix/$site/glint/__init__.py" ] || { echo "test-consumer: no Python package at $prefix/$site/glint"; exit 1; }
  (cd "$work" && PYTHONPATH="$prefix/$site" /usr/bin/python3 -c \
    "import glint, sys; assert glint.__file__.startswith(sys.argv[1]); glint.render(sys.argv[2], width=160, height=120).save('py.png')" \
    "$prefix" "$root/$scene")
  if cmp -s "$work/cli.png" "$work/py.png"; then
    echo "consumer: the Python module installed in $site renders $scene as the CLI does"
  else
    echo "consumer: the installed Python module renders $scene differently from the CLI"
    status=1
  fi
  if [ -f "$prefix/lib/glint/glint-assimp.so" ]; then
    (cd "$work" && LD_DEBUG=files PYTHONPATH="$prefix/$site" /usr/bin/python3 -c \
      "import glint, sys; glint.render(sys.argv[1], width=64, height=64).save('py-cube.png')" "$work/cube.stl" \
      2> "$work/ld-py.log")
    if grep -q "file=$prefix/lib/glint/glint-assimp.so .*generating link map" "$work/ld-py.log"; then
      echo "consumer: the installed Python module reads an STL model through $prefix/lib/glint/glint-assimp.so"
    else
      echo "consumer: the installed Python module did not read an STL model through the installed glint-assimp.so"
      status=1
    fi
  fi
fi
exit $status
