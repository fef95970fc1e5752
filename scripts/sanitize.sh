#!/usr/bin/env bash
# Builds the tests with AddressSanitizer + UBSan (GCC, build-asan/) and runs them in one
# process: by default the fast subset (every test but the trainings, populations, the
# browser and the data-parallel runs, which take minutes under the sanitizers), or those
# of a gtest filter. Any sanitizer report aborts the run with the report on stderr.
#   scripts/sanitize.sh                  # the fast subset
#   scripts/sanitize.sh slow             # the rest (trainings, populations: minutes)
#   scripts/sanitize.sh 'Npy.*:Bvh.*'    # a gtest filter
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
# The tests labelled slow in tests/labels.txt (as ctest labels them).
SLOW=$(sed -n 's/^slow: *//p' tests/labels.txt)
filter=${1:-"*-$SLOW"}
[ "$filter" = slow ] && filter=$SLOW
if [ ! -f build-asan/build.ninja ]; then
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DGAMMA_SANITIZE=address,undefined
fi
cmake --build build-asan -j2 --target gamma_tests gamma
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
# print_stacktrace: UBSan names the line. Leaks inside HDF5 and LibTorch on the damaged
# files of the fuzz corpus are theirs (tests/fuzz/lsan.supp); any other leak fails the run.
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# allocator_may_return_null: a C library (HDF5) may ask malloc for a size read from a damaged
# file and handle the failure itself; a failed C++ new is still a fatal report.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/tests/fuzz/lsan.supp:print_suppressions=0}
start=$(date +%s)
build-asan/gamma_tests --gtest_filter="$filter" --gtest_brief=1
echo "sanitize: passed in $(( $(date +%s) - start )) s (filter $filter)"
