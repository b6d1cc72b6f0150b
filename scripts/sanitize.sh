#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer over the whole test suite (CI runs it after
# scripts/test.sh). Configures a second build folder, build-asan (or $SPOTTER_ASAN_BUILD_DIR),
# where the project's own code, its plugins and the test fixtures are compiled and linked with
# -fsanitize=address,undefined; the system's libraries (ODE, libtorch, OpenMPI, GoogleTest) are
# not. Then runs every ctest test with that build. A sanitizer finding fails the test it occurs
# in: ASan and LSan exit non-zero, UBSan halts at the first report (-fno-sanitize-recover and
# halt_on_error). Leaks inside the system libraries' own global initialization are suppressed by
# scripts/lsan.supp, each line with its reason.
#
#   scripts/sanitize.sh            # after scripts/setup.sh; SPOTTER_JOBS=N compile jobs (2)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${SPOTTER_ASAN_BUILD_DIR:-build-asan}
sanitize="-fsanitize=address,undefined"
flags="$sanitize -fno-sanitize-recover=undefined -fno-omit-frame-pointer"

started=$SECONDS
# Benchmarks are left out: they are timing programs, and the normal build runs their smoke test.
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPOTTER_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$sanitize" \
  -DCMAKE_SHARED_LINKER_FLAGS="$sanitize" -DCMAKE_MODULE_LINKER_FLAGS="$sanitize" >/dev/null
ninja -C "$build_dir" -j "${SPOTTER_JOBS:-2}"
built=$SECONDS
echo "sanitize: built $build_dir in $((built - started)) s"

export ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
# As scripts/test.sh: one BLAS/OpenMP thread per process.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
# The MPI test runs apart, with full malloc stacks (slow, so for it alone): OpenMPI and its
# components have no frame pointers, and its leaks are suppressed by the libraries on the stack.
mpi_test=sweep-cli.Sweep.TwoMpiRanksSplitTheGrid
status=0
ctest --test-dir "$build_dir" -j 2 --output-on-failure --timeout 1200 -E "$mpi_test" || status=$?
ASAN_OPTIONS=$ASAN_OPTIONS:fast_unwind_on_malloc=0 \
  ctest --test-dir "$build_dir" --output-on-failure --timeout 1200 -R "$mpi_test" || status=$?
echo "sanitize: tests ran in $((SECONDS - built)) s (exit status $status)"
exit $status
