#!/bin/sh
# Fuzzes the parser (fuzz_parser) and then the whole front end (fuzz_frontend: parse + flatten)
# with libFuzzer, SECONDS each (default 60), seeded with the Modelica compliance suite. Fails on
# any crash, sanitizer report, timeout or out-of-memory. Usage:
#   tests/fuzz/run.sh [SECONDS] [TARGET...]
# Longer runs: tests/fuzz/run.sh 3600 fuzz_frontend (each target's corpus in
# build/fuzz/corpus-TARGET grows across runs).
set -eu
seconds=${1:-60}
if [ $# -gt 0 ]; then shift; fi
targets=${*:-fuzz_parser fuzz_frontend}
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${LBRM_FUZZ_BUILD:-$root/build/fuzz}
shared=${LBRM_SHARED_DIR:-$root/../shared}

launcher=
if command -v ccache >/dev/null; then
    launcher=-DCMAKE_CXX_COMPILER_LAUNCHER=ccache
    CCACHE_BASEDIR=$root
    export CCACHE_BASEDIR
fi
# shellcheck disable=SC2086 # an empty launcher is no argument
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DLBRM_FUZZ=ON -DLBRM_TESTS=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo $launcher >"$build.configure.log" 2>&1 ||
    { cat "$build.configure.log"; exit 1; }
# shellcheck disable=SC2086 # word splitting of the target list is intended
cmake --build "$build" --target $targets -j2

seeds=$build/seeds
mkdir -p "$seeds"
suite=$shared/conformance/modelica-compliance
if [ -d "$suite" ]; then
    # one seed per file, named by content so reruns do not duplicate
    find "$suite" -name '*.mo' -size -64k | while read -r f; do
        cp "$f" "$seeds/$(cksum <"$f" | cut -d' ' -f1).mo"
    done
else
    echo "note: $suite not found, fuzzing without seeds"
fi

cd "$build/tests/fuzz"
for target in $targets; do
    corpus=$build/corpus-$target
    mkdir -p "$corpus"
    echo "fuzzing $target for $seconds s"
    # -timeout=240: a unit slower than that is a hang and fails the run. Slow but finite inputs
    # (see findings/README.md: up to 75 s under the instrumentation on a loaded machine) are a
    # known parser bug that would otherwise fail runs at random.
    "./$target" -max_len=65536 -max_total_time="$seconds" -timeout=240 -rss_limit_mb=2048 \
        -print_final_stats=1 "$corpus" "$seeds"
done
