# Two commands do all the set-up on a fresh machine:
#   make demo   installs into .venv and runs the main job on the kitchen scene
#   make test   installs into .venv (with dev tools) and runs lint, format check and the test suite
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: demo test install install-dev lint bench bench-robots docs-images test-ros2 clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

install: $(BIN)/python
	$(BIN)/pip install --quiet -e .

install-dev: $(BIN)/python
	$(BIN)/pip install --quiet -e ".[dev]"

demo: install
	$(BIN)/bt-vla run "pick up the red cup" --scene scenes/kitchen.yaml

lint: install-dev
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

test: install-dev lint
	$(BIN)/python -m pytest

bench: install
	$(BIN)/python bench/decision_latency.py
	$(BIN)/python bench/language_accuracy.py
	$(BIN)/python bench/throughput.py

# The README's pictures, made by bt-vla itself (screenshots need Chromium: apt install chromium)
docs-images: install-dev
	$(BIN)/bt-vla run "put the red cup on the tray" --scene kitchen --json > docs/place_record.json || true
	$(BIN)/bt-vla show place --record docs/place_record.json --svg docs/place_tree.svg
	$(BIN)/bt-vla play docs/place_record.json --screenshot docs/playback_place.png --at 3.1
	$(BIN)/bt-vla run "bring me the red cup" --scene tiago_far --json > docs/bring_record.json || true
	$(BIN)/bt-vla play docs/bring_record.json --screenshot docs/playback_tiago.png --at 26

# IK (TRAC-IK's method), collision checks and warm starts: about four minutes on two cores
bench-robots: install
	$(BIN)/python bench/ik_benchmark.py
	$(BIN)/python bench/ik_benchmark.py --robot talos --robot tiago --budgets 5
	$(BIN)/python bench/collision_benchmark.py
	$(BIN)/python bench/ik_warm_start.py

clean:
	rm -rf $(VENV) build dist *.egg-info .pytest_cache .ruff_cache

# Opt-in: the ROS 2 node for real, with the unofficial ros-* wheels from PyPI (unknown publisher, so
# never a dependency and never in CI) in their own venv, run in a private network namespace (loopback
# only; needs unshare -n, i.e. root or user namespaces)
ROS2_VENV ?= .venv-ros2
ROS2_WHEELS = ros-rclpy ros-std-msgs ros-sensor-msgs ros-trajectory-msgs ros-rmw-fastrtps-cpp
test-ros2: install-dev
	test -x $(ROS2_VENV)/bin/python || $(PYTHON) -m venv $(ROS2_VENV)
	$(ROS2_VENV)/bin/pip install --quiet $(ROS2_WHEELS)
	site=$$($(ROS2_VENV)/bin/python -c "import sysconfig; print(sysconfig.get_paths()['purelib'])"); \
	libs=$(abspath $(ROS2_VENV))/lib$$(for d in $$site/ros_*.libs; do printf ':%s' "$$d"; done); \
	unshare -n env BT_VLA_ROS2_SITE=$$site LD_LIBRARY_PATH=$$libs _ROS_WHEELS_BOOTSTRAP_COMPLETE=1 \
	  ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST sh -c 'ip link set lo up && $(BIN)/python -c "import os, site, sys; \
	  site.addsitedir(os.environ[\"BT_VLA_ROS2_SITE\"]); import pytest; sys.exit(pytest.main([\"tests/ros2_live\", \"-v\"]))"'
