# Two commands do all the set-up on a fresh machine:
#   make demo   installs into .venv and runs the main job on the kitchen scene
#   make test   installs into .venv (with dev tools) and runs lint, format check and the test suite
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: demo test install install-dev lint bench bench-robots docs-images clean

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
