#!/usr/bin/env bash
# Builds Debian's own simbody source package as Release (NDEBUG, -O2) into a
# cache folder keyed on the Debian package version, for the fast path
# (issue 20; cmake -DNECKVAL_FAST_SIMBODY=ON, README "A faster Simbody").
# Skips the build when that version is already there.
#
#   scripts/build-fast-simbody.sh                 build (or find) it
#   scripts/build-fast-simbody.sh --print-prefix  print the install prefix
#
# The version is that of the installed libsimbody-dev (same source as the
# library the default build links, so the two builds differ only in NDEBUG
# and the flags). The prefix is
#   ${NECKVAL_CACHE_DIR:-${XDG_CACHE_HOME:-~/.cache}/neckval}/simbody-<version>/
# outside the repository, so fresh clones (CI) reuse it. Its marker file
# neckval-simbody.txt, written last (its absence means unfinished), records
# the flags; CMake reads it.
# Needs root (or sudo) only when it has to add a deb-src entry or packages.
# NECKVAL_SIMBODY_JOBS sets the build's parallelism (default: nproc).
set -euo pipefail
cd "$(dirname "$0")/.."

version=$(dpkg-query -W -f='${source:Version}' libsimbody-dev 2>/dev/null || true)
[ -n "$version" ] || { echo "build-fast-simbody: libsimbody-dev is not installed (run scripts/install-deps.sh first)" >&2; exit 1; }
home=${HOME:-$(getent passwd "$(id -u)" | cut -d: -f6)}   # CI may run without HOME
cache=${NECKVAL_CACHE_DIR:-${XDG_CACHE_HOME:-$home/.cache}/neckval}
prefix="$cache/simbody-${version//:/_}"
marker="$prefix/neckval-simbody.txt"

if [ "${1:-}" = "--print-prefix" ]; then echo "$prefix"; exit 0; fi
# One build at a time (CI and a developer may share the cache): wait for
# another one, then find its result.
mkdir -p "$cache"
exec 9>"$cache/simbody.lock"
flock 9
if [ -f "$marker" ]; then
  echo "build-fast-simbody: simbody $version (release) already in $prefix"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"

# A deb-src entry for this machine's Debian release, unless one exists.
if ! apt-get source --print-uris -qq "simbody=$version" >/dev/null 2>&1; then
  if ! grep -rqsE '^(deb-src|Types:.*deb-src)' /etc/apt/sources.list /etc/apt/sources.list.d/; then
    . /etc/os-release
    mirror=http://deb.debian.org/debian
    if [ -f /etc/apt/sources.list.d/debian.sources ]; then
      m=$(awk '/^URIs:/ && $2 !~ /security/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources)
      [ -n "$m" ] && mirror=$m
    fi
    echo "build-fast-simbody: adding deb-src for $VERSION_CODENAME ($mirror)"
    $SUDO tee /etc/apt/sources.list.d/neckval-deb-src.sources >/dev/null <<EOF
Types: deb-src
URIs: $mirror
Suites: $VERSION_CODENAME $VERSION_CODENAME-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  fi
  $SUDO apt-get update -qq
fi

# What the library itself needs (not Debian's build-dep: that pulls doxygen,
# LaTeX and the visualizer's GL stack, none of which the library uses).
. scripts/apt-missing.sh
install_missing build-fast-simbody dpkg-dev cmake g++ make liblapack-dev libblas-dev

work="$cache/build-simbody-${version//:/_}"
rm -rf "$work" "$prefix"   # a build without its marker is unfinished
mkdir -p "$work"
start=$(date +%s)
(cd "$work" && apt-get source -qq "simbody=$version" 2>&1 | grep -v "unsandboxed as root" || true)
src=$(find "$work" -mindepth 1 -maxdepth 1 -type d -name 'simbody-*' | head -1)
[ -n "$src" ] || { echo "build-fast-simbody: apt-get source simbody=$version gave no source tree" >&2; exit 1; }

# Simbody's own Release flags: -DNDEBUG -O2. Library only.
cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_INSTALL_PREFIX="$prefix" \
  -DBUILD_TESTING=OFF -DBUILD_EXAMPLES=OFF -DBUILD_VISUALIZER=OFF \
  -DSIMBODY_VISUALIZER_INSTALL_DIR="$prefix/libexec/simbody" \
  -DBUILD_STATIC_LIBRARIES=OFF -DINSTALL_DOCS=OFF > "$work/configure.log" 2>&1 \
  || { cat "$work/configure.log"; exit 1; }
flags=$(sed -n 's/^CMAKE_CXX_FLAGS_RELEASE:[A-Z]*=//p' "$work/build/CMakeCache.txt" | tr -d "'" | xargs)
case " $flags " in *" -DNDEBUG "*) ;; *) echo "build-fast-simbody: Release flags '$flags' lack -DNDEBUG" >&2; exit 1 ;; esac
cmake --build "$work/build" -j"${NECKVAL_SIMBODY_JOBS:-$(nproc)}"
cmake --install "$work/build" > "$work/install.log"
cat > "$marker.tmp" <<EOF
# Written by neckval scripts/build-fast-simbody.sh; read by CMakeLists.txt.
debian_version=$version
ndebug=1
cxx_flags_release=$flags
build_seconds=$(( $(date +%s) - start ))
EOF
mv "$marker.tmp" "$marker"
rm -rf "$work"
echo "build-fast-simbody: simbody $version built in $(( $(date +%s) - start )) s into $prefix"
