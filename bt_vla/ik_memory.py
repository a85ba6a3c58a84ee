"""Learned warm starts: successful IK solutions remembered by target region, reused as seeds nearby.

A solution for one hand pose is usually a good starting point for a pose a few centimetres away with
the same hand orientation, much better than a random restart. The memory keys solutions by a grid
cell of the target position and the target's rounded tool axes, keeps the most recent few per cell, and
offers the ones nearest the new target first. It is the "stores successful strategies" memory of the
decision framework; it can be saved to and loaded from a JSON file, so it grows across runs.
"""

from __future__ import annotations

import json
import math
from collections import OrderedDict
from pathlib import Path

import numpy as np
import pinocchio as pin

from bt_vla.errors import IKMemoryError
from bt_vla.yaml_lines import read_text

SCHEMA = "bt_vla.ik_memory/1"


class IKMemory:
    def __init__(
        self,
        robot: str,
        arm: str,
        cell_m: float = 0.05,
        per_cell: int = 4,
        max_cells: int = 20_000,
        limits: tuple[np.ndarray, np.ndarray] | None = None,
    ):
        self.robot = robot
        self.arm = arm
        self.limits = limits  # joint limits: loaded solutions outside them are refused
        self.cell_m = cell_m
        self.per_cell = per_cell
        self.max_cells = max_cells
        self._cells: OrderedDict[tuple, list[tuple[tuple[float, ...], np.ndarray]]] = OrderedDict()
        self.hits = 0  # solves that took a remembered seed and succeeded from it

    def __len__(self) -> int:
        return sum(len(v) for v in self._cells.values())

    def _orientation(self, rotation: np.ndarray) -> tuple[int, ...]:
        return tuple(np.rint(rotation[:, 1:3].T.ravel()).astype(int).tolist())  # tool y and z, rounded

    def _cell(self, position: np.ndarray) -> tuple[int, int, int]:
        c = self.cell_m
        return (math.floor(position[0] / c), math.floor(position[1] / c), math.floor(position[2] / c))

    def seeds(self, target: pin.SE3, count: int = 3) -> list[np.ndarray]:
        """Remembered solutions for targets near ``target`` (same orientation bucket), nearest first:
        from its own grid cell when that has any, else from the 26 cells around it."""
        p = target.translation
        px, py, pz = float(p[0]), float(p[1]), float(p[2])
        orient = self._orientation(target.rotation)
        cx, cy, cz = self._cell(p)
        entries = self._cells.get((cx, cy, cz, orient))
        if entries is None:
            entries = []
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    for dz in (-1, 0, 1):
                        entries.extend(self._cells.get((cx + dx, cy + dy, cz + dz, orient), ()))
            if not entries:
                return []
        ranked = sorted(entries, key=lambda e: (e[0][0] - px) ** 2 + (e[0][1] - py) ** 2 + (e[0][2] - pz) ** 2)
        return [q for _, q in ranked[:count]]

    def remember(self, target: pin.SE3, q: np.ndarray) -> None:
        key = (*self._cell(target.translation), self._orientation(target.rotation))
        entries = self._cells.pop(key, [])
        where = tuple(float(v) for v in target.translation)
        q = np.array(q, dtype=float)
        # the same target solved the same way again moves to the front instead of filling a slot
        entries = [e for e in entries if not (_near(e[0], where, 1e-4) and float(np.max(np.abs(e[1] - q))) < 1e-6)]
        entries.insert(0, (where, q))
        del entries[self.per_cell :]
        self._cells[key] = entries  # most recently used cells last
        while len(self._cells) > self.max_cells:
            self._cells.popitem(last=False)

    def to_dict(self) -> dict:
        return {
            "schema": SCHEMA,
            "robot": self.robot,
            "arm": self.arm,
            "cell_m": self.cell_m,
            "entries": [
                {"p": [float(v) for v in p], "o": list(key[3]), "q": [float(v) for v in q]}
                for key, entries in self._cells.items()
                for p, q in entries
            ],
        }

    def save(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.to_dict()))

    def load_entries(self, data: dict, source: str) -> None:
        """Add the entries of a saved memory; refuses one saved for another robot or arm."""
        if data.get("schema") != SCHEMA:
            raise IKMemoryError(f"{source}: not an IK memory file (schema {data.get('schema')!r}, want {SCHEMA!r})")
        if (data.get("robot"), data.get("arm")) != (self.robot, self.arm):
            raise IKMemoryError(
                f"{source}: saved for robot {data.get('robot')!r} arm {data.get('arm')!r}, "
                f"not {self.robot!r} arm {self.arm!r}"
            )
        entries = data.get("entries")
        if not isinstance(entries, list):
            raise IKMemoryError(f"{source}: arm {self.arm!r}: 'entries' must be a list")
        for i, e in enumerate(entries):
            where = f"{source}: arm {self.arm!r}: entries[{i}]"
            try:
                p, q = tuple(float(v) for v in e["p"]), np.array(e["q"], dtype=float)
                orient = tuple(int(v) for v in e["o"])
            except (KeyError, TypeError, ValueError) as exc:
                raise IKMemoryError(f"{where}: needs 'p' (3 numbers), 'o' (6 integers) and 'q': {exc}") from exc
            if len(p) != 3 or not all(math.isfinite(v) for v in p) or len(orient) != 6:
                raise IKMemoryError(f"{where}: 'p' must be 3 finite numbers and 'o' 6 integers")
            if q.ndim != 1 or not np.all(np.isfinite(q)):
                raise IKMemoryError(f"{where}: 'q' must be a list of finite joint values")
            if self.limits is not None:
                lower, upper = self.limits
                if q.shape != lower.shape:
                    raise IKMemoryError(f"{where}: 'q' has {len(q)} joint values, the arm has {len(lower)}")
                if np.any(q < lower - 1e-9) or np.any(q > upper + 1e-9):
                    raise IKMemoryError(f"{where}: 'q' is outside the arm's joint limits")
            key = (*self._cell(np.array(p)), orient)
            self._cells.setdefault(key, []).append((p, q))
            del self._cells[key][self.per_cell :]


def _near(a: tuple[float, ...], b: tuple[float, ...], tol: float) -> bool:
    return abs(a[0] - b[0]) < tol and abs(a[1] - b[1]) < tol and abs(a[2] - b[2]) < tol


def load_memories(path: str | Path, memories: dict[str, IKMemory]) -> None:
    """Fill per-arm memories from a file saved by ``save_memories`` (a missing file is an empty memory)."""
    path = Path(path)
    if not path.exists():
        return
    try:
        data = json.loads(read_text(path))
    except (ValueError, RecursionError) as exc:
        raise IKMemoryError(f"{path}: cannot read the IK memory: {exc}") from exc
    arms = data.get("arms") if isinstance(data, dict) else None
    if not isinstance(arms, list):
        raise IKMemoryError(f"{path}: not an IK memory file (no 'arms' list)")
    robot = next(iter(memories.values())).robot
    for arm_data in arms:
        if isinstance(arm_data, dict) and arm_data.get("robot") != robot:
            raise IKMemoryError(f"{path}: saved for robot {arm_data.get('robot')!r}, not {robot!r}; use another file")
        name = arm_data.get("arm") if isinstance(arm_data, dict) else None
        if name not in memories:
            raise IKMemoryError(f"{path}: has an arm {name!r} this robot does not have ({', '.join(memories)})")
        memories[name].load_entries(arm_data, str(path))


def save_memories(path: str | Path, memories: dict[str, IKMemory]) -> None:
    Path(path).write_text(json.dumps({"arms": [m.to_dict() for m in memories.values()]}))
