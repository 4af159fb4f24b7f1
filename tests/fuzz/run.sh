#!/bin/sh
# Fuzzes the parser with libFuzzer for SECONDS (default 60), seeded with the Modelica compliance
# suite. Fails on any crash, sanitizer report, timeout or out-of-memory. Usage:
#   tests/fuzz/run.sh [SECONDS]
# Longer runs: tests/fuzz/run.sh 3600 (the corpus in build/fuzz/corpus grows across runs).
set -eu
seconds=${1:-60}
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${LBRM_FUZZ_BUILD:-$root/build/fuzz}
shared=${LBRM_SHARED_DIR:-$root/../shared}

CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DLBRM_FUZZ=ON -DLBRM_TESTS=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$build.configure.log" 2>&1 ||
    { cat "$build.configure.log"; exit 1; }
cmake --build "$build" --target fuzz_parser -j2

corpus=$build/corpus
seeds=$build/seeds
mkdir -p "$corpus" "$seeds"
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
./fuzz_parser -max_len=65536 -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 "$corpus" "$seeds"
