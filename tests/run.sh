#!/usr/bin/env bash
# The whole test suite (the README's second command; .ci/run calls it):
#   1. a RelWithDebInfo build with g++ and -Werror, and every ctest case;
#   2. an AddressSanitizer + UndefinedBehaviorSanitizer build with clang-14 of the unit tests and
#      the lbrm binary, running the unit tests and the tests/lang conformance cases;
#   3. 30-second libFuzzer runs of the parser and the front end (tests/fuzz/run.sh), if present.
# Then the ctest summary lines. Exit status 0 only if every stage passed.
# Environment: LBRM_BUILD_DIR (default build/), LBRM_JOBS (default 2).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LBRM_BUILD_DIR:-$root/build}"
jobs="${LBRM_JOBS:-2}"
start=$SECONDS
# a compiler cache where one is installed (.ci/run installs it: CI runs on one machine, so the
# objects of the last run are reused; a fresh machine just fills it)
launcher=()
if command -v ccache >/dev/null; then
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    export CCACHE_BASEDIR="$root"  # paths relative to the clone: clones elsewhere share objects
fi
failed=()
summary=()

stage() { printf '\n==== %s (%ds)\n' "$1" $((SECONDS - start)); }

run_ctest() {  # run_ctest NAME BUILD_DIR [ctest args...]
    local name=$1 dir=$2 log
    shift 2
    log="$dir/ctest.log"
    if (cd "$dir" && ctest --output-on-failure --timeout 300 -j"$jobs" "$@") >"$log" 2>&1; then
        :
    else
        failed+=("$name")
    fi
    # failures with their output, then the summary
    grep -E -A40 '\*\*\*Failed|\*\*\*Exception|\*\*\*Timeout' "$log" | head -200 || true
    local line
    line=$(grep -E 'tests passed|No tests were found' "$log" | tail -1 || true)
    summary+=("$name: ${line:-ctest did not finish (see $log)}")
    echo "${summary[-1]}"
}

# ---------------------------------------------------------------------------------------------
stage "release build (g++, RelWithDebInfo, -Werror)"
release="$build/release"
# (no debug information: it is most of the compile and link time, and no test needs it)
cmake -S "$root" -B "$release" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=g++ \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g0 -DNDEBUG" -DLBRM_WERROR=ON "${launcher[@]}" >/dev/null
if cmake --build "$release" -j"$jobs"; then
    stage "release tests"
    run_ctest "release (g++)" "$release"
else
    failed+=("release build")
    summary+=("release (g++): build failed")
fi

# ---------------------------------------------------------------------------------------------
stage "sanitizer build (clang-14, ASan+UBSan)"
asan="$build/asan"
# (-Wshadow=local is a g++ option; clang checks shadowing less finely and ignores it here)
cmake -S "$root" -B "$asan" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_CXX_FLAGS="-Wno-unknown-warning-option" -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
    -DLBRM_WERROR=ON -DLBRM_SANITIZE=ON "${launcher[@]}" >/dev/null
# only what the unit and tests/lang cases need: the unit test executables and lbrm
targets=(lbrm)
for dir in "$root"/tests/unit/*/; do
    module=$(basename "$dir")
    if compgen -G "$dir*.cpp" >/dev/null; then targets+=("unit_$module"); fi
done
if cmake --build "$asan" -j"$jobs" --target "${targets[@]}"; then
    stage "sanitizer tests (unit and tests/lang)"
    export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1"
    export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
    run_ctest "asan+ubsan (clang-14)" "$asan" -R '^(unit|lang)\.' -E '^lang\.registry$'
else
    failed+=("sanitizer build")
    summary+=("asan+ubsan (clang-14): build failed")
fi

# ---------------------------------------------------------------------------------------------
if [[ -f "$root/tests/fuzz/run.sh" ]]; then
    stage "fuzzing (30 s per target)"
    if sh "$root/tests/fuzz/run.sh" 30; then
        summary+=("fuzz: 30 s per target, no crash")
    else
        failed+=("fuzz")
        summary+=("fuzz: FAILED (see above)")
    fi
fi

# ---------------------------------------------------------------------------------------------
stage "summary"
for line in "${summary[@]}"; do echo "$line"; done
echo "total time: $((SECONDS - start)) s"
if ((${#failed[@]})); then
    echo "FAILED: ${failed[*]}"
    exit 1
fi
echo "all stages passed"
