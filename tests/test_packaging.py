"""A non-editable install (a built wheel, installed outside the checkout) still finds trees, robots and rules."""

import json
import os
import subprocess
import sys

from .conftest import ROOT


def test_wheel_install_finds_its_data(tmp_path):
    wheel_dir, target = tmp_path / "wheel", tmp_path / "site"
    build = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "--no-index",
            "-q",
            "-w",
            str(wheel_dir),
            str(ROOT),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert build.returncode == 0, build.stderr
    (wheel,) = wheel_dir.glob("bt_vla-*.whl")
    install = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--no-deps",
            "--no-index",
            "-q",
            "--target",
            str(target),
            str(wheel),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert install.returncode == 0, install.stderr
    env = {**os.environ, "PYTHONPATH": str(target)}
    probe = subprocess.run(
        [
            sys.executable,
            "-c",
            "import bt_vla, bt_vla.resources as r; print(bt_vla.__file__); "
            "print(r.trees_dir()); print(r.robots_dir()); print(r.rules_dir())",
        ],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    lines = probe.stdout.split()
    assert all(line.startswith(str(target)) for line in lines), probe.stdout + probe.stderr
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "bt_vla.cli",
            "run",
            "put the red cup on the tray",
            "--scene",
            "kitchen",
            "--json",
        ],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    record = json.loads(run.stdout)
    assert record["outcome"] == "success" and record["robot"] == "panda"
    check = subprocess.run(
        [sys.executable, "-m", "bt_vla.cli", "check"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert check.returncode == 0 and "pick_up.yaml: ok" in check.stdout
    gen = subprocess.run(  # the scenario templates travel inside the package
        [sys.executable, "-m", "bt_vla.cli", "gen", "--n", "3", "--out", str(tmp_path / "suite.jsonl")],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert gen.returncode == 0 and str(target) in gen.stderr, gen.stderr
    assert len((tmp_path / "suite.jsonl").read_text().splitlines()) == 3
