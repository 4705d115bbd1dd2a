#!/usr/bin/env bash
# The fast Simbody path in CI (issue 20), after scripts/test.sh built build/
# on Debian's checked Simbody:
#   1. the release-built Simbody (scripts/build-fast-simbody.sh; skipped when
#      the cache already has this Debian version),
#   2. build-fast/ (-DNECKVAL_FAST_SIMBODY=ON), the neckval binary only,
#   3. `neckval run --all` on both builds: every case's result.json, and
#      every series (.csv, .dat), must be byte-identical (same Simbody
#      source, only NDEBUG and the flags differ: the checks NDEBUG removes
#      never change a number),
#   4. each build's start-up check refuses the other build's library
#      (ctest simbody_guard_refuses_other_build in both folders).
# Extra arguments go to both runs (e.g. --jobs 2).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build-fast-simbody.sh
[ -x build/neckval ] || { echo "test-fast-simbody: build/neckval missing (run scripts/test.sh first)" >&2; exit 1; }
cmake -S . -B build-fast -DCMAKE_BUILD_TYPE=Release -DNECKVAL_FAST_SIMBODY=ON -DNECKVAL_BUILD_BENCH=OFF \
  > build-fast.configure.log 2>&1 || { cat build-fast.configure.log; exit 1; }
cmake --build build-fast -j"$(nproc)" --target neckval
# build/ was configured before the fast Simbody existed on a fresh machine:
# reconfigure so it registers its refusal test too.
cmake -S . -B build > build.configure.log 2>&1 || { cat build.configure.log; exit 1; }

out=$(mktemp -d "${TMPDIR:-/tmp}/neckval-fast-check.XXXXXX")
trap 'rm -rf "$out"' EXIT
for b in build build-fast; do
  start=$(date +%s%N)
  "$b/neckval" run --all --out "$out/$b" "$@" > "$out/$b.log" 2>&1 || { cat "$out/$b.log"; exit 1; }
  echo "test-fast-simbody: $b/neckval run --all: $(( ($(date +%s%N) - start) / 1000000 )) ms"
done
compared=0 differ=0
while IFS= read -r f; do
  compared=$((compared + 1))
  cmp -s "$out/build/$f" "$out/build-fast/$f" || { echo "test-fast-simbody: DIFFERS: $f"; differ=$((differ + 1)); }
done < <(cd "$out/build" && find . -type f \( -name result.json -o -name '*.csv' -o -name '*.dat' \) | sort)
json=$(cd "$out/build" && find . -name result.json | wc -l)
missing=$(diff <(cd "$out/build" && find . -type f | sort) <(cd "$out/build-fast" && find . -type f | sort) | grep -c '^[<>]' || true)
[ "$json" -gt 0 ] || { echo "test-fast-simbody: no result.json written" >&2; exit 1; }
[ "$missing" -eq 0 ] || { echo "test-fast-simbody: the two runs wrote different sets of files" >&2; exit 1; }
[ "$differ" -eq 0 ] || { echo "test-fast-simbody: $differ of $compared files differ between the builds" >&2; exit 1; }
echo "test-fast-simbody: $compared files ($json result.json) byte-identical on both builds"

for b in build build-fast; do
  (cd "$b" && ctest --output-on-failure -R '^simbody_guard_refuses_other_build$' --no-tests=error)
done
