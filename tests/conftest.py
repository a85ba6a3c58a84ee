"""Shared fixtures: one engine (robot model loaded once), the bundled scenes, and a real-CLI runner."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from bt_vla.engine import Engine
from bt_vla.rulebase import load_rules

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "scenes"
TREES = ROOT / "trees"
DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="session")
def rules():
    return load_rules()


@pytest.fixture(scope="session")
def engine():
    return Engine()


@pytest.fixture(scope="session")
def kitchen(engine):
    return engine.load_scene(SCENES / "kitchen.yaml")


def run_cli(
    *args: str, cwd: Path = ROOT, entry: str = "cli.py", input: str | None = None
) -> subprocess.CompletedProcess:
    """Run the real CLI: ``python cli.py ...`` from the checkout, or the installed ``bt-vla`` script."""
    if entry == "cli.py":
        cmd = [sys.executable, str(ROOT / "cli.py"), *args]
    else:
        cmd = [str(Path(sys.executable).parent / "bt-vla"), *args]
    env = {**os.environ, "PYTHONIOENCODING": "utf-8"}
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=120, env=env, input=input)


def run_json(*args: str) -> tuple[dict, subprocess.CompletedProcess]:
    proc = run_cli(*args, "--json")
    return json.loads(proc.stdout), proc
