# vtap — the two commands a newcomer needs are `make demo` and `make test` (see README.md).
# Every target bootstraps what it needs, idempotently: stamp files under build/stamps record finished steps,
# and make's own dependency tracking redoes a step only when its inputs changed.

SHELL := /bin/bash
.DEFAULT_GOAL := help

ROOT      := $(abspath .)
VENV      := $(ROOT)/.venv
PY        := $(VENV)/bin/python
PIP       := $(PY) -m pip
STAMPS    := build/stamps
PYTHON311 ?= python3.11
JOBS      ?= 2
# what `make demo` runs: `make demo SCENARIO=scenarios/tiny.yaml` runs another
SCENARIO  ?= scenarios/default.yaml

# The venv holds ROS 2 (wheels), the interface package and the engine: point CMake and ament at it.
export CMAKE_PREFIX_PATH  := $(VENV)
export AMENT_PREFIX_PATH  := $(VENV)
export PATH               := $(VENV)/bin:$(PATH)
export RERUN_TELEMETRY_ENABLED := false
unexport _ROS_WHEELS_BOOTSTRAP_COMPLETE

INTERFACE_SOURCES := $(shell find msgs_config/vtap_interfaces -type f)
SIM_INTERFACE_SOURCES := $(shell find msgs_config/simulation_interfaces -type f)
ENGINE_SOURCES    := $(shell find engine/CMakeLists.txt engine/pyproject.toml engine/cmake engine/include engine/src engine/bindings \
                       engine/python engine/tests/cpp engine/bench -type f -not -name '*.pyc' 2>/dev/null)
PACKAGE_DIRS      := $(sort $(dir $(wildcard packages/*/setup.py)))
PACKAGE_SOURCES   := $(shell find packages -type f -not -name '*.pyc' -not -path '*.egg-info*' -not -path '*/build/*')

.PHONY: help setup demo test test-all validate validate-full env bench bench-peers bench-scale bench-ros clean distclean

help:
	@echo "make demo    run the default experiment (sets everything up first; SCENARIO=<yaml> runs another)"
	@echo "make test    run every test suite: C++ (ctest) and Python (pytest)"
	@echo "make setup   only install/build: apt packages, .venv with ROS 2, interfaces, engine, vtap packages"
	@echo "make env     a shell with the venv active (python -c 'import rclpy, vtap_interfaces.msg' works)"
	@echo "make bench   engine micro-benchmarks (prints figures)"
	@echo "make bench-peers  vtap vs LAMMPS and LIGGGHTS on the same beds, side by side"
	@echo "make bench-scale  a 1e6-grain lattice bed stepping, a 1e7-grain triangulation build (~11 GiB)"
	@echo "make bench-ros  the simulation node's step rate vs the bare engine's, side by side (ROS overhead)"
	@echo "make test-all  tests including the slow ones"
	@echo "make validate  the quick validation suite (scaled scenarios; hours from scratch, seconds from its run cache); writes docs/validation.md"
	@echo "make validate-full  the full-size validation (hours); writes runs/validate-full/validation.md"

setup: $(STAMPS)/packages

# 1. Debian packages (compiler, CGAL, Eigen, TBB, GMP/MPFR, GoogleTest, Python 3.11).
$(STAMPS)/apt: scripts/apt-packages.txt scripts/install_apt_packages.sh
	@mkdir -p $(STAMPS)
	scripts/install_apt_packages.sh scripts/apt-packages.txt
	@touch $@

# 2. The project venv with pinned ROS 2 Jazzy wheels and Python tools, then the CMake path fix for the wheels.
$(STAMPS)/venv: requirements/requirements.txt requirements/constraints.txt scripts/fix_ros_wheel_cmake.py $(STAMPS)/apt
	@test -x $(PY) || $(PYTHON311) -m venv $(VENV)
	$(PIP) install --quiet --disable-pip-version-check -r requirements/requirements.txt -c requirements/constraints.txt
	$(PY) scripts/fix_ros_wheel_cmake.py $(VENV)
	@touch $@

# 3. The ROS 2 interface package, built with plain CMake and installed into the venv prefix
#    (so it needs no environment variable at run time).
$(STAMPS)/interfaces: $(STAMPS)/venv $(INTERFACE_SOURCES)
	cmake -S msgs_config/vtap_interfaces -B build/vtap_interfaces -G Ninja --log-level=WARNING \
	  -DCMAKE_INSTALL_PREFIX=$(VENV) -DPython3_EXECUTABLE=$(PY) -DBUILD_TESTING=OFF -Wno-dev
	cmake --build build/vtap_interfaces -j $(JOBS)
	cmake --install build/vtap_interfaces > /dev/null
	@touch $@

# 3b. The standard simulator API (simulation_interfaces, not among the Jazzy wheels), built the same way.
$(STAMPS)/simulation_interfaces: $(STAMPS)/venv $(SIM_INTERFACE_SOURCES)
	cmake -S msgs_config/simulation_interfaces -B build/simulation_interfaces -G Ninja --log-level=WARNING \
	  -DCMAKE_INSTALL_PREFIX=$(VENV) -DPython3_EXECUTABLE=$(PY) -DBUILD_TESTING=OFF -Wno-dev
	cmake --build build/simulation_interfaces -j $(JOBS)
	cmake --install build/simulation_interfaces > /dev/null
	@touch $@

# 4. The C++ engine and its Python module (scikit-build-core; build/engine is kept, so rebuilds are incremental).
#    The same build also compiles the C++ unit tests that `make test` runs with ctest.
$(STAMPS)/engine: $(STAMPS)/venv $(ENGINE_SOURCES)
	CMAKE_BUILD_PARALLEL_LEVEL=$(JOBS) $(PIP) install --quiet --disable-pip-version-check --no-build-isolation --no-deps \
	  -Cbuild-dir=$(ROOT)/build/engine -Ccmake.define.VTAP_ENGINE_TESTS=ON ./engine
	@touch $@

# 5. The ROS 2 Python packages (ament_python layout) and the `vtap` command.
$(STAMPS)/packages: $(STAMPS)/interfaces $(STAMPS)/simulation_interfaces $(STAMPS)/engine $(PACKAGE_SOURCES)
	$(PIP) install --quiet --disable-pip-version-check --no-build-isolation --no-deps $(PACKAGE_DIRS)
	@touch $@

# The default experiment through the public ROS interfaces: load, pour, bulk reading, taps with readings, report.
demo: setup
	$(VENV)/bin/vtap run $(SCENARIO)

# pytest runs JOBS workers (pytest-xdist), a test file per worker at a time: a file's tests share its module
# fixtures (a node set, a recording), and each worker has a ROS domain of its own (tests/conftest.py).
PYTEST_WORKERS := -n $(JOBS) --dist loadfile

test: setup
	ctest --test-dir build/engine --output-on-failure -j $(JOBS)
	$(PY) -m pytest $(PYTEST_WORKERS)

test-all: setup
	ctest --test-dir build/engine --output-on-failure -j $(JOBS)
	$(PY) -m pytest $(PYTEST_WORKERS) -m "slow or not slow"

# The validation suite against published results (vtap_validate): docs/validation.md and its plots, regenerated.
validate: setup
	nice -n 10 $(VENV)/bin/vtap validate --quick --threads $(JOBS) --jobs $(JOBS) -o docs/validation --markdown docs/validation.md

validate-full: setup
	nice -n 10 $(VENV)/bin/vtap validate --full --threads $(JOBS) --jobs $(JOBS) -o runs/validate-full

bench: setup
	$(PY) engine/bench/bench_engine.py

# vtap against LAMMPS and LIGGGHTS on the same beds (installs the peers from Debian when missing).
bench-peers: setup
	$(PY) engine/bench/bench_peers.py

bench-scale: setup
	$(PY) engine/bench/bench_scale.py step
	$(PY) engine/bench/bench_scale.py build

# The simulation node (real process, DDS, a subscriber) against the bare engine on the same tap phase (issue 7).
bench-ros: setup
	nice -n 10 $(PY) -m vtap_bringup.bench_ros_overhead $(BENCH_ROS_ARGS)

env: setup
	@echo "Entering a shell with the vtap venv active (exit to leave)."
	@bash --rcfile <(echo '[ -f ~/.bashrc ] && . ~/.bashrc; . $(ROOT)/env.sh')

clean:
	rm -rf build

distclean: clean
	rm -rf $(VENV)
