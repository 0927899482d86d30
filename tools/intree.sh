#!/usr/bin/env bash
# Compile SPH-DSPH into LAMMPS from a LAMMPS source tree, with Open MPI and
# LAMMPS's unit tests.
#
#   tools/intree.sh [LAMMPS_SOURCE_DIR]
#
# Without an argument it uses Debian's LAMMPS source package (4 Jul 2026), fetched
# once into $DSPH_CACHE (default ~/.cache/sph-dsph).  Steps:
#   1. install from Debian what the build needs if missing: Open MPI, Eigen, and
#      for the unit tests googletest (sources) and libyaml;
#   2. install the package into the tree like an upstream package:
#        src/SPH-DSPH (without the plugin entry point), its name in
#        cmake/CMakeLists.txt (-D PKG_SPH-DSPH=on) and in src/Makefile's package
#        list (make yes-sph-dsph);
#        its YAML tests and their inputs into unittest/force-styles/tests, where
#        LAMMPS's test_pair_style and test_fix_timestep find them, and the
#        package's own tester into unittest/sph-dsph (add_subdirectory when
#        PKG_SPH-DSPH is on);
#   3. build LAMMPS (SPH, MACHDYN, PLUGIN, OPENMP, SPH-DSPH; shared library, MPI;
#      -D ENABLE_TESTING=on with googletest as a local tarball of Debian's sources,
#      so no download) into $DSPH_CACHE/build-intree: lmp, the Python module in
#      .venv-intree and the test programs the package's tests use
#      (DSPH_INTREE_TARGETS="all" builds every LAMMPS unit test).
# The build is cached: a second call only recompiles what changed.
set -euo pipefail
shopt -s nullglob
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${DSPH_CACHE:-$HOME/.cache/sph-dsph}
VERSION=20260704
SRC=${1:-$CACHE/lammps-$VERSION}
BUILD=${DSPH_INTREE_BUILD:-$CACHE/build-intree}
VENV=${DSPH_INTREE_VENV:-$ROOT/.venv-intree}
TARGETS=${DSPH_INTREE_TARGETS:-lammps lmp test_pair_style test_fix_timestep test_sph_dsph}
mkdir -p "$CACHE"

need_pkgs=()
dpkg -s libopenmpi-dev >/dev/null 2>&1 || need_pkgs+=(libopenmpi-dev openmpi-bin)
dpkg -s libeigen3-dev >/dev/null 2>&1 || need_pkgs+=(libeigen3-dev)
dpkg -s googletest >/dev/null 2>&1 || need_pkgs+=(googletest)
dpkg -s libyaml-dev >/dev/null 2>&1 || need_pkgs+=(libyaml-dev)
if [ ${#need_pkgs[@]} -gt 0 ]; then
  echo "intree: installing ${need_pkgs[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need_pkgs[@]}" >/dev/null
fi

if [ ! -f "$SRC/src/lammps.h" ]; then
  tarball="$CACHE/lammps_${VERSION}+dfsg.orig.tar.gz"
  if [ ! -f "$tarball" ]; then
    echo "intree: fetching Debian's LAMMPS $VERSION source"
    src_list=/etc/apt/sources.list.d/sph-dsph-sid-src.sources
    if ! grep -rqs "deb-src" /etc/apt/sources.list.d/ /etc/apt/sources.list; then
      printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: sid\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' > "$src_list"
    fi
    apt-get update -qq
    ver=$(apt-cache showsrc lammps | awk '/^Version: '"$VERSION"'/ {print $2}' | sort -V | tail -1)
    # the .dsc may be missing on the mirror; the upstream tarball is what we need
    (cd "$CACHE" && apt-get source -qq --download-only "lammps=${ver:-$VERSION+dfsg-2}" || true)
    [ -f "$tarball" ] || { echo "intree: could not fetch $tarball" >&2; exit 1; }
  fi
  mkdir -p "$SRC"
  tar xzf "$tarball" -C "$SRC"
fi

# sync: copy into DEST what changed (a fresh mtime makes the build recompile it)
# and drop what an earlier install put there and the checkout no longer has
# (the list of installed names is kept in DEST/.sph-dsph-files)
sync_files() {
  local dest=$1; shift
  local manifest="$dest/.sph-dsph-files" f name
  mkdir -p "$dest"
  local -A keep=()
  for f in "$@"; do keep[$(basename "$f")]=1; done
  if [ -f "$manifest" ]; then
    while read -r name; do
      [ -n "$name" ] && [ -z "${keep[$name]:-}" ] && rm -f "$dest/$name"
    done < "$manifest"
  fi
  : > "$manifest"
  for f in "$@"; do
    name=$(basename "$f")
    cmp -s "$f" "$dest/$name" || cp "$f" "$dest/"
    echo "$name" >> "$manifest"
  done
}

# the package sources, without the plugin entry point, and its Install.sh for
# the traditional build
pkg_files=("$ROOT"/src/SPH-DSPH/Install.sh)
for f in "$ROOT"/src/SPH-DSPH/*.h "$ROOT"/src/SPH-DSPH/*.cpp; do
  [ "$(basename "$f")" = dsph_plugin.cpp ] || pkg_files+=("$f")
done
# an older install (before the manifest) copied the same names: start clean once
[ -f "$SRC/src/SPH-DSPH/.sph-dsph-files" ] || rm -rf "$SRC/src/SPH-DSPH"
sync_files "$SRC/src/SPH-DSPH" "${pkg_files[@]}"
if ! grep -q "^  SPH-DSPH$" "$SRC/cmake/CMakeLists.txt"; then
  sed -i 's/^set(STANDARD_PACKAGES$/&\n  SPH-DSPH/' "$SRC/cmake/CMakeLists.txt"
fi
# traditional make: make yes-sph-dsph (the package list of src/Makefile)
# (PACKAGE and PACKMOST, after sph: it needs no library)
if ! grep -q "sph-dsph" "$SRC/src/Makefile"; then
  sed -i 's/^\tsph \\$/&\n\tsph-dsph \\/' "$SRC/src/Makefile"
fi

# the YAML tests and their inputs, where LAMMPS's force-style testers look
sync_files "$SRC/unittest/force-styles/tests" "$ROOT"/unittest/force-styles/tests/*
# the package's own tester, a subdirectory of LAMMPS's unittest tree
sync_files "$SRC/unittest/sph-dsph" "$ROOT"/unittest/sph-dsph/*.cpp "$ROOT"/unittest/sph-dsph/*.h \
  "$ROOT"/unittest/sph-dsph/CMake*.txt
sync_files "$SRC/unittest/sph-dsph/tests" "$ROOT"/unittest/sph-dsph/tests/*
if ! grep -q "add_subdirectory(sph-dsph)" "$SRC/unittest/CMakeLists.txt"; then
  printf 'if(PKG_SPH-DSPH)\n  add_subdirectory(sph-dsph)\nendif()\n' >> "$SRC/unittest/CMakeLists.txt"
fi

# googletest from Debian's sources (/usr/src/googletest), as the tarball LAMMPS's
# unittest/CMakeLists.txt would otherwise download
gtest_ver=$(dpkg-query -W -f='${Version}' googletest | sed 's/-[^-]*$//')
gtest_tar="$CACHE/googletest-$gtest_ver.tar.gz"
[ -f "$gtest_tar" ] || tar czf "$gtest_tar" -C /usr/src googletest
gtest_sha=$(sha256sum "$gtest_tar" | cut -d' ' -f1)

[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
# (every time: a no-op when the pins are installed, an update when they changed)
"$VENV/bin/python" -m pip install -q --disable-pip-version-check -r "$ROOT/requirements-intree.txt"

cmake -S "$SRC/cmake" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DBUILD_MPI=on -DBUILD_SHARED_LIBS=on -DBUILD_OMP=on -DLAMMPS_EXCEPTIONS=on \
  -DPKG_SPH=on -DPKG_MACHDYN=on -DDOWNLOAD_EIGEN3=off -DPKG_PLUGIN=on -DPKG_OPENMP=on \
  -DPKG_SPH-DSPH=on -DPython_EXECUTABLE="$VENV/bin/python" \
  -DENABLE_TESTING=on -DGTEST_URL="file://$gtest_tar" -DGTEST_SHA256="$gtest_sha" \
  -DMPIEXEC_PREFLAGS="--allow-run-as-root;--oversubscribe" >"$CACHE/cmake-intree.log"
# shellcheck disable=SC2086
cmake --build "$BUILD" -j"$(nproc)" --target $TARGETS
# the Python module of this LAMMPS (liblammps.so and the lammps package) into the venv,
# and only there: LAMMPS's installer takes the pip of an activated venv, so a caller's
# activated project venv (.venv, the pinned wheel) is left out of the environment
env -u VIRTUAL_ENV PATH="$VENV/bin:$PATH" \
  cmake --build "$BUILD" --target install-python >"$CACHE/install-python.log" 2>&1 || {
  cat "$CACHE/install-python.log" >&2; exit 1; }
echo "intree: lmp = $BUILD/lmp, python = $VENV/bin/python, tests: ctest --test-dir $BUILD -L SPH-DSPH"
