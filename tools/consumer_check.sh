#!/usr/bin/env bash
# The installed package as a renderer's build uses it: installs BUILD into a temporary prefix,
# then configures, builds and runs examples/consumer against it with the Makefile and Ninja
# generators. Checks that the sharded bake gives the one bake's bytes, that a second build with
# nothing changed bakes nothing (the file keeps its time stamp), and that touching the library
# bakes again and reuses every material.
# Usage: tools/consumer_check.sh [BUILD]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(cd "${1:-build}" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > /dev/null
test -f "$work/prefix/lib/cmake/brdfbake/brdfbakeConfig.cmake"
test -f "$work/prefix/lib/cmake/brdfbake/brdfbakeConfigVersion.cmake"
test -x "$work/prefix/bin/brdfbake"
test -f "$work/prefix/include/brdfbake/baked_library_generated.h"

fail() { echo "consumer_check: $*" >&2; exit 1; }
generators=("Unix Makefiles")
command -v ninja > /dev/null && generators+=("Ninja")
for gen in "${generators[@]}"; do
  src="$work/src-${gen// /_}" bin="$work/build-${gen// /_}"
  cp -r examples/consumer "$src"
  cmake -S "$src" -B "$bin" -G "$gen" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$bin" -j2 > "$work/first.log" 2>&1 || { cat "$work/first.log"; fail "$gen: first build failed"; }
  grep -q "brdfbake: baking" "$work/first.log" || fail "$gen: the first build did not bake"
  "$bin/consumer" "$bin/materials.brdfbake" "$bin/sharded.brdfbake"
  cmp "$bin/materials.brdfbake" "$bin/sharded.brdfbake" || fail "$gen: two shards merged differ from one bake"
  stamp=$(stat -c %Y.%N "$bin/materials.brdfbake" 2> /dev/null || stat -c %Y "$bin/materials.brdfbake")
  sleep 1
  cmake --build "$bin" -j2 > "$work/second.log" 2>&1
  if grep -q "brdfbake: baking" "$work/second.log"; then cat "$work/second.log"; fail "$gen: a build with nothing changed baked again"; fi
  [ "$(stat -c %Y.%N "$bin/materials.brdfbake" 2> /dev/null || stat -c %Y "$bin/materials.brdfbake")" = "$stamp" ] ||
    fail "$gen: a build with nothing changed rewrote the baked file"
  touch "$src/materials.json"
  cmake --build "$bin" -j2 > "$work/third.log" 2>&1
  grep -q "brdfbake: baking materials.json" "$work/third.log" || { cat "$work/third.log"; fail "$gen: touching the library did not bake again"; }
  grep -q "rebuilt 0, reused 3, removed 0" "$work/third.log" || { cat "$work/third.log"; fail "$gen: the re-bake did not reuse every material"; }
  echo "consumer_check: $gen: installed package, brdfbake_bake (1 and 2 shards), no-op rebuild and re-bake all hold"
done
