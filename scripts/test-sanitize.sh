#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer
# (build-asan/, -DNECKVAL_SANITIZE=ON; all our code and the Simbody headers
# we compile are instrumented, Simbody's libraries are not). .ci/run runs it
# after scripts/test.sh.
# Lean, to fit CI (docs/bad-input.md has the measured times):
#   -O1 -g: ASan's recommended level, much quicker to compile than Release's
#     -O3, with usable stacks; NDEBUG as in Release (Simbody code still gets
#     -UNDEBUG from neckval_simbody).
#   only what ctest runs: no benchmarks, no fuzz targets.
#   detect_container_overflow=0: container annotations on std::vector are
#     only consistent when every TU touching a container is instrumented;
#     vectors cross into uninstrumented Simbody (SimTK::Vector, State), so
#     a container-overflow report there would be a false positive.
#   detect_leaks=1 stays on: a leak in our code fails a test.
#   halt_on_error / -fno-sanitize-recover: the first report fails the test.
# Every test runs but those labelled case_determinism (each case run twice at
# two thread counts: a property of the results, which the Release suite
# checks; every case still runs under ASan in its case.* regression and in
# the full report) and those labelled slow (the NBDL base_rotation draws,
# ~6 min in Release, would take CI past its 90 min under ASan; their code
# paths, the diagnosis and the NBDL model, run here in the other diagnosis
# tests and the NBDL cases): the per-case regressions, the hidden-effect
# draws, the MPI sweep (its OpenMPI allocations are suppressed by library
# name, tests/perf_determinism/lsan-openmpi.supp). Extra arguments go to ctest.
# Left out too, to keep CI well inside its 90 min (stop 14's CI took 61 min;
# times under ASan at load 2-3 in docs/ci.md), each repeating code that
# runs here in another test: the hidden-effect draws after the first of
# each case (every diagnosis fits every catalog effect, so the first draw
# runs all of the effect and fitting code; the others differ only in data,
# 460 s), the truth-draw subset (the same diagnosis on the independent
# generator, 139 s) and the browser tests (Chromium is not instrumented;
# the pages it loads are written under ASan by full_run, 85 s).
set -euo pipefail
cd "$(dirname "$0")/.."
export ASAN_OPTIONS=detect_container_overflow=0:halt_on_error=1:abort_on_error=0:detect_leaks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" \
  -DNECKVAL_SANITIZE=ON -DNECKVAL_BUILD_BENCH=OFF -DNECKVAL_FUZZ=OFF \
  > build-asan.configure.log 2>&1 || { cat build-asan.configure.log; exit 1; }
cmake --build build-asan -j"$(nproc)"
cd build-asan
repeats='^(BiosidDraws/HiddenEffect\.DiagnosisNamesTheHiddenEffect/[1-9]|VdtDraws/HiddenEffectVdt\.DiagnosisNamesTheHiddenEffect/[1-9]|TruthDraws\..*|BrowserReport\..*)$'
ctest --output-on-failure -j"$(nproc)" -LE "^(slow|case_determinism)$" -E "$repeats" "$@"
