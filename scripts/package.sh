#!/usr/bin/env bash
# Builds the Debian package rimu_<version>_<arch>.deb (INTERFACES.md "Further contract").
#
#   scripts/package.sh                      configure and build Release in build/package with
#                                           Debian's hardening flags (dpkg-buildflags), then package
#   RIMU_BUILD_DIR=DIR scripts/package.sh   package an existing build directory (it should be a
#                                           Release build; the three programs are brought up to date)
#
#   RIMU_PACKAGE_OUT=DIR   where the .deb goes (default: build/ of the source tree)
#   DEBFULLNAME, DEBEMAIL  the package's Maintainer: (default packaging/CMakeLists.txt's)
#
# The package is made by CPack's DEB generator from the build tree's install rules
# (packaging/CMakeLists.txt): the programs, the systemd units and udev rule, the conffile
# /etc/rimu/rimud.json, man pages, docs and the maintainer scripts in packaging/debian/.
# The last line on stdout is the path of the .deb. `lintian PATH` checks it.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
programs=(rimud rimuctl rimu-sim)
out="${RIMU_PACKAGE_OUT:-$here/build}"

say() { echo "package.sh: $*" >&2; }
die() { say "$*"; exit 1; }

command -v cpack >/dev/null || die "cpack not found (Debian package: cmake)"
command -v dpkg-deb >/dev/null || die "dpkg-deb not found (Debian package: dpkg)"
command -v dpkg-shlibdeps >/dev/null ||
  say "warning: dpkg-shlibdeps not found (Debian package: dpkg-dev): the package gets no shared-library Depends:"

if [ -n "${RIMU_BUILD_DIR:-}" ]; then
  build="$(cd "$RIMU_BUILD_DIR" 2>/dev/null && pwd)" || die "RIMU_BUILD_DIR=$RIMU_BUILD_DIR is not a directory"
  [ -f "$build/CMakeCache.txt" ] || die "$build is not a configured CMake build directory (no CMakeCache.txt)"
  type="$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")"
  [ "$type" = Release ] || say "warning: $build is a '${type:-no type}' build, not Release: packaging it anyway"
else
  build="$here/build/package"
  if [ ! -f "$build/CMakeCache.txt" ]; then
    flags=()
    if command -v dpkg-buildflags >/dev/null; then
      # Debian's hardening (stack protector, _FORTIFY_SOURCE, relro/now); the optimisation
      # stays Release's -O3 and debug info is left out (the package is stripped).
      export DEB_CXXFLAGS_MAINT_STRIP="-g -O2" DEB_BUILD_MAINT_OPTIONS="hardening=+all"
      flags+=("-DCMAKE_CXX_FLAGS=$(dpkg-buildflags --get CXXFLAGS) $(dpkg-buildflags --get CPPFLAGS)"
              "-DCMAKE_EXE_LINKER_FLAGS=$(dpkg-buildflags --get LDFLAGS)")
    else
      say "warning: dpkg-buildflags not found (Debian package: dpkg-dev): building without Debian's hardening flags"
    fi
    say "configuring Release in $build"
    cmake --preset release -B "$build" -DRIMU_BUILD_TESTS=OFF -DRIMU_BUILD_BENCH=OFF "${flags[@]}" >&2
  fi
fi

say "building ${programs[*]} in $build"
cmake --build "$build" --target "${programs[@]}" >&2

work="$(mktemp -d "${TMPDIR:-/tmp}/rimu-package.XXXXXX")"
trap 'rm -rf "$work"' EXIT
cpack_args=(--config "$build/CPackConfig.cmake" -G DEB -B "$work")
if [ -n "${DEBFULLNAME:-}" ] && [ -n "${DEBEMAIL:-}" ]; then
  cpack_args+=(-D "CPACK_DEBIAN_PACKAGE_MAINTAINER=$DEBFULLNAME <$DEBEMAIL>")
fi
say "cpack -G DEB"
(cd "$build" && cpack "${cpack_args[@]}") >"$work/cpack.log" 2>&1 || { cat "$work/cpack.log" >&2; die "cpack failed"; }

debs=("$work"/rimu_*.deb)
[ ${#debs[@]} -eq 1 ] && [ -f "${debs[0]}" ] || { cat "$work/cpack.log" >&2; die "cpack made no single rimu_*.deb"; }
mkdir -p "$out"
deb="$out/$(basename "${debs[0]}")"
mv -f "${debs[0]}" "$deb"
say "made $deb"
echo "$deb"
