"""Where the bundled trees, robots, rules and scenes live, in a checkout and in an installed wheel.

A checkout keeps ``trees/``, ``robots/`` and ``scenes/`` at the top level; the wheel carries copies under
``bt_vla/_data/``. The checkout copy wins so that edits show up without reinstalling.
"""

from __future__ import annotations

import importlib.metadata
from pathlib import Path

_PACKAGE_DIR = Path(__file__).resolve().parent
_CHECKOUT_DIR = _PACKAGE_DIR.parent


def _data_dir(name: str) -> Path:
    checkout = _CHECKOUT_DIR / name
    if checkout.is_dir() and (_CHECKOUT_DIR / "pyproject.toml").is_file():
        return checkout
    return _PACKAGE_DIR / "_data" / name


def trees_dir() -> Path:
    return _data_dir("trees")


def robots_dir() -> Path:
    return _data_dir("robots")


def scenes_dir() -> Path:
    return _data_dir("scenes")


def rules_dir() -> Path:
    return _PACKAGE_DIR / "rules"


def example_robot_data_dir() -> Path:
    """The ``robots/`` folder of the installed example-robot-data package (data only, no loaders)."""
    from bt_vla.errors import RobotConfigError

    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError as exc:
        raise RobotConfigError(
            "example-robot-data is not installed; install bt-vla with its dependencies (pip install .)"
        ) from exc
    path = Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))
    if not path.is_dir():
        raise RobotConfigError(f"example-robot-data is installed but its robots folder is missing: {path}")
    return path


def mesh_package_root(urdf: Path) -> str:
    """The folder that ``package://example-robot-data/robots/...`` mesh paths resolve against."""
    for parent in urdf.parents:
        if parent.name == "share" and (parent / "example-robot-data").is_dir():
            return str(parent)
    return str(urdf.parents[-1])


def is_file(path: Path) -> bool:
    """``path.is_file()`` that says False for a name the file system cannot take (too long, say)."""
    try:
        return path.is_file()
    except (OSError, ValueError):
        return False


def resolve_named(path_or_name: str | Path, folder: Path, suffixes: tuple[str, ...] = (".yaml", ".yml")) -> Path:
    """A path that exists as given, else a bundled file of that name in ``folder``."""
    candidate = Path(path_or_name)
    try:
        if candidate.exists():
            return candidate
    except (OSError, ValueError):
        return candidate
    for suffix in ("", *suffixes):
        bundled = folder / f"{path_or_name}{suffix}"
        if is_file(bundled):
            return bundled
    return candidate


def check_output_path(path: Path, option: str) -> None:
    """Refuse, before any work, an output path that cannot be a file: a folder, or in a missing folder."""
    from bt_vla.errors import BtVlaError

    if not str(path).strip() or path.is_dir() or not path.parent.is_dir():
        raise BtVlaError(f"{path}: {option} needs a file in an existing folder")
