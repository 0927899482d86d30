#!/usr/bin/env bash
# Regenerate the references of the YAML tests — a deliberate act, after a change
# of the physics, never part of a test run:
#   - the package's (unittest/sph-dsph/tests/*.yaml) on the wheel, by
#     python -m lammps_dsph unittest --generate;
#   - LAMMPS's (init_/run_ keys of unittest/force-styles/tests/*.yaml) by LAMMPS's
#     own testers, test_pair_style -g and test_fix_timestep -g, in the build of
#     tools/intree.sh (run first by this script).
#
#   tools/yaml-references.sh [NAME.yaml ...]     (default: every test)
# Then check: make test && make test-intree.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${DSPH_CACHE:-$HOME/.cache/sph-dsph}
SRC=$CACHE/lammps-20260704
BUILD=${DSPH_INTREE_BUILD:-$CACHE/build-intree}
TESTS="$ROOT/unittest/force-styles/tests"
cd "$ROOT"
make install >/dev/null
names=("$@")
[ ${#names[@]} -gt 0 ] || names=($(cd "$TESTS" && ls *.yaml))
for name in "${names[@]}"; do
  .venv/bin/python -m lammps_dsph unittest --generate "$TESTS/$(basename "$name")"
done
DSPH_CACHE=$CACHE bash tools/intree.sh >/dev/null
work=$(mktemp -d)
for name in "${names[@]}"; do
  name=$(basename "$name")
  case "$name" in
    manybody-pair-*) tester=test_pair_style ;;
    fix-timestep-*) tester=test_fix_timestep ;;
    *) continue ;;    # no LAMMPS tester (compute-*): the package's references only
  esac
  (cd "$work" && "$BUILD/$tester" "$SRC/unittest/force-styles/tests/$name" -g "$TESTS/$name" >/dev/null)
  echo "wrote LAMMPS's references into $TESTS/$name ($tester)"
done
rm -rf "$work"
