# SPH-DSPH: the two commands are `make run` and `make test`; both set up the
# project venv (.venv: pinned lammps wheel with MPICH) and build the plugin first.
PYTHON3 ?= python3
VENV    := .venv
PY      := $(VENV)/bin/python
STAMP_VENV    := $(VENV)/.stamp-venv
STAMP_INSTALL := $(VENV)/.stamp-install
SOURCES := $(wildcard src/SPH-DSPH/*.h src/SPH-DSPH/*.cpp python/lammps_dsph/*.py python/lammps_dsph/verify/*.py) \
           CMakeLists.txt setup.py pyproject.toml
PYTEST_ARGS ?=
# pytest-xdist workers: both cores of the 2-core machines; loadgroup keeps the tests of
# an xdist group on one worker (the MPI tests, one at a time; the quick report's tests,
# which read one report)
PYTEST_WORKERS ?= 2
PYTEST := -m pytest -q -n $(PYTEST_WORKERS) --dist loadgroup

.PHONY: all venv install run lint test test-quick test-intree report bench clean distclean

all: install

$(STAMP_VENV): requirements.txt
	$(PYTHON3) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	touch $@

venv: $(STAMP_VENV)

# build the plugin with CMake and install lammps_dsph (with its lammps.plugins
# entry point) into the venv
$(STAMP_INSTALL): $(STAMP_VENV) $(SOURCES)
	rm -rf build/lib build/lib.*    # setuptools' copy of python/: no module removed there may survive
	DSPH_CMAKE_BUILD_DIR=$(CURDIR)/build/pip DSPH_CMAKE_ARGS=-DDSPH_WARNINGS_AS_ERRORS=on \
	  $(PY) -m pip install --quiet \
	  --disable-pip-version-check --no-build-isolation --no-deps --force-reinstall .
	touch $@

install: $(STAMP_INSTALL)

# the main job
run: install
	$(PY) -m lammps_dsph run

# the Python package and its tests: ruff (lint) and mypy --strict (types), configured in pyproject.toml
lint: venv
	$(VENV)/bin/ruff check python/lammps_dsph python/tests bench
	$(VENV)/bin/mypy

# every test: the C++ styles (unittest/) and the verification jobs (python/tests/)
test: install lint
	$(PY) $(PYTEST) $(PYTEST_ARGS)

# the inner loop: the tests not marked slow (unit tests, YAML regression, short physics)
test-quick: install
	$(PY) $(PYTEST) -m quick $(PYTEST_ARGS)

report: install
	$(PY) -m lammps_dsph report $(if $(QUICK),--quick,) $(if $(DT_SERIES),--dt-series,)

bench: install
	$(PY) -m lammps_dsph bench

# SPH-DSPH compiled into LAMMPS from source (Debian's LAMMPS 4 Jul 2026) with Open MPI
# and LAMMPS's unit tests: ctest runs the package's YAML tests under LAMMPS's own
# testers (test_pair_style, test_fix_timestep) and the package's (test_sph_dsph, 1 and
# 4 ranks); then the pytest suite runs against that LAMMPS (but the YAML regression
# tests, which ctest has just run there), and the plugin is built against it and
# loaded, to show the plugin mode is not tied to the wheel
INTREE_CACHE ?= $(HOME)/.cache/sph-dsph
INTREE_LAMMPS = $(INTREE_CACHE)/lammps-20260704
INTREE_BUILD = $(INTREE_CACHE)/build-intree
INTREE_VENV = .venv-intree
test-intree:
	DSPH_CACHE=$(INTREE_CACHE) bash tools/intree.sh
	cd $(INTREE_BUILD) && ctest -L SPH-DSPH -j$$(nproc) --output-on-failure
	mkdir -p build/no-plugins
	DSPH_CMAKE_BUILD_DIR=$(CURDIR)/build/pip-intree \
	  DSPH_CMAKE_ARGS="-DLAMMPS_HEADER_DIR=$(INTREE_LAMMPS)/src -DDSPH_WARNINGS_AS_ERRORS=on" \
	  $(INTREE_VENV)/bin/python -m pip install --quiet --disable-pip-version-check \
	  --no-build-isolation --no-deps --force-reinstall .
	DSPH_LMP=$(INTREE_BUILD)/lmp \
	  DSPH_MPIEXEC="mpirun --allow-run-as-root --oversubscribe" \
	  DSPH_PLUGIN_DIR=$(CURDIR)/build/no-plugins \
	  DSPH_TEST_PLUGIN=$$($(INTREE_VENV)/bin/python -c "import lammps_dsph, os; print(os.path.join(os.path.dirname(lammps_dsph.__file__), 'plugin', 'dsphplugin.so'))") \
	  $(INTREE_VENV)/bin/python $(PYTEST) --ignore=unittest/test_yaml_regression.py $(PYTEST_ARGS)

clean:
	rm -rf build *.egg-info python/*.egg-info $(STAMP_INSTALL)

distclean: clean
	rm -rf $(VENV)
