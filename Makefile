# escher: the two commands of the README are `make demo` and `make test`; both run `make setup`.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
INTERFACES := $(wildcard escher_ws/src/escher_interfaces/msg/*.msg escher_ws/src/escher_interfaces/srv/*.srv) \
              escher_ws/src/escher_interfaces/CMakeLists.txt escher_ws/src/escher_interfaces/package.xml \
              $(wildcard escher_ws/underlay/*/msg/*.msg escher_ws/underlay/*/CMakeLists.txt escher_ws/underlay/*/package.xml)
PACKAGE_FILES := $(wildcard escher_ws/src/*/package.xml escher_ws/src/*/setup.cfg)
# the tests isolate their own DDS domains; keep discovery on this machine
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST

.PHONY: setup demo test bench bench-deps bench-tsid tsid-venv colcon clean

setup: $(VENV)/.deps $(VENV)/.interfaces $(VENV)/.ament

# Debian build tools for the rosidl build, and chromium for the live view's browser test (present on
# most machines; installed when missing)
$(VENV)/.tools:
	@command -v cmake >/dev/null && command -v g++ >/dev/null && command -v chromium >/dev/null || \
	  (apt-get update -qq && apt-get install -y -qq cmake g++ chromium >/dev/null)
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@touch $@

$(VENV)/.deps: pyproject.toml $(VENV)/.tools
	$(PY) -m pip install -q --upgrade pip==26.3
	$(PY) -m pip install -q -e '.[dev,build]'
	@touch $@

$(VENV)/.interfaces: $(VENV)/.deps $(INTERFACES) tools/build_interfaces.py
	@mkdir -p build
	$(PY) tools/build_interfaces.py > build/interfaces.log 2>&1 || (cat build/interfaces.log; exit 1)
	@touch $@

$(VENV)/.ament: $(VENV)/.interfaces $(PACKAGE_FILES) tools/install_ament_index.py
	$(PY) tools/install_ament_index.py
	@touch $@

demo: setup
	$(VENV)/bin/escher demo

test: setup
	$(VENV)/bin/pytest -q -ra --durations=30

bench: setup
	$(PY) tools/bench_physics.py
	$(PY) tools/bench_controller.py

# benchmark-only: the profilers and QP solvers of the `bench` extra (tools/qp_solvers.py, ...)
bench-deps: setup
	$(PY) -m pip install -q -e '.[dev,build,bench]'

# TSID 1.10 in its own environment build/tsid-venv (pin 4.0.0, libtsid built from source: 4-9 min
# once); tools/bench_controller.py --compare-tsid builds it on first use as well. CI never needs it.
tsid-venv:
	bash tools/tsid_venv.sh build/tsid-venv

bench-tsid: setup tsid-venv
	$(PY) tools/bench_controller.py --compare-tsid

# the same workspace built by colcon (a CI step shows the ROS layout is real)
colcon: setup
	rm -rf build/colcon && mkdir -p build/colcon
	cd build/colcon && AMENT_PREFIX_PATH=$(CURDIR)/$(VENV) CMAKE_PREFIX_PATH=$(CURDIR)/$(VENV) \
	  PATH=$(CURDIR)/$(VENV)/bin:$$PATH $(CURDIR)/$(VENV)/bin/colcon build --base-paths $(CURDIR)/escher_ws/src \
	  --cmake-args -DPython3_EXECUTABLE=$(CURDIR)/$(PY) -DBUILD_TESTING=OFF

clean:
	rm -rf $(VENV) build
